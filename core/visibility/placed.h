// The ablation geometries of physics.md 5 without light-travel time: every moving group is seen
// as its world-frame shape at the camera time t_c — Lorentz-contracted about each body's pivot
// (`contracted`) or as authored (`galilean`, no relativity at all). The BVH holds that shape at
// t = 0; placing it at t moves the ray by −β t instead of the body.
#pragma once
#include "core/visibility.h"

namespace terrell {

// A moving group's world-frame shape at t = 0: contracted or authored; shared with snapshot
// fusion, which places the contracted shape at its slice times.
class WorldShape {
public:
    WorldShape(const Scene& scene, bool contracted) : scene_(scene), contracted_(contracted) {}
    Vec3 point(const RestMesh& mesh, const Vec3& rest) const;
    Vec3 normal(int group, const Vec3& restNormal) const;
    // The ray's origin in group g's BVH placed at time `placement`.
    Vec3 origin(const WorldRay& ray, int g, double placement) const;

private:
    const Scene& scene_;
    bool contracted_;
};

class PlacedVisibility final : public VisibilityStrategy {
public:
    PlacedVisibility(const Scene& scene, bool contracted);
    const char* name() const override { return contracted_ ? "contracted" : "galilean"; }
    bool intersect(const WorldRay& ray, ConeHit* hit, double sMax, double pathLength,
                   SnapshotCoverage* coverage) const override;
    bool occluded(const WorldRay& ray, double sMax, double pathLength) const override;

private:
    Vec3 bvhPoint(const RestMesh& m, const Vec3& rest) const override { return shape_.point(m, rest); }
    Vec3 bvhNormal(int g, const Vec3& n) const override { return shape_.normal(g, n); }

    bool contracted_;
    WorldShape shape_;
};

}  // namespace terrell
