// Equirectangular environment maps (core/environment.h, scene-format.md 3): the lat-long
// convention, the sampling density, the light they cast against closed forms and against the
// uniform sky, the three light-sampling strategies against each other (at rest and on a moving
// receiver, where the map's world pdf is converted to the body's frame), and the files they
// are read from, good and bad.
//
// Every render is of a Lambertian floor y = 0 (albedo kAlbedo) seen from straight above, so
// the film's Y of each pixel estimates the floor's radiance (ρ/π) ∫ L cos θ dΩ · Y(illuminant).
// The pixels are independent estimates: a mean has standard error s/√n, and two renders of
// one image are compared pixel by pixel, their differences having mean 0 and standard error
// s_d/√n.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "io/exr_writer.h"
#include "io/gltf_loader.h"
#include "spectral/rgb_sampled.h"
#include "tests/cli_runner.h"
#include "tests/fixtures.h"
#include "util/error.h"

namespace terrell {
namespace {

namespace fs = std::filesystem;
using test::constantMaterial;
using test::lookAt;
using test::renderScene;
using test::Rendered;

constexpr double kAlbedo = 0.5, kSigmas = 5.0;

// A map as a test writes it: texels to set, then the EnvironmentMapDesc.
struct Map {
    int width = 0, height = 0;
    std::vector<float> rgb;
    double scale = 1, rotationDegrees = 0;
    EnvironmentMapDesc desc() const {
        EnvironmentMapDesc m;
        m.name = "test map";
        m.width = width;
        m.height = height;
        m.rgb = std::make_shared<const std::vector<float>>(rgb);
        m.scale = scale;
        m.rotationDegrees = rotationDegrees;
        return m;
    }
};

// A W × H map, every texel `value`.
Map constantMap(int w, int h, float value) {
    return {w, h, std::vector<float>(size_t(w) * size_t(h) * 3, value)};
}

void setTexel(Map& m, int x, int y, float r, float g, float b) {
    float* t = &m.rgb[(size_t(y) * size_t(m.width) + size_t(x)) * 3];
    t[0] = r;
    t[1] = g;
    t[2] = b;
}

// The floor y = 0, facing +y, 2·half wide, moving with β.
MeshDesc floorY(double half, const Vec3& beta = {}) {
    MeshDesc m;
    m.material = 0;
    m.positions = {float(-half), 0, float(-half), float(half), 0, float(-half),
                   float(half),  0, float(half),  float(-half), 0, float(half)};
    m.indices = {0, 2, 1, 0, 3, 2};
    m.velocity = beta;
    return m;
}

SceneDesc floorScene(const Vec3& beta = {}) {
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, kAlbedo));
    d.meshes.push_back(floorY(50, beta));
    return d;
}

SceneDesc withMap(SceneDesc d, const Map& m) {
    d.hasEnvironment = true;
    d.environmentMap = m.desc();
    return d;
}

// Straight down at the floor from 1 above: every pixel sees it.
CameraDesc downCamera() { return lookAt({0, 1, 0}, {0, 0, 0}, {0, 0, -1}, 0.5); }

Rendered renderFloor(SceneDesc d, const char* strategy, int spp, uint64_t seed = 1,
                     int maxDepth = 1) {
    RenderSettings s;
    s.spp = spp;
    s.seed = seed;
    s.integrator.maxDepth = maxDepth;
    s.integrator.lightSampling = LightSampling::named("lightSampling", strategy);
    return renderScene(std::move(d), downCamera(), 24, 24, s);
}

struct Stats {
    double mean = 0, standardError = 0;
};
Stats stats(const std::vector<double>& v) {
    double m = 0, q = 0;
    for (double x : v) m += x / double(v.size());
    for (double x : v) q += (x - m) * (x - m) / double(v.size() - 1);
    return {m, std::sqrt(q / double(v.size()))};
}
std::vector<double> pixelsY(const Rendered& r) {
    std::vector<double> v;
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x) v.push_back(r.Y(x, y));
    return v;
}
Stats difference(const Rendered& a, const Rendered& b) {
    std::vector<double> va = pixelsY(a), vb = pixelsY(b), d(va.size());
    for (size_t i = 0; i < d.size(); ++i) d[i] = va[i] - vb[i];
    return stats(d);
}

// The luminance of the RGB illuminant (1, 1, 1) (by construction 1: D65 normalised to Y = 1).
double unitIlluminantY() { return Spectrum::rgbIlluminant(1, 1, 1).luminance(); }

// ---------------------------------------------------------------------------------------
// The convention of scene-format.md 3, read back through radiance().

double radianceAt(const Scene& s, const Vec3& look) {
    SampledWavelengths l = SampledWavelengths::sampleUniform(0.0, 1, 560.0, 561.0);
    return s.environment().radiance(normalize(look), l)[0];
}

TEST(EnvironmentMap, LatLongConventionAndRotation) {
    // 8 × 4 texels: lookups at texel centres are the texels themselves. Texel centres:
    // u = (x + ½)/8, v = (y + ½)/4; θ = π v, φ = 2π (u − ½).
    Map m = constantMap(8, 4, 0.0f);
    setTexel(m, 4, 1, 1, 1, 1);  // u = 9/16, v = 3/8: φ = π/8, θ = 3π/8
    setTexel(m, 2, 2, 2, 2, 2);  // u = 5/16, v = 5/8: φ = −3π/8, θ = 5π/8
    auto dir = [](double theta, double phi) {
        return Vec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
    };
    const double one = radianceAt(Scene(withMap({}, constantMap(1, 1, 1.0f))), {0, 1, 0});
    ASSERT_GT(one, 0);
    {
        Scene s(withMap({}, m));
        EXPECT_NEAR(radianceAt(s, dir(3 * kPi / 8, kPi / 8)), one, 1e-9 * one);
        EXPECT_NEAR(radianceAt(s, dir(5 * kPi / 8, -3 * kPi / 8)), 2 * one, 2e-9 * one);
        EXPECT_EQ(radianceAt(s, dir(3 * kPi / 8, kPi / 8 + kPi)), 0.0);  // the other side
    }
    {
        // Rotated by 90° about +Y (right-handed): a direction d of the map is R_y(90°) d, i.e.
        // (x, y, z) -> (z, y, −x).
        m.rotationDegrees = 90;
        Scene s(withMap({}, m));
        Vec3 d = dir(3 * kPi / 8, kPi / 8);
        EXPECT_NEAR(radianceAt(s, {d.z, d.y, -d.x}), one, 1e-9 * one);
        EXPECT_NEAR(radianceAt(s, d), 0.0, 1e-12);
    }
    {
        // The image centre (u, v) = (½, ½) looks along +X; the top row along +Y; u grows
        // towards +Z. A 2 × 1 map, left texel 0 and right 1: bilinear halfway at the centre.
        Map two = constantMap(2, 1, 0.0f);
        setTexel(two, 1, 0, 1, 1, 1);
        Scene s(withMap({}, two));
        EXPECT_NEAR(radianceAt(s, {1, 0, 0}), 0.5 * one, 1e-9);
        EXPECT_NEAR(radianceAt(s, {0, 0, 1}), one, 1e-9);   // u = 3/4: the right texel's centre
        EXPECT_NEAR(radianceAt(s, {0, 0, -1}), 0.0, 1e-9);  // u = 1/4: the left one's
    }
}

// The shipped sky-map scene's HDR sky, as data/scenes/make_scenes.py writes it: its sun (3° in
// radius, 32° up at azimuth −125°, (320, 300, 260)) where the lat-long convention puts it, some 300
// times the sky at the zenith; the ground below the horizon. Read without a warning.
TEST(EnvironmentMap, ShippedSkyMapSceneHasItsSunWhereItWasWritten) {
    const std::string scenes = std::string(TERRELL_TEST_DATA) + "/../../data/scenes";
    SceneDesc d = loadGltf(scenes + "/sky-map.gltf", {});
    EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
    ASSERT_EQ(d.environmentMap.width, 256);
    ASSERT_EQ(d.environmentMap.height, 128);
    const Scene s(std::move(d));
    const double el = 32 * kPi / 180, az = -125 * kPi / 180;
    const Vec3 sun(std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az));
    const double atSun = radianceAt(s, sun), zenith = radianceAt(s, {0, 1, 0});
    const double beside = radianceAt(s, {std::cos(el) * std::cos(az + 0.5), std::sin(el),
                                         std::cos(el) * std::sin(az + 0.5)});
    EXPECT_GT(atSun / zenith, 100) << "the sun";
    EXPECT_LT(beside / zenith, 10) << "29° beside the sun: sky";
    EXPECT_LT(radianceAt(s, {0, -1, 0}) / zenith, 2) << "the ground";
}

// sample() and pdf() agree, and the pdf integrates to 1 over the sphere (a uniform estimate
// from a stratified grid of directions).
TEST(EnvironmentMap, SamplingDensityIsNormalisedAndMatchesPdf) {
    Map m = constantMap(32, 16, 0.01f);
    for (int x = 10; x < 14; ++x) setTexel(m, x, 3, 50, 20, 5);
    setTexel(m, 31, 15, 9, 9, 9);  // by the pole and the seam
    m.rotationDegrees = 33;
    Scene s(withMap({}, m));
    const Environment& env = s.environment();
    ASSERT_TRUE(env.isMap());
    for (int i = 0; i < 1000; ++i) {
        Environment::Sample smp = env.sample({(i + 0.5) / 1000, std::fmod(i * 0.618034, 1.0)});
        if (smp.pdf == 0) continue;
        EXPECT_NEAR(env.pdf(smp.look), smp.pdf, 1e-6 * smp.pdf) << i;
    }
    double integral = 0;
    const int n = 400;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
            double z = 1 - 2 * (a + 0.5) / n, phi = 2 * kPi * (b + 0.5) / n, r = std::sqrt(1 - z * z);
            integral += env.pdf({r * std::cos(phi), z, r * std::sin(phi)}) * 4 * kPi / (n * n);
        }
    EXPECT_NEAR(integral, 1.0, 0.01);
}

// ---------------------------------------------------------------------------------------
// Light cast, against closed forms

// A constant map of c × scale is the uniform sky of rgb (c·s, c·s, c·s): the floor under either
// has radiance ρ L, i.e. Y = ρ c s Y(illuminant 1).
TEST(EnvironmentMap, ConstantImageIsTheUniformSky) {
    Map m = constantMap(16, 8, 0.7f);
    m.scale = 2;
    SceneDesc uniform = floorScene();
    uniform.hasEnvironment = true;
    uniform.environment = Spectrum::rgbIlluminant(1.4, 1.4, 1.4);
    const double expected = kAlbedo * 1.4 * unitIlluminantY();
    Rendered byMap = renderFloor(withMap(floorScene(), m), "mis", 64);
    Rendered bySky = renderFloor(uniform, "mis", 64, 2);
    Stats a = stats(pixelsY(byMap)), b = stats(pixelsY(bySky));
    EXPECT_NEAR(a.mean, expected, kSigmas * a.standardError) << "map";
    EXPECT_NEAR(b.mean, expected, kSigmas * b.standardError) << "uniform sky";
    Stats d = difference(byMap, bySky);
    EXPECT_NEAR(d.mean, 0.0, kSigmas * d.standardError);
    std::printf("constant map: floor Y %.5f ± %.5f, uniform sky %.5f ± %.5f, closed form %.5f\n",
                a.mean, a.standardError, b.mean, b.standardError, expected);
}

// A black map with a 2 × 2 texel patch of radiance c lights the floor as a directional light
// along the patch's centre θ_c that gives the floor the patch's irradiance E = c Σ ∫ cos θ dΩ
// (its spectrum, the irradiance facing the light, E / cos θ_c): over a texel row between θ₀ and θ₁ (θ from +Y,
// the floor's normal) and Δφ = 2π/W per texel, ∫ cos θ sin θ dθ dφ = Δφ (sin²θ₁ − sin²θ₀)/2.
// (The bilinear reconstruction spreads the patch over its neighbours with the same integral;
// its cos θ weighting differs from the texels' by O(Δθ²) ~ 10⁻⁵.)
TEST(EnvironmentMap, BrightPatchIsADirectionalLightOfTheSameIrradiance) {
    const int W = 256, H = 128, x0 = 100, y0 = 40;
    const float c = 500;
    Map m = constantMap(W, H, 0.0f);
    for (int y = y0; y < y0 + 2; ++y)
        for (int x = x0; x < x0 + 2; ++x) setTexel(m, x, y, c, c, c);
    const double t0 = kPi * y0 / H, t1 = kPi * (y0 + 2) / H;
    const double E = 2 * (2 * kPi / W) * 0.5 * (std::pow(std::sin(t1), 2) - std::pow(std::sin(t0), 2));
    const double expected = kAlbedo / kPi * E * c * unitIlluminantY();

    // The directional light along the patch's centre, u = (x0 + 1)/W, v = (y0 + 1)/H.
    const double theta = kPi * (y0 + 1) / H, phi = 2 * kPi * ((x0 + 1.0) / W - 0.5);
    const Vec3 towardsPatch(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
    SceneDesc sun = floorScene();
    LightDesc l;
    l.kind = LightKind::Directional;
    l.direction = -towardsPatch;
    l.spectrum = Spectrum::rgbIlluminant(c, c, c).scaled(E / std::cos(theta));  // E⊥: E on the floor
    sun.lights.push_back(l);

    Rendered byMap = renderFloor(withMap(floorScene(), m), "mis", 16);
    Rendered bySun = renderFloor(sun, "mis", 16, 2);
    Stats a = stats(pixelsY(byMap)), b = stats(pixelsY(bySun));
    EXPECT_NEAR(a.mean, expected, kSigmas * a.standardError + 1e-4 * expected) << "map";
    EXPECT_NEAR(b.mean, expected, kSigmas * b.standardError + 1e-4 * expected) << "directional";
    std::printf("bright patch: E = %.6g, floor Y %.5f ± %.5f, directional light %.5f ± %.5f, "
                "closed form %.5f\n", E, a.mean, a.standardError, b.mean, b.standardError, expected);
}

// A map with structure — a dim gradient, a bright band, rotated — over a floor with a sphere
// on it (shadows, one bounce more), rendered by mis, bsdf and light: three estimates of one
// image. Moving, the floor and sphere at 0.6 c in the floor's plane see the map aberrated and
// shifted; next-event estimation samples the map in the world and converts its pdf, and the
// MIS weight of a BSDF-sampled escape is the map's pdf converted back: a wrong factor would
// make `light` and `mis` disagree with `bsdf`.
SceneDesc structuredScene(const Vec3& beta) {
    SceneDesc d = floorScene(beta);
    MeshDesc ball = test::uvSphere({0.1, 0.3, -0.05}, 0.3, 48, 24, true, 0);
    ball.velocity = beta;
    ball.pivot = {};
    d.meshes.push_back(ball);
    Map m = constantMap(64, 32, 0.0f);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x) {
            const float g = 0.05f + 0.3f * float(y) / 32;
            const bool band = x >= 20 && x < 30 && y >= 6 && y < 12;
            setTexel(m, x, y, band ? 40 : g, band ? 25 : g, band ? 10 : g * 2);
        }
    m.rotationDegrees = 30;
    return withMap(d, m);
}

void expectStrategiesAgree(const Vec3& beta, const char* what) {
    const SceneDesc d = structuredScene(beta);
    Rendered mis = renderFloor(d, "mis", 96, 1, 3);
    Rendered bsdf = renderFloor(d, "bsdf", 96, 2, 3);
    Rendered light = renderFloor(d, "light", 96, 3, 3);
    const Stats m = stats(pixelsY(mis)), b = stats(pixelsY(bsdf)), l = stats(pixelsY(light));
    ASSERT_GT(m.mean, 0);
    const std::pair<const char*, Stats> pairs[] = {{"mis - bsdf", difference(mis, bsdf)},
                                                   {"mis - light", difference(mis, light)},
                                                   {"bsdf - light", difference(bsdf, light)}};
    for (const auto& p : pairs) {
        EXPECT_NEAR(p.second.mean, 0.0, kSigmas * p.second.standardError) << what << ": " << p.first;
        std::printf("%s: %s %+.5f ± %.5f\n", what, p.first, p.second.mean, p.second.standardError);
    }
    std::printf("%s: mean Y mis %.5f ± %.5f, bsdf %.5f ± %.5f, light %.5f ± %.5f\n", what, m.mean,
                m.standardError, b.mean, b.standardError, l.mean, l.standardError);
}

TEST(EnvironmentMap, LightSamplingStrategiesAgree) { expectStrategiesAgree({}, "at rest"); }

TEST(EnvironmentMap, LightSamplingStrategiesAgreeOnAMovingReceiver) {
    expectStrategiesAgree({0.6, 0, 0}, "moving at 0.6 c");
}

// A camera moving through the sky sees it aberrated and shifted by its own frame change
// (physics.md 10); a constant map is the uniform sky there too, pixel by pixel (every camera
// ray escapes: the same wavelengths, the same look, the map's bilinear lookup exact up to
// float rounding).
TEST(EnvironmentMap, MovingCameraSeesAConstantMapAsTheUniformSky) {
    SceneDesc uniform;
    uniform.hasEnvironment = true;
    uniform.environment = Spectrum::rgbIlluminant(0.8, 0.8, 0.8);
    CameraDesc cam = lookAt({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1.2);
    cam.velocity = {0.5, 0.3, -0.2};
    RenderSettings s;
    s.spp = 4;
    s.seed = 7;
    Rendered a = renderScene(withMap({}, constantMap(8, 4, 0.8f)), cam, 16, 12, s);
    Rendered b = renderScene(uniform, cam, 16, 12, s);
    double lo = 1e300, hi = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            EXPECT_NEAR(a.Y(x, y), b.Y(x, y), 1e-5 * b.Y(x, y)) << x << ", " << y;
            lo = std::min(lo, b.Y(x, y));
            hi = std::max(hi, b.Y(x, y));
        }
    EXPECT_GT(hi, 1.5 * lo);  // the camera's motion is seen: beamed ahead, dimmed behind
}

// ---------------------------------------------------------------------------------------
// Files

const std::string kOut = std::string(TERRELL_TEST_OUT) + "/environment";

void writeBytes(const std::string& name, const std::string& bytes) {
    fs::create_directories(kOut);
    std::ofstream(kOut + "/" + name, std::ios::binary) << bytes;
}

// A scene whose only content is the sky `environment` (JSON), written as NAME.gltf.
std::string sceneWith(const std::string& name, const std::string& environment) {
    writeBytes(name + ".gltf",
               "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"name\":\"Scene\",\"nodes\":[],"
               "\"extras\":{\"terrell\":{\"environment\":" + environment + "}}}]}");
    return kOut + "/" + name + ".gltf";
}

// An EXR of W × H texels, R, G, B each `rgb` per texel.
void writeMapExr(const std::string& name, int w, int h, const std::vector<float>& rgb) {
    ExrImage img;
    img.width = w;
    img.height = h;
    for (int c = 0; c < 3; ++c) {
        ExrChannel ch{std::string(1, "RGB"[c]), {}};
        for (int i = 0; i < w * h; ++i) ch.pixels.push_back(rgb[size_t(3 * i + c)]);
        img.channels.push_back(ch);
    }
    fs::create_directories(kOut);
    writeExr(kOut + "/" + name, img);
}

// Radiance HDR with the given scanline bytes (RGBE quadruples, flat or run-length encoded).
std::string hdr(int w, int h, const std::string& scanlines, const std::string& resolution = "") {
    return "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n" +
           (resolution.empty() ? "-Y " + std::to_string(h) + " +X " + std::to_string(w) : resolution) +
           "\n" + scanlines;
}

TEST(EnvironmentMap, FilesInEveryFormatDecodeToLinearRgb) {
    // EXR as stored.
    writeMapExr("sky.exr", 2, 1, {1, 2, 3, 0.5f, 0, 0.25f});
    SceneDesc e = loadGltf(sceneWith("exr", "{\"image\": \"sky.exr\", \"scale\": 3, \"rotation\": -45}"));
    ASSERT_TRUE(e.hasEnvironment);
    ASSERT_EQ(e.environmentMap.width, 2);
    ASSERT_EQ(e.environmentMap.height, 1);
    EXPECT_EQ(*e.environmentMap.rgb, (std::vector<float>{1, 2, 3, 0.5f, 0, 0.25f}));
    EXPECT_EQ(e.environmentMap.scale, 3);
    EXPECT_EQ(e.environmentMap.rotationDegrees, -45);

    // Radiance HDR: value = mantissa · 2^(e − 136). A flat 2 × 1 image, and a run-length
    // encoded 8 × 2 one (each channel a run of 8).
    const std::string flat = std::string("\x80\x40\x20\x81", 4) + std::string("\x00\x00\x00\x00", 4);
    writeBytes("flat.hdr", hdr(2, 1, flat));
    SceneDesc f = loadGltf(sceneWith("hdr_flat", "{\"image\": \"flat.hdr\"}"));
    EXPECT_EQ(*f.environmentMap.rgb, (std::vector<float>{1, 0.5f, 0.25f, 0, 0, 0}));
    std::string rle;
    for (int row = 0; row < 2; ++row) {
        rle += std::string("\x02\x02\x00\x08", 4);
        for (unsigned char v : {0x60, 0x30, 0x10, 0x88}) rle += std::string{char(128 + 8), char(v)};
    }
    writeBytes("rle.hdr", hdr(8, 2, rle));
    SceneDesc r = loadGltf(sceneWith("hdr_rle", "{\"image\": \"rle.hdr\"}"));
    ASSERT_EQ(r.environmentMap.rgb->size(), 48u);
    for (size_t i = 0; i < 48; i += 3) {
        EXPECT_EQ((*r.environmentMap.rgb)[i], 0x60 * std::ldexp(1.0f, 0x88 - 136));
        EXPECT_EQ((*r.environmentMap.rgb)[i + 2], 0x10 * std::ldexp(1.0f, 0x88 - 136));
    }

    // PNG: 8-bit sRGB, decoded with the sRGB curve.
    fs::create_directories(kOut);
    writePng(kOut + "/sky.png", 2, 1, {0.0f, 128 / 255.0f, 1.0f, 10 / 255.0f, 0.5f, 0.0f});
    SceneDesc p = loadGltf(sceneWith("png", "{\"image\": \"sky.png\"}"));
    auto srgb = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
    const std::vector<double> bytes = {0, 128, 255, 10, 128, 0};
    ASSERT_EQ(p.environmentMap.rgb->size(), 6u);
    for (size_t i = 0; i < 6; ++i) EXPECT_NEAR((*p.environmentMap.rgb)[i], srgb(bytes[i] / 255.0), 1e-6) << i;

    // Anything else stays a spectrum.
    SceneDesc s = loadGltf(sceneWith("spectrum", "{\"rgb\": [1, 1, 1]}"));
    EXPECT_EQ(s.environmentMap.width, 0);
    EXPECT_GT(s.environment(550.0), 0);
}

struct BadMap {
    const char* name;
    std::string environment;          // the JSON value
    std::vector<std::string> parts;   // each must appear in the message
};

TEST(EnvironmentMap, BadMapsAreOneLineErrorsNamingFileKeyAndValue) {
    const float nan = std::nanf(""), inf = INFINITY;
    writeMapExr("nan.exr", 2, 1, {0, 0, 0, 0, nan, 0});
    writeMapExr("inf.exr", 2, 1, {inf, 0, 0, 0, 0, 0});
    writeMapExr("negative.exr", 2, 1, {0, 0, 0, 0, 0, -1});
    writeBytes("corrupt.exr", std::string("\x76\x2f\x31\x01", 4) + std::string(60, '\x07'));
    writeBytes("truncated.hdr", hdr(4, 4, std::string(20, '\x40')));
    writeBytes("huge.hdr", hdr(0, 0, "", "-Y 40000 +X 80000"));
    writeBytes("empty.hdr", hdr(0, 0, "", "-Y 0 +X 4"));
    writeBytes("flipped.hdr", hdr(0, 0, "", "+Y 2 +X 2"));
    writeBytes("corrupt.png", std::string("\x89PNG\r\n\x1a\n", 8) + std::string(40, 'x'));
    writeBytes("notes.txt", "not an image\n");
    writeMapExr("good.exr", 2, 1, {1, 1, 1, 1, 1, 1});
    const std::string key = "scenes[0](Scene).extras.terrell.environment";
    const BadMap cases[] = {
        {"missing", "{\"image\": \"nope.exr\"}", {key + ".image", "\"nope.exr\"", "not found"}},
        {"outside", "{\"image\": \"../sky.exr\"}", {key + ".image", "\"../sky.exr\"", "--allow-external-files"}},
        {"not_a_name", "{\"image\": 3}", {key + ".image", "3", "file name"}},
        {"nan", "{\"image\": \"nan.exr\"}", {key + ".image", "\"nan.exr\"", "texel (1, 0)", "nan", "finite"}},
        {"inf", "{\"image\": \"inf.exr\"}", {key + ".image", "\"inf.exr\"", "texel (0, 0)", "inf"}},
        {"negative", "{\"image\": \"negative.exr\"}", {key + ".image", "texel (1, 0)", "-1", ">= 0"}},
        {"corrupt_exr", "{\"image\": \"corrupt.exr\"}", {key + ".image", "\"corrupt.exr\"", "cannot read EXR"}},
        {"truncated_hdr", "{\"image\": \"truncated.hdr\"}", {key + ".image", "\"truncated.hdr\"", "truncated"}},
        {"huge", "{\"image\": \"huge.hdr\"}", {key + ".image", "80000x40000", "out of range"}},
        {"zero_size", "{\"image\": \"empty.hdr\"}", {key + ".image", "4x0", "out of range"}},
        {"orientation", "{\"image\": \"flipped.hdr\"}", {key + ".image", "+Y 2 +X 2", "not supported"}},
        {"corrupt_png", "{\"image\": \"corrupt.png\"}", {key + ".image", "\"corrupt.png\"", "PNG"}},
        {"unknown_format", "{\"image\": \"notes.txt\"}", {key + ".image", "\"notes.txt\"", "not an OpenEXR, Radiance HDR or PNG"}},
        {"scale_negative", "{\"image\": \"good.exr\", \"scale\": -1}", {key + ".scale", "-1", ">= 0"}},
        {"scale_text", "{\"image\": \"good.exr\", \"scale\": \"big\"}", {key + ".scale", "\"big\"", "number"}},
        {"rotation_array", "{\"image\": \"good.exr\", \"rotation\": [0, 1, 0]}", {key + ".rotation", "[0,1,0]", "number"}},
    };
    for (const BadMap& c : cases) {
        const std::string path = sceneWith(std::string("bad_") + c.name, c.environment);
        std::string message;
        try {
            loadGltf(path);
            ADD_FAILURE() << c.name << ": loaded without error";
            continue;
        } catch (const InputError& e) {
            message = e.what();
        }
        EXPECT_EQ(message.compare(0, path.size() + 2, path + ": "), 0) << c.name << ": " << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << c.name << ": not one line: " << message;
        for (const std::string& part : c.parts)
            EXPECT_NE(message.find(part), std::string::npos)
                << c.name << ": expected \"" << part << "\" in: " << message;
    }
}

// The command line: exit status 1 and the one line on stderr, nothing written.
TEST(EnvironmentMap, BadMapFailsTheRenderWithOneLine) {
    writeMapExr("cli_nan.exr", 2, 1, {0, 0, 0, nanf(""), 0, 0});
    const std::string scene = sceneWith("cli_bad_map", "{\"image\": \"cli_nan.exr\"}");
    const std::string exr = kOut + "/cli_bad_map.exr";
    fs::remove(exr);
    test::RunResult r = test::runCli({"render", scene, "-o", exr, "--width", "8", "--height", "8", "--spp", "1"});
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find("cli_bad_map.gltf"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("environment.image"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(exr));
}

}  // namespace
}  // namespace terrell
