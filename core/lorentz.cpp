#include "core/lorentz.h"

#include <cmath>

namespace terrell {

Boost::Boost(const Vec3& beta) : beta_(beta) {
    double b2 = lengthSquared(beta);
    identity_ = b2 == 0.0;
    betaLength_ = std::sqrt(b2);
    // 1 − β² as (1 − |β|)(1 + |β|): exact to the last bit as |β| → 1.
    double oneMinusB2 = (1.0 - betaLength_) * (1.0 + betaLength_);
    gamma_ = 1.0 / std::sqrt(oneMinusB2);
    gammaMinusOne_ = b2 * gamma_ * gamma_ / (1.0 + gamma_);
    coeff_ = gamma_ * gamma_ / (1.0 + gamma_);
    if (!identity_) {
        unit_ = beta / betaLength_;
        farSide_ = 1.0 / (gamma_ * gamma_ * (1.0 + betaLength_));
    }
}

Boost Boost::inverse() const { return Boost(-beta_); }

Event Boost::toRest(const Event& e) const {
    if (identity_) return e;
    double bx = dot(beta_, e.x);
    return {gamma_ * (e.t - bx), e.x + beta_ * (coeff_ * bx - gamma_ * e.t)};
}

Event Boost::toWorld(const Event& e) const {
    if (identity_) return e;
    double bx = dot(beta_, e.x);
    return {gamma_ * (e.t + bx), e.x + beta_ * (coeff_ * bx + gamma_ * e.t)};
}

FrameChange Boost::transformLook(const Vec3& d, const Vec3& beta, const Vec3& unit,
                                 double betaLength, double gamma, double coeff, double farSide) {
    double bd = dot(beta, d);
    Vec3 k = d + beta * (coeff * bd + gamma);
    // 1 + β·d cancels when d is nearly −β̂ and |β| → 1. With u = β̂, |d| = 1:
    // 1 + β·d = (1 − |β|) + |β| (1 + u·d) = 1/(γ²(1+|β|)) + |β| |d + u|²/2, a sum of
    // non-negative terms (physics.md 3: "compute 1 − β·d stably").
    double onePlusBd = farSide + 0.5 * betaLength * lengthSquared(d + unit);
    return {normalize(k), gamma * onePlusBd};
}

Vec3 contractedNormal(const Vec3& n, const Boost& b) {
    if (b.isIdentity()) return n;
    Vec3 u = b.beta() / length(b.beta());
    return normalize(n + u * (dot(u, n) * b.gammaMinusOne()));
}

Vec3 apparentPosition(const Vec3& p0, const Vec3& beta, const Vec3& camera, double tc) {
    // u = q − camera = A − β r with A = p0 − camera + β t_c and r = |u|: squaring,
    // (1 − β²) r² + 2 (A·β) r − |A|² = 0, whose non-negative root is the look-back distance.
    Vec3 A = p0 - camera + beta * tc;
    double ab = dot(A, beta), a2 = lengthSquared(A);
    double oneMinusB2 = 1 - lengthSquared(beta);  // 1/γ²
    double r = (-ab + std::sqrt(ab * ab + oneMinusB2 * a2)) / oneMinusB2;
    return camera + A - beta * r;
}

Vec3 pivotSeenAt(const Vec3& q, const Vec3& beta, const Vec3& camera, double tc) {
    return q - beta * (tc - length(q - camera));
}

double dopplerFactor(const Vec3& beta, const Vec3& worldLook) {
    return 1.0 / Boost(beta).lookToRest(worldLook).rho;
}

}  // namespace terrell
