// terrell study sweep: the colour of one body as its speed changes. The body is the node named
// by --node with the children that inherit its velocity; for each β in A..B (N steps) along a
// direction it is rendered under one model or both, kept where the camera sees it (its pivot
// solved by pivotSeenAt, so the study follows the colour, not the body leaving the frame), and
// the mean colour of its pixels (or of --region) is charted on the CIE 1931 xy diagram with a
// contact sheet of the frames. When --node names the camera's node, the camera flies instead
// (physics.md 10) through the scene as authored, kept where it is at the exposure: the mean
// colour of the whole image (or of --region) as the observer's speed changes, and where the
// brightest body is seen.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "apps/cli/study/study.h"
#include "apps/job/scene_setup.h"
#include "core/scene.h"
#include "io/gltf_loader.h"
#include "io/exr_writer.h"

namespace terrell::cli::study {

namespace {

struct Region {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels [x0, x1) × [y0, y1); empty: the body's pixels
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

// What one frame of the sweep measured: the mean colour of the measured pixels (chromaticity
// of their summed XYZ, mean Y), the mean Doppler factor of those that hit a surface, and the
// centroid (pixels) of the followed body's pixels, its apparent position; the standard errors
// of x, y and mean Y from the pixels' error bars (docs/physics.md 12: pixels independent, which
// overstates them a little where the sampler stratifies neighbours jointly).
struct Measure {
    double x = std::nan(""), y = std::nan(""), meanY = std::nan(""), meanD = std::nan("");
    double seX = std::nan(""), seY = std::nan(""), seMeanY = std::nan("");
    double cx = std::nan(""), cy = std::nan("");
    int pixels = 0;
};

const std::vector<float>& channel(const RunResult& r, const char* name) {
    if (const ExrChannel* c = r.image.channel(name)) return c->pixels;
    throw std::logic_error(std::string("sweep: no ") + name + " channel");
}

// `measured(x, y)`: the pixels averaged; `followed(id)`: the object ids of the body located.
template <class Measured, class Followed>
Measure measure(const RunResult& r, int width, int height, Measured measured, Followed followed) {
    const std::vector<float>& object = channel(r, "object.id");
    const std::vector<float>& doppler = channel(r, "doppler.D");
    double X = 0, Y = 0, Z = 0, D = 0, sx = 0, sy = 0;
    double cov[6] = {0, 0, 0, 0, 0, 0};  // of the sums X, Y, Z: XX, YY, ZZ, XY, XZ, YZ
    int hits = 0, body = 0;
    Measure m;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            size_t i = size_t(y) * width + x;
            if (followed(int(object[i]))) {
                sx += x + 0.5;
                sy += y + 0.5;
                ++body;
            }
            if (!measured(x, y, int(object[i]))) continue;
            X += r.xyz[3 * i];
            Y += r.xyz[3 * i + 1];
            Z += r.xyz[3 * i + 2];
            for (int c = 0; c < 6; ++c) cov[c] += r.errors[i].covariance[c];
            if (object[i] >= 0) {
                D += doppler[i];
                ++hits;
            }
            ++m.pixels;
        }
    const double sum = X + Y + Z;
    if (sum > 0) {
        m.x = X / sum, m.y = Y / sum;
        // x = X / S, y = Y / S, S = X + Y + Z: gradients ∂x = (S − X, −X, −X) / S², ∂y alike.
        const double gx[3] = {(sum - X) / (sum * sum), -X / (sum * sum), -X / (sum * sum)};
        const double gy[3] = {-Y / (sum * sum), (sum - Y) / (sum * sum), -Y / (sum * sum)};
        const double C[3][3] = {{cov[0], cov[3], cov[4]}, {cov[3], cov[1], cov[5]}, {cov[4], cov[5], cov[2]}};
        double vx = 0, vy = 0;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) {
                vx += gx[a] * C[a][b] * gx[b];
                vy += gy[a] * C[a][b] * gy[b];
            }
        m.seX = std::sqrt(vx);
        m.seY = std::sqrt(vy);
    }
    if (m.pixels) {
        m.meanY = Y / m.pixels;
        m.seMeanY = std::sqrt(cov[1]) / m.pixels;
    }
    if (hits) m.meanD = D / hits;
    if (body) m.cx = sx / body, m.cy = sy / body;
    return m;
}

// The object id with the most light in the image (-1 for none): the body a camera sweep follows.
int brightestObject(const RunResult& r) {
    const std::vector<float>& object = channel(r, "object.id");
    std::map<int, double> light;
    for (size_t i = 0; i < object.size(); ++i)
        if (object[i] >= 0) light[int(object[i])] += r.xyz[3 * i + 1];
    int best = -1;
    for (const auto& [id, y] : light)
        if (best < 0 || y > light[best]) best = id;
    return best;
}

}  // namespace

int sweep(const std::vector<std::string>& argv) {
    CommonOptions o;
    std::string node, models = "both", betas;
    Vec3 direction;
    bool haveDirection = false, keepPivot = false;
    int spp = 64;
    Region region;
    Args a(argv);
    while (!a.done()) {
        std::string arg = a.next();
        if (parseCommon(a, arg, o)) continue;
        if (arg == "--node") node = a.value(arg);
        else if (arg == "--beta") betas = a.value(arg);
        else if (arg == "--direction") {
            std::string v = a.value(arg);
            std::string s = v;
            for (char& c : s)
                if (c == ',') c = ' ';
            double x, y, z;
            char extra;
            if (std::sscanf(s.c_str(), "%lf %lf %lf %c", &x, &y, &z, &extra) != 3)
                throw InputError(arg + ": '" + v + "': expected x,y,z");
            if (!(x * x + y * y + z * z > 0)) throw InputError(arg + ": '" + v + "': must not be zero");
            direction = normalize(Vec3(x, y, z));
            haveDirection = true;
        } else if (arg == "--model") {
            models = a.value(arg);
            if (models != "both" && models != "lorentz" && models != "sfarti2009")
                throw InputError(arg + ": '" + models + "': expected lorentz, sfarti2009 or both");
        } else if (arg == "--spp") spp = parseInt(arg, a.value(arg), 1, 1 << 16);
        else if (arg == "--anchor") {
            std::string v = a.value(arg);
            if (v != "apparent" && v != "t0")
                throw InputError(arg + ": '" + v + "': expected apparent (default) or t0");
            keepPivot = v == "t0";
        } else if (arg == "--region") {
            std::string v = a.value(arg);
            char extra;
            if (std::sscanf(v.c_str(), "%d,%d,%d,%d%c", &region.x0, &region.y0, &region.x1, &region.y1,
                            &extra) != 4 || region.empty() || region.x0 < 0 || region.y0 < 0)
                throw InputError(arg + ": '" + v + "': expected X0,Y0,X1,Y1 with X0 < X1, Y0 < Y1");
        } else {
            throw InputError(arg + ": unknown option (see 'terrell help study')");
        }
    }
    if (node.empty()) throw InputError("study sweep: --node NAME is required");
    if (betas.empty()) throw InputError("study sweep: --beta A:B:N is required");
    double b0, b1;
    int steps;
    char extra;
    if (std::sscanf(betas.c_str(), "%lf:%lf:%d%c", &b0, &b1, &steps, &extra) != 3 || steps < 1 ||
        !(std::abs(b0) < 1) || !(std::abs(b1) < 1) || (steps == 1 && b0 != b1))
        throw InputError("--beta: '" + betas + "': expected A:B:N with |A|, |B| < 1 and N >= 1");

    // Which meshes make the body: those that take a velocity given to `node` (the loader applies
    // it to the node and the children that inherit it).
    CommonOptions probe = o;
    probe.load.velocityOverrides[node] = Vec3(0.5, 0, 0);
    Study study(probe, "sweep");
    if (!region.empty() && (region.x1 > study.width() || region.y1 > study.height()))
        throw InputError("--region: outside the " + std::to_string(study.width()) + " x " +
                         std::to_string(study.height()) + " image");
    // The node named is the camera's: the camera flies, under the exact model alone.
    const bool flying = study.camera().name == node;
    if (flying && models == "sfarti2009")
        throw InputError("--model: 'sfarti2009': '" + node + "' is the camera, and a moving camera "
                         "needs the exact model (lorentz; physics.md 10)");
    std::set<int> bodyNodes;
    std::vector<bool> inBody(study.desc().meshes.size());
    for (size_t i = 0; i < study.desc().meshes.size() && !flying; ++i)
        if (study.desc().meshes[i].velocity.x == 0.5 && study.desc().meshes[i].velocity.y == 0 &&
            study.desc().meshes[i].velocity.z == 0) {
            inBody[i] = true;
            bodyNodes.insert(study.desc().meshes[i].node);
        }
    if (!flying && bodyNodes.empty()) throw InputError("--node: '" + node + "': has no mesh to measure");
    // The scene and the camera as authored (without the probe velocity): where the camera is
    // and sees the body, and the direction of motion unless --direction says otherwise.
    SceneDesc authored = loadGltf(o.scene, o.load);
    CameraDesc exposed = chooseCamera(authored, o.camera, true);
    resolveApparentAnchors(authored, exposed, o.time);
    Vec3 beta0, pivot0;
    for (size_t i = 0; i < authored.meshes.size(); ++i)
        if (inBody[i]) {
            beta0 = authored.meshes[i].velocity;
            pivot0 = authored.meshes[i].pivot;
        }
    if (flying) beta0 = exposed.velocity;
    if (!haveDirection)
        direction = flying ? exposed.forward : length(beta0) > 0 ? normalize(beta0) : Vec3(1, 0, 0);
    const Vec3 camera = exposed.positionAt(o.time);
    const Vec3 seenAt = apparentPosition(pivot0, beta0, camera, o.time);

    std::vector<std::string> modelNames;
    if (models != "sfarti2009") modelNames.push_back("lorentz");
    if (models != "lorentz" && !flying) modelNames.push_back("sfarti2009");
    std::filesystem::create_directories(study.path("frames"));
    std::vector<std::vector<std::string>> rows;
    std::printf("sweep: %s, %s '%s' along (%.3g, %.3g, %.3g), %d x %d, %d spp\n", o.scene.c_str(),
                flying ? "the camera" : "node", node.c_str(), direction.x, direction.y, direction.z,
                study.width(), study.height(), spp);
    if (flying && models == "both")
        std::printf("  (sfarti2009 skipped: a moving camera needs the exact model, physics.md 10)\n");
    // A camera sweep renders one scene, and follows the body brightest at the first speed.
    std::optional<Scene> still;
    if (flying) still.emplace(authored);
    int followed = -1;
    std::printf("\n  %-10s %8s %8s %8s %10s %8s %7s %7s %7s\n", "model", "beta", "x", "y", "Y", "D",
                "pixels", "cx", "cy");
    for (const std::string& modelName : modelNames)
        for (int k = 0; k < steps; ++k) {
            double b = steps == 1 ? b0 : b0 + (b1 - b0) * k / (steps - 1);
            const Vec3 beta = direction * b;
            Run run;
            run.model = ModelSettings::named(modelName);
            run.spp = spp;
            run.aovs.object = true;
            run.aovs.doppler = true;
            RunResult r;
            if (flying) {
                // Kept where it is at the exposure (or, --anchor t0, at world time 0).
                CameraDesc c = exposed;
                c.velocity = beta;
                if (!keepPivot) c.position = camera - beta * o.time;
                r = study.render(*still, run, c, study.width(), study.height(), o.time);
                if (followed < 0) followed = brightestObject(r);
            } else {
                SceneDesc d = authored;
                Vec3 pivot = keepPivot ? pivot0 : pivotSeenAt(seenAt, beta, camera, o.time);
                for (size_t i = 0; i < d.meshes.size(); ++i) {
                    if (!inBody[i]) continue;
                    moveBody(d.meshes[i], pivot);
                    d.meshes[i].velocity = beta;
                }
                r = study.render(Scene(std::move(d)), run);
            }
            // The body's pixels, or the region; a flying camera's whole image, sky included.
            auto followedBody = [&](int id) {
                return flying ? id >= 0 && id == followed : bodyNodes.count(id) > 0;
            };
            auto measured = [&](int x, int y, int id) {
                return !region.empty() ? region.contains(x, y) : flying || followedBody(id);
            };
            const Measure m = measure(r, study.width(), study.height(), measured, followedBody);
            char frame[64];
            std::snprintf(frame, sizeof frame, "frames/%s-%03d.png", modelName.c_str(), k);
            // The frame as the preview shows it, for the contact sheet.
            std::vector<float> display = r.xyz;
            study.colour().xyzToDisplay(display.data(), display.size() / 3);
            writePng(study.path(frame), study.width(), study.height(), display);
            rows.push_back({modelName, cell(b), cell(m.x), cell(m.y), cell(m.meanY), cell(m.meanD), frame,
                            cell(m.cx), cell(m.cy), cell(m.seX), cell(m.seY), cell(m.seMeanY)});
            std::printf("  %-10s %8.4f %8.4f %8.4f %10.5g %8.4f %7d %7.2f %7.2f\n", modelName.c_str(), b,
                        m.x, m.y, m.meanY, m.meanD, m.pixels, m.cx, m.cy);
        }
    for (const MeshDesc& m : authored.meshes)
        if (flying && m.node == followed) {
            std::printf("\n  cx, cy: where the brightest body, '%s', is seen (pixels)\n", m.nodeName.c_str());
            break;
        }
    study.writeCsv("results.csv",
                   {"model", "beta", "x", "y", "Y", "doppler", "frame", "centroid_x", "centroid_y", "x_se",
                    "y_se", "Y_se"},
                   rows);
    std::printf("\nwrote %s and %d frames in %s\n", study.path("results.csv").c_str(),
                int(rows.size()), study.path("frames").c_str());
    std::fflush(stdout);
    study.chart("sweep", "results.csv", (flying ? "the camera '" : "'") + node + "' in " + o.scene);
    if (o.chart)
        std::printf("wrote %s, %s and %s\n", study.path("chart.png").c_str(),
                    study.path("chart.svg").c_str(), study.path("chart-contact.png").c_str());
    return 0;
}

}  // namespace terrell::cli::study
