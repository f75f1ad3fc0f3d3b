// CIELAB and CIEDE2000 of absolute CIE XYZ, one convention for every tool that scores colour
// (`terrell compare`, io/image_compare.h, and the render's own error estimate,
// io/error_estimate.h): XYZ divided by a white luminance Y_w, -> CIELAB against the D65 white
// (xy 0.3127, 0.3290; Y = 1) by Little CMS's cmsXYZ2Lab, -> cmsCIE2000DeltaE(kL = kC = kH = 1).
#pragma once
#include <cstddef>
#include <utility>
#include <vector>

namespace terrell {

// How Y_w was chosen: given, the 99th percentile of the image's Y (the brightest percent —
// highlights, lamps seen directly — maps above L* = 100 rather than setting the white), its
// maximum when that percentile is not positive, or 1 for a black image.
enum class WhiteRule { Given, Percentile99, Maximum, Black };
const char* name(WhiteRule rule);  // "given", "p99", "max", "black"

// Y_w of an image of interleaved CIE XYZ by the rule above (non-finite values ignored).
std::pair<double, WhiteRule> whiteLuminance(const std::vector<float>& xyz);

// Nearest rank: the smallest value with at least `percent` % of the values at or below it, the
// value of rank ceil(percent · n / 100) (in integers, so 99 % of 100 values is rank 99); NaN
// for no values.
double percentile(std::vector<double> values, size_t percent);

struct Lab {
    double L, a, b;
};

class CieLab {
public:
    explicit CieLab(double whiteY);  // finite, > 0
    Lab operator()(double X, double Y, double Z) const;
    static double deltaE2000(const Lab& a, const Lab& b);

private:
    double x65_, y65_, z65_;  // the D65 white, Y = 1
    double whiteY_;
};

}  // namespace terrell
