// Closed meshes are watertight (issue: rays through the shared edges of closed meshes): rays
// aimed exactly at the shared edges and vertices of closed meshes — a UV sphere, a cube, and
// three meshes as Blender's exporter writes them (tests/data/make_blender_closed.py) — never
// get inside. Camera rays from outside must first meet a front face, bounce rays leaving the
// inside of the surface a back face, and shadow rays must be blocked by the time they reach
// the point aimed at; at rest and moving (the ray boosted into the group's rest-frame BVH).
//
// The rays are made in the mesh's rest frame, where the edge is: an emission event on the edge
// and a rest-frame look direction k̂ towards it give the observer event ξ − σ k̂ a time σ later,
// boosted into the world with the look direction (textbook Λ, core/lorentz.h), so the world ray
// passes through the edge up to rounding — which is what a BVH that is not watertight loses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <random>

#include "core/model.h"
#include "core/watertight_triangle.h"
#include "io/gltf_loader.h"
#include "tests/fixtures.h"

namespace terrell {
namespace {

using test::uvSphere;

MeshDesc cube(const Vec3& centre, double half) {
    MeshDesc m;
    for (int i = 0; i < 8; ++i) {
        Vec3 p = centre + Vec3(i & 1 ? half : -half, i & 2 ? half : -half, i & 4 ? half : -half);
        m.positions.insert(m.positions.end(), {float(p.x), float(p.y), float(p.z)});
    }
    // Two triangles per face, counter-clockwise from outside.
    m.indices = {0, 2, 1, 1, 2, 3,  4, 5, 6, 5, 7, 6,  0, 1, 4, 1, 5, 4,
                 2, 6, 3, 3, 6, 7,  0, 4, 2, 2, 4, 6,  1, 3, 5, 3, 7, 5};
    m.pivot = centre;
    return m;
}

// A point on the surface where triangles meet, and the triangles that meet there.
struct Junction {
    Vec3 a, b;               // an edge from a to b, or a vertex (a == b)
    std::vector<int> faces;  // every triangle with this edge (or vertex)
};

// The shared edges and vertices of a mesh, by position: Blender's exporter gives the two sides
// of a UV seam separate vertices at the same place.
std::vector<Junction> junctions(const RestMesh& m) {
    using Key = std::array<float, 3>;
    auto key = [&](uint32_t i) { return Key{m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]}; };
    std::map<std::pair<Key, Key>, std::vector<int>> edges;
    std::map<Key, std::vector<int>> vertices;
    for (int t = 0; t < m.triangleCount(); ++t)
        for (int k = 0; k < 3; ++k) {
            Key p = key(m.indices[3 * t + k]), q = key(m.indices[3 * t + (k + 1) % 3]);
            edges[std::minmax(p, q)].push_back(t);
            vertices[p].push_back(t);
        }
    auto vec = [](const Key& k) { return Vec3(k[0], k[1], k[2]); };
    std::vector<Junction> out;
    for (const auto& [e, faces] : edges) {
        EXPECT_EQ(faces.size(), 2u) << "an edge of a closed mesh has two triangles";
        out.push_back({vec(e.first), vec(e.second), faces});
    }
    for (const auto& [v, faces] : vertices) out.push_back({vec(v), vec(v), faces});
    return out;
}

struct Leaks {
    long cameraRays = 0, bounceRays = 0, shadowRays = 0;  // fired
    long camera = 0, bounce = 0, shadow = 0;              // got inside
};

// Fires `perKind` rays of each kind at the junctions of the scene's only mesh. The rays meet
// every triangle of the junction at more than a grazing angle (|cos| ≥ 0.05), and edge points
// are kept a tenth of the edge from its ends: a ray that passes within rounding of a convex
// edge seen edge-on, or of a vertex on the outline, may pass outside the body, and so may any
// exact test's; it is not a leak.
Leaks fire(const SceneDesc& desc, const Vec3& beta, int perKind, uint64_t seed) {
    SceneDesc d = desc;
    d.meshes[0].velocity = beta;
    Scene scene(std::move(d));
    const RestMesh& m = scene.meshes()[0];
    const Boost& frame = scene.groups()[size_t(m.group)].boost();
    Vec3 lo(1e30, 1e30, 1e30), hi(-1e30, -1e30, -1e30);
    for (uint32_t i = 0; i * 3 < m.positions.size(); ++i)
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], m.vertex(i)[a]);
            hi[a] = std::max(hi[a], m.vertex(i)[a]);
        }
    const Vec3 centre = (lo + hi) * 0.5;
    const double reach = 2 * length(hi - lo);
    Model model(scene, ModelSettings{}, {frame.toWorld({0, centre}).x, 2 * reach, -reach, reach});
    const VisibilityStrategy& vis = *model.visibility;
    const std::vector<Junction> js = junctions(m);

    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    auto onSphere = [&] {
        double z = 2 * u01(rng) - 1, phi = 2 * kPi * u01(rng), r = std::sqrt(1 - z * z);
        return Vec3(r * std::cos(phi), r * std::sin(phi), z);
    };
    auto pointOn = [&](const Junction& j) { return j.a + (j.b - j.a) * (0.1 + 0.8 * u01(rng)); };
    // Every triangle at the junction faces `from` (sign +1) or faces away from it (−1), at
    // more than a grazing angle.
    auto allFace = [&](const Junction& j, const Vec3& target, const Vec3& from, double sign) {
        const Vec3 w = normalize(from - target);
        for (int f : j.faces)
            if (sign * dot(w, triangleNormal(m, f)) < 0.05) return false;
        return true;
    };
    // The world ray whose rest-frame look direction from rest point `from` passes through
    // `target`, observed at rest time `tau`; s: the world look-back distance to the target.
    struct Aimed {
        WorldRay ray;
        double s;
    };
    auto aim = [&](const Vec3& from, const Vec3& target, double tau) {
        Vec3 k = normalize(target - from);
        double sigma = length(target - from);
        Event eye = frame.toWorld({tau, from}), at = frame.toWorld({tau - sigma, target});
        WorldRay ray;
        ray.origin = eye;
        ray.direction = frame.lookToWorld(k).direction;
        return Aimed{ray, eye.t - at.t};
    };
    auto junction = [&]() -> const Junction& { return js[size_t(rng() % js.size())]; };

    Leaks leaks;
    for (int n = 0; n < perKind; ++n) {
        const Junction& j = js[size_t(n) % js.size()];
        const Vec3 target = pointOn(j);
        Vec3 eye = centre + onSphere() * reach;
        for (int tries = 0; tries < 64 && !allFace(j, target, eye, 1); ++tries) eye = centre + onSphere() * reach;
        if (!allFace(j, target, eye, 1)) continue;
        const double tau = reach * (2 * u01(rng) - 1);

        // Camera ray: the first surface met from outside is a front face.
        Aimed c = aim(eye, target, tau);
        ConeHit hit;
        ++leaks.cameraRays;
        if (!vis.intersect(c.ray, &hit) || !vis.restFrameHit(c.ray, hit, 0).arrivedOnFront())
            ++leaks.camera;

        // Shadow ray: blocked before it passes the point aimed at.
        ++leaks.shadowRays;
        if (!vis.occluded(c.ray, c.s * (1 + 1e-3))) ++leaks.shadow;

        // Bounce ray: enter through a triangle's middle, then leave the inside of the surface
        // towards a junction on the far side; the first surface met from inside is a back face.
        const int f = j.faces[0];
        Vec3 mid;
        for (int k = 0; k < 3; ++k) mid += m.vertex(m.indices[3 * f + k]) / 3.0;
        Aimed in = aim(mid + triangleNormal(m, f) * reach, mid, tau);
        ConeHit first;
        if (!vis.intersect(in.ray, &first)) continue;
        const RestFrameHit h = vis.restFrameHit(in.ray, first, 0);
        if (!h.arrivedOnFront()) continue;
        const Vec3 inside = h.pBvh - h.ngBvh * h.offset;  // where spawn starts a ray going in
        const Junction* across = nullptr;
        Vec3 to;
        for (int tries = 0; tries < 64 && !across; ++tries) {
            const Junction& k = junction();
            to = pointOn(k);
            // Into the body through the surface it starts on, so that spawn starts it inside.
            if (allFace(k, to, inside, -1) && dot(normalize(to - inside), h.ngBvh) < -0.05) across = &k;
        }
        if (!across) continue;
        const Vec3 look = frame.lookToWorld(normalize(to - inside)).direction;
        WorldRay bounce = vis.spawn(h, look, vis.bvhLook(h.group, look));
        ConeHit out;
        ++leaks.bounceRays;
        if (!vis.intersect(bounce, &out) || vis.restFrameHit(bounce, out, 0).arrivedOnFront())
            ++leaks.bounce;
    }
    return leaks;
}

SceneDesc oneMesh(MeshDesc m) {
    SceneDesc d;
    d.materials.push_back(test::constantMaterial(BsdfKind::Lambert, 0.5));
    m.material = 0;
    d.meshes.push_back(std::move(m));
    return d;
}

TEST(Watertight, RaysAtSharedEdgesAndVerticesNeverGetInside) {
    std::vector<std::pair<std::string, SceneDesc>> meshes = {
        {"UV sphere 512 x 256", oneMesh(uvSphere(Vec3(0.3, -0.2, -4), 1.0, 512, 256, true))},
        {"cube", oneMesh(cube(Vec3(0.1, 0.2, 0.3), 0.7))}};
    SceneDesc blender = loadGltf(std::string(TERRELL_TEST_DATA) + "/blender_closed.glb");
    ASSERT_EQ(blender.meshes.size(), 3u);
    for (const MeshDesc& m : blender.meshes) meshes.push_back({"Blender " + m.nodeName, oneMesh(m)});

    const int perKind = 105000;  // × 5 meshes × 2 motions: a million of each kind
    Leaks total;
    for (const auto& [name, desc] : meshes)
        for (const Vec3& beta : {Vec3(), Vec3(0.54, 0, 0.72)}) {
            Leaks l = fire(desc, beta, perKind, 7);
            const std::string what = name + " at beta " + std::to_string(length(beta));
            EXPECT_EQ(l.camera, 0) << what << ": camera rays inside";
            EXPECT_EQ(l.bounce, 0) << what << ": bounce rays out";
            EXPECT_EQ(l.shadow, 0) << what << ": shadow rays through";
            total.cameraRays += l.cameraRays;
            total.shadowRays += l.shadowRays;
            total.bounceRays += l.bounceRays;
        }
    std::printf("rays aimed at shared edges and vertices: %ld camera, %ld shadow, %ld bounce\n",
                total.cameraRays, total.shadowRays, total.bounceRays);
    EXPECT_GE(total.cameraRays, 1000000);
    EXPECT_GE(total.shadowRays, 1000000);
    EXPECT_GE(total.bounceRays, 1000000);
}

// The four-lane test is the scalar test in each lane, bit for bit: the same hits, distances and
// barycentrics, on random triangles (many nearly degenerate or edge-on) and rays.
TEST(Watertight, FourLaneTestIsTheScalarTestInEachLane) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    int hits = 0;
    for (int n = 0; n < 200000; ++n) {
        TrianglePacket p;
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 9; ++k) p.v[k][j] = u(rng);
        if (n % 7 == 0) p.v[6][1] = p.v[0][1], p.v[7][1] = p.v[1][1];  // degenerate lanes
        if (n % 5 == 0) p.v[2][2] = p.v[5][2] = p.v[8][2];              // a triangle in a plane z = c
        const float o[3] = {2 * u(rng), 2 * u(rng), 2 * u(rng)};
        float d[3] = {u(rng), u(rng), u(rng)};
        if (n % 3 == 0) d[n % 9 / 3] = 0;
        const int lanes = 1 + n % 4;
        const RayShear r(o, d);
        TriangleHit four;
        const int lane = intersectWatertight4(r, p, lanes, 0.0f, 1e30f, &four);
        int nearest = -1;
        TriangleHit best;
        float tfar = 1e30f;
        for (int j = 0; j < lanes; ++j) {
            float a[3], b[3], c[3];
            p.corner(j, 0, a), p.corner(j, 1, b), p.corner(j, 2, c);
            TriangleHit one;
            if (intersectWatertight(r, a, b, c, 0.0f, tfar, &one)) nearest = j, best = one, tfar = one.t;
        }
        ASSERT_EQ(lane, nearest) << n;
        if (lane >= 0) {
            ++hits;
            EXPECT_EQ(std::memcmp(&four, &best, sizeof four), 0) << n;
        }
    }
    EXPECT_GT(hits, 3000);
}

// A ray nearly in a triangle's plane is accepted by edges a rounding step apart, while it
// crosses the plane anywhere along its length: the distance must still name a point of the
// triangle, as the barycentrics do (it was the plane's, up to 10⁴ units away).
TEST(Watertight, GrazingHitsStayOnTheirTriangle) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    long hits = 0;
    double worst = 0;
    for (int n = 0; n < 300000; ++n) {
        const Vec3 base(300 * u(rng), 300 * u(rng), 300 * u(rng));
        const Vec3 e1(10 * u(rng), 10 * u(rng), 0), e2(-10 * u(rng), 10 * u(rng), 0.001 * u(rng));
        float a[3], b[3], c[3];
        for (int k = 0; k < 3; ++k) a[k] = float(base[k]), b[k] = float(base[k] + e1[k]), c[k] = float(base[k] + e2[k]);
        // A point inside, and a direction 10⁻⁸…10⁻⁵ rad off the plane, from 50 units away.
        const double w1 = u(rng) * 0.5, w2 = u(rng) * 0.5;
        const Vec3 A(a[0], a[1], a[2]), B(b[0], b[1], b[2]), C(c[0], c[1], c[2]);
        const Vec3 target = A + (B - A) * w1 + (C - A) * w2;
        const Vec3 normal = normalize(cross(B - A, C - A));
        const Vec3 along = normalize(cross(normal, Vec3(u(rng) - 0.5, u(rng) - 0.5, 0.0)));
        const double angle = std::pow(10.0, -8 + 3 * u(rng));
        const Vec3 d = normalize(along * std::cos(angle) - normal * std::sin(angle));
        const Vec3 o = target - d * 50.0;
        const float of[3] = {float(o.x), float(o.y), float(o.z)}, df[3] = {float(d.x), float(d.y), float(d.z)};
        TriangleHit hit;
        if (!intersectWatertight(RayShear(of, df), a, b, c, 0.0f, 1e30f, &hit)) continue;
        ++hits;
        const Vec3 at = Vec3(of[0], of[1], of[2]) + Vec3(df[0], df[1], df[2]) * double(hit.t);
        const Vec3 named = A + (B - A) * double(hit.b1) + (C - A) * double(hit.b2);
        worst = std::max(worst, length(at - named));
    }
    EXPECT_GT(hits, 10000);
    EXPECT_LT(worst, 2 * 15.0) << "a hit's distance and its barycentrics name points this far apart";
}

}  // namespace
}  // namespace terrell
