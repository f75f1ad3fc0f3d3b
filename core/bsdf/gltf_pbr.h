// The glTF 2.0 metallic-roughness model (glTF spec, Appendix B): a Lambertian base under a
// GGX specular layer with Schlick's Fresnel, metals tinting the specular by the base colour;
// KHR_materials_ior sets the dielectric F0, KHR_materials_specular scales and tints it (and sets
// the dielectric F90), and KHR_materials_transmission blends in a smooth dielectric lobe (our
// simplification: transmission is treated as perfectly smooth).
#pragma once
#include "core/bsdf/dielectric.h"
#include "core/bsdf/microfacet.h"

namespace terrell {

struct GltfPbrBsdf {
    SampledSpectrum baseColor;  // spectral albedo at the path's rest-frame wavelengths
    double metallic = 1, roughness = 1;
    double ior = 1.5;
    double transmission = 0;
    // KHR_materials_specular: the dielectric F0 per wavelength, min(F0(ior) · specularColor, 1) ·
    // specular, and F90 = specular; without it F0 = F0(ior), F90 = 1.
    bool hasSpecular = false;
    SampledSpectrum specularF0{};
    double specularF90 = 1;

    GgxDistribution ggx() const {
        double a = roughness * roughness;
        return {std::max(a, 1e-4)};
    }
    double iorF0() const {
        double r = (ior - 1) / (ior + 1);
        return r * r;
    }
    double dielectricF0(int i) const { return hasSpecular ? specularF0[i] : iorF0(); }
    double dielectricF90() const { return hasSpecular ? specularF90 : 1.0; }
    // Probability of sampling the specular lobe (a heuristic; correctness does not depend on it).
    double specularProbability() const { return 0.5 + 0.5 * metallic; }

    // Opaque part: two-sided (mirrored into the upper hemisphere of wo).
    SampledSpectrum f(Vec3 wo, Vec3 wi) const {
        mirrorAbove(wo, wi);
        if (wi.z <= 0 || wo.z <= 0) return SampledSpectrum(baseColor.size(), 0.0);
        const Half h(wo, wi);
        const GgxDistribution d = ggx();
        return opaqueF(wo, wi, h, d.D(h.wm), d.lambda(wo), d.lambda(wi));
    }
    double pdf(Vec3 wo, Vec3 wi) const {
        mirrorAbove(wo, wi);
        if (wi.z <= 0 || wo.z <= 0) return 0;
        const Half h(wo, wi);
        const GgxDistribution d = ggx();
        return opaquePdf(wo, wi, h, d.D(h.wm), d.lambda(wo));
    }
    // Both, sharing the half vector, D, Λ(wo) and the Fresnel weight: bit for bit f() and pdf().
    BsdfValue evaluate(Vec3 wo, Vec3 wi) const {
        mirrorAbove(wo, wi);
        return evaluateAbove(wo, wi);
    }

    std::optional<BsdfSample> sample(Vec3 wo, double uc, double u1, double u2) const {
        if (uc < transmission) {
            DielectricBsdf glass{ior, baseColor.size()};
            auto s = glass.sample(wo, uc / transmission, u1, u2);
            if (s) {
                s->f = s->f * baseColor * transmission;  // KHR_materials_transmission tint
                s->pdf *= transmission;
            }
            return s;
        }
        double ucOpaque = (uc - transmission) / (1 - transmission);
        bool flip = wo.z < 0;
        if (flip) wo.z = -wo.z;
        Vec3 wi;
        double ps = specularProbability();
        if (ucOpaque < ps) {
            Vec3 wm = ggx().sampleVisible(wo, u1, u2);
            wi = wm * (2 * dot(wo, wm)) - wo;
        } else {
            wi = sampleCosineHemisphere(u1, u2);
        }
        if (wi.z <= 0) return std::nullopt;
        BsdfValue v = evaluateAbove(wo, wi);  // evaluate() of the unflipped directions
        if (v.pdf <= 0) return std::nullopt;
        if (flip) wi.z = -wi.z;
        return BsdfSample{std::move(v.f), wi, v.pdf, false, false};
    }

private:
    // wo into the upper hemisphere, wi with it.
    static void mirrorAbove(Vec3& wo, Vec3& wi) {
        if (wo.z < 0) {
            wo.z = -wo.z;
            wi.z = -wi.z;
        }
    }
    struct Half {
        Half(const Vec3& wo, const Vec3& wi) : wm(normalize(wo + wi)), cosH(dot(wo, wm)) {}
        Vec3 wm;      // the half vector
        double cosH;  // wo · wm
    };
    // With wo.z, wi.z > 0; D = D(wm), lambdaO = Λ(wo), lambdaI = Λ(wi).
    SampledSpectrum opaqueF(const Vec3& wo, const Vec3& wi, const Half& h, double D,
                            double lambdaO, double lambdaI) const {
        const double spec = D * (1 / (1 + lambdaO + lambdaI)) / (4 * wo.z * wi.z);
        const double m = schlickWeight(h.cosH);
        // Schlick's Fresnel of the dielectric (F0 per wavelength, F90) and of the metal (F0 the
        // base colour, F90 1), blended by metallic; the diffuse base under the dielectric.
        const double f90d = dielectricF90(), f90 = f90d + (1 - f90d) * metallic;
        auto value = [&](double f0d, double base) {
            const double f0 = f0d + (base - f0d) * metallic;
            const double F = f0 + (f90 - f0) * m;
            const double Fdiel = f0d + (f90d - f0d) * m;
            const double diffuse = (1 - metallic) * (1 - Fdiel) * base * kInvPi;
            return (1 - transmission) * (diffuse + F * spec);
        };
        if (hasSpecular)
            return SampledSpectrum::generate(baseColor.size(), [&](int i) {
                return value(specularF0[i], baseColor[i]);
            });
        const double f0d = iorF0();
        return SampledSpectrum::generate(baseColor.size(),
                                         [&](int i) { return value(f0d, baseColor[i]); });
    }
    // The specular lobe's visible-normal pdf G1(wo) max(0, wo·wm) D(wm) / wo.z over the
    // reflection's Jacobian 4 wo·wm, mixed with the cosine lobe.
    double opaquePdf(const Vec3& wo, const Vec3& wi, const Half& h, double D, double lambdaO) const {
        const double ps = specularProbability();
        const double pSpec = (1 / (1 + lambdaO)) * std::max(0.0, h.cosH) * D / absCosTheta(wo) /
                             (4 * h.cosH);
        const double pDiff = wi.z * kInvPi;
        return (1 - transmission) * (ps * pSpec + (1 - ps) * pDiff);
    }
    // Inlined into evaluate() and sample() alike: out of line, the values were computed one
    // wavelength at a time instead of a block at a time (half as fast again).
    __attribute__((always_inline)) BsdfValue evaluateAbove(const Vec3& wo, const Vec3& wi) const {
        if (wi.z <= 0 || wo.z <= 0) return {SampledSpectrum(baseColor.size(), 0.0), 0.0};
        const Half h(wo, wi);
        const GgxDistribution d = ggx();
        const double D = d.D(h.wm), lambdaO = d.lambda(wo);
        return {opaqueF(wo, wi, h, D, lambdaO, d.lambda(wi)), opaquePdf(wo, wi, h, D, lambdaO)};
    }
};

}  // namespace terrell
