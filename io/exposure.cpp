#include "io/exposure.h"

#include <cmath>

namespace terrell {

double autoExposure(const std::vector<float>& xyz) {
    double sum = 0;
    size_t n = 0;
    for (size_t i = 1; i < xyz.size(); i += 3) {
        double Y = xyz[i];
        if (!(Y > 0) || !std::isfinite(Y)) continue;
        sum += std::log(Y);
        ++n;
    }
    if (n == 0) return 0.0;
    return std::log2(0.18) - sum / double(n) / std::log(2.0);
}

double previewExposure(const std::optional<double>& ev, const std::vector<float>& xyz) {
    return ev ? *ev : autoExposure(xyz);
}

}  // namespace terrell
