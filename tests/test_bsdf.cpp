// BSDFs: each sampler against its own pdf, and importance-sampled albedo against a uniform
// hemisphere estimate (a different method); Fresnel against values by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/bsdf/bsdf.h"

using namespace terrell;

namespace {

SampledSpectrum flat(double v) { return SampledSpectrum(4, v); }

Vec3 dirFromAngle(double theta) { return {std::sin(theta), 0, std::cos(theta)}; }

// ∫ f cos dω over the sphere by uniform sampling, and by the BSDF's own sampling.
void albedoTwoWays(const Bsdf& b, const Vec3& wo, double* uniform, double* importance) {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(0, 1);
    const int n = 400000;
    double su = 0, si = 0;
    for (int k = 0; k < n; ++k) {
        double z = 1 - 2 * u(rng), r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * kPi * u(rng);
        Vec3 wi(r * std::cos(phi), r * std::sin(phi), z);
        su += b.f(wo, wi)[0] * std::abs(wi.z) * 4 * kPi;
        auto s = b.sample(wo, u(rng), u(rng), u(rng));
        if (s && s->pdf > 0) si += s->f[0] * std::abs(s->wi.z) / s->pdf;
    }
    *uniform = su / n;
    *importance = si / n;
}

}  // namespace

TEST(Bsdf, SampledPdfEqualsEvaluatedPdf) {
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Bsdf> bsdfs = {Bsdf(LambertBsdf{flat(0.7)}),
                               Bsdf(GltfPbrBsdf{flat(0.8), 0.0, 0.5, 1.5, 0.0}),
                               Bsdf(GltfPbrBsdf{flat(0.9), 1.0, 0.2, 1.5, 0.0}),
                               Bsdf(GltfPbrBsdf{flat(0.5), 0.4, 0.8, 1.5, 0.0})};
    for (const Bsdf& b : bsdfs)
        for (double theta : {0.1, 0.7, 1.3}) {
            Vec3 wo = dirFromAngle(theta);
            for (int k = 0; k < 2000; ++k) {
                auto s = b.sample(wo, u(rng), u(rng), u(rng));
                if (!s) continue;
                EXPECT_NEAR(s->pdf, b.pdf(wo, s->wi), 1e-9 * s->pdf);
                EXPECT_NEAR(s->f[0], b.f(wo, s->wi)[0], 1e-9 * s->f[0] + 1e-12);
            }
        }
}

TEST(Bsdf, ImportanceSamplingAgreesWithUniformHemisphere) {
    struct Case { Bsdf b; double expect; };  // expect < 0: only the two estimates are compared
    std::vector<Case> cases = {{Bsdf(LambertBsdf{flat(0.7)}), 0.7},
                               {Bsdf(GltfPbrBsdf{flat(0.8), 0.0, 0.5, 1.5, 0.0}), -1},
                               {Bsdf(GltfPbrBsdf{flat(0.9), 1.0, 0.5, 1.5, 0.0}), -1},
                               {Bsdf(GltfPbrBsdf{flat(0.5), 0.4, 0.8, 1.5, 0.0}), -1}};
    for (const Case& c : cases)
        for (double theta : {0.2, 0.9}) {
            double uni, imp;
            albedoTwoWays(c.b, dirFromAngle(theta), &uni, &imp);
            EXPECT_NEAR(uni, imp, 0.02 * imp) << "theta " << theta;
            EXPECT_LE(imp, 1.0 + 0.01);  // no energy gain
            if (c.expect > 0) {
                EXPECT_NEAR(imp, c.expect, 0.005);
            }
        }
}

// Unpolarised Fresnel of glass (n = 1.5) by hand: normal incidence ((n−1)/(n+1))² = 0.04; at
// 45°: cos t = √(1 − sin²45/n²) = 0.88192, rs = (0.70711 − 1.32288)/(0.70711 + 1.32288) =
// −0.30333, rp = (1.06066 − 0.88192)/(1.06066 + 0.88192) = 0.09201, R = (rs² + rp²)/2 = 0.050238.
TEST(Bsdf, FresnelDielectricByHand) {
    EXPECT_NEAR(fresnelDielectric(1.0, 1.5), 0.04, 1e-12);
    EXPECT_NEAR(fresnelDielectric(std::cos(kPi / 4), 1.5), 0.050238, 2e-6);
    // From inside beyond the critical angle asin(1/1.5) = 41.8°: total internal reflection.
    EXPECT_EQ(fresnelDielectric(-std::cos(0.8), 1.5), 1.0);
}

// A smooth dielectric splits energy into reflection and refraction; radiance transmitted into
// the denser medium is compressed by η².
TEST(Bsdf, DielectricWeightsByHand) {
    DielectricBsdf glass{1.5, 4};
    Vec3 wo = dirFromAngle(0.0);
    auto r = glass.sample(wo, 0.01, 0, 0), t = glass.sample(wo, 0.5, 0, 0);
    ASSERT_TRUE(r && t);
    EXPECT_FALSE(r->transmission);
    EXPECT_TRUE(t->transmission);
    EXPECT_NEAR(r->pdf, 0.04, 1e-12);
    // f is a float spectrum (physics.md, "Precision"): to float's 1e-6, not double's 1e-12.
    EXPECT_NEAR(r->f[0] * std::abs(r->wi.z) / r->pdf, 1.0, 1e-6);
    EXPECT_NEAR(t->f[0] * std::abs(t->wi.z) / t->pdf, 1 / 2.25, 1e-6 / 2.25);
    EXPECT_NEAR(t->wi.z, -1.0, 1e-12);
}
