#pragma once
#include "core/bsdf/common.h"

namespace terrell {

// Smooth dielectric (glass). eta = n_inside / n_outside at the hero wavelength; a dispersive
// IOR has already terminated the secondary wavelengths (pbrt-v4's rule). The local z axis is
// the geometric outward normal, so wo.z < 0 means the path is inside the body.
struct DielectricBsdf {
    double eta = 1.5;
    int n = 4;  // number of wavelengths carried

    SampledSpectrum f(const Vec3&, const Vec3&) const { return SampledSpectrum(n, 0.0); }
    double pdf(const Vec3&, const Vec3&) const { return 0.0; }
    BsdfValue evaluate(const Vec3&, const Vec3&) const { return {SampledSpectrum(n, 0.0), 0.0}; }
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double, double) const {
        double R = fresnelDielectric(cosTheta(wo), eta);
        double T = 1 - R;
        if (uc < R) {
            Vec3 wi = reflectZ(wo);
            return BsdfSample{SampledSpectrum(n, R / absCosTheta(wi)), wi, R, true, false};
        }
        Vec3 normal = wo.z > 0 ? Vec3(0, 0, 1) : Vec3(0, 0, -1);
        double etaRel = wo.z > 0 ? eta : 1 / eta;
        Vec3 wi;
        if (!refract(wo, normal, etaRel, &wi)) return std::nullopt;
        // Radiance is compressed by η² when it enters a denser medium (camera paths carry
        // radiance, Veach 1997 §5.2).
        double ft = T / (etaRel * etaRel) / absCosTheta(wi);
        return BsdfSample{SampledSpectrum(n, ft), wi, T, true, true};
    }
};

}  // namespace terrell
