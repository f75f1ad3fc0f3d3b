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
#include "apps/job/render_job.h"
#include "apps/job/render_options.h"
#include "apps/job/scene_setup.h"
#include "core/doppler_rule.h"
#include "core/motion_tolerance.h"
#include "core/renderer.h"
#include "core/scene.h"
#include "core/visibility.h"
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
    "                           nu_rest of the first hit), time (time.T, world emission time),\n"
    "                           stderr (stderr.X/Y/Z, and stderr.<bin> with --spectral: the\n"
    "                           standard error of each pixel's mean, docs/physics.md 12)\n"
    "\n"
    "image and sampling:\n"
    "  --width W, --height H    image size (default 640 wide, height from the camera's aspect)\n"
    "  --spp N                  samples per pixel (default 64)\n"
    "  --wavelengths N          wavelengths per path, 1..16 (default 4, hero + companions)\n"
    "  --max-depth N            bounces per path, 1 = direct light only (default 8)\n"
    "  --light-sampling S       how light from emitters and the sky is found: mis (next-event\n"
    "                           estimation and BSDF sampling, MIS-weighted; default), bsdf (BSDF\n"
    "                           sampling alone) or light (next-event estimation alone where it\n"
    "                           can sample): three unbiased estimates of the same image\n"
    "  --seed N                 random seed; same seed and options -> identical image (default 0)\n"
    "  --samples A:B            render only the sample indices [A, B) of every pixel (B <= --spp):\n"
    "                           a part of the --spp render, for 'terrell merge'\n"
    "  --crop X0,Y0,X1,Y1       render only the pixels [X0, X1) x [Y0, Y1) of the image (a tile, its\n"
    "                           data window in the full display window), for 'terrell merge'\n"
    "  --resume PART.exr        continue a render cut short (Ctrl-C, --time-limit, a checkpoint)\n"
    "                           or a part, given the same options: equals the uninterrupted render\n"
    "  --checkpoint SECONDS     write the image so far (with its film state) to the output this\n"
    "                           often, between passes: a killed render resumes from it\n"
    "  --threads N              worker threads (default: all cores)\n"
    "\n"
    "scene:\n"
    "  --camera NAME            camera node to render (default: the scene's, else the first)\n"
    "  --time T                 camera time t_c in scene units of length (c = 1; default 0)\n"
    "  --frames N               a motion picture: N frames at camera times T + k DT, written as\n"
    "                           NAME.0000.exr, NAME.0001.exr, ... (and .png previews)\n"
    "  --frame-dt DT            camera time between frames (required with --frames)\n"
    "  --frame-range K0:K1      render only frames K0 .. K1-1 of --frames (frame-parallel jobs)\n"
    "  --velocity NAME=bx,by,bz set node NAME (and children that inherit) moving at beta (|beta|<1)\n"
    "  --camera-velocity bx,by,bz  the camera moving at beta through the scene (physics.md 10)\n"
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
    "  --target-error E         render passes until the image's estimated mean CIEDE2000 against its\n"
    "                           converged value is below E (docs/physics.md 12); --spp is the cap\n"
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
    "  terrell render car.gltf --spp 256 --samples 0:128 -o a.exr   (and 128:256 -o b.exr elsewhere;\n"
    "                                                                  terrell merge car.exr a.exr b.exr)\n"
    "\n"
    "Exit status: 0 on success, 1 for a bad scene, option or file (one line on stderr says which),\n"
    "130 when interrupted.\n";

namespace {

// SIGINT/SIGTERM stop the render between tiles; what was rendered is written (exit 130).
std::atomic<bool> interrupted{false};
extern "C" void onSignal(int) { interrupted.store(true); }

// The command line's request (apps/job/render_job.h) and what only a terminal needs.
struct RenderOptions {
    RenderRequest request;
    bool quiet = false;
    int threads = 0;
    ProgressStyle progress = ProgressStyle::None;
};

RenderOptions parse(const std::vector<std::string>& argv) {
    RenderOptions o;
    RenderRequestBuilder b;
    ProgressStyle progress = parseProgressStyle("--progress", "auto", isatty(STDERR_FILENO));
    Args a(argv);
    while (!a.done()) {
        std::string arg = a.next();
        if (arg == "-h" || arg == "--help") {
            std::fputs(kRenderHelp, stdout);
            std::exit(0);
        } else if (arg == "-q" || arg == "--quiet") o.quiet = true;
        else if (arg == "--progress") progress = parseProgressStyle(arg, a.value(arg), isatty(STDERR_FILENO));
        else if (RenderRequestBuilder::isFlag(arg)) b.flag(arg);
        else if (RenderRequestBuilder::takesValue(arg)) b.set(arg, a.value(arg));
        else if (!arg.empty() && arg[0] == '-')
            throw InputError(arg + ": unknown option (see 'terrell help render')");
        else if (b.scene().empty()) b.setScene(arg);
        else throw InputError("'" + arg + "': only one scene per render");
    }
    if (b.scene().empty()) throw InputError("render: no scene given (see 'terrell help render')");
    o.request = b.finish();
    o.threads = b.threads();
    o.progress = o.quiet ? ProgressStyle::None : progress;
    RenderRequest& r = o.request;
    if (r.output.empty()) r.output = std::filesystem::path(r.scene).stem().string() + ".exr";
    return o;
}

std::string cell(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// A short block: what was rendered, its cost, the files; the model; then the warnings, each
// kind on one line (stderr, like the progress bar).
void printSummary(const RenderJob& job, const RenderStats& stats, const std::vector<std::string>& written,
                  const std::vector<SpectrumLookupStats>& lookups, double previewExposure,
                  const ErrorEstimate& error, bool targetReached) {
    const RenderRequest& r = job.request();
    const Scene& scene = job.scene();
    const Model& model = job.model();
    const int frames = job.frameEnd() - job.frameBegin();
    const int first = r.settings.firstSample;
    const int end = r.settings.sampleCount > 0 ? first + r.settings.sampleCount : r.settings.spp;
    const double seconds = std::max(stats.seconds, 1e-9);
    std::string files;
    for (size_t i = 0; i < written.size() && i < 4; ++i) files += (i ? ", " : "") + written[i];
    if (written.size() > 4) files += ", ... (" + std::to_string(written.size()) + " files)";
    std::fprintf(stderr, "terrell: rendered %s\n", r.scene.c_str());
    std::string frameText = frames > 1 ? " x " + std::to_string(frames) + " frames" : "";
    if (frames < r.frames)
        frameText += " (frames " + std::to_string(job.frameBegin()) + ".." + std::to_string(job.frameEnd() - 1) +
                     " of " + std::to_string(r.frames) + ")";
    std::fprintf(stderr, "  image   %d x %d%s, %d spp, %d wavelengths, max depth %d, camera '%s'\n", r.width,
                 r.height, frameText.c_str(), stats.sppCompleted, r.settings.wavelengths,
                 r.settings.integrator.maxDepth, job.camera().name.c_str());
    if (job.camera().moving()) {
        const Vec3& b = job.camera().velocity;
        std::fprintf(stderr, "  camera  moving at (%.6g, %.6g, %.6g) c, |beta| %.6g\n", b.x, b.y, b.z, length(b));
    }
    if (job.isPart())
        std::fprintf(stderr, "  part    samples %d:%d of %d%s%s (terrell merge combines the parts)\n", first, end,
                     r.settings.spp, r.crop.empty() ? "" : ", pixels ", r.crop.empty() ? "" : r.crop.text().c_str());
    if (!r.resume.empty()) std::fprintf(stderr, "  resumed %s\n", r.resume.c_str());
    std::fprintf(stderr, "  scene   %zu triangles, %zu velocity group%s, %zu lights, built in %.2f s\n",
                 scene.triangleCount(), scene.groups().size(), scene.groups().size() == 1 ? "" : "s",
                 scene.lights().size(), job.buildSeconds());
    std::fprintf(stderr, "  model   %s (geometry %s, Doppler %s)\n", model.settings.modelName().c_str(),
                 model.visibility->name(), model.doppler->name());
    if (const SnapshotParameters* q = model.visibility->snapshots()) {
        double pixels = double(r.crop.empty() ? r.width * r.height : r.crop.width() * r.crop.height()) * frames;
        std::fprintf(stderr,
                     "          %d snapshots, delta %.4g, epsilon %.4g: %.2f%% of pixels lost their hit, "
                     "%.2f%% were hit on more than one snapshot\n",
                     q->slices, q->sliceDt, q->epsilon, 100.0 * stats.lostPixels / pixels,
                     100.0 * stats.smearedPixels / pixels);
    }
    std::fprintf(stderr, "  time    %.2f s: %.3f M samples/s, %.2f M rays/s\n", stats.seconds,
                 stats.cameraSamples / seconds / 1e6, stats.rays / seconds / 1e6);
    if (error.valid())
        std::fprintf(stderr,
                     "  error   estimated %.3g mean CIEDE2000, %.3g relative RMS of Y, against the converged "
                     "image%s (%d replicates, docs/physics.md 12)\n",
                     error.deltaE2000, error.relativeRmsY, frames > 1 ? ", last frame" : "", kReplicates);
    if (error.valid() && error.withoutEstimate > 0)
        std::fprintf(stderr, "          over %zu of %zu pixels: the others hold one sample\n", error.pixels,
                     error.pixels + error.withoutEstimate);
    if (!error.valid())
        std::fprintf(stderr, "  error   not estimated: a pixel's error needs two samples\n");
    if (r.targetError > 0)
        std::fprintf(stderr, "  target  mean CIEDE2000 below %g: %s at %d spp (cap %d)\n", r.targetError,
                     targetReached ? "reached" : "not reached", stats.sppCompleted, r.settings.spp);
    std::fprintf(stderr, "  wrote   %s (%s%s)\n", files.c_str(), r.colorspace.c_str(), r.half ? ", half" : "");
    if (!r.preview.empty())
        std::fprintf(stderr, "  preview exposure %+.2f EV%s, view '%s'\n", previewExposure,
                     r.exposure ? "" : " (auto: log-average luminance to 0.18)", r.view.c_str());

    std::vector<std::string> warnings;
    char buf[512];
    if (stats.cancelled || stats.timedOut) {
        std::snprintf(buf, sizeof buf,
                      "%s after %d of %d spp: the image has the samples it got (continue it with --resume %s)",
                      stats.cancelled ? "interrupted" : ("stopped by --time-limit " + cell(r.settings.timeLimit) + " s").c_str(),
                      stats.sppCompleted, end - first, written.empty() ? "FILE" : written.front().c_str());
        warnings.push_back(buf);
    }
    const MotionAtRest& atRest = job.atRest();
    if (!atRest.velocities.empty()) {
        std::string nodes;
        for (const auto& n : atRest.nodes) nodes += (nodes.empty() ? "'" : ", '") + n + "'";
        std::snprintf(buf, sizeof buf,
                      "%zu velocity group%s rendered at rest, %s motion changing the image by less "
                      "than --tolerance %g: %s",
                      atRest.velocities.size(), atRest.velocities.size() == 1 ? "" : "s",
                      atRest.velocities.size() == 1 ? "its" : "their", r.tolerance, nodes.c_str());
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

RenderRequest renderRequestFrom(const std::vector<std::string>& argv) { return parse(argv).request; }

int renderCommand(const std::vector<std::string>& argv) {
    RenderOptions o = parse(argv);
    RenderRequest& r = o.request;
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
    const int firstFrame = r.frameBegin;
    named("--output", [&] { checkWritable(frameName(r.output, firstFrame, r.frames)); return 0; });
    if (!r.preview.empty())
        named("--preview", [&] { checkWritable(frameName(r.preview, firstFrame, r.frames)); return 0; });
    const std::unique_ptr<ColorPipeline> pipeline = openColorPipeline(r.ocioConfig);
    const ColorPipeline& colour = *pipeline;
    preloadRgb2SpecTable();
    SceneDesc desc = loadGltf(r.scene, r.load);
    if (!o.quiet) {
        for (const auto& w : desc.warnings) std::fprintf(stderr, "terrell: warning: %s\n", w.c_str());
        chooseCamera(desc, r.camera, false);  // the note when the scene has no camera
    }
    const RenderJob job(r, std::move(desc), colour);
    const Scene& scene = job.scene();
    if (scene.lights().empty() && !o.quiet)
        std::fprintf(stderr,
                     "terrell: warning: nothing in %s emits light (no KHR_lights_punctual light, no "
                     "emissive material, no environment): the image will be black; a light belongs "
                     "on a node as extensions.KHR_lights_punctual.light\n",
                     r.scene.c_str());
    if (const SnapshotParameters* q = job.model().visibility->snapshots(); q && q->capped && !o.quiet)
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
    ErrorEstimate lastError;
    bool targetReached = true;  // by every frame
    const int frames = job.frameEnd() - job.frameBegin();
    for (int k = job.frameBegin(); k < job.frameEnd(); ++k) {
        std::optional<RenderJob::Frame> frame;
        {
            std::string label = frames > 1 ? "frame " + std::to_string(k + 1 - job.frameBegin()) + "/" +
                                                 std::to_string(frames)
                                           : "render";
            ProgressBar bar(label, o.progress);
            frame.emplace(job.render(k, [&](double f) { bar.update(f); }, &interrupted));
        }
        const RenderStats& stats = frame->stats;
        lastError = frame->error;
        targetReached = targetReached && frame->targetReached;
        for (const auto& s : frame->lookups) {
            SpectrumLookupStats& t = lookupTotals[s.name];
            t.name = s.name;
            t.lookups += s.lookups;
            t.outside += s.outside;
        }
        // One exposure for a whole motion picture: the first frame's, so frames do not flicker.
        if (k == job.frameBegin()) previewExposure = job.previewExposure(*frame);
        const ImageOutput out = job.output(*frame, previewExposure);
        writeImages(frame->film, colour, out);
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
    if (!o.quiet) printSummary(job, total, written, lookups, previewExposure, lastError, targetReached);
    if (total.cancelled) {
        if (o.quiet)
            std::fprintf(stderr, "terrell: interrupted: wrote the partial image (%d spp completed)\n",
                         total.sppCompleted);
        return 130;
    }
    return 0;
}

}  // namespace terrell::cli
