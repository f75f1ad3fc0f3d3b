#include "core/starfield.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/doppler_rule.h"
#include "core/visibility.h"

namespace terrell {

namespace {
constexpr double kSecondRadiation = 1.438776877503933e7;  // c₂ = h c / k_B, nm·K
constexpr double kLambdaV = 545.0;                        // nm: where irradianceV is given
}  // namespace

Starfield::Starfield(const std::vector<StarDesc>& stars, const Camera& camera,
                     const VisibilityStrategy& visibility, const DopplerRule& doppler,
                     const PixelBounds& bounds)
    : width_(bounds.width()) {
    for (const StarDesc& star : stars) {
        // The star's light arrives along −d; in the camera's frame it is seen along k̂ with
        // ρ = ν_camera / ν_world = D (physics.md 4.2, 10).
        const FrameChange seen = camera.frame().lookToRest(star.direction);
        const std::optional<Vec2> raster = camera.rasterOf(seen.direction);
        if (!raster) continue;
        const int px = int(std::floor(raster->x)), py = int(std::floor(raster->y));
        if (px < bounds.x0 || px >= bounds.x1 || py < bounds.y0 || py >= bounds.y1) continue;
        // Occluded by the scene on the camera's past light cone: a shadow ray to infinity from
        // the exposure event, through the model's visibility strategy.
        if (visibility.occluded({camera.exposure(), star.direction, -1, {}, 0.0},
                                std::numeric_limits<double>::infinity()))
            continue;
        // The rule's shift of that light: D under `exact`; none under `none`, which then sees
        // aberration alone. E_camera(λ) = (radiance ρ⁵) · (solid angle 1/D²) · E_world(ρ λ):
        // D³ E_world(D λ) under `exact` (receivedIrradianceFactor), E_world(λ)/D² under `none`.
        const bool shifts =
            doppler.fromCamera({camera.exposure(), star.direction, 1.0 / seen.rho}).rho != 1.0;
        const double r = shifts ? seen.rho : 1.0, r2 = r * r;
        const double factor = shifts ? seen.receivedIrradianceFactor() : 1.0 / seen.pdfFactor();
        // E_world(λ) = E_V · B(λ, T)/B(λ_V, T), B(λ, T) ∝ λ⁻⁵ / (exp(c₂/(λT)) − 1): at ρλ,
        // E_V λ_V⁵ (exp(c₂/(λ_V T)) − 1) ρ⁻⁵ λ⁻⁵ / (exp(c₂/(ρ λ T)) − 1).
        const double lv2 = kLambdaV * kLambdaV;
        const double shape = lv2 * lv2 * kLambdaV * std::expm1(kSecondRadiation / (kLambdaV * star.temperature));
        Seen s;
        s.pixel = (py - bounds.y0) * width_ + (px - bounds.x0);
        s.doppler = r;
        s.amplitude = factor * star.irradianceV * shape / (r2 * r2 * r) /
                      camera.pixelSolidAngle(seen.direction);
        s.k = kSecondRadiation / (r * star.temperature);
        if (std::isfinite(s.amplitude) && s.amplitude > 0) seen_.push_back(s);
    }
    std::stable_sort(seen_.begin(), seen_.end(),
                     [](const Seen& a, const Seen& b) { return a.pixel < b.pixel; });
}

void Starfield::addRadiance(int x, int y, const SampledWavelengths& lambda, SampledSpectrum& L) const {
    if (seen_.empty()) return;
    const int pixel = y * width_ + x;
    auto it = std::lower_bound(seen_.begin(), seen_.end(), pixel,
                               [](const Seen& s, int p) { return s.pixel < p; });
    for (; it != seen_.end() && it->pixel == pixel; ++it)
        for (int i = 0; i < lambda.size(); ++i) {
            const double l = lambda[i], l2 = l * l;
            L[i] += it->amplitude / (l2 * l2 * l * std::expm1(it->k / l));
        }
}

}  // namespace terrell
