// terrell bench --embree-tutorial: Embree's own tutorial path tracer (Debian's embree-tools,
// `pathtracer`, with its cornell_box.ecs) against terrell on the replica of that scene
// (data/scenes/cornell-embree.gltf: the same triangles, camera and point light), as millions
// of camera paths per second each. Not the same work per path: terrell is spectral (4
// wavelengths per path, hero sampling) and carries every ray through the frame changes of
// its velocity groups (identities here, the scene is at rest), where Embree's tutorial is RGB.
//
// Fairness: neither side's start-up is timed. Embree's side is the tutorial's own benchmark
// mode (`--legacy --benchmark W M`: W frames of warm-up, then M frames timed one by one, the
// scene load and BVH build before them untimed); its BENCHMARK_RENDER_AVG is the mean frame
// rate of the M frames, each frame 1 sample per pixel. terrell's side is the render loop of an
// in-process render of the replica (its own clock, after the scene and BVHs are built). Each
// repetition runs both, interleaved; the figures are medians over repetitions.
#include <tbb/global_control.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "apps/cli/bench/bench.h"
#include "apps/cli/bench/timing.h"
#include "apps/job/scene_setup.h"
#include "core/renderer.h"
#include "core/scene.h"
#include "core/visibility.h"
#include "io/gltf_loader.h"
#include "util/child_process.h"

namespace terrell::cli {

namespace {

constexpr int kSize = 512, kEmbreeSpp = 1, kTerrellSpp = 16, kMaxPath = 8, kThreads = 2;
constexpr int kWarmupFrames = 2, kTimedFrames = 8;

// The number after `key ` on a line of the tutorial's output; negative when absent.
double reported(const std::string& out, const std::string& key) {
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);)
        if (line.rfind(key + " ", 0) == 0) return std::stod(line.substr(key.size() + 1));
    return -1;
}

}  // namespace

nlohmann::json benchEmbreeTutorial(const EmbreeTutorial& e, int repeat) {
    namespace fs = std::filesystem;
    const std::string program = findProgram(e.pathtracer);
    std::printf("Embree tutorial comparison (median of %d)\n", repeat);
    if (program.empty() || !fs::exists(e.model)) {
        std::printf("  not installed: %s%s (Debian: apt-get install embree-tools)\n\n",
                    program.empty() ? e.pathtracer.c_str() : e.model.c_str(),
                    program.empty() ? " not on PATH" : " missing");
        return {{"status", "not installed"}, {"pathtracer", e.pathtracer}, {"model", e.model}};
    }
    const std::vector<std::string> embreeArgs = {
        program, "-c", fs::absolute(e.model).string(), "--size", std::to_string(kSize), std::to_string(kSize),
        "--spp", std::to_string(kEmbreeSpp), "--max-path-length", std::to_string(kMaxPath),
        "--threads", std::to_string(kThreads), "--legacy", "--benchmark", std::to_string(kWarmupFrames),
        std::to_string(kTimedFrames)};

    // terrell on the replica, as `terrell render REPLICA --width 512 --height 512 --spp 16
    // --max-depth 8 --threads 2` renders it.
    SceneDesc desc = loadGltf(e.replica, {});
    CameraDesc camDesc = chooseCamera(desc, "", true);
    resolveApparentAnchors(desc, camDesc, 0);
    const Scene scene(std::move(desc));
    const Camera camera(camDesc, kSize, kSize, 0);
    const Model model(scene, ModelSettings{}, viewOf(camera));
    RenderSettings settings;
    settings.spp = kTerrellSpp;
    settings.integrator.maxDepth = kMaxPath;
    RenderStats terrellStats;

    std::vector<double> embreeRays;
    std::string failure;
    Interleaved runs;
    const int embree = runs.addTimed([&] {
        const ChildResult run = runChild(embreeArgs, ChildOptions::captured(fs::path(e.model).parent_path().string()));
        const double fps = reported(run.output, "BENCHMARK_RENDER_AVG");
        if (run.exitCode != 0 || fps <= 0) {
            failure = run.started ? "exit " + std::to_string(run.exitCode) + ": " + run.output.substr(0, 400)
                                  : run.error;
            return 0.0;
        }
        embreeRays.push_back(reported(run.output, "BENCHMARK_RENDER_MRAYPS_AVG"));
        return 1.0 / fps;  // seconds per frame
    });
    const int ours = runs.addTimed([&] {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(kThreads));
        Film film(kSize, kSize, AovSet{});
        terrellStats = render(scene, model, camera, settings, film);
        return terrellStats.seconds;
    });
    runs.run(repeat);
    std::string command;
    for (const auto& a : embreeArgs) command += (command.empty() ? "" : " ") + a;
    if (!failure.empty()) {
        std::printf("  Embree's pathtracer failed: %s\n\n", failure.c_str());
        return {{"status", "failed"}, {"command", command}, {"error", failure}};
    }
    const double embreePaths = double(kSize) * kSize * kEmbreeSpp / runs.median(embree) / 1e6;
    const double terrellPaths = double(terrellStats.cameraSamples) / runs.median(ours) / 1e6;
    const double terrellRays = double(terrellStats.rays) / runs.median(ours) / 1e6;
    std::printf("  Embree pathtracer (RGB), %d x %d x %d spp per frame   %8.3f M paths/s  (%.2f M rays/s, its count)\n",
                kSize, kSize, kEmbreeSpp, embreePaths, median(embreeRays));
    std::printf("  terrell (spectral, 4 lambda), %d x %d x %d spp         %8.3f M paths/s  (%.2f M rays/s)\n",
                kSize, kSize, kTerrellSpp, terrellPaths, terrellRays);
    std::printf("  Embree / terrell                                        %8.2f\n\n", embreePaths / terrellPaths);
    return {{"status", "measured"},
            {"embree_command", command},
            {"embree_timing", "the tutorial's BENCHMARK_RENDER_AVG (mean frame rate of the timed frames, "
                              "start-up and warm-up frames excluded) x paths per frame; median over repetitions"},
            {"embree_mpaths_per_s", embreePaths},
            {"embree_mrays_per_s_reported", median(embreeRays)},
            {"terrell_scene", e.replica},
            {"terrell_settings", {{"width", kSize}, {"height", kSize}, {"spp", kTerrellSpp},
                                  {"max_depth", kMaxPath}, {"threads", kThreads}}},
            {"terrell_timing", "render loop of an in-process render, scene and BVH build excluded"},
            {"terrell_mpaths_per_s", terrellPaths},
            {"terrell_mrays_per_s", terrellRays},
            {"embree_over_terrell", embreePaths / terrellPaths},
            {"note", "terrell is spectral (4 wavelengths per path) with relativistic frame changes; "
                     "Embree's tutorial path tracer is RGB"}};
}

}  // namespace terrell::cli
