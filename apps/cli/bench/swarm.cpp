// terrell bench --swarm: many bodies, each with its own velocity (a swarm, traffic, an asteroid
// field): k spheres of 960 triangles (the "1k") in front of the camera, every one a
// velocity group of its own, rendered at 160 x 160. Reports each k's median time and samples per
// second, and two ratios, each the median over rounds of the ratio within a round: against k = 1,
// and against the same k bodies at rest (one group, one BVH), which is what the groups cost.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "apps/cli/bench/bench.h"
#include "apps/cli/bench/timing.h"
#include "core/camera.h"
#include "core/film.h"
#include "core/renderer.h"
#include "core/scene.h"
#include "core/visibility.h"

namespace terrell::cli {

namespace {

constexpr int kSegments = 32;
constexpr int kTrianglesPerBody = 2 * kSegments * (kSegments / 2 - 1);  // 960

// The render both sections time: 160 x 160 pixels, 8 spp, at most 3 bounces, from the origin.
struct BenchRender {
    static constexpr int kSide = 160, kSpp = 8, kMaxDepth = 3;
    Camera camera;
    RenderSettings settings;

    explicit BenchRender(const char* name) : camera(cameraNamed(name), kSide, kSide, 0.0) {
        settings.spp = kSpp;
        settings.integrator.maxDepth = kMaxDepth;
    }
    // One render on a fresh film: its statistics.
    RenderStats operator()(const Scene& scene, const Model& model) const {
        Film film(kSide, kSide, AovSet{});
        return render(scene, model, camera, settings, film);
    }
    // The header's description and the JSON's, beside the section's own.
    static std::string description() {
        return std::to_string(kSide) + " x " + std::to_string(kSide) + ", " + std::to_string(kSpp) +
               " spp, max depth " + std::to_string(kMaxDepth);
    }
    static nlohmann::json json() {
        return {{"image", {kSide, kSide}}, {"spp", kSpp}, {"max_depth", kMaxDepth}};
    }

private:
    static CameraDesc cameraNamed(const char* name) {
        CameraDesc cam;
        cam.name = name;
        cam.yfov = 0.75;
        return cam;
    }
};

// A UV sphere of 2·seg·(seg/2 − 1) triangles, rest shape at `centre`.
MeshDesc sphere(const Vec3& centre, double radius, int seg) {
    MeshDesc m;
    m.material = 0;
    m.pivot = centre;
    const int rings = seg / 2;
    for (int r = 0; r <= rings; ++r)
        for (int s = 0; s <= seg; ++s) {
            double th = kPi * r / rings, ph = 2 * kPi * s / seg;
            Vec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
            Vec3 p = centre + n * radius;
            m.positions.insert(m.positions.end(), {float(p.x), float(p.y), float(p.z)});
            m.normals.insert(m.normals.end(), {float(n.x), float(n.y), float(n.z)});
        }
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < seg; ++s) {
            uint32_t a = r * (seg + 1) + s, b = a + seg + 1;
            if (r != 0) m.indices.insert(m.indices.end(), {a, a + 1, b});
            if (r != rings - 1) m.indices.insert(m.indices.end(), {a + 1, b + 1, b});
        }
    return m;
}

// k bodies on a jittered grid filling the view 30 m away, each seen where it is placed, with a
// velocity of its own (a hash of its index: up to 0.6 c in any direction), or the same bodies
// at rest where the moving ones are seen.
SceneDesc swarm(int k, bool moving) {
    SceneDesc d;
    MaterialDesc grey;
    grey.bsdf = BsdfKind::Lambert;
    grey.hasSpectralReflectance = true;
    grey.reflectance = Spectrum::constant(0.6);
    d.materials.push_back(grey);
    d.hasEnvironment = true;
    d.environment = Spectrum::constant(1.0);
    int side = int(std::ceil(std::sqrt(double(k))));
    double spacing = 24.0 / side;
    auto hash = [](uint64_t x) {
        x ^= x >> 33;
        x *= 0xff51afd7ed558ccdULL;
        x ^= x >> 33;
        return double(x % 100000) / 100000.0;
    };
    for (int i = 0; i < k; ++i) {
        Vec3 q((i % side - 0.5 * (side - 1)) * spacing, (i / side - 0.5 * (side - 1)) * spacing,
               -30 + 4 * (hash(3 * i) - 0.5));
        Vec3 beta(hash(3 * i + 1) - 0.5, hash(3 * i + 2) - 0.5, hash(7 * i + 5) - 0.5);
        beta = normalize(beta) * (0.1 + 0.5 * hash(11 * i + 1));
        // Moving, each is placed so that the camera sees it at q; at rest it stands at q.
        Vec3 pivot = moving ? pivotSeenAt(q, beta, Vec3(), 0.0) : q;
        MeshDesc m = sphere(pivot, 0.35 * spacing, kSegments);
        m.velocity = moving ? beta : Vec3();
        d.meshes.push_back(std::move(m));
    }
    return d;
}

// One body 30 m away in view whose world line zig-zags through `pieces` uniform pieces over the
// 60 m of time before the camera's exposure (every piece a velocity group with its window,
// physics.md 13), or in uniform motion at the pieces' speed, seen at the same place.
SceneDesc zigzag(int pieces) {
    SceneDesc d = swarm(1, false);
    const Vec3 q(0, 0, -30);
    MeshDesc body = sphere(q, 3.0, kSegments);
    if (pieces <= 1) {
        const Vec3 beta(0.5, 0, 0);
        body = sphere(pivotSeenAt(q, beta, Vec3(), 0.0), 3.0, kSegments);
        body.velocity = beta;
    } else {
        std::vector<double> t;
        std::vector<Vec3> x;
        const double span = 60.0 / pieces, a = 0.25 * span;  // |β| = 2a/span = 0.5
        for (int k = 0; k <= pieces; ++k) {
            t.push_back(-60 + k * span);
            x.push_back(q + Vec3(k % 2 ? a : -a, 0, 0));
        }
        body.worldLine = std::make_shared<const WorldLine>(WorldLine::linear(t, x, "zigzag"));
    }
    d.meshes[0] = std::move(body);
    expandWorldLines(d);
    return d;
}

}  // namespace

// A world line of 2, 16 and 128 pieces against one uniform motion: what the pieces cost.
nlohmann::json benchPieces(int repeat) {
    std::printf("world lines: one body of %d triangles whose motion changes 2, 16 and 128 times over "
                "the light it sends the camera, against uniform motion; %s, median of %d, "
                "interleaved\n\n", kTrianglesPerBody, BenchRender::description().c_str(), repeat);
    const BenchRender bench("pieces");
    struct Line {
        int pieces;
        std::unique_ptr<Scene> scene;
        std::unique_ptr<Model> model;
        int run = 0;
    };
    std::vector<Line> lines;
    for (int p : {1, 2, 16, 128}) {
        Line l{p, std::make_unique<Scene>(zigzag(p)), nullptr};
        l.model = std::make_unique<Model>(*l.scene, ModelSettings{}, viewOf(bench.camera));
        lines.push_back(std::move(l));
    }
    Interleaved runs;
    for (Line& l : lines)
        l.run = runs.addTimed([&] { return bench(*l.scene, *l.model).seconds; });
    runs.run(repeat);
    std::printf("  %8s %8s %10s %16s\n", "pieces", "groups", "seconds", "time vs uniform");
    nlohmann::json rows = nlohmann::json::array();
    for (const Line& l : lines) {
        const double t = runs.median(l.run), vs = runs.medianRatio(l.run, lines[0].run);
        std::printf("  %8s %8zu %10.4f %16.2f\n", l.pieces == 1 ? "uniform" : std::to_string(l.pieces).c_str(),
                    l.scene->groups().size(), t, vs);
        rows.push_back({{"pieces", l.pieces}, {"groups", l.scene->groups().size()}, {"seconds", t}, {"vs_uniform", vs}});
    }
    std::printf("\n");
    nlohmann::json out = BenchRender::json();
    out["triangles"] = kTrianglesPerBody;
    out["rows"] = rows;
    return out;
}

nlohmann::json benchSwarm(int repeat, int maxBodies) {
    std::printf("many velocity groups: k spheres of %d triangles, each its own group, %s, median "
                "of %d, every k and both kinds interleaved; ratios are medians of same-round "
                "ratios\n\n", kTrianglesPerBody, BenchRender::description().c_str(), repeat);
    const BenchRender bench("swarm");
    // Every k's scenes are built first and all renders run in one interleaved set, so that the
    // ratio to k = 1 compares renders made in the same round, as the ratio to the bodies at
    // rest does.
    struct Swarm {
        int k;
        std::unique_ptr<Scene> moving, still;
        std::unique_ptr<Model> movingModel, stillModel;
        RenderStats stats;
        int inMotion = 0, atRest = 0;
    };
    std::vector<Swarm> swarms;
    for (int k = 1; k <= maxBodies; k *= 4) {
        Swarm w{k, std::make_unique<Scene>(swarm(k, true)), std::make_unique<Scene>(swarm(k, false)),
                nullptr, nullptr, {}};
        w.movingModel = std::make_unique<Model>(*w.moving, ModelSettings{}, viewOf(bench.camera));
        w.stillModel = std::make_unique<Model>(*w.still, ModelSettings{}, viewOf(bench.camera));
        swarms.push_back(std::move(w));
    }
    Interleaved runs;
    for (Swarm& w : swarms) {
        w.inMotion = runs.addTimed([&] {
            w.stats = bench(*w.moving, *w.movingModel);
            return w.stats.seconds;
        });
        w.atRest = runs.addTimed([&] { return bench(*w.still, *w.stillModel).seconds; });
    }
    runs.run(repeat);
    std::printf("  %6s %10s %12s %14s %16s\n", "k", "seconds", "M samples/s", "time vs k = 1",
                "time vs at rest");
    nlohmann::json rows = nlohmann::json::array();
    for (const Swarm& w : swarms) {
        const double t = runs.median(w.inMotion), tStill = runs.median(w.atRest);
        const double vsFirst = runs.medianRatio(w.inMotion, swarms[0].inMotion);
        const double vsRest = runs.medianRatio(w.inMotion, w.atRest);
        const double rate = w.stats.cameraSamples / t / 1e6;
        std::printf("  %6d %10.4f %12.3f %14.2f %16.2f\n", w.k, t, rate, vsFirst, vsRest);
        rows.push_back({{"k", w.k},
                        {"triangles", w.moving->triangleCount()},
                        {"seconds", t},
                        {"at_rest_seconds", tStill},
                        {"m_samples_per_s", rate},
                        {"vs_k1", vsFirst},
                        {"vs_at_rest", vsRest}});
    }
    std::printf("\n");
    nlohmann::json out = BenchRender::json();
    out["triangles_per_body"] = kTrianglesPerBody;
    out["rows"] = rows;
    return out;
}

}  // namespace terrell::cli
