// The float evaluation of spectra at a path's wavelengths (docs/physics.md, "Precision: where
// float and where double"): the Float4 block arithmetic and transcendental functions, and every
// per-path spectral computation against the double one it replaced. Expected values are the
// double forms (operator(), visiblePdf, sampleVisibleLambda, cie::xBar/yBar/zBar) or computed
// here; 1e-6 relative is float's reach after a handful of operations (2^-24 = 6e-8 each).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "spectral/cie.h"
#include "spectral/float4.h"
#include "spectral/rgb2spec.h"
#include "spectral/rgb_sampled.h"
#include "spectral/spectrum.h"
#include "spectral/wavelengths.h"

using namespace terrell;

namespace {

double relative(double got, double want) { return std::abs(got - want) / std::abs(want); }

// Wavelengths λ0, λ0 + step, ... (float, as a path carries them), in one set of n.
SampledWavelengths evenly(double first, double last, int n) {
    // sampleUniform's companions sit at lo + (i/n)(hi − lo): an even grid from `first`.
    const double hi = first + (last - first) * n / std::max(1, n - 1);
    return SampledWavelengths::sampleUniform(0.0, n, first, n > 1 ? hi : first + 1);
}

}  // namespace

// ---- Float4 ----------------------------------------------------------------------------------

TEST(FloatMath, ExpExpm1AndLogWithinTwoUlps) {
    // 2 ulps of a float relative to its value: 2 · 2^-23 at worst.
    const double ulps2 = 2 * std::ldexp(1.0, -23);
    double worstExp = 0, worstExpm1 = 0, worstLog = 0;
    for (int k = 0; k <= 20000; ++k) {
        const float x = float(-87.0 + 175.0 * k / 20000);  // exp, expm1: [−87, 88]
        const float e = simd::exp(Float4::broadcast(x)).first();
        worstExp = std::max(worstExp, relative(e, std::exp(double(x))));
        const float m = simd::expm1(Float4::broadcast(x)).first();
        worstExpm1 = std::max(worstExpm1, relative(m, std::expm1(double(x))));
        const float y = float(std::ldexp(1.0, -120) * std::pow(2.0, 240.0 * k / 20000));  // log
        const float l = simd::log(Float4::broadcast(y)).first();
        if (std::abs(std::log(double(y))) > 0.1)
            worstLog = std::max(worstLog, relative(l, std::log(double(y))));
        else  // near ln 1 = 0, relative to 1
            worstLog = std::max(worstLog, std::abs(l - std::log(double(y))));
    }
    // expm1 near 0, where e^x − 1 would cancel.
    for (float x : {1e-30f, -1e-20f, 1e-7f, -3e-5f, 0.01f, -0.2f, 0.34f, 0.35f, 0.5f, -0.7f})
        worstExpm1 = std::max(
            worstExpm1, relative(simd::expm1(Float4::broadcast(x)).first(), std::expm1(double(x))));
    EXPECT_LT(worstExp, ulps2);
    EXPECT_LT(worstExpm1, ulps2);
    EXPECT_LT(worstLog, ulps2);
    EXPECT_EQ(simd::exp(Float4::zero()).first(), 1.0f);
    EXPECT_EQ(simd::expm1(Float4::zero()).first(), 0.0f);
    EXPECT_EQ(simd::log(Float4::broadcast(1.0f)).first(), 0.0f);
    // exp saturates instead of overflowing: below −87.3 float's smallest normal, above 88 e^88.
    EXPECT_EQ(simd::exp(Float4::broadcast(-1000.0f)).first(),
              simd::exp(Float4::broadcast(-87.3f)).first());
    EXPECT_TRUE(std::isfinite(simd::exp(Float4::broadcast(1000.0f)).first()));
}

TEST(FloatMath, LanesAreIndependent) {
    const Float4 x = Float4::set(0.5f, -2.0f, 10.0f, 60.0f);
    const Float4 e = simd::exp(x), m = simd::expm1(x);
    const Float4 l = simd::log(Float4::set(0.5f, 2.0f, 10.0f, 60.0f));
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(e.lane(i), simd::exp(Float4::broadcast(x.lane(i))).first());
        EXPECT_EQ(m.lane(i), simd::expm1(Float4::broadcast(x.lane(i))).first());
    }
    EXPECT_EQ(l.lane(3), simd::log(Float4::broadcast(60.0f)).first());
    EXPECT_EQ(signMask(Float4::set(1, -1, 2, -2) < Float4::zero()), 0b1010);
}

// ---- SampledSpectrum -------------------------------------------------------------------------

TEST(SampledSpectrum, BlockOperatorsAreTheElementwiseFloatOperations) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    for (int n : {1, 3, 4, 5, 8, 13, 16}) {
        SampledSpectrum a(n), b(n);
        for (int i = 0; i < n; ++i) {
            a[i] = u(rng);
            b[i] = i % 3 == 0 ? 0.0f : u(rng);
        }
        const double s = 1.2345678901234;  // a double scalar is rounded to float once
        const float sf = float(s);
        const SampledSpectrum sum = a + b, diff = a - b, prod = a * b, scaled = a * s,
                              scaled2 = s * a;
        SampledSpectrum acc = a, quot = a, zero(n, 0.0);
        acc += b;
        acc -= a;
        acc *= b;
        acc *= s;
        quot.safeDivide(b);
        zero.safeDivide(b);
        double max = a[0], mean = 0;
        for (int i = 0; i < n; ++i) {
            EXPECT_EQ(sum[i], a[i] + b[i]) << n << " " << i;
            EXPECT_EQ(diff[i], a[i] - b[i]);
            EXPECT_EQ(prod[i], a[i] * b[i]);
            EXPECT_EQ(scaled[i], a[i] * sf);
            EXPECT_EQ(scaled2[i], sf * a[i]);
            EXPECT_EQ(acc[i], ((a[i] + b[i]) - a[i]) * b[i] * sf);
            EXPECT_EQ(quot[i], b[i] != 0.0f ? a[i] / b[i] : 0.0f);
            EXPECT_EQ(zero[i], 0.0f);  // 0/0 is 0
            max = std::max(max, double(a[i]));
            mean += a[i];
        }
        EXPECT_EQ(a.maxValue(), max);
        EXPECT_NEAR(a.average(), mean / n, 1e-12);
        EXPECT_EQ(sum.size(), n);
        // The rest of the last block is set by the constructors: 0.
        const SampledSpectrum c(n, 2.5);
        for (int i = n; i < (n + 3) / 4 * 4; ++i) EXPECT_EQ(c[i], 0.0f) << n << " " << i;
        EXPECT_FALSE(c.isBlack());
        EXPECT_TRUE(SampledSpectrum(n, 0.0).isBlack());
    }
    static_assert(alignof(SampledSpectrum) >= 16, "a block is an aligned SSE register");
}

// ---- wavelengths ----------------------------------------------------------------------------

// The estimator divides by pdf(i); it is unbiased when pdf(i) is the density of the λ_i it
// returns, whatever the rounding of λ_i: visiblePdfOf, in the float formula, bit for bit.
TEST(Wavelengths, SampleVisiblePdfIsTheDensityOfTheWavelengthReturned) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    double worstLambda = 0, worstPdf = 0;
    for (int k = 0; k < 20000; ++k) {
        const int n = 1 + k % kMaxWavelengths;
        const double u = k == 0 ? 0.0 : k == 1 ? std::nextafter(1.0, 0.0) : u01(rng);
        const SampledWavelengths w = SampledWavelengths::sampleVisible(u, n);
        ASSERT_EQ(w.size(), n);
        for (int i = 0; i < n; ++i) {
            double ui = u + double(i) / n;
            ui -= std::floor(ui);
            const double l = SampledWavelengths::sampleVisibleLambda(ui);
            ASSERT_GE(w[i], kLambdaMin);
            ASSERT_LE(w[i], kLambdaMax);
            ASSERT_EQ(w.pdf(i), SampledWavelengths::visiblePdfOf(w[i]));
            worstLambda = std::max(worstLambda, relative(w[i], l));
            worstPdf = std::max(worstPdf, relative(w.pdf(i), SampledWavelengths::visiblePdf(w[i])));
        }
        for (int i = n; i < (n + 3) / 4 * 4; ++i) EXPECT_EQ(w.pdf(i), 0.0f);  // past n: no weight
    }
    EXPECT_LT(worstLambda, 1e-6);
    EXPECT_LT(worstPdf, 1e-6);
}

TEST(Wavelengths, ScaledIsOneFloatMultiplyAndCopiesMoveTheBlocksInUse) {
    for (int n : {1, 4, 6, 16}) {
        const SampledWavelengths w = SampledWavelengths::sampleVisible(0.37, n);
        const double D = 1.7320508075688772;
        const SampledWavelengths s = w.scaled(D), c = w;
        for (int i = 0; i < n; ++i) {
            EXPECT_EQ(s[i], w[i] * float(D));
            EXPECT_EQ(s.pdf(i), w.pdf(i));
            EXPECT_EQ(c[i], w[i]);
            EXPECT_EQ(c.pdf(i), w.pdf(i));
        }
    }
}

// ---- Spectrum::sample against operator() ----------------------------------------------------

TEST(Spectrum, SampleIsTheDoubleSpectrumToFloatPrecision) {
    struct Case {
        const char* what;
        Spectrum s;
        double lo, hi;
        bool reflectance;  // values in [0, 1]: held to 1e-6 absolute (see below)
    };
    const std::vector<Case> cases = {
        {"constant", Spectrum::constant(0.37).scaled(3.0), 300, 900, false},
        {"blackbody 3000 K", Spectrum::blackbody(3000, 2.0), 200, 5000, false},
        {"blackbody 6500 K", Spectrum::blackbody(6500), 100, 3000, false},
        {"blackbody 1e5 K", Spectrum::blackbody(1e5), 10, 1e4, false},
        {"table", Spectrum::table({400, 500, 650}, {0.2, 0.8, 0.5}, SpectrumRole::Reflectance, "f"),
         350, 700, false},
        {"uniform table",
         Spectrum::table({400, 405, 410, 415, 420}, {0.1, 0.4, 0.3, 0.9, 0.6},
                         SpectrumRole::Emission, "u"),
         395, 425, false},
        {"D65", Spectrum::cieIlluminant("D65"), 290, 840, false},
        {"BK7", Spectrum::sellmeierBK7(), 250, 3000, false},
        {"rgb illuminant", Spectrum::rgbIlluminant(2.0, 1.0, 0.5), 300, 830, false},
        {"rgb illuminant blue", Spectrum::rgbIlluminant(0.05, 0.1, 0.9), 300, 830, false},
        {"rgb red", Spectrum::rgbReflectance(1, 0, 0), 200, 2000, true},
        {"rgb green", Spectrum::rgbReflectance(0, 1, 0), 200, 2000, true},
        {"rgb blue", Spectrum::rgbReflectance(0, 0, 1), 200, 2000, true},
        {"rgb yellow", Spectrum::rgbReflectance(0.999, 0.998, 0.001), 200, 2000, true},
        {"rgb paint", Spectrum::rgbReflectance(0.75, 0.12, 0.1), 200, 2000, true},
        {"rgb clamped", Spectrum::rgbReflectance(0.8, 0.2, 0.1).clampedTo(0.5), 360, 830, true},
    };
    for (const Case& c : cases) {
        double worst = 0;
        for (int k = 0; k < 500; ++k) {
            const double first = c.lo + (c.hi - c.lo) * k / 500.0;
            const SampledWavelengths w = evenly(first, first + (c.hi - c.lo) / 500.0, 5);
            const SampledSpectrum v = c.s.sample(w);
            for (int i = 0; i < 5; ++i) {
                const double want = c.s(double(w[i]));
                // A sigmoid's x = c0 d² + x_vertex errs by a few float ulps of its terms, which
                // sigmoid'(x) ≤ ¼ turns into 1e-6 absolute where S is near ½ (rgb2spec.h).
                const double err = c.reflectance ? std::abs(v[i] - want)
                                   : want > 1e-6 * c.s.maxValue()
                                       ? relative(v[i], want)
                                       : std::abs(v[i] - want) / c.s.maxValue();
                worst = std::max(worst, err);
            }
        }
        EXPECT_LT(worst, 1e-6) << c.what;
    }
}

TEST(Spectrum, FloatSampleCountsLookupsAsOperatorDoes) {
    const Spectrum t =
        Spectrum::table({400, 500, 650}, {0.2, 0.8, 0.5}, SpectrumRole::Emission, "float counts");
    const Spectrum u = Spectrum::table({300, 400, 500, 600, 700}, {1, 2, 3, 4, 5},
                                       SpectrumRole::Emission, "float counts uniform");
    const Spectrum bk7 = Spectrum::sellmeierBK7();
    const Spectrum rgb = Spectrum::rgbIlluminant(1.0, 0.5, 0.2);
    for (const Spectrum* s : {&t, &u, &bk7, &rgb}) {
        for (int n : {1, 3, 4, 7, 16}) {
            const SampledWavelengths w = evenly(200, 3000, n);  // both sides of every table
            const auto before = s->stats();
            s->sample(w);
            const auto mid = s->stats();
            for (int i = 0; i < n; ++i) (*s)(double(w[i]));
            const auto after = s->stats();
            EXPECT_EQ(mid.lookups - before.lookups, unsigned(n)) << mid.name;
            EXPECT_EQ(mid.outside - before.outside, after.outside - mid.outside)
                << mid.name << " n " << n;
        }
    }
    // Zero outside an emission table, edge values of a reflectance one, in float as in double.
    const Spectrum r =
        Spectrum::table({400, 500, 650}, {0.2, 0.8, 0.5}, SpectrumRole::Reflectance, "edges");
    const SampledWavelengths w =
        SampledWavelengths::sampleUniform(0.0, 4, 100, 900);  // 100 300 500 700
    const SampledSpectrum e = t.sample(w), h = r.sample(w);
    EXPECT_EQ(e[0], 0.0f);
    EXPECT_EQ(e[3], 0.0f);
    EXPECT_EQ(h[0], 0.2f);
    EXPECT_EQ(h[1], 0.2f);
    EXPECT_EQ(h[3], 0.5f);
}

// Textured colours are the same spectra as the Spectrum objects of their RGB.
TEST(Spectrum, TexturedRgbIsTheSpectrumOfItsRgb) {
    const SampledWavelengths w = evenly(360, 830, 16);
    for (auto c : {std::array<double, 3>{0.8, 0.2, 0.1},
                   {0.1, 0.6, 0.3},
                   {0.3, 0.3, 0.3},
                   {1, 1, 1},
                   {0, 0, 0}}) {
        const SampledSpectrum a = sampleRgbReflectance(c[0], c[1], c[2], w);
        const SampledSpectrum b = Spectrum::rgbReflectance(c[0], c[1], c[2]).sample(w);
        const SampledSpectrum e = sampleRgbIlluminant(4 * c[0], 4 * c[1], 4 * c[2], w);
        const Spectrum ill = Spectrum::rgbIlluminant(4 * c[0], 4 * c[1], 4 * c[2]);
        for (int i = 0; i < 16; ++i) {
            EXPECT_NEAR(a[i], b[i], 1e-6) << i;
            const double want = ill(double(w[i]));
            EXPECT_NEAR(e[i], want, 1e-6 * std::max(want, 1e-3)) << i;
        }
    }
}

// ---- CIE --------------------------------------------------------------------------------------

TEST(Cie, ToXYZInFloatIsTheDoubleSumToFloatPrecision) {
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int n : {1, 2, 4, 5, 16}) {
        double worst = 0;
        for (int k = 0; k < 2000; ++k) {
            SampledWavelengths w = SampledWavelengths::sampleVisible(u01(rng), n);
            if (k % 7 == 0) w.terminateSecondary();
            SampledSpectrum L(n);
            for (int i = 0; i < n; ++i) L[i] = float(0.1 + 10 * u01(rng));
            const XYZ got = cie::toXYZ(L, w);
            double x = 0, y = 0, z = 0;
            for (int i = 0; i < n; ++i) {
                if (w.pdf(i) == 0) continue;
                const double f = double(L[i]) / double(w.pdf(i));
                x += f * cie::xBar(w[i]);
                y += f * cie::yBar(w[i]);
                z += f * cie::zBar(w[i]);
            }
            const double norm = 1.0 / (n * cie::yIntegral());
            // Each matching function is held to 1e-6 of the largest of the three (z̄ vanishes
            // in the red, where its relative error is that of a difference of table values).
            const double scale = std::max({x, y, z}) * norm;
            worst =
                std::max({worst, std::abs(got.x - x * norm) / scale,
                          std::abs(got.y - y * norm) / scale, std::abs(got.z - z * norm) / scale});
        }
        EXPECT_LT(worst, 1e-6) << n;
    }
    // Outside the table, NaN-free: zero.
    SampledWavelengths far = SampledWavelengths::sampleUniform(0.0, 4, 900, 1300);
    const XYZ none = cie::toXYZ(SampledSpectrum(4, 1.0), far);
    EXPECT_EQ(none.x, 0.0);
    EXPECT_EQ(none.y, 0.0);
    EXPECT_EQ(none.z, 0.0);
}
