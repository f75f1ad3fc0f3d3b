// The exact geometry (physics.md 4.1): every group's BVH holds its rest shape; the backward
// light cone of a world ray is a straight line in each rest frame, so one query per group
// finds the hit with the smallest world look-back distance.
//
// Groups a ray cannot meet are not queried. A group whose world-frame shape at t = 0 lies in
// the box B is, at world time t, in B + β t; the backward ray (t₀ − s, o + s d) meets it only
// where o − β t₀ + s (d + β) is in B: a slab test, exact, against a static box with the
// group's own direction. A tree over the groups (group_tree.h) applies it to whole sets of
// groups at once; those that pass are queried in order of entry, each up to the nearest hit
// so far, so a swarm of bodies costs a ray about the bodies on its way. A piece of a world line
// (physics.md 13) is a group with a window of world time, by which the tree culls as well.
#pragma once
#include "core/visibility.h"
#include "core/visibility/group_tree.h"

namespace terrell {

class LightConeVisibility final : public VisibilityStrategy {
public:
    // `view` only tunes the group tree (its nodes' reference times); every view is answered
    // exactly.
    explicit LightConeVisibility(const Scene& scene, const ViewRange& view = {});
    const char* name() const override { return "exact"; }
    bool intersect(const WorldRay& ray, ConeHit* hit, double sMax, double pathLength,
                   SnapshotCoverage* coverage) const override;
    bool occluded(const WorldRay& ray, double sMax, double pathLength) const override;
    bool samplesMovingEmitters() const override { return true; }

private:
    // The ray in group g's rest frame.
    void inRestFrame(const WorldRay& ray, int g, Vec3* origin, FrameChange* fc) const;
    bool windowOnRay(int g, double t, double sMax, double* lo, double* hi) const;

    GroupTree tree_;
    bool staticWorld_ = false;  // one group, at rest: the tree has nothing to cull
};

}  // namespace terrell
