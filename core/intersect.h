// Visibility along a backward ray under the render's geometry model.
//
// Exact (physics.md 4.1): the world ray is boosted into each velocity group's rest frame,
// intersected with that group's static BVH, and the rest-frame distance σ mapped back to the
// world look-back distance s = σ/ρ; the smallest s is seen. The other models place each moving
// group's world-frame shape (contracted or not) at a time t by moving the ray origin by −β t:
// at the camera time (contracted, galilean) or at each snapshot t_c − jδ, where a hit is only
// accepted when the cumulative path length S satisfies |S − jδ| < ε (snapshot, physics.md 5).
#pragma once
#include <limits>

#include "core/lorentz.h"
#include "core/model.h"
#include "core/scene.h"

namespace terrell {

// The backward null ray X(s) = (t − s, x + s d). When it starts on a surface, that surface's
// group, its exact BVH-frame position (offset off the surface) and the time the BVH was
// placed at are kept, so the ray does not re-hit where it starts.
struct WorldRay {
    Event origin;
    Vec3 direction;             // unit look direction d, world frame
    int originGroup = -1;
    Vec3 originRest;            // origin in originGroup's BVH frame, offset along the normal
    double originPlacement = 0; // placement time of originGroup's BVH for that position
};

struct ConeHit {
    int group = -1, mesh = -1, prim = -1;
    double u = 0, v = 0;       // barycentrics of vertices 1 and 2
    double s = 0;              // world look-back distance
    double sigma = 0;          // distance in the group's BVH frame
    FrameChange toRest;        // direction in the BVH frame and ρ (1 outside the exact model)
    Vec3 restOrigin;           // ray origin in the group's BVH frame
    double placement = 0;      // time the hit's BVH was placed at (non-exact models)
};

// Per primary ray, under the snapshot model: how many snapshots were accepted, and whether the
// exact model sees a moving body there while no snapshot was accepted (a hole, ε too small).
struct SnapshotCoverage {
    int acceptedSlices = 0;
    bool lost = false;
};

class VisibilityQuery {
public:
    VisibilityQuery(const Scene& scene, const ModelSettings& model, double cameraTime);

    // Nearest hit with s < sMax. pathLength is S before this segment (snapshot acceptance).
    bool intersect(const WorldRay& ray, ConeHit* hit,
                   double sMax = std::numeric_limits<double>::infinity(), double pathLength = 0,
                   SnapshotCoverage* coverage = nullptr) const;
    // Any hit with s < sMax (shadow rays).
    bool occluded(const WorldRay& ray, double sMax, double pathLength = 0) const;

    int sliceCount() const { return slices_; }
    bool slicesCapped() const { return capped_; }
    double sliceDt() const { return delta_; }
    double epsilon() const { return epsilon_; }
    const ModelSettings& model() const { return model_; }

private:
    // The ray in one group's BVH frame, the group placed at time `placement`.
    void toGroup(const WorldRay& ray, int group, double placement, Vec3* origin,
                 FrameChange* fc) const;
    // One Embree query on a group in [tnear, tfar) of its BVH-frame distance.
    bool queryGroup(int group, const Vec3& origin, const Vec3& dir, double tnear, double tfar,
                    ConeHit* hit) const;
    bool occludedGroup(int group, const Vec3& origin, const Vec3& dir, double tnear,
                       double tfar) const;
    // The ray distances [lo, hi] snapshot j accepts after path length S, and its time t_j.
    struct SliceWindow {
        double lo, hi, placement;
    };
    SliceWindow window(int j, double pathLength) const;
    // Calls visit(origin, tnear, tfar, placement) for each snapshot of moving group g whose
    // window can hold a hit nearer than `limit` (re-read each step: intersect lowers it), or
    // every window when pastLimit; visit returns true to stop.
    template <class Visit>
    void forEachSnapshot(const WorldRay& ray, int g, double pathLength, const double& limit,
                         bool pastLimit, Visit visit) const;
    // Snapshot indices [jLo, jHi] whose window can meet group g's bounds; false if none.
    bool sliceRange(const WorldRay& ray, int g, double pathLength, int* jLo, int* jHi) const;
    // Snapshot statistics: is the nearest surface of the exact model a moving body?
    bool exactSeesMovingBody(const WorldRay& ray, double sMax) const;

    const Scene& scene_;
    ModelSettings model_;
    double cameraTime_;
    double delta_ = 0, epsilon_ = 0;
    int slices_ = 0;
    bool capped_ = false;
};

// Offset for rays leaving a surface, relative to the scene size (float BVH precision).
double rayEpsilon(const Scene& scene);

}  // namespace terrell
