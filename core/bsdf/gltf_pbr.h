// The glTF 2.0 metallic-roughness model (glTF spec, Appendix B): a Lambertian base under a
// GGX specular layer with Schlick's Fresnel, metals tinting the specular by the base colour;
// KHR_materials_ior sets the dielectric F0, KHR_materials_specular scales and tints it (and sets
// the dielectric F90), and KHR_materials_transmission blends in a smooth dielectric lobe (our
// simplification: transmission is treated as perfectly smooth).
//
// By default in its energy-conserving form (physics.md 14): the GGX lobe completed by Kulla and
// Conty's multiple-scattering lobe, and the base coupled to the whole specular albedo instead
// of weighted by 1 − F at the half vector, so that a white furnace neither glows nor darkens.
// Without the albedo table (compensation null) it is the form as specified, which does both.
#pragma once
#include "core/bsdf/dielectric.h"
#include "core/bsdf/energy_compensation.h"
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
    // The single lobe's albedo, for the energy-conserving form; null: the form as specified.
    const GgxAlbedoTable* compensation = &GgxAlbedoTable::get();

    GgxDistribution ggx() const { return {ggxAlpha(roughness)}; }
    double iorF0() const {
        double r = (ior - 1) / (ior + 1);
        return r * r;
    }
    double dielectricF0(int i) const { return hasSpecular ? specularF0[i] : iorF0(); }
    double dielectricF90() const { return hasSpecular ? specularF90 : 1.0; }
    // Probability of sampling the specular lobe (a heuristic; correctness does not depend on
    // it). Energy-conserving, a metal's multiply scattered share 1 − E(μo) goes to the cosine
    // lobe, which samples it; eo is E(μo), unused by the form as specified.
    double specularProbability(double eo) const {
        return compensation ? 0.5 * (1 - metallic) + metallic * eo : 0.5 + 0.5 * metallic;
    }

    // Opaque part: two-sided (mirrored into the upper hemisphere of wo).
    SampledSpectrum f(Vec3 wo, Vec3 wi) const {
        mirrorAbove(wo, wi);
        if (wi.z <= 0 || wo.z <= 0) return SampledSpectrum(baseColor.size(), 0.0);
        const Half h(wo, wi);
        const GgxDistribution d = ggx();
        const Albedos e = albedos(wo, wi);
        return opaqueF(wo, wi, h, d.D(h.wm), d.lambda(wo), d.lambda(wi), e);
    }
    double pdf(Vec3 wo, Vec3 wi) const {
        mirrorAbove(wo, wi);
        if (wi.z <= 0 || wo.z <= 0) return 0;
        const Half h(wo, wi);
        const GgxDistribution d = ggx();
        return opaquePdf(wo, wi, h, d.D(h.wm), d.lambda(wo), albedoOut(wo));
    }
    // Both, sharing the half vector, D, Λ(wo), the albedos and the Fresnel weight: bit for bit
    // f() and pdf().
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
        if (ucOpaque < specularProbability(albedoOut(wo))) {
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
    // The single lobe's albedo seen from wo and from wi, and its hemispherical average (all
    // zero for the form as specified, which does not use them).
    struct Albedos {
        GgxAlbedo o, i, avg;
    };
    Albedos albedos(const Vec3& wo, const Vec3& wi) const {
        if (!compensation) return {};
        const GgxAlbedoTable::Slice s = compensation->slice(roughness);
        return {s.at(wo.z), s.at(wi.z), s.average()};
    }
    double albedoOut(const Vec3& wo) const {
        return compensation ? compensation->slice(roughness).at(wo.z).e() : 0.0;
    }
    // With wo.z, wi.z > 0; D = D(wm), lambdaO = Λ(wo), lambdaI = Λ(wi).
    SampledSpectrum opaqueF(const Vec3& wo, const Vec3& wi, const Half& h, double D,
                            double lambdaO, double lambdaI, const Albedos& e) const {
        const double spec = D * (1 / (1 + lambdaO + lambdaI)) / (4 * wo.z * wi.z);
        const double m = schlickWeight(h.cosH);
        const double f90d = dielectricF90();
        if (compensation) {
            // physics.md 14.3: f = (1 − metallic) f_dielectric + metallic f_metal, each GGX lobe
            // completed by the multiple-scattering lobe of shape f_ms and colour F_ms, the base
            // coupled to the dielectric's whole specular albedo E_s.
            const double eAvg = e.avg.e(), lost = 1 - eAvg;
            const double fms = lost > 1e-9 ? (1 - e.o.e()) * (1 - e.i.e()) / (kPi * lost) : 0.0;
            auto value = [&](double f0d, double base, const DielectricTerms& t) {
                const double dielectric = (f0d + (f90d - f0d) * m) * spec + t.fms * fms + base * t.base;
                if (metallic == 0) return (1 - transmission) * dielectric;
                const double fmsM = multipleScatteringFresnel(schlickAverage(base, 1), eAvg);
                const double metal = (base + (1 - base) * m) * spec + fmsM * fms;
                return (1 - transmission) * (dielectric + (metal - dielectric) * metallic);
            };
            if (hasSpecular)
                return SampledSpectrum::generate(baseColor.size(), [&](int i) {
                    return value(specularF0[i], baseColor[i], dielectricTerms(specularF0[i], e));
                });
            // F0 from the IOR alone: the dielectric's terms are the same at every wavelength.
            const double f0d = iorF0();
            const DielectricTerms t = dielectricTerms(f0d, e);
            return SampledSpectrum::generate(baseColor.size(),
                                             [&](int i) { return value(f0d, baseColor[i], t); });
        }
        // Schlick's Fresnel of the dielectric (F0 per wavelength, F90) and of the metal (F0 the
        // base colour, F90 1), blended by metallic; the diffuse base under the dielectric.
        const double f90 = f90d + (1 - f90d) * metallic;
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
    // The dielectric's multiple-scattering colour F_ms(F̄_d) and its coupled base per unit base
    // colour, (1 − E_s(μo)) (1 − E_s(μi)) / (π (1 − Ē_s)), for its F0 (physics.md 14.3).
    struct DielectricTerms {
        double fms, base;
    };
    DielectricTerms dielectricTerms(double f0d, const Albedos& e) const {
        const double f90d = dielectricF90(), eAvg = e.avg.e();
        const double fms = multipleScatteringFresnel(schlickAverage(f0d, f90d), eAvg);
        auto specularAlbedo = [&](const GgxAlbedo& a) {
            return f0d * a.a + f90d * a.b + (1 - a.e()) * fms;
        };
        const double kept = 1 - specularAlbedo(e.avg);
        if (kept <= 1e-9) return {fms, 0.0};
        return {fms, (1 - specularAlbedo(e.o)) * (1 - specularAlbedo(e.i)) / (kPi * kept)};
    }
    // The specular lobe's visible-normal pdf G1(wo) max(0, wo·wm) D(wm) / wo.z over the
    // reflection's Jacobian 4 wo·wm, mixed with the cosine lobe; eo = E(μo).
    double opaquePdf(const Vec3& wo, const Vec3& wi, const Half& h, double D, double lambdaO,
                     double eo) const {
        const double ps = specularProbability(eo);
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
        const Albedos e = albedos(wo, wi);
        return {opaqueF(wo, wi, h, D, lambdaO, d.lambda(wi), e),
                opaquePdf(wo, wi, h, D, lambdaO, e.o.e())};
    }
};

}  // namespace terrell
