#include "core/visibility/placed.h"

#include "core/scene.h"
#include "core/sfarti2009.h"

namespace terrell {

Vec3 WorldShape::point(const RestMesh& m, const Vec3& rest) const {
    const VelocityGroup& group = scene_.groups()[m.group];
    if (!group.isMoving()) return rest;
    // The authored point: the rest shape at the body's pivot (physics.md 2).
    Vec3 authored = rest - group.restShift(m.pivot);
    return contracted_ ? sfarti2009::contractAboutPivot(authored, m.pivot, group.boost().beta())
                       : authored;
}

Vec3 WorldShape::normal(int g, const Vec3& n) const {
    return contracted_ ? contractedNormal(n, scene_.groups()[g].boost()) : n;
}

Vec3 WorldShape::origin(const WorldRay& ray, int g, double placement) const {
    const Vec3& beta = scene_.groups()[g].boost().beta();
    if (g == ray.originGroup) return ray.originBvh + beta * (ray.originPlacement - placement);
    return ray.origin.x - beta * placement;
}

PlacedVisibility::PlacedVisibility(const Scene& scene, bool contracted)
    : VisibilityStrategy(scene, false), contracted_(contracted), shape_(scene, contracted) {
    bvhs_ = buildGroupBvhs(scene, [this](const RestMesh& m, const Vec3& p) { return shape_.point(m, p); });
}

bool PlacedVisibility::intersect(const WorldRay& ray, ConeHit* hit, double sMax, double S,
                                 SnapshotCoverage*) const {
    // Every body at the camera time t_c = t + S, whenever the light left it.
    double placement = ray.origin.t + S;
    bool found = false;
    double best = sMax;
    for (int g = 0; g < int(bvhs_.size()); ++g)
        found |= nearestInGroup(g, shape_.origin(ray, g, placement), {ray.direction, 1.0},
                                placement, &best, hit);
    return found;
}

bool PlacedVisibility::occluded(const WorldRay& ray, double sMax, double S) const {
    double placement = ray.origin.t + S;
    for (int g = 0; g < int(bvhs_.size()); ++g)
        if (bvhs_[g].occluded(shape_.origin(ray, g, placement), ray.direction, 0.0, sMax))
            return true;
    return false;
}

}  // namespace terrell
