#include "core/starfield.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/doppler_rule.h"
#include "core/visibility.h"

namespace terrell {

namespace {
constexpr double kLambdaV = 545.0;  // nm: where irradianceV is given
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
        // What the rule shifts of that light is what it shifts of a camera ray along it (`none`:
        // nothing, aberration alone): E_camera(λ) = ρ⁵ (radiance) · D⁻² (the solid angle it is
        // seen in, dΩ ν² invariant, whatever the rule) · E_world(ρ λ) — under `exact`
        // D³ E_world(D λ) (physics.md 10.4).
        const FrameChange ray = doppler.fromCamera({camera.exposure(), star.direction, 1.0 / seen.rho});
        const FrameChange toCamera{seen.direction, 1.0 / ray.rho};
        // E_world(λ) = E_V · B(λ, T) / B(λ_V, T).
        const Spectrum shape = Spectrum::blackbody(star.temperature);
        Seen s;
        s.pixel = (py - bounds.y0) * width_ + (px - bounds.x0);
        s.doppler = toCamera.rho;
        s.toCamera = toCamera;
        s.irradiance = shape.scaled(star.irradianceV / shape(kLambdaV));
        s.factor = toCamera.receivedRadianceFactor() / seen.pdfFactor() / camera.pixelSolidAngle(seen.direction);
        if (std::isfinite(s.factor) && s.factor > 0 && star.irradianceV > 0) seen_.push_back(s);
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
        L += it->irradiance.sample(inSource(lambda, it->toCamera)) * it->factor;
}

}  // namespace terrell
