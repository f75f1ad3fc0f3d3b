// Hero-wavelength sampling (wavelengths.h). The visible pdf is pbrt-v4's
//   p(λ) ∝ 1 / cosh²(a (λ − λ0)),  a = 0.0072 nm⁻¹, λ0 = 538 nm, on [kLambdaMin, kLambdaMax],
// whose CDF is closed-form: P(λ) = (tanh(a(λ−λ0)) − tanh(a(λmin−λ0))) / (tanh(a(λmax−λ0)) − tanh(a(λmin−λ0))).
#include "spectral/wavelengths.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace terrell {
namespace {

constexpr double kA = 0.0072;
constexpr double kCentre = 538.0;

struct VisibleConstants {
    double tanhMin, tanhRange, norm;
    VisibleConstants() {
        tanhMin = std::tanh(kA * (kLambdaMin - kCentre));
        tanhRange = std::tanh(kA * (kLambdaMax - kCentre)) - tanhMin;
        norm = kA / tanhRange;  // ∫ sech²(a(λ−λ0)) dλ = tanhRange / a
    }
};

const VisibleConstants& visible() {
    static const VisibleConstants c;
    return c;
}

// atanh(v) for |v| < 1 by one log: glibc's atanh goes through log1p, several times dearer.
// The log of (1 + v)/(1 − v) is within an ulp or two of it in absolute terms, so λ moves by
// < 1e-12 nm; the pdf is computed from v and so stays that of the sample.
inline double atanhFast(double v) { return 0.5 * std::log((1.0 + v) / (1.0 - v)); }

void checkCount(int n) {
    if (n < 1 || n > kMaxWavelengths)
        throw std::invalid_argument("SampledWavelengths: n = " + std::to_string(n) +
                                    " outside [1, " + std::to_string(kMaxWavelengths) + "]");
}

// u + i/n wrapped into [0, 1).
double rotated(double u, int i, int n) {
    double x = u + double(i) / double(n);
    x -= std::floor(x);
    return x;
}

}  // namespace

double SampledWavelengths::visiblePdf(double lambda) {
    if (!(lambda >= kLambdaMin && lambda <= kLambdaMax)) return 0.0;
    const double c = std::cosh(kA * (lambda - kCentre));
    return visible().norm / (c * c);
}

double SampledWavelengths::sampleVisibleLambda(double u) {
    const VisibleConstants& c = visible();
    u = std::min(std::max(u, 0.0), 1.0);
    const double lambda = kCentre + atanhFast(c.tanhMin + u * c.tanhRange) / kA;
    return std::min(std::max(lambda, kLambdaMin), kLambdaMax);
}

SampledWavelengths SampledWavelengths::sampleVisible(double u, int n) {
    checkCount(n);
    const VisibleConstants& c = visible();
    SampledWavelengths w;
    w.n_ = n;
    detail::fillValues(w.lambda_, n, 0.0f);
    detail::fillValues(w.pdf_, n, 0.0f);
    for (int i = 0; i < n; ++i) {
        // v = tanh(a(λ − λ0)) directly from the CDF, and 1/cosh² = 1 − tanh²: no cosh needed.
        const double v = c.tanhMin + std::min(std::max(rotated(u, i, n), 0.0), 1.0) * c.tanhRange;
        const double lambda = kCentre + atanhFast(v) / kA;
        w.lambda_[i] = float(std::min(std::max(lambda, kLambdaMin), kLambdaMax));
        w.pdf_[i] = float(c.norm * (1.0 - v * v));
    }
    return w;
}

SampledWavelengths SampledWavelengths::sampleUniform(double u, int n, double lo, double hi) {
    checkCount(n);
    if (!(hi > lo)) throw std::invalid_argument("SampledWavelengths::sampleUniform: hi <= lo");
    SampledWavelengths w;
    w.n_ = n;
    detail::fillValues(w.lambda_, n, 0.0f);
    detail::fillValues(w.pdf_, n, 0.0f);
    const float pdf = float(1.0 / (hi - lo));
    for (int i = 0; i < n; ++i) {
        w.lambda_[i] = float(lo + rotated(u, i, n) * (hi - lo));
        w.pdf_[i] = pdf;
    }
    return w;
}

SampledSpectrum SampledWavelengths::pdf() const {
    return SampledSpectrum::generateBlocks(n_, [&](int b) { return pdfBlock(b); });
}

void SampledWavelengths::terminateSecondary() {
    if (terminated_) return;
    terminated_ = true;
    if (n_ <= 1) return;
    for (int i = 1; i < n_; ++i) pdf_[i] = 0.0f;
    pdf_[0] /= float(n_);
}

}  // namespace terrell
