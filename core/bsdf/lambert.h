#pragma once
#include "core/bsdf/common.h"

namespace terrell {

struct LambertBsdf {
    SampledSpectrum albedo;

    SampledSpectrum f(const Vec3& wo, const Vec3& wi) const {
        if (!sameHemisphere(wo, wi)) return SampledSpectrum(albedo.size(), 0.0);
        return albedo * kInvPi;
    }
    double pdf(const Vec3& wo, const Vec3& wi) const {
        return sameHemisphere(wo, wi) ? absCosTheta(wi) * kInvPi : 0.0;
    }
    BsdfValue evaluate(const Vec3& wo, const Vec3& wi) const {
        if (!sameHemisphere(wo, wi)) return {SampledSpectrum(albedo.size(), 0.0), 0.0};
        return {albedo * kInvPi, absCosTheta(wi) * kInvPi};
    }
    std::optional<BsdfSample> sample(const Vec3& wo, double, double u1, double u2) const {
        Vec3 wi = sampleCosineHemisphere(u1, u2);
        if (wo.z < 0) wi.z = -wi.z;
        double p = pdf(wo, wi);
        if (p == 0) return std::nullopt;
        return BsdfSample{albedo * kInvPi, wi, p, false, false};
    }
};

}  // namespace terrell
