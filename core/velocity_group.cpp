#include "core/velocity_group.h"

#include <cstring>
#include <stdexcept>

namespace terrell {

VelocityGroup::VelocityGroup(RTCDevice device, const Vec3& beta) : boost_(beta) {
    scene_ = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
}

VelocityGroup::VelocityGroup(VelocityGroup&& o) noexcept
    : boost_(o.boost_), scene_(o.scene_), meshIds_(std::move(o.meshIds_)) {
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

unsigned VelocityGroup::addMesh(RTCDevice device, const RestMesh& mesh, int meshIndex) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    size_t nv = mesh.positions.size() / 3, nt = mesh.indices.size() / 3;
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), nt));
    if (!v || !idx) throw std::runtime_error("Embree could not allocate a geometry buffer");
    std::memcpy(v, mesh.positions.data(), nv * 3 * sizeof(float));
    std::memcpy(idx, mesh.indices.data(), nt * 3 * sizeof(uint32_t));
    rtcCommitGeometry(geom);
    unsigned id = rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    if (id >= meshIds_.size()) meshIds_.resize(id + 1, -1);
    meshIds_[id] = meshIndex;
    return id;
}

void VelocityGroup::commit() { rtcCommitScene(scene_); }

}  // namespace terrell
