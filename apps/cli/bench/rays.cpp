// terrell bench, traversal: the same rays traced by bare rtcIntersect1 and by terrell's
// visibility query (docs/physics.md 4.1: boost into each group, intersect, map back), so the
// ratio is what the query adds to Embree's traversal.
//
// Two sets of rays: the camera's primary rays, and secondary rays. The secondary rays are
// GENERATED, not recorded from the path tracer (the integrator has no hook to record its rays,
// and the bench does not change the integrator): from every primary hit of the scene at rest,
// up to kBounces diffuse bounces, each a cosine-weighted direction about the geometric normal
// on the side the ray arrived from, spawned off the surface by the strategy's own spawn (the
// offset the path tracer uses). They are incoherent like the path tracer's diffuse bounces;
// glossy and specular bounces, which would be more coherent, are not represented.
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>

#include "apps/cli/bench/bench.h"
#include "apps/cli/bench/timing.h"
#include "core/bsdf/common.h"
#include "core/sampler.h"
#include "core/scene.h"
#include "core/velocity_group.h"
#include "core/visibility.h"

namespace terrell::cli {

namespace {

constexpr int kBounces = 3;

// A uniform number in [0, 1) from (ray, bounce, dimension): the generated rays depend on
// nothing but their index, whatever the thread count.
double hashUniform(uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    x ^= x >> 31;
    return double(x >> 11) * 0x1.0p-53;
}

// The ray where Embree sees it: a ray leaving a surface starts at its offset position in the
// BVH (the world at rest), a camera ray at its world origin.
RTCRayHit embreeRay(const WorldRay& w) {
    RTCRayHit rh;
    const Vec3& o = w.originGroup >= 0 ? w.originBvh : w.origin.x;
    rh.ray.org_x = float(o.x);
    rh.ray.org_y = float(o.y);
    rh.ray.org_z = float(o.z);
    rh.ray.dir_x = float(w.direction.x);
    rh.ray.dir_y = float(w.direction.y);
    rh.ray.dir_z = float(w.direction.z);
    rh.ray.tnear = 0;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.flags = 0;
    rh.ray.time = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

// Every ray against every one of the Embree scenes by bare rtcIntersect1; the hits.
size_t traceEach(const std::vector<RTCScene>& scenes, const std::vector<WorldRay>& rays) {
    return tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, rays.size(), 1024), size_t(0),
        [&](const tbb::blocked_range<size_t>& r, size_t hits) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            for (size_t i = r.begin(); i != r.end(); ++i)
                for (RTCScene s : scenes) {
                    RTCRayHit rh = embreeRay(rays[i]);
                    rtcIntersect1(s, &ctx, &rh);
                    hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                }
            return hits;
        },
        std::plus<size_t>());
}

size_t bareTrace(const Model& model, const std::vector<WorldRay>& rays) {
    std::vector<RTCScene> scenes;
    for (const GroupBvh& g : model.visibility->bvhs()) scenes.push_back(g.rtc());
    return traceEach(scenes, rays);
}

// The same rays as bareTrace, eight at a time in the order given (consecutive samples of
// neighbouring pixels for the primary rays), in one rtcIntersect8 per group and packet, with the
// context marked coherent: what packets of camera rays would buy the render.
size_t bareTracePackets(const Model& model, const std::vector<WorldRay>& rays) {
    const size_t packets = (rays.size() + 7) / 8;
    return tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, packets, 128), size_t(0),
        [&](const tbb::blocked_range<size_t>& r, size_t hits) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
            for (size_t p = r.begin(); p != r.end(); ++p)
                for (const GroupBvh& g : model.visibility->bvhs()) {
                    alignas(32) int valid[8];
                    alignas(32) RTCRayHit8 rh;
                    for (int k = 0; k < 8; ++k) {
                        const size_t i = 8 * p + k;
                        valid[k] = i < rays.size() ? -1 : 0;
                        const RTCRayHit one = embreeRay(rays[i < rays.size() ? i : 8 * p]);
                        rh.ray.org_x[k] = one.ray.org_x;
                        rh.ray.org_y[k] = one.ray.org_y;
                        rh.ray.org_z[k] = one.ray.org_z;
                        rh.ray.dir_x[k] = one.ray.dir_x;
                        rh.ray.dir_y[k] = one.ray.dir_y;
                        rh.ray.dir_z[k] = one.ray.dir_z;
                        rh.ray.tnear[k] = one.ray.tnear;
                        rh.ray.tfar[k] = one.ray.tfar;
                        rh.ray.mask[k] = one.ray.mask;
                        rh.ray.flags[k] = one.ray.flags;
                        rh.ray.time[k] = one.ray.time;
                        rh.ray.id[k] = unsigned(k);
                        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
                    }
                    rtcIntersect8(valid, g.rtc(), &ctx, &rh);
                    for (int k = 0; k < 8; ++k)
                        hits += valid[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
                }
            return hits;
        },
        std::plus<size_t>());
}

size_t queryTrace(const Model& model, const std::vector<WorldRay>& rays) {
    const VisibilityStrategy& query = *model.visibility;
    return tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, rays.size(), 1024), size_t(0),
        [&](const tbb::blocked_range<size_t>& r, size_t hits) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                ConeHit h;
                hits += query.intersect(rays[i], &h);
            }
            return hits;
        },
        std::plus<size_t>());
}

}  // namespace

std::vector<WorldRay> primaryRays(const Camera& camera, int width, int height, int spp, uint64_t seed) {
    const size_t n = size_t(width) * height * spp;
    std::vector<WorldRay> rays(n);
    const SamplerKeys keys(seed);
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
        const int x = int(i / spp % width), y = int(i / spp / width);
        Vec2 u = Sampler(keys, x, y, int(i % spp)).getPixel2D();
        CameraRay c = camera.generateRay(x + u.x, y + u.y);
        rays[i] = {c.origin, c.direction, -1, {}, 0};
    });
    return rays;
}

std::vector<WorldRay> secondaryRays(const Model& still, const std::vector<WorldRay>& primary) {
    const VisibilityStrategy& query = *still.visibility;
    // Each primary ray's bounces are written to its own kBounces slots; escaped paths leave
    // their slots empty (direction zero), dropped after.
    std::vector<WorldRay> slots(primary.size() * kBounces);
    tbb::parallel_for(size_t(0), primary.size(), [&](size_t i) {
        WorldRay ray = primary[i];
        for (int b = 0; b < kBounces; ++b) {
            ConeHit hit;
            if (!query.intersect(ray, &hit)) break;
            const RestFrameHit h = query.restFrameHit(ray, hit, 0);
            const Vec3 n = h.arrivedOnFront() ? h.ngBvh : -h.ngBvh;
            const uint64_t key = (uint64_t(i) * kBounces + b) * 2;
            const Vec3 d = Frame(n).toWorld(sampleCosineHemisphere(hashUniform(key), hashUniform(key + 1)));
            ray = query.spawn(h, d, query.bvhLook(h.group, d));
            slots[i * kBounces + b] = ray;
        }
    });
    std::vector<WorldRay> rays;
    rays.reserve(slots.size());
    for (const WorldRay& r : slots)
        if (r.direction.x != 0 || r.direction.y != 0 || r.direction.z != 0) rays.push_back(r);
    return rays;
}

namespace {

// Two ways, `a` and `b`, of tracing the same rays, timed interleaved: a row of the traversal
// table, and each way's fields under its name (a_hits, a_seconds, ..., b_vs_a_time).
nlohmann::json compareTraces(const std::string& what, const Model& model,
                             const std::vector<WorldRay>& rays, int repeat, const std::string& a,
                             const std::function<size_t()>& traceA, const std::string& b,
                             const std::function<size_t()>& traceB) {
    Interleaved runs;
    size_t hitsA = 0, hitsB = 0;
    const int runA = runs.add([&] { hitsA = traceA(); });
    const int runB = runs.add([&] { hitsB = traceB(); });
    runs.run(repeat);
    const double queries = double(rays.size()) * double(model.visibility->bvhs().size());
    const double tA = runs.median(runA), tB = runs.median(runB);
    std::printf("  %-34s %10zu %9.4f %9.4f %9.2f %9.2f %7.2f\n", what.c_str(), rays.size(), tA, tB,
                queries / tA / 1e6, queries / tB / 1e6, tB / tA);
    return {{"rays", rays.size()},
            {"bvh_queries", queries},
            {a + "_hits", hitsA},
            {b + "_hits", hitsB},
            {a + "_seconds", tA},
            {b + "_seconds", tB},
            {a + "_mqueries_per_s", queries / tA / 1e6},
            {b + "_mqueries_per_s", queries / tB / 1e6},
            {b + "_vs_" + a + "_time", tB / tA}};
}

}  // namespace

nlohmann::json benchRays(const std::string& what, const Model& model, const std::vector<WorldRay>& rays,
                         int repeat) {
    return compareTraces(what, model, rays, repeat, "bare", [&] { return bareTrace(model, rays); },
                         "query", [&] { return queryTrace(model, rays); });
}

nlohmann::json benchPackets(const Model& model, const std::vector<WorldRay>& rays, int repeat) {
    return compareTraces("primary, at rest: 8-ray packets", model, rays, repeat, "single",
                         [&] { return bareTrace(model, rays); }, "packet",
                         [&] { return bareTracePackets(model, rays); });
}

// What watertightness costs (core/watertight_triangle.h): the same rays against the same
// triangles as Embree's own triangle geometry (its default, non-robust mode, as terrell used
// before) and as terrell's BVHs hold them (robust traversal, the watertight test as user
// geometry), each by bare rtcIntersect1. `still`'s groups rest, so its BVHs hold the rest
// shapes, which the Embree scenes here copy.
nlohmann::json benchWatertight(const std::string& what, const Model& still, const std::vector<WorldRay>& rays,
                               int repeat) {
    const Scene& scene = still.visibility->scene();
    RTCDevice device = rtcNewDevice(nullptr);
    std::vector<RTCScene> native;
    for (const VelocityGroup& group : scene.groups()) {
        RTCScene s = rtcNewScene(device);
        rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
        for (int mesh : group.meshes()) {
            const RestMesh& m = scene.meshes()[size_t(mesh)];
            // Buffers Embree allocates, which it pads for its 16-byte vertex loads.
            RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
            void* v = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                              m.positions.size() / 3);
            void* t = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t),
                                              m.indices.size() / 3);
            std::memcpy(v, m.positions.data(), m.positions.size() * sizeof(float));
            std::memcpy(t, m.indices.data(), m.indices.size() * sizeof(uint32_t));
            rtcCommitGeometry(g);
            rtcAttachGeometry(s, g);
            rtcReleaseGeometry(g);
        }
        rtcCommitScene(s);
        native.push_back(s);
    }
    nlohmann::json row = compareTraces(what, still, rays, repeat, "embree_triangles",
                                       [&] { return traceEach(native, rays); },
                                       "watertight", [&] { return bareTrace(still, rays); });
    for (RTCScene s : native) rtcReleaseScene(s);
    rtcReleaseDevice(device);
    return row;
}

void printRaysHeader(int repeat) {
    std::printf("traversal (median of %d)          rays     bare s   query s  bare M/s query M/s   ratio\n",
                repeat);
}

}  // namespace terrell::cli
