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
// < 1e-12 nm.
inline double atanhFast(double v) { return 0.5 * std::log((1.0 + v) / (1.0 - v)); }

// The float form of the same sampling (sampleVisible). With v = tanh(a(λ − λ0)) linear in u,
//   λ = λ0 + ln((1 + v)/(1 − v)) / (2a),
//   1 + v = (1 + tanh_min) + u R,  1 − v = (1 − tanh_max) + (1 − u) R,  R = tanh_max − tanh_min:
// both sums of positive terms, so neither loses digits near the ends of the range (1 − v
// computed as such would lose 6 of float's 24 bits near 830 nm). The pdf is that of the λ
// returned, p(λ) = norm / cosh²(a(λ − λ0)) = 4 norm t/(1 + t)², t = e^{2a(λ − λ0)}.
// Its constants, as literals (the double values to 17 digits, rounded to float) so that they
// are constants of the code, folded into the instructions: 1 + tanh_min, 1 − tanh_max,
// R = tanh_max − tanh_min (tanh_min = tanh(a(360 − 538)), tanh_max = tanh(a(830 − 538))),
// 1/(2a), 2a and 4 norm = 4a/R. Tests/test_spectral_float.cpp holds sampleVisible to the
// double inverse CDF and visiblePdfOf to visiblePdf (1e-6), which wrong constants would fail.
struct VisibleFloat {
    static constexpr float onePlusMin = float(0.143089374530172);
    static constexpr float oneMinusMax = float(0.029408653059730172);
    static constexpr float range = float(1.8275019724100978);
    static constexpr float invTwoA = float(0.5 / kA);
    static constexpr float twoA = float(2.0 * kA);
    static constexpr float fourNorm = float(0.01575921691729763);
};

inline Float4 visiblePdf4(Float4 lambda) {
    using c = VisibleFloat;
    const Float4 t =
        simd::exp(Float4::broadcast(c::twoA) * (lambda - Float4::broadcast(float(kCentre))));
    const Float4 onePlusT = t + Float4::broadcast(1.0f);
    return Float4::broadcast(c::fourNorm) * t / (onePlusT * onePlusT);
}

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

float SampledWavelengths::visiblePdfOf(float lambda) {
    return visiblePdf4(Float4::broadcast(lambda)).first();
}

SampledWavelengths SampledWavelengths::sampleVisible(double u, int n) {
    if (n < 1 || n > kMaxWavelengths) checkCount(n);
    using c = VisibleFloat;
    SampledWavelengths w;
    w.n_ = n;
    // u in [0, 1) as a float below 1 (a u within 2^-25 of 1 would round to 1).
    const float uf = std::min(std::max(float(u), 0.0f), 0x1.fffffep-1f);
    const Float4 one = Float4::broadcast(1.0f), base = Float4::broadcast(uf);
    const Float4 step = Float4::broadcast(1.0f / float(n));
    const Float4 onePlusMin = Float4::broadcast(c::onePlusMin),
                 oneMinusMax = Float4::broadcast(c::oneMinusMax);
    const Float4 range = Float4::broadcast(c::range), invTwoA = Float4::broadcast(c::invTwoA);
    const Float4 lo = Float4::broadcast(float(kLambdaMin)),
                 hi = Float4::broadcast(float(kLambdaMax));
    const Float4 centre = Float4::broadcast(float(kCentre));
    detail::forUsedBlocks(n, [&](int b) {
        // u_i = u + i/n, wrapped into [0, 1) (u_i < 2).
        Float4 ui = base + (simd::laneIndices() + Float4::broadcast(float(4 * b))) * step;
        ui = ui - (one & (ui >= one));
        const Float4 ratio = (onePlusMin + ui * range) / (oneMinusMax + (one - ui) * range);
        const Float4 lambda = min(max(centre + simd::log(ratio) * invTwoA, lo), hi);
        const Float4 used = simd::lanesBelow(n, b);
        (lambda & used).store(w.lambda_ + detail::kValueBlock * b);
        (visiblePdf4(lambda) & used).store(w.pdf_ + detail::kValueBlock * b);
    });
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
