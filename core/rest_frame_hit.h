// A surface hit as the visibility strategy found it: where it happened in the world, where it
// is in the BVH that holds the body, and the body's rest-frame geometry there. The Doppler rule
// (core/doppler_rule.h) decides the frame it is shaded in; side-of-surface questions (which
// face a ray arrived on, which side a new ray leaves by) are asked in the BVH's frame, where
// the surface that was hit actually is.
#pragma once
#include "core/lorentz.h"
#include "core/material.h"
#include "core/rest_mesh.h"

namespace terrell {

class Scene;

struct RestFrameHit {
    int group = -1, mesh = -1, prim = -1;
    Event event;              // world event of the hit: (t − s, x + s d)
    double s = 0;             // world look-back distance from the ray origin
    double pathLength = 0;    // world light path from the camera to here (S of the paper)
    double placement = 0;     // time the hit's BVH was placed at (outside the light cone)
    Vec3 look;                // world look direction d of the ray that found it
    FrameChange toBvh;        // d in the BVH's frame, ρ = ν_BVH/ν_world (1 outside the light cone)
    Vec3 pBvh;                // position in the BVH's frame (the rest frame on the light cone)
    Vec3 ngBvh;               // geometric normal in the BVH's frame
    double offset = 0;        // how far a ray leaving here starts off the surface (surfaceOffset)
    ShadingGeometry rest;     // rest-frame normals (normal map applied), uv, tangent

    // The ray arrived on the side the geometric normal points to.
    bool arrivedOnFront() const { return dot(toBvh.direction, ngBvh) < 0; }
};

// The rest-frame shading geometry of mesh point (1 − b1 − b2, b1, b2) of triangle `prim`:
// geometric normal, interpolated shading normal on its side, uv, tangent, normal map; written
// in place, every field.
void restGeometry(const Scene& scene, const RestMesh& mesh, int prim, double b1, double b2,
                  ShadingGeometry* out);
inline ShadingGeometry restGeometry(const Scene& scene, const RestMesh& mesh, int prim, double b1,
                                    double b2) {
    ShadingGeometry g;
    restGeometry(scene, mesh, prim, b1, b2, &g);
    return g;
}
// The rest-frame point itself.
Vec3 restPoint(const RestMesh& mesh, int prim, double b1, double b2);

// Geometric normal of a triangle in its rest frame, oriented by the vertex normals when the
// mesh has them (so the outside of a glass body does not depend on the winding order).
// Computed once per triangle at scene build (RestMesh::faceNormals); this is the lookup.
Vec3 computeTriangleNormal(const RestMesh& mesh, int prim);
inline Vec3 triangleNormal(const RestMesh& mesh, int prim) {
    const float* n = &mesh.faceNormals[3 * size_t(prim)];
    return {n[0], n[1], n[2]};
}

}  // namespace terrell
