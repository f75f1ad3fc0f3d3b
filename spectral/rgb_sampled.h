// RGB -> SampledSpectrum at render time, for textured colours where a Spectrum object per
// hit would be wasteful. Same spectra as Spectrum::rgbReflectance / rgbIlluminant.
#pragma once
#include "spectral/wavelengths.h"

namespace terrell {

// Linear Rec.709 reflectance, channels clamped to [0, 1].
SampledSpectrum sampleRgbReflectance(double r, double g, double b, const SampledWavelengths& l);
// Linear Rec.709 emission: sigmoid(rgb / 2m) · 2m · D65 with luminance 1.
SampledSpectrum sampleRgbIlluminant(double r, double g, double b, const SampledWavelengths& l);
// Y of linear Rec.709: about the luminance of its RGB illuminant.
inline double rec709Luminance(double r, double g, double b) {
    return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}
// CIE D65 scaled so that its luminance ∫ D65 ȳ / ∫ ȳ is 1.
double d65UnitLuminance(double lambda);

namespace detail {
// The same at four wavelengths, in float: the table Spectrum::rgbIlluminant's spectra share
// (spectrum.cpp), 0 outside 300–830 nm.
Float4 d65UnitLuminance4(Float4 lambda);
}  // namespace detail

}  // namespace terrell
