#pragma once
#include "core/bsdf/common.h"

namespace terrell {

// Perfect specular reflector: a delta lobe, f·|cos|/pdf = reflectance.
struct MirrorBsdf {
    SampledSpectrum reflectance;

    SampledSpectrum f(const Vec3&, const Vec3&) const {
        return SampledSpectrum(reflectance.size(), 0.0);
    }
    double pdf(const Vec3&, const Vec3&) const { return 0.0; }
    BsdfValue evaluate(const Vec3&, const Vec3&) const {
        return {SampledSpectrum(reflectance.size(), 0.0), 0.0};
    }
    std::optional<BsdfSample> sample(const Vec3& wo, double, double, double) const {
        Vec3 wi = reflectZ(wo);
        double c = absCosTheta(wi);
        if (c == 0) return std::nullopt;
        return BsdfSample{reflectance * (1.0 / c), wi, 1.0, true, false};
    }
};

}  // namespace terrell
