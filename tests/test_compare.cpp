// Image comparison (io/image_compare.h) and `terrell compare`. Every expected value is worked
// out here independently of the code: rmse and relmse of tiny images by hand; CIEDE2000 against
// the published test data of Sharma, Wu & Dalal (2005), each Lab colour turned into XYZ by the
// CIE formula written below; spectral relative error by hand; Student's t tail against
// published quantiles and its closed forms at 1, 2 and 3 degrees of freedom; the CLI's exit
// status (0 within bounds, 1 above, 2 trouble), its one-line errors and its JSON (checked by a
// small strict parser here).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "cli_runner.h"
#include "io/exr_reader.h"
#include "io/exr_writer.h"
#include "io/image_compare.h"
#include "io/spectral_channels.h"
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

// The CompareError message of comparing a with b ("" when they compare).
std::string compareError(const ExrImage& a, const ExrImage& b, const CompareOptions& o = {}) {
    try {
        compare(a, b, o);
    } catch (const CompareError& e) {
        return e.what();
    }
    return "";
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

// Exit 2, nothing on stdout, one "terrell: error: " line on stderr containing every part.
void expectTrouble(const std::vector<std::string>& args, const std::vector<std::string>& parts) {
    const RunResult r = compareCli(args);
    SCOPED_TRACE(describe(args) + "\nstderr: " + r.err);
    EXPECT_EQ(r.exitCode, 2);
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

TEST(CompareCli, TroubleExitsTwoWithOneLine) {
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

TEST(CompareCli, HelpListsTheOptions) {
    RunResult r = runCli({"help", "compare"});
    EXPECT_EQ(r.exitCode, 0);
    for (const char* part : {"usage: terrell compare", "--max", "--json", "--white", "--cross-model",
                             "Exit status"})
        EXPECT_NE(r.out.find(part), std::string::npos) << part;
    r = runCli({"--help"});
    EXPECT_NE(r.out.find("compare"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace terrell
