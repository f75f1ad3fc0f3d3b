// Image comparison (io/image_compare.h) and `terrell compare`. Every expected value is worked
// out here independently of the code: rmse and relmse of tiny images by hand; CIEDE2000 against
// the published test data of Sharma, Wu & Dalal (2005), each Lab colour turned into XYZ by the
// CIE formula written below; spectral relative error by hand; Student's t tail against
// published quantiles and its closed forms at 1, 2 and 3 degrees of freedom; the statistical
// comparison's Welch test by hand and its false-alarm rate and power over synthetic renders
// whose noise is known; the CLI's exit status (0 within bounds and agreeing, 1 above a bound,
// 2 different beyond the noise, 3 trouble), its one-line errors and its JSON (checked by a
// small strict parser here).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "cli_runner.h"
#include "io/exr_reader.h"
#include "io/exr_writer.h"
#include "io/image_compare.h"
#include "io/spectral_channels.h"
#include "io/statistical_compare.h"
#include "util/data_path.h"
#include "util/student_t.h"

namespace terrell {
namespace {

namespace fs = std::filesystem;
using test::describe;
using test::RunResult;
using test::runCli;

const std::string kOut = std::string(TERRELL_TEST_OUT) + "/compare";
const double kNaN = std::numeric_limits<double>::quiet_NaN();

using Channels = std::vector<std::pair<std::string, std::vector<float>>>;

ExrImage image(int width, int height, const Channels& channels,
               const std::string& colorspace = "Linear Rec.709 (sRGB)") {
    ExrImage img;
    img.width = width;
    img.height = height;
    for (const auto& [name, values] : channels) img.channels.push_back({name, values});
    if (!colorspace.empty()) img.strings["oiio:ColorSpace"] = colorspace;
    return img;
}

const ColorPipeline& pipeline() {
    static const ColorPipeline p(dataPath("ocio/config.ocio"));
    return p;
}

ImageComparison compare(const ExrImage& a, const ExrImage& b, const CompareOptions& o = {}) {
    return compareImages(a, "a.exr", b, "b.exr", pipeline(), o);
}

double metric(const ImageComparison& c, const std::string& name) {
    const auto v = c.metric(name);
    EXPECT_TRUE(v) << "no metric " << name;
    return v.value_or(kNaN);
}

std::vector<std::string> names(const ImageComparison& c) {
    std::vector<std::string> n;
    for (const Metric& m : c.metrics) n.push_back(m.name);
    return n;
}

// The CompareError message of a comparison ("" when it compares).
template <class Comparison>
std::string errorOf(Comparison comparison) {
    try {
        comparison();
    } catch (const CompareError& e) {
        return e.what();
    }
    return "";
}

std::string compareError(const ExrImage& a, const ExrImage& b, const CompareOptions& o = {}) {
    return errorOf([&] { compare(a, b, o); });
}

// ---------------------------------------------------------------------------------------
// rmse, relmse

TEST(ImageCompare, RmseAndRelmseByHand) {
    // Two pixels. rgb differences: R (0.5, 0), G (0, -0.5), B (0, 1) over references
    // R (1, 0), G (0.5, 0.5), B (0, 2).
    const ExrImage a = image(2, 1, {{"R", {1, 0}}, {"G", {0.5f, 0.5f}}, {"B", {0, 2}},
                                    {"Z", {2, 4}}, {"foo.u", {0, 0}}, {"foo.v", {1, -1}}});
    const ExrImage b = image(2, 1, {{"R", {0.5f, 0}}, {"G", {0.5f, 1}}, {"B", {0, 1}},
                                    {"Z", {2, 3}}, {"foo.u", {0.125f, 0}}, {"foo.v", {1, -1}}});
    const ImageComparison c = compare(a, b);
    EXPECT_EQ(c.width, 2);
    EXPECT_EQ(c.height, 1);
    // rgb: squared errors 0.25, 0.25, 1 (and three zeros) over n = 6.
    EXPECT_NEAR(metric(c, "rgb.rmse"), std::sqrt(1.5 / 6), 1e-12);
    EXPECT_NEAR(metric(c, "rgb.relmse"), (0.25 / 1.01 + 0.25 / 0.26 + 1.0 / 4.01) / 6, 1e-12);
    // depth: one error of 1 against a reference of 4, n = 2.
    EXPECT_NEAR(metric(c, "depth.rmse"), std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(metric(c, "depth.relmse"), 1.0 / 16.01 / 2, 1e-12);
    // foo (foo.u, foo.v): one error of 0.125 against a reference of 0, n = 4.
    EXPECT_NEAR(metric(c, "foo.rmse"), std::sqrt(0.015625 / 4), 1e-12);
    EXPECT_NEAR(metric(c, "foo.relmse"), 0.015625 / 0.01 / 4, 1e-12);
    const std::vector<std::string> want = {"rgb.rmse",  "rgb.relmse",  "depth.rmse", "depth.relmse",
                                           "foo.rmse",  "foo.relmse",  "de2000.mean", "de2000.p95"};
    EXPECT_EQ(names(c), want);
}

Channels everyGroup(float scale) {
    Channels ch;
    int k = 0;
    for (const char* n : {"R", "G", "B", "A", "Z", "normal.X", "normal.Y", "normal.Z", "object.id",
                          "doppler.D", "time.T"}) {
        std::vector<float> v;
        for (int i = 0; i < 6; ++i) v.push_back(scale * float((i * 7 + k * 3) % 5) - (k == 5 ? 1.0f : 0.0f));
        ch.emplace_back(n, v);
        ++k;
    }
    for (double nm : {400.0, 550.0, 700.0})
        ch.emplace_back(spectralChannelName(nm), std::vector<float>{0, 1, 2, 3, 0.5f, 0.25f});
    return ch;
}

TEST(ImageCompare, IdenticalImagesGiveZeroEverywhere) {
    const ExrImage a = image(3, 2, everyGroup(0.3f));
    const ImageComparison c = compare(a, a);
    const std::vector<std::string> want = {
        "rgb.rmse",     "rgb.relmse",     "alpha.rmse",  "alpha.relmse",  "depth.rmse",
        "depth.relmse", "normal.rmse",    "normal.relmse", "object.rmse", "object.relmse",
        "doppler.rmse", "doppler.relmse", "time.rmse",   "time.relmse",   "spectral.rmse",
        "spectral.relmse", "de2000.mean", "de2000.p95",  "spectral.relerr"};
    EXPECT_EQ(names(c), want);
    for (const Metric& m : c.metrics) EXPECT_EQ(m.value, 0.0) << m.name;
    ASSERT_TRUE(c.white);
    EXPECT_EQ(c.colorspace, "Linear Rec.709 (sRGB)");
}

TEST(ImageCompare, NonFiniteValuesGiveNonFiniteMetrics) {
    const ExrImage a = image(2, 1, {{"R", {1, 1}}, {"G", {1, 1}}, {"B", {1, 1}}});
    const ExrImage b = image(2, 1, {{"R", {1, float(kNaN)}}, {"G", {1, 1}}, {"B", {1, 1}}});
    const ImageComparison c = compare(a, b);
    EXPECT_TRUE(std::isnan(metric(c, "rgb.rmse")));
    EXPECT_TRUE(std::isnan(metric(c, "de2000.mean")));
    EXPECT_TRUE(std::isnan(metric(c, "de2000.p95")));
}

// ---------------------------------------------------------------------------------------
// Spectral

TEST(ImageCompare, SpectralRelativeErrorByHand) {
    const std::string s400 = spectralChannelName(400), s500 = spectralChannelName(500);
    const ExrImage a = image(2, 1, {{s400, {1, 2}}, {s500, {2, 0}}}, "");
    const ExrImage b = image(2, 1, {{s400, {1, 2.5f}}, {s500, {1, 0}}}, "");
    const ImageComparison c = compare(a, b);
    // ||A - B||² = 0.25 + 1, ||A||² = 1 + 4 + 4.
    EXPECT_NEAR(metric(c, "spectral.relerr"), std::sqrt(1.25) / 3, 1e-12);
    EXPECT_NEAR(metric(c, "spectral.rmse"), std::sqrt(1.25 / 4), 1e-12);
    EXPECT_NEAR(metric(c, "spectral.relmse"), (0.25 / 4.01 + 1.0 / 4.01) / 4, 1e-12);
    // No R, G, B: no colour difference and no white.
    EXPECT_FALSE(c.metric("de2000.mean"));
    EXPECT_FALSE(c.white);
    EXPECT_EQ(c.colorspace, "");

    const ExrImage zero = image(2, 1, {{s400, {0, 0}}, {s500, {0, 0}}}, "");
    EXPECT_EQ(metric(compare(zero, zero), "spectral.relerr"), 0.0);
    EXPECT_TRUE(std::isinf(metric(compare(zero, b), "spectral.relerr")));
}

// ---------------------------------------------------------------------------------------
// The white

ExrImage xyzWithY(const std::vector<float>& y) {
    return image(int(y.size()), 1, {{"R", y}, {"G", y}, {"B", y}}, "CIE-XYZ-D65");
}

TEST(ImageCompare, WhiteIsThe99thPercentileOfTheReferenceY) {
    std::vector<float> y(100);
    std::iota(y.begin(), y.end(), 1.0f);  // 1 .. 100: the nearest-rank 99th percentile is 99
    std::reverse(y.begin(), y.end());
    const ImageComparison c = compare(xyzWithY(y), xyzWithY(std::vector<float>(100, 0)));
    ASSERT_TRUE(c.white);
    EXPECT_EQ(*c.white, 99.0);
    EXPECT_EQ(c.whiteRule, WhiteRule::Percentile99);
}

TEST(ImageCompare, WhiteFallsBackToTheMaximumThenOne) {
    std::vector<float> y(100, 0.0f);
    y[17] = 5;  // the 99th percentile is 0
    ImageComparison c = compare(xyzWithY(y), xyzWithY(y));
    EXPECT_EQ(*c.white, 5.0);
    EXPECT_EQ(c.whiteRule, WhiteRule::Maximum);

    const ExrImage black = xyzWithY(std::vector<float>(100, 0.0f));
    c = compare(black, xyzWithY(y));
    EXPECT_EQ(*c.white, 1.0);
    EXPECT_EQ(c.whiteRule, WhiteRule::Black);

    CompareOptions given;
    given.white = 2.5;
    c = compare(black, xyzWithY(y), given);
    EXPECT_EQ(*c.white, 2.5);
    EXPECT_EQ(c.whiteRule, WhiteRule::Given);
}

// ---------------------------------------------------------------------------------------
// CIEDE2000 against Sharma, Wu & Dalal, "The CIEDE2000 color-difference formula:
// implementation notes, supplementary test data, and mathematical observations", Color Res.
// Appl. 30(1), 2005, Table 1, all but pairs 10 and 14: their hue difference is exactly 180°,
// where the formula is discontinuous (7.1792 on one side, 7.2195 on the other), so the rounding
// of float32 XYZ decides the side. Their neighbours 9, 11-13 and 15, 0.002° from it, are kept.

struct LabPair {
    int number;
    std::array<double, 3> lab1, lab2;
    double de00;
};

const std::vector<LabPair> kSharma = {
    {1, {50.0000, 2.6772, -79.7751}, {50.0000, 0.0000, -82.7485}, 2.0425},
    {2, {50.0000, 3.1571, -77.2803}, {50.0000, 0.0000, -82.7485}, 2.8615},
    {3, {50.0000, 2.8361, -74.0200}, {50.0000, 0.0000, -82.7485}, 3.4412},
    {4, {50.0000, -1.3802, -84.2814}, {50.0000, 0.0000, -82.7485}, 1.0000},
    {5, {50.0000, -1.1848, -84.8006}, {50.0000, 0.0000, -82.7485}, 1.0000},
    {6, {50.0000, -0.9009, -85.5211}, {50.0000, 0.0000, -82.7485}, 1.0000},
    {7, {50.0000, 0.0000, 0.0000}, {50.0000, -1.0000, 2.0000}, 2.3669},
    {8, {50.0000, -1.0000, 2.0000}, {50.0000, 0.0000, 0.0000}, 2.3669},
    {9, {50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0009}, 7.1792},
    {11, {50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0011}, 7.2195},
    {12, {50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0012}, 7.2195},
    {13, {50.0000, -0.0010, 2.4900}, {50.0000, 0.0009, -2.4900}, 4.8045},
    {15, {50.0000, -0.0010, 2.4900}, {50.0000, 0.0011, -2.4900}, 4.7461},
    {16, {50.0000, 2.5000, 0.0000}, {50.0000, 0.0000, -2.5000}, 4.3065},
    {17, {50.0000, 2.5000, 0.0000}, {73.0000, 25.0000, -18.0000}, 27.1492},
    {18, {50.0000, 2.5000, 0.0000}, {61.0000, -5.0000, 29.0000}, 22.8977},
    {19, {50.0000, 2.5000, 0.0000}, {56.0000, -27.0000, -3.0000}, 31.9030},
    {20, {50.0000, 2.5000, 0.0000}, {58.0000, 24.0000, 15.0000}, 19.4535},
    {21, {50.0000, 2.5000, 0.0000}, {50.0000, 3.1736, 0.5854}, 1.0000},
    {22, {50.0000, 2.5000, 0.0000}, {50.0000, 3.2972, 0.0000}, 1.0000},
    {23, {50.0000, 2.5000, 0.0000}, {50.0000, 1.8634, 0.5757}, 1.0000},
    {24, {50.0000, 2.5000, 0.0000}, {50.0000, 3.2592, 0.3350}, 1.0000},
    {25, {60.2574, -34.0099, 36.2677}, {60.4626, -34.1751, 39.4387}, 1.2644},
    {26, {63.0109, -31.0961, -5.8663}, {62.8187, -29.7946, -4.0864}, 1.2630},
    {27, {61.2901, 3.7196, -5.3901}, {61.4292, 2.2480, -4.9620}, 1.8731},
    {28, {35.0831, -44.1164, 3.7933}, {35.0232, -40.0716, 1.5901}, 1.8645},
    {29, {22.7233, 20.0904, -46.6940}, {23.0331, 14.9730, -42.5619}, 2.0373},
    {30, {36.4612, 47.8580, 18.3852}, {36.2715, 50.5065, 21.2231}, 1.4146},
    {31, {90.8027, -2.0831, 1.4410}, {91.1528, -1.6435, 0.0447}, 1.4441},
    {32, {90.9257, -0.5406, -0.9208}, {88.6381, -0.8985, -0.7239}, 1.5381},
    {33, {6.7747, -0.2908, -2.4247}, {5.8714, -0.0985, -2.2286}, 0.6377},
    {34, {2.0776, 0.0795, -1.1350}, {0.9033, -0.0636, -0.5514}, 0.9082},
};

// CIELAB -> XYZ (CIE 15:2004, 8.2.1 inverted) for the D65 white xy (0.3127, 0.3290), Y_n = 1.
std::array<double, 3> labToXyz(const std::array<double, 3>& lab) {
    const double delta = 6.0 / 29.0;
    auto finv = [&](double t) { return t > delta ? t * t * t : 3 * delta * delta * (t - 4.0 / 29.0); };
    const double fy = (lab[0] + 16) / 116, fx = fy + lab[1] / 500, fz = fy - lab[2] / 200;
    const double xn = 0.3127 / 0.3290, zn = (1 - 0.3127 - 0.3290) / 0.3290;
    return {xn * finv(fx), finv(fy), zn * finv(fz)};
}

// One EXR per colour list, written and read back (so the pixels are what a file holds).
ExrImage viaFile(const std::string& name, const std::vector<std::array<double, 3>>& colours,
                 const std::string& colorspace) {
    Channels ch = {{"R", {}}, {"G", {}}, {"B", {}}};
    for (const auto& c : colours)
        for (int k = 0; k < 3; ++k) ch[k].second.push_back(float(c[k]));
    fs::create_directories(kOut);
    const std::string path = kOut + "/" + name + ".exr";
    writeExr(path, image(int(colours.size()), 1, ch, colorspace));
    return readExr(path);
}

CompareOptions whiteOne() {
    CompareOptions o;
    o.white = 1.0;
    return o;
}

TEST(ImageCompare, Ciede2000MatchesSharmaWuDalal) {
    for (const LabPair& p : kSharma) {
        const std::string n = "sharma" + std::to_string(p.number);
        const ImageComparison c = compare(viaFile(n + "a", {labToXyz(p.lab1)}, "CIE-XYZ-D65"),
                                          viaFile(n + "b", {labToXyz(p.lab2)}, "CIE-XYZ-D65"),
                                          whiteOne());
        // The published values have four decimals (±5e-5); float32 XYZ adds a few 1e-6.
        EXPECT_NEAR(metric(c, "de2000.mean"), p.de00, 1e-4) << "pair " << p.number;
        EXPECT_EQ(metric(c, "de2000.p95"), metric(c, "de2000.mean")) << "pair " << p.number;
    }
}

TEST(ImageCompare, Ciede2000MeanAndP95OverAnImage) {
    std::vector<std::array<double, 3>> a, b;
    std::vector<double> published;
    for (const LabPair& p : kSharma) {
        a.push_back(labToXyz(p.lab1));
        b.push_back(labToXyz(p.lab2));
        published.push_back(p.de00);
    }
    const ImageComparison c = compare(viaFile("sharma_all_a", a, "CIE-XYZ-D65"),
                                      viaFile("sharma_all_b", b, "CIE-XYZ-D65"), whiteOne());
    const double mean =
        std::accumulate(published.begin(), published.end(), 0.0) / double(published.size());
    // Nearest rank: 32 values, ceil(0.95 * 32) = 31st smallest.
    std::sort(published.begin(), published.end());
    ASSERT_EQ(published.size(), 32u);
    EXPECT_NEAR(metric(c, "de2000.mean"), mean, 1e-4);
    EXPECT_NEAR(metric(c, "de2000.p95"), published[30], 1e-4);

    // Absolute images: the same colours 1000 times brighter, seen with a white of 1000.
    for (auto* colours : {&a, &b})
        for (auto& xyz : *colours)
            for (double& v : xyz) v *= 1000;
    CompareOptions white1000;
    white1000.white = 1000;
    const ImageComparison bright = compare(viaFile("sharma_bright_a", a, "CIE-XYZ-D65"),
                                           viaFile("sharma_bright_b", b, "CIE-XYZ-D65"), white1000);
    EXPECT_NEAR(metric(bright, "de2000.mean"), mean, 1e-4);
}

// The same colours as linear Rec.709 RGB: compare must take them back to XYZ (OpenColorIO).
// IEC 61966-2-1 / BT.709 XYZ -> linear RGB from the BT.709 primaries and D65 (as in
// test_color_pipeline.cpp, to more digits than the standard's 4-decimal table).
const double kXyzTo709[3][3] = {{3.2409699419045226, -1.5373831775700939, -0.4986107602930034},
                                {-0.9692436362808796, 1.8759675015077202, 0.0415550574071756},
                                {0.0556300796969936, -0.2039769588889765, 1.0569715142428786}};

std::array<double, 3> labTo709(const std::array<double, 3>& lab) {
    const auto xyz = labToXyz(lab);
    std::array<double, 3> rgb{};
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) rgb[r] += kXyzTo709[r][k] * xyz[k];
    return rgb;
}

TEST(ImageCompare, Ciede2000ThroughLinearRec709) {
    for (const LabPair& p : kSharma) {
        if (p.number < 25 || p.number > 32) continue;  // the pairs of ordinary colours
        const std::string n = "rec709_" + std::to_string(p.number);
        const ImageComparison c = compare(viaFile(n + "a", {labTo709(p.lab1)}, "Linear Rec.709 (sRGB)"),
                                          viaFile(n + "b", {labTo709(p.lab2)}, "Linear Rec.709 (sRGB)"),
                                          whiteOne());
        EXPECT_NEAR(metric(c, "de2000.mean"), p.de00, 1e-4) << "pair " << p.number;
    }
}

// ---------------------------------------------------------------------------------------
// Images that cannot be compared: one CompareError line naming B and the field.

ExrImage rgb(int w, int h, const std::string& colorspace = "Linear Rec.709 (sRGB)") {
    const std::vector<float> v(size_t(w) * size_t(h), 0.5f);
    return image(w, h, {{"R", v}, {"G", v}, {"B", v}}, colorspace);
}

void expectError(const std::string& message, const std::vector<std::string>& parts) {
    ASSERT_FALSE(message.empty()) << "compared without an error";
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    for (const std::string& part : parts)
        EXPECT_NE(message.find(part), std::string::npos) << "no \"" << part << "\" in: " << message;
}

TEST(ImageCompareErrors, DifferentSizes) {
    expectError(compareError(rgb(2, 1), rgb(1, 2)), {"b.exr: size is 1x2, a.exr is 2x1"});
}

TEST(ImageCompareErrors, DifferentChannelSets) {
    ExrImage withZ = rgb(2, 1);
    withZ.channels.push_back({"Z", {1, 2}});
    expectError(compareError(rgb(2, 1), withZ), {"b.exr: channel 'Z' is not in a.exr"});
    expectError(compareError(withZ, rgb(2, 1)), {"b.exr: no channel 'Z', a.exr has one"});
}

TEST(ImageCompareErrors, DifferentColourSpaces) {
    expectError(compareError(rgb(2, 1), rgb(2, 1, "ACEScg")),
                {"b.exr: oiio:ColorSpace is 'ACEScg', a.exr has 'Linear Rec.709 (sRGB)'"});
    expectError(compareError(rgb(2, 1), rgb(2, 1, "")),
                {"b.exr: oiio:ColorSpace is absent, a.exr has 'Linear Rec.709 (sRGB)'"});
    expectError(compareError(rgb(2, 1, "Nope"), rgb(2, 1, "Nope")),
                {"a.exr: oiio:ColorSpace 'Nope' is not a colour space of", "known:", "ACEScg"});
}

TEST(ImageCompareErrors, DifferentModelsUnlessCrossModel) {
    ExrImage a = rgb(2, 1), b = rgb(2, 1);
    a.strings["terrell:doppler"] = "exact";
    b.strings["terrell:doppler"] = "paper";
    expectError(compareError(a, b), {"b.exr: terrell:doppler is 'paper', a.exr has 'exact' "
                                     "(use --cross-model to compare different models)"});
    CompareOptions cross;
    cross.crossModel = true;
    EXPECT_EQ(compareError(a, b, cross), "");
    EXPECT_EQ(metric(compare(a, b, cross), "rgb.rmse"), 0.0);

    // Present in one file only is a difference too.
    ExrImage named = rgb(2, 1);
    named.strings["terrell:model"] = "lorentz";
    expectError(compareError(named, rgb(2, 1)),
                {"b.exr: terrell:model is absent, a.exr has 'lorentz'", "--cross-model"});
    ExrImage geometry = rgb(2, 1);
    geometry.strings["terrell:geometry"] = "snapshot";
    expectError(compareError(rgb(2, 1), geometry),
                {"b.exr: terrell:geometry is 'snapshot', a.exr has none"});
}

TEST(ImageCompareErrors, SpectralChannelsAtDifferentWavelengths) {
    const std::vector<float> v = {1, 2};
    ExrImage a = rgb(2, 1), b = rgb(2, 1);
    a.channels.push_back({spectralChannelName(400), v});
    a.channels.push_back({spectralChannelName(500), v});
    b.channels.push_back({spectralChannelName(400), v});
    b.channels.push_back({spectralChannelName(510), v});
    b.channels.push_back({"Z", v});  // also a channel difference: the wavelengths are named first
    expectError(compareError(a, b), {"b.exr: channel 'S0.510,000000nm' is not in a.exr",
                                     "spectral channels at different wavelengths"});
}

// ---------------------------------------------------------------------------------------
// Student's t (util/student_t.h)

const double kPi = 3.14159265358979323846;
const double kInf = std::numeric_limits<double>::infinity();

struct TailCase {
    double t, dof, p, tolerance;
    const char* source;
};

TEST(StatisticalStudentT, TwoSidedPMatchesPublishedValuesAndClosedForms) {
    const double r3 = std::sqrt(3.0);
    const std::vector<TailCase> cases = {
        {2.0, 10, 0.073388, 5e-6, "t = 2, nu = 10 (tables: 0.07339)"},
        {1.959964, kInf, 0.05, 1e-7, "the normal's 97.5 % quantile"},
        {1.959964, 1e9, 0.05, 1e-7, "past kNormalDof: the normal"},
        {1.959964, 1e6, 0.05, 5e-6, "nu = 1e6: within 1e-4 relative of the normal"},
        {2.2281389, 10, 0.05, 1e-7, "t_{0.975, 10}"},
        {2.0422725, 30, 0.05, 1e-7, "t_{0.975, 30}"},
        {5.8409093, 3, 0.01, 1e-8, "t_{0.995, 3}"},
        {12.706205, 1, 0.05, 1e-8, "t_{0.975, 1}"},
        // Cauchy (nu = 1): p = 1 - (2/pi) atan|t|.
        {1.0, 1, 0.5, 1e-13, "Cauchy at 1"},
        {r3, 1, 1.0 / 3, 1e-13, "Cauchy at sqrt 3"},
        {-r3, 1, 1.0 / 3, 1e-13, "Cauchy at -sqrt 3 (two-sided: symmetric)"},
        // nu = 2: p = 1 - |t| / sqrt(t² + 2).
        {std::sqrt(2.0), 2, 1 - std::sqrt(0.5), 1e-13, "nu = 2 at sqrt 2"},
        {2.0, 2, 1 - 2 / std::sqrt(6.0), 1e-13, "nu = 2 at 2"},
        // nu = 3: p = 1 - (2/pi) (atan(t/sqrt 3) + (t/sqrt 3) / (1 + t²/3)).
        {r3, 3, 0.5 - 1 / kPi, 1e-13, "nu = 3 at sqrt 3"},
        {3.0, 3, 1 - 2 / kPi * (std::atan(r3) + r3 / 4), 1e-13, "nu = 3 at 3"},
        {0.0, 7.5, 1.0, 0, "t = 0"},
        {kInf, 4, 0.0, 0, "t = inf"},
    };
    for (const TailCase& c : cases)
        EXPECT_NEAR(studentTwoSidedP(c.t, c.dof), c.p, c.tolerance) << c.source;
    EXPECT_TRUE(std::isnan(studentTwoSidedP(kNaN, 3)));
    for (double bad : {0.0, -1.0, kNaN})
        EXPECT_THROW(studentTwoSidedP(1, bad), std::invalid_argument) << bad;
}

TEST(StatisticalStudentT, TailsShrinkWithTAndWithTheDegreesOfFreedom) {
    // |T_nu| is a normal over an independent sqrt(chi²_nu / nu): the larger nu, the lighter the
    // tails, at every t; and the larger |t|, the smaller p.
    const std::vector<double> dofs = {0.5, 1, 1.5, 3, 6.4, 10, 30, 384, 1e4, 1e7, kInf};
    for (double t : {0.1, 0.5, 1.0, 2.0, 3.0, 6.0, 20.0}) {
        for (size_t i = 1; i < dofs.size(); ++i)
            EXPECT_LE(studentTwoSidedP(t, dofs[i]), studentTwoSidedP(t, dofs[i - 1]))
                << "t = " << t << ", nu " << dofs[i - 1] << " -> " << dofs[i];
    }
    for (double dof : dofs)
        for (double t = 0.25; t < 30; t *= 1.5)
            EXPECT_LT(studentTwoSidedP(t * 1.5, dof), studentTwoSidedP(t, dof)) << dof << " " << t;
}

TEST(StatisticalStudentT, IncompleteBetaIdentities) {
    for (double a : {0.5, 1.0, 2.5, 40.0})
        for (double b : {0.5, 1.0, 3.0, 200.0})
            for (double x : {0.001, 0.2, 0.5, 0.77, 0.999}) {
                const double i = regularizedIncompleteBeta(a, b, x);
                // Symmetry, the one identity the function itself uses to pick its side.
                EXPECT_NEAR(i + regularizedIncompleteBeta(b, a, 1 - x), 1.0, 1e-13)
                    << a << " " << b << " " << x;
                // b = 1: x^a; a = 1: 1 - (1 - x)^b.
                if (b == 1) {
                    EXPECT_NEAR(i, std::pow(x, a), 1e-13);
                }
                if (a == 1) {
                    EXPECT_NEAR(i, 1 - std::pow(1 - x, b), 1e-13);
                }
                if (a == b && x == 0.5) {
                    EXPECT_NEAR(i, 0.5, 1e-13);
                }
                EXPECT_GE(i, 0);
                EXPECT_LE(i, 1);
            }
    EXPECT_EQ(regularizedIncompleteBeta(2, 3, 0), 0);
    EXPECT_EQ(regularizedIncompleteBeta(2, 3, 1), 1);
    for (auto [a, b, x] : std::vector<std::array<double, 3>>{{0, 1, 0.5}, {1, -1, 0.5}, {1, 1, 1.5},
                                                             {1, 1, -0.1}, {1, 1, kNaN}})
        EXPECT_THROW(regularizedIncompleteBeta(a, b, x), std::invalid_argument) << a << b << x;
}

// ---------------------------------------------------------------------------------------
// The statistical comparison (io/statistical_compare.h) on synthetic renders: each pixel's true
// XYZ μ, R = 4 replicate means drawn around it with a known σ, the pixel's mean their mean and
// its standard error the estimate from the four (ν = 3), as the renderer's contract has it.

// A standard normal from mt19937 by Box–Muller: std::normal_distribution is the library's own,
// so its numbers (and these tests' verdicts) could change with the compiler.
double gaussian(std::mt19937& rng) {
    const double u1 = (double(rng()) + 0.5) / 4294967296.0;
    const double u2 = (double(rng()) + 0.5) / 4294967296.0;
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
}

constexpr int kReplicates = 4;

struct Render {
    int width = 64, height = 48;
    double relativeError = 0.002;  // standard error of a pixel's mean over its true value
    double scale = 1;              // of every true value
    int spp = 64;
};

// True XYZ of pixel (x, y): smooth and positive, each channel its own gradient.
std::array<double, 3> truth(const Render& r, int x, int y) {
    const double u = (x + 0.5) / r.width, v = (y + 0.5) / r.height;
    return {r.scale * (0.2 + 0.6 * u), r.scale * (0.3 + 0.5 * v), r.scale * (0.1 + 0.4 * u * v)};
}

// The file of one render: R, G, B the XYZ (colour space CIE-XYZ-D65), stderr.X/Y/Z.
ExrImage noisyRender(const Render& r, uint32_t seed) {
    std::mt19937 rng(seed);
    const size_t n = size_t(r.width) * size_t(r.height);
    Channels ch = {{"R", std::vector<float>(n)},        {"G", std::vector<float>(n)},
                   {"B", std::vector<float>(n)},        {"stderr.X", std::vector<float>(n)},
                   {"stderr.Y", std::vector<float>(n)}, {"stderr.Z", std::vector<float>(n)}};
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x) {
            const auto mu = truth(r, x, y);
            for (int c = 0; c < 3; ++c) {
                // Replicates of sd 2σ_mean: their mean has the standard error σ_mean.
                const double sdReplicate = 2 * r.relativeError * mu[size_t(c)];
                double rep[kReplicates], mean = 0, squares = 0;
                for (double& v : rep) mean += (v = mu[size_t(c)] + sdReplicate * gaussian(rng));
                mean /= kReplicates;
                for (double v : rep) squares += (v - mean) * (v - mean);
                const size_t i = size_t(y) * size_t(r.width) + size_t(x);
                ch[size_t(c)].second[i] = float(mean);
                const double variance = squares / (kReplicates - 1);  // of one replicate
                ch[size_t(3 + c)].second[i] = float(std::sqrt(variance / kReplicates));
            }
        }
    ExrImage img = image(r.width, r.height, ch, "CIE-XYZ-D65");
    img.ints["terrell:spp"] = r.spp;
    img.ints["terrell:replicates"] = kReplicates;
    return img;
}

StatisticalComparison statistical(const ExrImage& a, const ExrImage& b,
                                  const StatisticalOptions& o = {}) {
    return compareStatistically(a, "a.exr", b, "b.exr", pipeline(), o);
}

// Binomial: alpha plus three of its standard deviations over n trials.
double upperBound(double alpha, int n) { return alpha + 3 * std::sqrt(alpha * (1 - alpha) / n); }

TEST(StatisticalCompare, FalseAlarmsAtMostAlphaOverSeeds) {
    const int seeds = 200;
    const Render r;
    int alarms = 0;
    size_t tests = 0, below05 = 0, below01 = 0;
    double share = 0, normal = 0, student = 0;
    for (int s = 0; s < seeds; ++s) {
        const StatisticalComparison c =
            statistical(noisyRender(r, 1000 + 2 * s), noisyRender(r, 1001 + 2 * s));
        ASSERT_EQ(c.tests.size(), 48u * 3u);  // 8 x 6 regions of 8 x 8
        EXPECT_EQ(c.dofA, 3);
        EXPECT_EQ(c.dofB, 3);
        EXPECT_EQ(c.skippedPixels, 0u);
        alarms += c.differ;
        for (const RegionTest& t : c.tests) {
            below05 += t.p < 0.05;
            below01 += t.p < 0.01;
        }
        tests += c.tests.size();
        share += c.shareBeyond / seeds;
        normal = c.normalShare;
        student += c.studentShare / seeds;
    }
    const double rate = double(alarms) / seeds;
    std::printf("statistical compare, agreeing pairs: %d false alarms in %d seeds (%.3f, alpha "
                "0.01, bound %.4f); region tests with p < 0.05: %.4f, p < 0.01: %.4f of %zu; "
                "pixels beyond 3 sigma %.4f (normal %.4f, Student %.4f)\n",
                alarms, seeds, rate, upperBound(0.01, seeds), double(below05) / double(tests),
                double(below01) / double(tests), tests, share, normal, student);
    RecordProperty("false_alarms", alarms);
    RecordProperty("seeds", seeds);
    EXPECT_LE(rate, upperBound(0.01, seeds));
    // Each region test is calibrated: its p is uniform when the images agree (the regions and
    // channels here are independent, so the counts are binomial).
    const int n = int(tests);
    EXPECT_NEAR(double(below05) / n, 0.05, 4 * std::sqrt(0.05 * 0.95 / n));
    EXPECT_NEAR(double(below01) / n, 0.01, 4 * std::sqrt(0.01 * 0.99 / n));
    // ν = 3 per pixel makes the per-pixel ratio heavy-tailed: well above the normal's share,
    // and what Student's t gives. Here the channels are independent (so the worst-of-three
    // formula holds as it is) and A's and B's noise equal, so the ratio is exactly t with
    // 3 + 3 degrees of freedom: P(|t_6| > 3) = 0.02400, 1 - (1 - 0.02400)³ = 0.07028.
    EXPECT_NEAR(normal, 1 - std::pow(std::erf(3 / std::sqrt(2.0)), 3), 1e-12);
    EXPECT_GT(share, 3 * normal);
    EXPECT_NEAR(share, 0.07028, 0.002);  // 614,400 pixels: the binomial σ is 0.0003
    EXPECT_NEAR(student, 0.07028, 0.005);
}

TEST(StatisticalCompare, OnePercentBrighterFailsAtEverySeed) {
    // σ = 0.2 % of the value per pixel: 1 % is 3.5 standard errors of a pixel's difference and
    // 28 of an 8 x 8 region's.
    Render brighter;
    brighter.scale = 1.01;
    for (int s = 0; s < 200; ++s) {
        const StatisticalComparison c =
            statistical(noisyRender(Render(), 1000 + 2 * s), noisyRender(brighter, 1001 + 2 * s));
        ASSERT_TRUE(c.differ) << "seed " << s << ": family p " << c.pFamily;
        EXPECT_LT(c.pFamily, 1e-12) << "seed " << s;
        EXPECT_GT(c.shareBeyond, 0.5) << "seed " << s;
    }
}

TEST(StatisticalCompare, AnImageAgreesWithItself) {
    const ExrImage a = noisyRender(Render(), 7);
    const StatisticalComparison c = statistical(a, a);
    EXPECT_FALSE(c.differ);
    EXPECT_EQ(c.pMin, 1.0);
    EXPECT_EQ(c.pFamily, 1.0);
    EXPECT_EQ(c.pixelsBeyond, 0u);
    for (const RegionTest& t : c.tests) EXPECT_EQ(t.t, 0.0);
}

// One region of two pixels, every number of Welch's test from its definition.
TEST(StatisticalCompare, WelchTestByHand) {
    ExrImage a = image(2, 1, {{"R", {1.0f, 1.2f}}, {"G", {1, 1}}, {"B", {1, 1}},
                              {"stderr.X", {0.1f, 0.2f}}, {"stderr.Y", {0.1f, 0.1f}},
                              {"stderr.Z", {0.1f, 0.1f}}}, "CIE-XYZ-D65");
    ExrImage b = image(2, 1, {{"R", {0.9f, 1.0f}}, {"G", {1, 1}}, {"B", {1, 1}},
                              {"stderr.X", {0.1f, 0.1f}}, {"stderr.Y", {0.1f, 0.1f}},
                              {"stderr.Z", {0.1f, 0.1f}}}, "CIE-XYZ-D65");
    a.ints = {{"terrell:spp", 64}, {"terrell:replicates", 4}};  // ν = 3
    b.ints = {{"terrell:spp", 2}, {"terrell:replicates", 4}};   // ν = min(2, 4) − 1 = 1
    const StatisticalComparison c = statistical(a, b);
    EXPECT_EQ(c.dofA, 3);
    EXPECT_EQ(c.dofB, 1);
    EXPECT_EQ(c.regions, 1u);
    ASSERT_EQ(c.tests.size(), 3u);  // Y and Z equal, but with variance: tested, p = 1
    const RegionTest& x = c.tests[0];
    EXPECT_EQ(x.channel, 0);
    EXPECT_EQ(x.pixels, 2);
    const double meanA = 1.1, meanB = 0.95;
    const double varA = (0.01 + 0.04) / 4, varB = (0.01 + 0.01) / 4;  // Σ se² / m²
    const double t = (meanA - meanB) / std::sqrt(varA + varB);
    const double squaresOverDof = (0.01 * 0.01 + 0.04 * 0.04) / 16 / 3 +  // (se² / m²)² / ν
                                  (0.01 * 0.01 + 0.01 * 0.01) / 16 / 1;
    const double dof = (varA + varB) * (varA + varB) / squaresOverDof;
    EXPECT_NEAR(x.meanA, meanA, 1e-6);
    EXPECT_NEAR(x.meanB, meanB, 1e-6);
    EXPECT_NEAR(x.varianceA, varA, 1e-8);
    EXPECT_NEAR(x.varianceB, varB, 1e-8);
    EXPECT_NEAR(x.t, t, 1e-5);
    EXPECT_NEAR(x.dof, dof, 1e-4);
    EXPECT_NEAR(dof, 6.3913, 1e-4);
    EXPECT_NEAR(x.p, studentTwoSidedP(t, dof), 1e-6);
    EXPECT_EQ(c.tests[1].p, 1.0);
    EXPECT_EQ(c.pMin, x.p);
    EXPECT_NEAR(c.pFamily, 1 - std::pow(1 - x.p, 3), 1e-12);
    EXPECT_EQ(c.differ, c.pFamily < 0.01);
    EXPECT_EQ(c.smallest(), &c.tests[0]);
    // Per pixel, X: |0.1| / sqrt(0.02) = 0.71 and |0.2| / sqrt(0.05) = 0.89, within 3.
    EXPECT_EQ(c.pixelsBeyond, 0u);
    EXPECT_NEAR(c.normalShare, 1 - std::pow(1 - studentTwoSidedP(3, kInf), 3), 1e-15);
}

// ν from terrell:spp (n) and terrell:replicates (R): min(n, R) − 1, or n − 1 without R.
TEST(StatisticalCompare, DegreesOfFreedomFromSppAndReplicates) {
    struct Case {
        int spp;
        std::optional<int> replicates;
        double dof;
    };
    for (const Case& k : std::vector<Case>{{64, 4, 3}, {4, 4, 3}, {3, 4, 2}, {2, 4, 1},
                                           {1000, 16, 15}, {5, std::nullopt, 4},
                                           {2, std::nullopt, 1}}) {
        Render small;
        small.width = 8;
        small.height = 8;
        ExrImage a = noisyRender(small, 1);
        a.ints["terrell:spp"] = k.spp;
        if (k.replicates) a.ints["terrell:replicates"] = *k.replicates;
        else a.ints.erase("terrell:replicates");
        EXPECT_EQ(statistical(a, a).dofA, k.dof) << k.spp << " " << k.replicates.value_or(-1);
    }
}

TEST(StatisticalCompare, RegionsTileTheImageWithSmallerEdges) {
    const ExrImage a = noisyRender(Render(), 3), b = noisyRender(Render(), 4);
    for (int side : {1, 5, 8, 10, 48, 64, 1000}) {
        StatisticalOptions o;
        o.region = side;
        const StatisticalComparison c = statistical(a, b, o);
        const size_t columns = size_t((64 + side - 1) / side);
        const size_t rows = size_t((48 + side - 1) / side);
        EXPECT_EQ(c.regions, columns * rows) << side;
        ASSERT_EQ(c.tests.size(), 3 * c.regions) << side;
        size_t area = 0;
        for (size_t k = 0; k < c.tests.size(); ++k) {
            const RegionTest& t = c.tests[k];
            EXPECT_EQ(t.channel, int(k % 3));
            EXPECT_EQ(t.width, std::min(side, 64 - t.x0)) << side;
            EXPECT_EQ(t.height, std::min(side, 48 - t.y0)) << side;
            EXPECT_EQ(t.pixels, t.width * t.height);
            if (t.channel == 0) area += size_t(t.pixels);
        }
        EXPECT_EQ(area, 64u * 48u) << side;
    }
}

TEST(StatisticalCompare, PixelsWithoutAnEstimateAreSkippedAndNonFiniteMeansDiffer) {
    Render small;
    small.width = 16;
    small.height = 8;
    ExrImage a = noisyRender(small, 11), b = noisyRender(small, 12);
    a.channels[3].pixels[0] = float(kNaN);   // stderr.X
    a.channels[4].pixels[1] = -1;            // stderr.Y
    b.channels[5].pixels[18] = float(kInf);  // stderr.Z
    b.channels[5].pixels[1] = float(kNaN);   // the same pixel as A's -1: counted once
    StatisticalComparison c = statistical(a, b);
    EXPECT_EQ(c.skippedPixels, 3u);
    EXPECT_EQ(c.estimatedPixels(), 16u * 8u - 3u);
    ASSERT_EQ(c.tests.size(), 6u);
    EXPECT_EQ(c.tests[0].pixels, 64 - 3);  // all three in the first region
    EXPECT_EQ(c.tests[3].pixels, 64);
    EXPECT_FALSE(c.differ);

    b.channels[1].pixels[108] = float(kNaN);  // G, in the second region: B's XYZ there is NaN
    c = statistical(a, b);
    EXPECT_EQ(c.nonFinitePixels, 1u);
    EXPECT_EQ(c.skippedPixels, 3u);
    EXPECT_TRUE(c.differ);
    EXPECT_EQ(c.tests[3].pixels, 63);
}

TEST(StatisticalCompare, NoVarianceSkipsEqualMeansAndFailsDifferentOnes) {
    auto flat = [](float x) {
        const std::vector<float> zero(4, 0.0f);
        ExrImage img = image(2, 2, {{"R", std::vector<float>(4, x)}, {"G", {1, 1, 1, 1}},
                                    {"B", {0, 0, 0, 0}}, {"stderr.X", zero}, {"stderr.Y", zero},
                                    {"stderr.Z", zero}}, "CIE-XYZ-D65");
        img.ints["terrell:spp"] = 16;
        return img;
    };
    StatisticalComparison c = statistical(flat(0.5f), flat(0.5f));
    EXPECT_EQ(c.skippedTests, 3u);
    EXPECT_TRUE(c.tests.empty());
    EXPECT_EQ(c.smallest(), nullptr);
    EXPECT_EQ(c.pFamily, 1.0);
    EXPECT_FALSE(c.differ);

    c = statistical(flat(0.5f), flat(0.25f));
    EXPECT_EQ(c.skippedTests, 2u);
    ASSERT_EQ(c.tests.size(), 1u);
    EXPECT_EQ(c.tests[0].channel, 0);
    EXPECT_EQ(c.tests[0].p, 0.0);
    EXPECT_EQ(c.tests[0].dof, kInf);
    EXPECT_EQ(c.pFamily, 0.0);
    EXPECT_TRUE(c.differ);
    EXPECT_EQ(c.pixelsBeyond, 4u);
    EXPECT_EQ(c.shareBeyond, 1.0);
}

// The means are the XYZ OpenColorIO gives for the file's RGB: the same renders written in
// linear Rec.709 compare as they do in XYZ.
TEST(StatisticalCompare, MeansAreTheXyzOfTheFilesRgb) {
    Render brighter;
    brighter.scale = 1.003;
    const ExrImage xyzA = noisyRender(Render(), 21), xyzB = noisyRender(brighter, 22);
    auto as709 = [](ExrImage img) {
        const size_t n = img.channels[0].pixels.size();
        std::vector<float> rgb(3 * n);
        for (size_t i = 0; i < n; ++i)
            for (size_t c = 0; c < 3; ++c) rgb[3 * i + c] = img.channels[c].pixels[i];
        pipeline().xyzTo("Linear Rec.709 (sRGB)", rgb.data(), n);
        for (size_t i = 0; i < n; ++i)
            for (size_t c = 0; c < 3; ++c) img.channels[c].pixels[i] = rgb[3 * i + c];
        img.strings["oiio:ColorSpace"] = "Linear Rec.709 (sRGB)";
        return img;
    };
    const StatisticalComparison inXyz = statistical(xyzA, xyzB);
    const StatisticalComparison in709 = statistical(as709(xyzA), as709(xyzB));
    EXPECT_EQ(in709.colorspace, "Linear Rec.709 (sRGB)");
    ASSERT_EQ(in709.tests.size(), inXyz.tests.size());
    for (size_t k = 0; k < inXyz.tests.size(); ++k) {
        EXPECT_NEAR(in709.tests[k].meanA, inXyz.tests[k].meanA, 1e-5) << k;
        EXPECT_NEAR(in709.tests[k].t, inXyz.tests[k].t, 0.05) << k;
    }
    EXPECT_EQ(in709.differ, inXyz.differ);
}

// ---------------------------------------------------------------------------------------
// Pairs that cannot be compared statistically: one CompareError line naming the file.

std::string statisticalError(const ExrImage& a, const ExrImage& b,
                             const StatisticalOptions& o = {}) {
    return errorOf([&] { statistical(a, b, o); });
}

ExrImage withoutChannel(ExrImage img, const std::string& name) {
    img.channels.erase(std::find_if(img.channels.begin(), img.channels.end(),
                                    [&](const ExrChannel& c) { return c.name == name; }));
    return img;
}

TEST(StatisticalCompareErrors, EachRefusalIsOneLineNamingTheFile) {
    Render small;
    small.width = 8;
    small.height = 8;
    const ExrImage a = noisyRender(small, 1), b = noisyRender(small, 2);
    ExrImage noSpp = b, badReplicates = b, oneSample = b, oneReplicate = b, paper = b;
    noSpp.ints.erase("terrell:spp");
    badReplicates.ints["terrell:replicates"] = 0;
    oneSample.ints["terrell:spp"] = 1;
    oneReplicate.ints["terrell:replicates"] = 1;
    paper.strings["terrell:doppler"] = "paper";
    small.width = 4;
    const ExrImage narrow = noisyRender(small, 3);
    const ExrImage grey = rgb(8, 8, "CIE-XYZ-D65");  // no error bars at all
    struct Case {
        const char* what;
        ExrImage a, b;
        std::vector<std::string> parts;
    };
    const std::vector<Case> cases = {
        {"no stderr in either", grey, grey, {"a.exr: no channel 'stderr.X'", "standard errors"}},
        {"no stderr in B", a, grey, {"b.exr: no channel 'stderr.X'"}},
        {"no stderr.Z in A", withoutChannel(a, "stderr.Z"), b, {"a.exr: no channel 'stderr.Z'"}},
        {"no G in B", a, withoutChannel(b, "G"), {"b.exr: no channel 'G'"}},
        {"sizes", a, narrow, {"b.exr: size is 4x8, a.exr is 8x8"}},
        {"models", a, paper, {"b.exr: terrell:doppler is 'paper'", "--cross-model"}},
        {"no spp", a, noSpp, {"b.exr: no int terrell:spp"}},
        {"replicates 0", a, badReplicates, {"b.exr: terrell:replicates is 0"}},
        {"one sample", a, oneSample,
         {"b.exr: terrell:spp 1 and terrell:replicates 4", "no standard error"}},
        {"one replicate", oneReplicate, b, {"a.exr: terrell:spp 64 and terrell:replicates 1"}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        expectError(statisticalError(c.a, c.b), c.parts);
    }
    StatisticalOptions cross;
    cross.crossModel = true;
    EXPECT_EQ(statisticalError(a, paper, cross), "");

    // Every standard error unknown: nothing to test is an error, not agreement.
    ExrImage unknown = b;
    for (size_t c = 3; c < 6; ++c)  // stderr.X, stderr.Y, stderr.Z
        std::fill(unknown.channels[c].pixels.begin(), unknown.channels[c].pixels.end(),
                  float(kNaN));
    expectError(statisticalError(a, unknown), {"b.exr: no pixel has a finite standard error"});

    for (auto bad : std::vector<std::function<void(StatisticalOptions&)>>{
             [](StatisticalOptions& o) { o.region = 0; },
             [](StatisticalOptions& o) { o.alpha = 1; },
             [](StatisticalOptions& o) { o.alpha = 0; },
             [](StatisticalOptions& o) { o.sigma = 0; },
             [](StatisticalOptions& o) { o.sigma = kInf; }}) {
        StatisticalOptions o;
        bad(o);
        EXPECT_THROW(statistical(a, b, o), std::invalid_argument);
    }
}

// ---------------------------------------------------------------------------------------
// The CLI

// A strict JSON checker (RFC 8259 grammar): true when the text is exactly one JSON value.
class JsonChecker {
public:
    explicit JsonChecker(const std::string& text) : s_(text) {}
    bool valid() {
        space();
        if (!value()) return false;
        space();
        return i_ == s_.size();
    }

private:
    bool at(char c) const { return i_ < s_.size() && s_[i_] == c; }
    bool eat(char c) { return at(c) ? (++i_, true) : false; }
    void space() {
        while (at(' ') || at('\t') || at('\n') || at('\r')) ++i_;
    }
    bool digits() {
        const size_t start = i_;
        while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
        return i_ > start;
    }
    bool literal(const char* word) {
        const size_t n = std::strlen(word);
        if (s_.compare(i_, n, word) != 0) return false;
        i_ += n;
        return true;
    }
    bool number() {
        eat('-');
        if (!eat('0') && !digits()) return false;
        if (eat('.') && !digits()) return false;
        if (eat('e') || eat('E')) {
            if (!eat('+')) eat('-');
            if (!digits()) return false;
        }
        return true;
    }
    bool string() {
        if (!eat('"')) return false;
        while (i_ < s_.size()) {
            const unsigned char c = static_cast<unsigned char>(s_[i_++]);
            if (c == '"') return true;
            if (c < 0x20) return false;
            if (c != '\\') continue;
            if (i_ >= s_.size()) return false;
            const char e = s_[i_++];
            if (e == 'u') {
                for (int k = 0; k < 4; ++k)
                    if (i_ >= s_.size() || !std::isxdigit(static_cast<unsigned char>(s_[i_++])))
                        return false;
            } else if (!std::strchr("\"\\/bfnrt", e)) {
                return false;
            }
        }
        return false;
    }
    template <class Item>
    bool sequence(char open, char close, Item item) {
        if (!eat(open)) return false;
        space();
        if (eat(close)) return true;
        do {
            space();
            if (!item()) return false;
            space();
        } while (eat(','));
        return eat(close);
    }
    bool value() {
        if (at('{'))
            return sequence('{', '}', [&] {
                if (!string()) return false;
                space();
                if (!eat(':')) return false;
                space();
                return value();
            });
        if (at('[')) return sequence('[', ']', [&] { return value(); });
        if (at('"')) return string();
        if (at('-') || (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))))
            return number();
        return literal("true") || literal("false") || literal("null");
    }

    const std::string& s_;
    size_t i_ = 0;
};

TEST(CompareJsonChecker, TellsValidFromInvalid) {
    for (const char* ok : {"{}", "{\"a\": [1, -2.5e-3, true, null, \"x\\u00e9\"]}", " 0 "})
        EXPECT_TRUE(JsonChecker(ok).valid()) << ok;
    for (const char* bad : {"{", "{\"a\": nan}", "{\"a\": 1,}", "[01]", "{} {}", "{'a': 1}", ""})
        EXPECT_FALSE(JsonChecker(bad).valid()) << bad;
}

// The files every CLI test uses: 4 x 4 grey at 0.5 (ref), 0.51 (near: rgb.rmse ≈ 0.01), a
// different size, another Doppler rule, and one with a NaN.
struct CliFiles {
    std::string ref, near, small, paper, nan;
};

const CliFiles& cliFiles() {
    static const CliFiles files = [] {
        fs::create_directories(kOut);
        auto grey = [](int w, int h, float v) {
            const std::vector<float> p(size_t(w) * size_t(h), v);
            ExrImage img = image(w, h, {{"R", p}, {"G", p}, {"B", p}, {"Z", p}});
            img.strings["terrell:model"] = "lorentz";
            img.strings["terrell:geometry"] = "exact";
            img.strings["terrell:doppler"] = "exact";
            return img;
        };
        // Written under this process's id so parallel CTest processes never share a file.
        const std::string stem = kOut + "/cli" + std::to_string(getpid()) + "_";
        CliFiles f{stem + "ref.exr", stem + "near.exr", stem + "small.exr", stem + "paper.exr",
                   stem + "nan.exr"};
        writeExr(f.ref, grey(4, 4, 0.5f));
        writeExr(f.near, grey(4, 4, 0.51f));
        writeExr(f.small, grey(2, 2, 0.5f));
        ExrImage paper = grey(4, 4, 0.5f);
        paper.strings["terrell:model"] = "custom";
        paper.strings["terrell:doppler"] = "paper";
        writeExr(f.paper, paper);
        ExrImage nan = grey(4, 4, 0.5f);
        nan.channels[0].pixels[3] = float(kNaN);
        writeExr(f.nan, nan);
        return f;
    }();
    return files;
}

RunResult compareCli(std::vector<std::string> args) {
    args.insert(args.begin(), "compare");
    return runCli(args);
}

// Exit 3, nothing on stdout, one "terrell: error: " line on stderr containing every part.
void expectTrouble(const std::vector<std::string>& args, const std::vector<std::string>& parts) {
    const RunResult r = compareCli(args);
    SCOPED_TRACE(describe(args) + "\nstderr: " + r.err);
    EXPECT_EQ(r.exitCode, 3);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
    EXPECT_EQ(r.err.rfind("terrell: error: ", 0), 0u);
    for (const std::string& part : parts)
        EXPECT_NE(r.err.find(part), std::string::npos) << "no \"" << part << "\"";
}

TEST(CompareCli, PrintsEveryMetricAndExitsZero) {
    const CliFiles& f = cliFiles();
    const RunResult r = compareCli({f.ref, f.near});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "");
    for (const char* part : {"A (reference)", "B (test)", "4 x 4", "white Y_w", "rgb.rmse",
                             "rgb.relmse", "depth.rmse", "depth.relmse", "de2000.mean", "de2000.p95"})
        EXPECT_NE(r.out.find(part), std::string::npos) << "no \"" << part << "\" in\n" << r.out;
}

TEST(CompareCli, BoundsExitZeroWithinAndOneAbove) {
    const CliFiles& f = cliFiles();
    RunResult r = compareCli({f.ref, f.near, "--max", "rgb.rmse=0.02", "--max", "depth.rmse=0.02"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "");

    r = compareCli({f.ref, f.near, "--max", "rgb.rmse=0.005", "--max", "depth.rmse=0.02"});
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("rgb.rmse"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("exceeds"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("FAIL"), std::string::npos) << r.out;

    // One line per metric above its bound.
    r = compareCli({f.ref, f.near, "--max", "rgb.rmse=0.005", "--max", "depth.rmse=0.005"});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;

    // A NaN is never within a bound.
    r = compareCli({f.ref, f.nan, "--max", "rgb.rmse=1e30"});
    EXPECT_EQ(r.exitCode, 1) << r.err;
}

TEST(CompareCli, JsonIsOneValidObject) {
    const CliFiles& f = cliFiles();
    RunResult r = compareCli({f.ref, f.near, "--json", "--max", "rgb.rmse=0.02"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(JsonChecker(r.out).valid()) << r.out;
    ASSERT_FALSE(r.out.empty());
    EXPECT_EQ(r.out.front(), '{');
    EXPECT_EQ(r.out.back(), '\n');
    for (const char* key : {"\"files\"", "\"reference\"", "\"test\"", "\"white\"", "\"metrics\"",
                            "\"rgb.rmse\"", "\"de2000.p95\"", "\"thresholds\"", "\"pass\": true"})
        EXPECT_NE(r.out.find(key), std::string::npos) << key << " not in " << r.out;

    // NaN metrics are null, and the JSON stays valid.
    r = compareCli({f.ref, f.nan, "--json", "--max", "rgb.rmse=1"});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_TRUE(JsonChecker(r.out).valid()) << r.out;
    EXPECT_NE(r.out.find("\"rgb.rmse\": null"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\"pass\": false"), std::string::npos) << r.out;
}

TEST(CompareCli, CrossModelAllowsDifferentModels) {
    const CliFiles& f = cliFiles();
    expectTrouble({f.ref, f.paper}, {"terrell:doppler is 'paper'", "'exact'", "--cross-model"});
    const RunResult r = compareCli({f.ref, f.paper, "--cross-model"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(CompareCli, TroubleExitsThreeWithOneLine) {
    const CliFiles& f = cliFiles();
    expectTrouble({f.ref, kOut + "/missing.exr"}, {"missing.exr", "cannot read EXR"});
    expectTrouble({f.ref, f.near, "--max", "rgb.nope=1"},
                  {"--max", "rgb.nope", "known:", "rgb.rmse", "de2000.p95"});
    expectTrouble({f.ref, f.small}, {"size is 2x2", "4x4"});
    expectTrouble({f.ref}, {"two files"});
    expectTrouble({f.ref, f.near, f.near}, {"two files"});
    expectTrouble({f.ref, f.near, "--frobnicate"}, {"--frobnicate"});
    expectTrouble({f.ref, f.near, "--max", "rgb.rmse"}, {"--max", "METRIC=VALUE"});
    expectTrouble({f.ref, f.near, "--max", "rgb.rmse=abc"}, {"--max", "abc"});
    expectTrouble({f.ref, f.near, "--white", "-1"}, {"--white", "-1"});
    expectTrouble({f.ref, f.near, "--white"}, {"--white", "missing"});
}

// Renders with error bars, as files: two seeds of one picture (they agree), the second 1 %
// brighter (it differs), a narrower one; and the grey files of cliFiles() without error bars.
struct StatisticalFiles {
    std::string seed1, seed2, brighter, narrow;
};

const StatisticalFiles& statisticalFiles() {
    static const StatisticalFiles files = [] {
        fs::create_directories(kOut);
        const std::string stem = kOut + "/stat" + std::to_string(getpid()) + "_";
        StatisticalFiles f{stem + "seed1.exr", stem + "seed2.exr", stem + "brighter.exr",
                           stem + "narrow.exr"};
        Render brighter, narrow;
        brighter.scale = 1.01;
        narrow.width = 32;
        writeExr(f.narrow, noisyRender(narrow, 3));
        writeExr(f.seed1, noisyRender(Render(), 1));
        writeExr(f.seed2, noisyRender(Render(), 2));
        writeExr(f.brighter, noisyRender(brighter, 2));
        return f;
    }();
    return files;
}

TEST(CompareCliStatistical, ExitsZeroWhenTheyAgreeAndTwoWhenTheyDiffer) {
    const StatisticalFiles& f = statisticalFiles();
    RunResult r = compareCli({f.seed1, f.seed2, "--statistical"});
    EXPECT_EQ(r.exitCode, 0) << r.err << r.out;
    EXPECT_EQ(r.err, "");
    for (const char* part :
         {"regions        48 of 8 x 8 pixels", "3072 with a standard error in both",
          "nu per pixel   A 3, B 3", "tests          144", "smallest p", "family p", "beyond",
          "agree within their noise"})
        EXPECT_NE(r.out.find(part), std::string::npos) << "no \"" << part << "\" in\n" << r.out;
    EXPECT_EQ(r.out.find("rgb.rmse"), std::string::npos) << "the metrics ran without --max";

    r = compareCli({f.seed1, f.brighter, "--statistical"});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("differs from"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("family p"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("DIFFER"), std::string::npos) << r.out;

    // Options: a region as large as the image is one test per channel; an alpha so small that
    // not even a 1 % change reaches it.
    r = compareCli({f.seed1, f.brighter, "--statistical", "--region", "64"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.out.find("tests          3 "), std::string::npos) << r.out;
    r = compareCli({f.seed1, f.seed2, "--statistical", "--sigma", "2", "--alpha", "0.5"});
    EXPECT_NE(r.out.find("more than 2 standard errors"), std::string::npos) << r.out;
}

TEST(CompareCliStatistical, WithMaxBothRunAndTheWorseExitWins) {
    const StatisticalFiles& f = statisticalFiles();
    // Agreeing, with a bound they meet: 0; a bound they exceed: 1.
    RunResult r = compareCli({f.seed1, f.seed2, "--statistical", "--max", "rgb.rmse=1"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("rgb.rmse"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("family p"), std::string::npos) << r.out;
    r = compareCli({f.seed1, f.seed2, "--statistical", "--max", "rgb.rmse=1e-9"});
    EXPECT_EQ(r.exitCode, 1) << r.err;
    // Different beyond the noise: 2, whether a bound is exceeded too or not.
    r = compareCli({f.seed1, f.brighter, "--statistical", "--max", "rgb.rmse=1e-9"});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
    r = compareCli({f.seed1, f.brighter, "--statistical", "--max", "rgb.rmse=1"});
    EXPECT_EQ(r.exitCode, 2) << r.err;
}

TEST(CompareCliStatistical, JsonIsOneValidObject) {
    const StatisticalFiles& f = statisticalFiles();
    RunResult r = compareCli({f.seed1, f.brighter, "--statistical", "--json"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(JsonChecker(r.out).valid()) << r.out;
    for (const char* key : {"\"statistical\": {", "\"region\": 8", "\"alpha\": 0.01", "\"dof\"",
                            "\"tests\": 144", "\"p_min\"", "\"smallest\": {", "\"p_family\"",
                            "\"beyond\"", "\"normal\"", "\"student\"", "\"differ\": true",
                            "\"pass\": false"})
        EXPECT_NE(r.out.find(key), std::string::npos) << key << " not in " << r.out;
    EXPECT_EQ(r.out.find("\"metrics\""), std::string::npos) << r.out;

    r = compareCli({f.seed1, f.seed2, "--statistical", "--json", "--max", "rgb.rmse=1"});
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_TRUE(JsonChecker(r.out).valid()) << r.out;
    for (const char* key : {"\"metrics\"", "\"thresholds\"", "\"differ\": false", "\"pass\": true"})
        EXPECT_NE(r.out.find(key), std::string::npos) << key << " not in " << r.out;
}

TEST(CompareCliStatistical, TroubleExitsThree) {
    const StatisticalFiles& f = statisticalFiles();
    const CliFiles& grey = cliFiles();
    expectTrouble({grey.ref, grey.near, "--statistical"}, {grey.ref, "no channel 'stderr.X'"});
    expectTrouble({f.seed1, f.narrow, "--statistical"}, {"size is 32x48", "64x48"});
    expectTrouble({f.seed1, f.seed2, "--statistical", "--region", "0"}, {"--region", "'0'"});
    expectTrouble({f.seed1, f.seed2, "--statistical", "--region", "two"}, {"--region", "two"});
    expectTrouble({f.seed1, f.seed2, "--statistical", "--alpha", "1"}, {"--alpha", "'1'"});
    expectTrouble({f.seed1, f.seed2, "--statistical", "--alpha", "0"}, {"--alpha", "'0'"});
    expectTrouble({f.seed1, f.seed2, "--statistical", "--sigma", "-3"}, {"--sigma", "'-3'"});
    expectTrouble({f.seed1, f.seed2, "--alpha", "0.05"}, {"--alpha", "only with --statistical"});
    expectTrouble({f.seed1, f.seed2, "--region", "4"}, {"--region", "only with --statistical"});
    expectTrouble({f.seed1, kOut + "/missing.exr", "--statistical"}, {"missing.exr"});
}

TEST(CompareCli, HelpListsTheOptions) {
    RunResult r = runCli({"help", "compare"});
    EXPECT_EQ(r.exitCode, 0);
    for (const char* part : {"usage: terrell compare", "--max", "--json", "--white", "--cross-model",
                             "--statistical", "--region", "--alpha", "--sigma", "Exit status"})
        EXPECT_NE(r.out.find(part), std::string::npos) << part;
    r = runCli({"--help"});
    EXPECT_NE(r.out.find("compare"), std::string::npos) << r.out;
}

// On renders: two seeds of the moving, glowing terrell-cube agree; the same render with its
// radiance carried by D⁴ instead of D⁵ (physics.md 4.3) — every pixel and its error bar divided
// by the Doppler factor of its first hit — differs. (The AOV's D is the first hit's; where a
// pixel sees the cube's light reflected, D⁴ would scale it otherwise, but any pixel of the cube
// seen directly is enough.)
TEST(StatisticalCompareRender, ARenderWithTheDopplerExponentFourInsteadOfFiveDiffers) {
    auto renderSeed = [](int seed) {
        fs::create_directories(kOut);
        const std::string path = kOut + "/doppler-exponent-" + std::to_string(seed) + ".exr";
        const std::vector<std::string> args = {"render", std::string(TERRELL_TEST_DATA) + "/../../data/scenes/terrell-cube.gltf",
                                               "--width", "32", "--height", "18", "--spp", "64", "--seed",
                                               std::to_string(seed), "--aov", "doppler,stderr", "-q", "-o", path};
        const RunResult r = runCli(args);
        EXPECT_EQ(r.exitCode, 0) << describe(args) << "\nstderr: " << r.err;
        return readExr(path);
    };
    const ExrImage a = renderSeed(1), b = renderSeed(2);
    StatisticalOptions o;
    EXPECT_FALSE(compareStatistically(a, "a.exr", b, "b.exr", pipeline(), o).differ);
    ExrImage fourth = b;
    const std::vector<float>& d = fourth.channel("doppler.D")->pixels;
    int moving = 0;
    for (const float v : d) moving += v > 0 && std::fabs(v - 1) > 0.05f;
    ASSERT_GT(moving, 20) << "the cube's faces seen at D far from 1";
    for (ExrChannel& c : fourth.channels) {
        if (c.name != "R" && c.name != "G" && c.name != "B" && c.name.rfind("stderr.", 0) != 0) continue;
        for (size_t i = 0; i < c.pixels.size(); ++i)
            if (d[i] > 0) c.pixels[i] /= d[i];
    }
    const StatisticalComparison r = compareStatistically(a, "a.exr", fourth, "d4.exr", pipeline(), o);
    EXPECT_TRUE(r.differ) << "family p " << r.pFamily;
}

}  // namespace
}  // namespace terrell
