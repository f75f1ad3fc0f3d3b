#include "core/velocity_group.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace terrell {

VelocityGroup::VelocityGroup(RTCDevice device, const Vec3& beta) : boost_(beta) {
    scene_ = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
}

VelocityGroup::VelocityGroup(VelocityGroup&& o) noexcept
    : boost_(o.boost_), scene_(o.scene_), meshIds_(std::move(o.meshIds_)), lo_(o.lo_), hi_(o.hi_) {
    o.scene_ = nullptr;
}

VelocityGroup::~VelocityGroup() {
    if (scene_) rtcReleaseScene(scene_);
}

Vec3 VelocityGroup::restShift(const Vec3& pivot) const {
    if (boost_.isIdentity()) return {};
    double coeff = boost_.gammaMinusOne() / lengthSquared(boost_.beta());
    return boost_.beta() * (coeff * dot(boost_.beta(), pivot));
}

unsigned VelocityGroup::addMesh(RTCDevice device, const std::vector<float>& positions,
                                const std::vector<uint32_t>& indices, int meshIndex) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    size_t nv = positions.size() / 3, nt = indices.size() / 3;
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), nt));
    if (!v || !idx) throw std::runtime_error("Embree could not allocate a geometry buffer");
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
    if (id >= meshIds_.size()) meshIds_.resize(id + 1, -1);
    meshIds_[id] = meshIndex;
    return id;
}

void VelocityGroup::commit() { rtcCommitScene(scene_); }

bool VelocityGroup::segmentMayHit(const Vec3& o, const Vec3& d, double t0, double t1) const {
    double a, b;
    return lineRange(o, d, 0.0, &a, &b) && std::max(a, t0) <= std::min(b, t1);
}

}  // namespace terrell

namespace terrell {

bool VelocityGroup::lineRange(const Vec3& o, const Vec3& d, double pad, double* t0, double* t1) const {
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

}  // namespace terrell
