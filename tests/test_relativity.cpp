// The results of physics.md 4.5 and the light-cone geometry of 4.1, each against a closed form
// or an independent world-frame solution computed in the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/visibility/light_cone.h"
#include "fixtures.h"

using namespace terrell;
using namespace terrell::test;

namespace {

const std::vector<double> kLambdas = {380, 420, 470, 520, 560, 600, 650, 700, 760};

// ρ = ν_rest/ν_world = γ (1 + β·d) for look direction d, by hand (physics.md 4.1).
double rhoByHand(const Vec3& beta, const Vec3& d) {
    double g = 1 / std::sqrt(1 - dot(beta, beta));
    return g * (1 + dot(beta, d));
}

SceneDesc emitterPlane(const Spectrum& emission, const Vec3& beta, double z) {
    SceneDesc d;
    d.materials.push_back(emitterMaterial(emission));
    MeshDesc plane = rectangleZ(-2000, 2000, -2000, 2000, z, true, 0);
    plane.pivot = Vec3(0, 0, z);  // on the plane, so the world plane is z(t) = z + β_z t
    plane.velocity = beta;
    d.meshes.push_back(plane);
    return d;
}

}  // namespace

// A blackbody of temperature T seen with Doppler factor D is a blackbody of temperature D·T,
// radiance included: D⁵ B(Dλ, T) = B(λ, DT) (physics.md 4.5).
TEST(Relativity, BlackbodySeenAsBlackbodyOfDT) {
    const double T = 5000;
    const double peak = planck(2.897771955e6 / T, T);  // the spectrum is 1 at its own peak
    struct Case { Vec3 beta; Vec3 look; };
    const Vec3 down(0, 0, -1);
    for (const Case& c : {Case{{0, 0, 0.6}, down}, Case{{0, 0, 0.9}, down}, Case{{0, 0, -0.6}, down},
                          Case{{0.8, 0, 0}, down}, Case{{0.5, 0.3, 0.4}, normalize(Vec3(0.2, -0.1, -1))}}) {
        Scene scene(emitterPlane(Spectrum::blackbody(T), c.beta, -5));
        double D = 1 / rhoByHand(c.beta, c.look);
        std::vector<double> L = traceRay(scene, {0, Vec3()}, c.look, kLambdas);
        for (size_t i = 0; i < kLambdas.size(); ++i) {
            double expected = planck(kLambdas[i], D * T) / peak;
            // Radiance is a float spectrum (physics.md, "Precision"): 1e-6, not 1e-9.
            EXPECT_NEAR(L[i], expected, 1e-6 * expected)
                << "beta " << c.beta.x << "," << c.beta.y << "," << c.beta.z << " D " << D
                << " lambda " << kLambdas[i];
        }
        // Its chromaticity is that of B(λ, DT) by 1 nm sums of our own.
        double X = 0, Y = 0, Z = 0, Xr = 0, Yr = 0, Zr = 0;
        std::vector<double> grid;
        for (int nm = 360; nm <= 830; nm += 1) grid.push_back(nm);
        std::vector<double> Lg = traceRay(scene, {0, Vec3()}, c.look, grid);
        for (size_t i = 0; i < grid.size(); ++i) {
            double l = grid[i], b = planck(l, D * T);
            X += Lg[i] * cie::xBar(l); Y += Lg[i] * cie::yBar(l); Z += Lg[i] * cie::zBar(l);
            Xr += b * cie::xBar(l); Yr += b * cie::yBar(l); Zr += b * cie::zBar(l);
        }
        EXPECT_NEAR(X / (X + Y + Z), Xr / (Xr + Yr + Zr), 1e-6 * Xr / (Xr + Yr + Zr));
        EXPECT_NEAR(Y / (X + Y + Z), Yr / (Xr + Yr + Zr), 1e-6 * Yr / (Xr + Yr + Zr));
    }
}

// Transverse Doppler effect in the camera frame: looking at right angles to the motion, D = 1/γ
// (a red shift): the blackbody looks like one of temperature T/γ.
TEST(Relativity, TransverseDopplerIsRedShiftOneOverGamma) {
    const double T = 6500, peak = planck(2.897771955e6 / T, T);
    for (double b : {0.5, 0.9}) {
        Scene scene(emitterPlane(Spectrum::blackbody(T), Vec3(b, 0, 0), -5));
        double gamma = 1 / std::sqrt(1 - b * b);
        FirstHit first;
        std::vector<double> L = traceRay(scene, {0, Vec3()}, Vec3(0, 0, -1), kLambdas, 8, &first);
        EXPECT_NEAR(first.doppler, 1 / gamma, 1e-12);
        for (size_t i = 0; i < kLambdas.size(); ++i) {
            double expected = planck(kLambdas[i], T / gamma) / peak;
            EXPECT_NEAR(L[i], expected, 1e-6 * expected);  // float radiance
        }
    }
}

// A perfect mirror moving head-on towards a camera beside a static source reflects it shifted by
// R = (1+β)/(1−β) in frequency: L_cam(λ) = R⁵ L_src(Rλ). Receding: R = (1−β)/(1+β).
TEST(Relativity, HeadOnMirrorShiftsByRAndRadianceByRToTheFifth) {
    const double T = 3000;
    Spectrum src = Spectrum::blackbody(T);
    for (double b : {0.3, -0.3, 0.8, -0.8}) {
        SceneDesc d;
        d.materials.push_back(constantMaterial(BsdfKind::Mirror, 1.0));
        d.materials.push_back(emitterMaterial(src));
        MeshDesc mirror = rectangleZ(-2000, 2000, -2000, 2000, -5, true, 0);
        mirror.pivot = Vec3(0, 0, -5);
        mirror.velocity = Vec3(0, 0, b);  // +z is towards the camera at the origin
        d.meshes.push_back(mirror);
        d.meshes.push_back(rectangleZ(-2000, 2000, -2000, 2000, 1, false, 1));  // behind the camera
        Scene scene(std::move(d));
        double R = (1 + b) / (1 - b);
        std::vector<double> L = traceRay(scene, {0, Vec3()}, Vec3(0, 0, -1), kLambdas);
        for (size_t i = 0; i < kLambdas.size(); ++i) {
            // Radiance and wavelengths are float (physics.md, "Precision"). The radiance is held
            // to 1e-6 of the closed form, taken over the wavelengths the path can carry: its λ is
            // rounded at two frame changes (mirror in, mirror out), each a float factor and a
            // float product, so it is known to 4 · 2^-24 relative — and deep in the source's Wien
            // tail (receding, 380–760 nm come from 42–220 nm of the 3000 K source, x = c₂/(λT)
            // from 114 down to 22) a relative change δ of λ changes the radiance by (x − 5) δ.
            // Nothing is asked below float's smallest normal number (receding at 0.8, 380 nm is
            // 7e-46, below even float's smallest subnormal).
            const double eps = 4 * std::ldexp(1.0, -24), tiny = std::numeric_limits<float>::min();
            const double a = std::pow(R, 5) * src(R * kLambdas[i] * (1 - eps));
            const double c = std::pow(R, 5) * src(R * kLambdas[i] * (1 + eps));
            EXPECT_GE(L[i], std::min(a, c) * (1 - 1e-6) - tiny)
                << "beta " << b << " lambda " << kLambdas[i];
            EXPECT_LE(L[i], std::max(a, c) * (1 + 1e-6) + tiny)
                << "beta " << b << " lambda " << kLambdas[i];
        }
    }
}

// A mirror moving in its own plane reflects without any shift, at any angle of incidence
// (the case the paper's cancellation argument holds for).
TEST(Relativity, MirrorMovingInItsPlaneIsUnshifted) {
    Spectrum src = Spectrum::blackbody(4000);
    for (Vec3 beta : {Vec3(0.9, 0, 0), Vec3(-0.5, 0.6, 0)}) {
        for (Vec3 look : {Vec3(0, 0, -1), normalize(Vec3(0.4, -0.2, -1))}) {
            SceneDesc d;
            d.materials.push_back(constantMaterial(BsdfKind::Mirror, 1.0));
            d.materials.push_back(emitterMaterial(src));
            MeshDesc mirror = rectangleZ(-2000, 2000, -2000, 2000, -5, true, 0);
            mirror.velocity = beta;
            d.meshes.push_back(mirror);
            d.meshes.push_back(rectangleZ(-2000, 2000, -2000, 2000, 1, false, 1));
            Scene scene(std::move(d));
            std::vector<double> L = traceRay(scene, {0, Vec3()}, look, kLambdas);
            for (size_t i = 0; i < kLambdas.size(); ++i)
                EXPECT_NEAR(L[i], src(kLambdas[i]), 1e-6 * src(kLambdas[i]));  // float radiance
        }
    }
}

// A Lambertian plane moving in its own plane under a static point light. In its rest frame the
// light arrives with ρ_L = γ(1 + β·d_L), E_rest = ρ_L³ E_world and cos θ_rest = d_L·n / ρ_L
// (physics.md 4.3); the reflected radiance leaves towards the camera with ρ_C = γ(1 + β·d_C),
// L_cam = ρ_C⁻⁵ L_rest. For a constant spectrum the ratio to the static plane is ρ_L² / ρ_C⁵.
TEST(Relativity, DiffusePlaneInItsPlaneUnderPointLightClosedForm) {
    const double albedo = 0.6, I = 5.0;
    const Vec3 light(0.5, -0.3, 2.0);
    for (Vec3 beta : {Vec3(0.5, 0, 0), Vec3(-0.8, 0, 0), Vec3(0.3, 0.6, 0)}) {
        for (Vec3 target : {Vec3(0, 0, 0), Vec3(1.5, 0.7, 0), Vec3(-2, 1, 0)}) {
            auto radiance = [&](const Vec3& v) {
                Scene scene(planeUnderPointLight(v, albedo, I, light));
                Vec3 eye(0.2, -3, 2.5);
                return traceRay(scene, {0, eye}, normalize(target - eye), {550}, 1)[0];
            };
            Vec3 eye(0.2, -3, 2.5);
            Vec3 dC = normalize(target - eye), dL = normalize(light - target);
            double rL = rhoByHand(beta, dL), rC = rhoByHand(beta, dC);
            double still = radiance(Vec3());
            // Hit points come from Embree's float distances: ~1e-7 relative.
            double expectStill = albedo / kPi * I * dL.z / lengthSquared(light - target);
            EXPECT_NEAR(still, expectStill, 2e-6 * expectStill);
            double ratio = rL * rL / std::pow(rC, 5);
            EXPECT_NEAR(radiance(beta) / still, ratio, 2e-6 * ratio)
                << "beta " << beta.x << "," << beta.y << " target " << target.x << "," << target.y;
        }
    }
}

// The silhouette of a moving sphere against an independent world-frame solution: in the world a
// sphere of rest radius r moving with β is an ellipsoid contracted by 1/γ along β, centred at
// c(t) = p0 + β t. The backward ray X(s) = o + s d at time t_c − s meets it where
// |Δ⊥|² + γ² Δ∥² = r², Δ = (o − p0 − β t_c) + s (d + β): a quadratic in s (retarded time).
TEST(Relativity, MovingSphereSilhouetteMatchesRetardedTimeQuadratic) {
    const double r = 1.0;
    // Each sphere is placed so that it is seen near q: its pivot is where it was a light-travel
    // time |q| before the camera time (physics.md 2).
    struct Case { Vec3 beta; Vec3 q; double tc; Vec3 pivot; };
    for (Case c : {Case{{0.5, 0, 0}, {0, 0, -6}, 0.0, {}}, Case{{0.9, 0.2, 0}, {-0.5, 0.5, -8}, 0.0, {}},
                   Case{{0, 0, 0.9}, {0, 0, -8}, 1.0, {}}, Case{{-0.6, 0, 0.6}, {1, -1, -9}, -0.5, {}}}) {
        c.pivot = c.q - c.beta * (c.tc - length(c.q));
        SceneDesc d;
        d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.5));
        MeshDesc sphere = uvSphere(c.pivot, r, 256, 128, true);
        sphere.velocity = c.beta;
        d.meshes.push_back(sphere);
        CameraDesc cam = lookAt(Vec3(), Vec3(0, 0, -1), Vec3(0, 1, 0), 1.2);
        Scene scene(std::move(d));
        Camera camera(cam, 96, 96, c.tc);
        LightConeVisibility cone(scene);
        const VisibilityStrategy& query = cone;
        double g = 1 / std::sqrt(1 - dot(c.beta, c.beta));
        Vec3 u = length(c.beta) > 0 ? normalize(c.beta) : Vec3(1, 0, 0);
        int hits = 0, mismatches = 0;
        double worstDs = 0;
        for (int y = 0; y < 96; ++y)
            for (int x = 0; x < 96; ++x) {
                CameraRay ray = camera.generateRay(x + 0.5, y + 0.5);
                Vec3 a0 = ray.origin.x - c.pivot - c.beta * c.tc, a1 = ray.direction + c.beta;
                // Q(s) = |A⊥|² + γ² A∥², A = a0 + s a1.
                auto split = [&](const Vec3& v, Vec3* perp, double* par) {
                    *par = dot(v, u);
                    *perp = v - u * *par;
                };
                Vec3 p0, p1;
                double q0, q1;
                split(a0, &p0, &q0);
                split(a1, &p1, &q1);
                double A = dot(p1, p1) + g * g * q1 * q1, B = 2 * (dot(p0, p1) + g * g * q0 * q1),
                       C = dot(p0, p0) + g * g * q0 * q0 - r * r;
                double disc = B * B - 4 * A * C;
                bool analytic = disc >= 0 && (-B + std::sqrt(std::max(0.0, disc))) > 0;
                ConeHit h;
                bool rendered = query.intersect({ray.origin, ray.direction, -1, {}}, &h);
                if (analytic) ++hits;
                // Near the outline the 256×128 tessellation may differ from the true sphere.
                bool nearEdge = std::abs(disc) < 0.02 * B * B;
                if (analytic != rendered && !nearEdge) ++mismatches;
                if (analytic && rendered) {
                    double s = (-B - std::sqrt(disc)) / (2 * A);
                    if (!nearEdge) worstDs = std::max(worstDs, std::abs(h.s - s));
                }
            }
        EXPECT_GT(hits, 100) << "the sphere must be in view";
        EXPECT_EQ(mismatches, 0);
        EXPECT_LT(worstDs, 2e-3 * g) << "look-back distance off the retarded-time root";
    }
}

// Penrose–Terrell: the outline of a moving sphere stays a circle on the camera's sky. The edge
// (alpha = ½ crossings) is mapped to directions; a circle on the sky is the intersection of the
// unit sphere with a plane, so the directions' distances to their best-fit plane are the
// residual, converted to pixels.
TEST(Relativity, PenroseCircleOutlineOfMovingSphere) {
    for (Vec3 beta : {Vec3(), Vec3(0.9, 0, 0), Vec3(-0.42, 0.3, 0.42), Vec3(0, -0.5, -0.8)}) {
        SceneDesc d;
        d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.5));
        // Seen near q at t_c = 0: its pivot is where it was |q| earlier.
        const Vec3 q(1, 0.5, -8);
        MeshDesc sphere = uvSphere(q + beta * length(q), 1.5, 192, 96, true);
        sphere.velocity = beta;
        const double b = length(beta);
        d.meshes.push_back(sphere);
        const int w = 128;
        const double fov = 0.7;
        CameraDesc cam = lookAt(Vec3(), Vec3(0, 0, -1), Vec3(0, 1, 0), fov);
        Rendered img = renderScene(std::move(d), cam, w, w, 64);
        Camera camera(cam, w, w, 0.0);
        std::vector<Vec3> edge;
        auto alpha = [&](int x, int y) { return img.alpha[size_t(y) * w + x]; };
        for (int y = 0; y < w; ++y)
            for (int x = 0; x + 1 < w; ++x) {
                double a = alpha(x, y), c = alpha(x + 1, y);
                if ((a - 0.5) * (c - 0.5) < 0) {
                    double fx = x + 0.5 + (0.5 - a) / (c - a);
                    edge.push_back(camera.generateRay(fx, y + 0.5).direction);
                }
            }
        for (int x = 0; x < w; ++x)
            for (int y = 0; y + 1 < w; ++y) {
                double a = alpha(x, y), c = alpha(x, y + 1);
                if ((a - 0.5) * (c - 0.5) < 0) {
                    double fy = y + 0.5 + (0.5 - a) / (c - a);
                    edge.push_back(camera.generateRay(x + 0.5, fy).direction);
                }
            }
        ASSERT_GT(edge.size(), 100u) << "|beta| " << b;
        Vec3 mean;
        for (const Vec3& e : edge) mean += e / double(edge.size());
        double M[3][3] = {};
        for (const Vec3& e : edge)
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) M[i][j] += (e[i] - mean[i]) * (e[j] - mean[j]);
        // Smallest eigenvector by inverse iteration (3×3, Cramer's rule).
        auto solve = [&](const Vec3& rhs) {
            Vec3 c0(M[0][0], M[1][0], M[2][0]), c1(M[0][1], M[1][1], M[2][1]), c2(M[0][2], M[1][2], M[2][2]);
            double det = dot(c0, cross(c1, c2));
            return Vec3(dot(rhs, cross(c1, c2)), dot(c0, cross(rhs, c2)), dot(c0, cross(c1, rhs))) / det;
        };
        Vec3 n = normalize(mean);
        for (int it = 0; it < 50; ++it) n = normalize(solve(n));
        double rms = 0, worst = 0;
        for (const Vec3& e : edge) {
            double dist = std::abs(dot(n, e - mean));
            rms += dist * dist / double(edge.size());
            worst = std::max(worst, dist);
        }
        double radPerPixel = 2 * std::tan(fov / 2) / w;
        EXPECT_LT(std::sqrt(rms) / radPerPixel, 0.15) << "|beta| " << b;
        EXPECT_LT(worst / radPerPixel, 0.6) << "|beta| " << b;
    }
}

TEST(Relativity, ZeroVelocityIsTheStaticRendererBitForBit) {
    auto scene = [](bool explicitZero) {
        SceneDesc d;
        d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.7));
        d.meshes.push_back(uvSphere(Vec3(0, 0, 0), 1, 48, 24, true));
        if (explicitZero) d.meshes.back().velocity = Vec3(0.0, -0.0, 0.0);
        d.hasEnvironment = true;
        d.environment = Spectrum::blackbody(6000);
        return d;
    };
    CameraDesc cam = lookAt(Vec3(0, 0, 3), Vec3(), Vec3(0, 1, 0), 0.9);
    std::vector<float> a = renderScene(scene(false), cam, 24, 24, 4).xyz;
    std::vector<float> b = renderScene(scene(true), cam, 24, 24, 4).xyz;
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]);
}

// β = 0.9999 (γ ≈ 70.7) head-on and across: every channel finite, nothing dropped.
TEST(Relativity, ExtremeSpeedRendersWithoutNaNOrInf) {
    for (Vec3 beta : {Vec3(0, 0, 0.9999), Vec3(0.9999, 0, 0), Vec3(0, 0, -0.9999)}) {
        SceneDesc d;
        d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.8));
        d.materials.push_back(emitterMaterial(Spectrum::blackbody(5000)));
        MeshDesc body = uvSphere(Vec3(0, 0, -5), 1, 48, 24, true);
        body.velocity = beta;
        d.meshes.push_back(body);
        MeshDesc lamp = uvSphere(Vec3(1, 1, -4), 0.3, 16, 8, true, 1);
        lamp.velocity = beta;
        d.meshes.push_back(lamp);
        LightDesc l;
        l.position = Vec3(0, 3, 0);
        l.spectrum = Spectrum::constant(10);
        d.lights.push_back(l);
        d.hasEnvironment = true;
        d.environment = Spectrum::constant(0.2);
        Scene scene(std::move(d));
        CameraDesc camDesc = lookAt(Vec3(), Vec3(0, 0, -1), Vec3(0, 1, 0), 2.5);
        Camera camera(camDesc, 24, 24, 0.0);
        AovSet aovs = AovSet::parse("alpha,depth,normal,object,doppler,time");
        Film film(24, 24, aovs);
        RenderSettings s;
        s.spp = 8;
        Model model(scene, ModelSettings{}, viewOf(camera));
        RenderStats st = render(scene, model, camera, s, film);
        EXPECT_EQ(st.nonFiniteSamples, 0u);
        for (const auto& ch : {film.xyz(), film.alpha(), film.depth(), film.normal(0), film.doppler(), film.time()})
            for (float v : ch) ASSERT_TRUE(std::isfinite(v));
    }
}

// AOVs of a plane approaching head-on: doppler.D = √((1+β)/(1−β)); time.T = t_c − s with the
// look-back s solving −s = z0 + β(t_c − s) for the plane z(t) = z0 + β t.
TEST(Relativity, DopplerAndTimeAovsOfApproachingPlane) {
    for (double b : {0.5, 0.9}) {
        Scene scene(emitterPlane(Spectrum::constant(1), Vec3(0, 0, b), -5));
        FirstHit first;
        traceRay(scene, {0.0, Vec3()}, Vec3(0, 0, -1), {550}, 1, &first);
        EXPECT_NEAR(first.doppler, std::sqrt((1 + b) / (1 - b)), 1e-9);
        double s = 5 / (1 - b);
        EXPECT_NEAR(first.depth, s, 1e-5 * s);
        EXPECT_NEAR(first.time, -s, 1e-5 * s);
    }
}

// Next-event estimation (light sampled in the emitter's rest frame, pdf converted with dΩ ν²,
// radiance with L λ⁵, shadow ray along the light cone) against BSDF sampling alone, which
// finds emitters only by hitting them: two independent estimators of one integral must agree,
// for moving emitters, moving receivers, both, and the sky seen from a moving body.
TEST(Relativity, LightSamplingAgreesWithBsdfSamplingUnderMotion) {
    struct Case { Vec3 floorBeta, lampBeta; bool sky; const char* what; };
    for (const Case& c : {Case{{}, {0.5, 0, 0}, false, "moving lamp"},
                          Case{{0.4, 0.3, 0}, {}, false, "moving floor"},
                          Case{{-0.5, 0, 0}, {0, 0.6, 0}, true, "both, and sky"},
                          Case{{0.7, 0, 0}, {}, true, "sky only"}}) {
        SceneDesc d;
        d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.7));
        d.materials.push_back(emitterMaterial(Spectrum::blackbody(5500, 3.0)));
        MeshDesc floor = rectangleZ(-500, 500, -500, 500, 0, true, 0);
        floor.velocity = c.floorBeta;
        d.meshes.push_back(floor);
        if (std::string(c.what) != "sky only") {
            MeshDesc lamp = rectangleZ(-2, 2, -2, 2, 1, false, 1);
            lamp.pivot = Vec3(0, 0, 1);
            lamp.velocity = c.lampBeta;
            d.meshes.push_back(lamp);
        }
        if (c.sky) {
            d.hasEnvironment = true;
            d.environment = Spectrum::constant(0.5);
        }
        CameraDesc cam = lookAt(Vec3(0, -0.3, 0.5), Vec3(0, 0, 0), Vec3(0, 1, 0), 0.05);
        auto mean = [&](bool nee) { return renderScene(d, cam, 4, 4, 4096, 1, 7, nee).meanY(); };
        double withNee = mean(true), bsdfOnly = mean(false);
        EXPECT_GT(withNee, 0.01) << c.what;
        EXPECT_NEAR(withNee, bsdfOnly, 0.02 * bsdfOnly) << c.what;
    }
}

// The spectral film of an approaching blackbody, bin by bin: D⁵ B(Dλ, T) (physics.md 4.3, 4.5),
// each bin the average over its STEP nm computed here by a fine sum of Planck's law; the bins
// at the ends of 360..830 nm are clipped to it. With stratified wavelengths a bin holding N
// samples is off by the partial strata at its edges, O(1/N): N is small where the visible pdf
// is (the red end), so each bin's tolerance is 4/N + 0.2 %.
TEST(Relativity, SpectralChannelsOfAnApproachingBlackbody) {
    const double T = 3000, b = 0.5, D = std::sqrt((1 + b) / (1 - b));
    const double peak = planck(2.897771955e6 / T, T);
    Scene scene(emitterPlane(Spectrum::blackbody(T), Vec3(0, 0, b), -5));
    CameraDesc cam = lookAt(Vec3(), Vec3(0, 0, -1), Vec3(0, 1, 0), 0.002);
    Camera camera(cam, 2, 2, 0.0);
    Model model(scene, ModelSettings{}, viewOf(camera));
    SpectralBins bins = SpectralBins::parse("--spectral", "360:830:10");
    ASSERT_EQ(bins.count(), 48);
    Film film(2, 2, AovSet{}, bins);
    RenderSettings s;
    s.spp = 4096;
    s.integrator.maxDepth = 1;
    render(scene, model, camera, s, film);
    for (int k = 0; k < bins.count(); ++k) {
        double lo = bins.lo(k), hi = bins.hi(k), expected = 0, mass = 0;
        const int steps = 2000;
        for (int i = 0; i < steps; ++i) {
            double l = lo + (hi - lo) * (i + 0.5) / steps;
            expected += std::pow(D, 5) * planck(D * l, T) / peak / steps;
            mass += SampledWavelengths::visiblePdf(l) * (hi - lo) / steps;
        }
        double samples = 4.0 * s.spp * s.wavelengths * mass;
        std::vector<float> v = film.spectral(k);
        double mean = (v[0] + v[1] + v[2] + v[3]) / 4;
        EXPECT_NEAR(mean, expected, (4 / samples + 0.002) * expected)
            << "bin " << bins.centre(k) << " nm, " << samples << " samples";
    }
}

// "anchor": "apparent": the camera sees the body's pivot where it was authored. A small sphere
// authored at q moving at 0.6 c across the view: the centroid of its pixels is the projection
// of q (a circle's image under aberration is a circle whose centre moves off the centre's
// image only at second order in its angular radius, here 0.02 px); anchored at t = 0 it is
// seen β·|q| away.
TEST(Relativity, ApparentAnchorShowsThePivotWhereItWasAuthored) {
    const int w = 96;
    const Vec3 q(0.5, -0.3, -10), beta(0.6, 0, 0.2);
    const CameraDesc cam = lookAt(Vec3(), Vec3(0, 0, -10), Vec3(0, 1, 0), 0.3);
    auto centroid = [&](Anchor anchor) {
        SceneDesc d;
        d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.5));
        MeshDesc sphere = uvSphere(q, 0.1, 64, 32, true);
        sphere.velocity = beta;
        sphere.anchor = anchor;
        d.meshes.push_back(sphere);
        CameraDesc exposed = cam;
        resolveApparentAnchors(d, exposed, 0.0);
        Rendered r = renderScene(std::move(d), cam, w, w, 16, 1);
        double sx = 0, sy = 0, sa = 0;
        for (int y = 0; y < w; ++y)
            for (int x = 0; x < w; ++x) {
                double a = r.alpha[size_t(y) * w + x];
                sx += a * (x + 0.5);
                sy += a * (y + 0.5);
                sa += a;
            }
        return std::array<double, 3>{sx / sa, sy / sa, sa};
    };
    // The projection of q: raster coordinates of the direction q in this pinhole camera.
    double halfH = std::tan(0.3 / 2), halfW = halfH;  // square image
    Vec3 f = normalize(Vec3(0, 0, -10)), right = normalize(cross(f, Vec3(0, 1, 0))), up = cross(right, f);
    double sx = dot(q, right) / dot(q, f), sy = dot(q, up) / dot(q, f);
    double px = (sx / halfW + 1) * 0.5 * w, py = (1 - sy / halfH) * 0.5 * w;
    auto seen = centroid(Anchor::Apparent);
    ASSERT_GT(seen[2], 20);
    EXPECT_NEAR(seen[0], px, 0.5);
    EXPECT_NEAR(seen[1], py, 0.5);
    auto t0 = centroid(Anchor::T0);  // seen 6 m off: out of the 3 m wide view
    EXPECT_TRUE(t0[2] == 0 || std::abs(t0[0] - px) > 10) << t0[0] << " " << t0[2];
}

// A shadow ray to a sampled point of an emitter sees every blocker before it: a lamp 10 m above
// a floor behind an opaque black cover 5 mm in front of it lights nothing, at rest and moving
// with its cover (a shortened ray that skips the last 0.1 % of the distance, 10 mm, leaked
// through). Without the cover the same lamp lights the floor, so the zero is the cover's.
TEST(Relativity, ShadowRaysSeeABlockerJustInFrontOfTheLamp) {
    for (const Vec3& beta : {Vec3(), Vec3(0.5, 0, 0), Vec3(0, 0.3, 0.4)})
        for (bool cover : {true, false}) {
            SceneDesc d;
            d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.8));
            d.materials.push_back(emitterMaterial(Spectrum::constant(1.0)));
            d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.0));
            d.meshes.push_back(rectangleZ(-50, 50, -50, 50, 0, true, 0));
            MeshDesc lamp = rectangleZ(-0.5, 0.5, -0.5, 0.5, 10, false, 1);
            MeshDesc glass = rectangleZ(-1, 1, -1, 1, 9.995, false, 2);
            for (MeshDesc* m : {&lamp, &glass}) {
                m->pivot = Vec3(0, 0, 10);
                m->velocity = beta;
            }
            d.meshes.push_back(lamp);
            if (cover) d.meshes.push_back(glass);
            CameraDesc cam = lookAt(Vec3(0, -3, 5), Vec3(0, 0, 0), Vec3(0, 1, 0), 0.8);
            Rendered r = renderScene(std::move(d), cam, 8, 8, 16, 2);
            double sum = 0;
            for (float v : r.xyz) sum += v;
            if (cover) EXPECT_EQ(sum, 0.0) << "beta " << beta.x << "," << beta.y << "," << beta.z;
            else EXPECT_GT(sum, 1e-4) << "beta " << beta.x << "," << beta.y << "," << beta.z;
        }
}

// Next-event estimation picks a moving emitter by the luminance it delivers where it is
// received: half by rest power, half by power × D³ Y(D)/Y(1), with D = ν_receiver/ν_emitter
// towards the emitter's centre and Y(D) = ∫ Le(D λ) ȳ(λ) dλ (core/lights.h). A 3000 K lamp
// moving at β along x, seen from far ahead on its line of motion, has D = √((1+β)/(1−β)) (the
// longitudinal Doppler factor); from far behind, its inverse; Y(D) is Planck's law summed here
// on 0.1 nm. A static point lamp shares the choice. The probabilities sum to 1, sample() reports
// what probability() says, and a scene whose lamps rest picks by rest power alone.
TEST(Relativity, LightChoiceFollowsDopplerBeaming) {
    const double b = 0.8, Dahead = std::sqrt((1 + b) / (1 - b)), T = 3000;
    const double peak = planck(2.897771955e6 / T, T);
    auto Y = [&](double D) {
        double sum = 0;
        for (double l = 360.05; l < 830; l += 0.1) sum += planck(D * l, T) / peak * cie::yBar(l) * 0.1;
        return sum;
    };
    SceneDesc d;
    d.materials.push_back(emitterMaterial(Spectrum::blackbody(T)));
    MeshDesc lamp = rectangleZ(-0.01, 0.01, -0.01, 0.01, 0, true, 0);
    lamp.velocity = Vec3(b, 0, 0);
    d.meshes.push_back(lamp);
    LightDesc point;
    point.position = Vec3(0, 5, 0);
    point.spectrum = Spectrum::constant(1.0);
    d.lights.push_back(point);
    Scene scene(d);
    ASSERT_EQ(scene.lights().size(), 3u);  // the point lamp, the quad's two triangles
    double pw = 0, pe = 0;
    for (size_t i = 0; i < scene.lights().size(); ++i)
        (scene.lights()[i].type == LightType::Triangle ? pe : pw) += scene.lightPowers()[i];
    LightSampler sampler(scene, true);
    const Boost atRest;
    for (double side : {1.0, -1.0}) {
        // Far along the line of motion, at the time it sees the lamp's centre there.
        const double x = side * 1e6;
        const LightSampler::AtReceiver r = sampler.at({{0.0, Vec3(x, 0, 0)}, &atRest});
        const double D = side > 0 ? Dahead : 1 / Dahead;
        const double shifted = pe * D * D * D * Y(D) / Y(1);
        const double expected = 0.5 * pe / (pe + pw) + 0.5 * shifted / (shifted + pw);
        double lampProbability = 0, total = 0;
        for (size_t i = 0; i < scene.lights().size(); ++i) {
            double p = sampler.probability(i, r);
            total += p;
            if (scene.lights()[i].type == LightType::Triangle) lampProbability += p;
        }
        EXPECT_NEAR(total, 1.0, 1e-12);
        // The power is tabulated in steps of 2^(1/8) in D and interpolated: 1 %.
        EXPECT_NEAR(lampProbability, expected, 0.01 * expected) << (side > 0 ? "ahead" : "behind");
        for (double u : {0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 0.999999}) {
            LightSampler::Choice c = sampler.sample(u, r);
            EXPECT_DOUBLE_EQ(c.probability, sampler.probability(c.light, r)) << u;
        }
    }
    d.meshes[0].velocity = Vec3();
    Scene still(d);
    LightSampler restPower(still, true);
    const Boost moving(Vec3(0.5, 0, 0));
    const LightSampler::AtReceiver r = restPower.at({{3.0, Vec3(7, 1, 2)}, &moving});
    for (size_t i = 0; i < still.lights().size(); ++i) {
        double expected = still.lightPowers()[i] / (pe + pw);
        EXPECT_NEAR(restPower.probability(i, r), expected, 1e-9 * expected);  // CDF differences
    }
}

// An emitter dark at rest — a band at 900–1400 nm, nothing in the visible — descending on a
// floor at β = 0.6 arrives blue-shifted by up to D = 2 into the visible. Next-event estimation
// must still choose it where it arrives shifted (core/lights.h: its power at D, with nothing at
// rest), and then agree with BSDF sampling alone, which finds it by hitting it.
TEST(Relativity, LightSamplingFindsAnEmitterDarkAtRest) {
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.7));
    d.materials.push_back(emitterMaterial(Spectrum::table({850, 900, 1400, 1450}, {0, 1, 1, 0},
                                                          SpectrumRole::Emission, "infrared")));
    d.meshes.push_back(rectangleZ(-500, 500, -500, 500, 0, true, 0));
    MeshDesc lamp = rectangleZ(-2, 2, -2, 2, 1, false, 1);
    lamp.pivot = Vec3(0, 0, 1);
    lamp.velocity = Vec3(0, 0, -0.6);
    d.meshes.push_back(lamp);
    Scene scene(d);
    double restPower = 0;
    for (double p : scene.lightPowers()) restPower += p;
    ASSERT_EQ(restPower, 0.0);
    // Chosen below it, where it arrives shifted (the floor under the camera, seen at t ≈ −0.6).
    LightSampler lights(scene, true);
    const Boost atRest;
    const LightSampler::AtReceiver below = lights.at({{-0.6, Vec3(0, 0, 0)}, &atRest});
    double chosen = 0;
    for (size_t i = 0; i < scene.lights().size(); ++i) chosen += lights.probability(i, below);
    EXPECT_NEAR(chosen, 1.0, 1e-12);
    CameraDesc cam = lookAt(Vec3(0, -0.3, 0.5), Vec3(0, 0, 0), Vec3(0, 1, 0), 0.05);
    auto mean = [&](bool nee) { return renderScene(d, cam, 4, 4, 4096, 1, 7, nee).meanY(); };
    double withNee = mean(true), bsdfOnly = mean(false);
    EXPECT_GT(bsdfOnly, 1e-4);
    EXPECT_NEAR(withNee, bsdfOnly, 0.02 * bsdfOnly);
}
