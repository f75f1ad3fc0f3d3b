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

    SampledSpectrum schlick(double cosH) const {
        double m = std::pow(std::clamp(1 - cosH, 0.0, 1.0), 5.0);
        SampledSpectrum F(baseColor.size());
        const double f90d = dielectricF90(), f90 = f90d + (1 - f90d) * metallic;
        for (int i = 0; i < F.size(); ++i) {
            double f0d = dielectricF0(i);
            double f0 = f0d + (baseColor[i] - f0d) * metallic;
            F[i] = f0 + (f90 - f0) * m;
        }
        return F;
    }

    // Opaque part: two-sided (mirrored into the upper hemisphere of wo).
    SampledSpectrum f(Vec3 wo, Vec3 wi) const {
        SampledSpectrum zero(baseColor.size(), 0.0);
        if (wo.z < 0) {
            wo.z = -wo.z;
            wi.z = -wi.z;
        }
        if (wi.z <= 0 || wo.z <= 0) return zero;
        Vec3 wm = normalize(wo + wi);
        double cosH = dot(wo, wm);
        SampledSpectrum F = schlick(cosH);
        GgxDistribution d = ggx();
        double spec = d.D(wm) * d.G(wo, wi) / (4 * wo.z * wi.z);
        double md = std::pow(std::clamp(1 - cosH, 0.0, 1.0), 5.0);
        const double f90d = dielectricF90();
        SampledSpectrum out(baseColor.size());
        for (int i = 0; i < out.size(); ++i) {
            double fd = dielectricF0(i);
            double Fdiel = fd + (f90d - fd) * md;
            double diffuse = (1 - metallic) * (1 - Fdiel) * baseColor[i] * kInvPi;
            out[i] = (1 - transmission) * (diffuse + F[i] * spec);
        }
        return out;
    }
    double pdf(Vec3 wo, Vec3 wi) const {
        if (wo.z < 0) {
            wo.z = -wo.z;
            wi.z = -wi.z;
        }
        if (wi.z <= 0 || wo.z <= 0) return 0;
        Vec3 wm = normalize(wo + wi);
        double ps = specularProbability();
        double pSpec = ggx().pdfVisible(wo, wm) / (4 * dot(wo, wm));
        double pDiff = wi.z * kInvPi;
        return (1 - transmission) * (ps * pSpec + (1 - ps) * pDiff);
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
        if (flip) {
            wo.z = -wo.z;
            wi.z = -wi.z;
        }
        double p = pdf(wo, wi);
        if (p <= 0) return std::nullopt;
        return BsdfSample{f(wo, wi), wi, p, false, false};
    }
};

}  // namespace terrell
