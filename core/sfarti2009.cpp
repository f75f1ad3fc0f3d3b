#include "core/sfarti2009.h"

#include <cmath>
#include <limits>

#include "core/lorentz.h"

namespace terrell::sfarti2009 {

namespace {

// γ of a scalar speed, from the one stable implementation (Boost, physics.md 3).
double gammaOf(double beta) { return Boost(Vec3(beta, 0, 0)).gamma(); }

// v = v∥ + v⊥ about β̂ (β ≠ 0).
struct Split {
    Vec3 parallel, perpendicular;
};
Split split(const Vec3& v, const Vec3& beta) {
    Vec3 u = beta / length(beta);
    Vec3 par = u * dot(v, u);
    return {par, v - par};
}

// v⊥ + v∥/γ: (2.5) for a normal, and the Lorentz contraction of an offset. The two are the
// same map — which is exactly the paper's error for normals (physics.md 6).
Vec3 contractVector(const Vec3& v, const Boost& b) {
    Split s = split(v, b.beta());
    return s.perpendicular + s.parallel / b.gamma();
}

}  // namespace

// ---- Section 2 -------------------------------------------------------------------------------

Vec3 normal(const Vec3& n, const Vec3& beta) {
    Boost b(beta);
    if (b.isIdentity()) return n;
    // (2.5) N' = N⊥ + N∥ γ⁻¹, then divided by √(2.6).
    return contractVector(n, b) / std::sqrt(normalLengthSquared(n, beta));
}

double normalLengthSquared(const Vec3& n, const Vec3& beta) {
    Boost b(beta);
    if (b.isIdentity()) return lengthSquared(n);
    // (2.6) N² − β² N∥² = N⊥² + N∥² (1 − β²) = N⊥² + N∥²/γ².
    Split s = split(n, beta);
    double g = b.gamma();
    return lengthSquared(s.perpendicular) + lengthSquared(s.parallel) / (g * g);
}

Vec3 reflect(const Vec3& incident, const Vec3& normal) {
    // (2.7) as the mirror law, R' = I' − 2 N'(N'·I'); the printed N' − 2 I'(N'·I') swaps I', N'.
    return incident - normal * (2.0 * dot(normal, incident));
}

// ---- Section 3 -------------------------------------------------------------------------------
// √(1 − β²) = 1/γ throughout.

double mirrorReceding(double f0, double beta, double cosPhi) {
    return f0 / (gammaOf(beta) * (1.0 + beta * cosPhi));  // (3.1)
}

double mirrorToCamera(double fMirror, double beta, double cosPhi) {
    return fMirror * gammaOf(beta) * (1.0 + beta * cosPhi);  // (3.2)
}

double mirrorApproaching(double f0, double beta, double cosPhi) {
    return f0 / (gammaOf(beta) * (1.0 - beta * cosPhi));  // (3.4)
}

double mirrorToCameraReceding(double fMirror, double beta, double cosPhi) {
    return fMirror * gammaOf(beta) * (1.0 - beta * cosPhi);  // (3.5)
}

double specularFrequency(double f0) { return f0; }  // (3.3)

double diffuseApproaching(double fObject, double beta, double cosPhi) {
    return fObject * gammaOf(beta) * (1.0 + beta * cosPhi);  // (3.6)
}

double diffuseReceding(double fObject, double beta, double cosPhi) {
    return fObject * gammaOf(beta) * (1.0 - beta * cosPhi);  // (3.7)
}

double diffuseTransverse(double fObject, double beta) {
    return fObject * gammaOf(beta);  // (3.8)
}

double dopplerFactorPaper(const Vec3& beta, const Vec3& towardsReceiver) {
    Boost b(beta);
    if (b.isIdentity()) return 1.0;
    // physics.md 5: D_p = γ (1 + β cos ψ), β cos ψ = β·t̂.
    return b.gamma() * (1.0 + dot(beta, towardsReceiver) / length(towardsReceiver));
}

// ---- Section 4 -------------------------------------------------------------------------------

double headlightEnergy(double eMirror, double beta, double cosPhi) {
    return eMirror * gammaOf(beta) * (1.0 + beta * cosPhi);  // (4.1)
}

double specularEnergy(double eMirror) { return eMirror; }  // (4.2)

// ---- Snapshot fusion ---------------------------------------------------------------------------

double sliceTime(double cameraTime, int j, double delta) { return cameraTime - j * delta; }

bool acceptSlice(double pathLength, int j, double delta, double epsilon) {
    return std::abs(pathLength - j * delta) < epsilon;
}

SliceWindow sliceWindow(double pathLength, int j, double delta, double epsilon) {
    double centre = j * delta - pathLength;
    return {centre - epsilon, centre + epsilon};
}

int sliceCount(double sceneExtentLookback, double delta, int cap, bool* capped) {
    int limit = cap < 1 ? 1 : cap;
    double needed;  // slices needed, as a double so that huge L/δ cannot overflow an int
    if (!(delta > 0) || !std::isfinite(delta) || !std::isfinite(sceneExtentLookback))
        needed = std::numeric_limits<double>::infinity();
    else if (sceneExtentLookback <= 0)
        needed = 1;
    else
        needed = std::ceil(sceneExtentLookback / delta) + 1.0;
    bool hit = needed > double(limit);
    if (capped) *capped = hit;
    return hit ? limit : int(needed);
}

Vec3 contractAboutPivot(const Vec3& restPosition, const Vec3& pivot, const Vec3& beta) {
    Boost b(beta);
    if (b.isIdentity()) return restPosition;
    return pivot + contractVector(restPosition - pivot, b);
}

Vec3 placeAtTime(const Vec3& contracted, const Vec3& beta, double t) {
    return contracted + beta * t;
}

}  // namespace terrell::sfarti2009
