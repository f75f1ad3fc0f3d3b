// The one place where special relativity lives (physics.md sections 3, 4.1–4.3, 10).
//
// Boost maps events between the world (the scene's frame) and the rest frame of a velocity group
// or of a moving camera.
// What a ray crossing from one frame to another becomes there (its direction, the photon's
// frequency ratio ρ) is a FrameChange (core/frame_change.h); this file makes them.
// At β = 0 every Boost is the identity and each function returns its input unchanged, exactly.
#pragma once
#include "core/event.h"
#include "core/frame_change.h"
#include "core/vecmath.h"

namespace terrell {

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
