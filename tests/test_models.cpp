// The model switches (physics.md 5): the paper's prescription against values computed by hand
// from its equations, where it agrees with exact relativity, how snapshot fusion converges and
// fails — and tables over all 4 × 3 combinations of --geometry and --doppler, with invariants
// every combination must keep.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/bvh_pool.h"
#include "core/sfarti2009.h"
#include "core/visibility.h"
#include "fixtures.h"

using namespace terrell;
using namespace terrell::test;

namespace {

const std::vector<double> kLambdas = {400, 450, 500, 550, 600, 650, 700};
const GeometryModel kGeometries[] = {GeometryModel::Exact, GeometryModel::Snapshot,
                                     GeometryModel::Contracted, GeometryModel::Galilean};
const DopplerModel kDopplers[] = {DopplerModel::Exact, DopplerModel::Paper, DopplerModel::None};

ModelSettings combination(GeometryModel g, DopplerModel d) {
    ModelSettings m;
    m.geometry = g;
    m.doppler = d;
    return m;
}

std::vector<ModelSettings> allCombinations() {
    std::vector<ModelSettings> all;
    for (GeometryModel g : kGeometries)
        for (DopplerModel d : kDopplers) all.push_back(combination(g, d));
    return all;
}

std::string label(const ModelSettings& m) {
    return std::string(name(m.geometry)) + " x " + name(m.doppler);
}

double gammaOf(const Vec3& beta) { return 1 / std::sqrt(1 - dot(beta, beta)); }

std::vector<double> traceModel(const Scene& scene, const ModelSettings& m, const Vec3& look,
                               const std::vector<double>& lambdas, FirstHit* first = nullptr,
                               const Vec3& eye = Vec3(), int maxDepth = 8) {
    return traceRay(scene, {0, eye}, look, lambdas, maxDepth, first, m);
}

SceneDesc mirrorBeforeSource(const Vec3& beta, const Spectrum& src, const Spectrum& reflectance) {
    SceneDesc d;
    MaterialDesc mirror = constantMaterial(BsdfKind::Mirror, 1.0);
    mirror.reflectance = reflectance;
    d.materials.push_back(mirror);
    d.materials.push_back(emitterMaterial(src));
    MeshDesc m = rectangleZ(-2000, 2000, -2000, 2000, -5, true, 0);
    m.pivot = Vec3(0, 0, -5);
    m.velocity = beta;
    d.meshes.push_back(m);
    d.meshes.push_back(rectangleZ(-2000, 2000, -2000, 2000, 1, false, 1));
    return d;
}

SceneDesc emitterPlane(const Spectrum& emission, const Vec3& beta) {
    SceneDesc d;
    d.materials.push_back(emitterMaterial(emission));
    MeshDesc plane = rectangleZ(-2000, 2000, -2000, 2000, -5, true, 0);
    plane.pivot = Vec3(0, 0, -5);
    plane.velocity = beta;
    d.meshes.push_back(plane);
    return d;
}

}  // namespace

// (3.3), (4.2): under sfarti2009 a moving mirror reflects the source unshifted, unscaled —
// even head-on, where exact relativity gives R = (1+β)/(1−β). A mirror whose reflectance varies
// with λ reflects at the arriving wavelengths, not at D_p λ: a specular bounce is unshifted.
TEST(Models, PaperMirrorIsNeverShifted) {
    Spectrum src = Spectrum::blackbody(3500);
    Spectrum reflectance = Spectrum::table({400, 700}, {0.2, 0.9}, SpectrumRole::Reflectance, "ramp");
    for (GeometryModel g : kGeometries)
        for (double b : {0.5, -0.5, 0.9}) {
            Scene scene(mirrorBeforeSource(Vec3(0, 0, b), src, reflectance));
            std::vector<double> L = traceModel(scene, combination(g, DopplerModel::Paper),
                                               Vec3(0, 0, -1), kLambdas);
            for (size_t i = 0; i < kLambdas.size(); ++i) {
                double expected = reflectance(kLambdas[i]) * src(kLambdas[i]);
                // Radiance is a float spectrum (physics.md, "Precision"): 1e-6, not 1e-9.
                EXPECT_NEAR(L[i], expected, 1e-6 * expected) << name(g) << " beta " << b;
            }
        }
}

// Where the paper's assumption holds — a mirror moving in its own plane — both models give
// exactly the same image of the source.
TEST(Models, ModelsAgreeForMirrorMovingInItsPlane) {
    Spectrum src = Spectrum::blackbody(5000);
    for (Vec3 look : {Vec3(0, 0, -1), normalize(Vec3(0.3, 0.2, -1))}) {
        Scene scene(mirrorBeforeSource(Vec3(0.8, 0, 0), src, Spectrum::constant(1.0)));
        std::vector<double> a = traceModel(scene, ModelSettings::named("lorentz"), look, kLambdas);
        std::vector<double> b = traceModel(scene, ModelSettings::named("sfarti2009"), look, kLambdas);
        for (size_t i = 0; i < kLambdas.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-6 * a[i]);  // float
    }
}

// An emitter seen directly, under every combination: its colour and radiance follow the Doppler
// rule whatever the geometry. exact: D = 1/(γ(1 + β·d)) (physics.md 4.2), L = D⁵ Le(Dλ);
// paper: D_p = γ(1 + β cos ψ), ψ the world-frame angle between β and the direction from the
// surface to the camera, −d (physics.md 5), L = D_p Le(D_p λ); none: L = Le(λ). The emitter is
// a plane moving in its own plane, which every geometry places where the exact one does.
TEST(Models, EmitterSeenDirectlyFollowsTheDopplerRuleUnderEveryGeometry) {
    const double T = 5000, peak = planck(2.897771955e6 / T, T);
    for (const ModelSettings& m : allCombinations())
        for (Vec3 beta : {Vec3(0.8, 0, 0), Vec3(-0.6, 0.5, 0)})
            for (Vec3 look : {Vec3(0, 0, -1), normalize(Vec3(0.4, -0.2, -1))}) {
                Scene scene(emitterPlane(Spectrum::blackbody(T), beta));
                double g = gammaOf(beta), D = 1;
                int power = 0;
                if (m.doppler == DopplerModel::Exact) {
                    D = 1 / (g * (1 + dot(beta, look)));
                    power = 5;
                } else if (m.doppler == DopplerModel::Paper) {
                    D = g * (1 + dot(beta, -look));
                    power = 1;
                }
                FirstHit first;
                std::vector<double> L = traceModel(scene, m, look, kLambdas, &first);
                EXPECT_NEAR(first.doppler, D, 1e-9) << label(m);
                for (size_t i = 0; i < kLambdas.size(); ++i) {
                    double expected = std::pow(D, power) * planck(D * kLambdas[i], T) / peak;
                    // Float radiance (physics.md, "Precision"): 1e-6, not 1e-8.
                    EXPECT_NEAR(L[i], expected, 1e-6 * expected) << label(m) << " " << kLambdas[i];
                }
            }
    // (3.8) at ψ = 90°: the paper's blue shift γ, where exact relativity has the red shift 1/γ.
    double g = 1 / std::sqrt(1 - 0.64);
    EXPECT_NEAR(sfarti2009::dopplerFactorPaper(Vec3(0.8, 0, 0), Vec3(0, 0, 1)), g, 1e-12);
    EXPECT_NEAR(dopplerFactor(Vec3(0.8, 0, 0), Vec3(0, 0, -1)), 1 / g, 1e-12);
}

// A diffuse plane moving in its own plane under a static point light: the paper multiplies the
// reflected radiance by D_p with the world-frame ψ (the incident leg unshifted), under every
// geometry; `none` leaves it as at rest. The plane's normal is perpendicular to β, so the
// paper's normal (2.5) is the rest normal and the ratio is D_p alone.
TEST(Models, PaperDiffuseBounceScalesByDpUnderEveryGeometry) {
    const double albedo = 0.6, I = 5.0;
    const Vec3 light(0.5, -0.3, 2.0), eye(0.2, -3, 2.5), target(1.5, 0.7, 0);
    Vec3 dC = normalize(target - eye);
    for (GeometryModel geometry : kGeometries)
        for (DopplerModel doppler : {DopplerModel::Paper, DopplerModel::None})
            for (Vec3 beta : {Vec3(0.5, 0, 0), Vec3(-0.8, 0, 0), Vec3(0.3, 0.6, 0)}) {
                ModelSettings m = combination(geometry, doppler);
                auto radiance = [&](const Vec3& v) {
                    Scene scene(planeUnderPointLight(v, albedo, I, light));
                    return traceModel(scene, m, dC, {550}, nullptr, eye, 1)[0];
                };
                double Dp = doppler == DopplerModel::Paper ? gammaOf(beta) * (1 + dot(beta, -dC)) : 1;
                double ratio = radiance(beta) / radiance(Vec3());
                EXPECT_NEAR(ratio, Dp, 2e-6 * Dp) << label(m);
            }
}

// A planar mesh shaded from its face normal must shade exactly like the same mesh with the
// equal vertex normals, under every combination: the rest normal comes from the rest shape,
// whatever shape the geometry's BVH holds (a contracted BVH's face normal is the covector
// N⊥ + γN∥, from which (2.5) would give back the rest normal). The plane is tilted so that its
// normal has a component along β.
TEST(Models, FlatShadingEqualsExplicitNormalsUnderEveryCombination) {
    const Vec3 beta(0.7, 0, 0.2), n = normalize(Vec3(0.6, 0, 1));
    auto scene = [&](bool withNormals) {
        SceneDesc d;
        d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.7));
        Vec3 t1 = normalize(cross(n, Vec3(0, 1, 0))), t2 = cross(n, t1);
        Vec3 c(0, 0, -4);
        MeshDesc plane;
        plane.material = 0;
        plane.pivot = c;
        plane.velocity = beta;
        for (Vec3 p : {c - t1 * 50 - t2 * 50, c + t1 * 50 - t2 * 50, c + t1 * 50 + t2 * 50,
                       c - t1 * 50 + t2 * 50}) {
            plane.positions.insert(plane.positions.end(), {float(p.x), float(p.y), float(p.z)});
            if (withNormals) plane.normals.insert(plane.normals.end(), {float(n.x), float(n.y), float(n.z)});
        }
        plane.indices = dot(cross(t1, t2), n) > 0 ? std::vector<uint32_t>{0, 1, 2, 0, 2, 3}
                                                  : std::vector<uint32_t>{0, 2, 1, 0, 3, 2};
        d.meshes.push_back(plane);
        LightDesc l;
        l.position = Vec3(1, 2, 0);
        l.spectrum = Spectrum::constant(20);
        d.lights.push_back(l);
        return d;
    };
    Scene flat(scene(false)), smooth(scene(true));
    for (const ModelSettings& m : allCombinations())
        for (Vec3 look : {Vec3(0, 0, -1), normalize(Vec3(-0.3, 0.2, -1))}) {
            double a = traceModel(flat, m, look, {550}, nullptr, Vec3(), 1)[0];
            double b = traceModel(smooth, m, look, {550}, nullptr, Vec3(), 1)[0];
            EXPECT_GT(b, 0) << label(m);
            EXPECT_NEAR(a, b, 1e-6 * b) << label(m);
        }
}

// The paper shades a moving body in the world frame with (2.5)'s normal N⊥ + N∥/γ: a Lambertian
// plane tilted against β, seen where it is authored (galilean geometry at t_c = 0) under a
// static point light, against ρ/π · I (n'·l)/r² · D_p computed here.
TEST(Models, PaperShadesWithTheNormalOfEquation2_5) {
    const Vec3 beta(0.8, 0, 0), n = normalize(Vec3(1, 0, 1)), light(-1, 1.5, 2);
    const double albedo = 0.5, I = 7;
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, albedo));
    Vec3 t1 = normalize(cross(n, Vec3(0, 1, 0))), t2 = cross(n, t1), c(0, 0, -4);
    MeshDesc plane;
    plane.material = 0;
    plane.pivot = c;
    plane.velocity = beta;
    for (Vec3 p : {c - t1 * 50 - t2 * 50, c + t1 * 50 - t2 * 50, c + t1 * 50 + t2 * 50,
                   c - t1 * 50 + t2 * 50})
        plane.positions.insert(plane.positions.end(), {float(p.x), float(p.y), float(p.z)});
    plane.indices = dot(cross(t1, t2), n) > 0 ? std::vector<uint32_t>{0, 1, 2, 0, 2, 3}
                                              : std::vector<uint32_t>{0, 2, 1, 0, 3, 2};
    d.meshes.push_back(plane);
    LightDesc l;
    l.position = light;
    l.spectrum = Spectrum::constant(I);
    d.lights.push_back(l);
    Scene scene(std::move(d));
    double g = gammaOf(beta);
    for (Vec3 look : {Vec3(0, 0, -1), normalize(Vec3(0.2, -0.1, -1))}) {
        Vec3 x = look * (dot(c, n) / dot(look, n));  // the camera ray meets the authored plane
        Vec3 toLight = light - x;
        double r2 = lengthSquared(toLight);
        Vec3 par = Vec3(1, 0, 0) * n.x;
        Vec3 np = normalize((n - par) + par / g);  // (2.5), (2.6)
        double Dp = g * (1 + dot(beta, -look));
        double expected = albedo / kPi * I * dot(np, toLight / std::sqrt(r2)) / r2 * Dp;
        double L = traceModel(scene, combination(GeometryModel::Galilean, DopplerModel::Paper), look,
                              {550}, nullptr, Vec3(), 1)[0];
        EXPECT_NEAR(L, expected, 1e-6 * expected);
    }
}

// Nothing moves: every combination is the static renderer, bit for bit (no boost, no snapshot,
// no factor is applied to a group at rest).
TEST(Models, StaticSceneIsTheSameImageUnderEveryCombination) {
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.7));
    d.materials.push_back(emitterMaterial(Spectrum::blackbody(4000, 2.0)));
    d.meshes.push_back(uvSphere(Vec3(0, 0, 0), 1, 32, 16, true));
    d.meshes.push_back(uvSphere(Vec3(1.5, 1, 0.5), 0.3, 16, 8, true, 1));
    d.hasEnvironment = true;
    d.environment = Spectrum::constant(0.3);
    CameraDesc cam = lookAt(Vec3(0, 0, 4), Vec3(), Vec3(0, 1, 0), 0.9);
    std::vector<float> reference = renderScene(d, cam, 16, 16, 4).xyz;
    for (const ModelSettings& m : allCombinations()) {
        std::vector<float> xyz = renderScene(d, cam, 16, 16, 4, 8, 1, true, m).xyz;
        ASSERT_EQ(xyz.size(), reference.size());
        for (size_t i = 0; i < xyz.size(); ++i) ASSERT_EQ(xyz[i], reference[i]) << label(m);
    }
}

// Next-event estimation with MIS against BSDF sampling alone and against light sampling alone
// (--light-sampling mis, bsdf, light) — three estimators of one integral — under every
// combination: a lamp moving in its own plane and out of it, a moving receiver, both (with the
// sky), and the sky alone over a moving floor. Where the geometry cannot sample a moving lamp
// (everywhere but the light cone) light sampling leaves it to BSDF sampling with full weight,
// under `light` too, and all three must still agree.
TEST(Models, LightSamplingStrategiesAgreeUnderEveryCombination) {
    struct Case { Vec3 floorBeta, lampBeta; bool lamp, sky; int spp; const char* what; };
    // A receiver moving at |β| sees the static world's light beamed by up to ((1+β)/(1−β))^(5/2)
    // in its rest frame, a heavy tail for both estimators: the floors move at 0.3 and get more
    // samples, so that each case's standard error stays well inside the 2 % band.
    const Case cases[] = {{{}, {0.5, 0, 0}, true, false, 4096, "lamp moving in its plane"},
                          {{}, {0.2, 0, 0.4}, true, false, 4096, "lamp moving out of its plane"},
                          {{0.24, 0.18, 0}, {}, true, false, 8192, "moving floor"},
                          {{-0.3, 0, 0}, {0, 0.6, 0}, true, true, 8192, "both, and sky"},
                          {{0.3, 0, 0}, {}, false, true, 8192, "sky over a moving floor"}};
    for (const ModelSettings& m : allCombinations())
        for (const Case& c : cases) {
            SceneDesc d;
            d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.7));
            d.materials.push_back(emitterMaterial(Spectrum::blackbody(5500, 3.0)));
            MeshDesc floor = rectangleZ(-500, 500, -500, 500, 0, true, 0);
            floor.velocity = c.floorBeta;
            d.meshes.push_back(floor);
            if (c.lamp) {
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
            auto mean = [&](const char* strategy) {
                RenderSettings s;
                s.spp = c.spp;
                s.seed = 7;
                s.integrator.maxDepth = 1;
                s.integrator.lightSampling = LightSampling::named("test", strategy);
                return renderScene(d, cam, 4, 4, s, m).meanY();
            };
            double withNee = mean("mis"), bsdfOnly = mean("bsdf"), lightOnly = mean("light");
            EXPECT_GT(withNee, 0.01) << label(m) << ": " << c.what;
            EXPECT_NEAR(withNee, bsdfOnly, 0.02 * bsdfOnly) << label(m) << ": " << c.what;
            EXPECT_NEAR(lightOnly, bsdfOnly, 0.02 * bsdfOnly) << label(m) << ": " << c.what << ", light alone";
        }
}

// `--doppler none` is geometry alone: a huge emissive ceiling moving in its own plane lights a
// static floor exactly as at rest, under every geometry (each places an in-plane moving plane
// where it is at rest), with light sampling on.
TEST(Models, NoDopplerLightsLikeAtRestForALampMovingInItsPlane) {
    auto floorLight = [](const Vec3& beta, const ModelSettings& m) {
        SceneDesc d;
        d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.8));
        d.materials.push_back(emitterMaterial(Spectrum::constant(1.0)));
        d.meshes.push_back(rectangleZ(-500, 500, -500, 500, 0, true, 0));
        MeshDesc ceiling = rectangleZ(-500, 500, -500, 500, 1, false, 1);
        ceiling.pivot = Vec3(0, 0, 1);
        ceiling.velocity = beta;
        d.meshes.push_back(ceiling);
        CameraDesc cam = lookAt(Vec3(0, -0.2, 0.5), Vec3(0, 0, 0), Vec3(0, 1, 0), 0.2);
        return renderScene(d, cam, 8, 8, 512, 1, 3, true, m).meanY();
    };
    for (GeometryModel g : kGeometries) {
        ModelSettings m = combination(g, DopplerModel::None);
        double atRest = floorLight(Vec3(), m), moving = floorLight(Vec3(0.6, 0, 0), m);
        // A Lambertian floor of albedo 0.8 under a uniform emitter of radiance 1 filling the
        // hemisphere (to 0.1 % at 500 m): 0.8.
        EXPECT_NEAR(atRest, 0.8, 0.004) << name(g);
        EXPECT_NEAR(moving, atRest, 0.003 * atRest) << name(g);
    }
}

// A diffuse plane moving in its own plane under a static point light, with the paper's rule on
// the exact light-cone geometry: D_p with the world-frame ψ, not with the rest-frame direction.
// (The exact model's value, ρ_L²/ρ_C⁵, is tested in test_relativity.)
TEST(Models, PaperRuleOnExactGeometryUsesTheWorldFrameAngle) {
    const Vec3 light(0, 0, 3), eye(0, -4, 2);
    Vec3 dC = normalize(Vec3(0.5, 1.0, 0) - eye);
    const Vec3 beta(0, 0.8, 0);
    ModelSettings m = combination(GeometryModel::Exact, DopplerModel::Paper);
    auto radiance = [&](const Vec3& v) {
        Scene scene(planeUnderPointLight(v, 0.5, 10, light));
        return traceModel(scene, m, dC, {500}, nullptr, eye, 1)[0];
    };
    double expected = gammaOf(beta) * (1 + dot(beta, -dC));
    EXPECT_NEAR(radiance(beta) / radiance(Vec3()), expected, 2e-6 * expected);
}

namespace {

// Mean |α − α_ref| over the image for a sphere moving across the view, under snapshot
// geometry (Doppler off: geometry alone) against the exact light-cone silhouette.
struct SnapshotRun {
    double coverageError = 0;
    RenderStats stats;
};

// A sphere seen near q at t_c = 0; by default approaching the camera head-on.
SceneDesc movingSphere(const Vec3& beta = Vec3(0, 0, 0.8), const Vec3& q = Vec3(0, 0, -6)) {
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.5));
    MeshDesc sphere = uvSphere(q - beta * (0 - length(q)), 1.5, 96, 48, true);
    sphere.velocity = beta;
    d.meshes.push_back(sphere);
    return d;
}

std::vector<float> alphaOf(const ModelSettings& model, RenderStats* stats = nullptr,
                           const Vec3& beta = Vec3(0, 0, 0.8)) {
    const int w = 48;
    Scene scene(movingSphere(beta));
    CameraDesc cam = lookAt(Vec3(), Vec3(0, 0, -1), Vec3(0, 1, 0), 0.9);
    Camera camera(cam, w, w, 0.0);
    Model m(scene, model, viewOf(camera));
    AovSet aovs;
    aovs.alpha = true;
    Film film(w, w, aovs);
    RenderSettings s;
    s.spp = 16;
    s.integrator.maxDepth = 1;
    RenderStats st = render(scene, m, camera, s, film);
    if (stats) *stats = st;
    return film.alpha();
}

SnapshotRun snapshot(double delta, double epsilon, const std::vector<float>& reference,
                     const Vec3& beta = Vec3(0, 0, 0.8)) {
    ModelSettings m = combination(GeometryModel::Snapshot, DopplerModel::None);
    m.sliceDt = delta;
    m.epsilon = epsilon;
    SnapshotRun r;
    std::vector<float> a = alphaOf(m, &r.stats, beta);
    for (size_t i = 0; i < a.size(); ++i) r.coverageError += std::abs(a[i] - reference[i]) / a.size();
    return r;
}

double coverage(const std::vector<float>& alpha) {
    double c = 0;
    for (float v : alpha) c += v;
    return c;
}

}  // namespace

// With ε = δ/2 the snapshot windows tile the light path, each showing the body at a time at
// most δ/2 off its retarded time. Along a ray, f(j) = S_j − jδ steps by δ(S' − 1), S' the
// rate at which the hit's path length grows as the snapshot goes back in time; a window of
// width 2ε = δ is only certain to catch the zero of f when |S' − 1| ≤ 1. A body approaching
// the camera has 0 < S' < 1 everywhere: there the silhouette converges, at least linearly.
TEST(Models, SnapshotFusionConvergesToExactSilhouette) {
    std::vector<float> exact = alphaOf(ModelSettings{});
    double e1 = snapshot(0.4, 0.2, exact).coverageError;
    double e2 = snapshot(0.2, 0.1, exact).coverageError;
    double e3 = snapshot(0.1, 0.05, exact).coverageError;
    EXPECT_GT(e1, 0.0);
    EXPECT_LT(e2, 0.6 * e1) << e1 << " " << e2 << " " << e3;
    EXPECT_LT(e3, 0.6 * e2) << e1 << " " << e2 << " " << e3;
    EXPECT_LT(e3, 0.05);
}

// Too small an ε leaves gaps between the windows: whole parts go missing ("holes"); ε ≫ δ
// accepts a body from several snapshots at once ("motion blur", the smear the paper prefers).
// For the approaching sphere f steps by δ(1 − β) per snapshot, so the threshold is
// ε = δ(1 − β)/2 = 0.04 at δ = 0.4 (δ/2 for a body at rest, physics.md 5).
TEST(Models, SnapshotFusionHolesAndSmear) {
    double exactCoverage = coverage(alphaOf(ModelSettings{}));
    ModelSettings holes = combination(GeometryModel::Snapshot, DopplerModel::None);
    holes.sliceDt = 0.4;
    holes.epsilon = 0.01;
    RenderStats hs;
    std::vector<float> h = alphaOf(holes, &hs);
    EXPECT_LT(coverage(h), 0.6 * exactCoverage);
    EXPECT_GT(hs.lostPixels, 50u);

    ModelSettings tiled = holes;
    tiled.epsilon = 0.05;
    RenderStats ts;
    alphaOf(tiled, &ts);
    EXPECT_LT(ts.lostPixels, hs.lostPixels / 4);

    ModelSettings smear = holes;
    smear.epsilon = 2.0;
    RenderStats ss;
    std::vector<float> s = alphaOf(smear, &ss);
    EXPECT_GT(coverage(s), 1.2 * exactCoverage);
    EXPECT_GT(ss.smearedPixels, 100u);
    EXPECT_EQ(ts.smearedPixels < ss.smearedPixels, true);
}

// Snapshots must reach from the camera event, not from the world origin: a unit sphere 45 in
// front of a camera placed 40 from the origin (the body 5 from it) is seen by snapshot fusion
// as by the light cone.
TEST(Models, SnapshotReachIsMeasuredFromTheCamera) {
    const Vec3 beta(0.5, 0, 0), eye(0, 0, 40), q(0, 0, -5);
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.5));
    MeshDesc sphere = uvSphere(q - beta * (0 - length(q - eye)), 1.0, 64, 32, true);
    sphere.velocity = beta;
    d.meshes.push_back(sphere);
    CameraDesc cam = lookAt(eye, q, Vec3(0, 1, 0), 0.08);
    double exact = coverage(renderScene(d, cam, 32, 32, 4, 1).alpha);
    double fused = coverage(renderScene(d, cam, 32, 32, 4, 1, 1, true,
                                        ModelSettings::named("sfarti2009")).alpha);
    EXPECT_GT(exact, 100);
    EXPECT_NEAR(fused, exact, 0.1 * exact);
}

// The ablation geometries: galilean puts the body at its camera-time position uncontracted;
// contracted squeezes it by 1/γ along β. Their silhouettes' widths along β differ by γ.
TEST(Models, ContractedIsGalileanSqueezedByGamma) {
    auto width = [](GeometryModel g) {
        SceneDesc d;
        d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.5));
        MeshDesc sphere = uvSphere(Vec3(0, 0, -10), 2, 96, 48, true);
        sphere.velocity = Vec3(0.8, 0, 0);  // at t_c = 0 the pivot is at (0, 0, −10)
        d.meshes.push_back(sphere);
        Scene scene(std::move(d));
        ModelSettings m;
        m.geometry = g;
        std::unique_ptr<VisibilityStrategy> q = makeVisibility(scene, m, viewAt(Vec3()));
        // Scan the row through the centre with an orthographic probe: width in x.
        int hits = 0;
        for (int i = -3000; i <= 3000; ++i) {
            ConeHit h;
            if (q->intersect({{0, Vec3(i * 1e-3, 0, 0)}, Vec3(0, 0, -1), -1, {}, 0}, &h)) ++hits;
        }
        return hits * 1e-3;
    };
    double galilean = width(GeometryModel::Galilean), contracted = width(GeometryModel::Contracted);
    EXPECT_NEAR(galilean, 4.0, 0.01);
    EXPECT_NEAR(contracted, 4.0 * 0.6, 0.01);  // γ = 1/0.6
}

// Where a surface recedes as the snapshots go back in time (S' < 0, here the half of a sphere
// crossing the view that turns away from its motion), f jumps by more than δ per snapshot and
// ε = δ/2 misses a fixed share of those rays, whatever δ: holes that do not close as δ → 0.
// physics.md 5 places the onset of holes at ε < δ/2; this is where even ε = δ/2 fails.
TEST(Models, SnapshotFusionHolesPersistOnRecedingSurfaces) {
    const Vec3 across(0.8, 0, 0);
    std::vector<float> exact = alphaOf(ModelSettings{}, nullptr, across);
    SnapshotRun coarse = snapshot(0.2, 0.1, exact, across);
    SnapshotRun fine = snapshot(0.05, 0.025, exact, across);
    EXPECT_GT(coarse.stats.lostPixels, 40u);
    EXPECT_GT(fine.stats.lostPixels, coarse.stats.lostPixels / 2);
    EXPECT_GT(fine.coverageError, 0.5 * coarse.coverageError);
    // A wide enough window closes them: ε = δ(1 + β)/2 ≥ δ |S' − 1| / 2 on the sphere's face.
    SnapshotRun wide = snapshot(0.05, 0.05 * 1.8, exact, across);
    EXPECT_LT(wide.stats.lostPixels, fine.stats.lostPixels / 3);
}

// The share of pixels that lost their hit needs the exact model's hit on each camera ray; the
// snapshots' own BVHs give it (the contracted shape at t is the body's world slice at t), so
// building the snapshot model builds one BVH per velocity group and no rest-shape BVHs.
SceneDesc movingSphereOverFloor(double epsilon, ModelSettings* m) {
    SceneDesc d = movingSphere(Vec3(0.8, 0, 0));
    MeshDesc wall = uvSphere(Vec3(0, 0, -30), 10, 48, 24, true);  // a static group behind it
    d.meshes.push_back(wall);
    *m = combination(GeometryModel::Snapshot, DopplerModel::None);
    m->sliceDt = 0.4;
    m->epsilon = epsilon;
    return d;
}

TEST(Models, SnapshotModelBuildsOnlyItsOwnBvhs) {
    ModelSettings m;
    SceneDesc d = movingSphereOverFloor(0.01, &m);
    auto pool = std::make_shared<BvhPool>();
    Scene scene(std::move(d), 0, pool);
    ASSERT_EQ(scene.groups().size(), 2u);
    std::unique_ptr<VisibilityStrategy> q = makeVisibility(scene, m, viewAt(Vec3()));
    EXPECT_EQ(pool->built(), 2);
}

// A hole is a camera ray on which the exact model sees a moving body and no snapshot was
// accepted there: the same rays as the light cone's own answer, up to float rounding at the
// silhouettes (the rest and the contracted triangles are rounded apart).
TEST(Models, SnapshotHolesAreWhereTheExactModelSeesAMovingBody) {
    for (double epsilon : {0.01, 0.2}) {
        ModelSettings m;
        Scene scene(movingSphereOverFloor(epsilon, &m));
        std::unique_ptr<VisibilityStrategy> snap = makeVisibility(scene, m, viewAt(Vec3()));
        std::unique_ptr<VisibilityStrategy> exact = makeVisibility(scene, ModelSettings{}, viewAt(Vec3()));
        int lost = 0, expected = 0, differ = 0;
        const int n = 120;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                Vec3 dir = normalize(Vec3((i - n / 2) * 0.006, (j - n / 2) * 0.006, -1));
                WorldRay ray{{0, Vec3()}, dir, -1, {}, 0, {}};
                SnapshotCoverage c;
                ConeHit hs, he;
                bool found = snap->intersect(ray, &hs, std::numeric_limits<double>::infinity(), 0, &c);
                bool exactMoving = exact->intersect(ray, &he) && scene.groups()[he.group].isMoving();
                bool hole = exactMoving && (!found || !scene.groups()[hs.group].isMoving());
                lost += c.lost;
                expected += hole;
                differ += c.lost != hole;
            }
        if (epsilon < 0.1) {
            EXPECT_GT(expected, 200);
        }
        EXPECT_LE(differ, expected / 50 + 2) << epsilon << ": " << lost << " lost, " << expected << " expected";
    }
}

// β = 0.9999 (γ ≈ 70.7) head-on and across, under every combination: every channel finite.
TEST(Models, ExtremeSpeedIsFiniteUnderEveryCombination) {
    for (const ModelSettings& m : allCombinations())
        for (Vec3 beta : {Vec3(0, 0, 0.9999), Vec3(0.9999, 0, 0)}) {
            SceneDesc d;
            d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.8));
            d.materials.push_back(emitterMaterial(Spectrum::blackbody(5000)));
            MeshDesc body = uvSphere(Vec3(0, 0, -5), 1, 24, 12, true);
            body.velocity = beta;
            d.meshes.push_back(body);
            MeshDesc lamp = uvSphere(Vec3(1, 1, -4), 0.3, 12, 6, true, 1);
            lamp.velocity = beta;
            d.meshes.push_back(lamp);
            LightDesc l;
            l.position = Vec3(0, 3, 0);
            l.spectrum = Spectrum::constant(10);
            d.lights.push_back(l);
            d.hasEnvironment = true;
            d.environment = Spectrum::constant(0.2);
            CameraDesc cam = lookAt(Vec3(), Vec3(0, 0, -1), Vec3(0, 1, 0), 2.5);
            Rendered r = renderScene(d, cam, 12, 12, 2, 8, 1, true, m);
            for (float v : r.xyz) ASSERT_TRUE(std::isfinite(v)) << label(m);
        }
}
