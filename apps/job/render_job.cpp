#include "apps/job/render_job.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "apps/job/scene_setup.h"
#include "core/visibility.h"
#include "io/exposure.h"
#include "io/exr_reader.h"
#include "io/film_state.h"
#include "spectral/photometry.h"
#include "util/error.h"

namespace terrell {

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string formatVec(const Vec3& v) {
    std::ostringstream s;
    s.precision(17);
    s << v.x << "," << v.y << "," << v.z;
    return s.str();
}

// InputError from f() with `option: ` in front.
template <class F>
auto named(const std::string& option, F&& f) {
    try {
        return f();
    } catch (const InputError& e) {
        throw InputError(option + ": " + e.what());
    }
}

int rangeEnd(const RenderSettings& s) { return s.sampleCount > 0 ? s.firstSample + s.sampleCount : s.spp; }

}  // namespace

std::string frameName(const std::string& path, int frame, int frames) {
    if (path.empty() || frames <= 1) return path;
    std::filesystem::path p(path);
    char index[16];
    std::snprintf(index, sizeof index, ".%04d", frame);
    return (p.parent_path() / (p.stem().string() + index + p.extension().string())).string();
}

void RenderRequest::validate() const {
    const int end = rangeEnd(settings);
    if (settings.firstSample < 0 || settings.firstSample >= end || end > settings.spp)
        throw InputError("--samples: '" + std::to_string(settings.firstSample) + ":" + std::to_string(end) +
                         "': not a non-empty range within the render's " + std::to_string(settings.spp) +
                         " samples (--spp)");
    if (frameBegin < 0 || frameEnd > frames || (frameEnd != 0 && frameBegin >= frameEnd))
        throw InputError("--frame-range: '" + std::to_string(frameBegin) + ":" + std::to_string(frameEnd) +
                         "': not a non-empty range within the " + std::to_string(frames) + " frames (--frames)");
    if (!resume.empty() && (frameEnd == 0 ? frames : frameEnd - frameBegin) != 1)
        throw InputError("--resume: continues one image; with --frames, resume each frame on its own "
                         "(--frame-range K:K+1)");
    if (checkpointSeconds < 0) throw InputError("--checkpoint: must be > 0 seconds");
    // A part's samples are fixed by its range and its tile by the merge; a target is the whole
    // image's, judged on every pixel at once.
    if (targetError > 0 && (settings.firstSample > 0 || settings.sampleCount > 0))
        throw InputError("--target-error: renders the whole image to its target; a part (--samples) has "
                         "its samples fixed");
    if (targetError > 0 && !crop.empty())
        throw InputError("--target-error: judged on the whole image, not a tile (--crop)");
}

RenderJob::RenderJob(RenderRequest request, SceneDesc desc, const ColorPipeline& colour,
                     std::shared_ptr<BvhPool> bvhPool)
    : r_(std::move(request)), colour_(colour) {
    r_.validate();
    if (r_.frameEnd == 0) r_.frameEnd = r_.frames;
    r_.colorspace = colour.sceneLinearColorspace(r_.colorspace);
    r_.view = r_.view.empty() ? colour.defaultView() : colour.view(r_.view);
    r_.ocioConfig = colour.configPath();
    camera_ = chooseCamera(desc, r_.camera, true);
    if (r_.cameraVelocity && camera_.worldLine)
        throw InputError("--camera-velocity: the camera \"" + camera_.name +
                         "\" is animated: its world line sets its velocity (physics.md 13)");
    if (r_.cameraVelocity) setCameraVelocity(camera_, *r_.cameraVelocity);
    if (!desc.stars.empty() && !camera_.perspective)
        throw InputError(r_.scene + ": extras.terrell.stars: stars need a perspective camera; camera \"" +
                         camera_.name + "\" is orthographic");
    for (int k = 0; k < r_.frames; ++k) requireMovingObserverSupport(r_.model, cameraAt(r_.time + k * r_.frameDt).velocity);
    requireWorldLineSupport(r_.model, desc);
    if (camera_.worldLine) {
        CameraDesc exposed = camera_.atTime(r_.time);  // the apparent anchors at the first exposure
        resolveApparentAnchors(desc, exposed, r_.time);
    } else {
        resolveApparentAnchors(desc, camera_, r_.time);
    }
    resolveResolution(camera_, &r_.width, &r_.height);
    if (!r_.crop.empty()) {
        const PixelBounds& c = r_.crop;
        if (c.x1 > r_.width || c.y1 > r_.height)
            throw InputError("--crop: '" + c.text() + "': not within the " + std::to_string(r_.width) + " x " +
                             std::to_string(r_.height) + " image");
        if (c == PixelBounds{0, 0, r_.width, r_.height}) r_.crop = {};
    }

    // Groups whose motion cannot show are rendered at rest (core/motion_tolerance.h).
    const ViewRange view = viewOfFrames();
    atRest_ = applyMotionTolerance(desc, view, r_.tolerance);

    auto t0 = std::chrono::steady_clock::now();
    // The only InputError a scene or BVH build throws is the memory limit's.
    const std::string memoryOption = r_.scene + ": --max-memory " + std::to_string(r_.maxMemory >> 20);
    const int built = bvhPool ? bvhPool->built() : 0, reused = bvhPool ? bvhPool->reused() : 0;
    scene_ = named(memoryOption, [&] { return std::make_unique<Scene>(std::move(desc), r_.maxMemory, bvhPool); });
    // One model for every frame: its BVHs are built once, for the camera times of all frames.
    model_ = named(memoryOption, [&] { return std::make_unique<Model>(*scene_, r_.model, view); });
    buildSeconds_ = seconds(t0);
    if (bvhPool) {
        bvhsBuilt_ = bvhPool->built() - built;
        bvhsReused_ = bvhPool->reused() - reused;
        bvhPool->prune();
    }
    // Read and checked now, so that a wrong part fails before anything renders.
    if (!r_.resume.empty()) resumed_.emplace(resumedFilm(r_.frameBegin));
}

RenderJob::~RenderJob() = default;

bool RenderJob::isPart() const {
    return !r_.crop.empty() || r_.settings.firstSample != 0 || rangeEnd(r_.settings) != r_.settings.spp;
}

Film RenderJob::newFilm() const { return Film(r_.width, r_.height, r_.aovs, r_.spectral, r_.crop); }

// The part must be of this very render — scene, model, switches, seed, size, tile, sample range —
// or continuing it would mix two renders.
Film RenderJob::resumedFilm(int k) const {
    const std::string& path = r_.resume;
    const ExrImage part = named("--resume", [&] { return readExr(path); });
    Frame empty{k, r_.time + k * r_.frameDt, newFilm(), {}, {}, {}, false};
    const ExrImage ours = exrImageOf(empty.film, colour_, output(empty, 0));
    auto partString = [&](const char* key) {
        auto it = part.strings.find(key);
        return it == part.strings.end() ? std::string("(none)") : it->second;
    };
    auto oursString = [&](const char* key) {
        auto it = ours.strings.find(key);
        return it == ours.strings.end() ? std::string("(none)") : it->second;
    };
    std::string why = partMismatch(part, ours, "the part", "this render");
    for (const char* key : {"terrell:samples", "terrell:crop"})
        if (why.empty() && partString(key) != oursString(key))
            why = std::string(key) + ": '" + partString(key) + "' in the part, '" + oursString(key) + "' in this render";
    if (!why.empty()) throw InputError("--resume: " + path + ": not a part of this render: " + why);
    if (!hasFilmState(part)) {
        auto spp = part.ints.find("terrell:spp");
        throw InputError("--resume: " + path + ": complete (" +
                         (spp == part.ints.end() ? std::string("?") : std::to_string(spp->second)) +
                         " spp) and without film state: nothing to continue");
    }
    return filmFromExr(part, path);
}

CameraDesc RenderJob::cameraAt(double time) const { return camera_.atTime(time); }

// The events the frames' camera rays start from: for a camera in uniform motion the ball about
// its world line over the frames (viewOf); for an animated one the union of each frame's.
ViewRange RenderJob::viewOfFrames() const {
    const double last = r_.time + (r_.frames - 1) * r_.frameDt;
    if (!camera_.worldLine) return viewOf(Camera(camera_, r_.width, r_.height, r_.time), r_.time, last);
    std::vector<ViewRange> views;
    for (int k = 0; k < r_.frames; ++k) {
        const double t = r_.time + k * r_.frameDt;
        views.push_back(viewOf(Camera(cameraAt(t), r_.width, r_.height, t)));
    }
    Vec3 lo = views[0].camera, hi = views[0].camera;
    ViewRange all = views[0];
    for (const ViewRange& v : views) {
        for (int c = 0; c < 3; ++c) {
            lo[c] = std::min(lo[c], v.camera[c] - v.apertureRadius);
            hi[c] = std::max(hi[c], v.camera[c] + v.apertureRadius);
        }
        all.tMin = std::min(all.tMin, v.tMin);
        all.tMax = std::max(all.tMax, v.tMax);
        all.cameraSpeed = std::max(all.cameraSpeed, v.cameraSpeed);
    }
    all.camera = (lo + hi) * 0.5;
    all.apertureRadius = 0;
    for (const ViewRange& v : views) all.apertureRadius = std::max(all.apertureRadius, length(v.camera - all.camera) + v.apertureRadius);
    return all;
}

RenderJob::Frame RenderJob::render(int k, const ProgressCallback& progress, const std::atomic<bool>* cancel) const {
    const double time = r_.time + k * r_.frameDt;
    Camera camera(cameraAt(time), r_.width, r_.height, time);
    Frame f{k, time, resumed_ ? *resumed_ : newFilm(), {}, {}, {}, false};
    resetSpectrumLookupStats();  // each frame's metadata counts its own lookups
    auto start = std::chrono::steady_clock::now(), lastCheckpoint = start;
    // The film's error estimate, made at most once between two passes (a checkpoint and the
    // target may both want it) and, when the target stopped the render, kept as the frame's.
    std::optional<ErrorEstimate> current;
    auto estimate = [&]() -> const ErrorEstimate& {
        if (!current) current = estimateError(f.film);
        return *current;
    };
    // A checkpoint is the film so far with its state, in place of the output: a task killed
    // without warning (a node lost) resumes from it and loses at most one interval.
    auto writeCheckpoint = [&] {
        Frame so{k, time, f.film, {}, allSpectrumLookupStats(), estimate(), false};
        so.stats.sppCompleted = int(f.film.minSamples());
        so.stats.seconds = seconds(start);
        ImageOutput out = output(so, 0);
        out.pngPath.clear();
        writeImages(so.film, colour_, out);
        lastCheckpoint = std::chrono::steady_clock::now();
    };
    // Between passes: a checkpoint when one is due, and the target error judged on the film.
    PassCallback betweenPasses;
    if (r_.checkpointSeconds > 0 || r_.targetError > 0)
        betweenPasses = [&] {
            current.reset();  // a pass has added samples since
            if (r_.checkpointSeconds > 0 && seconds(lastCheckpoint) >= r_.checkpointSeconds) writeCheckpoint();
            // Judged only on whole passes: a resumed film's pixels may hold more samples than
            // the passes that bring the others level with them.
            if (!(r_.targetError > 0) || f.film.minSamples() != f.film.maxSamples()) return false;
            const ErrorEstimate& e = estimate();
            return e.valid() && e.deltaE2000 < r_.targetError;
        };
    f.stats = terrell::render(*scene_, *model_, camera, r_.settings, f.film, progress, cancel, betweenPasses);
    f.lookups = allSpectrumLookupStats();
    if (!f.stats.satisfied) current.reset();  // stopped by the target: the film it judged
    f.error = estimate();
    // Reached: stopped at the target between passes, or below it at the cap. A render cut short
    // has not reached it, whatever its estimate: it stays a part, to be resumed.
    f.targetReached = r_.targetError > 0 &&
                      (f.stats.satisfied || (!f.stats.cancelled && !f.stats.timedOut && f.error.valid() &&
                                             f.error.deltaE2000 < r_.targetError));
    return f;
}

ImageOutput RenderJob::output(const Frame& frame, double previewExposure) const {
    const Scene& scene = *scene_;
    const Model& model = *model_;
    const RenderStats& stats = frame.stats;
    const int first = r_.settings.firstSample, end = rangeEnd(r_.settings);
    ImageOutput out;
    out.exrPath = frameName(r_.output, frame.index, r_.frames);
    out.pngPath = frameName(r_.preview, frame.index, r_.frames);
    out.colorspace = r_.colorspace;
    out.halfFloat = r_.half;
    // A render that reached its target error is complete as asked, with fewer samples.
    out.filmState = isPart() || (stats.sppCompleted < end - first && !frame.targetReached);
    out.previewExposure = previewExposure;
    out.previewView = r_.view;
    out.strings["terrell:scene"] = r_.scene;
    out.strings["terrell:sceneHash"] = scene.desc().contentHash;
    out.strings["terrell:model"] = model.settings.modelName();
    out.strings["terrell:geometry"] = model.visibility->name();
    out.strings["terrell:doppler"] = model.doppler->name();
    if (const SnapshotParameters* snap = model.visibility->snapshots()) {
        out.doubles["terrell:sliceDt"] = snap->sliceDt;
        out.doubles["terrell:epsilon"] = snap->epsilon;
        out.ints["terrell:slices"] = snap->slices;
        double pixels = double(frame.film.width()) * frame.film.height();
        out.doubles["terrell:lostPixelShare"] = stats.lostPixels / pixels;
        out.doubles["terrell:smearedPixelShare"] = stats.smearedPixels / pixels;
    }
    out.strings["terrell:camera"] = camera_.name;
    out.strings["terrell:cameraVelocity"] = formatVec(cameraAt(frame.time).velocity);
    out.strings["terrell:aovs"] = r_.aovs.names();
    out.strings["terrell:ocioConfig"] = r_.ocioConfig;
    out.doubles["terrell:tolerance"] = r_.tolerance;
    // The EXR is absolute (physics.md 8): Y = 1 is this many cd/m².
    out.doubles["terrell:luminancePerY"] = luminancePerY();
    out.ints["terrell:groupsAtRest"] = int(atRest_.velocities.size());
    out.strings["terrell:seed"] = std::to_string(r_.settings.seed);
    out.strings["terrell:samples"] = std::to_string(first) + ":" + std::to_string(end);
    if (!r_.crop.empty()) out.strings["terrell:crop"] = r_.crop.text();
    out.ints["terrell:spp"] = stats.sppCompleted;
    out.ints["terrell:wavelengths"] = r_.settings.wavelengths;
    out.ints["terrell:maxDepth"] = r_.settings.integrator.maxDepth;
    out.strings["terrell:lightSampling"] = r_.settings.integrator.lightSampling.name();
    out.ints["terrell:nonFiniteSamples"] = int(std::min<uint64_t>(stats.nonFiniteSamples, INT32_MAX));
    out.ints["terrell:frame"] = frame.index;
    out.ints["terrell:sppRequested"] = r_.settings.spp;
    out.ints["terrell:interrupted"] = stats.cancelled ? 1 : 0;
    out.ints["terrell:timeLimited"] = stats.timedOut ? 1 : 0;
    out.doubles["terrell:renderSeconds"] = stats.seconds;
    out.doubles["terrell:cameraTime"] = frame.time;
    recordErrorEstimate(frame.error, out.doubles);
    if (r_.targetError > 0) {
        out.doubles["terrell:targetError"] = r_.targetError;
        out.ints["terrell:targetReached"] = frame.targetReached ? 1 : 0;
    }
    out.ints["terrell:velocityGroups"] = int(scene.groups().size());
    for (size_t g = 0; g < scene.groups().size(); ++g) {
        const Boost& b = scene.groups()[g].boost();
        out.strings["terrell:group" + std::to_string(g) + ":beta"] = formatVec(b.beta());
        out.doubles["terrell:group" + std::to_string(g) + ":gamma"] = b.gamma();
    }
    for (const auto& s : frame.lookups)
        if (s.lookups)
            out.strings["terrell:outsideData:" + s.name] = std::to_string(s.outside) + "/" + std::to_string(s.lookups);
    out.doubles["terrell:previewExposure"] = previewExposure;
    out.ints["terrell:previewExposureAuto"] = r_.exposure ? 0 : 1;
    out.strings["terrell:previewView"] = r_.view;
    return out;
}

double RenderJob::previewExposure(const Frame& frame) const {
    return terrell::previewExposure(r_.exposure, frame.film.xyz());
}

void RenderJob::write(const Frame& frame, double previewExposure) const {
    writeImages(frame.film, colour_, output(frame, previewExposure));
}

}  // namespace terrell
