// core/motion_tolerance: when a velocity group may be rendered at rest, against the bounds
// worked out by hand, and what a render of such a group looks like.
#include <gtest/gtest.h>

#include <cmath>

#include "core/motion_tolerance.h"
#include "fixtures.h"

using namespace terrell;
using namespace terrell::test;

// A unit sphere 10 in front of the camera at t_c = 0, moving at β along x. By hand:
// radiance D⁵ − 1 with D = √((1+β)/(1−β)); the look-back distances to it are 9..11, so the
// displacement is β·11 + (1 − 1/γ)·1, over the nearest distance 9.
TEST(MotionTolerance, EffectBoundsByHand) {
    const ViewRange view{Vec3(), 0, 0, 0};
    for (double b : {1e-6, 1e-3, 0.5}) {
        MotionEffect e = motionEffect(Vec3(b, 0, 0), Vec3(0, 0, -10), 1, view);
        double D = std::sqrt((1 + b) / (1 - b)), g = 1 / std::sqrt(1 - b * b);
        EXPECT_NEAR(e.radiance, std::pow(D, 5) - 1, 1e-9 * (std::pow(D, 5) - 1));
        double angle = (b * 11 + (1 - 1 / g)) / 9;
        EXPECT_NEAR(e.angle, angle, 1e-9 * angle);
    }
    // Camera times shift the lag: at t_c = 30 the body was seen 19..21 after its t = 0 place.
    MotionEffect late = motionEffect(Vec3(1e-3, 0, 0), Vec3(0, 0, -10), 1, ViewRange{Vec3(), 0, 30, 30});
    EXPECT_NEAR(late.angle, (1e-3 * 21 + (1 - std::sqrt(1 - 1e-6))) / 9, 1e-12);
    EXPECT_EQ(motionEffect(Vec3(), Vec3(0, 0, -10), 1, view).radiance, 0.0);
}

// Below the tolerance a group is rendered at rest: the same image, bit for bit, as the scene
// without its motion; above it, or at tolerance 0, it keeps its velocity.
TEST(MotionTolerance, SlowGroupsRenderAtRest) {
    auto scene = [](const Vec3& beta) {
        SceneDesc d;
        d.materials.push_back(constantMaterial(BsdfKind::Lambert, 0.6));
        MeshDesc slow = uvSphere(Vec3(0, 0, -10), 1, 32, 16, true);
        slow.nodeName = "Slow";
        slow.velocity = beta;
        d.meshes.push_back(slow);
        d.meshes.push_back(uvSphere(Vec3(2, 0, -10), 1, 32, 16, true));
        d.hasEnvironment = true;
        d.environment = Spectrum::constant(1.0);
        return d;
    };
    const ViewRange view{Vec3(), 0, 0, 0};
    SceneDesc slow = scene(Vec3(1e-7, 0, 0));
    MotionAtRest r = applyMotionTolerance(slow, view, 1e-4);
    ASSERT_EQ(r.velocities.size(), 1u);
    EXPECT_EQ(r.nodes, std::vector<std::string>{"Slow"});
    CameraDesc cam = lookAt(Vec3(), Vec3(0, 0, -10), Vec3(0, 1, 0), 0.5);
    std::vector<float> a = renderScene(slow, cam, 16, 16, 2).xyz;
    std::vector<float> b = renderScene(scene(Vec3()), cam, 16, 16, 2).xyz;
    ASSERT_EQ(a, b);

    SceneDesc fast = scene(Vec3(1e-3, 0, 0));
    EXPECT_TRUE(applyMotionTolerance(fast, view, 1e-4).velocities.empty());
    EXPECT_EQ(fast.meshes[0].velocity.x, 1e-3);
    SceneDesc exact = scene(Vec3(1e-7, 0, 0));
    EXPECT_TRUE(applyMotionTolerance(exact, view, 0).velocities.empty());
    EXPECT_EQ(Scene(std::move(exact)).groups().size(), 2u);
}
