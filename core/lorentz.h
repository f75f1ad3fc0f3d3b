// The one place where special relativity lives (physics.md sections 3, 4.1–4.3).
//
// Boost maps events between the world (camera) frame and the rest frame of a velocity group.
// FrameChange is what the integrator needs when a ray crosses from one frame to another: its
// direction there and the frequency ratio ρ = ν_to / ν_from of the photon on it. From ρ alone
// follow the wavelength scale (λ_to = λ_from / ρ), the radiance factor (L λ⁵ invariant, so
// L_from(λ_from) = ρ⁻⁵ L_to(λ_to)), the solid-angle pdf factor (dΩ ν² invariant, so
// p_to = p_from ρ²) and the distance scale along the ray (σ_to = ρ s_from).
// At β = 0 every Boost is the identity and each function returns its input unchanged, exactly.
#pragma once
#include "core/vecmath.h"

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

    double lambdaScale() const { return 1.0 / rho; }   // λ_to = λ_from · lambdaScale()
    double radianceFactor() const {                     // L_from = radianceFactor() · L_to
        double r2 = rho * rho;
        return 1.0 / (r2 * r2 * rho);
    }
    double pdfFactor() const { return rho * rho; }      // p_to = p_from · pdfFactor()
};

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
    FrameChange lookToRest(const Vec3& worldLook) const;
    // A rest-frame look direction ω in the world: the same formula with −β, ρ = b = γ(1 − β·ω)
    // (physics.md 4.4 step 3).
    FrameChange lookToWorld(const Vec3& restLook) const;

private:
    static FrameChange transformLook(const Vec3& look, const Vec3& beta, double betaLength,
                                     double gamma, double coeff);

    bool identity_ = true;
    Vec3 beta_;
    double betaLength_ = 0;
    double gamma_ = 1;
    double gammaMinusOne_ = 0;
    double coeff_ = 0;  // (γ−1)/β² = γ²/(1+γ), finite at β → 0
};

// Doppler factor D = ν_world / ν_rest of a photon reaching the camera along −d from a body
// of velocity β (physics.md 4.2): D = 1/a. D > 1 is a blue shift.
double dopplerFactor(const Vec3& beta, const Vec3& worldLook);

}  // namespace terrell
