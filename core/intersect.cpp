#include "core/intersect.h"

#include <cmath>

namespace terrell {

namespace {
void setRay(RTCRay& r, const Vec3& o, const Vec3& d, float tfar) {
    r.org_x = float(o.x);
    r.org_y = float(o.y);
    r.org_z = float(o.z);
    r.dir_x = float(d.x);
    r.dir_y = float(d.y);
    r.dir_z = float(d.z);
    r.tnear = 0.0f;
    r.tfar = tfar;
    r.time = 0.0f;
    r.mask = 0xFFFFFFFFu;
    r.id = 0;
    r.flags = 0;
}

float toFloatDistance(double sigma) {
    return std::isfinite(sigma) ? float(sigma) : std::numeric_limits<float>::infinity();
}
}  // namespace

double rayEpsilon(const Scene& scene) {
    return 1e-5 * std::max(1.0, scene.boundsRadius() + length(scene.boundsCenter()));
}

void LightConeQuery::toGroup(const WorldRay& ray, int g, Vec3* restOrigin,
                             FrameChange* fc) const {
    const Boost& boost = scene_.groups()[g].boost();
    *fc = boost.lookToRest(ray.direction);
    *restOrigin = g == ray.originGroup ? ray.originRest : boost.toRest(ray.origin).x;
}

bool LightConeQuery::intersect(const WorldRay& ray, ConeHit* hit, double sMax) const {
    bool found = false;
    double best = sMax;
    const auto& groups = scene_.groups();
    for (int g = 0; g < int(groups.size()); ++g) {
        Vec3 o;
        FrameChange fc;
        toGroup(ray, g, &o, &fc);
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh;
        setRay(rh.ray, o, fc.direction, toFloatDistance(best * fc.rho));
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(groups[g].rtc(), &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
        double s = double(rh.ray.tfar) / fc.rho;
        if (s >= best) continue;
        best = s;
        found = true;
        hit->group = g;
        hit->mesh = groups[g].meshOfGeometry(rh.hit.geomID);
        hit->prim = int(rh.hit.primID);
        hit->u = rh.hit.u;
        hit->v = rh.hit.v;
        hit->s = s;
        hit->sigma = rh.ray.tfar;
        hit->toRest = fc;
        hit->restOrigin = o;
    }
    return found;
}

bool LightConeQuery::occluded(const WorldRay& ray, double sMax) const {
    const auto& groups = scene_.groups();
    for (int g = 0; g < int(groups.size()); ++g) {
        Vec3 o;
        FrameChange fc;
        toGroup(ray, g, &o, &fc);
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRay r;
        setRay(r, o, fc.direction, toFloatDistance(sMax * fc.rho));
        rtcOccluded1(groups[g].rtc(), &ctx, &r);
        if (r.tfar < 0) return true;
    }
    return false;
}

}  // namespace terrell
