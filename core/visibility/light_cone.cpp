#include "core/visibility/light_cone.h"

#include <algorithm>
#include <limits>

#include "core/scene.h"

namespace terrell {

LightConeVisibility::LightConeVisibility(const Scene& scene, const ViewRange& view)
    : VisibilityStrategy(scene, true) {
    bvhs_ = buildGroupBvhs(scene, nullptr);  // the rest shapes as the scene keeps them
    // World bounds at t = 0 of each group: its rest coordinates ξ are those of the boost about
    // the world origin event, so the world shape at t = 0 is ξ⊥ + ξ∥/γ (velocity_group.h).
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<GroupTree::Group> groups;
    for (const VelocityGroup& vg : scene.groups()) {
        const Boost& b = vg.boost();
        GroupTree::Group g{Vec3(inf, inf, inf), Vec3(-inf, -inf, -inf), b.beta(),
                           vg.windowBegin(), vg.windowEnd()};
        Vec3 u = b.isIdentity() ? Vec3() : b.beta() / length(b.beta());
        double squeeze = b.isIdentity() ? 0.0 : 1 - 1 / b.gamma();
        for (int mi : vg.meshes()) {
            const RestMesh& m = scene.meshes()[mi];
            for (size_t k = 0; k + 2 < m.positions.size(); k += 3) {
                Vec3 xi(m.positions[k], m.positions[k + 1], m.positions[k + 2]);
                Vec3 x = xi - u * (dot(u, xi) * squeeze);
                for (int c = 0; c < 3; ++c) {
                    g.lo[c] = std::min(g.lo[c], x[c]);
                    g.hi[c] = std::max(g.hi[c], x[c]);
                }
            }
        }
        // Padded for the float vertices the BVH holds and the rounding of the contraction.
        double pad = 1e-5 * (1 + std::max({g.hi.x - g.lo.x, g.hi.y - g.lo.y, g.hi.z - g.lo.z,
                                          std::abs(g.lo.x), std::abs(g.hi.x), std::abs(g.lo.y),
                                          std::abs(g.hi.y), std::abs(g.lo.z), std::abs(g.hi.z)}));
        g.lo -= Vec3(pad, pad, pad);
        g.hi += Vec3(pad, pad, pad);
        groups.push_back(g);
    }
    // The eye only tunes the tree (each node's reference time); every ray is answered exactly.
    tree_ = GroupTree(std::move(groups), view.camera, 0.5 * (view.tMin + view.tMax));
    staticWorld_ = scene.groups().size() == 1 && !scene.groups()[0].isMoving() && !scene.groups()[0].windowed();
}

// A piece of a world line exists for emission times t − s in its window [begin, end) (physics.md
// 13): the look-back distances s ∈ (t − end, t − begin], clipped to [0, sMax]. The window is an
// interval of the ray's own parameter, so traversal needs no filter.
bool LightConeVisibility::windowOnRay(int g, double t, double sMax, double* lo, double* hi) const {
    const VelocityGroup& vg = scene_.groups()[g];
    *lo = 0;
    *hi = sMax;
    GroupTree::clipToWindow(t, vg.windowBegin(), vg.windowEnd(), lo, hi);
    return *lo < *hi;
}

void LightConeVisibility::inRestFrame(const WorldRay& ray, int g, Vec3* origin,
                                      FrameChange* fc) const {
    if (g == ray.originGroup) {  // the origin's frame, where the ray already is
        *fc = ray.directionBvh;
        *origin = ray.originBvh;
        return;
    }
    const Boost& boost = scene_.groups()[g].boost();
    *fc = boost.lookToRest(ray.direction);  // the identity for a group at rest, at no cost
    *origin = boost.toRest(ray.origin).x;
}

bool LightConeVisibility::intersect(const WorldRay& ray, ConeHit* hit, double sMax, double,
                                    SnapshotCoverage*) const {
    bool found = false;
    double best = sMax;
    // Nothing moves: one BVH in the world frame, which Embree culls as well as the tree would.
    if (staticWorld_)
        return nearestInGroup(0, ray.originGroup == 0 ? ray.originBvh : ray.origin.x,
                              FrameChange{ray.direction, 1.0}, 0.0, &best, hit);
    tree_.traverse(ray.origin.x, ray.direction, ray.origin.t, best, [&](int g, double) {
        double sMin, sMax;
        if (!windowOnRay(g, ray.origin.t, best, &sMin, &sMax)) return false;
        Vec3 o;
        FrameChange fc;
        inRestFrame(ray, g, &o, &fc);
        double nearest = sMax;
        if (nearestInGroup(g, o, fc, 0.0, &nearest, hit, sMin)) {
            best = nearest;
            found = true;
        }
        return false;
    });
    return found;
}

bool LightConeVisibility::occluded(const WorldRay& ray, double sMax, double) const {
    if (staticWorld_)
        return bvhs_[0].occluded(ray.originGroup == 0 ? ray.originBvh : ray.origin.x, ray.direction,
                                 0.0, sMax);
    bool blocked = false;
    tree_.traverse(ray.origin.x, ray.direction, ray.origin.t, sMax, [&](int g, double) {
        double lo, hi;
        if (!windowOnRay(g, ray.origin.t, sMax, &lo, &hi)) return false;
        Vec3 o;
        FrameChange fc;
        inRestFrame(ray, g, &o, &fc);
        return blocked = bvhs_[g].occluded(o, fc.direction, lo * fc.rho, hi * fc.rho);
    });
    return blocked;
}

}  // namespace terrell
