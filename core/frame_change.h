// FrameChange: what a ray that crosses from one frame to another is in the destination frame —
// its direction there and the frequency ratio ρ = ν_to / ν_from of the photon on it
// (physics.md 4.2). From ρ alone follow the wavelength scale (λ_to = λ_from / ρ), the radiance
// factor (L λ⁵ invariant, so L_from(λ_from) = ρ⁻⁵ L_to(λ_to)), the solid-angle pdf factor
// (dΩ ν² invariant, so p_to = p_from ρ²) and the distance scale along the ray
// (σ_to = ρ s_from). Boost (core/lorentz.h) makes them; everything that changes frame uses
// them, so that these factors live here and nowhere else.
#pragma once
#include "core/vecmath.h"
#include "spectral/wavelengths.h"

namespace terrell {

// A ray crossing a frame boundary, seen in the destination frame.
struct FrameChange {
    Vec3 direction;     // unit, in the destination frame
    double rho = 1.0;   // ν_to / ν_from for the photon travelling along −direction

    // No shift: the wavelengths and every factor below are exactly the identity.
    bool unshifted() const { return rho == 1.0; }
    double lambdaScale() const { return 1.0 / rho; }   // λ_to = λ_from · lambdaScale()
    // A path's throughput (or a radiance) at λ_from, expressed at λ_to (L λ⁵ invariant,
    // physics.md 4.3): L_from(λ_from) = radianceFactor() · L_to(λ_to).
    double radianceFactor() const {
        double r2 = rho * rho;
        return 1.0 / (r2 * r2 * rho);
    }
    // What a receiver in the destination frame gets from a source in the source frame, per
    // unit wavelength at λ_to, as a multiple of the source's value at λ_from = ρ λ_to:
    // radiance ρ⁵ (L λ⁵ invariant); the irradiance of a delta (point) light ρ³ (physics.md 4.3,
    // E⊥,rest(λ) = f³ E⊥,world(f λ) with f = ρ).
    double receivedRadianceFactor() const {
        double r2 = rho * rho;
        return r2 * r2 * rho;
    }
    double receivedIrradianceFactor() const { return rho * rho * rho; }
    double pdfFactor() const { return rho * rho; }      // p_to = p_from · pdfFactor() (dΩ ν²)
};

// The wavelengths of a path in the destination frame, λ_to = λ_from/ρ (all of them alike,
// physics.md 4.4), and those of the source a destination-frame λ_to came from, λ_from = ρ λ_to.
// Unshifted changes return their input, bit for bit.
inline SampledWavelengths inDestination(const SampledWavelengths& l, const FrameChange& fc) {
    return fc.unshifted() ? l : l.scaled(fc.lambdaScale());
}
inline SampledWavelengths inSource(const SampledWavelengths& l, const FrameChange& fc) {
    return fc.unshifted() ? l : l.scaled(fc.rho);
}

// A → B followed by B → C is A → C: frequency ratios multiply.
inline FrameChange then(const FrameChange& ab, const FrameChange& bc) {
    return {bc.direction, ab.rho * bc.rho};
}

}  // namespace terrell
