// The directional albedo of single-scattering GGX, tabulated once, and the energy-conserving
// terms of the glTF model built from it (physics.md 14): Kulla and Conty's (2017) multiple-
// scattering lobe and the coupled diffuse base of Kelemen and Szirmay-Kalos (2001).
#pragma once
#include <algorithm>

#include "core/bsdf/microfacet.h"

namespace terrell {

// The albedo ∫ f_ss(wo, wi) cos θi dωi of the glTF GGX lobe (height-correlated Smith, α =
// ggxAlpha(roughness)) with Schlick's Fresnel F = F0 (1 − s) + F90 s, s = (1 − wo·wm)⁵, is
// F0 a + F90 b; with F = 1 it is e = a + b.
struct GgxAlbedo {
    double a = 0, b = 0;
    double e() const { return a + b; }
};

// a and b at 64 × 64 nodes over √μ and roughness, by deterministic quadrature when terrell is
// built (physics.md 14.2; ggx_albedo_quadrature.h), compiled in; between nodes bilinear. The hemispherical averages 2∫ · μ dμ are those of
// the interpolated functions, exactly: the multiple-scattering and diffuse terms normalised by
// them then conserve the energy the table says the single lobe loses, to rounding.
class GgxAlbedoTable {
public:
    static constexpr int kMu = 64, kRoughness = 64;
    static const GgxAlbedoTable& get();
    // The μ of node j (i/63 is the roughness of row i); the node itself and the row's average.
    static double muOfNode(int j) {
        const double x = double(j) / (kMu - 1);
        return std::max(x * x, 1e-4);  // the edge node, θ = 90°, just inside
    }
    const GgxAlbedo& node(int i, int j) const { return nodes_[i * kMu + j]; }
    const GgxAlbedo& average(int i) const { return averages_[i]; }

    // The table at one roughness: the row pair and weight found once per BSDF evaluation.
    class Slice {
    public:
        GgxAlbedo at(double mu) const;  // μ = cos θ, clamped to [0, 1]
        const GgxAlbedo& average() const { return average_; }

    private:
        friend class GgxAlbedoTable;
        const GgxAlbedo* row0_ = nullptr;
        const GgxAlbedo* row1_ = nullptr;
        double w_ = 0;
        GgxAlbedo average_;
    };
    Slice slice(double roughness) const;

private:
    GgxAlbedoTable();
    const GgxAlbedo* nodes_;     // [i kMu + j]
    const GgxAlbedo* averages_;  // [i]
};

// Kulla and Conty's colour of the multiply scattered energy for a Fresnel whose hemispherical
// average is fAvg, on a lobe of average albedo eAvg: F_avg² E_avg / (1 − F_avg (1 − E_avg)), the
// sum over the bounces k ≥ 2 of F_avg^k E_avg (1 − E_avg)^(k−1) relative to its value at F = 1.
inline double multipleScatteringFresnel(double fAvg, double eAvg) {
    return fAvg * fAvg * eAvg / (1 - fAvg * (1 - eAvg));
}

// 2∫ F(μ) μ dμ of Schlick's Fresnel: F0 + (F90 − F0) 2∫ (1 − μ)⁵ μ dμ = F0 + (F90 − F0)/21.
inline double schlickAverage(double f0, double f90) { return f0 + (f90 - f0) * (1.0 / 21); }

}  // namespace terrell
