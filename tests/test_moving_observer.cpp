// The moving observer (physics.md 10): the camera's frame change against closed forms, the
// camera moving through a scene against the scene moving the other way, and an isotropic
// blackbody sky seen as a blackbody of D·T in every pixel (the CMB dipole). Each expected value is
// worked out in the test.
#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.h"
#include "spectral/cie.h"

using namespace terrell;
using namespace terrell::test;

namespace {

double gammaOf(double b) { return 1 / std::sqrt(1 - b * b); }

void expectNear(const Vec3& a, const Vec3& b, double tol, const char* what) {
    EXPECT_NEAR(a.x, b.x, tol) << what;
    EXPECT_NEAR(a.y, b.y, tol) << what;
    EXPECT_NEAR(a.z, b.z, tol) << what;
}

// The centre ray of a camera at the origin looking along `forward` and moving at β.
CameraRay centreRay(const Vec3& forward, const Vec3& beta, bool perspective = true) {
    Vec3 up = std::abs(forward.y) < 0.9 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
    CameraDesc c = lookAt(Vec3(), forward, up, 0.5);
    c.perspective = perspective;
    c.velocity = beta;
    return Camera(c, 2, 2, 0.0).generateRay(1.0, 1.0);
}

}  // namespace

// Along the motion: no aberration, D = √((1+β)/(1−β)) ahead and its inverse behind. Across it in
// the camera's frame: D = 1/γ (red), the world look d′/γ − β. Across it in the world (the camera
// looking ahead of 90° by cos θ′ = β): D = γ (blue), the world look exactly transverse.
TEST(MovingObserver, CameraRayClosedForms) {
    for (double b : {0.1, 0.6, 0.9, 0.999}) {
        const double g = gammaOf(b);
        const Vec3 forward(0, 0, -1);
        CameraRay ahead = centreRay(forward, forward * b);
        expectNear(ahead.direction, forward, 1e-12, "ahead");
        EXPECT_NEAR(1 / ahead.rho, std::sqrt((1 + b) / (1 - b)), 1e-9 * std::sqrt((1 + b) / (1 - b)));
        CameraRay behind = centreRay(forward, forward * -b);
        EXPECT_NEAR(1 / behind.rho, std::sqrt((1 - b) / (1 + b)), 1e-12);

        const Vec3 beta(b, 0, 0);
        CameraRay across = centreRay(forward, beta);
        EXPECT_NEAR(1 / across.rho, 1 / g, 1e-12) << "90 degrees in the camera frame: red by 1/gamma";
        expectNear(across.direction, forward / g - beta, 1e-12, "aberrated backwards in the world");

        const Vec3 ahead90 = normalize(Vec3(b, 0, -std::sqrt(1 - b * b)));  // cos θ′ = β
        CameraRay skyAcross = centreRay(ahead90, beta);
        EXPECT_NEAR(1 / skyAcross.rho, g, 1e-9 * g) << "90 degrees in the world: blue by gamma";
        expectNear(skyAcross.direction, forward, 1e-9, "transverse in the world");
    }
}

// The exposure event is on the camera's world line, and an orthographic camera's image plane is
// simultaneous in its own frame: the ray through offset r′ along β starts γ β r′ later and γ r′
// further in the world.
TEST(MovingObserver, ExposureAndOrthographicImagePlane) {
    const Vec3 p0(1, 2, 3), beta(0.6, 0, 0);
    CameraDesc c = lookAt(p0, p0 + Vec3(0, 0, -1), Vec3(0, 1, 0), 0.5);
    c.velocity = beta;
    const double T = 2.5, g = gammaOf(0.6);
    Camera persp(c, 4, 4, T);
    expectNear(persp.exposure().x, p0 + beta * T, 1e-12, "exposure");
    EXPECT_EQ(persp.exposure().t, T);
    c.perspective = false;
    c.xmag = c.ymag = 2;
    Camera ortho(c, 4, 4, T);
    CameraRay edge = ortho.generateRay(4.0, 2.0);  // the right edge: r′ = 2 x̂ (4 x 4 image, ymag 2)
    EXPECT_NEAR(edge.origin.t, T + g * 0.6 * 2, 1e-12);
    expectNear(edge.origin.x, p0 + beta * T + Vec3(g * 2, 0, 0), 1e-12, "ortho offset");
    CameraRay middle = ortho.generateRay(2.0, 2.0);
    EXPECT_NEAR(middle.origin.t, T, 1e-12);
    EXPECT_NEAR(1 / middle.rho, 1 / g, 1e-12);  // forward is transverse to β
}

// A camera at rest is the world frame bit for bit: its rays are the plain pinhole's.
TEST(MovingObserver, CameraAtRestIsThePlainPinhole) {
    CameraDesc c = lookAt(Vec3(0.5, 1, 3), Vec3(0, 0, 0), Vec3(0, 1, 0), 0.7);
    Camera camera(c, 7, 5, 1.25);
    for (double px : {0.0, 1.3, 6.99})
        for (double py : {0.0, 2.7, 4.5}) {
            CameraRay r = camera.generateRay(px, py);
            double sx = (2.0 * px / 7 - 1.0) * std::tan(0.35) * 7 / 5;
            double sy = (1.0 - 2.0 * py / 5) * std::tan(0.35);
            Vec3 d = normalize(c.forward + c.right * sx + c.up * sy);
            EXPECT_EQ(r.rho, 1.0);
            EXPECT_DOUBLE_EQ(r.direction.x, d.x);
            EXPECT_DOUBLE_EQ(r.direction.y, d.y);
            EXPECT_DOUBLE_EQ(r.direction.z, d.z);
            EXPECT_EQ(r.origin.t, 1.25);
            EXPECT_EQ(r.origin.x.x, 0.5);
        }
}

// The first surface's AOVs are the camera's (physics.md 10.1): flying at β towards a wall at rest
// L away, looking ahead, the camera sees it at the look-back distance L in the world, which in its
// own frame is s′ = s/ρ = L γ (1 + β), with D = √((1+β)/(1−β)); the emission event is at t_c − L.
TEST(MovingObserver, DepthAndDopplerAovsAreTheCamerasOwn) {
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.5));
    d.meshes.push_back(rectangleZ(-1e4, 1e4, -1e4, 1e4, -7, true, 0));
    Scene scene(std::move(d));
    for (double b : {0.3, 0.9}) {
        CameraDesc c = lookAt(Vec3(), Vec3(0, 0, -1), Vec3(0, 1, 0), 0.5);
        c.velocity = Vec3(0, 0, -b);
        const double tc = 2.0, g = gammaOf(b);
        Camera camera(c, 2, 2, tc);
        Model model(scene, {}, viewOf(camera));
        PathIntegrator integrator(scene, model, IntegratorSettings{});
        SamplerKeys keys(0);
        Sampler sampler(keys, 0, 0, 0);
        SampledWavelengths l = SampledWavelengths::sampleUniform(0.0, 1, 550, 551);
        PathSample ps = integrator.trace(camera.generateRay(1.0, 1.0), l, sampler);
        ASSERT_TRUE(ps.first.hit);
        const double L = 7 - b * tc;  // the camera is at z = −β t_c at the exposure
        // (The hit is found on a float mesh: 10⁻⁶ of the distance.)
        EXPECT_NEAR(ps.first.depth, L * g * (1 + b), 1e-6 * L);
        EXPECT_NEAR(ps.first.doppler, std::sqrt((1 + b) / (1 - b)), 1e-12);
        EXPECT_NEAR(ps.first.time, tc - L, 1e-6 * L);
    }
}

namespace {

// An emissive blackbody sphere lighting a diffuse wall and a diffuse sphere, everything at rest
// in the world (pivots at the bodies' centres).
SceneDesc litRoom() {
    SceneDesc d;
    d.materials.push_back(emitterMaterial(Spectrum::blackbody(4500, 3.0)));
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.7));
    d.meshes.push_back(uvSphere(Vec3(0.8, 0.3, -5), 0.7, 24, 12, true, 0));
    d.meshes.push_back(uvSphere(Vec3(-0.9, -0.4, -6), 1.0, 24, 12, true, 1));
    MeshDesc wall = rectangleZ(-8, 8, -8, 8, -9, true, 1);
    wall.pivot = Vec3(0, 0, -9);
    d.meshes.push_back(wall);
    return d;
}

// The same events seen from a camera moving at β (physics.md 10.2): each body moves at −β, its
// pivot at camera time 0 contracted along β̂, X′ = X + (1/γ − 1)(β̂·X) β̂, its rest shape the same.
SceneDesc seenFromCameraFrame(SceneDesc d, const Vec3& beta) {
    const double g = gammaOf(length(beta));
    const Vec3 u = normalize(beta);
    for (MeshDesc& m : d.meshes) {
        const Vec3 X = m.pivot;
        moveBody(m, X + u * ((1 / g - 1) * dot(u, X)));
        m.velocity = -beta;
    }
    return d;
}

}  // namespace

// The camera moving at β through the room and the camera at rest with the room moving at −β: one
// physics, two frames, the same image. With BSDF sampling alone both draw the same random numbers
// along the same paths (the camera's ρ⁻⁵ rides in the throughput as a body's a⁻⁵ does, so Russian
// roulette decides alike) and agree to rounding — in fact bit for bit, since the camera's frame
// change and the body's are the same function of the same numbers. With MIS too: the room's one
// emitter is chosen with probability 1 whatever its beaming.
TEST(MovingObserver, CameraMovingEqualsSceneMovingTheOtherWay) {
    const int w = 24, h = 18;
    for (const Vec3& beta : {Vec3(0, 0, -0.5), Vec3(0.6, 0, 0), Vec3(0.2, -0.3, 0.4), Vec3(0.1, 0.1, -0.9)}) {
        CameraDesc moving = lookAt(Vec3(), Vec3(0, 0, -1), Vec3(0, 1, 0), 0.9);
        moving.velocity = beta;
        const CameraDesc still = lookAt(Vec3(), Vec3(0, 0, -1), Vec3(0, 1, 0), 0.9);
        Rendered a = renderScene(litRoom(), moving, w, h, 8, 6, 3, false);
        Rendered b = renderScene(seenFromCameraFrame(litRoom(), beta), still, w, h, 8, 6, 3, false);
        double largest = 0, peak = 0;
        for (size_t i = 0; i < a.xyz.size(); ++i) {
            peak = std::max(peak, double(std::abs(a.xyz[i])));
            largest = std::max(largest, double(std::abs(a.xyz[i] - b.xyz[i])) /
                                            std::max(1.0, double(std::abs(a.xyz[i]))));
        }
        EXPECT_GT(peak, 0.01) << "the image is not black";
        Rendered rest = renderScene(litRoom(), still, w, h, 8, 6, 3, false);
        EXPECT_GT(std::abs(a.meanY() / rest.meanY() - 1), 0.05) << "the motion shows";
        EXPECT_LT(largest, 1e-5) << "beta " << beta.x << "," << beta.y << "," << beta.z;
        std::printf("beta (%g, %g, %g): largest relative difference %.2e", beta.x, beta.y, beta.z, largest);

        Rendered am = renderScene(litRoom(), moving, w, h, 64, 6, 5, true);
        Rendered bm = renderScene(seenFromCameraFrame(litRoom(), beta), still, w, h, 64, 6, 5, true);
        EXPECT_NEAR(am.meanY() / bm.meanY(), 1.0, 0.03) << "MIS, beta " << beta.x << "," << beta.y << "," << beta.z;
        std::printf(", under MIS mean Y ratio %.4f\n", am.meanY() / bm.meanY());
    }
}

// A camera moving through a blackbody sky of temperature T sees in every direction a blackbody of
// T′ = D T, D = 1/(γ(1 − β cos θ′)), radiance included (physics.md 10.3). Each pixel's XYZ against
// ∫ B(λ, D T) x̄ȳz̄ dλ by 1 nm sums, D by hand from the camera-frame direction, averaged over an
// 8 × 8 grid of the pixel (the film's box filter).
TEST(MovingObserver, IsotropicBlackbodySkyIsABlackbodyOfDT) {
    const double T = 5500, peak = planck(2.897771955e6 / T, T);  // the spectrum is 1 at its peak
    const int w = 12, h = 8;
    const double yfov = 1.4;
    for (const Vec3& beta : {Vec3(0, 0, -0.3), Vec3(0.5, 0.2, 0), Vec3(0, 0, 0.9)}) {
        SceneDesc d;
        d.hasEnvironment = true;
        d.environment = Spectrum::blackbody(T);
        CameraDesc cam = lookAt(Vec3(), Vec3(0, 0, -1), Vec3(0, 1, 0), yfov);
        cam.velocity = beta;
        RenderSettings s;
        s.spp = 1024;
        s.wavelengths = 4;
        Rendered r = renderScene(d, cam, w, h, s);

        double ybarSum = 0;
        for (int nm = 360; nm <= 830; ++nm) ybarSum += cie::yBar(nm);
        const double g = gammaOf(length(beta));
        const double halfH = std::tan(0.5 * yfov), halfW = halfH * w / h;
        double worst = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                double X = 0, Y = 0, Z = 0;
                for (int j = 0; j < 8; ++j)
                    for (int i = 0; i < 8; ++i) {
                        double sx = (2.0 * (x + (i + 0.5) / 8) / w - 1) * halfW;
                        double sy = (1 - 2.0 * (y + (j + 0.5) / 8) / h) * halfH;
                        Vec3 look = normalize(Vec3(sx, sy, -1));
                        double D = 1 / (g * (1 - dot(beta, look)));
                        for (int nm = 360; nm <= 830; ++nm) {
                            double b = planck(nm, D * T) / peak / 64;
                            X += b * cie::xBar(nm);
                            Y += b * cie::yBar(nm);
                            Z += b * cie::zBar(nm);
                        }
                    }
                X /= ybarSum, Y /= ybarSum, Z /= ybarSum;
                const float* p = &r.xyz[3 * (size_t(y) * w + x)];
                worst = std::max(worst, std::abs(p[1] / Y - 1));
                EXPECT_NEAR(p[1] / Y, 1.0, 0.01) << "pixel " << x << "," << y;
                EXPECT_NEAR(p[0] / (p[0] + p[1] + p[2]), X / (X + Y + Z), 0.002) << "pixel " << x << "," << y;
                EXPECT_NEAR(p[1] / (p[0] + p[1] + p[2]), Y / (X + Y + Z), 0.002) << "pixel " << x << "," << y;
            }
        std::printf("beta (%g, %g, %g): largest |Y/expected - 1| %.2e\n", beta.x, beta.y, beta.z, worst);
    }
}
