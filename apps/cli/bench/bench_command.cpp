// terrell bench: throughput measured in one run, every figure the median of --repeat runs
// interleaved with the runs of the other kinds (timing.h), reported as ratios (these
// machines are noisy; absolute numbers are only indicative) and written to bench.json:
//   1. start-up of a render, 1 thread against 2, memory per triangle (startup.cpp);
//   2. bare Embree traversal against our visibility query, on primary and on secondary rays
//      (rays.cpp);
//   3. the full path tracer, static scene against moving, exact model against the paper's;
//   4. for a moving scene, the paper's snapshot fusion over a range of δ: time against accuracy
//      (pixels that see another object than under the exact model), its holes and smear;
//   5. many velocity groups (swarm.cpp) and Embree's tutorial path tracer against terrell
//      on its replica scene (embree.cpp).
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cstdio>
#include <fstream>
#include <memory>

#include "apps/cli/bench/bench.h"
#include "apps/cli/bench/timing.h"
#include "apps/cli/commands.h"
#include "apps/cli/options.h"
#include "apps/job/scene_setup.h"
#include "core/visibility.h"
#include "core/renderer.h"
#include "core/scene.h"
#include "io/gltf_loader.h"

namespace terrell::cli {

const char* const kBenchHelp =
    "usage: terrell bench SCENE.gltf|.glb [options]\n"
    "\n"
    "Measures, in one run (each figure the MEDIAN of --repeat runs, interleaved with the other\n"
    "kinds so that drift hits all alike), prints tables and writes them to --json:\n"
    "  start-up  what a render spends before its first sample (tables, scene load, scene and BVH\n"
    "            build) and on its EXR; the render loop and the whole process on 1 thread and 2;\n"
    "            peak RSS growth and Embree's allocations per triangle\n"
    "  rays      the same rays traced by bare rtcIntersect1 and by terrell's visibility query\n"
    "            (docs/physics.md 4.1: boost, intersect, map back), per velocity group: primary\n"
    "            rays, and secondary rays generated as diffuse bounces of the scene at rest\n"
    "  paths     full spectral path tracing: the scene at rest, as it moves under the exact\n"
    "            model (lorentz) and under the paper's (sfarti2009)\n"
    "  snapshot  for a moving scene: snapshot fusion at several slice spacings delta (epsilon =\n"
    "            delta/2), its time and the share of pixels that see another object than the\n"
    "            exact model, with its holes and smear\n"
    "  swarm     k = 1, 4, ... --swarm-max bodies, each its own velocity group\n"
    "  embree    with --embree-tutorial: Embree's tutorial path tracer against terrell on its replica\n"
    "\n"
    "  --width W --height H   image (default 320 x 240)\n"
    "  --spp N                samples per pixel (default 4)\n"
    "  --repeat N             runs of each kind (default 3)\n"
    "  --threads N            worker threads (default: all cores)\n"
    "  --camera NAME, --time T, --velocity NAME=bx,by,bz, --max-depth N   as for render\n"
    "  --json FILE            the results as JSON (default bench.json)\n"
    "  --swarm-max K          largest swarm (default 1024; 0: no swarm)\n"
    "  --swarm                the swarm alone, without SCENE\n"
    "  --embree-tutorial GLTF compare Embree's `pathtracer` (embree-tools) on cornell_box.ecs against\n"
    "                         terrell on GLTF (data/scenes/cornell-embree.gltf), 512 x 512, depth 8,\n"
    "                         2 threads; \"not installed\" in the JSON when embree-tools is absent\n"
    "  --embree-pathtracer PROG, --embree-model ECS   where they are (default: pathtracer on PATH,\n"
    "                         /usr/share/doc/embree3/models/cornell_box.ecs)\n";

namespace {

// The same bodies at rest where the camera at `camera`, at time t_c, sees them: each moving
// body moved from its pivot at t = 0 to its retarded position, so that both renders show it in
// view (a body at 0.9 c seen in front of the camera was metres away at t = 0).
SceneDesc atRest(SceneDesc d, const Vec3& camera, double cameraTime) {
    for (auto& m : d.meshes) {
        if (lengthSquared(m.velocity) == 0) continue;
        moveBody(m, apparentPosition(m.pivot, m.velocity, camera, cameraTime));
        m.velocity = Vec3();
    }
    return d;
}

void writeJson(const std::string& path, const nlohmann::json& j) {
    std::ofstream out(path);
    out << j.dump(2) << "\n";
    if (!out) throw InputError("--json: cannot write " + path);
    std::printf("wrote %s\n", path.c_str());
}

// Full paths: static against moving, exact against the paper's, interleaved.
nlohmann::json benchPaths(const Scene& still, const Model& stillExact, const Scene& moving,
                          const Model& movingExact, const Model* snapshot, const Camera& camera, int width,
                          int height, const RenderSettings& settings, int repeat) {
    struct Kind {
        const char* what;
        const Scene* scene;
        const Model* model;
        RenderStats stats;
        int run = 0;
    };
    std::vector<Kind> kinds = {{"at rest, lorentz", &still, &stillExact, {}}};
    if (moving.hasMotion()) {
        kinds.push_back({"moving, lorentz", &moving, &movingExact, {}});
        kinds.push_back({"moving, sfarti2009 (snapshot)", &moving, snapshot, {}});
    }
    Interleaved runs;
    for (Kind& k : kinds)
        k.run = runs.addTimed([&] {
            Film film(width, height, AovSet{});
            k.stats = render(*k.scene, *k.model, camera, settings, film);
            return k.stats.seconds;
        });
    runs.run(repeat);
    std::printf("paths (median of %d)               seconds   M samples/s      rays/sample   time vs at rest\n",
                repeat);
    nlohmann::json rows = nlohmann::json::array();
    const double tStill = runs.median(kinds[0].run);
    for (const Kind& k : kinds) {
        const double t = runs.median(k.run);
        const double perSample = double(k.stats.rays) / double(std::max<uint64_t>(1, k.stats.cameraSamples));
        std::printf("  %-30s %10.4f %13.3f %16.2f %15.2f\n", k.what, t, k.stats.cameraSamples / t / 1e6,
                    perSample, t / tStill);
        rows.push_back({{"what", k.what},
                        {"seconds", t},
                        {"m_samples_per_s", k.stats.cameraSamples / t / 1e6},
                        {"m_rays_per_s", k.stats.rays / t / 1e6},
                        {"rays_per_sample", perSample},
                        {"vs_at_rest", t / tStill}});
    }
    std::printf("\n");
    return rows;
}

// Snapshot fusion: speed against accuracy. Accuracy: the share of pixels whose first visible
// object differs from the exact model's (the object AOV of each pixel's first sample).
nlohmann::json benchSnapshots(const Scene& moving, const Model& movingExact, const Model& snapshot,
                              const ModelSettings& paper, const Camera& camera, int width, int height,
                              const RenderSettings& settings, int repeat) {
    AovSet objectOnly;
    objectOnly.object = true;
    RenderSettings s = settings;
    s.integrator.maxDepth = 1;
    Film exactFilm(width, height, objectOnly);
    render(moving, movingExact, camera, s, exactFilm);
    const std::vector<float> exactObject = exactFilm.object();
    const double defaultDelta = snapshot.visibility->snapshots()->sliceDt;
    struct Kind {
        std::unique_ptr<Model> model;
        double wrong = 0;
        RenderStats stats;
        int run = 0;
    };
    std::vector<Kind> kinds;
    Interleaved runs;
    for (double f : {4.0, 2.0, 1.0, 0.5, 0.25}) {
        ModelSettings m = paper;
        m.doppler = DopplerModel::None;
        m.sliceDt = defaultDelta * f;
        kinds.push_back({std::make_unique<Model>(moving, m, viewOf(camera)), 0, {}});
    }
    for (Kind& k : kinds)
        k.run = runs.addTimed([&] {
            Film film(width, height, objectOnly);
            k.stats = render(moving, *k.model, camera, s, film);
            std::vector<float> object = film.object();
            k.wrong = 0;
            for (size_t i = 0; i < object.size(); ++i) k.wrong += object[i] != exactObject[i];
            return k.stats.seconds;
        });
    runs.run(repeat);
    std::printf("snapshot fusion, epsilon = delta/2 (Doppler off; pixels seeing another object than the "
                "exact model; median of %d)\n", repeat);
    std::printf("  %10s %10s %10s %12s %10s %10s\n", "delta", "snapshots", "seconds", "wrong %", "holes %",
                "smear %");
    const double pixels = double(width) * height;
    nlohmann::json rows = nlohmann::json::array();
    for (const Kind& k : kinds) {
        const SnapshotParameters& q = *k.model->visibility->snapshots();
        const double t = runs.median(k.run);
        std::printf("  %10.4g %10d %10.4f %12.2f %10.2f %10.2f\n", q.sliceDt, q.slices, t, 100 * k.wrong / pixels,
                    100 * k.stats.lostPixels / pixels, 100 * k.stats.smearedPixels / pixels);
        rows.push_back({{"delta", q.sliceDt},
                        {"snapshots", q.slices},
                        {"seconds", t},
                        {"wrong_percent", 100 * k.wrong / pixels},
                        {"holes_percent", 100 * k.stats.lostPixels / pixels},
                        {"smear_percent", 100 * k.stats.smearedPixels / pixels}});
    }
    std::printf("\n");
    return rows;
}

}  // namespace

int benchCommand(const std::vector<std::string>& argv) {
    std::string scenePath, cameraName, jsonPath = "bench.json";
    int width = 320, height = 240, spp = 4, repeat = 3, threads = 0, swarmMax = 1024;
    double time = 0;
    bool swarmOnly = false;
    std::vector<std::string> velocities;
    EmbreeTutorial embree;
    LoadOptions load;
    RenderSettings settings;
    Args a(argv);
    while (!a.done()) {
        std::string arg = a.next();
        if (arg == "-h" || arg == "--help") {
            std::fputs(kBenchHelp, stdout);
            return 0;
        } else if (arg == "--width") width = parseInt(arg, a.value(arg), 1, 16384);
        else if (arg == "--height") height = parseInt(arg, a.value(arg), 1, 16384);
        else if (arg == "--spp") spp = parseInt(arg, a.value(arg), 1, 4096);
        else if (arg == "--repeat") repeat = parseInt(arg, a.value(arg), 1, 100);
        else if (arg == "--threads") threads = parseInt(arg, a.value(arg), 1, 1024);
        else if (arg == "--camera") cameraName = a.value(arg);
        else if (arg == "--time") time = parseDouble(arg, a.value(arg));
        else if (arg == "--max-depth") settings.integrator.maxDepth = parseInt(arg, a.value(arg), 1, 1000);
        else if (arg == "--velocity") {
            velocities.push_back(a.value(arg));
            load.velocityOverrides.insert(parseVelocity(arg, velocities.back()));
        } else if (arg == "--json") jsonPath = a.value(arg);
        else if (arg == "--swarm") swarmOnly = true;
        else if (arg == "--swarm-max") swarmMax = parseInt(arg, a.value(arg), 0, 4096);
        else if (arg == "--embree-tutorial") embree.replica = a.value(arg);
        else if (arg == "--embree-pathtracer") embree.pathtracer = a.value(arg);
        else if (arg == "--embree-model") embree.model = a.value(arg);
        else if (!arg.empty() && arg[0] == '-')
            throw InputError(arg + ": unknown option (see 'terrell help bench')");
        else scenePath = arg;
    }
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      size_t(threads));
    std::string command = "terrell bench";
    for (const auto& arg : argv) command += " " + arg;
    nlohmann::json out = {{"command", command},
                          {"statistic", "median of " + std::to_string(repeat) + " interleaved repetitions"},
                          {"repeat", repeat},
                          {"threads", threads > 0 ? threads : tbb::info::default_concurrency()}};
    if (swarmOnly) {
        out["swarm"] = benchSwarm(repeat, swarmMax);
        out["pieces"] = benchPieces(repeat);
        writeJson(jsonPath, out);
        return 0;
    }
    if (scenePath.empty()) throw InputError("bench: no scene given (see 'terrell help bench')");

    // 1. First, while the tables are cold and nothing has been built: start-up, threads, memory.
    std::vector<std::string> renderArgs = {scenePath, "--width", std::to_string(width), "--height",
                                           std::to_string(height), "--spp", std::to_string(spp),
                                           "--max-depth", std::to_string(settings.integrator.maxDepth),
                                           "--time", std::to_string(time)};
    if (!cameraName.empty()) renderArgs.insert(renderArgs.end(), {"--camera", cameraName});
    for (const auto& v : velocities) renderArgs.insert(renderArgs.end(), {"--velocity", v});
    out.update(benchStartup(renderArgs, repeat));

    SceneDesc desc = loadGltf(scenePath, load);
    CameraDesc camDesc = chooseCamera(desc, cameraName, false);
    resolveApparentAnchors(desc, camDesc, time);
    Scene moving(desc), still(atRest(desc, camDesc.positionAt(time), time));
    Camera camera(camDesc, width, height, time);
    const ViewRange view = viewOf(camera);
    ModelSettings lorentz, paper = ModelSettings::named("sfarti2009");
    Model stillExact(still, lorentz, view), movingExact(moving, lorentz, view);
    settings.spp = spp;
    out["scene"] = {{"path", scenePath},
                    {"triangles", moving.triangleCount()},
                    {"velocity_groups", moving.groups().size()},
                    {"moving", moving.hasMotion()},
                    {"width", width},
                    {"height", height},
                    {"spp", spp},
                    {"max_depth", settings.integrator.maxDepth}};
    std::printf("scene %s: %zu triangles, %zu velocity group(s), %d x %d x %d spp\n\n", scenePath.c_str(),
                moving.triangleCount(), moving.groups().size(), width, height, spp);

    // 2. Traversal: the same rays for bare Embree and for the visibility query.
    const std::vector<WorldRay> primary = primaryRays(camera, width, height, spp, settings.seed);
    const std::vector<WorldRay> secondary = secondaryRays(stillExact, primary);
    printRaysHeader(repeat);
    nlohmann::json rays = {{"secondary_rays_source",
                            "generated: up to 3 cosine-weighted diffuse bounces off each primary hit of the "
                            "scene at rest, spawned by the visibility strategy (not recorded from the "
                            "path tracer)"}};
    rays["primary_at_rest"] = benchRays("primary rays, at rest", stillExact, primary, repeat);
    rays["primary_packets_at_rest"] = benchPackets(stillExact, primary, repeat);
    rays["secondary_at_rest"] = benchRays("secondary rays (diffuse), at rest", stillExact, secondary, repeat);
    rays["primary_watertight"] = benchWatertight("primary, at rest: watertight vs Embree's", stillExact, primary, repeat);
    rays["secondary_watertight"] = benchWatertight("secondary, at rest: watertight vs Embree's", stillExact, secondary, repeat);
    if (moving.hasMotion())
        rays["primary_moving"] = benchRays("primary rays, moving", movingExact, primary, repeat);
    out["rays"] = rays;
    std::printf("\n");

    // 3. and 4. Whole paths; the snapshot sweep of a moving scene.
    std::unique_ptr<Model> snapshot;
    // (The paper's model cannot render a moving camera, physics.md 10.5: no snapshot rows then.)
    if (moving.hasMotion() && !camDesc.moving()) snapshot = std::make_unique<Model>(moving, paper, view);
    out["paths"] = benchPaths(still, stillExact, moving, movingExact, snapshot.get(), camera, width, height,
                              settings, repeat);
    if (snapshot)
        out["snapshot_fusion"] = benchSnapshots(moving, movingExact, *snapshot, paper, camera, width, height,
                                                  settings, repeat);

    // 5. Many velocity groups; Embree's tutorial.
    if (swarmMax > 0) {
        out["swarm"] = benchSwarm(repeat, swarmMax);
        out["pieces"] = benchPieces(repeat);
    }
    if (!embree.replica.empty()) out["embree_tutorial"] = benchEmbreeTutorial(embree, repeat);
    writeJson(jsonPath, out);
    return 0;
}

}  // namespace terrell::cli
