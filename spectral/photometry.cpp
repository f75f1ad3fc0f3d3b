#include "spectral/photometry.h"

#include "spectral/cie.h"

namespace terrell {

double luminancePerY() { return kMaxLuminousEfficacy * cie::yIntegral(); }

Spectrum fromPhotometric(double P, const Spectrum& shape) {
    // luminance() is ∫ S ȳ / ∫ ȳ, so 683 ∫ S ȳ dλ = luminancePerY() · luminance().
    double y = shape.luminance();
    return y > 0 ? shape.scaled(P / (luminancePerY() * y)) : Spectrum::constant(0.0);
}

}  // namespace terrell
