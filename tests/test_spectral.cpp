// Tests of spectral/: wavelength sampling, CIE colour, Spectrum kinds, RGB upsampling.
// Expected values are computed here independently (quadrature, 1 nm sums over the CSV columns
// read by this file, Planck's law written out), never by the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "spectral/cie.h"
#include "spectral/rgb2spec.h"
#include "spectral/spectrum.h"
#include "spectral/wavelengths.h"
#include "tests/cie_oracle.h"
#include "util/data_path.h"
#include "util/error.h"

using namespace terrell;
using namespace terrell::test;

namespace {

// ---- independent oracles ------------------------------------------------------------------

// Reflectance under D65 -> XYZ normalised so that a perfect white has Y = 1.
template <class F>
Tri reflectanceXYZ(F refl) {
    Tri r;
    double norm = 0;
    for (const auto& [nm, c] : cmfCsv()) {
        const double e = d65Csv().at(nm)[0], v = refl(double(nm)) * e;
        r.x += v * c[0];
        r.y += v * c[1];
        r.z += v * c[2];
        norm += e * c[1];
    }
    r.x /= norm;
    r.y /= norm;
    r.z /= norm;
    return r;
}

// The standard XYZ -> linear Rec.709 (D65) matrix.
Tri toRec709(const Tri& c) {
    return {3.2404542 * c.x - 1.5371385 * c.y - 0.4985314 * c.z,
            -0.9692660 * c.x + 1.8760108 * c.y + 0.0415560 * c.z,
            0.0556434 * c.x - 0.2040259 * c.y + 1.0572252 * c.z};
}

// Planck's law, SI units, λ in nm.
double planck(double nm, double kelvin) {
    const double h = 6.62607015e-34, c = 299792458.0, k = 1.380649e-23;
    const double l = nm * 1e-9;
    return 2 * h * c * c / std::pow(l, 5) / (std::exp(h * c / (l * k * kelvin)) - 1);
}
constexpr double kWienNmK = 2.8977719e6;
double planckNormalised(double nm, double kelvin) {
    return planck(nm, kelvin) / planck(kWienNmK / kelvin, kelvin);
}

double visibleShape(double l) {
    const double c = std::cosh(0.0072 * (l - 538.0));
    return 1.0 / (c * c);
}

template <class F>
double simpson(F f, double a, double b, int n) {
    if (n % 2) ++n;
    const double h = (b - a) / n;
    double s = f(a) + f(b);
    for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 ? 4 : 2);
    return s * h / 3;
}

// Monte Carlo XYZ of a spectrum: the mean of `count` hero-wavelength estimates.
Tri estimateXYZ(const Spectrum& s, int count, int n, bool terminate = false, unsigned seed = 7) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    Tri sum;
    for (int k = 0; k < count; ++k) {
        SampledWavelengths w = SampledWavelengths::sampleVisible(u01(rng), n);
        if (terminate) w.terminateSecondary();
        const XYZ c = cie::toXYZ(s.sample(w), w);
        sum.x += c.x;
        sum.y += c.y;
        sum.z += c.z;
    }
    return {sum.x / count, sum.y / count, sum.z / count};
}

void expectRelNear(const Tri& got, const Tri& want, double rel, const std::string& what) {
    EXPECT_NEAR(got.x, want.x, rel * std::abs(want.x)) << what << " X";
    EXPECT_NEAR(got.y, want.y, rel * std::abs(want.y)) << what << " Y";
    EXPECT_NEAR(got.z, want.z, rel * std::abs(want.z)) << what << " Z";
}

const SpectrumLookupStats* findStats(const std::vector<SpectrumLookupStats>& all,
                                     const std::string& name) {
    for (const auto& s : all)
        if (s.name == name) return &s;
    return nullptr;
}

// Tables used by several tests: nodes at 400, 500, 650 nm (non-uniform spacing).
const std::vector<double> kNodes = {400, 500, 650};
const std::vector<double> kValues = {0.2, 0.8, 0.5};
double tableByHand(double l, bool zeroOutside) {
    if (l < 400) return zeroOutside ? 0.0 : 0.2;
    if (l > 650) return zeroOutside ? 0.0 : 0.5;
    if (l <= 500) return 0.2 + (l - 400) / 100.0 * 0.6;
    return 0.8 + (l - 500) / 150.0 * (0.5 - 0.8);
}

}  // namespace

// ---- wavelengths ---------------------------------------------------------------------------

TEST(Wavelengths, VisiblePdfIntegratesToOne) {
    EXPECT_NEAR(simpson([](double l) { return SampledWavelengths::visiblePdf(l); }, 360, 830, 20000),
                1.0, 1e-9);
    EXPECT_EQ(SampledWavelengths::visiblePdf(359.0), 0.0);
    EXPECT_EQ(SampledWavelengths::visiblePdf(831.0), 0.0);
}

TEST(Wavelengths, VisiblePdfHasPbrtShape) {
    const double ref = SampledWavelengths::visiblePdf(538.0);
    for (double l : {360.0, 400.0, 480.5, 600.0, 700.0, 830.0})
        EXPECT_NEAR(SampledWavelengths::visiblePdf(l) / ref, visibleShape(l), 1e-12) << l;
    // Normalisation constant of pbrt-v4 (0.0039398042).
    EXPECT_NEAR(ref, 0.0039398042, 1e-9);
}

TEST(Wavelengths, SampleVisibleLambdaIsInverseCdf) {
    const double total = simpson(visibleShape, 360, 830, 20000);
    EXPECT_NEAR(SampledWavelengths::sampleVisibleLambda(0.0), 360.0, 1e-9);
    EXPECT_NEAR(SampledWavelengths::sampleVisibleLambda(1.0), 830.0, 1e-6);
    double prev = 0;
    for (int k = 1; k < 100; ++k) {
        const double u = k / 100.0;
        const double l = SampledWavelengths::sampleVisibleLambda(u);
        EXPECT_GT(l, prev);
        prev = l;
        const double cdf = simpson(visibleShape, 360, l, 4000) / total;
        EXPECT_NEAR(cdf, u, 1e-8) << "u = " << u;
    }
}

TEST(Wavelengths, HistogramMatchesPdf) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const int bins = 47, count = 400000;
    std::vector<int> hist(bins, 0);
    for (int k = 0; k < count; ++k) {
        const double l = SampledWavelengths::sampleVisibleLambda(u01(rng));
        ++hist[std::min(bins - 1, int((l - 360) / 10))];
    }
    const double total = simpson(visibleShape, 360, 830, 20000);
    for (int b = 0; b < bins; ++b) {
        const double p = simpson(visibleShape, 360 + 10 * b, 370 + 10 * b, 200) / total;
        const double expected = p * count, sigma = std::sqrt(expected * (1 - p));
        EXPECT_NEAR(hist[b], expected, 5 * sigma + 1) << "bin " << b;
    }
}

TEST(Wavelengths, CompanionsAreRotatedInTheWarpedDomain) {
    const double u = 0.83;
    const SampledWavelengths w = SampledWavelengths::sampleVisible(u, 4);
    ASSERT_EQ(w.size(), 4);
    for (int i = 0; i < 4; ++i) {
        double ui = u + i / 4.0;
        if (ui >= 1) ui -= 1;
        const double l = SampledWavelengths::sampleVisibleLambda(ui);
        // Wavelengths and pdfs are float (physics.md, "Precision"): λ to 1e-6 of the double
        // inverse CDF; the pdf is the density of the λ returned, to 1e-6 of the closed form.
        EXPECT_NEAR(w[i], l, 1e-6 * l) << i;
        const double p = 0.0039398042 * visibleShape(w[i]);
        EXPECT_NEAR(w.pdf(i), p, 1e-6 * p) << i;
        EXPECT_EQ(w.pdf(i), SampledWavelengths::visiblePdfOf(w[i])) << i;
        EXPECT_EQ(w.pdf()[i], w.pdf(i));
    }
    EXPECT_FALSE(w.secondaryTerminated());

    const SampledWavelengths uni = SampledWavelengths::sampleUniform(0.5, 4, 400, 800);
    const double expect[4] = {600, 700, 400, 500};
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(uni[i], expect[i], 1e-9);
        EXPECT_NEAR(uni.pdf(i), 1.0 / 400, 1e-6 / 400);  // a float
    }
}

TEST(Wavelengths, TerminateSecondary) {
    SampledWavelengths w = SampledWavelengths::sampleVisible(0.4, 4);
    const double l0 = w[0], p0 = w.pdf(0);
    w.terminateSecondary();
    EXPECT_TRUE(w.secondaryTerminated());
    EXPECT_EQ(w.size(), 4);
    EXPECT_EQ(w[0], l0);
    EXPECT_NEAR(w.pdf(0), p0 / 4, 1e-18);
    for (int i = 1; i < 4; ++i) EXPECT_EQ(w.pdf(i), 0.0);
    w.terminateSecondary();  // idempotent
    EXPECT_NEAR(w.pdf(0), p0 / 4, 1e-18);

    SampledWavelengths one = SampledWavelengths::sampleVisible(0.4, 1);
    const double p1 = one.pdf(0);
    one.terminateSecondary();
    EXPECT_TRUE(one.secondaryTerminated());
    EXPECT_EQ(one.pdf(0), p1);

    // The hero-only estimator stays unbiased: constant 1 still has Y = 1.
    const Tri y = estimateXYZ(Spectrum::constant(1.0), 200000, 4, true);
    EXPECT_NEAR(y.y, 1.0, 0.01);
}

TEST(Wavelengths, ScaledMultipliesEveryWavelengthAndKeepsPdfs) {
    SampledWavelengths w = SampledWavelengths::sampleVisible(0.1, 4);
    const SampledWavelengths s = w.scaled(4.36);
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(s[i], 4.36 * w[i], 1e-6 * 4.36 * w[i]);  // float wavelengths
        EXPECT_EQ(s.pdf(i), w.pdf(i));
    }
    EXPECT_FALSE(s.secondaryTerminated());
    w.terminateSecondary();
    const SampledWavelengths t = w.scaled(0.5);
    EXPECT_TRUE(t.secondaryTerminated());
    EXPECT_EQ(t.pdf(1), 0.0);
    EXPECT_NEAR(t[2], 0.5 * w[2], 1e-12);
}

// ---- CIE -----------------------------------------------------------------------------------

TEST(Cie, MatchingFunctionsFromTable) {
    double ysum = 0;
    for (const auto& [nm, c] : cmfCsv()) ysum += c[1];
    EXPECT_NEAR(cie::yIntegral(), ysum, 1e-9);
    const auto& a = cmfCsv().at(550);
    const auto& b = cmfCsv().at(551);
    EXPECT_NEAR(cie::xBar(550.0), a[0], 1e-12);
    EXPECT_NEAR(cie::yBar(550.25), 0.75 * a[1] + 0.25 * b[1], 1e-12);
    EXPECT_NEAR(cie::zBar(550.5), 0.5 * (a[2] + b[2]), 1e-12);
    EXPECT_EQ(cie::yBar(359.0), 0.0);
    EXPECT_EQ(cie::xBar(831.0), 0.0);
    EXPECT_NEAR(cie::d65(560.0), d65Csv().at(560)[0], 1e-12);
    EXPECT_NEAR(cie::d65(300.5), 0.5 * (d65Csv().at(300)[0] + d65Csv().at(301)[0]), 1e-12);
    EXPECT_EQ(cie::d65(299.0), 0.0);
}

TEST(Cie, D65Chromaticity) {
    // Oracle: the CSV columns summed here.
    const Tri w = oneNmXYZ([](double l) { return d65Csv().at(int(l))[0]; });
    const double s = w.x + w.y + w.z;
    EXPECT_NEAR(w.x / s, 0.3127, 0.001);
    EXPECT_NEAR(w.y / s, 0.3290, 0.001);
    // The library's tables give the same sums.
    double x = 0, y = 0, z = 0;
    for (int l = 360; l <= 830; ++l) {
        x += cie::d65(l) * cie::xBar(l);
        y += cie::d65(l) * cie::yBar(l);
        z += cie::d65(l) * cie::zBar(l);
    }
    EXPECT_NEAR(x / (x + y + z), 0.3127, 0.001);
    EXPECT_NEAR(y / (x + y + z), 0.3290, 0.001);
    EXPECT_NEAR(y / cie::yIntegral(), w.y, 1e-9);
}

TEST(Cie, ToXYZSkipsZeroPdf) {
    SampledWavelengths w = SampledWavelengths::sampleUniform(0.3, 4);
    SampledSpectrum l(4, 1.0);
    const XYZ all = cie::toXYZ(l, w);
    double ysum = 0;
    for (int i = 0; i < 4; ++i) ysum += cie::yBar(w[i]) * 470.0;
    // toXYZ works in float (physics.md, "Precision"): 1e-6, not 1e-12.
    const double want = ysum / 4 / cie::yIntegral();
    EXPECT_NEAR(all.y, want, 1e-6 * want);
    w.terminateSecondary();
    const XYZ hero = cie::toXYZ(l, w);
    const double wantHero = cie::yBar(w[0]) * 470.0 / cie::yIntegral();
    EXPECT_NEAR(hero.y, wantHero, 1e-6 * wantHero);
}

// ---- spectral estimator --------------------------------------------------------------------

TEST(Estimator, ConstantRadianceHasYOne) {
    const Tri want = oneNmXYZ([](double) { return 1.0; });
    EXPECT_NEAR(want.y, 1.0, 1e-12);
    expectRelNear(estimateXYZ(Spectrum::constant(1.0), 200000, 4), want, 0.005, "constant");
    EXPECT_NEAR(Spectrum::constant(1.0).luminance(), 1.0, 1e-12);
}

TEST(Estimator, Blackbody5000K) {
    const Tri want = oneNmXYZ([](double l) { return 3.0 * planckNormalised(l, 5000); });
    expectRelNear(estimateXYZ(Spectrum::blackbody(5000, 3.0), 200000, 4), want, 0.005, "blackbody");
    EXPECT_NEAR(Spectrum::blackbody(5000, 3.0).luminance(), want.y, 1e-6 * want.y);
}

TEST(Estimator, Table) {
    const Spectrum s = Spectrum::table(kNodes, kValues, SpectrumRole::Reflectance, "estimator table");
    const Tri want = oneNmXYZ([](double l) { return tableByHand(l, false); });
    expectRelNear(estimateXYZ(s, 200000, 4), want, 0.005, "table");
    EXPECT_NEAR(s.luminance(), want.y, 1e-9);
}

// ---- blackbody -----------------------------------------------------------------------------

TEST(Blackbody, PeakIsScale) {
    for (double t : {300.0, 2700.0, 5000.0, 6504.0, 1e5}) {
        const Spectrum s = Spectrum::blackbody(t, 2.5);
        const double peak = kWienNmK / t;
        EXPECT_NEAR(s(peak), 2.5, 1e-12) << t;
        EXPECT_LT(s(peak * 0.99), 2.5);
        EXPECT_LT(s(peak * 1.01), 2.5);
        EXPECT_EQ(s.maxValue(), 2.5);
    }
}

TEST(Blackbody, RatioIsPlancks) {
    const Spectrum s = Spectrum::blackbody(5000);
    for (auto [a, b] : {std::pair{400.0, 700.0}, {350.0, 1500.0}, {50.0, 600.0}, {2000.0, 10000.0}}) {
        const double want = planck(a, 5000) / planck(b, 5000);
        EXPECT_NEAR(s(a) / s(b), want, 1e-9 * want) << a << " / " << b;
        EXPECT_NEAR(s(a), planckNormalised(a, 5000), 1e-9 * planckNormalised(a, 5000));
    }
}

TEST(Blackbody, DopplerShiftIsAHotterBlackbody) {
    // physics.md 4.3/4.5: L_world(λ) = D⁵ L_rest(Dλ). For Planck, B(Dλ, T) D⁵ = B(λ, DT), and
    // the peak normalisation B(λ_peak(T), T) = 2hc² T⁵ / (b⁵ (e^{hc/kb} − 1)) grows as T⁵,
    // so the normalised spectra obey N_T(Dλ) D⁵ = N_DT(λ) · [B_peak(DT)/B_peak(T)] = N_DT(λ) D⁵.
    const double t = 5000;
    for (double d : {0.3, 0.77, 1.0, 1.7, 4.36}) {
        const double factor = planck(kWienNmK / (d * t), d * t) / planck(kWienNmK / t, t);
        EXPECT_NEAR(factor, std::pow(d, 5), 1e-9 * std::pow(d, 5));
        const Spectrum rest = Spectrum::blackbody(t), hotter = Spectrum::blackbody(d * t);
        for (double l : {380.0, 450.0, 555.0, 700.0, 820.0}) {
            const double lhs = rest(d * l) * std::pow(d, 5);
            const double rhs = hotter(l) * factor;
            EXPECT_NEAR(lhs, rhs, 1e-9 * rhs) << "D = " << d << ", λ = " << l;
        }
    }
}

TEST(Blackbody, ExtremeArgumentsAreFinite) {
    for (double t : {1.0, 10.0, 300.0, 5000.0, 1e5, 1e6}) {
        const Spectrum s = Spectrum::blackbody(t);
        for (double l : {1.0, 3.0, 10.0, 100.0, 555.0, 1e3, 1e4, 1e5}) {
            const double v = s(l);
            EXPECT_TRUE(std::isfinite(v)) << t << " K, " << l << " nm";
            EXPECT_GE(v, 0.0);
            EXPECT_LE(v, 1.0 + 1e-12);
        }
        SampledWavelengths w = SampledWavelengths::sampleUniform(0.2, 8, 1.0, 1e5);
        EXPECT_TRUE(s.sample(w).isFinite());
    }
    EXPECT_TRUE(Spectrum::blackbody(0).isBlack());
}

// ---- tables --------------------------------------------------------------------------------

TEST(Table, InterpolatesAndHoldsEdgesForReflectance) {
    const Spectrum s = Spectrum::table(kNodes, kValues, SpectrumRole::Reflectance, "refl");
    for (double l : {1.0, 399.0, 400.0, 437.5, 500.0, 512.0, 649.9, 650.0, 651.0, 1e5})
        EXPECT_NEAR(s(l), tableByHand(l, false), 1e-12) << l;
    const Spectrum u = Spectrum::table(kNodes, kValues, SpectrumRole::Unitless, "unitless");
    EXPECT_NEAR(u(10.0), 0.2, 1e-15);
    EXPECT_NEAR(u(2000.0), 0.5, 1e-15);
    EXPECT_NEAR(s.maxValue(), 0.8, 1e-15);
    EXPECT_NEAR(s.scaled(2.0)(450.0), 2.0 * tableByHand(450, false), 1e-12);
}

TEST(Table, ZeroOutsideForEmission) {
    const Spectrum s = Spectrum::table(kNodes, kValues, SpectrumRole::Emission, "emit");
    for (double l : {1.0, 399.99, 400.0, 437.5, 650.0, 650.01, 1e5})
        EXPECT_NEAR(s(l), tableByHand(l, true), 1e-12) << l;
}

TEST(Table, UniformGridInterpolates) {
    std::vector<double> nm, v;
    for (int i = 0; i <= 47; ++i) {
        nm.push_back(360 + 10 * i);
        v.push_back(std::sin(0.3 * i) + 2);
    }
    const Spectrum s = Spectrum::table(nm, v, SpectrumRole::Reflectance, "uniform");
    for (double l = 355; l <= 835; l += 0.7) {
        double want;
        if (l <= 360) want = v.front();
        else if (l >= 830) want = v.back();
        else {
            const int i = int((l - 360) / 10);
            const double f = (l - nm[i]) / 10;
            want = v[i] + f * (v[i + 1] - v[i]);
        }
        EXPECT_NEAR(s(l), want, 1e-12) << l;
    }
    for (int i = 0; i <= 47; ++i) EXPECT_NEAR(s(nm[i]), v[i], 1e-12);
}

TEST(Table, CountsLookupsOutsideExactly) {
    const std::string name = "material 'Counter' reflectance";
    const Spectrum s = Spectrum::table(kNodes, kValues, SpectrumRole::Reflectance, name);
    EXPECT_EQ(s.stats().lookups, 0u);
    EXPECT_EQ(findStats(allSpectrumLookupStats(), name), nullptr);  // no lookups yet
    s(450.0);
    s(300.0);   // outside
    s(700.0);   // outside
    s(650.0);   // edge: inside
    SampledWavelengths w = SampledWavelengths::sampleUniform(0.0, 4, 300, 700);  // 300 400 500 600
    s.sample(w);                    // 300 is outside
    s.sample(w.scaled(2.0));        // 600 800 1000 1200: 3 outside
    const Spectrum copy = s.scaled(3.0);  // shares the counters
    copy(1000.0);                   // outside
    const SpectrumLookupStats st = s.stats();
    EXPECT_EQ(st.name, name);
    EXPECT_EQ(st.lookups, 4u + 4u + 4u + 1u);
    EXPECT_EQ(st.outside, 2u + 1u + 3u + 1u);
    const auto all = allSpectrumLookupStats();
    const SpectrumLookupStats* r = findStats(all, name);
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->lookups, 13u);
    EXPECT_EQ(r->outside, 7u);
    // luminance() and maxValue() are not lookups.
    s.luminance();
    s.maxValue();
    EXPECT_EQ(s.stats().lookups, 13u);

    Spectrum renamed = s;
    renamed.setName("renamed table");
    EXPECT_EQ(s.stats().name, "renamed table");

    // Analytic spectra have no data range.
    EXPECT_EQ(Spectrum::constant(2.0).stats().lookups, 0u);
    const Spectrum bb = Spectrum::blackbody(4000);
    bb(10.0);
    EXPECT_EQ(bb.stats().lookups, 0u);
}

TEST(Table, RejectsBadInput) {
    EXPECT_THROW(Spectrum::table({400, 400}, {1, 2}, SpectrumRole::Reflectance, "dup"), InputError);
    EXPECT_THROW(Spectrum::table({500, 400}, {1, 2}, SpectrumRole::Reflectance, "desc"), InputError);
    EXPECT_THROW(Spectrum::table({400, 500}, {1}, SpectrumRole::Reflectance, "size"), InputError);
    EXPECT_THROW(Spectrum::table({}, {}, SpectrumRole::Reflectance, "empty"), InputError);
}

TEST(Table, FromCsv) {
    const std::string dir = ::testing::TempDir();
    const std::string good = dir + "/terrell_spectral_good.csv";
    {
        std::ofstream f(good);
        f << "wavelength,value\n400, 0.2\n500,0.8\n\n650,0.5\n";
    }
    const Spectrum s = Spectrum::fromCsv(good, SpectrumRole::Emission, "csv");
    EXPECT_NEAR(s(450.0), tableByHand(450, true), 1e-12);
    EXPECT_EQ(s(700.0), 0.0);

    const std::string bad = dir + "/terrell_spectral_bad.csv";
    {
        std::ofstream f(bad);
        f << "nm,value\n400,0.2\n450,oops\n";
    }
    try {
        Spectrum::fromCsv(bad, SpectrumRole::Reflectance, "bad");
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(bad), std::string::npos) << what;
        EXPECT_NE(what.find("line 3"), std::string::npos) << what;
    }
    const std::string missing = dir + "/terrell_spectral_missing.csv";
    try {
        Spectrum::fromCsv(missing, SpectrumRole::Reflectance, "missing");
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
    }
    std::remove(good.c_str());
    std::remove(bad.c_str());
}

// ---- CIE illuminant ------------------------------------------------------------------------

TEST(CieIlluminant, D65ScaledTo560) {
    const Spectrum s = Spectrum::cieIlluminant("D65");
    const double at560 = d65Csv().at(560)[0];
    EXPECT_NEAR(s(560.0), 1.0, 1e-12);
    for (int l : {300, 420, 555, 700, 830})
        EXPECT_NEAR(s(double(l)), d65Csv().at(l)[0] / at560, 1e-12) << l;
    EXPECT_EQ(s(299.0), 0.0);
    EXPECT_EQ(s(900.0), 0.0);
    EXPECT_THROW(Spectrum::cieIlluminant("A-nonexistent"), InputError);
}

// ---- RGB upsampling ------------------------------------------------------------------------

TEST(RgbReflectance, BoundedAndSmoothEverywhere) {
    const double colours[][3] = {{0.8, 0.2, 0.1}, {0.1, 0.6, 0.3}, {0.05, 0.05, 0.9},
                                 {1, 0, 0},      {0, 1, 0},      {0, 0, 1},
                                 {1, 1, 0},      {0.3, 0.0, 0.7}, {0.999, 0.998, 0.001}};
    for (const auto& c : colours) {
        const Spectrum s = Spectrum::rgbReflectance(c[0], c[1], c[2]);
        for (double l = 1.0; l <= 1e5; l *= 1.01) {
            const double v = s(l);
            EXPECT_TRUE(v >= 0.0 && v <= 1.0) << l << " nm: " << v;
        }
        EXPECT_TRUE(std::isfinite(s(1e5)) && s(1e5) >= 0 && s(1e5) <= 1);
        double prev = s(360.0);
        for (int l = 361; l <= 830; ++l) {
            const double v = s(double(l));
            EXPECT_LT(std::abs(v - prev), 0.08) << l;  // no jumps at 1 nm
            prev = v;
        }
        EXPECT_LE(s.maxValue(), 1.0);
        for (int l = 360; l <= 830; l += 5) EXPECT_LE(s(double(l)), s.maxValue() + 1e-12);
    }
}

TEST(RgbReflectance, RoundTripThroughD65) {
    const double colours[][3] = {{0.5, 0.5, 0.5}, {0.8, 0.2, 0.1}, {0.1, 0.6, 0.3},
                                 {0.7, 0, 0},     {0, 0.7, 0},     {0, 0, 0.7},
                                 {0.25, 0.5, 0.75}, {0.9, 0.9, 0.2}};
    for (const auto& c : colours) {
        const Spectrum s = Spectrum::rgbReflectance(c[0], c[1], c[2]);
        const Tri rgb = toRec709(reflectanceXYZ([&](double l) { return s(l); }));
        const double got[3] = {rgb.x, rgb.y, rgb.z};
        const double peak = std::max({c[0], c[1], c[2]});
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(got[k], c[k], 0.02 * std::max(c[k], 0.1 * peak))
                << "(" << c[0] << ", " << c[1] << ", " << c[2] << ") channel " << k;
    }
}

TEST(RgbReflectance, WhiteBlackAndClamping) {
    const Spectrum white = Spectrum::rgbReflectance(1, 1, 1);
    const Spectrum black = Spectrum::rgbReflectance(0, 0, 0);
    for (double l : {1.0, 360.0, 555.0, 830.0, 1e5}) {
        EXPECT_NEAR(white(l), 1.0, 1e-9);
        EXPECT_NEAR(black(l), 0.0, 1e-9);
    }
    EXPECT_TRUE(black.isBlack());
    EXPECT_TRUE(Spectrum::rgbReflectance(0.5, 0.5, 0.5).isConstant());
    const Spectrum clamped = Spectrum::rgbReflectance(2.0, -1.0, 0.5);
    const Spectrum ref = Spectrum::rgbReflectance(1.0, 0.0, 0.5);
    for (double l : {400.0, 500.0, 600.0, 700.0}) EXPECT_NEAR(clamped(l), ref(l), 1e-12);
    // The grey coefficients are exact.
    const SigmoidCoefficients g = rgbToSigmoid(0.3, 0.3, 0.3);
    EXPECT_NEAR(evalSigmoidPolynomial(g, 612.0), 0.3, 1e-12);
}

TEST(RgbIlluminant, WhiteIsD65WithLuminanceOne) {
    const Spectrum s = Spectrum::rgbIlluminant(1, 1, 1);
    EXPECT_NEAR(s.luminance(), 1.0, 1e-9);
    const Tri c = oneNmXYZ([&](double l) { return s(l); });
    EXPECT_NEAR(c.y, 1.0, 1e-9);
    const double sum = c.x + c.y + c.z;
    const Tri d = oneNmXYZ([](double l) { return d65Csv().at(int(l))[0]; });
    const double dsum = d.x + d.y + d.z;
    EXPECT_NEAR(c.x / sum, d.x / dsum, 1e-9);
    EXPECT_NEAR(c.y / sum, d.y / dsum, 1e-9);
    EXPECT_NEAR(c.x / sum, 0.3127, 0.001);
    EXPECT_NEAR(c.y / sum, 0.3290, 0.001);
    EXPECT_NEAR(s.scaled(4.0).luminance(), 4.0, 1e-9);
    EXPECT_GE(s.maxValue(), s(460.0));
    EXPECT_TRUE(Spectrum::rgbIlluminant(0, 0, 0).isBlack());
}

TEST(RgbIlluminant, ColourRoundTrip) {
    const double colours[][3] = {{2.0, 1.0, 0.5}, {0.2, 0.4, 0.8}};
    for (const auto& c : colours) {
        const Spectrum s = Spectrum::rgbIlluminant(c[0], c[1], c[2]);
        const Tri rgb = toRec709(oneNmXYZ([&](double l) { return s(l); }));
        const double got[3] = {rgb.x, rgb.y, rgb.z};
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], c[k], 0.02 * c[k]) << k;
        double bound = 0;
        for (int l = 300; l <= 830; ++l) bound = std::max(bound, s(double(l)));
        EXPECT_GE(s.maxValue(), bound);
    }
}

// ---- Sellmeier -----------------------------------------------------------------------------

TEST(Sellmeier, Bk7) {
    const Spectrum s = Spectrum::sellmeierBK7();
    EXPECT_NEAR(s(587.6), 1.5168, 1e-4);
    EXPECT_GT(s(400.0), s(700.0));  // normal dispersion
    EXPECT_FALSE(s.isConstant());
    const auto before = s.stats();
    EXPECT_EQ(s(100.0), s(300.0));
    EXPECT_EQ(s(5000.0), s(2500.0));
    const auto after = s.stats();
    EXPECT_EQ(after.lookups - before.lookups, 4u);
    EXPECT_EQ(after.outside - before.outside, 2u);
    EXPECT_GE(s.maxValue(), s(300.0));
}

// ---- value semantics -----------------------------------------------------------------------

TEST(Spectrum, DefaultIsZeroAndScaledScales) {
    const Spectrum z;
    EXPECT_TRUE(z.isBlack());
    EXPECT_TRUE(z.isConstant());
    EXPECT_EQ(z(500.0), 0.0);
    EXPECT_EQ(z.maxValue(), 0.0);
    const SampledWavelengths w = SampledWavelengths::sampleVisible(0.5, 4);
    EXPECT_TRUE(z.sample(w).isBlack());
    EXPECT_EQ(z.sample(w).size(), 4);

    const Spectrum c = Spectrum::constant(0.25);
    const Spectrum c4 = c.scaled(4.0);
    EXPECT_EQ(c(500.0), 0.25);  // the original is unchanged
    EXPECT_EQ(c4(500.0), 1.0);
    EXPECT_EQ(c4.maxValue(), 1.0);
    EXPECT_TRUE(c4.isConstant());
    EXPECT_TRUE(c.scaled(0.0).isBlack());
    const SampledSpectrum v = Spectrum::blackbody(3000).scaled(2.0).sample(w);
    for (int i = 0; i < 4; ++i) {  // sample() is float (physics.md, "Precision"): 1e-6, not 1e-9
        const double want = 2.0 * planckNormalised(w[i], 3000);
        EXPECT_NEAR(v[i], want, 1e-6 * want);
    }
}

TEST(Spectrum, ConcurrentLookupsAreCountedExactly) {
    const std::string name = "concurrent table";
    const Spectrum s = Spectrum::table(kNodes, kValues, SpectrumRole::Emission, name);
    const SampledWavelengths w = SampledWavelengths::sampleUniform(0.0, 4, 300, 700);  // 1 outside
    const int threads = 4, calls = 20000;
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
        pool.emplace_back([&] {
            for (int k = 0; k < calls; ++k) s.sample(w);
        });
    for (auto& t : pool) t.join();
    EXPECT_EQ(s.stats().lookups, 4ull * threads * calls);
    EXPECT_EQ(s.stats().outside, 1ull * threads * calls);
}
