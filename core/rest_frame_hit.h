// A surface hit expressed where it is shaded: in the rest frame of the body that was hit
// (physics.md 4.4 step 2). Directions are rest-frame unit vectors.
#pragma once
#include "core/intersect.h"
#include "core/material.h"

namespace terrell {

struct RestFrameHit {
    int group = -1, mesh = -1, prim = -1;
    Event event;              // world event of the hit: (t − s, x + s d)
    double s = 0;             // world look-back distance from the ray origin
    double pathLength = 0;    // world light path from the camera to here (S of the paper)
    double placement = 0;     // time the BVH was placed at (non-exact geometry)
    Vec3 p;                   // rest-frame position
    ShadingGeometry geometry; // normals, uv, tangent
    Vec3 wo;                  // rest-frame direction towards the previous vertex
    FrameChange entered;      // the incoming ray's frame change world -> rest (ρ = a)

    // BVH-frame origin for a ray leaving towards wi, pushed off the surface on wi's side.
    Vec3 spawnPoint(const Vec3& wi, double eps) const {
        return p + geometry.ng * (dot(wi, geometry.ng) > 0 ? eps : -eps);
    }
    WorldRay spawn(const Vec3& worldDir, const Vec3& restDir, double eps) const {
        return {event, worldDir, group, spawnPoint(restDir, eps), placement};
    }
};

// Builds the hit from a visibility hit of `ray` (geometry interpolation). Under non-exact
// geometry the BVH holds world-frame shapes: with restFrame the direction is still boosted into
// the body's rest frame (exact Doppler on non-exact geometry); with paperNormals the shading
// normal of a moving body is the paper's (2.5) instead of the rest-frame one.
RestFrameHit makeRestFrameHit(const Scene& scene, const WorldRay& ray, const ConeHit& hit,
                              bool restFrame = true, bool paperNormals = false);

// Geometric normal of a triangle in its BVH frame, oriented by the vertex normals when the
// mesh has them (so the outside of a glass body does not depend on the winding order).
// Computed once per triangle at scene build (RestMesh::faceNormals); this is the lookup.
Vec3 computeTriangleNormal(const RestMesh& mesh, int prim);
inline Vec3 triangleNormal(const RestMesh& mesh, int prim) {
    const float* n = &mesh.faceNormals[3 * size_t(prim)];
    return {n[0], n[1], n[2]};
}

}  // namespace terrell
