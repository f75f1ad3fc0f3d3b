// core/sfarti2009: the seed paper's equations (2.5)–(2.7), (3.1)–(3.8), (4.1)–(4.2) and the
// snapshot-fusion helpers. Every expected value is worked out by hand in the comments from the
// paper's printed formula (A. Sfarti 2009, docs/physics.md 5) with the
// conventions of physics.md 5, never by the function under test. Where the paper disagrees
// with exact SR (physics.md 6) both values are asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/lorentz.h"
#include "core/sfarti2009.h"

using namespace terrell;
namespace sp = terrell::sfarti2009;

namespace {

constexpr double kTol = 1e-14;

void expectNear(const Vec3& got, const Vec3& want, double tol = kTol) {
    EXPECT_NEAR(got.x, want.x, tol);
    EXPECT_NEAR(got.y, want.y, tol);
    EXPECT_NEAR(got.z, want.z, tol);
}

void expectExactly(const Vec3& got, const Vec3& want) {
    EXPECT_EQ(got.x, want.x);
    EXPECT_EQ(got.y, want.y);
    EXPECT_EQ(got.z, want.z);
}

// Throughout: β = 0.6 → γ = 1/√(1 − 0.36) = 1/0.8 = 1.25, √(1 − β²) = 1/γ = 0.8.
// Oblique velocity: β = (0, 0.36, 0.48), |β| = 0.6, β̂ = (0, 0.6, 0.8), same γ.
const Vec3 kBetaX(0.6, 0, 0);
const Vec3 kBetaOblique(0, 0.36, 0.48);

}  // namespace

// ---- (2.5) --------------------------------------------------------------------------------

TEST(Sfarti2009, Eq2_5_NormalAlongBetaStaysUnitAlongBeta) {
    // N = (1,0,0) ∥ β: N∥ = N, N⊥ = 0, N' = N/γ = (0.8, 0, 0) → normalised (1, 0, 0).
    expectNear(sp::normal({1, 0, 0}, kBetaX), {1, 0, 0});
    // N = (0,1,0) ⊥ β: N' = N = (0, 1, 0).
    expectNear(sp::normal({0, 1, 0}, kBetaX), {0, 1, 0});
}

TEST(Sfarti2009, Eq2_5_TiltedNormal) {
    // N = (0.6, 0.8, 0), β = (0.6, 0, 0): N∥ = (0.6, 0, 0), N⊥ = (0, 0.8, 0).
    // N' = N⊥ + N∥/γ = (0.6·0.8, 0.8, 0) = (0.48, 0.8, 0); N'·N' = 0.2304 + 0.64 = 0.8704.
    expectNear(sp::normal({0.6, 0.8, 0}, kBetaX), Vec3(0.48, 0.8, 0) / std::sqrt(0.8704));
}

TEST(Sfarti2009, Eq2_5_ObliqueBeta) {
    // N = (0, 0, 1), β̂ = (0, 0.6, 0.8): N·β̂ = 0.8, N∥ = 0.8 β̂ = (0, 0.48, 0.64),
    // N⊥ = N − N∥ = (0, −0.48, 0.36). N' = N⊥ + 0.8 N∥ = (0, −0.48 + 0.384, 0.36 + 0.512)
    // = (0, −0.096, 0.872); N'·N' = 0.009216 + 0.760384 = 0.7696.
    expectNear(sp::normal({0, 0, 1}, kBetaOblique), Vec3(0, -0.096, 0.872) / std::sqrt(0.7696));
    // The sign of β does not matter: (2.5) only sees β̂ β̂.
    expectNear(sp::normal({0, 0, 1}, -kBetaOblique), Vec3(0, -0.096, 0.872) / std::sqrt(0.7696));
}

// ---- (2.6) --------------------------------------------------------------------------------

TEST(Sfarti2009, Eq2_6_NormalLengthSquared) {
    // 1 − β² N∥²: N = (0.6, 0.8, 0), β = 0.6 x̂: N∥² = 0.36 → 1 − 0.36·0.36 = 0.8704
    // (= 0.48² + 0.8², the (2.5) vector of Eq2_5_TiltedNormal).
    EXPECT_NEAR(sp::normalLengthSquared({0.6, 0.8, 0}, kBetaX), 0.8704, kTol);
    // N = (0,0,1), β̂ = (0, 0.6, 0.8): N∥² = 0.64 → 1 − 0.36·0.64 = 0.7696.
    EXPECT_NEAR(sp::normalLengthSquared({0, 0, 1}, kBetaOblique), 0.7696, kTol);
    // N ∥ β: 1 − β² = 0.64 = 1/γ². N ⊥ β: 1.
    EXPECT_NEAR(sp::normalLengthSquared({1, 0, 0}, kBetaX), 0.64, kTol);
    EXPECT_NEAR(sp::normalLengthSquared({0, 0, 1}, kBetaX), 1.0, kTol);
    // β = 0.9999 along N: 1 − β² = (1 − 0.9999)(1 + 0.9999) = 0.0001·1.9999 = 0.00019999,
    // to 1e-12 relative (no cancellation).
    EXPECT_NEAR(sp::normalLengthSquared({1, 0, 0}, {0.9999, 0, 0}), 0.00019999, 0.00019999 * 1e-12);
}

// ---- (2.7) --------------------------------------------------------------------------------

TEST(Sfarti2009, Eq2_7_ReflectIsTheMirrorLawNotThePrintedTypo) {
    // N' = (0,0,1), I' = (0.6, 0, −0.8) (travelling down onto the surface): N'·I' = −0.8,
    // R' = I' − 2N'(−0.8) = (0.6, 0, −0.8 + 1.6) = (0.6, 0, 0.8): θ₂ = θ₁, unit.
    Vec3 r = sp::reflect({0.6, 0, -0.8}, {0, 0, 1});
    expectNear(r, {0.6, 0, 0.8});
    EXPECT_NEAR(length(r), 1.0, kTol);
    // The other orientation of the normal gives the same ray.
    expectNear(sp::reflect({0.6, 0, -0.8}, {0, 0, -1}), {0.6, 0, 0.8});
    // The paper's printed N' − 2I'(N'·I') = (0,0,1) + 1.6 (0.6, 0, −0.8) = (0.96, 0, −0.28):
    // also unit (0.9216 + 0.0784 = 1), which is why the typo survives the paper's "R' is a unit
    // vector" check, but it points into the surface. We are not that.
    EXPECT_GT(length(r - Vec3(0.96, 0, -0.28)), 0.5);
    // With the (2.5) normal of a moving surface: N'=(0.48,0.8,0)/√0.8704 (Eq2_5_TiltedNormal),
    // I' = (0, −1, 0): N'·I' = −0.8/√0.8704, R' = I' + 2·0.8/0.8704 (0.48, 0.8, 0)
    // = (0.768/0.8704, −1 + 1.28/0.8704, 0).
    expectNear(sp::reflect({0, -1, 0}, sp::normal({0.6, 0.8, 0}, kBetaX)),
               {0.768 / 0.8704, -1 + 1.28 / 0.8704, 0});
}

// ---- (3.1)–(3.5): the mirror ---------------------------------------------------------------

TEST(Sfarti2009, Eq3_1_MirrorRecedingFromSource) {
    // f0 √(1−β²)/(1 + β cos φ'): f0 = 500, β = 0.6, cos φ' = 0.5 → 500·0.8/1.3 = 400/1.3.
    EXPECT_NEAR(sp::mirrorReceding(500, 0.6, 0.5), 400 / 1.3, 500 * kTol);
    // cos φ' = 1: 0.8/1.6 = 0.5; cos φ' = 0: 0.8 (the 1/γ transverse factor).
    EXPECT_NEAR(sp::mirrorReceding(1, 0.6, 1), 0.5, kTol);
    EXPECT_NEAR(sp::mirrorReceding(1, 0.6, 0), 0.8, kTol);
}

TEST(Sfarti2009, Eq3_2_MirrorToCamera) {
    // f_mirror (1 + β cos φ')/√(1−β²): 0.5·1.6/0.8 = 1; 400/1.3 · 1.3/0.8 = 500.
    EXPECT_NEAR(sp::mirrorToCamera(0.5, 0.6, 1), 1.0, kTol);
    EXPECT_NEAR(sp::mirrorToCamera(2, 0.6, 0.5), 2 * 1.3 / 0.8, kTol);  // = 3.25
    EXPECT_NEAR(sp::mirrorToCamera(1, 0.6, 0), 1.25, kTol);
}

TEST(Sfarti2009, Eq3_3_MirrorRoundTripCancelsForEveryAngle) {
    // (3.1)·(3.2): f0 · [√(1−β²)/(1+β cos φ')] · [(1+β cos φ')/√(1−β²)] = f0.
    const double f0 = 545.0;
    for (double beta : {0.1, 0.6, 0.9, 0.9999})
        for (double phiDeg : {0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0}) {
            double c = std::cos(phiDeg * kPi / 180);
            double fm = sp::mirrorReceding(f0, beta, c);
            EXPECT_NEAR(sp::mirrorToCamera(fm, beta, c), f0, f0 * 1e-13)
                << "beta " << beta << " phi " << phiDeg;
        }
    // (3.3) itself, as the renderer uses it: no shift, exactly.
    EXPECT_EQ(sp::specularFrequency(f0), f0);
}

TEST(Sfarti2009, Eq3_4_MirrorApproachingSourceAsPrinted) {
    // f0 √(1−β²)/(1 − β cos φ'), φ' ∈ [π/2, π]: cos φ' = −0.5 → 0.8/(1 + 0.3) = 0.8/1.3;
    // cos φ' = −1 → 0.8/1.6 = 0.5; cos φ' = 0 → 0.8.
    EXPECT_NEAR(sp::mirrorApproaching(1, 0.6, -0.5), 0.8 / 1.3, kTol);
    EXPECT_NEAR(sp::mirrorApproaching(1, 0.6, -1), 0.5, kTol);
    EXPECT_NEAR(sp::mirrorApproaching(1, 0.6, 0), 0.8, kTol);
    // The text calls this "blue-shifted", yet on the stated range the printed formula gives
    // f_mirror ≤ f0/γ < f0: a red shift, and (3.4) at φ' equals (3.1) at π − φ'
    // (cos 120° = −0.5, cos 60° = 0.5: both 0.8/1.3). Implemented as printed.
    EXPECT_LT(sp::mirrorApproaching(1, 0.6, -0.5), 1.0);
    EXPECT_NEAR(sp::mirrorApproaching(1, 0.6, -0.5), sp::mirrorReceding(1, 0.6, 0.5), kTol);
}

TEST(Sfarti2009, Eq3_5_MirrorRecedingFromCamera) {
    // f_mirror (1 − β cos φ')/√(1−β²): 0.5·(1 + 0.6)/0.8 = 1 at cos φ' = −1;
    // 1·1.3/0.8 = 1.625 at cos φ' = −0.5.
    EXPECT_NEAR(sp::mirrorToCameraReceding(0.5, 0.6, -1), 1.0, kTol);
    EXPECT_NEAR(sp::mirrorToCameraReceding(1, 0.6, -0.5), 1.625, kTol);
    // (3.4)·(3.5) = f0 on φ' ∈ [π/2, π] ("no frequency shift ... for any φ' ∈ [0, π]").
    const double f0 = 700.0;
    for (double beta : {0.1, 0.6, 0.9, 0.9999})
        for (double phiDeg : {90.0, 105.0, 120.0, 135.0, 150.0, 180.0}) {
            double c = std::cos(phiDeg * kPi / 180);
            EXPECT_NEAR(sp::mirrorToCameraReceding(sp::mirrorApproaching(f0, beta, c), beta, c),
                        f0, f0 * 1e-13);
        }
}

// ---- (3.6)–(3.8): the diffuse body ---------------------------------------------------------

TEST(Sfarti2009, Eq3_6_DiffuseApproaching) {
    // f_object (1 + β cos φ')/√(1−β²): cos 1 → 1.6/0.8 = 2; cos 0.5 → 1.3/0.8 = 1.625.
    EXPECT_NEAR(sp::diffuseApproaching(1, 0.6, 1), 2.0, kTol);
    EXPECT_NEAR(sp::diffuseApproaching(600, 0.6, 0.5), 975.0, 600 * kTol);
    // β = 0.8 → γ = 1/0.6 = 5/3; cos 1 → (5/3)(1.8) = 3 = √((1+β)/(1−β)) = √9.
    EXPECT_NEAR(sp::diffuseApproaching(1, 0.8, 1), 3.0, kTol);
}

TEST(Sfarti2009, Eq3_7_DiffuseReceding) {
    // f_object (1 − β cos φ')/√(1−β²): cos 1 → 0.4/0.8 = 0.5; cos 0.5 → 0.7/0.8 = 0.875.
    EXPECT_NEAR(sp::diffuseReceding(1, 0.6, 1), 0.5, kTol);
    EXPECT_NEAR(sp::diffuseReceding(1, 0.6, 0.5), 0.875, kTol);
    // β = 0.8: (5/3)(0.2) = 1/3.
    EXPECT_NEAR(sp::diffuseReceding(1, 0.8, 1), 1.0 / 3, kTol);
}

TEST(Sfarti2009, Eq3_8_TransverseIsBlueShiftGammaButExactSRSaysRedShiftOneOverGamma) {
    // (3.8): f_o = f_object/√(1−β²) = γ f_object = 1.25 at β = 0.6, and (3.6), (3.7) at
    // cos φ' = 0 agree with it.
    EXPECT_NEAR(sp::diffuseTransverse(1, 0.6), 1.25, kTol);
    EXPECT_NEAR(sp::diffuseApproaching(1, 0.6, 0), 1.25, kTol);
    EXPECT_NEAR(sp::diffuseReceding(1, 0.6, 0), 1.25, kTol);
    // physics.md 5: D_p at ψ = 90° is γ as well.
    EXPECT_NEAR(sp::dopplerFactorPaper(kBetaX, {0, 1, 0}), 1.25, kTol);
    // Exact SR (physics.md 4.2, 6): the camera looks along d = (0,1,0) ⊥ β in the camera frame:
    // D = 1/(γ(1 + β·d)) = 1/1.25 = 0.8, a RED shift. The two models disagree by γ² = 1.5625.
    double exact = terrell::dopplerFactor(kBetaX, {0, 1, 0});
    EXPECT_NEAR(exact, 0.8, kTol);
    EXPECT_NEAR(sp::diffuseTransverse(1, 0.6) / exact, 1.5625, 1e-13);
}

// ---- physics.md 5: the one formula D_p = γ (1 + β cos ψ) ------------------------------------

TEST(Sfarti2009, DopplerFactorPaper) {
    // β = (0.6, 0, 0), γ = 1.25. Receiver ahead (ψ = 0): 1.25·1.6 = 2; behind (ψ = π):
    // 1.25·0.4 = 0.5; ψ = 60°, t = (0.5, √0.75, 0): 1.25·1.3 = 1.625 (= (3.6) at cos 0.5).
    EXPECT_NEAR(sp::dopplerFactorPaper(kBetaX, {1, 0, 0}), 2.0, kTol);
    EXPECT_NEAR(sp::dopplerFactorPaper(kBetaX, {-1, 0, 0}), 0.5, kTol);
    EXPECT_NEAR(sp::dopplerFactorPaper(kBetaX, {0.5, std::sqrt(0.75), 0}), 1.625, kTol);
    // The direction need not be unit: (4, 0, 0) is ψ = 0.
    EXPECT_NEAR(sp::dopplerFactorPaper(kBetaX, {4, 0, 0}), 2.0, kTol);
    // Oblique β, receiver along z: cos ψ·|β| = β·ẑ = 0.48 → 1.25·1.48 = 1.85.
    EXPECT_NEAR(sp::dopplerFactorPaper(kBetaOblique, {0, 0, 1}), 1.85, kTol);
}

TEST(Sfarti2009, DopplerFactorPaperAgreesWithExactOnlyHeadOnAndTailOn) {
    // Exact: D = 1/(γ(1 + β·d)), d the camera's look direction = −(towards receiver).
    // Head-on: 1/(1.25·0.4) = 2 = paper's 1.25·1.6. Tail-on: 1/(1.25·1.6) = 0.5 = 1.25·0.4.
    EXPECT_NEAR(terrell::dopplerFactor(kBetaX, {-1, 0, 0}), 2.0, kTol);
    EXPECT_NEAR(terrell::dopplerFactor(kBetaX, {1, 0, 0}), 0.5, kTol);
    // The paper's formula is the exact one when ψ is taken in the body's REST frame: the
    // world look d = (0,1,0) is, in the rest frame, k = d + ((γ−1)/β²)(β·d)β + γβ
    // = (0.75, 1, 0), |k| = 1.25, so the photon leaves along −k̂ = (−0.6, −0.8, 0) and
    // γ(1 + β·(−k̂)) = 1.25·(1 − 0.36) = 0.8 = exact. physics.md 5 fixes ψ in the world
    // frame instead, which is where the factor γ² of Eq3_8 comes from.
    EXPECT_NEAR(sp::dopplerFactorPaper(kBetaX, {-0.6, -0.8, 0}), 0.8, kTol);
}

// ---- (4.1), (4.2) ----------------------------------------------------------------------------

TEST(Sfarti2009, Eq4_1_HeadlightEnergy) {
    // E (1 + β cos φ)/√(1−β²): 1.6/0.8 = 2, 1/0.8 = 1.25, 0.4/0.8 = 0.5; one power of D_p
    // (physics.md 5), not D⁵: 10·2 = 20.
    EXPECT_NEAR(sp::headlightEnergy(10, 0.6, 1), 20.0, 10 * kTol);
    EXPECT_NEAR(sp::headlightEnergy(1, 0.6, 0), 1.25, kTol);
    EXPECT_NEAR(sp::headlightEnergy(1, 0.6, -1), 0.5, kTol);
    // β = 0.8, cos 0.5: (5/3)(1.4) = 7/3.
    EXPECT_NEAR(sp::headlightEnergy(1, 0.8, 0.5), 7.0 / 3, kTol);
}

TEST(Sfarti2009, Eq4_2_SpecularEnergyUnchanged) {
    EXPECT_EQ(sp::specularEnergy(3.25), 3.25);
    EXPECT_EQ(sp::specularEnergy(0.0), 0.0);
}

// ---- physics.md 6: normals are covectors ------------------------------------------------------

TEST(Sfarti2009, PaperNormalIsNotTheNormalOfTheContractedSurface) {
    // A plane through the pivot with rest normal N = (0.6, 0.8, 0) and tangents
    // T1 = (0.8, −0.6, 0), T2 = (0, 0, 1); β = (0.6, 0, 0), γ = 1.25.
    const Vec3 pivot(1, 2, 3), n(0.6, 0.8, 0), t1(0.8, -0.6, 0), t2(0, 0, 1);
    // Contracting the points pivot + T: T1' = (0.8·0.8, −0.6, 0) = (0.64, −0.6, 0), T2' = T2.
    Vec3 c1 = sp::contractAboutPivot(pivot + t1, pivot, kBetaX) - pivot;
    Vec3 c2 = sp::contractAboutPivot(pivot + t2, pivot, kBetaX) - pivot;
    expectNear(c1, {0.64, -0.6, 0});
    expectNear(c2, {0, 0, 1});
    // T1' × T2' = (−0.6·1 − 0, 0 − 0.64·1, 0) = (−0.6, −0.64, 0); oriented like N: (0.6, 0.64, 0),
    // |·|² = 0.36 + 0.4096 = 0.7696. The covector form N⊥ + γN∥ = (1.25·0.6, 0.8, 0)
    // = (0.75, 0.8, 0) = 1.25·(0.6, 0.64, 0): the same direction.
    Vec3 exact = normalize(cross(c2, c1));
    Vec3 exactByHand = Vec3(0.6, 0.64, 0) / std::sqrt(0.7696);
    expectNear(exact, exactByHand);
    expectNear(Vec3(0.75, 0.8, 0) / std::sqrt(0.75 * 0.75 + 0.64), exactByHand);
    // The paper's (2.5): (0.48, 0.8, 0)/√0.8704 = (0.5145, 0.8575, 0) vs exact
    // (0.6839, 0.7295, 0): 12° apart, and not perpendicular to the contracted surface:
    // (0.48, 0.8, 0)·(0.64, −0.6, 0) = 0.3072 − 0.48 = −0.1728.
    Vec3 paper = sp::normal(n, kBetaX);
    EXPECT_GT(length(paper - exact), 0.15);
    EXPECT_NEAR(dot(paper, c1), -0.1728 / std::sqrt(0.8704), kTol);
    EXPECT_NEAR(dot(exact, c1), 0.0, kTol);
    // At β = 0 nothing is contracted and the two coincide: T1 × T2 ∝ N.
    Vec3 c1s = sp::contractAboutPivot(pivot + t1, pivot, {}) - pivot;
    Vec3 c2s = sp::contractAboutPivot(pivot + t2, pivot, {}) - pivot;
    expectNear(normalize(cross(c2s, c1s)), n);
    expectExactly(sp::normal(n, {}), n);
}

TEST(Sfarti2009, PaperNormalIsNotTheCovectorForObliqueBeta) {
    // N = (0,0,1), tangents T1 = (1,0,0), T2 = (0,1,0); β̂ = (0, 0.6, 0.8), 1/γ = 0.8.
    // T1 ⊥ β̂: unchanged. T2·β̂ = 0.6, T2∥ = (0, 0.36, 0.48), T2⊥ = (0, 0.64, −0.48),
    // T2' = T2⊥ + 0.8 T2∥ = (0, 0.928, −0.096).
    const Vec3 pivot(-2, 0.5, 4);
    Vec3 c1 = sp::contractAboutPivot(pivot + Vec3(1, 0, 0), pivot, kBetaOblique) - pivot;
    Vec3 c2 = sp::contractAboutPivot(pivot + Vec3(0, 1, 0), pivot, kBetaOblique) - pivot;
    expectNear(c1, {1, 0, 0});
    expectNear(c2, {0, 0.928, -0.096});
    // T1' × T2' = (0, 0.096, 0.928), |·|² = 0.009216 + 0.861184 = 0.8704. Covector check:
    // N∥ = (0, 0.48, 0.64), N⊥ = (0, −0.48, 0.36), N⊥ + 1.25 N∥ = (0, 0.12, 1.16)
    // = 1.25·(0, 0.096, 0.928).
    Vec3 exact = normalize(cross(c1, c2));
    expectNear(exact, Vec3(0, 0.096, 0.928) / std::sqrt(0.8704));
    // Paper: (0, −0.096, 0.872)/√0.7696 (Eq2_5_ObliqueBeta): tilted the other way.
    Vec3 paper = sp::normal({0, 0, 1}, kBetaOblique);
    EXPECT_LT(paper.y, 0);
    EXPECT_GT(exact.y, 0);
}

// ---- snapshot fusion --------------------------------------------------------------------------

TEST(Sfarti2009, SliceTime) {
    // t_j = t_c − j δ: 10 − 3·0.5 = 8.5; j = 0 is the camera time.
    EXPECT_EQ(sp::sliceTime(10, 3, 0.5), 8.5);
    EXPECT_EQ(sp::sliceTime(10, 0, 0.5), 10.0);
    EXPECT_EQ(sp::sliceTime(0, 4, 0.25), -1.0);
}

TEST(Sfarti2009, AcceptSliceIsStrict) {
    // j = 2, δ = 0.5 → j δ = 1; ε = 0.125 (binary-exact, so the boundary is exact).
    EXPECT_TRUE(sp::acceptSlice(1.0, 2, 0.5, 0.125));
    EXPECT_TRUE(sp::acceptSlice(1.1, 2, 0.5, 0.125));
    EXPECT_TRUE(sp::acceptSlice(std::nextafter(1.125, 0.0), 2, 0.5, 0.125));
    EXPECT_TRUE(sp::acceptSlice(std::nextafter(0.875, 2.0), 2, 0.5, 0.125));
    EXPECT_FALSE(sp::acceptSlice(1.125, 2, 0.5, 0.125));  // |S − jδ| = ε: rejected (strict <)
    EXPECT_FALSE(sp::acceptSlice(0.875, 2, 0.5, 0.125));
    EXPECT_FALSE(sp::acceptSlice(1.5, 2, 0.5, 0.125));    // belongs to j = 3
    EXPECT_TRUE(sp::acceptSlice(1.5, 3, 0.5, 0.125));
    EXPECT_TRUE(sp::acceptSlice(0.0, 0, 0.5, 0.125));     // slice 0 at the camera
    EXPECT_FALSE(sp::acceptSlice(1.0, 2, 0.5, 0.0));      // ε = 0 accepts nothing
    // ε < δ/2 leaves holes: S = 1.25 is 0.25 from both j = 2 and j = 3.
    EXPECT_FALSE(sp::acceptSlice(1.25, 2, 0.5, 0.125));
    EXPECT_FALSE(sp::acceptSlice(1.25, 3, 0.5, 0.125));
    // ε > δ/2 overlaps (blur): with ε = 0.375 both slices accept it.
    EXPECT_TRUE(sp::acceptSlice(1.25, 2, 0.5, 0.375));
    EXPECT_TRUE(sp::acceptSlice(1.25, 3, 0.5, 0.375));
}

TEST(Sfarti2009, SliceWindowIsWhereAcceptSliceHolds) {
    // After a path of S = 0.3, slice j = 2 (jδ = 1, ε = 0.125) accepts look-backs s with
    // |0.3 + s − 1| < 0.125: s in (0.575, 0.825), by hand.
    auto [lo, hi] = sp::sliceWindow(0.3, 2, 0.5, 0.125);
    EXPECT_DOUBLE_EQ(lo, 0.575);
    EXPECT_DOUBLE_EQ(hi, 0.825);
    // The window is the acceptance region: inside it acceptSlice holds, just outside not.
    EXPECT_TRUE(sp::acceptSlice(0.3 + 0.7, 2, 0.5, 0.125));
    EXPECT_FALSE(sp::acceptSlice(0.3 + 0.5, 2, 0.5, 0.125));
    EXPECT_FALSE(sp::acceptSlice(0.3 + 0.9, 2, 0.5, 0.125));
    // Slice 0 at the camera (S = 0) reaches behind the ray's origin: (−ε, ε).
    auto w0 = sp::sliceWindow(0.0, 0, 0.5, 0.125);
    EXPECT_EQ(w0.lo, -0.125);
    EXPECT_EQ(w0.hi, 0.125);
}

TEST(Sfarti2009, SliceCountArithmeticAndCap) {
    bool capped = true;
    // L = 10, δ = 0.5: j δ must reach 10 → j_max = 20, slices j = 0..20 → 21.
    EXPECT_EQ(sp::sliceCount(10, 0.5, 1000, &capped), 21);
    EXPECT_FALSE(capped);
    // L = 10.25: 10.25/0.5 = 20.5 → j_max = 21 (21·0.5 = 10.5 ≥ 10.25, 20·0.5 = 10 < 10.25) → 22.
    EXPECT_EQ(sp::sliceCount(10.25, 0.5, 1000, &capped), 22);
    EXPECT_FALSE(capped);
    // L = 0 (everything at the camera) → the single slice j = 0.
    EXPECT_EQ(sp::sliceCount(0, 0.5, 1000, &capped), 1);
    EXPECT_FALSE(capped);
    // Exactly at the cap: L = 49.5, δ = 0.5 → 99 + 1 = 100 = cap, not capped.
    EXPECT_EQ(sp::sliceCount(49.5, 0.5, 100, &capped), 100);
    EXPECT_FALSE(capped);
    // One past: L = 49.75 → ceil(99.5) + 1 = 101 > 100 → 100, capped.
    EXPECT_EQ(sp::sliceCount(49.75, 0.5, 100, &capped), 100);
    EXPECT_TRUE(capped);
    // Far past, beyond int range: 1e300/1e-300 → capped, no overflow.
    EXPECT_EQ(sp::sliceCount(1e300, 1e-300, 64, &capped), 64);
    EXPECT_TRUE(capped);
    // Degenerate δ or L: unboundedly many → the cap.
    EXPECT_EQ(sp::sliceCount(10, 0, 64, &capped), 64);
    EXPECT_TRUE(capped);
    EXPECT_EQ(sp::sliceCount(10, -1, 64, &capped), 64);
    EXPECT_TRUE(capped);
    EXPECT_EQ(sp::sliceCount(std::numeric_limits<double>::infinity(), 1, 64, &capped), 64);
    EXPECT_TRUE(capped);
    // The flag is optional; a cap below 1 still leaves slice 0.
    EXPECT_EQ(sp::sliceCount(10, 0.5, 1000), 21);
    EXPECT_EQ(sp::sliceCount(10, 0.5, 0, &capped), 1);
    EXPECT_TRUE(capped);
}

TEST(Sfarti2009, ContractAboutPivot) {
    // β = (0.6, 0, 0), pivot (1, 2, 3), offset r = (2, 3, −1): r∥ = (2,0,0) → 1.6, r⊥ kept:
    // (1 + 1.6, 2 + 3, 3 − 1) = (2.6, 5, 2).
    const Vec3 pivot(1, 2, 3);
    expectNear(sp::contractAboutPivot(pivot + Vec3(2, 3, -1), pivot, kBetaX), {2.6, 5, 2});
    // Perpendicular offsets unchanged (exactly: r∥ = 0).
    expectExactly(sp::contractAboutPivot(pivot + Vec3(0, 5, -7), pivot, kBetaX),
                  pivot + Vec3(0, 5, -7));
    // Parallel offsets shrink by 1/γ = 0.8: 4 → 3.2, either side of the pivot.
    expectNear(sp::contractAboutPivot(pivot + Vec3(4, 0, 0), pivot, kBetaX), {4.2, 2, 3});
    expectNear(sp::contractAboutPivot(pivot + Vec3(-4, 0, 0), pivot, kBetaX), {-2.2, 2, 3});
    // The pivot itself stays.
    expectExactly(sp::contractAboutPivot(pivot, pivot, kBetaX), pivot);
    // Oblique β̂ = (0, 0.6, 0.8): r = 2β̂ + 3(1,0,0) + (0, 0.8, −0.6) = (3, 2, 1),
    // contracted 1.6β̂ + (3, 0.8, −0.6) = (3, 0.96 + 0.8, 1.28 − 0.6) = (3, 1.76, 0.68).
    expectNear(sp::contractAboutPivot({3, 2, 1}, {}, kBetaOblique), {3, 1.76, 0.68});
    // β = 0.9999: 1/γ = √(1 − 0.99980001) = √0.00019999 ≈ 0.0141418.
    expectNear(sp::contractAboutPivot({1, 1, 0}, {}, {0.9999, 0, 0}),
               {std::sqrt(0.00019999), 1, 0}, 1e-15);
}

TEST(Sfarti2009, PlaceAtTime) {
    // contracted + β t: (1, 2, 3) + (0.6, 0, 0)(−2.5) = (1 − 1.5, 2, 3) = (−0.5, 2, 3).
    expectNear(sp::placeAtTime({1, 2, 3}, kBetaX, -2.5), {-0.5, 2, 3});
    // t = 0 is the authoring instant (physics.md 2): unchanged.
    expectExactly(sp::placeAtTime({1, 2, 3}, kBetaX, 0), {1, 2, 3});
    // A slice: t_c = 4, δ = 0.5, j = 2 → t_j = 3. Rest point pivot (0,0,0) + (1, 1, 0),
    // β = 0.6 x̂: contracted (0.8, 1, 0), placed at t = 3: (0.8 + 1.8, 1, 0) = (2.6, 1, 0).
    // The pivot's own world line p0 + β t_j = (1.8, 0, 0).
    double tj = sp::sliceTime(4, 2, 0.5);
    expectNear(sp::placeAtTime(sp::contractAboutPivot({1, 1, 0}, {}, kBetaX), kBetaX, tj),
               {2.6, 1, 0});
    expectNear(sp::placeAtTime({}, kBetaX, tj), {1.8, 0, 0});
}

// ---- β = 0 --------------------------------------------------------------------------------------

TEST(Sfarti2009, IdentityAtZeroBeta) {
    const Vec3 zero;
    for (Vec3 n : {Vec3(0.6, 0.8, 0), Vec3(0, 0, 1), Vec3(0.1, -0.7, 0.3), Vec3(2, 0, 0)}) {
        expectExactly(sp::normal(n, zero), n);
        EXPECT_EQ(sp::normalLengthSquared(n, zero), lengthSquared(n));
    }
    EXPECT_EQ(sp::normalLengthSquared({0, 0, 1}, zero), 1.0);
    // The reflection with the β = 0 normal is the static one: (0.6, 0, 0.8) as in Eq2_7.
    expectExactly(sp::reflect({0.6, 0, -0.8}, sp::normal({0, 0, 1}, zero)),
                  Vec3(0.6, 0, -0.8) - Vec3(0, 0, 1) * (2 * -0.8));
    for (double c : {-1.0, -0.3, 0.0, 0.5, 1.0}) {
        EXPECT_EQ(sp::mirrorReceding(540, 0, c), 540);
        EXPECT_EQ(sp::mirrorToCamera(540, 0, c), 540);
        EXPECT_EQ(sp::mirrorApproaching(540, 0, c), 540);
        EXPECT_EQ(sp::mirrorToCameraReceding(540, 0, c), 540);
        EXPECT_EQ(sp::diffuseApproaching(540, 0, c), 540);
        EXPECT_EQ(sp::diffuseReceding(540, 0, c), 540);
        EXPECT_EQ(sp::headlightEnergy(2.5, 0, c), 2.5);
    }
    EXPECT_EQ(sp::diffuseTransverse(540, 0), 540);
    EXPECT_EQ(sp::specularFrequency(540), 540);
    EXPECT_EQ(sp::specularEnergy(2.5), 2.5);
    for (Vec3 t : {Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0.3, 0.4, 5)})
        EXPECT_EQ(sp::dopplerFactorPaper(zero, t), 1.0);
    const Vec3 pivot(1, 2, 3), p(-4.25, 0.125, 7);
    expectExactly(sp::contractAboutPivot(p, pivot, zero), p);
    expectExactly(sp::placeAtTime(p, zero, 12.5), p);
    expectExactly(sp::placeAtTime(p, zero, -3.0), p);
}
