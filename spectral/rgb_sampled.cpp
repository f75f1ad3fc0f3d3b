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

SampledSpectrum sampleRgbReflectance(double r, double g, double b, const SampledWavelengths& l) {
    SigmoidCoefficients c = rgbToSigmoid(std::clamp(r, 0.0, 1.0), std::clamp(g, 0.0, 1.0),
                                         std::clamp(b, 0.0, 1.0));
    SampledSpectrum s(l.size());
    for (int i = 0; i < l.size(); ++i) s[i] = evalSigmoidPolynomial(c, l[i]);
    return s;
}

SampledSpectrum sampleRgbIlluminant(double r, double g, double b, const SampledWavelengths& l) {
    double m = std::max({r, g, b, 0.0});
    SampledSpectrum s(l.size(), 0.0);
    if (m <= 0) return s;
    double scale = 2 * m;
    SigmoidCoefficients c = rgbToSigmoid(std::clamp(r / scale, 0.0, 1.0),
                                         std::clamp(g / scale, 0.0, 1.0),
                                         std::clamp(b / scale, 0.0, 1.0));
    for (int i = 0; i < l.size(); ++i)
        s[i] = scale * evalSigmoidPolynomial(c, l[i]) * d65UnitLuminance(l[i]);
    return s;
}

}  // namespace terrell
