#include "core/bvh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "core/bvh_pool.h"
#include "core/watertight_triangle.h"
#include "core/scene.h"

namespace terrell {

namespace {
void setRay(RTCRay& r, const Vec3& o, const Vec3& d, double tnear, double tfar) {
    r.org_x = float(o.x);
    r.org_y = float(o.y);
    r.org_z = float(o.z);
    r.dir_x = float(d.x);
    r.dir_y = float(d.y);
    r.dir_z = float(d.z);
    r.tnear = float(tnear);
    r.tfar = std::isfinite(tfar) ? float(tfar) : std::numeric_limits<float>::infinity();
    r.time = 0.0f;
    r.mask = 0xFFFFFFFFu;
    r.id = 0;
    r.flags = 0;
}
}  // namespace

struct BvhTriangles {
    RTCBuffer positions = nullptr, indices = nullptr;
    size_t vertices = 0, count = 0;
    const float* vertex(uint32_t i) const {
        return static_cast<const float*>(rtcGetBufferData(positions)) + 3 * size_t(i);
    }
    const uint32_t* triangle(unsigned prim) const {
        return static_cast<const uint32_t*>(rtcGetBufferData(indices)) + 3 * size_t(prim);
    }
    ~BvhTriangles() {
        if (positions) rtcReleaseBuffer(positions);
        if (indices) rtcReleaseBuffer(indices);
    }
};

namespace {

using Triangles = BvhTriangles;

// A triangle's box, grown by a few of its coordinates' ulps: Embree's traversal of boxes around
// user geometry rounds its slab distances, and a ray that meets a box exactly at its boundary
// (a triangle in a coordinate plane is a flat box; a ray through a shared vertex meets the
// boxes of its fan at their corners) would otherwise be culled before the triangle is tested.
void triangleBounds(const RTCBoundsFunctionArguments* args) {
    const auto* m = static_cast<const Triangles*>(args->geometryUserPtr);
    const uint32_t* t = m->triangle(args->primID);
    const float *a = m->vertex(t[0]), *b = m->vertex(t[1]), *c = m->vertex(t[2]);
    float lo[3], hi[3], size = 0;
    for (int k = 0; k < 3; ++k) {
        lo[k] = std::min({a[k], b[k], c[k]});
        hi[k] = std::max({a[k], b[k], c[k]});
        size = std::max({size, std::fabs(lo[k]), std::fabs(hi[k])});
    }
    const float pad = size * 0x1p-20f + std::numeric_limits<float>::min();
    RTCBounds& box = *args->bounds_o;
    box.lower_x = lo[0] - pad;
    box.lower_y = lo[1] - pad;
    box.lower_z = lo[2] - pad;
    box.upper_x = hi[0] + pad;
    box.upper_y = hi[1] + pad;
    box.upper_z = hi[2] + pad;
}

// Ray i of an Embree ray array of width N against triangle `prim`.
bool hitTriangle(const Triangles& m, unsigned prim, RTCRayN* ray, unsigned N, unsigned i,
                 TriangleHit* hit) {
    const float o[3] = {RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i)};
    const float d[3] = {RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i)};
    const uint32_t* t = m.triangle(prim);
    return intersectWatertight(RayShear(o, d), m.vertex(t[0]), m.vertex(t[1]), m.vertex(t[2]),
                               RTCRayN_tnear(ray, N, i), RTCRayN_tfar(ray, N, i), hit);
}

void intersectTriangle(const RTCIntersectFunctionNArguments* args) {
    const auto& m = *static_cast<const Triangles*>(args->geometryUserPtr);
    RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
    RTCHitN* h = RTCRayHitN_HitN(args->rayhit, args->N);
    for (unsigned i = 0; i < args->N; ++i) {
        TriangleHit hit;
        if (args->valid[i] != -1 || !hitTriangle(m, args->primID, ray, args->N, i, &hit)) continue;
        RTCRayN_tfar(ray, args->N, i) = hit.t;
        RTCHitN_u(h, args->N, i) = hit.b1;
        RTCHitN_v(h, args->N, i) = hit.b2;
        RTCHitN_primID(h, args->N, i) = args->primID;
        RTCHitN_geomID(h, args->N, i) = args->geomID;
        RTCHitN_instID(h, args->N, i, 0) = args->context->instID[0];
    }
}

void occludedTriangle(const RTCOccludedFunctionNArguments* args) {
    const auto& m = *static_cast<const Triangles*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
        TriangleHit hit;
        if (args->valid[i] == -1 && hitTriangle(m, args->primID, args->ray, args->N, i, &hit))
            RTCRayN_tfar(args->ray, args->N, i) = -std::numeric_limits<float>::infinity();
    }
}

}  // namespace

GroupBvh::GroupBvh(std::shared_ptr<EmbreeDevice> device) : device_(std::move(device)) {
    scene_ = rtcNewScene(device_->handle);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
}

GroupBvh::GroupBvh(GroupBvh&& o) noexcept
    : device_(std::move(o.device_)), scene_(o.scene_), meshes_(std::move(o.meshes_)), lo_(o.lo_),
      hi_(o.hi_) {
    o.scene_ = nullptr;
}

GroupBvh::~GroupBvh() {
    if (scene_) rtcReleaseScene(scene_);
}

GroupBvh GroupBvh::shared(const std::vector<int>& meshIndices) const {
    GroupBvh b(device_, scene_);
    rtcRetainScene(scene_);
    b.meshes_ = meshes_;
    for (size_t k = 0; k < b.meshes_.size() && k < meshIndices.size(); ++k)
        b.meshes_[k].index = meshIndices[k];
    b.lo_ = lo_;
    b.hi_ = hi_;
    return b;
}

bool GroupBvh::holds(size_t k, const std::vector<float>& positions,
                     const std::vector<uint32_t>& indices) const {
    if (k >= meshes_.size() || !meshes_[k].triangles) return false;
    const BvhTriangles& t = *meshes_[k].triangles;
    if (t.vertices * 3 != positions.size() || t.count * 3 != indices.size()) return false;
    return std::memcmp(rtcGetBufferData(t.positions), positions.data(), positions.size() * sizeof(float)) == 0 &&
           std::memcmp(rtcGetBufferData(t.indices), indices.data(), indices.size() * sizeof(uint32_t)) == 0;
}

void GroupBvh::addMesh(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
                       int meshIndex) {
    auto t = std::make_shared<BvhTriangles>();
    t->vertices = positions.size() / 3;
    t->count = indices.size() / 3;
    // Buffers of at least one element: Embree refuses an empty one.
    t->positions = rtcNewBuffer(device_->handle, std::max<size_t>(1, positions.size()) * sizeof(float));
    t->indices = rtcNewBuffer(device_->handle, std::max<size_t>(1, indices.size()) * sizeof(uint32_t));
    if (!t->positions || !t->indices || !rtcGetBufferData(t->positions) || !rtcGetBufferData(t->indices))
        throw std::runtime_error("Embree could not allocate a geometry buffer");
    std::memcpy(rtcGetBufferData(t->positions), positions.data(), positions.size() * sizeof(float));
    std::memcpy(rtcGetBufferData(t->indices), indices.data(), indices.size() * sizeof(uint32_t));
    for (size_t k = 0; k < t->vertices; ++k)
        for (int c = 0; c < 3; ++c) {
            lo_[c] = std::min(lo_[c], double(positions[3 * k + c]));
            hi_[c] = std::max(hi_[c], double(positions[3 * k + c]));
        }
    RTCGeometry geom = rtcNewGeometry(device_->handle, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, unsigned(t->count));
    rtcSetGeometryUserData(geom, const_cast<BvhTriangles*>(t.get()));
    rtcSetGeometryBoundsFunction(geom, triangleBounds, nullptr);
    rtcSetGeometryIntersectFunction(geom, intersectTriangle);
    rtcSetGeometryOccludedFunction(geom, occludedTriangle);
    rtcCommitGeometry(geom);
    unsigned id = rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    if (id >= meshes_.size()) meshes_.resize(id + 1);
    meshes_[id] = {meshIndex, std::move(t)};
}

void GroupBvh::commit() { rtcCommitScene(scene_); }

bool GroupBvh::intersect(const Vec3& o, const Vec3& d, double tnear, double tfar,
                         BvhHit* hit) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    setRay(rh.ray, o, d, tnear, tfar);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    hit->mesh = meshes_[rh.hit.geomID].index;
    hit->prim = int(rh.hit.primID);
    hit->u = rh.hit.u;
    hit->v = rh.hit.v;
    hit->sigma = rh.ray.tfar;
    return true;
}

bool GroupBvh::occluded(const Vec3& o, const Vec3& d, double tnear, double tfar) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r;
    setRay(r, o, d, tnear, tfar);
    rtcOccluded1(scene_, &ctx, &r);
    return r.tfar < 0;
}

bool GroupBvh::segmentMayHit(const Vec3& o, const Vec3& d, double t0, double t1) const {
    double a, b;
    return lineRange(o, d, 0.0, &a, &b) && std::max(a, t0) <= std::min(b, t1);
}

bool GroupBvh::lineRange(const Vec3& o, const Vec3& d, double pad, double* t0, double* t1) const {
    double a0 = -std::numeric_limits<double>::infinity(), a1 = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 3; ++c) {
        double lo = lo_[c] - pad, hi = hi_[c] + pad;
        if (d[c] == 0) {
            if (o[c] < lo || o[c] > hi) return false;
            continue;
        }
        double a = (lo - o[c]) / d[c], b = (hi - o[c]) / d[c];
        if (a > b) std::swap(a, b);
        a0 = std::max(a0, a);
        a1 = std::min(a1, b);
        if (a0 > a1) return false;
    }
    *t0 = a0;
    *t1 = a1;
    return true;
}

std::vector<GroupBvh> buildGroupBvhs(const Scene& scene, const PlaceVertex& place) {
    std::vector<GroupBvh> bvhs;
    bvhs.reserve(scene.groups().size());
    BvhPool* pool = scene.bvhPool();
    for (const VelocityGroup& group : scene.groups()) {
        // The triangles the group's BVH is to hold, placed once, so that a pooled BVH holding
        // the same ones can be recognised before anything is built.
        std::vector<std::vector<float>> placed(place ? group.meshes().size() : 0);
        std::vector<BvhPool::Triangles> meshes;
        for (size_t k = 0; k < group.meshes().size(); ++k) {
            const RestMesh& m = scene.meshes()[group.meshes()[k]];
            if (place) {
                placed[k].resize(m.positions.size());
                for (size_t i = 0; i + 2 < m.positions.size(); i += 3) {
                    Vec3 p = place(m, {m.positions[i], m.positions[i + 1], m.positions[i + 2]});
                    for (int c = 0; c < 3; ++c) placed[k][i + c] = float(p[c]);
                }
            }
            meshes.push_back({place ? &placed[k] : &m.positions, &m.indices});
        }
        if (pool)
            if (std::optional<GroupBvh> same = pool->find(meshes, group.meshes())) {
                bvhs.push_back(std::move(*same));
                continue;
            }
        bvhs.emplace_back(scene.sharedDevice());
        for (size_t k = 0; k < meshes.size(); ++k) {
            try {
                bvhs.back().addMesh(*meshes[k].positions, *meshes[k].indices, group.meshes()[k]);
            } catch (const std::runtime_error&) {
                scene.checkBuild();  // a refused allocation is the memory limit's to report
                throw;
            }
            scene.checkBuild();
        }
        bvhs.back().commit();
        scene.checkBuild();
        if (pool) pool->add(bvhs.back().shared(group.meshes()));
    }
    return bvhs;
}

}  // namespace terrell
