#include "io/cie_lab.h"

#include <lcms2.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace terrell {

const char* name(WhiteRule rule) {
    switch (rule) {
        case WhiteRule::Given: return "given";
        case WhiteRule::Percentile99: return "p99";
        case WhiteRule::Maximum: return "max";
        case WhiteRule::Black: return "black";
    }
    return "?";
}

double percentile(std::vector<double> values, size_t percent) {
    if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
    const size_t rank = (percent * values.size() + 99) / 100;
    const size_t k = std::max<size_t>(rank, 1) - 1;
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
    return values[k];
}

std::pair<double, WhiteRule> whiteLuminance(const std::vector<float>& xyz) {
    std::vector<double> y;
    y.reserve(xyz.size() / 3);
    for (size_t i = 1; i < xyz.size(); i += 3)
        if (std::isfinite(xyz[i])) y.push_back(xyz[i]);
    const double p99 = percentile(y, 99);
    if (p99 > 0) return {p99, WhiteRule::Percentile99};
    const double max = y.empty() ? 0.0 : *std::max_element(y.begin(), y.end());
    if (max > 0) return {max, WhiteRule::Maximum};
    return {1.0, WhiteRule::Black};
}

CieLab::CieLab(double whiteY) : whiteY_(whiteY) {
    cmsCIEXYZ d65;
    const cmsCIExyY d65xyY = {0.3127, 0.3290, 1.0};
    cmsxyY2XYZ(&d65, &d65xyY);
    x65_ = d65.X;
    y65_ = d65.Y;
    z65_ = d65.Z;
}

Lab CieLab::operator()(double X, double Y, double Z) const {
    const cmsCIEXYZ white = {x65_, y65_, z65_};
    const cmsCIEXYZ p = {X / whiteY_, Y / whiteY_, Z / whiteY_};
    cmsCIELab lab;
    cmsXYZ2Lab(&white, &lab, &p);
    return {lab.L, lab.a, lab.b};
}

double CieLab::deltaE2000(const Lab& a, const Lab& b) {
    const cmsCIELab la = {a.L, a.a, a.b}, lb = {b.L, b.a, b.b};
    return cmsCIE2000DeltaE(&la, &lb, 1, 1, 1);
}

}  // namespace terrell
