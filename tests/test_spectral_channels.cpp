// Spectral channel names (io/spectral_channels.h), the JCGT 2021 layout: "S0.<λ>nm" with a
// comma and six decimals.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "io/spectral_channels.h"

using terrell::parseSpectralChannel;
using terrell::spectralChannelName;

TEST(SpectralChannels, NamesHaveACommaAndSixDecimals) {
    EXPECT_EQ(spectralChannelName(550), "S0.550,000000nm");
    EXPECT_EQ(spectralChannelName(380.25), "S0.380,250000nm");
    EXPECT_EQ(spectralChannelName(1000), "S0.1000,000000nm");
    EXPECT_EQ(spectralChannelName(5.5), "S0.5,500000nm");
    EXPECT_EQ(spectralChannelName(412.0000004), "S0.412,000000nm");  // rounded to 1e-6 nm
    EXPECT_EQ(spectralChannelName(412.0000006), "S0.412,000001nm");
}

TEST(SpectralChannels, BadWavelengthsThrow) {
    EXPECT_THROW(spectralChannelName(0), std::invalid_argument);
    EXPECT_THROW(spectralChannelName(-550), std::invalid_argument);
    EXPECT_THROW(spectralChannelName(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
    EXPECT_THROW(spectralChannelName(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(SpectralChannels, ParseTakesExactlyThatFormat) {
    EXPECT_EQ(parseSpectralChannel("S0.550,000000nm"), 550.0);
    EXPECT_EQ(parseSpectralChannel("S0.380,250000nm"), 380.25);
    EXPECT_EQ(parseSpectralChannel("S0.1000,000001nm"), 1000.000001);
    for (const char* bad : {"S0.550.000000nm", "S0.550,0nm", "S0.550,0000000nm", "S0.550,000000",
                            "S0.550,000000nmx", "S1.550,000000nm", "T.550,000000nm",
                            "S0.,000000nm", "S0.-5,000000nm", "S0.+5,000000nm", "S0.5 ,000000nm",
                            "S0.550,000000Hz", "S0.0,000000nm", "R", "", "S0.", "normal.X"})
        EXPECT_FALSE(parseSpectralChannel(bad)) << bad;
}

TEST(SpectralChannels, RoundTripAcrossTheVisible) {
    for (double nm = 360; nm <= 830; nm += 2.5) {
        const auto back = parseSpectralChannel(spectralChannelName(nm));
        ASSERT_TRUE(back) << nm;
        EXPECT_NEAR(*back, nm, 5e-7) << nm;
    }
}
