// terrell bench, the process around the render loop: what a `terrell render` run spends before
// its first sample and after its last (tables, scene load, scene and BVH build, EXR write),
// the render loop on 1 thread against 2, the whole process on 1 thread against 2, and the
// memory a triangle costs. The start-up is serial, so it is what keeps 2 threads from halving
// a short render's wall time; it is reported apart from the render loop for that reason.
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "apps/cli/bench/bench.h"
#include "apps/cli/bench/timing.h"
#include "apps/cli/commands.h"
#include "apps/job/render_options.h"
#include "apps/job/scene_setup.h"
#include "core/visibility.h"
#include "spectral/rgb2spec.h"
#include "util/child_process.h"

namespace terrell::cli {

namespace {

// Peak resident set of this process so far, in bytes (Linux reports ru_maxrss in KiB).
long long peakRssBytes() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return (long long)u.ru_maxrss * 1024;
}

}  // namespace

nlohmann::json benchStartup(const std::vector<std::string>& renderArgs, int repeat) {
    namespace fs = std::filesystem;
    const std::string exr = (fs::temp_directory_path() / ("terrell-bench-" + std::to_string(getpid()) + ".exr")).string();
    std::vector<std::string> args = renderArgs;
    args.insert(args.end(), {"-q", "-o", exr});
    const RenderRequest request = renderRequestFrom(args);

    // The tables are read once per process (the OCIO config, the RGB -> spectrum table): one cold
    // measurement, which is why the bench does this before anything else reads them.
    auto t0 = std::chrono::steady_clock::now();
    const std::unique_ptr<ColorPipeline> colour = openColorPipeline(request.ocioConfig);
    preloadRgb2SpecTable();
    const double tables = secondsSince(t0);

    // Memory: the first scene build of the process, so that the growth of the peak RSS is this
    // build's. Embree's own allocations are what the scene's memory monitor (the one
    // --max-memory uses) counts, installed here with a limit no scene reaches; it holds the net
    // bytes allocated (BVH nodes and triangle data), not the builder's peak.
    const long long rss0 = peakRssBytes();
    SceneDesc desc = loadGltf(request.scene, request.load);
    CameraDesc camDesc = chooseCamera(desc, request.camera, true);
    resolveApparentAnchors(desc, camDesc, request.time);
    const SceneDesc prepared = desc;
    std::optional<Scene> scene(std::in_place, std::move(desc), size_t(1) << 60);
    const long long meshBytes = scene->sharedDevice()->monitor.bytes;
    int width = request.width, height = request.height;
    resolveResolution(camDesc, &width, &height);
    const Camera camera(camDesc, width, height, request.time);
    std::optional<Model> model(std::in_place, *scene, request.model, viewOf(camera));
    const long long embreeBytes = scene->sharedDevice()->monitor.bytes - meshBytes;
    const long long rssGrowth = peakRssBytes() - rss0;
    const double triangles = double(std::max<size_t>(1, scene->triangleCount()));
    const nlohmann::json memory = {
        {"triangles", scene->triangleCount()},
        {"peak_rss_growth_bytes", rssGrowth},
        {"peak_rss_growth_bytes_per_triangle", rssGrowth / triangles},
        {"mesh_bytes", meshBytes},
        {"mesh_bytes_per_triangle", meshBytes / triangles},
        {"embree_bytes", embreeBytes},
        {"embree_bytes_per_triangle", embreeBytes / triangles},
        {"what", "peak RSS (getrusage ru_maxrss) growth over loading the glTF and building the scene and "
                 "its BVHs, the first build of the process; mesh_bytes: terrell's copy of the meshes as "
                 "--max-memory counts it; embree_bytes: Embree's allocations net of frees after the BVH "
                 "build (its memory monitor callback)"}};
    model.reset();
    scene.reset();

    const RenderJob job(request, prepared, *colour);
    std::optional<RenderJob::Frame> frame;
    auto renderOn = [&](int threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
        frame.emplace(job.render(job.frameBegin(), {}, nullptr));
        return frame->stats.seconds;
    };
    std::vector<std::string> processArgs = {selfPath(), "render"};
    processArgs.insert(processArgs.end(), args.begin(), args.end());
    auto processOn = [&](int threads) {
        std::vector<std::string> a = processArgs;
        a.insert(a.end(), {"--threads", std::to_string(threads)});
        const ChildResult run = runChild(a, ChildOptions::captured());
        if (run.exitCode != 0)
            throw std::runtime_error("bench: terrell render failed: " + (run.started ? run.output : run.error));
        return run.seconds;
    };

    Interleaved runs;
    const int load = runs.add([&] { (void)loadGltf(request.scene, request.load); });
    const int build = runs.addTimed([&] {
        SceneDesc copy = prepared;  // outside the clock: the render moves its one copy in
        auto t = std::chrono::steady_clock::now();
        Scene s(std::move(copy));
        return secondsSince(t);
    });
    const Scene& jobScene = job.scene();
    const int bvh = runs.add([&] { Model m(jobScene, request.model, viewOf(camera)); });
    const int render1 = runs.addTimed([&] { return renderOn(1); });
    const int render2 = runs.addTimed([&] { return renderOn(2); });
    const int write = runs.add([&] { job.write(*frame, job.previewExposure(*frame)); });
    const int process1 = runs.addTimed([&] { return processOn(1); });
    const int process2 = runs.addTimed([&] { return processOn(2); });
    // The floor under every whole-process figure: exec, the dynamic linker loading Embree, OCIO,
    // OpenEXR and TBB, and exit, with nothing read or built.
    const int launch = runs.addTimed([&] { return runChild({selfPath(), "--version"}, ChildOptions::captured()).seconds; });
    runs.run(repeat);
    std::error_code ignored;
    fs::remove(exr, ignored);

    const double tLoad = runs.median(load), tBuild = runs.median(build), tBvh = runs.median(bvh);
    const double tWrite = runs.median(write);
    const double r1 = runs.median(render1), r2 = runs.median(render2);
    const double p1 = runs.median(process1), p2 = runs.median(process2), tLaunch = runs.median(launch);
    std::printf("start-up of a render (median of %d; tables once, cold)     seconds\n", repeat);
    std::printf("  tables (OCIO config, RGB -> spectrum table)           %9.4f\n", tables);
    std::printf("  scene load (glTF)                                     %9.4f\n", tLoad);
    std::printf("  scene build (rest meshes, materials, lights)          %9.4f\n", tBuild);
    std::printf("  BVH build (visibility strategy, one BVH per group)    %9.4f\n", tBvh);
    std::printf("  before the first sample (the four above)              %9.4f\n", tables + tLoad + tBuild + tBvh);
    std::printf("  EXR write                                             %9.4f\n", tWrite);
    std::printf("  process launch and exit (terrell --version)           %9.4f\n\n", tLaunch);
    std::printf("threads (median of %d)                 1 thread  2 threads   speedup\n", repeat);
    std::printf("  render loop                         %9.4f %10.4f %9.2f\n", r1, r2, r1 / r2);
    std::printf("  whole process (terrell render)      %9.4f %10.4f %9.2f\n", p1, p2, p1 / p2);
    std::printf("  whole process - render loop         %9.4f %10.4f\n\n", p1 - r1, p2 - r2);
    std::printf("memory: %zu triangles; peak RSS grew %.1f MiB over the build (%.0f bytes/triangle); "
                "Embree holds %.1f MiB (%.0f bytes/triangle), terrell's meshes %.1f MiB (%.0f bytes/triangle)\n\n",
                size_t(triangles), rssGrowth / 1048576.0, rssGrowth / triangles, embreeBytes / 1048576.0,
                embreeBytes / triangles, meshBytes / 1048576.0, meshBytes / triangles);

    return {{"startup",
             {{"tables_seconds", tables},
              {"tables_note", "read once per process: a single cold measurement, not a median"},
              {"load_seconds", tLoad},
              {"scene_build_seconds", tBuild},
              {"bvh_build_seconds", tBvh},
              {"before_first_sample_seconds", tables + tLoad + tBuild + tBvh},
              {"exr_write_seconds", tWrite},
              {"process_launch_seconds", tLaunch}}},
            {"threads",
             {{"render_loop_seconds", {{"1", r1}, {"2", r2}}},
              {"render_loop_speedup", r1 / r2},
              {"process_seconds", {{"1", p1}, {"2", p2}}},
              {"process_speedup", p1 / p2},
              {"process_command", processArgs},
              {"process_minus_render_loop_seconds", {{"1", p1 - r1}, {"2", p2 - r2}}}}},
            {"memory", memory}};
}

}  // namespace terrell::cli
