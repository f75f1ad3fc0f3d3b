// ColorPipeline (io/color_pipeline.h) against oracles computed independently of OpenColorIO:
// published matrices and the colour-science definitions (primaries -> RGB/XYZ matrix, Bradford
// adaptation), written out here.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "io/color_pipeline.h"
#include "util/data_path.h"
#include "util/error.h"

namespace fs = std::filesystem;
using terrell::ColorPipeline;
using terrell::InputError;

namespace {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;

Vec3 mul(const Mat3& m, const Vec3& v) {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

Mat3 mul(const Mat3& a, const Mat3& b) {
    Mat3 r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
    return r;
}

Mat3 inverse(const Mat3& m) {
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    Mat3 r;
    r[0] = {(m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det,
            (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det,
            (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det};
    r[1] = {(m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det,
            (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det,
            (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det};
    r[2] = {(m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det,
            (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det,
            (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det};
    return r;
}

Vec3 xyToXYZ(double x, double y) { return {x / y, 1.0, (1.0 - x - y) / y}; }

// RGB -> XYZ "normalised primary matrix" from xy primaries and white (SMPTE RP 177-1993).
Mat3 npm(const double prim[3][2], const double white[2]) {
    Mat3 p;
    for (int c = 0; c < 3; ++c) {
        const Vec3 v = xyToXYZ(prim[c][0], prim[c][1]);
        for (int r = 0; r < 3; ++r) p[r][c] = v[r];
    }
    const Vec3 s = mul(inverse(p), xyToXYZ(white[0], white[1]));
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) p[r][c] *= s[c];
    return p;
}

// von Kries adaptation in the Bradford cone space (Lam 1985; as tabulated by Lindbloom,
// "Chromatic Adaptation", brucelindbloom.com).
Mat3 bradford(const double srcWhite[2], const double dstWhite[2]) {
    const Mat3 m = {{{0.8951, 0.2664, -0.1614}, {-0.7502, 1.7135, 0.0367},
                     {0.0389, -0.0685, 1.0296}}};
    const Vec3 s = mul(m, xyToXYZ(srcWhite[0], srcWhite[1]));
    const Vec3 d = mul(m, xyToXYZ(dstWhite[0], dstWhite[1]));
    Mat3 scale{};
    for (int i = 0; i < 3; ++i) scale[i][i] = d[i] / s[i];
    return mul(inverse(m), mul(scale, m));
}

const double kD65[2] = {0.3127, 0.3290};
const double kAcesWhite[2] = {0.32168, 0.33767};  // SMPTE ST 2065-1
const double kAP1[3][2] = {{0.713, 0.293}, {0.165, 0.830}, {0.128, 0.044}};  // S-2014-004
const double kAP0[3][2] = {{0.7347, 0.2653}, {0.0, 1.0}, {0.0001, -0.0770}};  // ST 2065-1

// XYZ (D65) -> linear RGB of an ACES space: Bradford D65 -> ACES white, then the inverse NPM.
Mat3 xyzToAces(const double prim[3][2]) {
    return mul(inverse(npm(prim, kAcesWhite)), bradford(kD65, kAcesWhite));
}

// IEC 61966-2-1:1999 / ITU-R BT.709 XYZ -> linear sRGB, from the BT.709 primaries and D65
// (0.3127, 0.3290), to more digits than the standard's rounded 4-decimal table.
const Mat3 kXyzTo709 = {{{3.2409699419045226, -1.5373831775700939, -0.4986107602930034},
                         {-0.9692436362808796, 1.8759675015077202, 0.0415550574071756},
                         {0.0556300796969936, -0.2039769588889765, 1.0569715142428786}}};

std::string ourConfig() { return terrell::dataPath("ocio/config.ocio"); }

std::vector<float> convert(const ColorPipeline& p, const std::string& dst,
                           const std::vector<Vec3>& xyz) {
    std::vector<float> buf;
    for (const Vec3& v : xyz)
        for (double c : v) buf.push_back(static_cast<float>(c));
    p.xyzTo(dst, buf.data(), xyz.size());
    return buf;
}

const std::vector<Vec3> kSamples = {
    {0.95047, 1.0, 1.08883}, {0.18, 0.19, 0.2},  {0.4124, 0.2126, 0.0193},
    {0.3576, 0.7152, 0.1192}, {0.1805, 0.0722, 0.9505}, {0.5, 0.4, 0.3},
    {2.5, 2.0, 1.0},         {0.05, 0.1, 0.02}};

// |got - want| <= tol * max_c |want_c| per colour (relative to the colour's magnitude, so one
// channel cancelling to ~0 does not demand absolute precision the float pipeline cannot have).
void expectRelative(const std::vector<float>& got, const Vec3& want, size_t i, double tol,
                    const std::string& what) {
    const double mag = std::max({std::abs(want[0]), std::abs(want[1]), std::abs(want[2])});
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(got[3 * i + c], want[c], tol * mag)
            << what << " sample " << i << " channel " << c;
}

// Sets an environment variable for the scope, restoring the old value after.
class ScopedEnv {
public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        if (value)
            ::setenv(name, value, 1);
        else
            ::unsetenv(name);
    }
    ~ScopedEnv() {
        if (old_)
            ::setenv(name_.c_str(), old_->c_str(), 1);
        else
            ::unsetenv(name_.c_str());
    }

private:
    std::string name_;
    std::optional<std::string> old_;
};

std::string outDir() {
    const fs::path d = fs::path(TERRELL_TEST_OUT) / "color";
    fs::create_directories(d);
    return d.string();
}

}  // namespace

TEST(ColorPipeline, ConfigHasTheAdvertisedSpaces) {
    ColorPipeline p(ourConfig());
    EXPECT_EQ(p.configPath(), ourConfig());
    for (const char* cs : {"CIE-XYZ-D65", "Linear Rec.709 (sRGB)", "ACEScg", "ACES2065-1",
                           "scene_linear", "reference", "data"})
        EXPECT_TRUE(p.hasColorspace(cs)) << cs;
    EXPECT_FALSE(p.hasColorspace("No Such Space"));
    EXPECT_FALSE(p.hasColorspace(""));
    const auto names = p.colorspaces();
    for (const char* cs : {"CIE-XYZ-D65", "Linear Rec.709 (sRGB)", "ACEScg", "ACES2065-1"})
        EXPECT_NE(std::find(names.begin(), names.end(), cs), names.end()) << cs;
    EXPECT_NO_THROW(p.requireColorspace("ACEScg"));
}

TEST(ColorPipeline, D65WhiteIsRec709White) {
    ColorPipeline p(ourConfig());
    float rgb[3] = {0.95047f, 1.0f, 1.08883f};  // CIE D65, Y = 1 (CIE 15:2004 table)
    p.xyzTo("Linear Rec.709 (sRGB)", rgb, 1);
    for (float c : rgb) EXPECT_NEAR(c, 1.0, 1e-3);
}

TEST(ColorPipeline, XyzToRec709MatchesIecMatrix) {
    ColorPipeline p(ourConfig());
    const auto got = convert(p, "Linear Rec.709 (sRGB)", kSamples);
    for (size_t i = 0; i < kSamples.size(); ++i)
        expectRelative(got, mul(kXyzTo709, kSamples[i]), i, 1e-3, "Rec.709");
    // scene_linear is the same space.
    EXPECT_EQ(convert(p, "scene_linear", kSamples), got);
}

TEST(ColorPipeline, XyzToAcesMatchesBradfordAdaptedPrimaries) {
    // Oracle: primaries and white of SMPTE S-2014-004 (AP1) / ST 2065-1 (AP0), Bradford CAT
    // from D65 to the ACES white, computed above from first principles. That is the
    // construction of OCIO's "UTILITY - ACES-AP1_to_CIE-XYZ-D65_BFD" builtin (inverted).
    ColorPipeline p(ourConfig());
    const Mat3 toAP1 = xyzToAces(kAP1), toAP0 = xyzToAces(kAP0);
    const auto cg = convert(p, "ACEScg", kSamples);
    const auto ap0 = convert(p, "ACES2065-1", kSamples);
    for (size_t i = 0; i < kSamples.size(); ++i) {
        expectRelative(cg, mul(toAP1, kSamples[i]), i, 2e-3, "ACEScg");
        expectRelative(ap0, mul(toAP0, kSamples[i]), i, 2e-3, "ACES2065-1");
    }
    // D65 white lands on the ACES neutral axis (r = g = b): that is what the adaptation does.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(cg[c], cg[0], 2e-3);
}

TEST(ColorPipeline, XyzToXyzIsIdentity) {
    ColorPipeline p(ourConfig());
    const auto got = convert(p, "CIE-XYZ-D65", kSamples);
    for (size_t i = 0; i < kSamples.size(); ++i)
        for (int c = 0; c < 3; ++c)
            EXPECT_FLOAT_EQ(got[3 * i + c], static_cast<float>(kSamples[i][c]));
}

TEST(ColorPipeline, DisplayEncodesMidGreyAsSrgb) {
    ColorPipeline p(ourConfig());
    // XYZ of Rec.709 (0.5, 0.5, 0.5) is half the D65 white of the BT.709 matrix.
    const Vec3 xyz = mul(inverse(kXyzTo709), Vec3{0.5, 0.5, 0.5});
    float rgb[3] = {float(xyz[0]), float(xyz[1]), float(xyz[2])};
    p.xyzToDisplay(rgb, 1);
    // IEC 61966-2-1: 1.055 * 0.5^(1/2.4) - 0.055 = 0.735357.
    const double want = 1.055 * std::pow(0.5, 1.0 / 2.4) - 0.055;
    for (float c : rgb) EXPECT_NEAR(c, want, 2e-3);
    EXPECT_NEAR(want, 0.7354, 1e-4);

    // The linear segment, and black.
    const Vec3 dark = mul(inverse(kXyzTo709), Vec3{0.002, 0.002, 0.002});
    float d[6] = {float(dark[0]), float(dark[1]), float(dark[2]), 0.f, 0.f, 0.f};
    p.xyzToDisplay(d, 2);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(d[c], 12.92 * 0.002, 2e-3);
    for (int c = 3; c < 6; ++c) EXPECT_NEAR(d[c], 0.0, 1e-6);
}

TEST(ColorPipeline, UnknownColourSpaceListsKnownNames) {
    ColorPipeline p(ourConfig());
    try {
        p.requireColorspace("Rec.2020 Linear");
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind("--colorspace: Rec.2020 Linear: unknown in " + ourConfig(), 0), 0u)
            << msg;
        for (const char* cs : {"CIE-XYZ-D65", "Linear Rec.709 (sRGB)", "ACEScg", "ACES2065-1"})
            EXPECT_NE(msg.find(cs), std::string::npos) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
    float rgb[3] = {0.5f, 0.5f, 0.5f};
    EXPECT_THROW(p.xyzTo("Rec.2020 Linear", rgb, 1), InputError);
}

TEST(ColorPipeline, MissingConfigNamesTheFile) {
    const std::string missing = outDir() + "/no-such-config.ocio";
    try {
        ColorPipeline p(missing);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(missing + ":", 0), 0u) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
}

TEST(ColorPipeline, MalformedConfigNamesTheFile) {
    const std::string bad = outDir() + "/bad-config.ocio";
    std::ofstream(bad) << "ocio_profile_version: 2.1\nroles: [this is not\n";
    try {
        ColorPipeline p(bad);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(bad + ":", 0), 0u) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
}

TEST(ColorPipeline, HonoursOcioEnvironmentVariable) {
    // A copy of our config elsewhere: $OCIO must win over data/ocio/config.ocio.
    const std::string copy = outDir() + "/env-config.ocio";
    fs::copy_file(ourConfig(), copy, fs::copy_options::overwrite_existing);
    {
        ScopedEnv env("OCIO", copy.c_str());
        ColorPipeline p;
        EXPECT_EQ(p.configPath(), copy);
        EXPECT_TRUE(p.hasColorspace("ACEScg"));
        // An explicit path still wins over $OCIO.
        EXPECT_EQ(ColorPipeline(ourConfig()).configPath(), ourConfig());
    }
    {
        const std::string missing = outDir() + "/env-missing.ocio";
        ScopedEnv env("OCIO", missing.c_str());
        try {
            ColorPipeline p;
            FAIL() << "expected InputError";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
        }
    }
    {
        ScopedEnv env("OCIO", "");  // empty: ignored
        EXPECT_EQ(ColorPipeline().configPath(), ourConfig());
    }
    {
        ScopedEnv env("OCIO", nullptr);
        EXPECT_EQ(ColorPipeline().configPath(), ourConfig());
    }
}

TEST(ColorPipeline, ConcurrentUseGivesIdenticalResults) {
    ColorPipeline p(ourConfig());
    const std::vector<float> want = convert(p, "ACEScg", kSamples);
    std::vector<std::vector<float>> got(4);
    std::vector<std::thread> threads;
    for (size_t t = 0; t < got.size(); ++t)
        threads.emplace_back([&, t] {
            // Each thread also builds processors for other spaces in between (cache races).
            for (int rep = 0; rep < 50; ++rep) {
                got[t] = convert(p, rep % 2 ? "ACEScg" : "Linear Rec.709 (sRGB)", kSamples);
                std::vector<float> disp = got[t];
                p.xyzToDisplay(disp.data(), kSamples.size());
            }
        });
    for (auto& th : threads) th.join();
    for (const auto& g : got) EXPECT_EQ(g, want);
}

TEST(ColorPipeline, EmptyBufferIsFine) {
    ColorPipeline p(ourConfig());
    EXPECT_NO_THROW(p.xyzTo("ACEScg", nullptr, 0));
    EXPECT_NO_THROW(p.xyzToDisplay(nullptr, 0));
}
