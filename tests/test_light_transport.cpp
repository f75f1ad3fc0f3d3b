// Direct light from area emitters, where nothing had checked it: a table over emitter shapes
// and sizes (0.01× to 10⁴× the height above the receiver), receivers beneath the centre,
// beneath an edge and far outside, facing the emitter or tilted until its light grazes them,
// each estimated three ways (--light-sampling mis, bsdf, light) against the closed-form
// irradiance. The closed form is Lambert's polygon formula (any radiometry text; Arvo 1995):
// for a uniform Lambertian emitter of radiance L, clipped to the receiver's hemisphere,
//     E = (L/2) |Σ_i Θ_i n·(r_i × r_i+1)/|r_i × r_i+1||,  Θ_i the angle between r_i and r_i+1,
// with r_i the polygon's vertices seen from the receiver — exact for the rectangle and for the
// 64-gon that terrell renders as a disc.
//
// The receiver is a small Lambertian patch (albedo ρ), seen head-on by a camera just above it,
// so each pixel estimates ρ E / π (maxDepth 1: direct light only). Each case's threshold is its
// own measured noise: the pixels are independent estimates, their mean has standard error
// s/√pixels, and the expected value must lie within kSigmas of it (the floor 2·10⁻⁵ is the
// film's float rounding, for estimates without variance).
//
// A strategy is tried where it can estimate the case at all within a test's budget: BSDF
// sampling alone where the emitter takes up at least 1/500 of the receiver's cosine-weighted
// hemisphere (p = E/(πL) of its samples hit it), light sampling alone where the emitter is no
// larger than 10× its distance (uniform area sampling of an emitter much larger than its
// distance has a variance growing as its area; its mean is carried by rare samples that land
// under the receiver, and the error estimate from those pixels is not to be trusted).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/fixtures.h"

namespace terrell {
namespace {

using test::constantMaterial;
using test::emitterMaterial;
using test::lookAt;
using test::renderScene;

constexpr double kAlbedo = 0.5, kHeight = 1.0, kSigmas = 5.0;

// The emitter in the plane z = kHeight, facing down (−z): a polygon, counter-clockwise seen
// from below.
struct Emitter {
    std::string name;
    std::vector<Vec3> outline;
    double halfSize = 0;  // half-width along x (the receivers' offsets are taken from it)
};

Emitter square(double side) {
    double a = side / 2;
    return {"square " + std::to_string(side), {{-a, -a, kHeight}, {-a, a, kHeight}, {a, a, kHeight}, {a, -a, kHeight}}, a};
}

Emitter disc(double diameter) {
    Emitter e{"64-gon disc " + std::to_string(diameter), {}, diameter / 2};
    for (int k = 0; k < 64; ++k) {
        double phi = -2 * kPi * k / 64;  // clockwise from above = counter-clockwise from below
        e.outline.push_back({e.halfSize * std::cos(phi), e.halfSize * std::sin(phi), kHeight});
    }
    return e;
}

// Lambert's polygon formula for unit radiance at receiver x with normal n, the polygon first
// clipped to n·(p − x) ≥ 0 (Sutherland–Hodgman).
double irradiance(const std::vector<Vec3>& polygon, const Vec3& x, const Vec3& n) {
    std::vector<Vec3> clipped;
    for (size_t i = 0; i < polygon.size(); ++i) {
        const Vec3 &p = polygon[i], &q = polygon[(i + 1) % polygon.size()];
        double dp = dot(n, p - x), dq = dot(n, q - x);
        if (dp >= 0) clipped.push_back(p);
        if ((dp >= 0) != (dq >= 0)) clipped.push_back(p + (q - p) * (dp / (dp - dq)));
    }
    double sum = 0;
    for (size_t i = 0; i < clipped.size(); ++i) {
        Vec3 r0 = clipped[i] - x, r1 = clipped[(i + 1) % clipped.size()] - x;
        Vec3 c = cross(r0, r1);
        double lc = length(c);
        if (lc == 0) continue;
        sum += std::atan2(lc, dot(r0, r1)) * dot(n, c) / lc;
    }
    return std::abs(sum) / 2;
}

// The scene with the receiver at the origin (so that its small patch and the camera are not at
// the float resolution of a far-off place): the emitter's outline moved by −x, as floats.
std::vector<Vec3> outlineSeenFrom(const Emitter& e, const Vec3& x) {
    std::vector<Vec3> out;
    for (const Vec3& p : e.outline) {
        Vec3 q = p - x;
        out.push_back({double(float(q.x)), double(float(q.y)), double(float(q.z))});
    }
    return out;
}

// The receiver is a square of half-size `receiverHalfSize` at the origin normal to n: a small
// patch, or a floor that reaches past the emitter (its surface offset is then as large as the
// scene's, which is what a shadow ray's margin must cope with).
SceneDesc sceneOf(const std::vector<Vec3>& outline, const Vec3& n, const Vec3& emitterBeta,
                  double receiverHalfSize) {
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, kAlbedo));
    d.materials.push_back(emitterMaterial(Spectrum::constant(1.0)));
    MeshDesc lamp;
    lamp.material = 1;
    Vec3 centre;
    for (const Vec3& p : outline) centre += p / double(outline.size());
    lamp.pivot = centre;
    lamp.velocity = emitterBeta;
    // A fan from the centre, wound like the outline: the normal by winding faces down.
    const size_t k = outline.size();
    lamp.positions = {float(centre.x), float(centre.y), float(centre.z)};
    for (const Vec3& p : outline) lamp.positions.insert(lamp.positions.end(), {float(p.x), float(p.y), float(p.z)});
    for (uint32_t i = 0; i < k; ++i) lamp.indices.insert(lamp.indices.end(), {0, 1 + i, 1 + uint32_t((i + 1) % k)});
    d.meshes.push_back(lamp);
    MeshDesc patch;
    patch.material = 0;
    const Vec3 t = normalize(cross(Vec3(0, 1, 0), n)), b = cross(n, t);
    const double h = receiverHalfSize;
    for (Vec3 p : {-t * h - b * h, t * h - b * h, t * h + b * h, -t * h + b * h})
        patch.positions.insert(patch.positions.end(), {float(p.x), float(p.y), float(p.z)});
    patch.indices = {0, 1, 2, 0, 2, 3};
    d.meshes.push_back(patch);
    return d;
}

struct Estimate {
    double mean = 0, standardError = 0;
};

Estimate estimate(const SceneDesc& d, const Vec3& n, const char* strategy, int spp) {
    const int w = 16;
    CameraDesc cam = lookAt(n * 0.01, Vec3(), Vec3(0, 1, 0), 0.06);
    RenderSettings s;
    s.spp = spp;
    s.seed = 3;
    s.integrator.maxDepth = 1;
    s.integrator.lightSampling = LightSampling::named("test", strategy);
    test::Rendered r = renderScene(d, cam, w, w, s);
    double sum = 0, sum2 = 0;
    for (int py = 0; py < w; ++py)
        for (int px = 0; px < w; ++px) {
            double y = r.Y(px, py);
            sum += y;
            sum2 += y * y;
        }
    const double count = w * w, mean = sum / count;
    const double var = std::max(0.0, (sum2 - count * mean * mean) / (count - 1));
    return {mean, std::sqrt(var / count)};
}

struct Receiver {
    const char* name;
    double offset;  // x in units of the emitter's half-size, plus a multiple of its height
    double offsetHeights;
};

TEST(LightTransport, AreaEmitterIrradianceTableAgainstLambertsPolygonFormula) {
    std::vector<Emitter> emitters;
    for (double size : {0.01, 0.1, 1.0, 10.0, 100.0, 1e4}) emitters.push_back(square(size * kHeight));
    for (double size : {0.1, 10.0}) emitters.push_back(disc(size * kHeight));
    const Receiver receivers[] = {{"beneath the centre", 0, 0}, {"beneath an edge", 1, 0}, {"far outside", 3, 2}};
    const double tilt = 80 * kPi / 180;
    struct Facing {
        const char* name;
        Vec3 normal;
        bool floor;  // the receiver a floor reaching past the emitter, else a small patch
    };
    const Facing facings[] = {{"head-on patch", Vec3(0, 0, 1), false},
                              {"head-on, on a floor", Vec3(0, 0, 1), true},
                              {"grazing patch (tilted 80 deg away)", Vec3(std::sin(tilt), 0, std::cos(tilt)), false}};
    int compared = 0;
    for (const Emitter& e : emitters)
        for (const Receiver& rc : receivers)
            for (const auto& [facing, n, floor] : facings) {
                const Vec3 x(rc.offset * e.halfSize + rc.offsetHeights * kHeight, 0, 0);
                const std::vector<Vec3> outline = outlineSeenFrom(e, x);
                const double E = irradiance(outline, Vec3(), n);
                const double expected = kAlbedo * E / kPi;
                const double distance = std::max(kHeight, length(x - Vec3(0, 0, kHeight)) - e.halfSize);
                const SceneDesc d = sceneOf(outline, n, Vec3(), floor ? 2 * (e.halfSize + x.x) + kHeight : 5e-4);
                for (const char* strategy : {"mis", "bsdf", "light"}) {
                    if (std::string(strategy) == "bsdf" && E / kPi < 2e-3) continue;
                    if (std::string(strategy) == "light" && e.halfSize > 5 * distance) continue;
                    const Estimate est = estimate(d, n, strategy, 256);
                    const double tolerance = kSigmas * est.standardError + 2e-5 * expected;
                    EXPECT_NEAR(est.mean, expected, tolerance)
                        << e.name << ", receiver " << rc.name << ", " << facing << ", --light-sampling "
                        << strategy << ": " << (est.mean - expected) / est.standardError << " standard errors";
                    ++compared;
                }
            }
    EXPECT_GT(compared, 100);
}

}  // namespace
}  // namespace terrell

namespace terrell {
namespace {

// The same table with the emitter moving, under the exact model, whose light choice is then
// beaming-aware (core/lights.h): in its own plane and across its normal, towards the receiver.
// No closed form covers a finite moving emitter, so the three strategies are held against each
// other (each pair within kSigmas of their combined standard error), and the largest emitter
// beneath its centre against the infinite plane's closed form, derived in the emitter's frame
// where the receiver moves at −β: with L_λ λ⁵ invariant, dΩ ν² invariant and D = ν_r/ν_e,
//     E = L ∫ D³ cos θ′ dΩ_e
// (cos θ′ the receiver-frame cosine). In its plane (β ⊥ n): cos θ′ = cos θ_e / D, D = γ(1 − β·k),
// so E = L γ² ∫ (1 − β·k)² cos θ dΩ = π L γ² (1 + β²/4). Towards the receiver along n:
// D = γ(1 + β μ), cos θ′ = (μ + β)/(1 + β μ), μ ∈ [0, 1], so
//     E = 2π L γ³ ∫₀¹ (1 + β μ)² (μ + β) dμ = 2π L γ³ (1/2 + 5β/3 + 5β²/4 + β³/3).
// Both are the static π L at β = 0; a static receiver under an emitter sliding in its own plane
// is brighter by γ²(1 + β²/4), not unchanged: its light arrives Doppler-shifted both ways and
// the blue side wins, as D⁵ is convex.
TEST(LightTransport, MovingAreaEmitterStrategiesAgreeAndMatchTheInfinitePlane) {
    const double beta = 0.6, gamma = 1 / std::sqrt(1 - beta * beta);
    struct Motion {
        const char* name;
        Vec3 velocity;
        double infinitePlane;  // E / (π L) beneath the centre of an infinite emitter
    };
    const Motion motions[] = {
        {"in its plane", Vec3(beta, 0, 0), gamma * gamma * (1 + beta * beta / 4)},
        {"towards the receiver", Vec3(0, 0, -beta),
         2 * gamma * gamma * gamma * (0.5 + 5 * beta / 3 + 1.25 * beta * beta + beta * beta * beta / 3)}};
    const Receiver receivers[] = {{"beneath the centre", 0, 0}, {"beneath an edge", 1, 0}, {"far outside", 3, 2}};
    const double tilt = 80 * kPi / 180;
    const std::pair<const char*, Vec3> facings[] = {{"head-on", Vec3(0, 0, 1)},
                                                   {"grazing", Vec3(std::sin(tilt), 0, std::cos(tilt))}};
    int compared = 0;
    for (const Motion& motion : motions)
        for (double size : {0.1, 1.0, 10.0, 1e4})
            for (const Receiver& rc : receivers)
                for (const auto& [facing, n] : facings) {
                    const Emitter e = square(size * kHeight);
                    const Vec3 x(rc.offset * e.halfSize + rc.offsetHeights * kHeight, 0, 0);
                    const double distance = std::max(kHeight, length(x - Vec3(0, 0, kHeight)) - e.halfSize);
                    const SceneDesc d = sceneOf(outlineSeenFrom(e, x), n, motion.velocity, 5e-4);
                    const std::string what = e.name + " moving " + motion.name + ", receiver " + rc.name + ", " + facing;
                    // The emitter is seen where it was (and contracted), often below a grazing
                    // receiver's horizon: the strategies are picked by what MIS finds, E = π Y / ρ.
                    std::vector<std::pair<std::string, Estimate>> found = {{"mis", estimate(d, n, "mis", 256)}};
                    if (found[0].second.mean / kAlbedo >= 2e-3) found.push_back({"bsdf", estimate(d, n, "bsdf", 256)});
                    if (e.halfSize <= 5 * distance) found.push_back({"light", estimate(d, n, "light", 256)});
                    for (size_t i = 1; i < found.size(); ++i) {
                        const Estimate &a = found[0].second, &b = found[i].second;
                        const double se = std::hypot(a.standardError, b.standardError);
                        EXPECT_NEAR(b.mean, a.mean, kSigmas * se + 2e-5 * a.mean)
                            << what << ": " << found[i].first << " against mis, " << (b.mean - a.mean) / se
                            << " standard errors";
                        ++compared;
                    }
                    if (size == 1e4 && rc.offset == 0 && n.z == 1) {
                        const Estimate& a = found[0].second;
                        const double expected = kAlbedo * motion.infinitePlane;
                        EXPECT_NEAR(a.mean, expected, kSigmas * a.standardError + 1e-4 * expected)
                            << what << ": against the infinite plane, " << (a.mean - expected) / a.standardError
                            << " standard errors";
                        ++compared;
                    }
                }
    EXPECT_GT(compared, 30);
}

}  // namespace
}  // namespace terrell
