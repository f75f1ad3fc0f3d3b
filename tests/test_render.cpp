// End-to-end light transport at rest (β = 0), against closed forms derived in each test.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fixtures.h"

using namespace terrell;
using namespace terrell::test;

namespace {

SceneDesc furnace(BsdfKind kind, double reflectance, bool smooth) {
    SceneDesc d;
    d.path = "furnace";
    d.materials.push_back(constantMaterial(kind, reflectance));
    d.meshes.push_back(uvSphere(Vec3(0, 0, 0), 1.0, 96, 48, smooth));
    d.hasEnvironment = true;
    d.environment = Spectrum::constant(1.0);
    return d;
}

struct Coverage {
    double objectMean = 0, backgroundMean = 0, worstObject = 0;
    int objectPixels = 0, backgroundPixels = 0;
};

Coverage measure(const Rendered& r, double expectObject) {
    Coverage c;
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x) {
            double a = r.alpha[size_t(y) * r.width + x], Y = r.Y(x, y);
            if (a == 1.0) {
                c.objectMean += Y;
                ++c.objectPixels;
                c.worstObject = std::max(c.worstObject, std::abs(Y - expectObject));
            } else if (a == 0.0) {
                c.backgroundMean += Y;
                ++c.backgroundPixels;
            }
        }
    c.objectMean /= std::max(1, c.objectPixels);
    c.backgroundMean /= std::max(1, c.backgroundPixels);
    return c;
}

CameraDesc furnaceCamera() { return lookAt(Vec3(0, 0, 3), Vec3(0, 0, 0), Vec3(0, 1, 0), 0.9); }

}  // namespace

// A closed convex Lambertian body of albedo ρ in a uniform sky of radiance 1 reflects exactly
// ρ at every point (each point sees the whole sky over its hemisphere).
TEST(Render, WhiteFurnaceLambert) {
    Rendered r = renderScene(furnace(BsdfKind::Lambert, 0.8, false), furnaceCamera(), 48, 48, 64);
    Coverage c = measure(r, 0.8);
    ASSERT_GT(c.objectPixels, 500);
    EXPECT_NEAR(c.objectMean, 0.8, 0.008);
    EXPECT_NEAR(c.backgroundMean, 1.0, 0.01);
    EXPECT_LT(c.worstObject, 0.15);  // per-pixel noise at 64 spp; the mean is the claim
}

TEST(Render, WhiteFurnaceLambertSmoothNormals) {
    Rendered r = renderScene(furnace(BsdfKind::Lambert, 0.8, true), furnaceCamera(), 48, 48, 64);
    Coverage c = measure(r, 0.8);
    EXPECT_NEAR(c.objectMean, 0.8, 0.008);
}

// A perfect mirror in a uniform sky reflects the sky: 1 everywhere, up to the colour noise
// of the wavelengths. Where the smooth shading normals of the faceted sphere send a limb ray
// into the surface, the integrator's leak guard ends the path: such a pixel loses one whole
// sample of its 16. That happens to a pixel or two in about a third of the seeds whatever
// the sampler (13 of 40 seeds with independent samples, 16 of 40 with the (0,2)-sequence),
// so it is bounded apart: a few pixels, one sample each.
TEST(Render, WhiteFurnaceMirror) {
    Rendered r = renderScene(furnace(BsdfKind::Mirror, 1.0, true), furnaceCamera(), 48, 48, 16);
    Coverage c = measure(r, 1.0);
    EXPECT_NEAR(c.objectMean, 1.0, 0.01);
    int lostOne = 0;
    double worstOther = 0;
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x) {
            if (r.alpha[size_t(y) * r.width + x] != 1.0) continue;
            double e = std::abs(r.Y(x, y) - 1.0);
            if (e > 0.03) {
                ++lostOne;
                EXPECT_LT(e, 1.5 / 16) << "pixel " << x << ", " << y;
            } else {
                worstOther = std::max(worstOther, e);
            }
        }
    EXPECT_LE(lostOne, c.objectPixels / 200);
    EXPECT_LT(worstOther, 0.03);
}

// A smooth dielectric neither absorbs nor emits: radiance 1 is preserved through any number of
// refractions (the η² compression on entry is undone on exit).
TEST(Render, WhiteFurnaceGlass) {
    SceneDesc d = furnace(BsdfKind::Glass, 1.0, true);
    d.materials[0].ior = Spectrum::constant(1.5);
    Rendered r = renderScene(std::move(d), furnaceCamera(), 32, 32, 64, 64);
    Coverage c = measure(r, 1.0);
    EXPECT_NEAR(c.objectMean, 1.0, 0.02);
}

// A closed convex body in a uniform sky of radiance 1 reflects, at each point, its directional
// albedo a(θ_o) towards the camera (every direction it can receive from is sky). For glTF's
// white dielectric at roughness 0.5 — diffuse (1 − F) / π plus Schlick-Fresnel GGX with
// height-correlated Smith masking, F0 = 0.04, α = 0.25 (the core glTF specification's
// formulas, written out here) — a(θ_o) is integrated by the midpoint rule over the hemisphere,
// and the expected image is the mean of a(θ_o) over the fully covered pixels, each pixel's
// rays met with the unit sphere analytically.
TEST(Render, FurnaceGltfReflectsItsDirectionalAlbedo) {
    const double alpha = 0.25, f0 = 0.04;
    auto brdfCos = [&](double ct_o, double ct_i, double cosPhi) {
        // wo = (sin_o, 0, cos_o), wi = (sin_i cosφ, sin_i sinφ, cos_i).
        double so = std::sqrt(1 - ct_o * ct_o), si = std::sqrt(1 - ct_i * ct_i);
        double hx = so + si * cosPhi, hy = si * std::sqrt(std::max(0.0, 1 - cosPhi * cosPhi)),
               hz = ct_o + ct_i;
        double hl = std::sqrt(hx * hx + hy * hy + hz * hz);
        double cosH = (so * hx + ct_o * hz) / hl, cm = hz / hl;
        double F = f0 + (1 - f0) * std::pow(1 - cosH, 5);
        double t = cm * cm * (alpha * alpha - 1) + 1, D = alpha * alpha / (kPi * t * t);
        auto lambda = [&](double c) {
            return 0.5 * (std::sqrt(1 + alpha * alpha * (1 - c * c) / (c * c)) - 1);
        };
        double G = 1 / (1 + lambda(ct_o) + lambda(ct_i));
        return ((1 - F) / kPi + F * D * G / (4 * ct_o * ct_i)) * ct_i;
    };
    auto albedo = [&](double ct_o) {
        const int nt = 400, np = 200;  // θ_i in (0, π/2), φ in (0, π) doubled by symmetry
        double sum = 0;
        for (int i = 0; i < nt; ++i) {
            double th = (i + 0.5) * (kPi / 2) / nt, ct = std::cos(th), st = std::sin(th);
            for (int j = 0; j < np; ++j)
                sum += brdfCos(ct_o, ct, std::cos((j + 0.5) * kPi / np)) * st;
        }
        return 2 * sum * (kPi / 2 / nt) * (kPi / np);
    };
    std::vector<double> table(65);
    for (int k = 0; k <= 64; ++k) table[size_t(k)] = albedo(std::max(1e-3, k / 64.0));
    auto albedoAt = [&](double c) {
        double x = std::clamp(c, 0.0, 1.0) * 64;
        int k = std::min(63, int(x));
        return table[size_t(k)] + (table[size_t(k) + 1] - table[size_t(k)]) * (x - k);
    };
    // The camera of furnaceCamera(): at (0, 0, 3) looking down −z, yfov 0.9, square image.
    const int w = 32;
    const double halfH = std::tan(0.45);
    double expected = 0;
    int covered = 0;
    for (int py = 0; py < w; ++py)
        for (int px = 0; px < w; ++px) {
            double sum = 0;
            bool all = true;
            for (int sy = 0; sy < 4 && all; ++sy)
                for (int sx = 0; sx < 4 && all; ++sx) {
                    double nx = 2 * (px + (sx + 0.5) / 4) / w - 1, ny = 1 - 2 * (py + (sy + 0.5) / 4) / w;
                    Vec3 d = normalize(Vec3(nx * halfH, ny * halfH, -1));
                    const Vec3 o(0, 0, 3);
                    double b = dot(o, d), disc = b * b - (dot(o, o) - 1);
                    if (disc <= 0) { all = false; break; }
                    Vec3 n = o + d * (-b - std::sqrt(disc));  // the unit normal there
                    sum += albedoAt(-dot(d, n)) / 16;
                }
            if (!all) continue;
            expected += sum;
            ++covered;
        }
    expected /= covered;
    SceneDesc d = furnace(BsdfKind::Gltf, 1.0, true);
    d.materials[0].metallic = 0.0;
    d.materials[0].roughness = 0.5;
    Rendered r = renderScene(std::move(d), furnaceCamera(), w, w, 64);
    Coverage c = measure(r, 1.0);
    ASSERT_GT(c.objectPixels, 100);
    EXPECT_NEAR(c.objectMean, expected, 0.01 * expected) << covered << " covered pixels expected";
    // Not a conservation law: glTF's mix weights the diffuse by 1 − F at the half vector, so
    // at grazing views a(θ_o) exceeds 1 (1.00 at normal incidence, 1.07 at cos θ_o = 0.2,
    // 1.11 at 0.1) and the image mean is about 1.005. The test checks the specification.
    EXPECT_GT(table[6], 1.05);
}

// A Lambertian plane under a point light of intensity I at height h: L = (ρ/π) I h / r³.
TEST(Render, PointLightOnDiffusePlane) {
    const double rho = 0.5, I = 3.0, h = 1.0;
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, rho));
    d.meshes.push_back(rectangleZ(-10, 10, -10, 10, 0, true, 0));
    LightDesc l;
    l.kind = LightKind::Point;
    l.position = Vec3(0, 0, h);
    l.spectrum = Spectrum::constant(I);
    d.lights.push_back(l);
    CameraDesc cam;
    cam.perspective = false;
    cam.position = Vec3(0, 0, 0.5);
    cam.forward = Vec3(0, 0, -1);
    cam.right = Vec3(1, 0, 0);
    cam.up = Vec3(0, 1, 0);
    cam.ymag = 1.0;
    const int w = 21;
    Rendered r = renderScene(std::move(d), cam, w, w, 256, 1);
    for (int px : {0, 5, 10, 15, 20}) {
        // The pixel's mean over its footprint (orthographic, [-1,1]² over the image), by the
        // midpoint rule: the pixel centre alone is 0.2 % high at the peak.
        double expected = 0;
        const int n = 32;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                double x = 2.0 * (px + (i + 0.5) / n) / w - 1.0, y = -(2.0 * (10 + (j + 0.5) / n) / w - 1.0);
                double r2 = x * x + y * y + h * h;
                expected += rho / kPi * I * h / (r2 * std::sqrt(r2)) / (n * n);
            }
        EXPECT_NEAR(r.Y(px, 10), expected, 0.004 * expected) << "pixel " << px;
    }
}

// A Lambertian plane under a parallel emitting square of side 2a at height h, seen at the
// point below its centre: E = 4 π L_e F with the corner form factor
// F = (1/2π)[A/√(1+A²) atan(B/√(1+A²)) + B/√(1+B²) atan(A/√(1+B²))], A = B = a/h.
// Exercises triangle-light sampling, BSDF hits on the light and their MIS weights.
TEST(Render, AreaLightOnDiffusePlaneFormFactor) {
    const double rho = 0.5, Le = 2.0, a = 1.0, h = 1.0;
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, rho));
    MaterialDesc light = constantMaterial(BsdfKind::Lambert, 0.0);
    light.hasSpectralEmission = true;
    light.emission = Spectrum::constant(Le);
    d.materials.push_back(light);
    d.meshes.push_back(rectangleZ(-20, 20, -20, 20, 0, true, 0));
    d.meshes.push_back(rectangleZ(-a, a, -a, a, h, false, 1));
    CameraDesc cam = lookAt(Vec3(0, 0, 0.5), Vec3(0, 0, 0), Vec3(0, 1, 0), 0.01);
    Rendered r = renderScene(std::move(d), cam, 4, 4, 1024, 1);
    double A = a / h, s = std::sqrt(1 + A * A);
    double F = (1 / (2 * kPi)) * 2 * (A / s) * std::atan(A / s);
    double expected = rho / kPi * 4 * kPi * Le * F;
    EXPECT_NEAR(r.meanY(), expected, 0.01 * expected);
}

// An emitter seen directly shows its radiance; from behind a one-sided emitter is dark.
TEST(Render, EmitterSeenDirectly) {
    SceneDesc d;
    MaterialDesc light = constantMaterial(BsdfKind::Lambert, 0.0);
    light.hasSpectralEmission = true;
    light.emission = Spectrum::constant(2.5);
    d.materials.push_back(light);
    d.meshes.push_back(rectangleZ(-1, 1, -1, 1, 0, true, 0));
    Rendered front = renderScene(d, lookAt(Vec3(0, 0, 2), Vec3(0, 0, 0), Vec3(0, 1, 0), 0.2), 8, 8, 16);
    Rendered back = renderScene(d, lookAt(Vec3(0, 0, -2), Vec3(0, 0, 0), Vec3(0, 1, 0), 0.2), 8, 8, 16);
    EXPECT_NEAR(front.meanY(), 2.5, 0.025);
    EXPECT_EQ(back.Y(4, 4), 0.0);
}

TEST(Render, SameImageWhateverTheThreadCount) {
    auto once = [](int threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
        SceneDesc d = furnace(BsdfKind::Gltf, 0.7, true);
        d.materials[0].metallic = 0.3;
        d.materials[0].roughness = 0.4;
        return renderScene(std::move(d), furnaceCamera(), 40, 24, 4, 8, 42).xyz;
    };
    std::vector<float> one = once(1), two = once(2);
    ASSERT_EQ(one.size(), two.size());
    for (size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], two[i]) << "value " << i;
}

// Degenerate triangles (zero area, repeated vertices) are valid glTF: they render as nothing,
// as emitters they carry no power, and nothing turns into NaN.
TEST(Render, DegenerateTrianglesAreHarmless) {
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.5));
    MaterialDesc lamp = constantMaterial(BsdfKind::Lambert, 0.0);
    lamp.hasSpectralEmission = true;
    lamp.emission = Spectrum::constant(3.0);
    d.materials.push_back(lamp);
    d.meshes.push_back(rectangleZ(-5, 5, -5, 5, 0, true, 0));
    MeshDesc bad;
    bad.material = 1;
    bad.positions = {0, 0, 1, 1, 0, 1, 2, 0, 1, 0.5f, 0.5f, 1};  // collinear, and a repeat
    bad.indices = {0, 1, 2, 3, 3, 3, 0, 1, 3};
    d.meshes.push_back(bad);
    d.hasEnvironment = true;
    d.environment = Spectrum::constant(0.5);
    Rendered r = renderScene(std::move(d), lookAt(Vec3(0, -2, 3), Vec3(), Vec3(0, 0, 1), 0.8), 16, 16, 8);
    for (float v : r.xyz) ASSERT_TRUE(std::isfinite(v));
}

namespace {

CameraDesc skyCamera() { return lookAt(Vec3(0, 0, 0), Vec3(0, 0, -1), Vec3(0, 1, 0), 0.8); }

SceneDesc d65Sky() {
    SceneDesc d;
    d.hasEnvironment = true;
    d.environment = Spectrum::cieIlluminant("D65");
    return d;
}

XYZ imageMean(const Rendered& r) {
    XYZ m;
    const size_t n = r.xyz.size() / 3;
    for (size_t i = 0; i < n; ++i) {
        m.x += r.xyz[3 * i] / double(n);
        m.y += r.xyz[3 * i + 1] / double(n);
        m.z += r.xyz[3 * i + 2] / double(n);
    }
    return m;
}

}  // namespace

// A render stopped after k of its spp samples (time limit, Ctrl-C) is the prefix [0, k) of the
// pixel's sample sequence, and every prefix must be an unbiased image, colour included: a
// uniform D65 sky keeps the D65 white point (0.3127, 0.3290) (ITU-R BT.709) over the image at
// every k, not only at k = spp. With one stratum of [0, 1)/spp per sample index it came out
// yellow, (0.359, 0.379) at k = 1 to (0.370, 0.404) at k = 100. Unbiased is not enough at
// k = 1: 64 independent hero wavelengths leave the mean 0.006–0.01 off (hero from a hash:
// (0.306, 0.319)); the sampler's stratification across pixels keeps it within 0.0012.
TEST(Render, StoppedRenderKeepsTheColourOfD65) {
    for (int k : {1, 2, 3, 5, 16, 100}) {
        RenderSettings s;
        s.spp = 4096;
        s.sampleCount = k;
        s.seed = 1;
        XYZ m = imageMean(renderScene(d65Sky(), skyCamera(), 8, 8, s));
        double sum = m.x + m.y + m.z;
        EXPECT_NEAR(m.x / sum, 0.3127, 0.002) << k << " of 4096 samples";
        EXPECT_NEAR(m.y / sum, 0.3290, 0.002) << k << " of 4096 samples";
    }
}

// Sample i of a pixel does not depend on which other samples a render draws: the ranges
// [0, 5) and [5, 16) of a 64-spp render, merged by their sample counts, are the range [0, 16),
// and that is the 16-spp render (the sampler does not depend on the spp).
TEST(Render, SampleRangesMergeIntoTheWholeRange) {
    SceneDesc d = furnace(BsdfKind::Gltf, 0.7, true);
    d.materials[0].metallic = 0.3;
    d.materials[0].roughness = 0.4;
    auto range = [&](int first, int count) {
        RenderSettings s;
        s.spp = 64;
        s.firstSample = first;
        s.sampleCount = count;
        s.seed = 7;
        return renderScene(d, furnaceCamera(), 24, 16, s).xyz;
    };
    std::vector<float> a = range(0, 5), b = range(5, 11), whole = range(0, 16);
    for (size_t i = 0; i < whole.size(); ++i) {
        double merged = (5.0 * a[i] + 11.0 * b[i]) / 16.0;
        ASSERT_NEAR(merged, whole[i], 1e-5 * (1 + std::abs(whole[i]))) << "value " << i;
    }
    EXPECT_EQ(renderScene(d, furnaceCamera(), 24, 16, 16, 8, 7).xyz, whole);
    RenderSettings bad;
    bad.spp = 16;
    bad.firstSample = 10;
    bad.sampleCount = 7;
    EXPECT_THROW(renderScene(d, furnaceCamera(), 4, 4, bad), std::invalid_argument);
}

// Inside a closed, double-sided Lambertian emitter of albedo a and radiance Le on both sides,
// every point sees L = Le + a L, so L = Le / (1 − a) = 5 for a = 0.8, Le = 1, everywhere and in
// every direction. With 200 bounces the truncation leaves 5 · 0.8^200 ≈ 2e-19 out: the sum of
// the series is Russian roulette's to get right, with its 1/(1 − q) compensation (without it
// the image reads 3.03).
TEST(Render, InteriorFurnaceWithRussianRoulette) {
    SceneDesc d;
    MaterialDesc m = constantMaterial(BsdfKind::Lambert, 0.8);
    m.hasSpectralEmission = true;
    m.emission = Spectrum::constant(1.0);
    m.doubleSided = true;
    d.materials.push_back(m);
    d.meshes.push_back(uvSphere(Vec3(0, 0, 0), 1.0, 48, 24, false));
    Rendered r = renderScene(std::move(d), skyCamera(), 16, 16, 64, 200);
    EXPECT_NEAR(imageMean(r).y, 5.0, 0.05);
}

// The hero wavelength is stratified over each pixel's samples, so colour noise is small in
// every pixel, not only on average. An emitter with a 3000 K blackbody spectrum filling the
// view, seen directly, has no other randomness than the wavelengths: each pixel's Y must be
// close to Y = (1/∫ȳ) ∫ Le ȳ dλ with Le = B(λ, T) / B(λ_peak, T) (Planck's law; the midpoint
// rule on 0.01 nm). With 64 samples of 4 wavelengths over 16 × 16 pixels, independent hero
// wavelengths leave the worst pixel 1.1 % off; stratified ones 0.06 % (this sampler) or 0.18 %
// (one stratum of [0, 1)/spp per sample, the sampler before it): the bound is 0.5 %.
TEST(Render, PerPixelColourNoiseOfStratifiedWavelengths) {
    const double T = 3000, peak = planck(2.897771955e6 / T, T);
    double sum = 0;
    for (double l = 360.005; l < 830; l += 0.01) sum += planck(l, T) / peak * cie::yBar(l) * 0.01;
    const double exact = sum / cie::yIntegral();
    SceneDesc d;
    d.materials.push_back(emitterMaterial(Spectrum::blackbody(T)));
    d.meshes.push_back(rectangleZ(-100, 100, -100, 100, -1, true, 0));
    Rendered r = renderScene(std::move(d), skyCamera(), 16, 16, 64, 1);
    double worst = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) worst = std::max(worst, std::abs(r.Y(x, y) - exact) / exact);
    EXPECT_LT(worst, 0.005);
}

// Progress counts samples: passes hold 1, 1, 2, 4, ... samples, so a render stopped after k of
// 4096 spp has reported about k/4096 done, not the share of passes it finished.
TEST(Render, ProgressIsTheShareOfSamplesDone) {
    SceneDesc d = furnace(BsdfKind::Lambert, 0.8, false);
    Scene scene(std::move(d));
    Camera camera(furnaceCamera(), 24, 24, 0.0);
    Model model(scene, ModelSettings{}, viewOf(camera));
    Film film(24, 24, AovSet{});
    RenderSettings s;
    s.spp = 4096;
    s.timeLimit = 0.3;
    std::vector<double> reported;
    RenderStats st = render(scene, model, camera, s, film, [&](double f) { reported.push_back(f); });
    ASSERT_FALSE(reported.empty());
    ASSERT_TRUE(st.timedOut);
    ASSERT_LT(st.sppCompleted, 4096);
    for (size_t i = 1; i < reported.size(); ++i) EXPECT_GE(reported[i], reported[i - 1]);
    // At most the samples of the pass that was cut short beyond the completed ones.
    double done = double(st.sppCompleted) / 4096;
    EXPECT_GE(reported.back(), 0.5 * done);
    EXPECT_LE(reported.back(), 2.0 * done + 1.0 / 4096);
}
