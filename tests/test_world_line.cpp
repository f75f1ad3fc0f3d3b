// World lines from keyframes (docs/physics.md 13): uniform pieces with windows of world time,
// each expected value worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/model.h"
#include "core/scene.h"
#include "core/visibility.h"
#include "core/world_line.h"
#include "fixtures.h"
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
        if (std::isfinite(p.begin) && std::isfinite(p.end)) {
            EXPECT_LE(p.end - p.begin, std::sqrt(8 * tolerance / 0.8) + 1e-12);
        }
}

}  // namespace
}  // namespace terrell

namespace terrell {
namespace {

// A box of half-size h about `centre`, 12 triangles facing out.
MeshDesc box(Vec3 centre, double h) {
    MeshDesc m;
    for (int i = 0; i < 8; ++i)
        for (int c = 0; c < 3; ++c) m.positions.push_back(float(centre[c] + ((i >> c) & 1 ? h : -h)));
    m.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    m.pivot = centre;
    return m;
}

// A box moving at β = 0.9 along x that stops at world time 0 at (0, 0, −5): two pieces of its
// world line, each a velocity group with its window (physics.md 13). Rays from a camera at the
// origin, at camera times before, around and after the kink's light reaches it, against a
// world-frame solve: march the ray back in time, s from 0, and test the point c + s d at time
// t_c − s against the box where its world line puts it then (contracted by 1/γ while it moves),
// then bisect the first entry.
TEST(WorldLine, TheLightConeMeetsAMovingAndStoppingBoxWhereItsWorldLineIs) {
    const double beta = 0.9, gamma = 1 / std::sqrt(1 - beta * beta), h = 0.5;
    const Vec3 stop(0, 0, -5);
    SceneDesc d;
    d.materials.push_back(test::constantMaterial(BsdfKind::Lambert, 0.5));
    MeshDesc moving = box(stop, h), still = box(stop, h);
    moving.velocity = Vec3(beta, 0, 0);
    moving.windowEnd = 0;  // moving until t = 0, where it is at `stop`: p0 = stop
    still.windowBegin = 0;
    d.meshes.push_back(moving);
    d.meshes.push_back(still);
    Scene scene(std::move(d));
    ASSERT_EQ(scene.groups().size(), 2u);
    ModelSettings m;
    std::unique_ptr<VisibilityStrategy> q = makeVisibility(scene, m, test::viewAt(Vec3()));

    auto inside = [&](Vec3 x, double t) {
        const bool movingThen = t < 0;
        Vec3 r = x - (stop + Vec3(movingThen ? beta * t : 0, 0, 0));
        if (movingThen) r.x *= gamma;  // the rest offset whose contracted image is r
        return std::abs(r.x) <= h && std::abs(r.y) <= h && std::abs(r.z) <= h;
    };
    int seenMoving = 0, seenStill = 0;
    for (double tc : {1.0, 4.7, 5.4, 9.0})
        for (int i = -120; i <= 40; ++i) {  // the moving box is seen up to 0.8 rad to the left
            const Vec3 dir = normalize(Vec3(i * 0.01, 0.02, -1));
            double sHit = -1;
            for (double s = 3; s < 12; s += 1e-3)
                if (inside(dir * s, tc - s)) {
                    double lo = s - 1e-3, hi = s;
                    for (int k = 0; k < 60; ++k) {
                        const double mid = 0.5 * (lo + hi);
                        (inside(dir * mid, tc - mid) ? hi : lo) = mid;
                    }
                    sHit = hi;
                    break;
                }
            ConeHit hit;
            const bool found = q->intersect({{tc, Vec3()}, dir, -1, {}, 0, {}}, &hit);
            ASSERT_EQ(found, sHit > 0) << "t_c " << tc << ", ray " << i;
            if (!found) continue;
            EXPECT_NEAR(hit.s, sHit, 1e-5) << "t_c " << tc << ", ray " << i;
            const VelocityGroup& g = scene.groups()[size_t(hit.group)];
            const double te = tc - hit.s;
            EXPECT_TRUE(te >= g.windowBegin() && te < g.windowEnd()) << "t_c " << tc << ", ray " << i;
            (g.isMoving() ? seenMoving : seenStill) += 1;
        }
    EXPECT_GT(seenMoving, 10);
    EXPECT_GT(seenStill, 10);

    // The Doppler factor of the first hit is its piece's: D = 1/(γ (1 + β·d)) for the light that
    // left the moving box towards the camera along −d, 1 for the box at rest; across the kink
    // one image holds both.
    for (double tc : {1.0, 5.4, 9.0})
        for (int i = -120; i <= 40; i += 4) {
            const Vec3 dir = normalize(Vec3(i * 0.01, 0.02, -1));
            FirstHit first;
            test::traceRay(scene, Event{tc, Vec3()}, dir, {550}, 1, &first);
            ConeHit hit;
            if (!q->intersect({{tc, Vec3()}, dir, -1, {}, 0, {}}, &hit)) {
                EXPECT_FALSE(first.hit);
                continue;
            }
            ASSERT_TRUE(first.hit);
            const double expected =
                scene.groups()[size_t(hit.group)].isMoving() ? 1 / (gamma * (1 + beta * dir.x)) : 1.0;
            EXPECT_NEAR(first.doppler, expected, 1e-9) << "t_c " << tc << ", ray " << i;
        }
}

}  // namespace
}  // namespace terrell

#include <filesystem>
#include <fstream>

#include "io/gltf_loader.h"

namespace terrell {
namespace {

// A triangle on a node whose translation animation moves it 1.8 m in 2 animation seconds:
// at timeScale 1, β = 0.9 for world times [0, 2), at rest before and after.
std::string animatedScene(const std::string& name, const std::string& sceneExtras,
                          const std::string& interpolation = "LINEAR", bool rotation = false) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(TERRELL_TEST_OUT) / "worldline";
    fs::create_directories(dir);
    const std::string path = (dir / name).string();
    std::ofstream(path)
        << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0],"extras":)" << sceneExtras
        << R"(}],"nodes":[{"name":"Ship","mesh":0,"translation":[0,0,-5]}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"animations":[{"channels":[{"sampler":0,"target":{"node":0,"path":"translation"}})"
        << (rotation ? R"(,{"sampler":1,"target":{"node":0,"path":"rotation"}})" : "")
        << R"(],"samplers":[{"input":1,"output":2,"interpolation":")" << interpolation
        << R"("},{"input":1,"output":3}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
{"bufferView":1,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[2]},
{"bufferView":2,"componentType":5126,"count":2,"type":"VEC3"},
{"bufferView":3,"componentType":5126,"count":2,"type":"VEC4"}],
"bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":8},
{"buffer":0,"byteOffset":44,"byteLength":24},{"buffer":0,"byteOffset":68,"byteLength":32}],
"buffers":[{"byteLength":100,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAEAAAAAAAAAAAAAAoMBmZuY/AAAAAAAAoMAAAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAAAAAACAPw=="}]})";
    return path;
}

std::string loadFailure(const std::string& path) {
    try {
        loadGltf(path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

TEST(WorldLineLoader, ATranslationAnimationIsPiecesOfUniformMotion) {
    const SceneDesc d = loadGltf(animatedScene("ship.gltf", R"({"terrell":{"timeScale":1}})"));
    ASSERT_EQ(d.meshes.size(), 3u);
    const MeshDesc &before = d.meshes[0], &moving = d.meshes[1], &after = d.meshes[2];
    EXPECT_EQ(before.velocity.x, 0.0);
    EXPECT_EQ(before.windowEnd, 0.0);
    EXPECT_NEAR(moving.velocity.x, 0.9, 1e-6);  // 1.8 m (float) in 2 m of time
    EXPECT_EQ(moving.windowBegin, 0.0);
    EXPECT_EQ(moving.windowEnd, 2.0);
    EXPECT_NEAR(moving.pivot.z, -5, 1e-6);
    EXPECT_NEAR(after.pivot.x, 1.8, 1e-6);  // at rest where the last keyframe put it
    EXPECT_NEAR(after.positions[0], 1.8, 1e-6);  // the triangle's first vertex, authored at the pivot
    EXPECT_EQ(after.node, 0);
    // Half the time scale: the same keyframes twice as fast, faster than light.
    const std::string fast = loadFailure(animatedScene("fast.gltf", R"({"terrell":{"timeScale":0.5}})"));
    EXPECT_NE(fast.find("fast.gltf: nodes[0](Ship): animations[0].channels[0]: keyframe 0 to 1: |beta| 1.8 "),
              std::string::npos)
        << fast;
}

TEST(WorldLineLoader, MissingTimeScaleAndStepAreOneLineErrors) {
    const std::string missing = loadFailure(animatedScene("notime.gltf", "{}"));
    EXPECT_NE(missing.find("animations[0].channels[0]"), std::string::npos) << missing;
    EXPECT_NE(missing.find("extras.terrell.timeScale"), std::string::npos) << missing;
    EXPECT_EQ(missing.find('\n'), std::string::npos) << missing;
    const std::string step = loadFailure(animatedScene("step.gltf", R"({"terrell":{"timeScale":1}})", "STEP"));
    EXPECT_NE(step.find("animations[0].samplers[0].interpolation"), std::string::npos) << step;
    EXPECT_NE(step.find("faster than light"), std::string::npos) << step;
}

// A CUBICSPLINE channel from a file: x = 0.2 t² (animation seconds t ∈ [0, 2]), from rest to
// 0.8 m/s, as one Hermite segment (in-tangent, value, out-tangent per keyframe; glTF scales the
// tangents by the keyframe interval). At timeScale 2 the world time is T = 2t, so
// x = 0.05 T² and the speed at T = 4 is 0.4: the tangents must be divided by the time scale.
TEST(WorldLineLoader, ACubicSplineIsPiecesWithinTheToleranceAtTheWorldTimeScale) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(TERRELL_TEST_OUT) / "worldline";
    fs::create_directories(dir);
    const std::vector<float> data = {0, 0, 0, 1, 0, 0, 0, 1, 0,  // the triangle
                                     0, 2,                       // keyframe times
                                     0, 0, 0, 0, 0, -5, 0, 0, 0,  // in, value, out at t = 0
                                     0.8f, 0, 0, 0.8f, 0, -5, 0.8f, 0, 0};  // at t = 2
    std::ofstream(dir / "cubic.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size() * sizeof(float)));
    const std::string path = (dir / "cubic.gltf").string();
    std::ofstream(path) << R"({"asset":{"version":"2.0"},"scene":0,
"scenes":[{"nodes":[0],"extras":{"terrell":{"timeScale":2}}}],
"nodes":[{"name":"Car","mesh":0,"translation":[0,0,-5]}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"animations":[{"channels":[{"sampler":0,"target":{"node":0,"path":"translation"}}],
  "samplers":[{"input":1,"output":2,"interpolation":"CUBICSPLINE"}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
{"bufferView":1,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[2]},
{"bufferView":2,"componentType":5126,"count":6,"type":"VEC3"}],
"bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":8},
{"buffer":0,"byteOffset":44,"byteLength":72}],
"buffers":[{"byteLength":116,"uri":"cubic.bin"}]})";
    const SceneDesc d = loadGltf(path);
    ASSERT_GT(d.meshes.size(), 6u);  // at rest before, split pieces, at rest after
    // The loader's tolerance: 1e-4 of the keyframes' extent, 0.8 m.
    const double tolerance = 1e-4 * 0.8;
    double fastest = 0, last = -INFINITY;
    for (const MeshDesc& m : d.meshes) {
        EXPECT_GE(m.windowBegin, last);  // the windows in order, one after the other
        last = m.windowBegin;
        fastest = std::max(fastest, m.velocity.x);
        EXPECT_NEAR(m.pivot.z, -5, 1e-6);
        if (!std::isfinite(m.windowBegin) || !std::isfinite(m.windowEnd)) {
            EXPECT_EQ(m.velocity.x, 0.0);  // at rest before the first keyframe and after the last
            continue;
        }
        EXPECT_GE(m.windowBegin, 0.0);
        EXPECT_LE(m.windowEnd, 4.0);
        // The piece's pivot at world time T (its pivot at 0, moved on at its velocity) against
        // the spline by hand.
        for (double f : {0.0, 0.5, 1.0}) {
            const double T = m.windowBegin + f * (m.windowEnd - m.windowBegin);
            EXPECT_NEAR(m.pivot.x + m.velocity.x * T, 0.05 * T * T, tolerance + 1e-6) << T;
        }
    }
    EXPECT_NEAR(fastest, 0.4, 0.02);  // the last piece's chord, just below the final 0.4
    EXPECT_LT(fastest, 0.4 + 1e-6);
}

TEST(WorldLineLoader, RotationChannelsWarn) {
    const SceneDesc d = loadGltf(animatedScene("rot.gltf", R"({"terrell":{"timeScale":1}})", "LINEAR", true));
    bool warned = false;
    for (const std::string& w : d.warnings) warned = warned || w.find("only translation is rendered") != std::string::npos;
    EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace terrell
