// Where bodies are seen: the geometry half of a model (core/model.h), chosen once per render.
//
// A backward ray X(s) = (t − s, x + s d) is intersected with every velocity group's BVH. The
// strategies differ in the shape a moving group's BVH holds and in how the ray is carried
// into it:
//   light cone (exact, physics.md 4.1): the rest shape; the ray is boosted into the group's
//     rest frame, the rest-frame distance σ maps back to s = σ/ρ; the smallest s is seen;
//   snapshot (the paper's fusion, physics.md 5): the Lorentz-contracted world shape, placed at
//     the slice times t_c − jδ by moving the ray by −β t; slice j only accepts hits whose
//     cumulative light path S satisfies |S − jδ| < ε;
//   contracted, galilean: the contracted (or the authored, uncontracted) world shape placed at
//     the camera time t_c, no light-travel delay.
// A group at rest is the world ray itself under every strategy, at no cost. The camera time is
// never stored: it is the ray's origin time plus the path length S before it.
#pragma once
#include <limits>
#include <memory>
#include <vector>

#include "core/bvh.h"
#include "core/lorentz.h"
#include "core/rest_frame_hit.h"
#include "core/world_ray.h"

namespace terrell {

class Scene;
struct ModelSettings;

struct ConeHit {
    int group = -1, mesh = -1, prim = -1;
    double u = 0, v = 0;       // barycentrics of vertices 1 and 2
    double s = 0;              // world look-back distance
    FrameChange toBvh;         // the ray's direction in the hit's BVH and ρ = ν_BVH/ν_world
    double placement = 0;      // time the hit's BVH was placed at (outside the light cone)
};

// Per primary ray, under snapshot fusion: how many snapshots were accepted, and whether the
// exact model sees a moving body there while no snapshot was accepted (a hole, ε too small).
struct SnapshotCoverage {
    int acceptedSlices = 0;
    bool lost = false;
};

// The snapshot parameters a render used (for its summary and metadata).
struct SnapshotParameters {
    double sliceDt = 0, epsilon = 0, reach = 0;
    int slices = 0;
    bool capped = false;
};

// The camera events a render starts rays from: positions within apertureRadius of `camera`
// (orthographic cameras), times in [tMin, tMax] (the frames of a motion picture).
struct ViewRange {
    Vec3 camera;
    double apertureRadius = 0;
    double tMin = 0, tMax = 0;
    // |β_c| of a moving camera: it sees world angles magnified by up to √((1+|β_c|)/(1−|β_c|))
    // (physics.md 10.1).
    double cameraSpeed = 0;
};

class VisibilityStrategy {
public:
    virtual ~VisibilityStrategy() = default;
    virtual const char* name() const = 0;  // the --geometry value

    // Nearest hit with s < sMax. pathLength is S before this segment.
    virtual bool intersect(const WorldRay& ray, ConeHit* hit,
                           double sMax = std::numeric_limits<double>::infinity(),
                           double pathLength = 0, SnapshotCoverage* coverage = nullptr) const = 0;
    // Any hit with s ≤ sMax, to the BVH's float rounding (shadow rays).
    virtual bool occluded(const WorldRay& ray, double sMax, double pathLength = 0) const = 0;
    // Whether a moving emitter can be sampled in its rest frame: only on the light cone, where
    // the emitter's rest frame is where its BVH is; the other strategies leave moving emitters
    // to BSDF sampling.
    virtual bool samplesMovingEmitters() const { return false; }
    virtual const SnapshotParameters* snapshots() const { return nullptr; }

    // The hit of `ray` as a RestFrameHit (its rest geometry, its place in the BVH), written in
    // place: a path keeps one record per bounce (core/path_vertex.h).
    void restFrameHit(const WorldRay& ray, const ConeHit& hit, double pathLength,
                      RestFrameHit* out) const;
    RestFrameHit restFrameHit(const WorldRay& ray, const ConeHit& hit, double pathLength) const {
        RestFrameHit h;
        restFrameHit(ray, hit, pathLength, &h);
        return h;
    }
    // The frame group `group`'s BVH is in: its rest frame where the BVH holds the rest shape,
    // the world where it holds a world shape.
    const Boost& bvhFrame(int group) const;
    // A world look direction seen in the BVH frame of group `group`, with ρ = ν_BVH/ν_world.
    FrameChange bvhLook(int group, const Vec3& worldLook) const {
        return bvhFrame(group).lookToRest(worldLook);
    }
    // A ray leaving h along world direction worldLook (bvhLook its direction in h's BVH),
    // pushed off the surface by h.offset on the side it leaves by.
    WorldRay spawn(const RestFrameHit& h, const Vec3& worldLook, const FrameChange& bvhLook) const;

    const Scene& scene() const { return scene_; }
    // One BVH per velocity group, indexed like Scene::groups().
    const std::vector<GroupBvh>& bvhs() const { return bvhs_; }

protected:
    // bvhHoldsRestShapes: every BVH holds its group's rest shape (the light cone), so a hit's
    // place in its BVH is its rest-frame place, at no cost; otherwise bvhPoint and bvhNormal say.
    VisibilityStrategy(const Scene& scene, bool bvhHoldsRestShapes)
        : scene_(scene), bvhHoldsRestShapes_(bvhHoldsRestShapes) {}
    // Where a rest-coordinate point of `mesh`, and a rest-frame normal of `group`, sit in the
    // strategy's BVH (at placement time 0).
    virtual Vec3 bvhPoint(const RestMesh& mesh, const Vec3& rest) const { return rest; }
    virtual Vec3 bvhNormal(int group, const Vec3& restNormal) const { return restNormal; }

    // The nearest hit of group g over [sMin, *best) of the world look-back, the ray at `origin`,
    // `fc` in the BVH frame; replaces *hit and *best when nearer.
    bool nearestInGroup(int g, const Vec3& origin, const FrameChange& fc, double placement,
                        double* best, ConeHit* hit, double sMin = 0.0) const;

    const Scene& scene_;
    const bool bvhHoldsRestShapes_;
    std::vector<GroupBvh> bvhs_;
};

// The strategy the settings name (--geometry), for the camera events of `view`.
std::unique_ptr<VisibilityStrategy> makeVisibility(const Scene& scene, const ModelSettings& model,
                                                   const ViewRange& view);

// How far off a surface a ray leaving it starts, and how far short of a surface a shadow
// segment towards it stops, where `largest` is the largest coordinate magnitude involved (of
// the surface's triangle and the ray's origin, in the BVH's frame): 2⁻¹⁸ of it, 32 float ulps.
// The watertight test (core/watertight_triangle.h) rounds each vertex relative to the ray's
// origin once, in float, so a plane it tests is misplaced by at most a few ulps of the
// coordinates; the offset is local, since one scaled to the whole scene (as it once was)
// is centimetres in a kilometre scene and moves a receiver near a large emitter.
inline double surfaceOffset(double largest) { return 0x1p-18 * largest + 1e-30; }

}  // namespace terrell
