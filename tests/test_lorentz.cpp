// core/lorentz: the boost and the frame change of a ray, against textbook forms computed here.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/lorentz.h"

using namespace terrell;

namespace {

// Textbook boost matrix Λ (Jackson 11.19) applied to a 4-vector (t, x).
void textbookBoost(const Vec3& b, const double in[4], double out[4]) {
    double b2 = dot(b, b), g = 1 / std::sqrt(1 - b2);
    double L[4][4];
    L[0][0] = g;
    for (int i = 0; i < 3; ++i) {
        L[0][i + 1] = L[i + 1][0] = -g * b[i];
        for (int j = 0; j < 3; ++j)
            L[i + 1][j + 1] = (i == j ? 1.0 : 0.0) + (b2 > 0 ? (g - 1) * b[i] * b[j] / b2 : 0.0);
    }
    for (int r = 0; r < 4; ++r) {
        out[r] = 0;
        for (int c = 0; c < 4; ++c) out[r] += L[r][c] * in[c];
    }
}

Vec3 randomUnit(std::mt19937_64& rng) {
    std::normal_distribution<double> n;
    return normalize(Vec3(n(rng), n(rng), n(rng)));
}

}  // namespace

TEST(Lorentz, EventRoundTripTo1e12) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1), speed(0, 0.9999);
    for (int k = 0; k < 2000; ++k) {
        Boost b(randomUnit(rng) * speed(rng));
        Event e{10 * u(rng), Vec3(10 * u(rng), 10 * u(rng), 10 * u(rng))};
        Event back = b.toWorld(b.toRest(e));
        double scale = 1 + std::abs(e.t) + length(e.x);
        EXPECT_NEAR(back.t, e.t, 1e-12 * scale * b.gamma() * b.gamma());
        EXPECT_LT(length(back.x - e.x), 1e-12 * scale * b.gamma() * b.gamma());
    }
}

TEST(Lorentz, EventMatchesTextbookMatrixAndKeepsInterval) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1), speed(0, 0.99);
    for (int k = 0; k < 500; ++k) {
        Vec3 beta = randomUnit(rng) * speed(rng);
        Event e{u(rng), Vec3(u(rng), u(rng), u(rng))};
        double in[4] = {e.t, e.x.x, e.x.y, e.x.z}, out[4];
        textbookBoost(beta, in, out);
        Event r = Boost(beta).toRest(e);
        EXPECT_NEAR(r.t, out[0], 1e-12 * Boost(beta).gamma());
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.x[i], out[i + 1], 1e-12 * Boost(beta).gamma());
        double s0 = e.t * e.t - dot(e.x, e.x), s1 = r.t * r.t - dot(r.x, r.x);
        EXPECT_NEAR(s0, s1, 1e-11 * Boost(beta).gamma() * Boost(beta).gamma());
    }
}

TEST(Lorentz, LookDirectionMatchesBoostedPhotonMomentum) {
    // A photon travelling along −d has 4-momentum ν(1, −d); boost it with Λ and read off the
    // rest-frame frequency ratio and look direction.
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> speed(0, 0.999);
    for (int k = 0; k < 1000; ++k) {
        Vec3 beta = randomUnit(rng) * speed(rng), d = randomUnit(rng);
        double p[4] = {1, -d.x, -d.y, -d.z}, q[4];
        textbookBoost(beta, p, q);
        FrameChange fc = Boost(beta).lookToRest(d);
        EXPECT_NEAR(fc.rho, q[0], 1e-12 * q[0]);
        Vec3 look = Vec3(-q[1], -q[2], -q[3]) / q[0];
        EXPECT_LT(length(fc.direction - look), 1e-11);
        EXPECT_NEAR(length(fc.direction), 1.0, 1e-14);
    }
}

TEST(Lorentz, DirectionAndWavelengthRoundTripTo1e12) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> speed(0, 0.9999);
    for (int k = 0; k < 5000; ++k) {
        Boost b(randomUnit(rng) * speed(rng));
        Vec3 d = randomUnit(rng);
        FrameChange in = b.lookToRest(d), out = b.lookToWorld(in.direction);
        EXPECT_LT(length(out.direction - d), 1e-12 * b.gamma());
        EXPECT_NEAR(in.rho * out.rho, 1.0, 1e-12 * b.gamma());
        double lambda = 550.0;
        double back = lambda * in.lambdaScale() * out.lambdaScale();
        EXPECT_NEAR(back, lambda, 1e-12 * lambda * b.gamma());
    }
}

TEST(Lorentz, DopplerFactorClosedForms) {
    for (double beta : {0.1, 0.5, 0.9, 0.9999}) {
        double gamma = 1 / std::sqrt(1 - beta * beta);
        for (Vec3 axis : {Vec3(1, 0, 0), normalize(Vec3(1, -2, 0.5))}) {
            Vec3 b = axis * beta;
            Vec3 perp = normalize(cross(axis, Vec3(0.3, 0.4, 0.5)));
            // Transverse in the camera frame (β·d = 0): D = 1/γ, a red shift (physics.md 4.2).
            EXPECT_NEAR(dopplerFactor(b, perp), 1 / gamma, 1e-12);
            // Approaching head-on (looking against the motion): D = √((1+β)/(1−β)).
            EXPECT_NEAR(dopplerFactor(b, -axis), std::sqrt((1 + beta) / (1 - beta)),
                        1e-10 * std::sqrt((1 + beta) / (1 - beta)));
            // Receding: D = √((1−β)/(1+β)).
            EXPECT_NEAR(dopplerFactor(b, axis), std::sqrt((1 - beta) / (1 + beta)), 1e-12);
        }
    }
}

TEST(Lorentz, StableAtExtremeSpeed) {
    double beta = 0.9999;
    Boost b(Vec3(0, 0, beta));
    EXPECT_NEAR(b.gamma(), 70.71244595191452, 1e-8);
    EXPECT_NEAR(b.gammaMinusOne(), 69.71244595191452, 1e-8);
    // a = γ(1 + β·d) for d = −β̂ is γ(1−β) = √((1−β)/(1+β)), computed here without cancellation.
    FrameChange fc = b.lookToRest(Vec3(0, 0, -1));
    EXPECT_NEAR(fc.rho, std::sqrt((1 - beta) / (1 + beta)), 1e-15);  // 1 − β is exact (Sterbenz)
    EXPECT_TRUE(std::isfinite(fc.radianceFactor()));
    EXPECT_NEAR(fc.direction.z, -1.0, 1e-15);
    // Tiny speeds: γ − 1 ≈ β²/2 must not be lost to rounding.
    Boost slow(Vec3(1e-9, 0, 0));
    EXPECT_NEAR(slow.gammaMinusOne(), 0.5e-18, 1e-30);
}

TEST(Lorentz, IdentityIsExact) {
    Boost b;
    Vec3 d = normalize(Vec3(0.1, 0.7, -0.3));
    FrameChange fc = b.lookToRest(d);
    EXPECT_EQ(fc.rho, 1.0);
    EXPECT_EQ(fc.direction.x, d.x);
    EXPECT_EQ(fc.direction.y, d.y);
    EXPECT_EQ(fc.direction.z, d.z);
    EXPECT_EQ(fc.radianceFactor(), 1.0);
    Event e{1.5, Vec3(0.25, -3, 7)};
    EXPECT_EQ(b.toRest(e).t, e.t);
    EXPECT_EQ(b.toRest(e).x.y, e.x.y);
}

TEST(Lorentz, FrameChangeFactors) {
    FrameChange fc{Vec3(0, 0, 1), 2.0};
    EXPECT_DOUBLE_EQ(fc.lambdaScale(), 0.5);
    EXPECT_DOUBLE_EQ(fc.radianceFactor(), 1.0 / 32.0);  // L λ⁵ invariant
    EXPECT_DOUBLE_EQ(fc.pdfFactor(), 4.0);               // dΩ ν² invariant
    FrameChange ab{Vec3(1, 0, 0), 3.0}, bc{Vec3(0, 1, 0), 0.5};
    EXPECT_DOUBLE_EQ(then(ab, bc).rho, 1.5);
    EXPECT_EQ(then(ab, bc).direction.y, 1.0);
}

// The retarded position of a moving pivot and its inverse, by hand: a pivot at (4.8, 0, −8) at
// t = 0 moving at 0.6 c along x is seen from the origin at t_c = 0 where it was 8 m of light-
// travel earlier, 0.6 · 8 = 4.8 m back: at (0, 0, −8). In general q = p0 + β (t_c − |q − c|).
TEST(Lorentz, ApparentPositionOfAMovingPivot) {
    const Vec3 beta(0.6, 0, 0);
    Vec3 q = apparentPosition(Vec3(4.8, 0, -8), beta, Vec3(), 0.0);
    EXPECT_NEAR(q.x, 0, 1e-12);
    EXPECT_NEAR(q.y, 0, 1e-12);
    EXPECT_NEAR(q.z, -8, 1e-12);
    Vec3 p0 = pivotSeenAt(Vec3(0, 0, -8), beta, Vec3(), 0.0);
    EXPECT_NEAR(p0.x, 4.8, 1e-12);
    EXPECT_NEAR(p0.z, -8, 1e-12);
    for (Vec3 b : {Vec3(0.3, -0.4, 0.5), Vec3(0, 0, 0.99), Vec3(0, 0, -0.99), Vec3()}) {
        const Vec3 camera(1, 1, 1), pivot(-3, 2, -20);
        const double tc = 2.5;
        Vec3 seen = apparentPosition(pivot, b, camera, tc);
        Vec3 back = pivot + b * (tc - length(seen - camera));  // the defining equation
        EXPECT_NEAR(length(back - seen), 0, 1e-9);
        EXPECT_NEAR(length(pivotSeenAt(seen, b, camera, tc) - pivot), 0, 1e-9);
    }
}
