// The paper's model (physics.md 5) against values computed by hand from its equations, where
// it agrees with exact relativity, and how snapshot fusion converges and fails.
#include <gtest/gtest.h>

#include <cmath>

#include "core/intersect.h"
#include "core/sfarti2009.h"
#include "fixtures.h"

using namespace terrell;
using namespace terrell::test;

namespace {

const std::vector<double> kLambdas = {400, 450, 500, 550, 600, 650, 700};

IntegratorSettings settingsFor(const char* model, int maxDepth = 8) {
    IntegratorSettings s;
    s.maxDepth = maxDepth;
    s.model = ModelSettings::named(model);
    return s;
}

std::vector<double> traceModel(const Scene& scene, const IntegratorSettings& s, const Vec3& look,
                               const std::vector<double>& lambdas, FirstHit* first = nullptr) {
    PathIntegrator integrator(scene, s, 0.0);
    std::vector<double> out;
    for (double l : lambdas) {
        Sampler sampler(0, 0, 0);
        SampledWavelengths one = SampledWavelengths::sampleUniform(0.0, 1, l, l + 1);
        PathSample ps = integrator.trace({{0, Vec3()}, look}, one, sampler);
        out.push_back(ps.radiance[0]);
        if (first) *first = ps.first;
    }
    return out;
}

SceneDesc mirrorBeforeSource(const Vec3& beta, const Spectrum& src) {
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Mirror, 1.0));
    d.materials.push_back(emitterMaterial(src));
    MeshDesc mirror = rectangleZ(-2000, 2000, -2000, 2000, -5, true, 0);
    mirror.pivot = Vec3(0, 0, -5);
    mirror.velocity = beta;
    d.meshes.push_back(mirror);
    d.meshes.push_back(rectangleZ(-2000, 2000, -2000, 2000, 1, false, 1));
    return d;
}

}  // namespace

// (3.3), (4.2): under sfarti2009 a moving mirror reflects the source unshifted, unscaled —
// even head-on, where exact relativity gives R = (1+β)/(1−β).
TEST(Models, PaperMirrorIsNeverShifted) {
    Spectrum src = Spectrum::blackbody(3500);
    for (double b : {0.5, -0.5, 0.9}) {
        SceneDesc d = mirrorBeforeSource(Vec3(0, 0, b), src);
        Scene scene(d, GeometryModel::Snapshot);
        std::vector<double> L = traceModel(scene, settingsFor("sfarti2009"), Vec3(0, 0, -1), kLambdas);
        for (size_t i = 0; i < kLambdas.size(); ++i)
            EXPECT_NEAR(L[i], src(kLambdas[i]), 1e-9 * src(kLambdas[i])) << "beta " << b;
    }
}

// Where the paper's assumption holds — a mirror moving in its own plane — both models give
// exactly the same image of the source.
TEST(Models, ModelsAgreeForMirrorMovingInItsPlane) {
    Spectrum src = Spectrum::blackbody(5000);
    for (Vec3 look : {Vec3(0, 0, -1), normalize(Vec3(0.3, 0.2, -1))}) {
        SceneDesc d = mirrorBeforeSource(Vec3(0.8, 0, 0), src);
        Scene exact(d, GeometryModel::Exact), paper(d, GeometryModel::Snapshot);
        std::vector<double> a = traceModel(exact, settingsFor("lorentz"), look, kLambdas);
        std::vector<double> b = traceModel(paper, settingsFor("sfarti2009"), look, kLambdas);
        for (size_t i = 0; i < kLambdas.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-9 * a[i]);
    }
}

// (3.6)-(3.8), (4.1): an emitter is shifted by D_p = γ(1 + β cos ψ), ψ between β and the
// direction to the receiver, with one power of D_p on the radiance: L(λ) = D_p Le(D_p λ).
TEST(Models, PaperEmitterShiftedByDpWithOnePower) {
    const double T = 5000, peak = planck(2.897771955e6 / T, T);
    for (Vec3 beta : {Vec3(0, 0, 0.6), Vec3(0, 0, -0.6), Vec3(0.8, 0, 0)}) {
        SceneDesc d;
        d.materials.push_back(emitterMaterial(Spectrum::blackbody(T)));
        MeshDesc plane = rectangleZ(-2000, 2000, -2000, 2000, -5, true, 0);
        plane.pivot = Vec3(0, 0, -5);
        plane.velocity = beta;
        d.meshes.push_back(plane);
        Scene scene(std::move(d), GeometryModel::Snapshot);
        // Receiver direction from the surface: +z (the camera looks along −z).
        double g = 1 / std::sqrt(1 - dot(beta, beta));
        double Dp = g * (1 + beta.z);
        FirstHit first;
        std::vector<double> L = traceModel(scene, settingsFor("sfarti2009"), Vec3(0, 0, -1), kLambdas, &first);
        EXPECT_NEAR(first.doppler, Dp, 1e-12);
        for (size_t i = 0; i < kLambdas.size(); ++i) {
            double expected = Dp * planck(Dp * kLambdas[i], T) / peak;
            EXPECT_NEAR(L[i], expected, 1e-9 * expected) << "beta " << beta.x << "," << beta.z;
        }
    }
    // (3.8) at ψ = 90°: the paper's blue shift γ, where exact relativity has the red shift 1/γ.
    double g = 1 / std::sqrt(1 - 0.64);
    EXPECT_NEAR(sfarti2009::dopplerFactorPaper(Vec3(0.8, 0, 0), Vec3(0, 0, 1)), g, 1e-12);
    EXPECT_NEAR(dopplerFactor(Vec3(0.8, 0, 0), Vec3(0, 0, -1)), 1 / g, 1e-12);
}

// A diffuse plane moving in its own plane under a static point light: the paper multiplies the
// reflected radiance by D_p (the incident leg unshifted), exact relativity by ρ_L²/ρ_C⁵.
TEST(Models, PaperDiffuseBounceScalesByDp) {
    const double albedo = 0.6, I = 5.0;
    const Vec3 light(0.5, -0.3, 2.0), eye(0.2, -3, 2.5), target(1.5, 0.7, 0);
    Vec3 dC = normalize(target - eye);
    for (Vec3 beta : {Vec3(0.5, 0, 0), Vec3(-0.8, 0, 0), Vec3(0.3, 0.6, 0)}) {
        auto radiance = [&](const Vec3& v, const char* model) {
            IntegratorSettings s = settingsFor(model, 1);
            Scene scene(planeUnderPointLight(v, albedo, I, light), s.model.geometry);
            PathIntegrator integrator(scene, s, 0.0);
            Sampler sampler(0, 0, 0);
            SampledWavelengths one = SampledWavelengths::sampleUniform(0.0, 1, 550, 551);
            return integrator.trace({{0, eye}, dC}, one, sampler).radiance[0];
        };
        double g = 1 / std::sqrt(1 - dot(beta, beta));
        double Dp = g * (1 + dot(beta, -dC));
        double ratio = radiance(beta, "sfarti2009") / radiance(Vec3(), "sfarti2009");
        EXPECT_NEAR(ratio, Dp, 2e-6 * Dp);
    }
}

namespace {

// Mean |α − α_ref| over the image for a sphere moving across the view, under snapshot
// geometry (Doppler off: geometry alone) against the exact light-cone silhouette.
struct SnapshotRun {
    double coverageError = 0;
    RenderStats stats;
};

// A sphere seen near q at t_c = 0; by default approaching the camera head-on.
SceneDesc movingSphere(const Vec3& beta = Vec3(0, 0, 0.8)) {
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.5));
    const Vec3 q(0, 0, -6);
    MeshDesc sphere = uvSphere(q - beta * (0 - length(q)), 1.5, 96, 48, true);
    sphere.velocity = beta;
    d.meshes.push_back(sphere);
    return d;
}

std::vector<float> alphaOf(const ModelSettings& model, RenderStats* stats = nullptr,
                           const Vec3& beta = Vec3(0, 0, 0.8)) {
    const int w = 48;
    Scene scene(movingSphere(beta), model.geometry);
    CameraDesc cam = lookAt(Vec3(), Vec3(0, 0, -1), Vec3(0, 1, 0), 0.9);
    Camera camera(cam, w, w, 0.0);
    AovSet aovs;
    aovs.alpha = true;
    Film film(w, w, aovs);
    RenderSettings s;
    s.spp = 16;
    s.integrator.maxDepth = 1;
    s.integrator.model = model;
    RenderStats st = render(scene, camera, s, film);
    if (stats) *stats = st;
    return film.alpha();
}

SnapshotRun snapshot(double delta, double epsilon, const std::vector<float>& reference,
                     const Vec3& beta = Vec3(0, 0, 0.8)) {
    ModelSettings m;
    m.geometry = GeometryModel::Snapshot;
    m.doppler = DopplerModel::None;
    m.sliceDt = delta;
    m.epsilon = epsilon;
    SnapshotRun r;
    std::vector<float> a = alphaOf(m, &r.stats, beta);
    for (size_t i = 0; i < a.size(); ++i) r.coverageError += std::abs(a[i] - reference[i]) / a.size();
    return r;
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
    std::vector<float> exact = alphaOf(ModelSettings{});
    double exactCoverage = 0;
    for (float a : exact) exactCoverage += a;
    auto coverage = [](const std::vector<float>& a) {
        double c = 0;
        for (float v : a) c += v;
        return c;
    };
    ModelSettings holes;
    holes.geometry = GeometryModel::Snapshot;
    holes.doppler = DopplerModel::None;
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

// The ablation geometries: galilean puts the body at its camera-time position uncontracted;
// contracted squeezes it by 1/γ along β. Their silhouettes' widths along β differ by γ.
TEST(Models, ContractedIsGalileanSqueezedByGamma) {
    auto width = [](GeometryModel g) {
        SceneDesc d;
        d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.5));
        MeshDesc sphere = uvSphere(Vec3(0, 0, -10), 2, 96, 48, true);
        sphere.velocity = Vec3(0.8, 0, 0);  // at t_c = 0 the pivot is at (0, 0, −10)
        d.meshes.push_back(sphere);
        Scene scene(std::move(d), g);
        ModelSettings m;
        m.geometry = g;
        VisibilityQuery q(scene, m, 0.0);
        // Scan the row through the centre with an orthographic probe: width in x.
        int hits = 0;
        for (int i = -3000; i <= 3000; ++i) {
            ConeHit h;
            if (q.intersect({{0, Vec3(i * 1e-3, 0, 0)}, Vec3(0, 0, -1), -1, {}, 0}, &h)) ++hits;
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
