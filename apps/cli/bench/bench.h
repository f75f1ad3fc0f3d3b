// The parts of `terrell bench` (bench_command.cpp runs them and writes bench.json). Each prints
// its table and returns its results for the JSON; every time is a median of `repeat`
// interleaved runs (timing.h).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/model.h"
#include "core/visibility.h"

namespace terrell::cli {

// Traversal (rays.cpp): the camera's primary rays, and secondary rays generated as
// diffuse bounces off the primary hits of the scene at rest (`still`).
std::vector<WorldRay> primaryRays(const Camera& camera, int width, int height, int spp, uint64_t seed);
std::vector<WorldRay> secondaryRays(const Model& still, const std::vector<WorldRay>& primary);
void printRaysHeader(int repeat);
// Bare rtcIntersect8 in packets of eight consecutive rays against bare rtcIntersect1 (the
// table's "bare" and "query" columns are single rays and packets here).
nlohmann::json benchPackets(const Model& model, const std::vector<WorldRay>& rays, int repeat);
// The same rays through Embree's own triangles and through terrell's watertight ones.
nlohmann::json benchWatertight(const std::string& what, const Model& still, const std::vector<WorldRay>& rays,
                               int repeat);
// Bare rtcIntersect1 on every group's BVH against the model's visibility query, same rays.
nlohmann::json benchRays(const std::string& what, const Model& model, const std::vector<WorldRay>& rays,
                         int repeat);

// Start-up, threads and memory (startup.cpp) of `terrell render renderArgs...`. Must run
// first in the process: the tables are timed cold and the memory is the first build's.
nlohmann::json benchStartup(const std::vector<std::string>& renderArgs, int repeat);

// Embree's tutorial path tracer against terrell on its replica (embree.cpp).
struct EmbreeTutorial {
    std::string replica;                   // data/scenes/cornell-embree.gltf
    std::string pathtracer = "pathtracer"; // embree-tools
    std::string model = "/usr/share/doc/embree3/models/cornell_box.ecs";
};
nlohmann::json benchEmbreeTutorial(const EmbreeTutorial& e, int repeat);

// Many bodies, each with its own velocity: the cost of velocity groups (swarm.cpp),
// k = 1, 4, ... up to maxBodies.
nlohmann::json benchSwarm(int repeat, int maxBodies);
// One body on a world line of 2, 16 and 128 pieces against uniform motion (swarm.cpp).
nlohmann::json benchPieces(int repeat);

}  // namespace terrell::cli
