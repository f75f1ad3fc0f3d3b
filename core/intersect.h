// Visibility along the backward light cone (physics.md 4.1): a world ray is boosted into each
// velocity group's rest frame, intersected with that group's static BVH, and the rest-frame
// distance σ mapped back to the world look-back distance s = σ/ρ; the smallest s is seen.
#pragma once
#include <limits>

#include "core/lorentz.h"
#include "core/scene.h"

namespace terrell {

// The backward null ray X(s) = (t − s, x + s d). When it starts on a surface, that surface's
// group and its exact rest-frame position (offset off the surface) are kept, so the ray does
// not re-hit where it starts.
struct WorldRay {
    Event origin;
    Vec3 direction;           // unit look direction d, world frame
    int originGroup = -1;
    Vec3 originRest;          // rest-frame origin in originGroup, offset along the normal
};

struct ConeHit {
    int group = -1, mesh = -1, prim = -1;
    double u = 0, v = 0;       // barycentrics of vertices 1 and 2
    double s = 0;              // world look-back distance
    double sigma = 0;          // distance in the group's rest frame
    FrameChange toRest;        // direction in the rest frame and ρ = ν_rest/ν_world
    Vec3 restOrigin;           // ray origin in the group's rest frame
};

class LightConeQuery {
public:
    explicit LightConeQuery(const Scene& scene) : scene_(scene) {}

    // Nearest hit with s < sMax.
    bool intersect(const WorldRay& ray, ConeHit* hit,
                   double sMax = std::numeric_limits<double>::infinity()) const;
    // Any hit with s < sMax (shadow rays).
    bool occluded(const WorldRay& ray, double sMax) const;

    // The ray as seen in one group: rest origin and frame change. Shared by both queries.
    void toGroup(const WorldRay& ray, int group, Vec3* restOrigin, FrameChange* fc) const;

private:
    const Scene& scene_;
};

// Offset for rays leaving a surface, relative to the scene size (float BVH precision).
double rayEpsilon(const Scene& scene);

}  // namespace terrell
