// One Embree scene holding a velocity group's meshes as one visibility strategy places them
// (rest shapes, contracted world shapes or authored ones, core/visibility.h). Queries take
// double-precision rays and a (tnear, tfar] range in the BVH's own frame. Embree builds and
// traverses the BVH (robust mode: its box tests never cull a box the ray touches); the
// triangles are its user geometry, tested by our watertight test, since Embree's own lets
// rays through the shared edges and vertices of closed meshes (core/watertight_triangle.h).
#pragma once
#include <embree3/rtcore.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/vecmath.h"

namespace terrell {

class Scene;
struct EmbreeDevice;
struct RestMesh;
// A mesh's triangles as a BVH holds them, in buffers Embree allocates (so that its memory
// monitor counts them) and the watertight test reads; shared by every GroupBvh that shares the
// Embree scene (core/bvh.cpp).
struct BvhTriangles;

// A closest hit in a BVH's frame.
struct BvhHit {
    int mesh = -1, prim = -1;
    double u = 0, v = 0;  // barycentrics of vertices 1 and 2
    double sigma = 0;     // distance along the query direction
};

class GroupBvh {
public:
    explicit GroupBvh(std::shared_ptr<EmbreeDevice> device);
    GroupBvh(GroupBvh&& o) noexcept;
    GroupBvh(const GroupBvh&) = delete;
    ~GroupBvh();

    // Adds a mesh with its positions as the BVH is to hold them; meshIndex is what hits report.
    void addMesh(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
                 int meshIndex);
    void commit();
    // This BVH again, not copied, its k-th mesh added reported as meshIndices[k].
    GroupBvh shared(const std::vector<int>& meshIndices) const;
    size_t meshCount() const { return meshes_.size(); }
    // Whether the k-th mesh added holds exactly these positions and triangles.
    bool holds(size_t k, const std::vector<float>& positions,
               const std::vector<uint32_t>& indices) const;

    bool intersect(const Vec3& o, const Vec3& d, double tnear, double tfar, BvhHit* hit) const;
    bool occluded(const Vec3& o, const Vec3& d, double tnear, double tfar) const;
    RTCScene rtc() const { return scene_; }

    // Bounds of everything added, in the BVH's frame.
    const Vec3& boundsMin() const { return lo_; }
    const Vec3& boundsMax() const { return hi_; }
    // Whether the segment o + t d, t in [t0, t1], can meet the bounds (slab test).
    bool segmentMayHit(const Vec3& o, const Vec3& d, double t0, double t1) const;
    // The parameter interval [t0, t1] in which the line o + t d meets the bounds grown by pad.
    bool lineRange(const Vec3& o, const Vec3& d, double pad, double* t0, double* t1) const;

private:
    GroupBvh(std::shared_ptr<EmbreeDevice> device, RTCScene scene)
        : device_(std::move(device)), scene_(scene) {}
    struct Mesh {
        int index = -1;  // what hits report
        std::shared_ptr<const BvhTriangles> triangles;
    };
    std::shared_ptr<EmbreeDevice> device_;  // its callbacks run until the scene is released
    RTCScene scene_ = nullptr;
    std::vector<Mesh> meshes_;  // by Embree geometry id
    Vec3 lo_{1e300, 1e300, 1e300}, hi_{-1e300, -1e300, -1e300};
};

// One BVH per velocity group of the scene, each mesh's rest-coordinate vertices mapped by
// `place` (identity for the rest shapes); a BVH of the scene's pool holding exactly those
// triangles is reused instead (core/bvh_pool.h). Throws what the scene's build monitor records
// (the memory limit, Embree errors).
using PlaceVertex = std::function<Vec3(const RestMesh&, const Vec3& rest)>;
std::vector<GroupBvh> buildGroupBvhs(const Scene& scene, const PlaceVertex& place);

}  // namespace terrell
