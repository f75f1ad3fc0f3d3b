// terrell study sweep: the colour of one body as its speed changes. The body is the node named
// by --node with the children that inherit its velocity; for each β in A..B (N steps) along a
// direction it is rendered under one model or both, kept where the camera sees it (its pivot
// solved by pivotSeenAt, so the study follows the colour, not the body leaving the frame), and
// the mean colour of its pixels (or of --region) is charted on the CIE 1931 xy diagram with a
// contact sheet of the frames.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "apps/cli/study/study.h"
#include "core/scene.h"
#include "io/gltf_loader.h"
#include "io/exr_writer.h"

namespace terrell::cli::study {

namespace {

struct Region {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels [x0, x1) × [y0, y1); empty: the body's pixels
    bool empty() const { return x1 <= x0 || y1 <= y0; }
};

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
    std::set<int> bodyNodes;
    std::vector<bool> inBody(study.desc().meshes.size());
    for (size_t i = 0; i < study.desc().meshes.size(); ++i)
        if (study.desc().meshes[i].velocity.x == 0.5 && study.desc().meshes[i].velocity.y == 0 &&
            study.desc().meshes[i].velocity.z == 0) {
            inBody[i] = true;
            bodyNodes.insert(study.desc().meshes[i].node);
        }
    if (bodyNodes.empty()) throw InputError("--node: '" + node + "': has no mesh to measure");
    if (!region.empty() && (region.x1 > study.width() || region.y1 > study.height()))
        throw InputError("--region: outside the " + std::to_string(study.width()) + " x " +
                         std::to_string(study.height()) + " image");
    // The body as authored (without the probe velocity): where the camera sees it, and its
    // direction of motion unless --direction says otherwise.
    SceneDesc authored = loadGltf(o.scene, o.load);
    CameraDesc exposed = study.camera();
    resolveApparentAnchors(authored, exposed, o.time);
    Vec3 beta0, pivot0;
    for (size_t i = 0; i < authored.meshes.size(); ++i)
        if (inBody[i]) {
            beta0 = authored.meshes[i].velocity;
            pivot0 = authored.meshes[i].pivot;
        }
    if (!haveDirection) direction = length(beta0) > 0 ? normalize(beta0) : Vec3(1, 0, 0);
    const Vec3 camera = exposed.positionAt(o.time);
    const Vec3 seenAt = apparentPosition(pivot0, beta0, camera, o.time);

    std::vector<std::string> modelNames;
    if (models != "sfarti2009") modelNames.push_back("lorentz");
    if (models != "lorentz") modelNames.push_back("sfarti2009");
    std::filesystem::create_directories(study.path("frames"));
    std::vector<std::vector<std::string>> rows;
    std::printf("sweep: %s, node '%s' along (%.3g, %.3g, %.3g), %d x %d, %d spp\n\n", o.scene.c_str(),
                node.c_str(), direction.x, direction.y, direction.z, study.width(), study.height(), spp);
    std::printf("  %-10s %8s %8s %8s %10s %8s %7s\n", "model", "beta", "x", "y", "Y", "D", "pixels");
    for (const std::string& modelName : modelNames)
        for (int k = 0; k < steps; ++k) {
            double b = steps == 1 ? b0 : b0 + (b1 - b0) * k / (steps - 1);
            SceneDesc d = authored;
            Vec3 beta = direction * b;
            Vec3 pivot = keepPivot ? pivot0 : pivotSeenAt(seenAt, beta, camera, o.time);
            for (size_t i = 0; i < d.meshes.size(); ++i) {
                if (!inBody[i]) continue;
                MeshDesc& m = d.meshes[i];
                Vec3 by = pivot - m.pivot;
                for (size_t j = 0; j + 2 < m.positions.size(); j += 3)
                    for (int c = 0; c < 3; ++c) m.positions[j + c] = float(m.positions[j + c] + by[c]);
                m.pivot = pivot;
                m.velocity = beta;
            }
            Run run;
            run.model = ModelSettings::named(modelName);
            run.spp = spp;
            run.aovs.object = true;
            run.aovs.doppler = true;
            Scene scene(std::move(d));
            RunResult r = study.render(scene, run);
            const std::vector<float>* object = nullptr;
            const std::vector<float>* doppler = nullptr;
            for (const auto& ch : r.image.channels) {
                if (ch.name == "object.id") object = &ch.pixels;
                if (ch.name == "doppler.D") doppler = &ch.pixels;
            }
            double X = 0, Y = 0, Z = 0, D = 0;
            int count = 0;
            for (int y = 0; y < study.height(); ++y)
                for (int x = 0; x < study.width(); ++x) {
                    size_t i = size_t(y) * study.width() + x;
                    bool inside = region.empty() ? bodyNodes.count(int((*object)[i])) > 0
                                                 : x >= region.x0 && x < region.x1 &&
                                                       y >= region.y0 && y < region.y1;
                    if (!inside) continue;
                    X += r.xyz[3 * i];
                    Y += r.xyz[3 * i + 1];
                    Z += r.xyz[3 * i + 2];
                    D += (*doppler)[i];
                    ++count;
                }
            double sum = X + Y + Z;
            double cx = sum > 0 ? X / sum : std::nan(""), cy = sum > 0 ? Y / sum : std::nan("");
            double meanY = count ? Y / count : std::nan(""), meanD = count ? D / count : std::nan("");
            char frame[64];
            std::snprintf(frame, sizeof frame, "frames/%s-%03d.png", modelName.c_str(), k);
            // The frame as the preview shows it, for the contact sheet.
            std::vector<float> display = r.xyz;
            study.colour().xyzToDisplay(display.data(), display.size() / 3);
            writePng(study.path(frame), study.width(), study.height(), display);
            rows.push_back({modelName, cell(b), cell(cx), cell(cy), cell(meanY), cell(meanD), frame});
            std::printf("  %-10s %8.4f %8.4f %8.4f %10.5g %8.4f %7d\n", modelName.c_str(), b, cx, cy,
                        meanY, meanD, count);
        }
    study.writeCsv("results.csv", {"model", "beta", "x", "y", "Y", "doppler", "frame"}, rows);
    std::printf("\nwrote %s and %d frames in %s\n", study.path("results.csv").c_str(),
                int(rows.size()), study.path("frames").c_str());
    std::fflush(stdout);
    study.chart("sweep", "results.csv", "'" + node + "' in " + o.scene);
    if (o.chart)
        std::printf("wrote %s, %s and %s\n", study.path("chart.png").c_str(),
                    study.path("chart.svg").c_str(), study.path("chart-contact.png").c_str());
    return 0;
}

}  // namespace terrell::cli::study
