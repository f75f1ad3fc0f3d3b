#include "spectral/rgb_sampled.h"

#include <algorithm>

#include "spectral/cie.h"
#include "spectral/rgb2spec.h"

namespace terrell {

double d65UnitLuminance(double lambda) {
    static const double scale = [] {
        double num = 0, den = 0;
        for (int nm = int(kLambdaMin); nm <= int(kLambdaMax); ++nm) {
            num += cie::d65(nm) * cie::yBar(nm);
            den += cie::yBar(nm);
        }
        return den / num;
    }();
    return scale * cie::d65(lambda);
}

// In float, four wavelengths at a time, as Spectrum::sample evaluates the same spectra.
SampledSpectrum sampleRgbReflectance(double r, double g, double b, const SampledWavelengths& l) {
    const SigmoidFloat c = centred(
        rgbToSigmoid(std::clamp(r, 0.0, 1.0), std::clamp(g, 0.0, 1.0), std::clamp(b, 0.0, 1.0)));
    return SampledSpectrum::generateBlocks(
        l.size(), [&](int k) { return evalSigmoidPolynomial(c, l.lambdaBlock(k)); });
}

SampledSpectrum sampleRgbIlluminant(double r, double g, double b, const SampledWavelengths& l) {
    double m = std::max({r, g, b, 0.0});
    if (m <= 0) return SampledSpectrum(l.size(), 0.0);
    double scale = 2 * m;
    const SigmoidFloat c =
        centred(rgbToSigmoid(std::clamp(r / scale, 0.0, 1.0), std::clamp(g / scale, 0.0, 1.0),
                             std::clamp(b / scale, 0.0, 1.0)));
    const Float4 s = Float4::broadcast(float(scale));
    return SampledSpectrum::generateBlocks(l.size(), [&](int k) {
        const Float4 lambda = l.lambdaBlock(k);
        return s * evalSigmoidPolynomial(c, lambda) * detail::d65UnitLuminance4(lambda);
    });
}

}  // namespace terrell
