// SampledWavelengths: the wavelengths (nm) one camera path carries, with their pdfs.
//
// The hero wavelength is importance-sampled over the visible range from u; companion i is
// placed at u + i/n (mod 1) in the same warped domain (pbrt-v4's rotation of the hero, Wilkie
// et al. 2014), so every wavelength is distributed by the same pdf and the set is stratified.
// A frame change (physics.md 4.2) rescales all of them by one factor; the pdfs stay those of
// the camera-frame wavelengths because the estimator integrates over camera-frame λ.
#pragma once
#include "spectral/sampled_spectrum.h"

namespace terrell {

inline constexpr double kLambdaMin = 360.0;  // nm, range of the CIE 1931 table we ship
inline constexpr double kLambdaMax = 830.0;

class SampledWavelengths {
public:
    // Visible-importance sampling, pdf ∝ 1/cosh²(0.0072 (λ − 538)) on [360, 830]; u in [0, 1),
    // 1 <= n <= kMaxWavelengths (std::invalid_argument otherwise). pdf(i) is the density of
    // wavelength i alone, visiblePdfOf(λ_i) of the float λ_i returned (so the estimator is
    // unbiased whatever the rounding of λ); cie::toXYZ averages the n estimates. In float, four
    // wavelengths at a time (physics.md, "Precision: where float and where double").
    static SampledWavelengths sampleVisible(double u, int n);

    SampledWavelengths() = default;
    // Copies only the wavelengths in use (sampled_spectrum.h, detail).
    SampledWavelengths(const SampledWavelengths& o) : n_(o.n_), terminated_(o.terminated_) {
        detail::copyValues(lambda_, o.lambda_, n_);
        detail::copyValues(pdf_, o.pdf_, n_);
    }
    SampledWavelengths& operator=(const SampledWavelengths& o) {
        n_ = o.n_;
        terminated_ = o.terminated_;
        detail::copyValues(lambda_, o.lambda_, n_);
        detail::copyValues(pdf_, o.pdf_, n_);
        return *this;
    }
    // Uniform on [lo, hi] (tests; also the reference estimator). λ = lo + u_i (hi − lo) in
    // double, rounded to float once; pdf 1/(hi − lo).
    static SampledWavelengths sampleUniform(double u, int n, double lo = kLambdaMin,
                                            double hi = kLambdaMax);
    static double visiblePdf(double lambda);      // 0 outside [360, 830]; double, for setup
    static double sampleVisibleLambda(double u);  // closed-form inverse CDF of visiblePdf
    // The density sampleVisible gives a wavelength λ in [360, 830]: visiblePdf in the float
    // formula sampleVisible evaluates, norm · 4t/(1 + t)², t = e^{2a(λ − 538)}, bit for bit.
    static float visiblePdfOf(float lambda);

    int size() const { return n_; }
    float operator[](int i) const { return lambda_[i]; }
    float pdf(int i) const { return pdf_[i]; }
    SampledSpectrum pdf() const;
    // Block b of the wavelengths and of the pdfs (lanes 4b .. 4b + 3; pdf 0 past n).
    Float4 lambdaBlock(int b) const { return Float4::load(lambda_ + detail::kValueBlock * b); }
    Float4 pdfBlock(int b) const { return Float4::load(pdf_ + detail::kValueBlock * b); }

    // Dispersion: only the hero can follow a wavelength-dependent direction; the others are
    // dropped and the hero's pdf divided by n so the estimator stays unbiased (pbrt-v4).
    // The secondaries keep their λ (so spectra can still be evaluated there) with pdf 0;
    // size() is unchanged. Calling it again does nothing.
    void terminateSecondary();
    bool secondaryTerminated() const { return terminated_; }

    // The same path seen in another frame: every λ multiplied by `factor` (λ_rest = D λ),
    // converted to float once: one multiply per block. pdfs and the terminated flag are kept.
    SampledWavelengths scaled(double factor) const {
        SampledWavelengths w;
        w.n_ = n_;
        w.terminated_ = terminated_;
        const Float4 f = Float4::broadcast(float(factor));
        detail::forUsedBlocks(n_, [&](int b) {
            (lambdaBlock(b) * f).store(w.lambda_ + detail::kValueBlock * b);
            pdfBlock(b).store(w.pdf_ + detail::kValueBlock * b);
        });
        return w;
    }

private:
    // The blocks in use are set (sampled_spectrum.h, detail); pdf_ is 0 in [n, roundUp(n)).
    alignas(16) float lambda_[kMaxWavelengths];
    alignas(16) float pdf_[kMaxWavelengths];
    int n_ = 0;
    bool terminated_ = false;
};

}  // namespace terrell
