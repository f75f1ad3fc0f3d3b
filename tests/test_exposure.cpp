// The preview's exposure (io/exposure.h) and views (data/ocio/config.ocio).
#include <gtest/gtest.h>

#include <cmath>

#include "io/color_pipeline.h"
#include "io/exposure.h"
#include "util/error.h"

using namespace terrell;

// Reinhard et al.'s key value by hand: luminances 0.5, 0.5, 2, 2 have the log-average 1, so
// EV = log2(0.18 / 1); black pixels are left out; a black image is not scaled.
TEST(Exposure, KeyValueOfTheLogAverage) {
    std::vector<float> xyz = {0, 0.5f, 0, 0, 0.5f, 0, 0, 2, 0, 0, 2, 0, 0, 0, 0};
    EXPECT_NEAR(autoExposure(xyz), std::log2(0.18), 1e-6);
    EXPECT_EQ(autoExposure({0, 0, 0, 0, 0, 0}), 0.0);
    // Twice the light, one stop less.
    for (float& v : xyz) v *= 2;
    EXPECT_NEAR(autoExposure(xyz), std::log2(0.18) - 1, 1e-6);
}

// The filmic view is a tone curve: black stays black, a grey ramp rises monotonically, and
// far above middle grey it rolls off below the display's white instead of clipping at 1
// where the Standard view already has.
TEST(Exposure, AcesViewIsAToneCurve) {
    ColorPipeline p;
    std::string aces = p.view("aces 1.0 - sdr video");
    EXPECT_EQ(aces, "ACES 1.0 - SDR Video");
    double previous = -1;
    for (double Y : {0.0, 0.01, 0.05, 0.18, 0.5, 1.0, 2.0, 4.0}) {
        // D65 grey of luminance Y in XYZ.
        float rgb[3] = {float(0.95047 * Y), float(Y), float(1.08883 * Y)};
        p.xyzToDisplay(aces, rgb, 1);
        EXPECT_GT(rgb[1], previous) << Y;
        previous = rgb[1];
        if (Y == 0) {
            EXPECT_NEAR(rgb[1], 0, 1e-3);
        }
    }
    float bright[3] = {float(0.95047 * 1.5), 1.5f, float(1.08883 * 1.5)}, std[3] = {bright[0], bright[1], bright[2]};
    p.xyzToDisplay(aces, bright, 1);
    p.xyzToDisplay("Standard", std, 1);
    EXPECT_GT(std[1], 1.0f);    // un-tone-mapped: above the display's white
    EXPECT_LT(bright[1], 1.0f);  // filmic: rolled off
    EXPECT_THROW(p.view("Filmic"), InputError);
}
