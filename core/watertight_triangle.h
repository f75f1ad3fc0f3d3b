// The ray–triangle test every BVH uses: Woop, Benthin & Wald (2013), "Watertight Ray/Triangle
// Intersection", JCGT 2(1). Embree's own triangle tests, robust mode included, let rays through
// where triangles meet: a ray passing within rounding of a shared vertex can fail every
// triangle of its fan (each edge function is evaluated in a different order in each triangle,
// and its rounding error dwarfs the value). Here the ray is made the +z axis by a shear that
// depends on the ray alone, each vertex is transformed once by the same float operations
// wherever it appears, and an edge's function is a 2 × 2 determinant of those transformed
// coordinates — the same two products, exactly negated, in the two triangles that share it.
// Rounding is monotone, so a determinant computed in float has the right sign or is zero, and a
// zero is computed again in double, where the products are exact. The signs are then those of
// a consistent planar arrangement, and a ray meets at least one triangle of any closed fan.
//
// The file that compiles this must not contract a − b·c into a fused multiply-add (which rounds
// differently in the two triangles of an edge): core/bvh.cpp is built with -ffp-contract=off.
#pragma once
#include <cmath>
#include <utility>

namespace terrell {

// The ray in the frame where it is the +z axis: the permutation that makes the largest
// direction component z (keeping the winding), and the shear.
struct RayShear {
    int kx = 0, ky = 1, kz = 2;
    float sx = 0, sy = 0, sz = 1;
    float ox = 0, oy = 0, oz = 0;  // the origin, unpermuted
    float dx = 0, dy = 0, dz = 1;  // the direction, unpermuted

    RayShear(const float o[3], const float d[3]) {
        const float ax = std::fabs(d[0]), ay = std::fabs(d[1]), az = std::fabs(d[2]);
        kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
        kx = kz == 2 ? 0 : kz + 1;
        ky = kx == 2 ? 0 : kx + 1;
        if (d[kz] < 0) std::swap(kx, ky);
        sz = 1.0f / d[kz];
        sx = d[kx] * sz;
        sy = d[ky] * sz;
        ox = o[0];
        oy = o[1];
        oz = o[2];
        dx = d[0];
        dy = d[1];
        dz = d[2];
    }
};

struct TriangleHit {
    float t = 0;
    float b1 = 0, b2 = 0;  // barycentrics of the second and third vertex
};

// Whether the ray meets triangle (a, b, c) at t in (tnear, tfar].
inline bool intersectWatertight(const RayShear& r, const float a[3], const float b[3],
                                const float c[3], float tnear, float tfar, TriangleHit* hit) {
    const float o[3] = {r.ox, r.oy, r.oz};
    const float A[3] = {a[0] - o[0], a[1] - o[1], a[2] - o[2]};
    const float B[3] = {b[0] - o[0], b[1] - o[1], b[2] - o[2]};
    const float C[3] = {c[0] - o[0], c[1] - o[1], c[2] - o[2]};
    const float Ax = A[r.kx] - r.sx * A[r.kz], Ay = A[r.ky] - r.sy * A[r.kz];
    const float Bx = B[r.kx] - r.sx * B[r.kz], By = B[r.ky] - r.sy * B[r.kz];
    const float Cx = C[r.kx] - r.sx * C[r.kz], Cy = C[r.ky] - r.sy * C[r.kz];
    float U = Cx * By - Cy * Bx;
    float V = Ax * Cy - Ay * Cx;
    float W = Bx * Ay - By * Ax;
    if (U == 0 || V == 0 || W == 0) {
        U = float(double(Cx) * By - double(Cy) * Bx);
        V = float(double(Ax) * Cy - double(Ay) * Cx);
        W = float(double(Bx) * Ay - double(By) * Ax);
    }
    if ((U < 0 || V < 0 || W < 0) && (U > 0 || V > 0 || W > 0)) return false;
    const float det = U + V + W;
    if (det == 0) return false;
    // The distance, once the edges say hit, from the plane in double: the sheared depth
    // Σ U z / det cancels terms as large as the triangle, which for a large triangle seen from
    // near its middle loses digits the hit point needs (10⁻⁵ of the distance on a plane 300×
    // the distance across).
    const double e1[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double e2[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
    const double dn = double(r.dx) * n[0] + double(r.dy) * n[1] + double(r.dz) * n[2];
    double t;
    if (dn != 0) {
        t = ((double(a[0]) - o[0]) * n[0] + (double(a[1]) - o[1]) * n[1] + (double(a[2]) - o[2]) * n[2]) / dn;
    } else {  // the ray in the triangle's plane: the sheared depth is all there is
        const float T = U * (r.sz * A[r.kz]) + V * (r.sz * B[r.kz]) + W * (r.sz * C[r.kz]);
        t = double(T) / det;
    }
    if (!(t > tnear && t <= tfar)) return false;
    const float inv = 1.0f / det;
    hit->t = float(t);
    hit->b1 = V * inv;
    hit->b2 = W * inv;
    return true;
}

}  // namespace terrell
