// BSDFs: each sampler against its own pdf, and importance-sampled albedo against a uniform
// hemisphere estimate (a different method); Fresnel against values by hand; evaluate() against
// f() and pdf(), against the glTF model as it was written before it, and at each sample.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <tuple>
#include <vector>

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

// The glTF model at (base, metallic, roughness), energy-conserving and as specified.
std::vector<GltfPbrBsdf> bothForms(double base, double metallic, double roughness) {
    GltfPbrBsdf specified{flat(base), metallic, roughness, 1.5, 0.0};
    specified.compensation = nullptr;
    return {GltfPbrBsdf{flat(base), metallic, roughness, 1.5, 0.0}, specified};
}

}  // namespace

TEST(Bsdf, SampledPdfEqualsEvaluatedPdf) {
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Bsdf> bsdfs = {Bsdf(LambertBsdf{flat(0.7)})};
    for (const auto& [base, metallic, roughness] :
         {std::tuple{0.8, 0.0, 0.5}, std::tuple{0.9, 1.0, 0.2}, std::tuple{0.5, 0.4, 0.8}})
        for (const GltfPbrBsdf& g : bothForms(base, metallic, roughness)) bsdfs.push_back(Bsdf(g));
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
    std::vector<Case> cases = {{Bsdf(LambertBsdf{flat(0.7)}), 0.7}};
    for (const auto& [base, metallic, roughness] :
         {std::tuple{0.8, 0.0, 0.5}, std::tuple{0.9, 1.0, 0.5}, std::tuple{0.5, 0.4, 0.8},
          std::tuple{1.0, 1.0, 1.0}})
        for (const GltfPbrBsdf& g : bothForms(base, metallic, roughness)) cases.push_back({Bsdf(g), -1});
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

namespace {

uint64_t bitsOf(double v) {
    uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

// A direction uniform on the sphere.
Vec3 anyDirection(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    double z = 1 - 2 * u(rng), r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * kPi * u(rng);
    return {r * std::cos(phi), r * std::sin(phi), z};
}

SampledSpectrum spectrum(double a, double b, double c, double d) {
    SampledSpectrum s(4);
    s[0] = a, s[1] = b, s[2] = c, s[3] = d;
    return s;
}

// Every lobe type, and the glTF model over roughness (0 is clamped to α = 10⁻⁴), metallic,
// transmission and KHR_materials_specular, energy-conserving and as specified.
std::vector<std::pair<std::string, Bsdf>> everyLobe() {
    std::vector<std::pair<std::string, Bsdf>> b = {
        {"lambert", Bsdf(LambertBsdf{spectrum(0.7, 0.5, 0.2, 0.9)})},
        {"mirror", Bsdf(MirrorBsdf{flat(0.9)})},
        {"glass", Bsdf(DielectricBsdf{1.5, 4})}};
    for (double roughness : {0.0, 0.03, 0.2, 0.5, 0.8, 1.0})
        for (double metallic : {0.0, 0.4, 1.0})
            for (double transmission : {0.0, 0.3})
                for (bool specular : {false, true})
                    for (bool specified : {false, true}) {
                        GltfPbrBsdf pbr{spectrum(0.8, 0.6, 0.3, 0.05), metallic, roughness, 1.45,
                                        transmission};
                        if (specular) {
                            pbr.hasSpecular = true;
                            pbr.specularF0 = spectrum(0.02, 0.05, 0.1, 0.3);
                            pbr.specularF90 = 0.7;
                        }
                        if (specified) pbr.compensation = nullptr;
                        b.push_back({"gltf roughness " + std::to_string(roughness) + " metallic " +
                                         std::to_string(metallic) + " transmission " +
                                         std::to_string(transmission) + (specular ? " specular" : "") +
                                         (specified ? " specified" : ""),
                                     Bsdf(pbr)});
                    }
    return b;
}

// The glTF model's opaque f and pdf as they were written before evaluate() (git 61f1222),
// with std::pow for Schlick's weight: the reference for the multiplications that replaced it.
void gltfBefore(const GltfPbrBsdf& b, Vec3 wo, Vec3 wi, SampledSpectrum* f, double* pdf) {
    *f = SampledSpectrum(b.baseColor.size(), 0.0);
    *pdf = 0;
    if (wo.z < 0) {
        wo.z = -wo.z;
        wi.z = -wi.z;
    }
    if (wi.z <= 0 || wo.z <= 0) return;
    Vec3 wm = normalize(wo + wi);
    double cosH = dot(wo, wm);
    GgxDistribution d = b.ggx();
    double spec = d.D(wm) * d.G(wo, wi) / (4 * wo.z * wi.z);
    double m = std::pow(std::clamp(1 - cosH, 0.0, 1.0), 5.0);
    const double f90d = b.dielectricF90(), f90 = f90d + (1 - f90d) * b.metallic;
    for (int i = 0; i < f->size(); ++i) {
        double f0d = b.dielectricF0(i);
        double f0 = f0d + (b.baseColor[i] - f0d) * b.metallic;
        double F = f0 + (f90 - f0) * m;
        double Fdiel = f0d + (f90d - f0d) * m;
        double diffuse = (1 - b.metallic) * (1 - Fdiel) * b.baseColor[i] * kInvPi;
        (*f)[i] = (1 - b.transmission) * (diffuse + F * spec);
    }
    double ps = b.specularProbability(0);
    double pSpec = d.pdfVisible(wo, wm) / (4 * dot(wo, wm));
    double pDiff = wi.z * kInvPi;
    *pdf = (1 - b.transmission) * (ps * pSpec + (1 - ps) * pDiff);
}

}  // namespace

// evaluate() is f() and pdf() together, bit for bit, for every lobe and any pair of
// directions (both hemispheres, either side of the surface).
TEST(Bsdf, EvaluateIsFAndPdfBitForBit) {
    std::mt19937_64 rng(11);
    for (const auto& [name, b] : everyLobe())
        for (int k = 0; k < 4000; ++k) {
            const Vec3 wo = anyDirection(rng), wi = k % 4 == 0 ? reflectZ(wo) : anyDirection(rng);
            const BsdfValue v = b.evaluate(wo, wi);
            const SampledSpectrum f = b.f(wo, wi);
            ASSERT_EQ(v.f.size(), f.size()) << name;
            for (int i = 0; i < f.size(); ++i)
                ASSERT_EQ(bitsOf(v.f[i]), bitsOf(f[i])) << name << " " << i;
            ASSERT_EQ(bitsOf(v.pdf), bitsOf(b.pdf(wo, wi))) << name;
        }
}

// The glTF model against its formulas as they were, std::pow and all: within float's rounding
// of its value, 10⁻⁶ relative (f is a float spectrum, physics.md 11; the pdf, which never used
// pow, bit for bit).
TEST(Bsdf, GltfEvaluateIsTheModelAsItWas) {
    std::mt19937_64 rng(12);
    double worst = 0;
    for (double roughness : {0.0, 0.03, 0.2, 0.5, 0.8, 1.0})
        for (double metallic : {0.0, 0.4, 1.0})
            for (bool specular : {false, true}) {
                GltfPbrBsdf pbr{spectrum(0.8, 0.6, 0.3, 0.05), metallic, roughness, 1.5, 0.2};
                pbr.compensation = nullptr;  // the form as specified
                if (specular) {
                    pbr.hasSpecular = true;
                    pbr.specularF0 = spectrum(0.02, 0.05, 0.1, 0.3);
                    pbr.specularF90 = 0.7;
                }
                for (int k = 0; k < 4000; ++k) {
                    const Vec3 wo = anyDirection(rng), wi = anyDirection(rng);
                    SampledSpectrum f;
                    double pdf;
                    gltfBefore(pbr, wo, wi, &f, &pdf);
                    const BsdfValue v = pbr.evaluate(wo, wi);
                    ASSERT_EQ(bitsOf(v.pdf), bitsOf(pdf));
                    for (int i = 0; i < f.size(); ++i) {
                        ASSERT_NEAR(v.f[i], f[i], 1e-6 * std::abs(f[i]))
                            << roughness << " " << metallic;
                        if (f[i] != 0)
                            worst = std::max(worst, std::abs(double(v.f[i]) / f[i] - 1));
                    }
                }
            }
    EXPECT_LT(worst, 1e-6);
}

// Schlick's weight by multiplications is (1 − c)⁵ to a few ulps (three roundings against
// pow's one), and exact at the ends.
TEST(Bsdf, SchlickWeightIsTheFifthPower) {
    EXPECT_EQ(schlickWeight(1.0), 0.0);
    EXPECT_EQ(schlickWeight(0.0), 1.0);
    EXPECT_EQ(schlickWeight(-0.5), 1.0);  // clamped
    EXPECT_EQ(schlickWeight(1.5), 0.0);
    for (int k = 0; k <= 10000; ++k) {
        const double c = k / 10000.0, p = std::pow(1 - c, 5.0);
        EXPECT_NEAR(schlickWeight(c), p, 6e-16 * p) << c;
    }
}

// A sample's f and pdf are evaluate()'s at its direction, bit for bit (non-delta lobes); where
// a purely delta BSDF (mirror, glass) sends a sample, evaluate() sees nothing.
TEST(Bsdf, SampleIsEvaluateAtItsDirection) {
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(0, 1);
    for (const auto& [name, b] : everyLobe()) {
        int nonDelta = 0;
        for (int k = 0; k < 4000; ++k) {
            const Vec3 wo = anyDirection(rng);
            const auto s = b.sample(wo, u(rng), u(rng), u(rng));
            if (!s) continue;
            const BsdfValue v = b.evaluate(wo, s->wi);
            if (s->delta) {
                if (b.isDelta()) {
                    EXPECT_TRUE(v.f.isBlack()) << name;
                    EXPECT_EQ(v.pdf, 0.0) << name;
                }
                continue;
            }
            ++nonDelta;
            ASSERT_EQ(bitsOf(s->pdf), bitsOf(v.pdf)) << name;
            for (int i = 0; i < v.f.size(); ++i)
                ASSERT_EQ(bitsOf(s->f[i]), bitsOf(v.f[i])) << name << " " << i;
        }
        if (!b.isDelta()) {
            EXPECT_GT(nonDelta, 1000) << name;
        }
    }
}
