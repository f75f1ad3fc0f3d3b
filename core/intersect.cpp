#include "core/intersect.h"

#include <cmath>

#include "core/sfarti2009.h"

namespace terrell {

namespace {
void setRay(RTCRay& r, const Vec3& o, const Vec3& d, double tnear, double tfar) {
    r.org_x = float(o.x);
    r.org_y = float(o.y);
    r.org_z = float(o.z);
    r.dir_x = float(d.x);
    r.dir_y = float(d.y);
    r.dir_z = float(d.z);
    r.tnear = float(tnear);
    r.tfar = std::isfinite(tfar) ? float(tfar) : std::numeric_limits<float>::infinity();
    r.time = 0.0f;
    r.mask = 0xFFFFFFFFu;
    r.id = 0;
    r.flags = 0;
}
}  // namespace

double rayEpsilon(const Scene& scene) {
    return 1e-5 * std::max(1.0, scene.boundsRadius() + length(scene.boundsCenter()));
}

VisibilityQuery::VisibilityQuery(const Scene& scene, const ModelSettings& model, double cameraTime)
    : scene_(scene), model_(model), cameraTime_(cameraTime) {
    if (model.geometry != GeometryModel::Snapshot) return;
    // Snapshots must reach back over the longest light path the scene can hold a body on:
    // from the camera region across the scene and back, twice its diameter plus its distance.
    double extent = 2 * scene.boundsRadius();
    double reach = 2 * extent + length(scene.boundsCenter()) + extent;
    delta_ = model.sliceDt > 0 ? model.sliceDt : extent / 128;
    epsilon_ = model.epsilon >= 0 ? model.epsilon : delta_ / 2;
    slices_ = sfarti2009::sliceCount(reach, delta_, model.maxSlices, &capped_);
}

void VisibilityQuery::toGroup(const WorldRay& ray, int g, double placement, Vec3* origin,
                              FrameChange* fc) const {
    const Boost& boost = scene_.groups()[g].boost();
    if (boost.isIdentity()) {  // a group at rest: the world ray itself, at no cost
        *fc = {ray.direction, 1.0};
        *origin = g == ray.originGroup ? ray.originRest : ray.origin.x;
        return;
    }
    if (model_.geometry == GeometryModel::Exact) {
        *fc = boost.lookToRest(ray.direction);
        *origin = g == ray.originGroup ? ray.originRest : boost.toRest(ray.origin).x;
        return;
    }
    // A world-frame shape placed at `placement`: move the ray by −β t instead of the body.
    *fc = {ray.direction, 1.0};
    *origin = g == ray.originGroup
                  ? ray.originRest + boost.beta() * (ray.originPlacement - placement)
                  : ray.origin.x - boost.beta() * placement;
}

bool VisibilityQuery::queryGroup(int g, const Vec3& o, const Vec3& d, double tnear, double tfar,
                                 ConeHit* hit) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    setRay(rh.ray, o, d, tnear, tfar);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_.groups()[g].rtc(), &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    hit->group = g;
    hit->mesh = scene_.groups()[g].meshOfGeometry(rh.hit.geomID);
    hit->prim = int(rh.hit.primID);
    hit->u = rh.hit.u;
    hit->v = rh.hit.v;
    hit->sigma = rh.ray.tfar;
    hit->restOrigin = o;
    return true;
}

bool VisibilityQuery::occludedGroup(int g, const Vec3& o, const Vec3& d, double tnear,
                                    double tfar) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r;
    setRay(r, o, d, tnear, tfar);
    rtcOccluded1(scene_.groups()[g].rtc(), &ctx, &r);
    return r.tfar < 0;
}

VisibilityQuery::SliceWindow VisibilityQuery::window(int j, double S) const {
    // Snapshot j is accepted for ray distances s with |S + s − jδ| < ε (physics.md 5).
    return {j * delta_ - S - epsilon_, j * delta_ - S + epsilon_,
            sfarti2009::sliceTime(cameraTime_, j, delta_)};
}

template <class Visit>
void VisibilityQuery::forEachSnapshot(const WorldRay& ray, int g, double S, const double& limit,
                                      bool pastLimit, Visit visit) const {
    // Snapshot j shows the body at t_j = t_c − jδ; only hits at S + s ∈ (jδ − ε, jδ + ε)
    // count, so each snapshot is queried on that window of the ray alone.
    int jLo, jHi;
    if (!sliceRange(ray, g, S, &jLo, &jHi)) return;
    for (int j = jLo; j <= jHi; ++j) {
        auto [lo, hi, placement] = window(j, S);
        if (hi <= 0) continue;
        if (lo >= limit && !pastLimit) break;
        Vec3 o;
        FrameChange fc;
        toGroup(ray, g, placement, &o, &fc);
        double tnear = std::max(0.0, lo), tfar = pastLimit ? hi : std::min(hi, limit);
        if (!scene_.groups()[g].segmentMayHit(o, ray.direction, tnear, tfar)) continue;
        if (visit(o, tnear, tfar, placement)) return;
    }
}

bool VisibilityQuery::sliceRange(const WorldRay& ray, int g, double S, int* jLo, int* jHi) const {
    // With τ = jδ and σ = τ − S + u (|u| < ε) the window's points, in the group's BVH frame,
    // lie on A + τ(β + d) + u d, A = o − β t_c − S d (o the world origin, or the BVH-frame origin
    // moved back to its placement time). Only the τ where that line, widened by ε, crosses
    // the group's bounds can hold an accepted hit: one slab test instead of one per snapshot.
    const VelocityGroup& group = scene_.groups()[g];
    const Vec3& beta = group.boost().beta();
    Vec3 o = g == ray.originGroup ? ray.originRest + beta * ray.originPlacement : ray.origin.x;
    Vec3 A = o - beta * cameraTime_ - ray.direction * S;
    double t0, t1;
    if (!group.lineRange(A, beta + ray.direction, epsilon_, &t0, &t1)) return false;
    // Clamp in double before converting: the interval may be unbounded.
    double lo = std::max({0.0, std::floor((S - epsilon_) / delta_), std::floor(t0 / delta_) - 1});
    double hi = std::min(double(slices_ - 1), std::ceil(t1 / delta_) + 1);
    if (!(lo <= hi)) return false;
    *jLo = int(lo);
    *jHi = int(hi);
    return true;
}

bool VisibilityQuery::intersect(const WorldRay& ray, ConeHit* hit, double sMax, double S,
                                SnapshotCoverage* coverage) const {
    bool found = false;
    double best = sMax;
    const auto& groups = scene_.groups();
    bool snapshot = model_.geometry == GeometryModel::Snapshot;
    for (int g = 0; g < int(groups.size()); ++g) {
        bool moving = !groups[g].boost().isIdentity();
        if (!snapshot || !moving) {
            double placement = cameraTime_;
            Vec3 o;
            FrameChange fc;
            toGroup(ray, g, placement, &o, &fc);
            // The first hit goes straight into *hit (nothing to keep yet); later groups must
            // beat it, so they go through a temporary.
            double s;
            if (!found) {
                if (!queryGroup(g, o, fc.direction, 0.0, best * fc.rho, hit)) continue;
                s = hit->sigma / fc.rho;
                if (s >= best) continue;
            } else {
                ConeHit h;
                if (!queryGroup(g, o, fc.direction, 0.0, best * fc.rho, &h)) continue;
                s = h.sigma / fc.rho;
                if (s >= best) continue;
                *hit = h;
            }
            best = s;
            found = true;
            hit->s = s;
            hit->toRest = fc;
            hit->placement = placement;
            continue;
        }
        // Coverage counts every snapshot with a hit in its window, behind the nearest too.
        forEachSnapshot(ray, g, S, best, coverage != nullptr,
                        [&](const Vec3& o, double tnear, double tfar, double placement) {
                            ConeHit h;
                            if (!queryGroup(g, o, ray.direction, tnear, tfar, &h)) return false;
                            if (coverage) ++coverage->acceptedSlices;
                            if (h.sigma < best) {
                                best = h.sigma;
                                found = true;
                                *hit = h;
                                hit->s = h.sigma;
                                hit->toRest = {ray.direction, 1.0};
                                hit->placement = placement;
                            }
                            return false;
                        });
    }
    if (coverage && snapshot) coverage->lost = exactSeesMovingBody(ray, sMax) &&
                                               (!found || groups[hit->group].boost().isIdentity());
    return found;
}

bool VisibilityQuery::exactSeesMovingBody(const WorldRay& ray, double sMax) const {
    const auto& reference = scene_.referenceGroups();
    double best = sMax;
    bool moving = false;
    for (int g = 0; g < int(reference.size()); ++g) {
        const Boost& boost = reference[g].boost();
        FrameChange fc = boost.lookToRest(ray.direction);
        ConeHit h;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh;
        setRay(rh.ray, boost.toRest(ray.origin).x, fc.direction, 0.0, best * fc.rho);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(reference[g].rtc(), &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
        double s = rh.ray.tfar / fc.rho;
        if (s < best) {
            best = s;
            moving = !boost.isIdentity();
        }
    }
    return moving;
}

bool VisibilityQuery::occluded(const WorldRay& ray, double sMax, double S) const {
    const auto& groups = scene_.groups();
    bool snapshot = model_.geometry == GeometryModel::Snapshot;
    for (int g = 0; g < int(groups.size()); ++g) {
        Vec3 o;
        FrameChange fc;
        if (!snapshot || groups[g].boost().isIdentity()) {
            toGroup(ray, g, cameraTime_, &o, &fc);
            if (occludedGroup(g, o, fc.direction, 0.0, sMax * fc.rho)) return true;
            continue;
        }
        bool blocked = false;
        forEachSnapshot(ray, g, S, sMax, false, [&](const Vec3& o, double tnear, double tfar, double) {
            return blocked = occludedGroup(g, o, ray.direction, tnear, tfar);
        });
        if (blocked) return true;
    }
    return false;
}

}  // namespace terrell
