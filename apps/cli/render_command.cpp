// terrell render: scene -> EXR (+ PNG preview).
#include <tbb/global_control.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "apps/cli/commands.h"
#include "apps/cli/options.h"
#include "apps/cli/progress.h"
#include "apps/cli/scene_setup.h"
#include "core/doppler_rule.h"
#include "core/motion_tolerance.h"
#include "core/renderer.h"
#include "core/scene.h"
#include "core/visibility.h"
#include "io/exposure.h"
#include "io/exr_writer.h"
#include "io/gltf_loader.h"
#include "io/image_output.h"
#include "spectral/photometry.h"
#include "spectral/rgb2spec.h"

namespace terrell::cli {

const char* const kRenderHelp =
    "usage: terrell render SCENE.gltf|.glb [options]\n"
    "\n"
    "Renders the scene with a spectral path tracer and writes an OpenEXR image whose RGB is\n"
    "converted from CIE XYZ by OpenColorIO. Bodies with extras.velocity (or --velocity) are\n"
    "treated as moving at that fraction of c (see README.md, 'Authoring motion').\n"
    "\n"
    "output:\n"
    "  -o, --output FILE.exr    EXR to write (default: SCENE's name with .exr, in the current folder)\n"
    "  --preview FILE.png       also write an 8-bit sRGB preview through the OCIO display\n"
    "  --exposure EV|auto       preview exposure in stops (default auto: the log-average luminance\n"
    "                           to middle grey 0.18, Reinhard et al. 2002; the EXR is never scaled)\n"
    "  --view NAME              OCIO view of the preview: Standard (default), 'ACES 1.0 - SDR Video'\n"
    "                           (filmic), Raw\n"
    "  --half                   store R, G, B as half floats (AOVs stay 32-bit)\n"
    "  --colorspace NAME        scene-linear OCIO colour space of the EXR's RGB, any case (default\n"
    "                           'Linear Rec.709 (sRGB)'; also 'ACEScg', 'ACES2065-1', 'CIE-XYZ-D65')\n"
    "  --ocio-config FILE       OpenColorIO config (default: $OCIO, else data/ocio/config.ocio)\n"
    "  --spectral START:END:STEP  spectral radiance channels S0.<nm>nm (Fichet et al. 2021 layout,\n"
    "                           W.m^-2.sr^-1.nm^-1), bins of STEP nm centred on START..END, within\n"
    "                           360..830 nm, e.g. 400:700:10; R, G, B are kept for preview\n"
    "  --aov LIST               extra channels, comma separated: alpha (A), depth (Z, world\n"
    "                           look-back distance of the first hit), normal (normal.XYZ), object\n"
    "                           (object.id, glTF node index or -1), doppler (doppler.D = nu_camera /\n"
    "                           nu_rest of the first hit), time (time.T, world emission time)\n"
    "\n"
    "image and sampling:\n"
    "  --width W, --height H    image size (default 640 wide, height from the camera's aspect)\n"
    "  --spp N                  samples per pixel (default 64)\n"
    "  --wavelengths N          wavelengths per path, 1..16 (default 4, hero + companions)\n"
    "  --max-depth N            bounces per path, 1 = direct light only (default 8)\n"
    "  --seed N                 random seed; same seed and options -> identical image (default 0)\n"
    "  --threads N              worker threads (default: all cores)\n"
    "\n"
    "scene:\n"
    "  --camera NAME            camera node to render (default: the scene's, else the first)\n"
    "  --time T                 camera time t_c in scene units of length (c = 1; default 0)\n"
    "  --frames N               a motion picture: N frames at camera times T + k DT, written as\n"
    "                           NAME.0000.exr, NAME.0001.exr, ... (and .png previews)\n"
    "  --frame-dt DT            camera time between frames (required with --frames)\n"
    "  --velocity NAME=bx,by,bz set node NAME (and children that inherit) moving at beta (|beta|<1)\n"
    "\n"
    "model (see README.md, 'Two models'):\n"
    "  --model NAME             lorentz (default): exact special relativity; sfarti2009: the 2009\n"
    "                           paper's prescription (= --geometry snapshot --doppler paper)\n"
    "  --geometry G             where moving bodies are seen: exact (backward light cone),\n"
    "                           snapshot (the paper's fused Lorentz-contracted snapshots),\n"
    "                           contracted (contracted at the camera time, no light delay),\n"
    "                           galilean (at the camera time, no relativity)\n"
    "  --doppler D              per-bounce shift: exact (rest-frame shading, D^5 radiance), paper\n"
    "                           (specular unshifted, diffuse and emitters by D_p with radiance x D_p),\n"
    "                           none. An explicit --geometry/--doppler overrides --model\n"
    "  --slice-dt DELTA         snapshot spacing delta (default: scene extent / 128)\n"
    "  --epsilon EPS            snapshot acceptance |S - j delta| < EPS (default delta/2; smaller\n"
    "                           leaves holes, larger smears)\n"
    "  --max-slices N           cap on the number of snapshots (default 2048; a warning says when hit)\n"
    "  --tolerance T            render at rest every velocity group whose motion changes radiance\n"
    "                           and apparent position by at most T (relative, radians; default\n"
    "                           1e-4, under a tenth of a pixel; 0 models every velocity)\n"
    "\n"
    "limits and safety:\n"
    "  --time-limit SECONDS     stop after this long (the first pass always completes) and write\n"
    "                           the image with the samples it has; its spp is in the metadata\n"
    "  --max-memory MIB         refuse scenes whose mesh data and BVHs need more than MIB MiB\n"
    "  --allow-external-files   allow buffer, image and spectrum URIs outside the scene's folder\n"
    "  Ctrl-C (SIGINT) or SIGTERM stops the render and writes the partial image (exit status 130).\n"
    "\n"
    "  --progress STYLE         auto (default: a bar on a terminal, else nothing), bar, log (a line\n"
    "                           per percent, at most one a second: for log files), none\n"
    "  -q, --quiet              no progress and no summary\n"
    "  -h, --help               this text\n"
    "\n"
    "examples:\n"
    "  terrell render data/scenes/terrell-cube.gltf -o cube.exr --preview cube.png\n"
    "  terrell render car.gltf --velocity Car=0,0,0.6 --aov alpha,doppler,time --spp 256\n"
    "  terrell render car.gltf --model sfarti2009 --slice-dt 0.1 -o paper.exr\n"
    "  terrell render car.gltf --frames 48 --frame-dt 0.25 -o anim/car.exr   (anim/car.0000.exr ...)\n"
    "\n"
    "Exit status: 0 on success, 1 for a bad scene, option or file (one line on stderr says which),\n"
    "130 when interrupted.\n";

namespace {

// SIGINT/SIGTERM stop the render between tiles; what was rendered is written (exit 130).
std::atomic<bool> interrupted{false};
extern "C" void onSignal(int) { interrupted.store(true); }

struct RenderOptions {
    std::string scene, output, preview, colorspace = "Linear Rec.709 (sRGB)", ocioConfig, camera;
    AovSet aovs;
    SpectralBins spectral;
    std::optional<double> exposure;  // EV of the preview; none: automatic (io/exposure.h)
    std::string view;                // OCIO view of the preview; empty: the display's default
    bool half = false, quiet = false;
    ProgressStyle progress = ProgressStyle::None;
    size_t maxMemory = 0;  // bytes
    int width = 0, height = 0, threads = 0, frames = 1;
    double time = 0, frameDt = 0;
    double tolerance = 1e-4;  // core/motion_tolerance.h
    LoadOptions load;
    RenderSettings settings;
    ModelSettings model;
};

RenderOptions parse(const std::vector<std::string>& argv) {
    RenderOptions o;
    o.settings.spp = 64;
    // --model sets both strategies; an explicit --geometry/--doppler overrides, in any order.
    ModelSettings model;
    std::optional<GeometryModel> geometry;
    std::optional<DopplerModel> doppler;
    std::optional<double> sliceDt, epsilon;
    std::optional<int> maxSlices;
    ProgressStyle progress = parseProgressStyle("--progress", "auto", isatty(STDERR_FILENO));
    Args a(argv);
    while (!a.done()) {
        std::string arg = a.next();
        if (arg == "-h" || arg == "--help") {
            std::fputs(kRenderHelp, stdout);
            std::exit(0);
        } else if (arg == "-o" || arg == "--output") o.output = a.value(arg);
        else if (arg == "--preview") o.preview = a.value(arg);
        else if (arg == "--half") o.half = true;
        else if (arg == "--colorspace") o.colorspace = a.value(arg);
        else if (arg == "--ocio-config") o.ocioConfig = a.value(arg);
        else if (arg == "--aov") o.aovs = AovSet::parse(a.value(arg));
        else if (arg == "--spectral") o.spectral = SpectralBins::parse(arg, a.value(arg));
        else if (arg == "--exposure") {
            std::string v = a.value(arg);
            if (v == "auto") o.exposure.reset();
            else o.exposure = parseDouble(arg, v);
        } else if (arg == "--view") o.view = a.value(arg);
        else if (arg == "--width") o.width = parseInt(arg, a.value(arg), 1, 16384);
        else if (arg == "--height") o.height = parseInt(arg, a.value(arg), 1, 16384);
        else if (arg == "--spp") o.settings.spp = parseInt(arg, a.value(arg), 1, 1 << 20);
        else if (arg == "--wavelengths")
            o.settings.wavelengths = parseInt(arg, a.value(arg), 1, kMaxWavelengths);
        else if (arg == "--max-depth")
            o.settings.integrator.maxDepth = parseInt(arg, a.value(arg), 1, 1000);
        else if (arg == "--seed") o.settings.seed = parseSeed(arg, a.value(arg));
        else if (arg == "--threads") o.threads = parseInt(arg, a.value(arg), 1, 1024);
        else if (arg == "--camera") o.camera = a.value(arg);
        else if (arg == "--time") o.time = parseDouble(arg, a.value(arg));
        else if (arg == "--frames") o.frames = parseInt(arg, a.value(arg), 1, 100000);
        else if (arg == "--model") model = ModelSettings::named(a.value(arg));
        else if (arg == "--geometry") geometry = parseGeometryModel(arg, a.value(arg));
        else if (arg == "--doppler") doppler = parseDopplerModel(arg, a.value(arg));
        else if (arg == "--slice-dt") {
            sliceDt = parseDouble(arg, a.value(arg));
            if (!(*sliceDt > 0)) throw InputError(arg + ": '" + std::to_string(*sliceDt) + "': must be > 0");
        } else if (arg == "--epsilon") {
            epsilon = parseDouble(arg, a.value(arg));
            if (!(*epsilon >= 0)) throw InputError(arg + ": '" + std::to_string(*epsilon) + "': must be >= 0");
        } else if (arg == "--max-slices") maxSlices = parseInt(arg, a.value(arg), 1, 1 << 20);
        else if (arg == "--frame-dt") o.frameDt = parseDouble(arg, a.value(arg));
        else if (arg == "--tolerance") {
            o.tolerance = parseDouble(arg, a.value(arg));
            if (!(o.tolerance >= 0 && o.tolerance < 1))
                throw InputError(arg + ": '" + std::to_string(o.tolerance) + "': must be in [0, 1)");
        }
        else if (arg == "--velocity") o.load.velocityOverrides.insert(parseVelocity(arg, a.value(arg)));
        else if (arg == "-q" || arg == "--quiet") o.quiet = true;
        else if (arg == "--progress") progress = parseProgressStyle(arg, a.value(arg), isatty(STDERR_FILENO));
        else if (arg == "--allow-external-files") o.load.allowExternalFiles = true;
        else if (arg == "--time-limit") {
            o.settings.timeLimit = parseDouble(arg, a.value(arg));
            if (!(o.settings.timeLimit > 0))
                throw InputError(arg + ": '" + std::to_string(o.settings.timeLimit) + "': must be > 0 seconds");
        } else if (arg == "--max-memory")
            o.maxMemory = size_t(parseInt(arg, a.value(arg), 1, 1 << 24)) << 20;
        else if (!arg.empty() && arg[0] == '-')
            throw InputError(arg + ": unknown option (see 'terrell help render')");
        else if (o.scene.empty()) o.scene = arg;
        else throw InputError("'" + arg + "': only one scene per render");
    }
    if (o.scene.empty()) throw InputError("render: no scene given (see 'terrell help render')");
    if (geometry) model.geometry = *geometry;
    if (doppler) model.doppler = *doppler;
    if (sliceDt) model.sliceDt = *sliceDt;
    if (epsilon) model.epsilon = *epsilon;
    if (maxSlices) model.maxSlices = *maxSlices;
    if ((sliceDt || epsilon || maxSlices) && model.geometry != GeometryModel::Snapshot)
        throw InputError(std::string(sliceDt ? "--slice-dt" : epsilon ? "--epsilon" : "--max-slices") +
                         ": only meaningful with --geometry snapshot (or --model sfarti2009)");
    o.model = model;
    o.progress = o.quiet ? ProgressStyle::None : progress;
    if (o.frames > 1 && o.frameDt == 0)
        throw InputError("--frames " + std::to_string(o.frames) +
                         ": needs --frame-dt (the camera time between frames); without it every "
                         "frame is the same image");
    if (o.frames == 1 && o.frameDt != 0)
        throw InputError("--frame-dt: only meaningful with --frames N (N > 1)");
    if (o.output.empty())
        o.output = std::filesystem::path(o.scene).stem().string() + ".exr";
    auto ext = [](const std::string& p) { return std::filesystem::path(p).extension().string(); };
    if (ext(o.output) != ".exr") throw InputError("--output: '" + o.output + "': must end in .exr");
    if (!o.preview.empty() && ext(o.preview) != ".png")
        throw InputError("--preview: '" + o.preview + "': must end in .png");
    return o;
}

std::string cell(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::string formatVec(const Vec3& v) {
    std::ostringstream s;
    s.precision(17);
    s << v.x << "," << v.y << "," << v.z;
    return s.str();
}

std::string frameName(const std::string& path, int frame, int frames) {
    if (path.empty() || frames <= 1) return path;
    std::filesystem::path p(path);
    char index[16];
    std::snprintf(index, sizeof index, ".%04d", frame);
    return (p.parent_path() / (p.stem().string() + index + p.extension().string())).string();
}

// What stays the same for every frame of a render command.
struct RenderContext {
    const RenderOptions& o;
    const Scene& scene;
    const Model& model;
    const CameraDesc& camera;
    std::string ocioConfig;
    MotionAtRest atRest;
    double buildSeconds = 0;
};

ImageOutput outputFor(const RenderContext& c, int frame, const RenderStats& stats, double time,
                      const std::vector<SpectrumLookupStats>& lookups) {
    const RenderOptions& o = c.o;
    const Scene& scene = c.scene;
    const Model& model = c.model;
    ImageOutput out;
    out.exrPath = frameName(o.output, frame, o.frames);
    out.pngPath = frameName(o.preview, frame, o.frames);
    out.colorspace = o.colorspace;
    out.halfFloat = o.half;
    out.strings["terrell:scene"] = o.scene;
    out.strings["terrell:sceneHash"] = scene.desc().contentHash;
    out.strings["terrell:model"] = model.settings.modelName();
    out.strings["terrell:geometry"] = model.visibility->name();
    out.strings["terrell:doppler"] = model.doppler->name();
    if (const SnapshotParameters* snap = model.visibility->snapshots()) {
        out.doubles["terrell:sliceDt"] = snap->sliceDt;
        out.doubles["terrell:epsilon"] = snap->epsilon;
        out.ints["terrell:slices"] = snap->slices;
        double pixels = double(o.width) * o.height;
        out.doubles["terrell:lostPixelShare"] = stats.lostPixels / pixels;
        out.doubles["terrell:smearedPixelShare"] = stats.smearedPixels / pixels;
    }
    out.strings["terrell:camera"] = c.camera.name;
    out.strings["terrell:aovs"] = o.aovs.names();
    out.strings["terrell:ocioConfig"] = c.ocioConfig;
    out.doubles["terrell:tolerance"] = o.tolerance;
    // The EXR is absolute (physics.md 8): Y = 1 is this many cd/m².
    out.doubles["terrell:luminancePerY"] = luminancePerY();
    out.ints["terrell:groupsAtRest"] = int(c.atRest.velocities.size());
    out.strings["terrell:seed"] = std::to_string(o.settings.seed);
    out.ints["terrell:spp"] = stats.sppCompleted;
    out.ints["terrell:wavelengths"] = o.settings.wavelengths;
    out.ints["terrell:maxDepth"] = o.settings.integrator.maxDepth;
    out.ints["terrell:nonFiniteSamples"] = int(std::min<uint64_t>(stats.nonFiniteSamples, INT32_MAX));
    out.ints["terrell:frame"] = frame;
    out.ints["terrell:sppRequested"] = o.settings.spp;
    out.ints["terrell:interrupted"] = stats.cancelled ? 1 : 0;
    out.ints["terrell:timeLimited"] = stats.timedOut ? 1 : 0;
    out.doubles["terrell:renderSeconds"] = stats.seconds;
    out.doubles["terrell:cameraTime"] = time;
    out.ints["terrell:velocityGroups"] = int(scene.groups().size());
    for (size_t g = 0; g < scene.groups().size(); ++g) {
        const Boost& b = scene.groups()[g].boost();
        out.strings["terrell:group" + std::to_string(g) + ":beta"] = formatVec(b.beta());
        out.doubles["terrell:group" + std::to_string(g) + ":gamma"] = b.gamma();
    }
    for (const auto& s : lookups)
        if (s.lookups)
            out.strings["terrell:outsideData:" + s.name] =
                std::to_string(s.outside) + "/" + std::to_string(s.lookups);
    return out;
}

// A short block: what was rendered, its cost, the files; the model; then the warnings, each
// kind on one line (stderr, like the progress bar).
void printSummary(const RenderContext& c, const RenderStats& stats,
                  const std::vector<std::string>& written,
                  const std::vector<SpectrumLookupStats>& lookups, double previewExposure) {
    const RenderOptions& o = c.o;
    const Scene& scene = c.scene;
    const Model& model = c.model;
    const double seconds = std::max(stats.seconds, 1e-9);
    std::string files;
    for (size_t i = 0; i < written.size() && i < 4; ++i) files += (i ? ", " : "") + written[i];
    if (written.size() > 4) files += ", ... (" + std::to_string(written.size()) + " files)";
    std::fprintf(stderr, "terrell: rendered %s\n", o.scene.c_str());
    std::fprintf(stderr, "  image   %d x %d%s, %d spp, %d wavelengths, max depth %d, camera '%s'\n",
                 o.width, o.height,
                 o.frames > 1 ? (" x " + std::to_string(o.frames) + " frames").c_str() : "",
                 stats.sppCompleted, o.settings.wavelengths, o.settings.integrator.maxDepth,
                 c.camera.name.c_str());
    std::fprintf(stderr, "  scene   %zu triangles, %zu velocity group%s, %zu lights, built in %.2f s\n",
                 scene.triangleCount(), scene.groups().size(), scene.groups().size() == 1 ? "" : "s",
                 scene.lights().size(), c.buildSeconds);
    std::fprintf(stderr, "  model   %s (geometry %s, Doppler %s)\n", model.settings.modelName().c_str(),
                 model.visibility->name(), model.doppler->name());
    if (const SnapshotParameters* q = model.visibility->snapshots()) {
        double pixels = double(o.width) * o.height * o.frames;
        std::fprintf(stderr,
                     "          %d snapshots, delta %.4g, epsilon %.4g: %.2f%% of pixels lost their hit, "
                     "%.2f%% were hit on more than one snapshot\n",
                     q->slices, q->sliceDt, q->epsilon, 100.0 * stats.lostPixels / pixels,
                     100.0 * stats.smearedPixels / pixels);
    }
    std::fprintf(stderr, "  time    %.2f s: %.3f M samples/s, %.2f M BVH queries/s\n", stats.seconds,
                 stats.cameraSamples / seconds / 1e6, stats.rays / seconds / 1e6);
    std::fprintf(stderr, "  wrote   %s (%s%s)\n", files.c_str(), o.colorspace.c_str(), o.half ? ", half" : "");
    if (!o.preview.empty())
        std::fprintf(stderr, "  preview exposure %+.2f EV%s, view '%s'\n", previewExposure,
                     o.exposure ? "" : " (auto: log-average luminance to 0.18)", o.view.c_str());

    std::vector<std::string> warnings;
    char buf[512];
    if (stats.cancelled || stats.timedOut) {
        std::snprintf(buf, sizeof buf, "%s after %d of %d spp: the image has the samples it got",
                      stats.cancelled ? "interrupted" : ("stopped by --time-limit " + cell(o.settings.timeLimit) + " s").c_str(),
                      stats.sppCompleted, o.settings.spp);
        warnings.push_back(buf);
    }
    if (!c.atRest.velocities.empty()) {
        std::string nodes;
        for (const auto& n : c.atRest.nodes) nodes += (nodes.empty() ? "'" : ", '") + n + "'";
        std::snprintf(buf, sizeof buf,
                      "%zu velocity group%s rendered at rest, %s motion changing the image by less "
                      "than --tolerance %g: %s",
                      c.atRest.velocities.size(), c.atRest.velocities.size() == 1 ? "" : "s",
                      c.atRest.velocities.size() == 1 ? "its" : "their", o.tolerance, nodes.c_str());
        warnings.push_back(buf);
    }
    if (stats.nonFiniteSamples) {
        std::snprintf(buf, sizeof buf, "%llu non-finite samples dropped (written as zero)",
                      (unsigned long long)stats.nonFiniteSamples);
        warnings.push_back(buf);
    }
    // Spectral lookups outside their tables' data (physics.md 7), largest share first.
    std::vector<const SpectrumLookupStats*> outside;
    for (const auto& s : lookups)
        if (s.outside) outside.push_back(&s);
    std::sort(outside.begin(), outside.end(), [](auto* a, auto* b) {
        return a->outside * double(b->lookups) > b->outside * double(a->lookups);
    });
    if (!outside.empty()) {
        std::string list;
        for (size_t i = 0; i < outside.size() && i < 3; ++i) {
            std::snprintf(buf, sizeof buf, "%s%s %.1f%%", i ? ", " : "", outside[i]->name.c_str(),
                          100.0 * double(outside[i]->outside) / double(std::max(1ULL, outside[i]->lookups)));
            list += buf;
        }
        if (outside.size() > 3) list += ", and " + std::to_string(outside.size() - 3) + " more";
        warnings.push_back(std::to_string(outside.size()) + " spectr" + (outside.size() == 1 ? "um" : "a") +
                           " looked up outside " + (outside.size() == 1 ? "its" : "their") +
                           " data (Doppler-shifted wavelengths): " + list +
                           " (terrell:outsideData:* in the EXR)");
    }
    if (!warnings.empty()) {
        std::fprintf(stderr, "warnings:\n");
        for (const auto& w : warnings) std::fprintf(stderr, "  %s\n", w.c_str());
    }
}

}  // namespace

int renderCommand(const std::vector<std::string>& argv) {
    RenderOptions o = parse(argv);
    std::unique_ptr<tbb::global_control> threads;
    if (o.threads > 0)
        threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                        size_t(o.threads));

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    // Everything that can fail on input fails before the render starts.
    auto named = [](const std::string& option, auto&& f) {
        try {
            return f();
        } catch (const InputError& e) {
            throw InputError(option + ": " + e.what());
        }
    };
    named("--output", [&] { checkWritable(frameName(o.output, 0, o.frames)); return 0; });
    if (!o.preview.empty())
        named("--preview", [&] { checkWritable(frameName(o.preview, 0, o.frames)); return 0; });
    const char* ocioEnv = std::getenv("OCIO");
    ColorPipeline colour = named(!o.ocioConfig.empty() ? "--ocio-config"
                                 : ocioEnv && *ocioEnv ? "$OCIO"
                                                       : "OpenColorIO config",
                                 [&] { return ColorPipeline(o.ocioConfig); });
    o.colorspace = colour.sceneLinearColorspace(o.colorspace);
    o.view = o.view.empty() ? colour.defaultView() : colour.view(o.view);
    preloadRgb2SpecTable();
    SceneDesc desc = loadGltf(o.scene, o.load);
    if (!o.quiet)
        for (const auto& w : desc.warnings) std::fprintf(stderr, "terrell: warning: %s\n", w.c_str());
    CameraDesc camDesc = chooseCamera(desc, o.camera, o.quiet);
    resolveApparentAnchors(desc, camDesc.position, o.time);
    resolveResolution(camDesc, &o.width, &o.height);

    // Groups whose motion cannot show are rendered at rest (core/motion_tolerance.h).
    const Camera firstCamera(camDesc, o.width, o.height, o.time);
    const ViewRange view = viewOf(firstCamera, o.time, o.time + (o.frames - 1) * o.frameDt);
    const MotionAtRest atRest = applyMotionTolerance(desc, view, o.tolerance);

    auto t0 = std::chrono::steady_clock::now();
    // The only InputError a scene or BVH build throws is the memory limit's.
    const std::string memoryOption = o.scene + ": --max-memory " + std::to_string(o.maxMemory >> 20);
    std::unique_ptr<Scene> built = named(memoryOption, [&] {
        return std::make_unique<Scene>(std::move(desc), o.maxMemory);
    });
    const Scene& scene = *built;
    // One model for every frame: its BVHs are built once, for the camera times of all frames.
    std::unique_ptr<Model> modelPtr =
        named(memoryOption, [&] { return std::make_unique<Model>(scene, o.model, view); });
    const Model& model = *modelPtr;
    double buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const RenderContext context{o, scene, model, camDesc, colour.configPath(), atRest, buildSeconds};
    if (scene.lights().empty() && !o.quiet)
        std::fprintf(stderr,
                     "terrell: warning: nothing in %s emits light (no KHR_lights_punctual light, no "
                     "emissive material, no environment): the image will be black; a light belongs "
                     "on a node as extensions.KHR_lights_punctual.light\n",
                     o.scene.c_str());
    if (const SnapshotParameters* q = model.visibility->snapshots(); q && q->capped && !o.quiet)
        std::fprintf(stderr,
                     "terrell: warning: snapshot fusion at delta %.4g needs more than %d snapshots "
                     "to reach %.4g from the camera; capped (--max-slices): light paths longer than "
                     "%.4g see no moving body\n",
                     q->sliceDt, q->slices, q->reach, q->slices * q->sliceDt);

    // A motion picture is the paper's sequence of snapshots t'_0 + k δ: one scene, one BVH per
    // velocity group, only the camera time changes.
    RenderStats total;
    std::vector<std::string> written;
    std::map<std::string, SpectrumLookupStats> lookupTotals;  // over all frames, for the summary
    double previewExposure = 0;
    for (int k = 0; k < o.frames; ++k) {
        double time = o.time + k * o.frameDt;
        Camera camera(camDesc, o.width, o.height, time);
        Film film(o.width, o.height, o.aovs, o.spectral);
        RenderStats stats;
        resetSpectrumLookupStats();  // each frame's metadata counts its own lookups
        {
            std::string label = o.frames > 1 ? "frame " + std::to_string(k + 1) + "/" +
                                                   std::to_string(o.frames)
                                             : "render";
            ProgressBar bar(label, o.progress);
            stats = render(scene, model, camera, o.settings, film, [&](double f) { bar.update(f); },
                           &interrupted);
        }
        std::vector<SpectrumLookupStats> lookups = allSpectrumLookupStats();
        for (const auto& s : lookups) {
            SpectrumLookupStats& t = lookupTotals[s.name];
            t.name = s.name;
            t.lookups += s.lookups;
            t.outside += s.outside;
        }
        // One exposure for a whole motion picture: the first frame's, so frames do not flicker.
        if (k == 0) previewExposure = o.exposure ? *o.exposure : autoExposure(film.xyz());
        ImageOutput out = outputFor(context, k, stats, time, lookups);
        out.previewExposure = previewExposure;
        out.previewView = o.view;
        out.doubles["terrell:previewExposure"] = previewExposure;
        out.ints["terrell:previewExposureAuto"] = o.exposure ? 0 : 1;
        out.strings["terrell:previewView"] = o.view;
        writeImages(film, colour, out);
        written.push_back(out.exrPath);
        if (!out.pngPath.empty()) written.push_back(out.pngPath);
        total.seconds += stats.seconds;
        total.rays += stats.rays;
        total.cameraSamples += stats.cameraSamples;
        total.nonFiniteSamples += stats.nonFiniteSamples;
        total.sppCompleted = stats.sppCompleted;
        total.lostPixels += stats.lostPixels;
        total.smearedPixels += stats.smearedPixels;
        total.timedOut = total.timedOut || stats.timedOut;
        if (stats.cancelled) {
            total.cancelled = true;
            break;  // the partial frame is written; no further frames
        }
    }
    std::vector<SpectrumLookupStats> lookups;
    for (const auto& [name, s] : lookupTotals) lookups.push_back(s);
    if (!o.quiet) printSummary(context, total, written, lookups, previewExposure);
    if (total.cancelled) {
        if (o.quiet)
            std::fprintf(stderr, "terrell: interrupted: wrote the partial image (%d spp completed)\n",
                         total.sppCompleted);
        return 130;
    }
    return 0;
}

}  // namespace terrell::cli
