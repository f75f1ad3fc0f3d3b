// The exact geometry (physics.md 4.1): every group's BVH holds its rest shape; the backward
// light cone of a world ray is a straight line in each rest frame, so one query per group
// finds the hit with the smallest world look-back distance.
#pragma once
#include "core/visibility.h"

namespace terrell {

class LightConeVisibility final : public VisibilityStrategy {
public:
    explicit LightConeVisibility(const Scene& scene);
    const char* name() const override { return "exact"; }
    bool intersect(const WorldRay& ray, ConeHit* hit, double sMax, double pathLength,
                   SnapshotCoverage* coverage) const override;
    bool occluded(const WorldRay& ray, double sMax, double pathLength) const override;
    bool samplesMovingEmitters() const override { return true; }
    Vec3 bvhLook(int group, const Vec3& worldLook) const override;

private:
    Vec3 bvhPoint(const RestMesh&, const Vec3& rest) const override { return rest; }
    Vec3 bvhNormal(int, const Vec3& restNormal) const override { return restNormal; }
    // The ray in group g's rest frame.
    void inRestFrame(const WorldRay& ray, int g, Vec3* origin, FrameChange* fc) const;
};

}  // namespace terrell
