// One velocity group (physics.md 1): every node sharing one β shares one inertial rest frame
// and one static Embree scene, built once. Rest coordinates are those of the boost about the
// world origin event; a node whose pivot is p0 is placed at its rest position
// v + ((γ−1)/β²)(β·p0)β, i.e. its pivot event (0, p0) boosted (physics.md 2).
#pragma once
#include <embree3/rtcore.h>

#include <vector>

#include "core/lorentz.h"
#include "core/scene_desc.h"

namespace terrell {

// A mesh as the renderer uses it: rest-frame positions of its group.
struct RestMesh {
    int node = -1;
    int material = -1;
    int group = 0;
    std::vector<float> positions;  // rest frame of the group
    std::vector<float> normals, tangents, uvs;
    std::vector<uint32_t> indices;
    int firstLight = -1;  // index of its first triangle light, -1 when not emissive

    int triangleCount() const { return int(indices.size() / 3); }
    Vec3 vertex(uint32_t i) const {
        return {positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]};
    }
};

class VelocityGroup {
public:
    VelocityGroup(RTCDevice device, const Vec3& beta);
    VelocityGroup(VelocityGroup&& o) noexcept;
    VelocityGroup(const VelocityGroup&) = delete;
    ~VelocityGroup();

    // Adds a mesh (world-axis rest shape at its pivot) and returns its rest-frame copy's
    // Embree geometry id, which is also its index in meshIds().
    unsigned addMesh(RTCDevice device, const RestMesh& mesh, int meshIndex);
    void commit();

    const Boost& boost() const { return boost_; }
    RTCScene rtc() const { return scene_; }
    int meshOfGeometry(unsigned geomId) const { return meshIds_[geomId]; }

    // Where a node authored with pivot p0 sits in this rest frame, relative to its world-matrix
    // placement (physics.md 2).
    Vec3 restShift(const Vec3& pivot) const;

private:
    Boost boost_;
    RTCScene scene_ = nullptr;
    std::vector<int> meshIds_;
};

}  // namespace terrell
