// Trowbridge–Reitz (GGX) microfacet distribution with height-correlated Smith masking and
// visible-normal sampling (Heitz 2018, "Sampling the GGX Distribution of Visible Normals").
#pragma once
#include "core/bsdf/common.h"

namespace terrell {

// glTF's α = roughness², held above 10⁻⁴: roughness 0 is a very narrow lobe, not a delta
// (physics.md 5). The albedo table (energy_compensation.h) is indexed by roughness through it.
inline double ggxAlpha(double roughness) { return std::max(roughness * roughness, 1e-4); }

struct GgxDistribution {
    double alpha = 0.5;  // glTF: alpha = roughness²

    double D(const Vec3& wm) const {
        double c2 = wm.z * wm.z;
        if (c2 <= 0) return 0;
        double a2 = alpha * alpha;
        double t = c2 * (a2 - 1) + 1;
        return a2 / (kPi * t * t);
    }
    double lambda(const Vec3& w) const {
        double c2 = w.z * w.z;
        if (c2 <= 0) return 0;
        double tan2 = std::max(0.0, 1 - c2) / c2;
        return 0.5 * (std::sqrt(1 + alpha * alpha * tan2) - 1);
    }
    double G1(const Vec3& w) const { return 1 / (1 + lambda(w)); }
    double G(const Vec3& wo, const Vec3& wi) const { return 1 / (1 + lambda(wo) + lambda(wi)); }
    // pdf of the visible normal wm seen from w (w.z > 0): G1(w) max(0, w·wm) D(wm) / w.z.
    double pdfVisible(const Vec3& w, const Vec3& wm) const {
        return G1(w) * std::max(0.0, dot(w, wm)) * D(wm) / absCosTheta(w);
    }
    Vec3 sampleVisible(const Vec3& w, double u1, double u2) const {
        Vec3 wh = normalize(Vec3(alpha * w.x, alpha * w.y, w.z));
        double len2 = wh.x * wh.x + wh.y * wh.y;
        Vec3 t1 = len2 > 0 ? Vec3(-wh.y, wh.x, 0) / std::sqrt(len2) : Vec3(1, 0, 0);
        Vec3 t2 = cross(wh, t1);
        double r = std::sqrt(u1), phi = 2 * kPi * u2;
        double p1 = r * std::cos(phi), p2 = r * std::sin(phi);
        double s = 0.5 * (1 + wh.z);
        p2 = (1 - s) * std::sqrt(std::max(0.0, 1 - p1 * p1)) + s * p2;
        Vec3 nh = t1 * p1 + t2 * p2 + wh * std::sqrt(std::max(0.0, 1 - p1 * p1 - p2 * p2));
        return normalize(Vec3(alpha * nh.x, alpha * nh.y, std::max(1e-9, nh.z)));
    }
};

}  // namespace terrell
