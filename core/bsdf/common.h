// Shared vocabulary of the BSDFs. All directions are in the local shading frame (z = normal)
// and point away from the surface: wo towards the previous path vertex, wi towards the next.
// Everything is evaluated in the rest frame of the surface (physics.md 4.4 step 2).
#pragma once
#include <cmath>
#include <optional>

#include "core/vecmath.h"
#include "spectral/sampled_spectrum.h"

namespace terrell {

struct BsdfSample {
    SampledSpectrum f;       // BSDF value (for delta lobes: the weight such that f·|cos|/pdf is right)
    Vec3 wi;
    double pdf = 0;          // solid angle, or the discrete lobe probability for delta lobes
    bool delta = false;
    bool transmission = false;
};

// f(wo, wi) and the pdf with which sample() picks wi, evaluated together (Bsdf::evaluate): the
// integrator needs both for every light sample (MIS), and they share most of their work.
struct BsdfValue {
    SampledSpectrum f;
    double pdf = 0;
};

inline double cosTheta(const Vec3& w) { return w.z; }
inline double absCosTheta(const Vec3& w) { return std::abs(w.z); }
inline bool sameHemisphere(const Vec3& a, const Vec3& b) { return a.z * b.z > 0; }
inline Vec3 reflectZ(const Vec3& w) { return {-w.x, -w.y, w.z}; }

inline Vec3 sampleCosineHemisphere(double u1, double u2) {
    // Concentric disk mapping (Shirley & Chiu 1997), lifted to the hemisphere.
    double a = 2 * u1 - 1, b = 2 * u2 - 1;
    double r = 0, phi = 0;
    if (a != 0 || b != 0) {
        if (std::abs(a) > std::abs(b)) {
            r = a;
            phi = (kPi / 4) * (b / a);
        } else {
            r = b;
            phi = kPi / 2 - (kPi / 4) * (a / b);
        }
    }
    double x = r * std::cos(phi), y = r * std::sin(phi);
    return {x, y, std::sqrt(std::max(0.0, 1 - x * x - y * y))};
}

// Schlick's (1994) Fresnel weight (1 − cos θ)⁵, cos θ clamped to [0, 1], by multiplications
// (std::pow through libm was a tenth of a glTF BSDF's evaluation, twice over).
inline double schlickWeight(double cosTheta) {
    const double x = std::clamp(1 - cosTheta, 0.0, 1.0), x2 = x * x;
    return x2 * x2 * x;
}

// Unpolarised Fresnel reflectance of a smooth dielectric; eta = n_transmitted / n_incident,
// cosI > 0 on the incident side.
inline double fresnelDielectric(double cosI, double eta) {
    cosI = std::clamp(cosI, -1.0, 1.0);
    if (cosI < 0) {
        eta = 1 / eta;
        cosI = -cosI;
    }
    double sin2T = (1 - cosI * cosI) / (eta * eta);
    if (sin2T >= 1) return 1;  // total internal reflection
    double cosT = std::sqrt(1 - sin2T);
    double rs = (cosI - eta * cosT) / (cosI + eta * cosT);
    double rp = (eta * cosI - cosT) / (eta * cosI + cosT);
    return 0.5 * (rs * rs + rp * rp);
}

// Refraction of w about n (same side as w) with relative index eta; false on TIR.
inline bool refract(const Vec3& w, const Vec3& n, double eta, Vec3* wt) {
    double cosI = dot(n, w);
    double sin2T = std::max(0.0, 1 - cosI * cosI) / (eta * eta);
    if (sin2T >= 1) return false;
    double cosT = std::sqrt(1 - sin2T);
    *wt = -w / eta + n * (cosI / eta - cosT);
    return true;
}

}  // namespace terrell
