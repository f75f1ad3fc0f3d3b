// Student's t tail through the regularized incomplete beta (util/student_t.h).
#include "util/student_t.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace terrell {

namespace {

// The continued fraction of I_x(a, b) without its prefactor x^a (1-x)^b / (a B(a, b)),
// Numerical Recipes' betacf: it converges in O(sqrt(max(a, b))) terms where
// x < (a + 1)/(a + b + 2). Modified Lentz: each partial denominator kept away from 0 by kTiny.
double betaContinuedFraction(double a, double b, double x) {
    constexpr double kEpsilon = 1e-15, kTiny = 1e-300;
    // Enough for the degrees of freedom below kNormalDof (a = dof/2 = 5e7 takes some 10^4).
    const int maxTerms = 1000 + int(20 * std::sqrt(std::max(a, b)));
    auto guarded = [](double v) { return std::abs(v) < kTiny ? kTiny : v; };
    double c = 1, d = 1 / guarded(1 - (a + b) * x / (a + 1));
    double h = d;
    for (int m = 1; m <= maxTerms; ++m) {
        const double m2 = 2.0 * m;
        // The even step d_{2m}, then the odd one d_{2m+1}.
        double aa = m * (b - m) * x / ((a - 1 + m2) * (a + m2));
        d = 1 / guarded(1 + aa * d);
        c = guarded(1 + aa / c);
        h *= d * c;
        aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1 + m2));
        d = 1 / guarded(1 + aa * d);
        c = guarded(1 + aa / c);
        const double step = d * c;
        h *= step;
        if (std::abs(step - 1) < kEpsilon) return h;
    }
    throw std::logic_error("regularizedIncompleteBeta: no convergence for a = " +
                           std::to_string(a) + ", b = " + std::to_string(b) +
                           ", x = " + std::to_string(x));
}

}  // namespace

double regularizedIncompleteBeta(double a, double b, double x) {
    if (!(a > 0 && b > 0 && x >= 0 && x <= 1))
        throw std::invalid_argument("regularizedIncompleteBeta: needs a, b > 0 and 0 <= x <= 1, "
                                    "got a = " + std::to_string(a) + ", b = " +
                                    std::to_string(b) + ", x = " + std::to_string(x));
    if (x == 0 || x == 1) return x;
    // x^a (1-x)^b / B(a, b), in logarithms: for large a and b each factor alone under- or
    // overflows.
    const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                  a * std::log(x) + b * std::log1p(-x));
    if (x < (a + 1) / (a + b + 2)) return front * betaContinuedFraction(a, b, x) / a;
    return 1 - front * betaContinuedFraction(b, a, 1 - x) / b;
}

double studentTwoSidedP(double t, double dof) {
    if (!(dof > 0))
        throw std::invalid_argument("studentTwoSidedP: degrees of freedom must be > 0, got " +
                                    std::to_string(dof));
    if (std::isnan(t)) return std::numeric_limits<double>::quiet_NaN();
    if (std::isinf(t)) return 0;
    if (dof >= kNormalDof) return std::erfc(std::abs(t) / std::sqrt(2.0));
    const double t2 = t * t;
    return regularizedIncompleteBeta(dof / 2, 0.5, dof / (dof + t2));
}

}  // namespace terrell
