#include "core/visibility.h"

#include <algorithm>
#include <stdexcept>

#include "core/model.h"
#include "core/scene.h"
#include "core/visibility/light_cone.h"
#include "core/visibility/placed.h"
#include "core/visibility/snapshot.h"
#include "util/error.h"

namespace terrell {

const Boost& VisibilityStrategy::bvhFrame(int group) const {
    static const Boost world;
    return bvhHoldsRestShapes_ ? scene_.groups()[size_t(group)].boost() : world;
}

void VisibilityStrategy::restFrameHit(const WorldRay& ray, const ConeHit& hit, double pathLength,
                                      RestFrameHit* out) const {
    const RestMesh& m = scene_.meshes()[hit.mesh];
    RestFrameHit& h = *out;
    h.group = hit.group;
    h.mesh = hit.mesh;
    h.prim = hit.prim;
    h.s = hit.s;
    h.event = {ray.origin.t - hit.s, ray.origin.x + ray.direction * hit.s};
    h.pathLength = pathLength;
    h.placement = hit.placement;
    h.look = ray.direction;
    h.toBvh = hit.toBvh;
    restGeometry(scene_, m, hit.prim, hit.u, hit.v, &h.rest);
    h.pBvh = restPoint(m, hit.prim, hit.u, hit.v);
    h.ngBvh = h.rest.ng;
    if (!bvhHoldsRestShapes_) {
        h.pBvh = bvhPoint(m, h.pBvh);
        h.ngBvh = bvhNormal(hit.group, h.ngBvh);
    }
    // The triangle's vertices lie within its extent of the hit point (a BVH shape is the rest
    // shape or a contraction of it, never larger).
    h.offset = surfaceOffset(maxAbs(h.pBvh) + m.triangleExtent(hit.prim));
}

WorldRay VisibilityStrategy::spawn(const RestFrameHit& h, const Vec3& worldLook,
                                   const FrameChange& bvhLook) const {
    Vec3 origin = h.pBvh + h.ngBvh * (dot(bvhLook.direction, h.ngBvh) > 0 ? h.offset : -h.offset);
    return {h.event, worldLook, h.group, origin, h.placement, bvhLook};
}

bool VisibilityStrategy::nearestInGroup(int g, const Vec3& origin, const FrameChange& fc,
                                        double placement, double* best, ConeHit* hit, double sMin) const {
    // σ = ρ s along the ray in the BVH frame (physics.md 4.1).
    BvhHit b;
    if (!bvhs_[g].intersect(origin, fc.direction, sMin * fc.rho, *best * fc.rho, &b)) return false;
    double s = b.sigma / fc.rho;
    if (s >= *best) return false;
    *best = s;
    *hit = {g, b.mesh, b.prim, b.u, b.v, s, fc, placement};
    return true;
}

std::unique_ptr<VisibilityStrategy> makeVisibility(const Scene& scene, const ModelSettings& model,
                                                   const ViewRange& view) {
    // A world line of several pieces (physics.md 13) is met where the past light cone crosses
    // it: the exact model's question. The others place uniform bodies at one time or another.
    if (model.geometry != GeometryModel::Exact)
        for (const VelocityGroup& g : scene.groups())
            if (g.windowed())  // requireWorldLineSupport says so to the user first
                throw std::invalid_argument(std::string("makeVisibility: --geometry ") + name(model.geometry) +
                                            " with a world line of several pieces");
    switch (model.geometry) {
    case GeometryModel::Exact: return std::make_unique<LightConeVisibility>(scene, view);
    case GeometryModel::Snapshot: return std::make_unique<SnapshotVisibility>(scene, model, view);
    case GeometryModel::Contracted: return std::make_unique<PlacedVisibility>(scene, true);
    case GeometryModel::Galilean: return std::make_unique<PlacedVisibility>(scene, false);
    }
    return nullptr;
}

}  // namespace terrell
