#include "core/bvh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "core/bvh_pool.h"
#include "core/scene.h"
#include "core/watertight_triangle.h"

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

// The triangles in packets of four consecutive ones (a mesh's neighbours, mostly), one Embree
// user primitive each: one callback and one SIMD test per four triangles
// (core/watertight_triangle.h), each packet's corners side by side, so the test reads one
// place instead of an index and three vertices each (the vertex loads were the scalar test's
// hottest instructions).
struct BvhTriangles {
    RTCBuffer buffer = nullptr;
    // The buffer's data, asked of Embree once: a call into its library per packet tested was
    // 3 % of a path.
    const TrianglePacket* data = nullptr;
    size_t vertices = 0, count = 0;
    size_t packets() const { return (count + 3) / 4; }
    const TrianglePacket& packet(unsigned k) const { return data[k]; }
    int lanes(unsigned k) const { return int(std::min<size_t>(4, count - 4 * size_t(k))); }
    ~BvhTriangles() {
        if (buffer) rtcReleaseBuffer(buffer);
    }
};

namespace {

// A packet's box, grown by a few of its coordinates' ulps: Embree's traversal of boxes around
// user geometry rounds its slab distances, and a ray that meets a box exactly at its boundary
// (a triangle in a coordinate plane is a flat box; a ray through a shared vertex meets the
// boxes of its fan at their corners) would otherwise be culled before the triangle is tested.
void triangleBounds(const RTCBoundsFunctionArguments* args) {
    const auto* m = static_cast<const BvhTriangles*>(args->geometryUserPtr);
    const TrianglePacket& p = m->packet(args->primID);
    const int lanes = m->lanes(args->primID);
    float lo[3], hi[3], size = 0;
    for (int c = 0; c < 3; ++c) {
        lo[c] = hi[c] = p.v[c][0];
        for (int j = 0; j < lanes; ++j)
            for (int k = 0; k < 3; ++k) {
                lo[c] = std::min(lo[c], p.v[3 * k + c][j]);
                hi[c] = std::max(hi[c], p.v[3 * k + c][j]);
            }
        size = std::max({size, std::fabs(lo[c]), std::fabs(hi[c])});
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

// Ray i of an Embree ray array of width N against packet `k`: the lane it meets nearest, or −1.
int hitPacket(const BvhTriangles& m, unsigned k, RTCRayN* ray, unsigned N, unsigned i, TriangleHit* hit) {
    const float o[3] = {RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i)};
    const float d[3] = {RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i)};
    return intersectWatertight4(RayShear(o, d), m.packet(k), m.lanes(k), RTCRayN_tnear(ray, N, i),
                                RTCRayN_tfar(ray, N, i), hit);
}

void intersectTriangle(const RTCIntersectFunctionNArguments* args) {
    const auto& m = *static_cast<const BvhTriangles*>(args->geometryUserPtr);
    RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
    RTCHitN* h = RTCRayHitN_HitN(args->rayhit, args->N);
    for (unsigned i = 0; i < args->N; ++i) {
        TriangleHit hit;
        if (args->valid[i] != -1) continue;
        const int lane = hitPacket(m, args->primID, ray, args->N, i, &hit);
        if (lane < 0) continue;
        RTCRayN_tfar(ray, args->N, i) = hit.t;
        RTCHitN_u(h, args->N, i) = hit.b1;
        RTCHitN_v(h, args->N, i) = hit.b2;
        RTCHitN_primID(h, args->N, i) = 4 * args->primID + unsigned(lane);
        // Embree's contract: the unnormalised geometric normal (v1 − v0) × (v2 − v0).
        float v0[3], v1[3], v2[3];
        const TrianglePacket& p = m.packet(args->primID);
        p.corner(lane, 0, v0), p.corner(lane, 1, v1), p.corner(lane, 2, v2);
        const float e1[3] = {v1[0] - v0[0], v1[1] - v0[1], v1[2] - v0[2]};
        const float e2[3] = {v2[0] - v0[0], v2[1] - v0[1], v2[2] - v0[2]};
        RTCHitN_Ng_x(h, args->N, i) = e1[1] * e2[2] - e1[2] * e2[1];
        RTCHitN_Ng_y(h, args->N, i) = e1[2] * e2[0] - e1[0] * e2[2];
        RTCHitN_Ng_z(h, args->N, i) = e1[0] * e2[1] - e1[1] * e2[0];
        RTCHitN_geomID(h, args->N, i) = args->geomID;
        RTCHitN_instID(h, args->N, i, 0) = args->context->instID[0];
    }
}

void occludedTriangle(const RTCOccludedFunctionNArguments* args) {
    const auto& m = *static_cast<const BvhTriangles*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
        TriangleHit hit;
        if (args->valid[i] == -1 && hitPacket(m, args->primID, args->ray, args->N, i, &hit) >= 0)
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
    for (size_t i = 0; i < t.count; ++i)
        for (int k = 0; k < 3; ++k) {
            if (indices[3 * i + k] >= t.vertices) return false;
            float corner[3];
            t.packet(unsigned(i / 4)).corner(int(i % 4), k, corner);
            if (std::memcmp(corner, &positions[3 * size_t(indices[3 * i + k])], sizeof corner) != 0) return false;
        }
    return true;
}

void GroupBvh::addMesh(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
                       int meshIndex) {
    auto t = std::make_shared<BvhTriangles>();
    t->vertices = positions.size() / 3;
    t->count = indices.size() / 3;
    // A buffer of at least one packet (Embree refuses an empty one), 16-byte aligned as
    // Embree allocates; unused lanes repeat the packet's first triangle.
    t->buffer = rtcNewBuffer(device_->handle, std::max<size_t>(1, t->packets()) * sizeof(TrianglePacket));
    if (!t->buffer || !rtcGetBufferData(t->buffer))
        throw std::runtime_error("Embree could not allocate a geometry buffer");
    auto* packets = static_cast<TrianglePacket*>(rtcGetBufferData(t->buffer));
    t->data = packets;
    for (size_t i = 0; i < 4 * t->packets(); ++i) {
        const size_t tri = i < t->count ? i : 4 * (i / 4);
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = indices[3 * tri + k];
            if (v >= t->vertices) throw std::runtime_error("a triangle index past the mesh's vertices");
            for (int c = 0; c < 3; ++c) packets[i / 4].v[3 * k + c][i % 4] = positions[3 * size_t(v) + c];
        }
    }
    for (size_t k = 0; k < t->vertices; ++k)
        for (int c = 0; c < 3; ++c) {
            lo_[c] = std::min(lo_[c], double(positions[3 * k + c]));
            hi_[c] = std::max(hi_[c], double(positions[3 * k + c]));
        }
    RTCGeometry geom = rtcNewGeometry(device_->handle, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, unsigned(t->packets()));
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
