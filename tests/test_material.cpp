// Materials at render time: what they count and evaluate beyond their BSDFs.
#include <gtest/gtest.h>

#include "core/material.h"

using namespace terrell;

// A textured RGB emission is an RGB illuminant per texel on CIE D65's data (300–830 nm): its
// lookups outside that range are counted as the material's emission, like an untextured one
// (physics.md 7: every table's extrapolation is reported).
TEST(Material, TexturedEmissionCountsLookupsOutsideItsData) {
    TextureDesc tex;
    tex.name = "glow.png";
    tex.width = tex.height = 1;
    tex.channels = 3;
    tex.texels = {0.5f, 0.8f, 1.0f};
    MaterialDesc d;
    d.name = "glow";
    d.emissiveFactor[0] = d.emissiveFactor[1] = d.emissiveFactor[2] = 1.0;
    d.emissiveTexture.texture = 0;
    Material m(d, {tex}, {tex});
    ASSERT_TRUE(m.isEmissive());
    for (double nm : {290.0, 500.0, 850.0}) {
        SampledWavelengths one = SampledWavelengths::sampleUniform(0.0, 1, nm, nm + 1);
        m.emitted({0.5, 0.5}, one);
    }
    bool found = false;
    for (const SpectrumLookupStats& s : allSpectrumLookupStats())
        if (s.name == "material 'glow' emission") {
            found = true;
            EXPECT_EQ(s.lookups, 3u);
            EXPECT_EQ(s.outside, 2u);
        }
    EXPECT_TRUE(found);
}
