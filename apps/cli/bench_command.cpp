// terrell bench: throughput of our light-cone query and of the full path tracer against bare
// Embree traversal of the very same rays, measured in one run and reported as ratios (these
// machines are noisy; absolute numbers are only indicative).
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "apps/cli/commands.h"
#include "apps/cli/options.h"
#include "apps/cli/scene_setup.h"
#include "core/intersect.h"
#include "core/renderer.h"
#include "core/scene.h"
#include "io/gltf_loader.h"
#include "spectral/rgb2spec.h"

namespace terrell::cli {

const char* const kBenchHelp =
    "usage: terrell bench SCENE.gltf|.glb [options]\n"
    "\n"
    "Traces the same primary rays three ways in one run and prints throughput and ratios:\n"
    "  embree   bare rtcIntersect1 on each velocity group's scene (world-frame rays)\n"
    "  cone     terrell's light-cone query (physics.md 4.1): boost, intersect, map back\n"
    "  path     full spectral path tracing (NEE, MIS, all bounces) of the same pixels\n"
    "Each timing is the best of --repeat runs, interleaved so drift hits all alike.\n"
    "\n"
    "  --width W --height H   rays = W x H x spp (default 320 x 240)\n"
    "  --spp N                primary rays per pixel (default 4)\n"
    "  --repeat N             runs of each kind (default 3)\n"
    "  --threads N            worker threads (default: all cores)\n"
    "  --camera NAME, --time T, --velocity NAME=bx,by,bz, --max-depth N   as for render\n";

namespace {
double seconds(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

int benchCommand(const std::vector<std::string>& argv) {
    std::string scenePath, cameraName;
    int width = 320, height = 240, spp = 4, repeat = 3, threads = 0;
    double time = 0;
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
        else if (!arg.empty() && arg[0] == '-')
            throw InputError(arg + ": unknown option (see 'terrell help bench')");
        else scenePath = arg;
    }
    if (scenePath.empty()) throw InputError("bench: no scene given (see 'terrell help bench')");
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      size_t(threads));
    preloadRgb2SpecTable();
    SceneDesc desc = loadGltf(scenePath, load);
    CameraDesc camDesc = chooseCamera(desc, cameraName, false);
    Scene scene(std::move(desc));
    Camera camera(camDesc, width, height, time);

    // The same rays for every method, generated once.
    const size_t n = size_t(width) * height * spp;
    std::vector<CameraRay> rays(n);
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
        size_t pixel = i / spp;
        Sampler s(settings.seed, pixel, i % spp);
        rays[i] = camera.generateRay(double(pixel % width) + s.get1D(), double(pixel / width) + s.get1D());
    });

    auto bare = [&]() {
        return tbb::parallel_reduce(
            tbb::blocked_range<size_t>(0, n, 1024), size_t(0),
            [&](const tbb::blocked_range<size_t>& r, size_t hits) {
                for (size_t i = r.begin(); i != r.end(); ++i) {
                    for (const auto& g : scene.groups()) {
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
                }
                return hits;
            },
            std::plus<size_t>());
    };
    VisibilityQuery query(scene, ModelSettings{}, camera.time());
    auto cone = [&]() {
        return tbb::parallel_reduce(
            tbb::blocked_range<size_t>(0, n, 1024), size_t(0),
            [&](const tbb::blocked_range<size_t>& r, size_t hits) {
                for (size_t i = r.begin(); i != r.end(); ++i) {
                    ConeHit h;
                    hits += query.intersect({rays[i].origin, rays[i].direction, -1, {}}, &h);
                }
                return hits;
            },
            std::plus<size_t>());
    };
    settings.spp = spp;
    double tBare = 1e300, tCone = 1e300, tPath = 1e300;
    size_t hitsBare = 0, hitsCone = 0;
    RenderStats pathStats;
    for (int k = 0; k < repeat; ++k) {
        auto t0 = std::chrono::steady_clock::now();
        hitsBare = bare();
        tBare = std::min(tBare, seconds(t0));
        t0 = std::chrono::steady_clock::now();
        hitsCone = cone();
        tCone = std::min(tCone, seconds(t0));
        Film film(width, height, AovSet{});
        t0 = std::chrono::steady_clock::now();
        RenderStats st = render(scene, camera, settings, film);
        double tp = seconds(t0);
        if (tp < tPath) {
            tPath = tp;
            pathStats = st;
        }
    }
    size_t queries = n * scene.groups().size();
    std::printf("scene %s: %zu triangles, %zu velocity group(s), %dx%d x %d spp = %zu primary rays\n",
                scenePath.c_str(), scene.triangleCount(), scene.groups().size(), width, height, spp, n);
    std::printf("%-8s %12s %14s %10s\n", "method", "seconds", "Mrays/s", "vs embree");
    std::printf("%-8s %12.4f %14.2f %10.2f   (%zu hits)\n", "embree", tBare, queries / tBare / 1e6, 1.0,
                hitsBare);
    std::printf("%-8s %12.4f %14.2f %10.2f   (%zu hits)\n", "cone", tCone, queries / tCone / 1e6,
                tCone / tBare, hitsCone);
    std::printf("%-8s %12.4f %14.2f %10.2f   (%.3f M samples/s, %.2f BVH queries per sample)\n",
                "path", tPath, pathStats.rays / tPath / 1e6, tPath / tBare,
                pathStats.cameraSamples / tPath / 1e6,
                double(pathStats.rays) / double(std::max<uint64_t>(1, pathStats.cameraSamples)));
    std::printf("per-query overhead of the light-cone query over bare Embree: %.1f%%\n",
                100.0 * (tCone / tBare - 1.0));
    std::printf("path tracer time per BVH query vs bare Embree per ray: %.2fx\n",
                (tPath / double(pathStats.rays)) / (tBare / double(queries)));
    return 0;
}

}  // namespace terrell::cli
