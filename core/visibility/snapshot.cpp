#include "core/visibility/snapshot.h"

#include <algorithm>
#include <cmath>

#include "core/model.h"
#include "core/scene.h"
#include "core/sfarti2009.h"

namespace terrell {

double lookBackReach(const Vec3& centre, double r, const Boost& boost, const ViewRange& view) {
    const Vec3& beta = boost.beta();
    double b = length(beta), oneMinusB2 = 1 / (boost.gamma() * boost.gamma());
    double reach = 0;
    for (double t : {view.tMin, 0.5 * (view.tMin + view.tMax), view.tMax}) {
        Vec3 A = view.camera - centre - beta * t;
        // |A + sβ|² = (s − r)²: (1 − β²) s² − 2 s (r + A·β) + r² − |A|² = 0, with |A| and
        // A·β widened by the camera's aperture.
        double a = length(A) + view.apertureRadius, ab = dot(A, beta) + view.apertureRadius * b;
        double B = r + ab, disc = B * B - oneMinusB2 * (r * r - a * a);
        reach = std::max(reach, (B + std::sqrt(std::max(0.0, disc))) / oneMinusB2);
    }
    return reach;
}

SnapshotVisibility::SnapshotVisibility(const Scene& scene, const ModelSettings& model,
                                       const ViewRange& view)
    : VisibilityStrategy(scene, false), shape_(scene, true) {
    bvhs_ = buildGroupBvhs(scene, [this](const RestMesh& m, const Vec3& p) { return shape_.point(m, p); });
    // Snapshots reach the farthest body a camera ray can meet, plus two crossings of the scene
    // for the bounces after it.
    double extent = 2 * scene.boundsRadius();
    double reach = 0;
    for (const VelocityGroup& g : scene.groups()) {
        Vec3 lo = g.worldMin(), hi = g.worldMax();
        reach = std::max(reach, lookBackReach((lo + hi) * 0.5, 0.5 * length(hi - lo), g.boost(), view));
    }
    params_.reach = reach + 2 * extent;
    params_.sliceDt = model.sliceDt > 0 ? model.sliceDt : extent / 128;
    params_.epsilon = model.epsilon >= 0 ? model.epsilon : params_.sliceDt / 2;
    params_.slices = sfarti2009::sliceCount(params_.reach, params_.sliceDt, model.maxSlices,
                                            &params_.capped);
}

bool SnapshotVisibility::sliceRange(const WorldRay& ray, int g, double S, int* jLo, int* jHi) const {
    // With τ = jδ and s = τ − S + u (|u| < ε) the window's points, in the group's BVH frame,
    // lie on A + τ(β + d) + u d, A = o − β t_c − S d (o the ray's world origin). Only the τ
    // where that line, widened by ε, crosses the group's bounds can hold an accepted hit: one
    // slab test instead of one per snapshot.
    const Vec3& beta = scene_.groups()[g].boost().beta();
    const double delta = params_.sliceDt, eps = params_.epsilon;
    Vec3 o = g == ray.originGroup ? ray.originBvh + beta * ray.originPlacement : ray.origin.x;
    Vec3 A = o - beta * (ray.origin.t + S) - ray.direction * S;
    double t0, t1;
    if (!bvhs_[g].lineRange(A, beta + ray.direction, eps, &t0, &t1)) return false;
    // Clamp in double before converting: the interval may be unbounded.
    double lo = std::max({0.0, std::floor((S - eps) / delta), std::floor(t0 / delta) - 1});
    double hi = std::min(double(params_.slices - 1), std::ceil(t1 / delta) + 1);
    if (!(lo <= hi)) return false;
    *jLo = int(lo);
    *jHi = int(hi);
    return true;
}

template <class Visit>
void SnapshotVisibility::forEachSnapshot(const WorldRay& ray, int g, double S, const double& limit,
                                         bool pastLimit, Visit visit) const {
    // Snapshot j shows the body at t_j = t_c − jδ; each is queried on its window of the ray.
    int jLo, jHi;
    if (!sliceRange(ray, g, S, &jLo, &jHi)) return;
    const double cameraTime = ray.origin.t + S;
    for (int j = jLo; j <= jHi; ++j) {
        auto [lo, hi] = sfarti2009::sliceWindow(S, j, params_.sliceDt, params_.epsilon);
        if (hi <= 0) continue;
        if (lo >= limit && !pastLimit) break;
        double placement = sfarti2009::sliceTime(cameraTime, j, params_.sliceDt);
        Vec3 o = shape_.origin(ray, g, placement);
        double tnear = std::max(0.0, lo), tfar = pastLimit ? hi : std::min(hi, limit);
        if (!bvhs_[g].segmentMayHit(o, ray.direction, tnear, tfar)) continue;
        if (visit(j, o, tnear, tfar, placement)) return;
    }
}

bool SnapshotVisibility::intersect(const WorldRay& ray, ConeHit* hit, double sMax, double S,
                                   SnapshotCoverage* coverage) const {
    bool found = false;
    double best = sMax;
    const FrameChange world{ray.direction, 1.0};
    for (int g = 0; g < int(bvhs_.size()); ++g) {
        if (!scene_.groups()[g].isMoving()) {
            found |= nearestInGroup(g, shape_.origin(ray, g, 0.0), world, 0.0, &best, hit);
            continue;
        }
        // Coverage counts every snapshot with an accepted hit, behind the nearest too.
        forEachSnapshot(ray, g, S, best, coverage != nullptr,
                        [&](int j, const Vec3& o, double tnear, double tfar, double placement) {
                            BvhHit b;
                            if (!bvhs_[g].intersect(o, ray.direction, tnear, tfar, &b)) return false;
                            if (!sfarti2009::acceptSlice(S + b.sigma, j, params_.sliceDt,
                                                         params_.epsilon))
                                return false;
                            if (coverage) ++coverage->acceptedSlices;
                            if (b.sigma < best) {
                                best = b.sigma;
                                found = true;
                                *hit = {g, b.mesh, b.prim, b.u, b.v, b.sigma, world, placement};
                            }
                            return false;
                        });
    }
    if (coverage)
        coverage->lost = exactHitMoves(ray, sMax) && (!found || !scene_.groups()[hit->group].isMoving());
    return found;
}

bool SnapshotVisibility::exactHitMoves(const WorldRay& ray, double sMax) const {
    // The contracted shape placed at t is the body's world-frame slice at t, so the backward
    // ray (t0 − s, o + s d) meets the body where o − β t0 + s (d + β) meets the BVH at t = 0:
    // the exact model's hit, s itself the line's parameter, with no BVH of the rest shapes.
    double best = sMax;
    int nearest = -1;
    for (int g = 0; g < int(bvhs_.size()); ++g) {
        const Vec3& beta = scene_.groups()[g].boost().beta();
        BvhHit b;
        if (bvhs_[g].intersect(shape_.origin(ray, g, ray.origin.t), ray.direction + beta, 0.0,
                               best, &b)) {
            best = b.sigma;
            nearest = g;
        }
    }
    return nearest >= 0 && scene_.groups()[nearest].isMoving();
}

bool SnapshotVisibility::occluded(const WorldRay& ray, double sMax, double S) const {
    for (int g = 0; g < int(bvhs_.size()); ++g) {
        if (!scene_.groups()[g].isMoving()) {
            if (bvhs_[g].occluded(shape_.origin(ray, g, 0.0), ray.direction, 0.0, sMax)) return true;
            continue;
        }
        bool blocked = false;
        forEachSnapshot(ray, g, S, sMax, false,
                        [&](int, const Vec3& o, double tnear, double tfar, double) {
                            return blocked = bvhs_[g].occluded(o, ray.direction, tnear, tfar);
                        });
        if (blocked) return true;
    }
    return false;
}

}  // namespace terrell
