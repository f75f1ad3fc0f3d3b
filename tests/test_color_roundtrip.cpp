// Spectral -> colour round trip: a Rec.709 reflectance upsampled to a spectrum (Jakob & Hanika
// 2019 sigmoid), lit by D65, integrated against the CIE 1931 2° functions by 1 nm sums here in
// the test (physics.md 8), and converted by ColorPipeline back to Linear Rec.709 must give the
// colour back. And D65 itself must have the D65 chromaticity.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "io/color_pipeline.h"
#include "spectral/cie.h"
#include "spectral/spectrum.h"
#include "util/data_path.h"

using terrell::ColorPipeline;
using terrell::Spectrum;

namespace {

using Vec3 = std::array<double, 3>;

// XYZ of reflectance(λ) lit by D65, normalised so the perfect white (reflectance 1) has Y = 1:
// X = Σ ρ D65 x̄ / Σ D65 ȳ over 360..830 nm, 1 nm steps.
template <class Reflectance>
Vec3 xyzUnderD65(Reflectance&& reflectance) {
    Vec3 xyz{0, 0, 0};
    double norm = 0;
    for (int nm = 360; nm <= 830; ++nm) {
        const double l = nm;
        const double e = terrell::cie::d65(l);
        const double s = reflectance(l) * e;
        xyz[0] += s * terrell::cie::xBar(l);
        xyz[1] += s * terrell::cie::yBar(l);
        xyz[2] += s * terrell::cie::zBar(l);
        norm += e * terrell::cie::yBar(l);
    }
    for (double& c : xyz) c /= norm;
    return xyz;
}

Vec3 convert(const ColorPipeline& p, const std::string& dst, const Vec3& xyz) {
    float buf[3] = {float(xyz[0]), float(xyz[1]), float(xyz[2])};
    p.xyzTo(dst, buf, 1);
    return {buf[0], buf[1], buf[2]};
}

}  // namespace

TEST(ColorRoundTrip, RgbReflectanceUnderD65ComesBack) {
    ColorPipeline p(terrell::dataPath("ocio/config.ocio"));
    const Vec3 colours[] = {{0.5, 0.5, 0.5},  {0.18, 0.18, 0.18}, {0.8, 0.3, 0.2},
                            {0.2, 0.6, 0.3},  {0.25, 0.35, 0.8},  {0.9, 0.85, 0.1},
                            {0.05, 0.05, 0.6}, {0.7, 0.7, 0.65}};
    for (const Vec3& rgb : colours) {
        const Spectrum s = Spectrum::rgbReflectance(rgb[0], rgb[1], rgb[2]);
        const Vec3 back = convert(p, "Linear Rec.709 (sRGB)",
                                  xyzUnderD65([&](double l) { return s(l); }));
        // 2 % of the colour's largest component, per channel (a tiny channel next to a large
        // one is limited by the sigmoid's smoothness, not by a relative error of its own).
        const double mag = std::max({rgb[0], rgb[1], rgb[2]});
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(back[c], rgb[c], 0.02 * mag)
                << "rgb (" << rgb[0] << ", " << rgb[1] << ", " << rgb[2] << ") channel " << c;
    }
}

TEST(ColorRoundTrip, PerfectWhiteUnderD65IsRec709White) {
    ColorPipeline p(terrell::dataPath("ocio/config.ocio"));
    const Vec3 back =
        convert(p, "Linear Rec.709 (sRGB)", xyzUnderD65([](double) { return 1.0; }));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], 1.0, 2e-3) << c;
}

TEST(ColorRoundTrip, D65HasD65Chromaticity) {
    ColorPipeline p(terrell::dataPath("ocio/config.ocio"));
    // D65 seen directly (as emission): through the hand-over space unchanged.
    const Vec3 xyz = convert(p, "CIE-XYZ-D65", xyzUnderD65([](double) { return 1.0; }));
    const double sum = xyz[0] + xyz[1] + xyz[2];
    EXPECT_NEAR(xyz[0] / sum, 0.3127, 1e-3);
    EXPECT_NEAR(xyz[1] / sum, 0.3290, 1e-3);
    EXPECT_NEAR(xyz[1], 1.0, 1e-6);
}
