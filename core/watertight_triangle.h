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
#include <algorithm>
#include <cmath>
#include <utility>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace terrell {
// Internal to each file that includes it, so that no copy compiled with other floating-point
// options (a test built for a target with FMA, say) can stand in for core/bvh.cpp's at link time.
namespace {

// The ray in the frame where it is the +z axis: the permutation that makes the largest
// direction component z (keeping the winding), and the shear.
struct RayShear {
    int kx = 0, ky = 1, kz = 2;
    float sx = 0, sy = 0, sz = 1;
    float o[3] = {0, 0, 0};  // the origin, unpermuted
    float d[3] = {0, 0, 1};  // the direction, unpermuted

    RayShear(const float origin[3], const float direction[3]) {
        for (int c = 0; c < 3; ++c) o[c] = origin[c], d[c] = direction[c];
        const float ax = std::fabs(d[0]), ay = std::fabs(d[1]), az = std::fabs(d[2]);
        kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
        kx = kz == 2 ? 0 : kz + 1;
        ky = kx == 2 ? 0 : kx + 1;
        if (d[kz] < 0) std::swap(kx, ky);
        sz = 1.0f / d[kz];
        sx = d[kx] * sz;
        sy = d[ky] * sz;
    }
};

struct TriangleHit {
    float t = 0;
    float b1 = 0, b2 = 0;  // barycentrics of the second and third vertex
};

// The sheared edge functions (U, V, W) of triangle (a, b, c): the weights of a, b and c times
// twice the triangle's area as the ray sees it, each with its exact sign or zero.
inline void edgeFunctions(const RayShear& r, const float a[3], const float b[3], const float c[3],
                          float uvw[3]) {
    const float* o = r.o;
    const float A[3] = {a[0] - o[0], a[1] - o[1], a[2] - o[2]};
    const float B[3] = {b[0] - o[0], b[1] - o[1], b[2] - o[2]};
    const float C[3] = {c[0] - o[0], c[1] - o[1], c[2] - o[2]};
    const float Ax = A[r.kx] - r.sx * A[r.kz], Ay = A[r.ky] - r.sy * A[r.kz];
    const float Bx = B[r.kx] - r.sx * B[r.kz], By = B[r.ky] - r.sy * B[r.kz];
    const float Cx = C[r.kx] - r.sx * C[r.kz], Cy = C[r.ky] - r.sy * C[r.kz];
    uvw[0] = Cx * By - Cy * Bx;
    uvw[1] = Ax * Cy - Ay * Cx;
    uvw[2] = Bx * Ay - By * Ax;
    if (uvw[0] == 0 || uvw[1] == 0 || uvw[2] == 0) {
        uvw[0] = float(double(Cx) * By - double(Cy) * Bx);
        uvw[1] = float(double(Ax) * Cy - double(Ay) * Cx);
        uvw[2] = float(double(Bx) * Ay - double(By) * Ax);
    }
}

// The rest of the test, given the edge functions: inside, and at t in (tnear, tfar].
inline bool hitFromEdges(const RayShear& r, const float a[3], const float b[3], const float c[3],
                         const float uvw[3], float tnear, float tfar, TriangleHit* hit) {
    const float U = uvw[0], V = uvw[1], W = uvw[2];
    if ((U < 0 || V < 0 || W < 0) && (U > 0 || V > 0 || W > 0)) return false;
    const float det = U + V + W;
    if (det == 0) return false;
    // The distance, once the edges say hit, from the plane in double: the sheared depth
    // Σ U z / det cancels terms as large as the triangle, which for a large triangle seen from
    // near its middle loses digits the hit point needs (10⁻⁵ of the distance on a plane 300×
    // the distance across). A ray nearly in the plane is accepted by edges a rounding step
    // apart while it crosses the plane anywhere: there the distance is kept within the
    // triangle's own depths along the ray, where the barycentrics put the point. Elsewhere
    // (|cos θ| ≥ 2⁻⁸ between the ray and the normal) the plane's distance is good to 2⁸ double
    // ulps and a hit the edges accept lies within rounding of the triangle, so the clamp could
    // only move it by that much: it is skipped (it was a third of this function's instructions).
    const double o[3] = {r.o[0], r.o[1], r.o[2]};
    const double e1[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double e2[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
    const double d[3] = {r.d[0], r.d[1], r.d[2]};
    const double dn = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
    double t;
    if (dn != 0) {
        t = ((a[0] - o[0]) * n[0] + (a[1] - o[1]) * n[1] + (a[2] - o[2]) * n[2]) / dn;
        const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if (dn * dn < 0x1p-16 * nn * dd) {
            auto depth = [&](const float* v) {
                return ((v[0] - o[0]) * d[0] + (v[1] - o[1]) * d[1] + (v[2] - o[2]) * d[2]) / dd;
            };
            const double da = depth(a), db = depth(b), dc = depth(c);
            t = std::clamp(t, std::min({da, db, dc}), std::max({da, db, dc}));
        }
    } else {  // the ray in the triangle's plane: the sheared depth is all there is
        const float oz = r.o[r.kz];
        const float T = U * (r.sz * (a[r.kz] - oz)) + V * (r.sz * (b[r.kz] - oz)) + W * (r.sz * (c[r.kz] - oz));
        t = double(T) / det;
    }
    if (!(t > tnear && t <= tfar)) return false;
    const float inv = 1.0f / det;
    hit->t = float(t);
    hit->b1 = V * inv;
    hit->b2 = W * inv;
    return true;
}

// Whether the ray meets triangle (a, b, c) at t in (tnear, tfar].
inline bool intersectWatertight(const RayShear& r, const float a[3], const float b[3],
                                const float c[3], float tnear, float tfar, TriangleHit* hit) {
    float uvw[3];
    edgeFunctions(r, a, b, c, uvw);
    return hitFromEdges(r, a, b, c, uvw, tnear, tfar, hit);
}

// Four triangles side by side, as a BVH leaf holds them: corner k's axis c of lane j is
// v[3k + c][j]. Lanes past `lanes` are ignored.
struct TrianglePacket {
    alignas(16) float v[9][4];
    void corner(int lane, int k, float out[3]) const {
        for (int c = 0; c < 3; ++c) out[c] = v[3 * k + c][lane];
    }
};

// The nearest of the packet's first `lanes` triangles that the ray meets in (tnear, tfar]:
// its lane, or −1. The edge functions of the four are computed at once in SSE lanes by the
// scalar test's operations in its order (so each lane has the scalar test's bits, and the same
// watertightness); a lane with a zero, and every lane that may hit, finish in the scalar test.
inline int intersectWatertight4(const RayShear& r, const TrianglePacket& p, int lanes, float tnear,
                                float tfar, TriangleHit* hit) {
    float U[4], V[4], W[4];
#if defined(__SSE2__)
    // Only the permuted axes are loaded (no arrays indexed at run time, which live in memory).
    const float* o = r.o;
    const __m128 ox = _mm_set1_ps(o[r.kx]), oy = _mm_set1_ps(o[r.ky]), oz = _mm_set1_ps(o[r.kz]);
    auto relative = [&](int k, int axis, __m128 origin) { return _mm_sub_ps(_mm_loadu_ps(p.v[3 * k + axis]), origin); };
    const __m128 sx = _mm_set1_ps(r.sx), sy = _mm_set1_ps(r.sy);
    const __m128 Az = relative(0, r.kz, oz), Bz = relative(1, r.kz, oz), Cz = relative(2, r.kz, oz);
    const __m128 Ax = _mm_sub_ps(relative(0, r.kx, ox), _mm_mul_ps(sx, Az));
    const __m128 Ay = _mm_sub_ps(relative(0, r.ky, oy), _mm_mul_ps(sy, Az));
    const __m128 Bx = _mm_sub_ps(relative(1, r.kx, ox), _mm_mul_ps(sx, Bz));
    const __m128 By = _mm_sub_ps(relative(1, r.ky, oy), _mm_mul_ps(sy, Bz));
    const __m128 Cx = _mm_sub_ps(relative(2, r.kx, ox), _mm_mul_ps(sx, Cz));
    const __m128 Cy = _mm_sub_ps(relative(2, r.ky, oy), _mm_mul_ps(sy, Cz));
    const __m128 u = _mm_sub_ps(_mm_mul_ps(Cx, By), _mm_mul_ps(Cy, Bx));
    const __m128 v = _mm_sub_ps(_mm_mul_ps(Ax, Cy), _mm_mul_ps(Ay, Cx));
    const __m128 w = _mm_sub_ps(_mm_mul_ps(Bx, Ay), _mm_mul_ps(By, Ax));
    // Lanes whose signs differ (a miss) are done; the others go on below.
    const __m128 zero = _mm_setzero_ps();
    const __m128 anyNeg = _mm_or_ps(_mm_or_ps(_mm_cmplt_ps(u, zero), _mm_cmplt_ps(v, zero)), _mm_cmplt_ps(w, zero));
    const __m128 anyPos = _mm_or_ps(_mm_or_ps(_mm_cmpgt_ps(u, zero), _mm_cmpgt_ps(v, zero)), _mm_cmpgt_ps(w, zero));
    const __m128 anyZero = _mm_or_ps(_mm_or_ps(_mm_cmpeq_ps(u, zero), _mm_cmpeq_ps(v, zero)), _mm_cmpeq_ps(w, zero));
    const int open = ~_mm_movemask_ps(_mm_and_ps(anyNeg, anyPos)) | _mm_movemask_ps(anyZero);
    if ((open & ((1 << lanes) - 1)) == 0) return -1;
    _mm_storeu_ps(U, u);
    _mm_storeu_ps(V, v);
    _mm_storeu_ps(W, w);
#else
    const int open = 0xF;
    for (int j = 0; j < lanes; ++j) {
        float a[3], b[3], c[3], uvw[3];
        p.corner(j, 0, a), p.corner(j, 1, b), p.corner(j, 2, c);
        edgeFunctions(r, a, b, c, uvw);
        U[j] = uvw[0], V[j] = uvw[1], W[j] = uvw[2];
    }
#endif
    int nearest = -1;
    for (int j = 0; j < lanes; ++j) {
        if (!(open >> j & 1)) continue;
        float a[3], b[3], c[3], uvw[3] = {U[j], V[j], W[j]};
        p.corner(j, 0, a), p.corner(j, 1, b), p.corner(j, 2, c);
        if (U[j] == 0 || V[j] == 0 || W[j] == 0) edgeFunctions(r, a, b, c, uvw);
        if (hitFromEdges(r, a, b, c, uvw, tnear, tfar, hit)) {
            nearest = j;
            tfar = hit->t;
        }
    }
    return nearest;
}

}  // namespace
}  // namespace terrell
