// terrell bench: throughput measured in one run and reported as ratios (these machines are
// noisy; absolute numbers are only indicative):
//   1. bare Embree traversal of the primary rays against our visibility query of the same rays;
//   2. the full path tracer, static scene against moving, exact model against the paper's;
//   3. for a moving scene, the paper's snapshot fusion over a range of δ: time against accuracy
//      (pixels that see another object than under the exact model), its holes and smear.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "apps/cli/bench.h"
#include "apps/cli/commands.h"
#include "apps/cli/options.h"
#include "apps/job/scene_setup.h"
#include "core/visibility.h"
#include "core/renderer.h"
#include "core/scene.h"
#include "io/gltf_loader.h"
#include "spectral/rgb2spec.h"

namespace terrell::cli {

const char* const kBenchHelp =
    "usage: terrell bench SCENE.gltf|.glb [options]\n"
    "\n"
    "Measures, in one run (best of --repeat, interleaved so drift hits all alike):\n"
    "  rays      the same primary rays traced by bare rtcIntersect1 and by terrell's visibility\n"
    "            query (docs/physics.md 4.1: boost, intersect, map back), per velocity group\n"
    "  paths     full spectral path tracing: the scene at rest, as it moves under the exact\n"
    "            model (lorentz) and under the paper's (sfarti2009)\n"
    "  snapshot  for a moving scene: snapshot fusion at several slice spacings delta (epsilon =\n"
    "            delta/2), its time and the share of pixels that see another object than the\n"
    "            exact model, with its holes and smear\n"
    "\n"
    "  --width W --height H   image (default 320 x 240)\n"
    "  --spp N                samples per pixel (default 4)\n"
    "  --repeat N             runs of each kind (default 3)\n"
    "  --threads N            worker threads (default: all cores)\n"
    "  --camera NAME, --time T, --velocity NAME=bx,by,bz, --max-depth N   as for render\n"
    "  --swarm                  instead of SCENE: k = 1 ... 1024 bodies, each its own velocity group\n";

namespace {
double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class F>
double best(int repeat, F f) {
    double t = 1e300;
    for (int k = 0; k < repeat; ++k) {
        auto t0 = std::chrono::steady_clock::now();
        f();
        t = std::min(t, secondsSince(t0));
    }
    return t;
}

SceneDesc atRest(SceneDesc d) {
    for (auto& m : d.meshes) m.velocity = Vec3();
    return d;
}
}  // namespace

int benchCommand(const std::vector<std::string>& argv) {
    std::string scenePath, cameraName;
    int width = 320, height = 240, spp = 4, repeat = 3, threads = 0;
    double time = 0;
    bool swarm = false;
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
        else if (arg == "--velocity") load.velocityOverrides.insert(parseVelocity(arg, a.value(arg)));
        else if (arg == "--swarm") swarm = true;
        else if (!arg.empty() && arg[0] == '-')
            throw InputError(arg + ": unknown option (see 'terrell help bench')");
        else scenePath = arg;
    }
    if (swarm) {
        std::unique_ptr<tbb::global_control> limit;
        if (threads > 0)
            limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                          size_t(threads));
        benchSwarm(repeat);
        return 0;
    }
    if (scenePath.empty()) throw InputError("bench: no scene given (see 'terrell help bench')");
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      size_t(threads));
    preloadRgb2SpecTable();
    SceneDesc desc = loadGltf(scenePath, load);
    CameraDesc camDesc = chooseCamera(desc, cameraName, false);
    resolveApparentAnchors(desc, camDesc.position, time);
    Scene moving(desc), still(atRest(desc));
    Camera camera(camDesc, width, height, time);
    const ViewRange view = viewOf(camera);
    ModelSettings lorentz, paper = ModelSettings::named("sfarti2009");
    Model stillExact(still, lorentz, view), movingExact(moving, lorentz, view);
    settings.spp = spp;

    // 1. The same primary rays for bare Embree and for the visibility query.
    const size_t n = size_t(width) * height * spp;
    std::vector<CameraRay> rays(n);
    const SamplerKeys keys(settings.seed);
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
        const int x = int(i / spp % width), y = int(i / spp / width);
        Vec2 u = Sampler(keys, x, y, int(i % spp)).getPixel2D();
        rays[i] = camera.generateRay(x + u.x, y + u.y);
    });
    auto bare = [&](const Model& model) {
        return tbb::parallel_reduce(
            tbb::blocked_range<size_t>(0, n, 1024), size_t(0),
            [&](const tbb::blocked_range<size_t>& r, size_t hits) {
                for (size_t i = r.begin(); i != r.end(); ++i)
                    for (const GroupBvh& g : model.visibility->bvhs()) {
                        RTCIntersectContext ctx;
                        rtcInitIntersectContext(&ctx);
                        RTCRayHit rh;
                        const CameraRay& cr = rays[i];
                        rh.ray.org_x = float(cr.origin.x.x);
                        rh.ray.org_y = float(cr.origin.x.y);
                        rh.ray.org_z = float(cr.origin.x.z);
                        rh.ray.dir_x = float(cr.direction.x);
                        rh.ray.dir_y = float(cr.direction.y);
                        rh.ray.dir_z = float(cr.direction.z);
                        rh.ray.tnear = 0;
                        rh.ray.tfar = std::numeric_limits<float>::infinity();
                        rh.ray.mask = 0xFFFFFFFFu;
                        rh.ray.flags = 0;
                        rh.ray.time = 0;
                        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                        rtcIntersect1(g.rtc(), &ctx, &rh);
                        hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                    }
                return hits;
            },
            std::plus<size_t>());
    };
    auto cone = [&](const Model& model) {
        const VisibilityStrategy& query = *model.visibility;
        return tbb::parallel_reduce(
            tbb::blocked_range<size_t>(0, n, 1024), size_t(0),
            [&](const tbb::blocked_range<size_t>& r, size_t hits) {
                for (size_t i = r.begin(); i != r.end(); ++i) {
                    ConeHit h;
                    hits += query.intersect({rays[i].origin, rays[i].direction, -1, {}, 0}, &h);
                }
                return hits;
            },
            std::plus<size_t>());
    };
    std::printf("scene %s: %zu triangles, %zu velocity group(s), %d x %d x %d spp = %zu primary rays\n\n",
                scenePath.c_str(), moving.triangleCount(), moving.groups().size(), width, height, spp, n);
    std::printf("primary rays (best of %d)         seconds   M queries/s   time vs bare Embree\n", repeat);
    double tBare = 0, tCone = 0;
    for (const Model* m : {&stillExact, &movingExact}) {
        if (m == &movingExact && !moving.hasMotion()) break;
        double queries = double(n) * m->visibility->bvhs().size();
        tBare = best(repeat, [&] { bare(*m); });
        tCone = best(repeat, [&] { cone(*m); });
        const char* what = m == &stillExact ? "at rest" : "moving";
        std::printf("  bare rtcIntersect1, %-10s %10.4f %13.2f %12.2f\n", what, tBare, queries / tBare / 1e6, 1.0);
        std::printf("  visibility query, %-12s %10.4f %13.2f %12.2f\n", what, tCone, queries / tCone / 1e6,
                    tCone / tBare);
    }

    // 2. Whole paths: static against moving, exact against the paper.
    std::printf("\npaths (best of %d)                 seconds   M samples/s   queries/sample   time vs at rest\n",
                repeat);
    double tStill = 0;
    auto paths = [&](const char* what, const Scene& scene, const Model& model) {
        RenderStats st;
        double t = best(repeat, [&] {
            Film film(width, height, AovSet{});
            st = render(scene, model, camera, settings, film);
        });
        if (tStill == 0) tStill = t;
        std::printf("  %-30s %10.4f %13.3f %16.2f %15.2f\n", what, t, st.cameraSamples / t / 1e6,
                    double(st.rays) / double(std::max<uint64_t>(1, st.cameraSamples)), t / tStill);
        return t;
    };
    paths("at rest, lorentz", still, stillExact);
    if (moving.hasMotion()) {
        paths("moving, lorentz", moving, movingExact);
        Model snapshotModel(moving, paper, view);
        paths("moving, sfarti2009 (snapshot)", moving, snapshotModel);

        // 3. Snapshot fusion: speed against accuracy.
        // Accuracy: the share of pixels whose first visible object differs from the exact
        // model's (the object AOV of each pixel's first sample).
        std::printf("\nsnapshot fusion, epsilon = delta/2 (Doppler off; pixels seeing another object "
                    "than the exact model)\n");
        std::printf("  %10s %10s %10s %12s %10s %10s\n", "delta", "snapshots", "seconds", "wrong %",
                    "holes %", "smear %");
        AovSet objectOnly;
        objectOnly.object = true;
        RenderSettings s = settings;
        s.integrator.maxDepth = 1;
        Film exactFilm(width, height, objectOnly);
        render(moving, movingExact, camera, s, exactFilm);
        std::vector<float> exactObject = exactFilm.object();
        const double defaultDelta = snapshotModel.visibility->snapshots()->sliceDt;
        for (double f : {4.0, 2.0, 1.0, 0.5, 0.25}) {
            ModelSettings m = paper;
            m.doppler = DopplerModel::None;
            m.sliceDt = defaultDelta * f;
            Model model(moving, m, view);
            Film film(width, height, objectOnly);
            auto t0 = std::chrono::steady_clock::now();
            RenderStats st = render(moving, model, camera, s, film);
            double t = secondsSince(t0);
            std::vector<float> object = film.object();
            double wrong = 0;
            for (size_t i = 0; i < object.size(); ++i) wrong += object[i] != exactObject[i];
            double pixels = double(width) * height;
            std::printf("  %10.4g %10d %10.4f %12.2f %10.2f %10.2f\n", m.sliceDt,
                        model.visibility->snapshots()->slices, t,
                        100 * wrong / pixels, 100 * st.lostPixels / pixels, 100 * st.smearedPixels / pixels);
        }
    }
    return 0;
}

}  // namespace terrell::cli
