// World lines from keyframes (docs/physics.md 13): uniform pieces with windows of world time,
// each expected value worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/world_line.h"
#include "util/error.h"

namespace terrell {
namespace {

// A body that moves at β = 0.9 for 10 m of time and stops: at rest, moving, at rest.
TEST(WorldLine, MoveAndStopIsThreePieces) {
    const WorldLine w = WorldLine::linear({0, 10}, {Vec3(0, 1, 0), Vec3(9, 1, 0)}, "Ship");
    ASSERT_EQ(w.pieces().size(), 3u);
    EXPECT_EQ(w.at(-5).beta.x, 0.0);
    EXPECT_NEAR(w.at(0).beta.x, 0.9, 1e-15);  // the window is [0, 10)
    EXPECT_NEAR(w.at(9.999).beta.x, 0.9, 1e-15);
    EXPECT_EQ(w.at(10).beta.x, 0.0);
    // Continuous through both kinks; p0 of the moving piece is its position at t = 0.
    EXPECT_NEAR(w.positionAt(5).x, 4.5, 1e-14);
    EXPECT_NEAR(w.positionAt(10).x, 9, 1e-14);
    EXPECT_NEAR(w.positionAt(25).x, 9, 1e-14);
    EXPECT_NEAR(w.positionAt(-3).x, 0, 1e-14);
    EXPECT_NEAR(w.at(5).pivotAtZero.y, 1, 1e-15);
}

// Keyframes on one straight world line at one speed merge into one moving piece.
TEST(WorldLine, ConstantVelocityIsOnePiece) {
    std::vector<double> t;
    std::vector<Vec3> p;
    for (int k = 0; k <= 24; ++k) {
        t.push_back(2.0 + 0.5 * k);
        p.push_back(Vec3(-1, 0, 3) + Vec3(0.3, 0, -0.4) * (2.0 + 0.5 * k));
    }
    const WorldLine w = WorldLine::linear(t, p, "Cube");
    ASSERT_EQ(w.pieces().size(), 3u);
    const WorldLinePiece& moving = w.pieces()[1];
    EXPECT_EQ(moving.begin, 2.0);
    EXPECT_EQ(moving.end, 14.0);
    EXPECT_NEAR(moving.pivotAtZero.x, -1, 1e-12);
    EXPECT_NEAR(moving.pivotAtZero.z, 3, 1e-12);
    EXPECT_NEAR(moving.beta.z, -0.4, 1e-12);
}

TEST(WorldLine, FasterThanLightAndTimesThatDoNotIncreaseAreRefused) {
    auto message = [](auto f) {
        try {
            f();
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string fast =
        message([] { WorldLine::linear({0, 1, 2}, {Vec3(), Vec3(0.5, 0, 0), Vec3(2, 0, 0)}, "Probe"); });
    EXPECT_NE(fast.find("Probe: keyframe 1 to 2"), std::string::npos) << fast;
    EXPECT_NE(fast.find("|beta| 1.5"), std::string::npos) << fast;
    EXPECT_NE(fast.find("timeScale"), std::string::npos) << fast;
    const std::string light = message([] { WorldLine::linear({0, 1}, {Vec3(), Vec3(0, 1, 0)}, "Probe"); });
    EXPECT_NE(light.find("keyframe 0 to 1"), std::string::npos) << light;  // |β| = 1 exactly
    const std::string back = message([] { WorldLine::linear({0, 2, 1}, {Vec3(), Vec3(), Vec3()}, "Probe"); });
    EXPECT_NE(back.find("keyframe 2: times must increase"), std::string::npos) << back;
}

// x(t) = 0.4 t² on [0, 1] as a Hermite span (values 0, 0.4; tangents 0, 0.8 per unit time, which
// the cubic reproduces exactly): split so that every piece's chord is within the tolerance of
// the parabola, every piece slower than the curve's fastest, 0.8.
TEST(WorldLine, CubicSplineIsSplitToItsTolerance) {
    const double tolerance = 1e-4;
    const WorldLine w = WorldLine::cubic({0, 1}, {Vec3(), Vec3(0.8, 0, 0)}, {Vec3(), Vec3(0.4, 0, 0)},
                                         {Vec3(), Vec3(0.8, 0, 0)}, tolerance, "Car");
    ASSERT_GT(w.pieces().size(), 4u);
    for (const WorldLinePiece& p : w.pieces()) {
        EXPECT_LT(p.beta.x, 0.8 + 1e-12);
        if (!std::isfinite(p.begin) || !std::isfinite(p.end)) continue;
        for (double f : {0.25, 0.5, 0.75}) {
            const double t = p.begin + f * (p.end - p.begin);
            EXPECT_LE(std::abs(w.positionAt(t).x - 0.4 * t * t), tolerance) << t;
        }
    }
    // A chord of a parabola errs most at its middle, by a (Δt)² / 8 with a = 0.8: Δt ≤ √(8 tol / a).
    for (const WorldLinePiece& p : w.pieces())
        if (std::isfinite(p.begin) && std::isfinite(p.end)) EXPECT_LE(p.end - p.begin, std::sqrt(8 * tolerance / 0.8) + 1e-12);
}

}  // namespace
}  // namespace terrell
