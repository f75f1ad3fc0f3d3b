// The one place where special relativity lives (physics.md sections 3, 4.1–4.3, 10).
//
// Boost maps events between the world (the scene's frame) and the rest frame of a velocity group
// or of a moving camera.
// FrameChange is what the integrator needs when a ray crosses from one frame to another: its
// direction there and the frequency ratio ρ = ν_to / ν_from of the photon on it. From ρ alone
// follow the wavelength scale (λ_to = λ_from / ρ), the radiance factor (L λ⁵ invariant, so
// L_from(λ_from) = ρ⁻⁵ L_to(λ_to)), the solid-angle pdf factor (dΩ ν² invariant, so
// p_to = p_from ρ²) and the distance scale along the ray (σ_to = ρ s_from).
// At β = 0 every Boost is the identity and each function returns its input unchanged, exactly.
#pragma once
#include "core/vecmath.h"
#include "spectral/wavelengths.h"

namespace terrell {

// A point of spacetime, c = 1: t in scene units of length.
struct Event {
    double t = 0;
    Vec3 x;
};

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

class Boost {
public:
    Boost() = default;  // identity (β = 0)
    explicit Boost(const Vec3& beta);

    bool isIdentity() const { return identity_; }
    const Vec3& beta() const { return beta_; }
    double gamma() const { return gamma_; }
    // γ − 1 computed as β²γ²/(1+γ): no cancellation at small β (physics.md 3).
    double gammaMinusOne() const { return gammaMinusOne_; }
    Boost inverse() const;

    // World event -> rest-frame event (physics.md 3), both relative to the origin event.
    Event toRest(const Event& world) const;
    Event toWorld(const Event& rest) const;

    // A backward ("look") direction d of a world ray, i.e. the photon travels along −d,
    // seen in the rest frame: k/|k| with k = d + ((γ−1)/β²)(β·d)β + γβ, ρ = a = γ(1 + β·d)
    // (physics.md 4.1–4.2).
    // Inline, so that a group at rest (the identity, exactly) costs a test and no call.
    FrameChange lookToRest(const Vec3& worldLook) const {
        return identity_ ? FrameChange{worldLook, 1.0}
                         : transformLook(worldLook, beta_, unit_, betaLength_, gamma_, coeff_,
                                         farSide_);
    }
    // A rest-frame look direction ω in the world: the same formula with −β, ρ = b = γ(1 − β·ω)
    // (physics.md 4.4 step 3).
    FrameChange lookToWorld(const Vec3& restLook) const {
        return identity_ ? FrameChange{restLook, 1.0}
                         : transformLook(restLook, -beta_, -unit_, betaLength_, gamma_, coeff_,
                                         farSide_);
    }

private:
    // unit = β/|β| and farSide = 1/(γ²(1+|β|)) = 1 − |β| are the boost's own, worked out
    // once: a look direction changes frame several times per bounce.
    static FrameChange transformLook(const Vec3& look, const Vec3& beta, const Vec3& unit,
                                     double betaLength, double gamma, double coeff,
                                     double farSide);

    bool identity_ = true;
    Vec3 beta_;
    double betaLength_ = 0;
    double gamma_ = 1;
    double gammaMinusOne_ = 0;
    double coeff_ = 0;  // (γ−1)/β² = γ²/(1+γ), finite at β → 0
    Vec3 unit_;          // β̂
    double farSide_ = 0; // 1 − |β| as 1/(γ²(1+|β|)), exact as |β| → 1
};

// The world-frame normal, at any instant, of a body whose rest-frame normal is n: the body is
// contracted by 1/γ along β̂, so its normals transform as covectors, N⊥ + γ N∥ normalised
// (physics.md 6; the paper's (2.5) has N∥/γ instead).
Vec3 contractedNormal(const Vec3& restNormal, const Boost& boost);

// Where the camera at `camera`, at time t_c, sees a pivot whose world line is p0 + β t: the
// point q on the camera's past light cone, q = p0 + β (t_c − |q − camera|) (its retarded
// position; |q − camera| is the look-back distance).
Vec3 apparentPosition(const Vec3& p0, const Vec3& beta, const Vec3& camera, double cameraTime);
// The inverse: the pivot at t = 0 of the world line that the camera sees at q,
// p0 = q − β (t_c − |q − camera|) (physics.md 2, anchor "apparent").
Vec3 pivotSeenAt(const Vec3& q, const Vec3& beta, const Vec3& camera, double cameraTime);

// Doppler factor D = ν_world / ν_rest of a photon reaching the camera along −d from a body
// of velocity β (physics.md 4.2): D = 1/a. D > 1 is a blue shift.
double dopplerFactor(const Vec3& beta, const Vec3& worldLook);

}  // namespace terrell
