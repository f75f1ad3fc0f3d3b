#include "core/visibility/light_cone.h"

#include "core/scene.h"

namespace terrell {

LightConeVisibility::LightConeVisibility(const Scene& scene) : VisibilityStrategy(scene) {
    bvhs_ = buildGroupBvhs(scene, nullptr);  // the rest shapes as the scene keeps them
}

void LightConeVisibility::inRestFrame(const WorldRay& ray, int g, Vec3* origin,
                                      FrameChange* fc) const {
    const Boost& boost = scene_.groups()[g].boost();
    *fc = boost.lookToRest(ray.direction);  // the identity for a group at rest, at no cost
    *origin = g == ray.originGroup ? ray.originBvh : boost.toRest(ray.origin).x;
}

Vec3 LightConeVisibility::bvhLook(int group, const Vec3& worldLook) const {
    return scene_.groups()[group].boost().lookToRest(worldLook).direction;
}

bool LightConeVisibility::intersect(const WorldRay& ray, ConeHit* hit, double sMax, double,
                                    SnapshotCoverage*) const {
    bool found = false;
    double best = sMax;
    for (int g = 0; g < int(bvhs_.size()); ++g) {
        Vec3 o;
        FrameChange fc;
        inRestFrame(ray, g, &o, &fc);
        found |= nearestInGroup(g, o, fc, 0.0, &best, hit);
    }
    return found;
}

bool LightConeVisibility::occluded(const WorldRay& ray, double sMax, double) const {
    for (int g = 0; g < int(bvhs_.size()); ++g) {
        Vec3 o;
        FrameChange fc;
        inRestFrame(ray, g, &o, &fc);
        if (bvhs_[g].occluded(o, fc.direction, 0.0, sMax * fc.rho)) return true;
    }
    return false;
}

}  // namespace terrell
