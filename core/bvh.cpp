#include "core/bvh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "core/bvh_pool.h"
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

GroupBvh::GroupBvh(std::shared_ptr<EmbreeDevice> device) : device_(std::move(device)) {
    scene_ = rtcNewScene(device_->handle);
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
    if (k >= meshes_.size() || meshes_[k].vertices * 3 != positions.size() ||
        meshes_[k].triangles * 3 != indices.size())
        return false;
    RTCGeometry geom = rtcGetGeometry(scene_, unsigned(k));
    const void* v = rtcGetGeometryBufferData(geom, RTC_BUFFER_TYPE_VERTEX, 0);
    const void* idx = rtcGetGeometryBufferData(geom, RTC_BUFFER_TYPE_INDEX, 0);
    return std::memcmp(v, positions.data(), positions.size() * sizeof(float)) == 0 &&
           std::memcmp(idx, indices.data(), indices.size() * sizeof(uint32_t)) == 0;
}

void GroupBvh::addMesh(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
                       int meshIndex) {
    RTCGeometry geom = rtcNewGeometry(device_->handle, RTC_GEOMETRY_TYPE_TRIANGLE);
    size_t nv = positions.size() / 3, nt = indices.size() / 3;
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), nt));
    if (!v || !idx) {
        rtcReleaseGeometry(geom);
        throw std::runtime_error("Embree could not allocate a geometry buffer");
    }
    std::memcpy(v, positions.data(), nv * 3 * sizeof(float));
    std::memcpy(idx, indices.data(), nt * 3 * sizeof(uint32_t));
    for (size_t k = 0; k < nv; ++k)
        for (int c = 0; c < 3; ++c) {
            lo_[c] = std::min(lo_[c], double(positions[3 * k + c]));
            hi_[c] = std::max(hi_[c], double(positions[3 * k + c]));
        }
    rtcCommitGeometry(geom);
    unsigned id = rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    if (id >= meshes_.size()) meshes_.resize(id + 1);
    meshes_[id] = {meshIndex, nv, nt};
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
