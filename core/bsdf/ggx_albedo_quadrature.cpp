#include "core/bsdf/ggx_albedo_quadrature.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace terrell {

namespace {

// Gauss–Legendre nodes and weights on [0, 1] (Newton on the Legendre recurrence).
struct GaussLegendre {
    explicit GaussLegendre(int n) : x(n), w(n) {
        for (int i = 0; i < n; ++i) {
            double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1;
            for (int it = 0; it < 100; ++it) {
                double p1 = 1, p2 = 0;
                for (int j = 1; j <= n; ++j) {
                    const double p3 = p2;
                    p2 = p1;
                    p1 = ((2 * j - 1) * z * p2 - (j - 1) * p3) / j;
                }
                dp = n * (z * p1 - p2) / (z * z - 1);
                const double step = p1 / dp;
                z -= step;
                if (std::abs(step) < 1e-15) break;
            }
            x[i] = 0.5 * (1 - z);
            w[i] = 1 / ((1 - z * z) * dp * dp);
        }
    }
    std::vector<double> x, w;
};

// The albedo of physics.md 14.2 at one (μ, roughness): over the half vector, its polar angle by
// GGX's own cumulative distribution t = tan²θm / (α² + tan²θm) (D cos θm dωm = dt dφ / 2π),
// substituted once more, t = 1 − (1 − v)², to absorb the 1/√(1 − t) of (wo·wm)/cos θm at grazing
// views; for each φ up to the exact edge where the reflection reaches the horizon, so that no
// panel straddles the jump there. The integrand G2 (wo·wm) / (μo cos θm) is then smooth.
GgxAlbedo albedoByQuadrature(double mu, double roughness, const GaussLegendre& gl) {
    constexpr int kPhiPanels = 2, kVPanels = 2;
    const GgxDistribution d{ggxAlpha(roughness)};
    const double a2 = d.alpha * d.alpha, s = std::sqrt(std::max(0.0, 1 - mu * mu));
    const Vec3 wo(s, 0, mu);
    const double lambdaO = d.lambda(wo);
    const int n = int(gl.x.size());
    GgxAlbedo sum;
    for (int p = 0; p < kPhiPanels; ++p)
        for (int k = 0; k < n; ++k) {
            // φ over [0, π], the half the other mirrors; dφ/π with the weight below.
            const double phi = kPi * (p + gl.x[k]) / kPhiPanels, wPhi = gl.w[k] / kPhiPanels;
            const double cosPhi = std::cos(phi), sinPhi = std::sin(phi);
            // wi.z = μo cos 2θm + sin θo cos φ sin 2θm > 0 ⇔ θm < θmax.
            const double thetaMax = 0.5 * (std::atan2(s * cosPhi, mu) + kPi / 2);
            double tMax = 1;
            if (thetaMax < kPi / 2) {
                const double t2 = std::tan(thetaMax) * std::tan(thetaMax);
                tMax = t2 / (a2 + t2);
            }
            const double vMax = 1 - std::sqrt(1 - tMax);
            for (int q = 0; q < kVPanels; ++q)
                for (int j = 0; j < n; ++j) {
                    const double v = vMax * (q + gl.x[j]) / kVPanels;
                    const double t = 1 - (1 - v) * (1 - v);
                    if (t >= 1) continue;
                    const double wv = gl.w[j] * vMax / kVPanels * 2 * (1 - v);
                    const double cosM = 1 / std::sqrt(1 + a2 * t / (1 - t));
                    const double sinM = std::sqrt(std::max(0.0, 1 - cosM * cosM));
                    const Vec3 wm(sinM * cosPhi, sinM * sinPhi, cosM);
                    const double cosH = dot(wo, wm);
                    const Vec3 wi = wm * (2 * cosH) - wo;
                    if (wi.z <= 0 || cosH <= 0) continue;
                    const double g = wPhi * wv * cosH / (mu * cosM * (1 + lambdaO + d.lambda(wi)));
                    const double sw = schlickWeight(cosH);
                    sum.a += g * (1 - sw);
                    sum.b += g * sw;
                }
        }
    return sum;
}

}  // namespace

// 16 points a panel: the albedo to ~10⁻⁴ (32 agree with it to 3 · 10⁻⁵ below 80°), in a
// tenth of a second or so on two cores.
GgxAlbedoNodes ggxAlbedoByQuadrature() {
    constexpr int kMu = GgxAlbedoTable::kMu, kRoughness = GgxAlbedoTable::kRoughness;
    GgxAlbedoNodes t{std::vector<GgxAlbedo>(kMu * kRoughness), std::vector<GgxAlbedo>(kRoughness)};
    const GaussLegendre gl(16);
    const GaussLegendre cell(3);  // exact for the interpolant times μ dμ = 2 x³ dx: degree 4
    auto fillRow = [&](int i) {
        const double roughness = double(i) / (kRoughness - 1);
        GgxAlbedo* row = &t.nodes[i * kMu];
        for (int j = 0; j < kMu; ++j) {
            GgxAlbedo e = albedoByQuadrature(GgxAlbedoTable::muOfNode(j), roughness, gl);
            // The single lobe cannot gain energy; the quadrature's last digits may say it does.
            e.a = std::clamp(e.a, 0.0, 1.0);
            e.b = std::clamp(e.b, 0.0, 1.0 - e.a);
            row[j] = e;
        }
        // 2∫ g μ dμ = ∫ 4 x³ g dx over the cells of x = √μ, where g is linear.
        GgxAlbedo avg;
        for (int j = 0; j + 1 < kMu; ++j)
            for (int k = 0; k < 3; ++k) {
                const double f = cell.x[k], x = (j + f) / (kMu - 1);
                const double w = cell.w[k] * 4 * x * x * x / (kMu - 1);
                avg.a += w * (row[j].a + f * (row[j + 1].a - row[j].a));
                avg.b += w * (row[j].b + f * (row[j + 1].b - row[j].b));
            }
        t.averages[i] = avg;
    };
    tbb::parallel_for(0, kRoughness, fillRow);
    return t;
}

}  // namespace terrell
