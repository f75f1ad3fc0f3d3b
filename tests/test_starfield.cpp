// Stars (core/starfield.h, io/star_list.h; physics.md 10.4): each lands in the one pixel of its
// aberrated direction with E_camera / Ω_pixel, Doppler-shifted and beamed, unless occluded; star
// lists are read with one-line errors. Every expected value here comes from the pinhole geometry,
// the aberration formula and Planck's law written in the test, and the CIE table read from data/
// (tests/cie_oracle.h).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/starfield.h"
#include "io/gltf_loader.h"
#include "io/star_list.h"
#include "tests/cie_oracle.h"
#include "tests/cli_runner.h"
#include "tests/fixtures.h"
#include "util/error.h"

namespace fs = std::filesystem;
using namespace terrell;
using namespace terrell::test;

namespace {

const std::string kOut = std::string(TERRELL_TEST_OUT) + "/stars";

std::string write(const std::string& name, const std::string& text) {
    fs::create_directories(kOut);
    const std::string path = kOut + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

// XYZ of a spectral radiance f(λ) as the film states it: ∫ f x̄ dλ / ∫ ȳ dλ over the CIE table.
template <class F>
Vec3 xyzOf(F f) {
    const Tri t = oneNmXYZ(f);
    return {t.x, t.y, t.z};
}

// A camera at the origin looking down −Z, Y up; image w × h.
CameraDesc pinhole(double yfov, const Vec3& beta = {}) {
    CameraDesc c = lookAt({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, yfov);
    c.velocity = beta;
    return c;
}

// The pinhole by hand: the raster position of camera-frame look d, and the solid angle of one
// pixel there, cos³θ · (2 tan(yfov/2) · aspect / w) · (2 tan(yfov/2) / h).
struct Pinhole {
    double yfov;
    int w, h;
    double halfH() const { return std::tan(0.5 * yfov); }
    double halfW() const { return halfH() * w / h; }
    Vec2 raster(const Vec3& d) const {  // forward −Z, right +X, up +Y
        const double z = -d.z;
        return {(d.x / z / halfW() + 1) * 0.5 * w, (1 - d.y / z / halfH()) * 0.5 * h};
    }
    double pixelSolidAngle(const Vec3& d) const {
        const double c = -d.z / length(d);
        return c * c * c * (2 * halfW() / w) * (2 * halfH() / h);
    }
    // The look through raster (px, py).
    Vec3 look(double px, double py) const {
        return normalize(Vec3((2 * px / w - 1) * halfW(), (1 - 2 * py / h) * halfH(), -1));
    }
};

// A star's world spectral irradiance: E_V · B(λ, T) / B(545 nm, T).
double starIrradiance(double lambda, double eV, double kelvin) {
    return eV * planck(lambda, kelvin) / planck(545.0, kelvin);
}

RenderSettings settings(int spp, int wavelengths = 4) {
    RenderSettings s;
    s.spp = spp;
    s.seed = 3;
    s.wavelengths = wavelengths;
    return s;
}

// Renders `desc` from `cam` and returns the film's XYZ per pixel.
Rendered renderStars(SceneDesc desc, const CameraDesc& cam, int w, int h, int spp) {
    return renderScene(std::move(desc), cam, w, h, settings(spp));
}

Vec3 xyzAt(const Rendered& r, int x, int y) {
    const size_t i = 3 * (size_t(y) * r.width + x);
    return {r.xyz[i], r.xyz[i + 1], r.xyz[i + 2]};
}

// The pixels with any non-zero channel.
std::vector<std::pair<int, int>> litPixels(const Rendered& r) {
    std::vector<std::pair<int, int>> lit;
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x)
            if (length(xyzAt(r, x, y)) != 0) lit.push_back({x, y});
    return lit;
}

void expectXyzNear(const Vec3& got, const Vec3& want, double rel, const std::string& what) {
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(got[i], want[i], rel * std::max(want[i], want.y)) << what << " channel " << i;
}

}  // namespace

// One star at rest: it lands in the pixel of its direction and nowhere else, with the film value
// E/Ω_pixel; at one wavelength exactly, and in XYZ within the hero-wavelength noise.
TEST(Stars, OneStarAtRestLandsInItsPixelWithIrradianceOverPixelSolidAngle) {
    const Pinhole ph{0.9, 24, 16};
    const Vec3 d = ph.look(17.3, 4.6);  // pixel (17, 4), off-centre
    const double eV = 2e-3, T = 5800;
    SceneDesc desc;
    desc.stars.push_back({d, eV, T});
    const CameraDesc cam = pinhole(ph.yfov);

    // The starfield itself, at one wavelength: exact.
    Scene scene{SceneDesc(desc)};
    const Camera camera(cam, ph.w, ph.h, 0.0);
    const Model model(scene, {}, viewOf(camera));
    const Starfield stars(desc.stars, camera, *model.visibility, *model.doppler, {0, 0, ph.w, ph.h});
    ASSERT_EQ(stars.seen().size(), 1u);
    EXPECT_EQ(stars.seen()[0].pixel, 4 * ph.w + 17);
    EXPECT_EQ(stars.seen()[0].doppler, 1.0);
    for (double lambda : {420.0, 545.0, 610.0}) {
        SampledWavelengths one = SampledWavelengths::sampleUniform(0.0, 1, lambda, lambda + 1);
        SampledSpectrum L(1, 0.0);
        stars.addRadiance(17, 4, one, L);
        // L is a float spectrum (physics.md, "Precision"): 1e-6, not 1e-9.
        EXPECT_NEAR(L[0], starIrradiance(lambda, eV, T) / ph.pixelSolidAngle(d), 1e-6 * L[0])
            << lambda;
        SampledSpectrum none(1, 0.0);
        stars.addRadiance(16, 4, one, none);
        EXPECT_EQ(none[0], 0.0);
    }

    // The render: that pixel alone, XYZ of E/Ω.
    const Rendered r = renderStars(desc, cam, ph.w, ph.h, 512);
    const auto lit = litPixels(r);
    ASSERT_EQ(lit.size(), 1u);
    EXPECT_EQ(lit[0], std::make_pair(17, 4));
    const double omega = ph.pixelSolidAngle(d);
    const Vec3 want = xyzOf([&](double l) { return starIrradiance(l, eV, T) / omega; });
    expectXyzNear(xyzAt(r, 17, 4), want, 0.002, "at rest");
}

// A camera moving at β along its view: the star is seen where cos θ' = (cos θ + β)/(1 + β cos θ)
// puts it, with D = ν_camera/ν_world = γ (1 + β cos θ) = 1/(γ (1 − β cos θ')) and
// E_camera(λ) = D³ E(Dλ), i.e. the Planck shape at D·T over D²: E_V B(λ, DT) / (D² B(545, T)).
TEST(Stars, MovingCameraSeesTheStarAberratedShiftedAndBeamed) {
    const Pinhole ph{1.6, 64, 40};
    const double eV = 1e-3, T = 6500;
    for (double b : {0.5, 0.9}) {
        const double gamma = 1 / std::sqrt(1 - b * b);
        // World direction θ = 60° off the view axis, azimuth 30° above the +X side.
        const double theta = 60 * kPi / 180, phi = 30 * kPi / 180;
        const Vec3 perp(std::cos(phi), std::sin(phi), 0);
        const Vec3 d = Vec3(0, 0, -1) * std::cos(theta) + perp * std::sin(theta);
        const double cosP = (std::cos(theta) + b) / (1 + b * std::cos(theta));
        const Vec3 dCam = Vec3(0, 0, -1) * cosP + perp * std::sqrt(1 - cosP * cosP);
        const double D = 1 / (gamma * (1 - b * cosP));
        EXPECT_NEAR(D, gamma * (1 + b * std::cos(theta)), 1e-12);
        const Vec2 raster = ph.raster(dCam);
        const int px = int(std::floor(raster.x)), py = int(std::floor(raster.y));
        ASSERT_GT(cosP, std::cos(theta));  // crowded towards the view
        ASSERT_TRUE(px >= 0 && px < ph.w && py >= 0 && py < ph.h);

        SceneDesc desc;
        desc.stars.push_back({d, eV, T});
        const Rendered r = renderStars(desc, pinhole(ph.yfov, {0, 0, -b}), ph.w, ph.h, 2048);
        const auto lit = litPixels(r);
        ASSERT_EQ(lit.size(), 1u) << b;
        EXPECT_EQ(lit[0], std::make_pair(px, py)) << b;
        const double omega = ph.pixelSolidAngle(dCam);
        const Vec3 want = xyzOf([&](double l) {
            return eV * planck(l, D * T) / (D * D * planck(545.0, T)) / omega;
        });
        expectXyzNear(xyzAt(r, px, py), want, 0.002, "beta " + std::to_string(b));
        // And the shift shows: bluer than the star at rest (x/y and z/y against T's).
        const Vec3 rest = xyzOf([&](double l) { return starIrradiance(l, eV, T); });
        EXPECT_GT(want.z / want.y, rest.z / rest.y);
    }
}

// A mesh between the camera and the star hides it; moved aside, the star is back. With a
// moving camera the occlusion is along its light cone: the same star, the same mesh.
TEST(Stars, AMeshInFrontOfTheStarRemovesIt) {
    const Pinhole ph{0.9, 24, 16};
    const Vec3 d = ph.look(12.5, 8.5);
    for (double b : {0.0, 0.8}) {
        for (bool blocked : {true, false}) {
            SceneDesc desc;
            desc.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.5));
            // A 0.4 × 0.4 panel at z = −5 on the star's line, or 3 units to the side.
            const Vec3 at = d * (5 / -d.z) + Vec3(blocked ? 0 : 3, 0, 0);
            desc.meshes.push_back(rectangleZ(at.x - 0.2, at.x + 0.2, at.y - 0.2, at.y + 0.2, -5, true, 0));
            desc.stars.push_back({d, 1e-3, 8000});
            const CameraDesc cam = pinhole(ph.yfov, {0, 0, -b});
            const Rendered r = renderStars(desc, cam, ph.w, ph.h, 4);
            EXPECT_EQ(litPixels(r).size(), blocked ? 0u : 1u) << "beta " << b << " blocked " << blocked;
        }
    }
}

// Under --doppler none a moving observer sees aberration alone: the star keeps its spectrum, its
// irradiance scaled by the solid angle's 1/D² (physics.md 10.4).
TEST(Stars, DopplerNoneKeepsTheSpectrumAndScalesBySolidAngle) {
    const Pinhole ph{1.2, 32, 24};
    const double b = 0.6, gamma = 1 / std::sqrt(1 - b * b);
    const Vec3 d = normalize(Vec3(0.3, 0.2, -1));
    const double cosT = -d.z, cosP = (cosT + b) / (1 + b * cosT), D = 1 / (gamma * (1 - b * cosP));
    const Vec3 perp = normalize(Vec3(d.x, d.y, 0));
    const Vec3 dCam = Vec3(0, 0, -1) * cosP + perp * std::sqrt(1 - cosP * cosP);
    SceneDesc desc;
    desc.stars.push_back({d, 1e-3, 6000});
    ModelSettings none;
    none.doppler = DopplerModel::None;
    const Rendered r = renderScene(desc, pinhole(ph.yfov, {0, 0, -b}), ph.w, ph.h, settings(512), none);
    const Vec2 raster = ph.raster(dCam);
    const auto lit = litPixels(r);
    ASSERT_EQ(lit.size(), 1u);
    EXPECT_EQ(lit[0], std::make_pair(int(raster.x), int(raster.y)));
    const double omega = ph.pixelSolidAngle(dCam);
    const Vec3 want = xyzOf([&](double l) { return starIrradiance(l, 1e-3, 6000) / (D * D * omega); });
    expectXyzNear(xyzAt(r, lit[0].first, lit[0].second), want, 0.002, "doppler none");
}

// Thread counts give the same image bit for bit with stars (each sample adds its pixel's stars).
TEST(Stars, ThreadCountsAreBitIdentical) {
    const Pinhole ph{1.4, 40, 30};
    SceneDesc desc;
    desc.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.5));
    desc.meshes.push_back(uvSphere({0.5, 0, -4}, 0.8, 24, 12, true));
    desc.hasEnvironment = true;
    desc.environment = Spectrum::constant(0.01);
    for (int i = 0; i < 200; ++i) {
        const double u = (i + 0.5) / 200, a = 2.39996 * i;  // a golden-angle spiral over the sky
        const double z = 1 - 2 * u, s = std::sqrt(1 - z * z);
        desc.stars.push_back({{s * std::cos(a), s * std::sin(a), z}, 1e-3 * (1 + i % 7), 3000.0 + 100 * i});
    }
    const CameraDesc cam = pinhole(ph.yfov, {0.1, 0, -0.7});
    std::vector<std::vector<float>> images;
    for (int threads : {1, 2}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
        images.push_back(renderStars(desc, cam, ph.w, ph.h, 8).xyz);
    }
    EXPECT_EQ(images[0], images[1]);
    int lit = 0;
    Rendered none = renderStars([&] { SceneDesc d = desc; d.stars.clear(); return d; }(), cam, ph.w, ph.h, 8);
    for (size_t i = 0; i < none.xyz.size(); ++i) lit += none.xyz[i] != images[0][i];
    EXPECT_GT(lit, 10);  // the stars show
}

// Star lists: the axes, the zero point, the scale, the direction columns.
TEST(Stars, StarListColumnsAxesAndZeroPoint) {
    const std::string path = write("good.csv",
                                   "# a comment\n"
                                   "name,ra_deg,dec_deg,vmag,temperature_k\n"
                                   "\n"
                                   "a,0,0,0,5800\n"
                                   "b,90,0,5,10000\n"
                                   "c,10,90,-1.5,3500\r\n");
    const auto stars = readStarList(path, 2.0);
    ASSERT_EQ(stars.size(), 3u);
    auto near = [](const Vec3& a, const Vec3& b) { return length(a - b) < 1e-12; };
    EXPECT_TRUE(near(stars[0].direction, {1, 0, 0}));   // α = 0: +X
    EXPECT_TRUE(near(stars[1].direction, {0, 0, -1}));  // α = 90°: −Z
    EXPECT_TRUE(near(stars[2].direction, {0, 1, 0}));   // the pole: +Y
    EXPECT_DOUBLE_EQ(stars[0].irradianceV, 2 * 3.631e-11);
    EXPECT_NEAR(stars[1].irradianceV, 2 * 3.631e-11 / 100, 1e-24);  // 5 mag = 100×
    EXPECT_EQ(stars[2].temperature, 3500);
    const auto xyz = readStarList(write("xyz.csv", "x,y,z,irradiance,temperature_k\n0,0,-2,0.5,9000\n"), 1.0);
    ASSERT_EQ(xyz.size(), 1u);
    EXPECT_TRUE(near(xyz[0].direction, {0, 0, -1}));
    EXPECT_EQ(xyz[0].irradianceV, 0.5);
}

// Bad star lists: one line naming the file, the line, the column and the value.
TEST(Stars, BadStarListsAreOneLineErrors) {
    struct Case {
        const char* what;
        std::string text;
        std::vector<std::string> parts;
    };
    const std::string h = "ra_deg,dec_deg,vmag,temperature_k\n";
    const std::vector<Case> cases = {
        {"no header", "1,2,3,4\n", {"line 1", "header '1,2,3,4'", "temperature_k"}},
        {"no temperature", "ra_deg,dec_deg,vmag\n1,2,3\n", {"line 1", "temperature_k"}},
        {"both directions", "ra_deg,dec_deg,x,y,z,vmag,temperature_k\n", {"one of the two"}},
        {"both brightnesses", "ra_deg,dec_deg,vmag,irradiance,temperature_k\n", {"one of the two"}},
        {"a column twice", "ra_deg,ra_deg,dec_deg,vmag,temperature_k\n", {"'ra_deg' given twice"}},
        {"not a number", h + "10,20,3,5000\n10,abc,3,5000\n", {"line 3 column 2 (dec_deg): 'abc': not a number"}},
        {"empty field", h + "10,20,,5000\n", {"line 2 column 3 (vmag): '': not a number"}},
        {"NaN", h + "10,20,nan,5000\n", {"line 2 column 3 (vmag): 'nan': must be finite"}},
        {"infinite", h + "10,20,1,inf\n", {"column 4 (temperature_k): 'inf': must be finite"}},
        {"declination", h + "10,91,1,5000\n", {"column 2 (dec_deg): '91': must be in [-90, 90]"}},
        {"right ascension", h + "-1,0,1,5000\n", {"column 1 (ra_deg): '-1': must be in [0, 360]"}},
        {"magnitude", h + "10,0,45,5000\n", {"column 3 (vmag): '45': must be in [-30, 30]"}},
        {"cold", h + "10,0,1,20\n", {"column 4 (temperature_k): '20': must be in [500, 1000000]"}},
        {"irradiance 0", "x,y,z,irradiance,temperature_k\n0,0,1,0,5000\n", {"(irradiance): '0': must be in (0, 1000000]"}},
        {"zero direction", "x,y,z,irradiance,temperature_k\n0,0,0,1,5000\n", {"line 2: direction", "non-zero length"}},
        {"short row", h + "10,20,3\n", {"line 2: 3 fields, the header has 4"}},
        {"no rows", h, {"has no stars"}},
        {"empty", "", {"has no stars"}},
    };
    for (const Case& c : cases) {
        const std::string path = write("bad.csv", c.text);
        std::string message = "(no error)";
        try {
            readStarList(path, 1.0);
        } catch (const InputError& e) {
            message = e.what();
        }
        EXPECT_EQ(message.find('\n'), std::string::npos) << c.what;
        EXPECT_NE(message.find("star list '" + path + "'"), std::string::npos) << c.what << ": " << message;
        for (const std::string& p : c.parts)
            EXPECT_NE(message.find(p), std::string::npos) << c.what << ": " << message << "\n  lacks: " << p;
    }
    // Too many bytes, and a missing file.
    const std::string huge = kOut + "/huge.csv";
    { std::ofstream f(huge, std::ios::binary); f.seekp(kMaxStarListBytes); f.put('\n'); }
    try {
        readStarList(huge, 1.0);
        ADD_FAILURE() << "a huge star list was read";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("MiB a star list may have"), std::string::npos) << e.what();
    }
    fs::remove(huge);
    EXPECT_THROW(readStarList(kOut + "/missing.csv", 1.0), InputError);
}

namespace {

// A glTF with a camera (perspective or orthographic) and extras.terrell.stars = `stars`.
std::string starScene(const std::string& name, const std::string& stars, bool perspective = true) {
    const std::string camera = perspective
        ? R"({"type": "perspective", "perspective": {"yfov": 1.0, "aspectRatio": 1.5, "znear": 0.1}})"
        : R"({"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1, "zfar": 10}})";
    return write(name, R"({"asset": {"version": "2.0"}, "scene": 0,
  "scenes": [{"nodes": [0], "extras": {"terrell": {"stars": )" + stars + R"(}}}],
  "nodes": [{"name": "Cam", "camera": 0}], "cameras": [)" + camera + "]}");
}

std::string loadError(const std::string& path) {
    try {
        loadGltf(path, {});
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

// The scene key: the file beside the scene, its scale; errors name the JSON path and the file.
TEST(Stars, SceneKeyReadsTheListBesideTheScene) {
    write("list.csv", "ra_deg,dec_deg,vmag,temperature_k\n90,0,0,5800\n");
    const SceneDesc s = loadGltf(starScene("stars.gltf", R"({"file": "list.csv", "scale": 10})"), {});
    ASSERT_EQ(s.stars.size(), 1u);
    EXPECT_DOUBLE_EQ(s.stars[0].irradianceV, 10 * 3.631e-11);
    const std::string key = "scenes[0].extras.terrell.stars";
    struct Bad {
        std::string stars;
        std::vector<std::string> parts;
    };
    write("bad-row.csv", "ra_deg,dec_deg,vmag,temperature_k\n90,0,0,5800\n90,0,x,5800\n");
    for (const Bad& b : std::vector<Bad>{
             {R"("list.csv")", {key + ": \"list.csv\": must be {\"file\""}},
             {R"({"file": 3})", {key + ".file: 3: must be a file name"}},
             {R"({"file": "list.csv", "scale": -1})", {key + ".scale"}},
             {R"({"file": "nothing.csv"})", {key + ".file", "nothing.csv"}},
             {R"({"file": "../list.csv"})", {key + ".file", "refusing"}},
             {R"({"file": "bad-row.csv"})", {key + ".file: \"bad-row.csv\": star list '", "line 3 column 3 (vmag): 'x': not a number"}},
         }) {
        const std::string message = loadError(starScene("bad.gltf", b.stars));
        EXPECT_EQ(message.find('\n'), std::string::npos);
        EXPECT_NE(message.find("bad.gltf: "), std::string::npos) << message;
        for (const std::string& p : b.parts) EXPECT_NE(message.find(p), std::string::npos) << message << "\n  lacks: " << p;
    }
}

// An orthographic camera has no pixel solid angle for a point at infinity: one line, exit 1.
TEST(Stars, OrthographicCameraIsRefused) {
    write("list.csv", "ra_deg,dec_deg,vmag,temperature_k\n90,0,0,5800\n");
    const std::string scene = starScene("ortho.gltf", R"({"file": "list.csv"})", false);
    const RunResult r = runCli({"render", scene, "-o", kOut + "/ortho.exr", "--spp", "1", "--width", "8", "-q"});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("extras.terrell.stars: stars need a perspective camera; camera \"Cam\" is orthographic"),
              std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// The shipped flight: the Yale Bright Star Catalogue beside it, read without a warning; Sirius
// where its right ascension and declination put it.
TEST(Stars, ShippedStarfieldSceneLoadsTheCatalogue) {
    const std::string scenes = std::string(TERRELL_TEST_DATA) + "/../../data/scenes";
    const SceneDesc s = loadGltf(scenes + "/starfield.gltf", {});
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    ASSERT_EQ(s.stars.size(), 9096u);
    const double ra = 101.2875 * kPi / 180, dec = -16.7161 * kPi / 180;  // HR 2491, V = -1.46
    const Vec3 sirius(std::cos(dec) * std::cos(ra), std::sin(dec), -std::cos(dec) * std::sin(ra));
    int found = 0;
    for (const StarDesc& star : s.stars)
        if (length(star.direction - sirius) < 1e-9) {
            ++found;
            EXPECT_NEAR(star.irradianceV, 3.631e-11 * std::pow(10.0, 0.4 * 1.46), 1e-20);
            EXPECT_EQ(star.temperature, 9900);
        }
    EXPECT_EQ(found, 1);
    EXPECT_EQ(s.cameras.size(), 4u);
}
