// The paper's geometry (physics.md 5, Sfarti 2009 sections 2–3): snapshot fusion. Moving
// groups are placed, Lorentz-contracted about their pivots, at the slice times t_j = t_c − jδ;
// a hit on slice j counts only when the cumulative light path S from the camera satisfies
// |S − jδ| < ε (sfarti2009::acceptSlice); the nearest accepted hit wins.
#pragma once
#include "core/visibility/placed.h"

namespace terrell {

class SnapshotVisibility final : public VisibilityStrategy {
public:
    SnapshotVisibility(const Scene& scene, const ModelSettings& model, const ViewRange& view);
    const char* name() const override { return "snapshot"; }
    bool intersect(const WorldRay& ray, ConeHit* hit, double sMax, double pathLength,
                   SnapshotCoverage* coverage) const override;
    bool occluded(const WorldRay& ray, double sMax, double pathLength) const override;
    const SnapshotParameters* snapshots() const override { return &params_; }

private:
    Vec3 bvhPoint(const RestMesh& m, const Vec3& rest) const override { return shape_.point(m, rest); }
    Vec3 bvhNormal(int g, const Vec3& n) const override { return shape_.normal(g, n); }

    // Calls visit(j, origin, tnear, tfar, placement) for each snapshot of moving group g whose
    // window can hold a hit nearer than `limit` (re-read each step: intersect lowers it), or
    // every window when pastLimit; visit returns true to stop.
    template <class Visit>
    void forEachSnapshot(const WorldRay& ray, int g, double pathLength, const double& limit,
                         bool pastLimit, Visit visit) const;
    // Snapshot indices [jLo, jHi] whose window can meet group g's bounds; false if none.
    bool sliceRange(const WorldRay& ray, int g, double pathLength, int* jLo, int* jHi) const;
    // Whether the exact model's nearest hit (s < sMax) is on a moving body: what the snapshots
    // should have shown, for the share of pixels that lost their hit (holes).
    bool exactHitMoves(const WorldRay& ray, double sMax) const;

    WorldShape shape_;
    SnapshotParameters params_;
};

// The largest world look-back s at which the backward light cone from the camera events of
// `view` can meet a body bounded at t = 0 by the sphere (centre, radius) moving with β. At
// look-back s the past light cone is the sphere of radius s about the camera, the body a ball
// of radius r about centre + β (t_c − s); they can meet only while |A + s β| ≥ s − r with
// A = camera − centre − β t_c, whose largest root bounds s (physics.md 5: snapshot reach is
// measured from the camera event). For β = 0 it is |A| + r, the far side of the body.
double lookBackReach(const Vec3& centre, double radius, const Boost& boost, const ViewRange& view);

}  // namespace terrell
