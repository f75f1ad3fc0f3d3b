// The parts of `terrell bench` that stand apart from the scene-file benchmark.
#pragma once

namespace terrell::cli {

// Many bodies, each with its own velocity: the cost of velocity groups (bench_swarm.cpp).
void benchSwarm(int repeat);

}  // namespace terrell::cli
