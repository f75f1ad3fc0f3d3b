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

// A mesh as the renderer uses it, with positions in the frame of its group's BVH (the rest
// frame under the exact model, see Scene) and its rest-frame normals.
struct RestMesh {
    int node = -1;
    int material = -1;
    int group = 0;
    std::vector<float> positions;  // the group's BVH frame
    std::vector<float> normals, tangents, uvs;
    std::vector<uint32_t> indices;
    std::vector<float> faceNormals;  // per triangle, unit, oriented (see triangleNormal)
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

    // Adds a mesh (its positions as the BVH is to hold them) and returns its Embree geometry
    // id; meshOfGeometry() maps the id back to meshIndex.
    unsigned addMesh(RTCDevice device, const std::vector<float>& positions,
                     const std::vector<uint32_t>& indices, int meshIndex);
    void commit();

    const Boost& boost() const { return boost_; }
    RTCScene rtc() const { return scene_; }
    int meshOfGeometry(unsigned geomId) const { return meshIds_[geomId]; }
    // Bounds of everything added, in the BVH's frame.
    const Vec3& boundsMin() const { return lo_; }
    const Vec3& boundsMax() const { return hi_; }
    // Whether the segment o + t d, t in [t0, t1], can meet the bounds (slab test).
    bool segmentMayHit(const Vec3& o, const Vec3& d, double t0, double t1) const;
    // The parameter interval [t0, t1] in which the line o + t d meets the bounds grown by pad.
    bool lineRange(const Vec3& o, const Vec3& d, double pad, double* t0, double* t1) const;

    // Where a node authored with pivot p0 sits in this rest frame, relative to its world-matrix
    // placement (physics.md 2).
    Vec3 restShift(const Vec3& pivot) const;

private:
    Boost boost_;
    RTCScene scene_ = nullptr;
    std::vector<int> meshIds_;
    Vec3 lo_{1e300, 1e300, 1e300}, hi_{-1e300, -1e300, -1e300};
};

}  // namespace terrell
