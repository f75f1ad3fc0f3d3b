// Drives the integrator over the image: passes of samples, each pass over 16×16 tiles in
// parallel (oneTBB). A pass is the unit of progress and of interruption.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>

#include "core/camera.h"
#include "core/film.h"
#include "core/integrator.h"

namespace terrell {

struct RenderSettings {
    int spp = 16;
    // The samples [firstSample, firstSample + sampleCount) of each pixel are rendered
    // (sampleCount 0: up to spp), so a render can be split by sample range and the parts
    // merged. The sampler does not depend on spp: a render stopped after k samples is the
    // range [0, k), and so is a k-spp render.
    int firstSample = 0;
    int sampleCount = 0;
    double timeLimit = 0;  // seconds; 0 = none. The render stops between tiles when it is up.
    int wavelengths = 4;
    uint64_t seed = 0;
    IntegratorSettings integrator;
};

struct RenderStats {
    double seconds = 0;
    int sppCompleted = 0;          // samples of the range finished for every pixel
    uint64_t cameraSamples = 0;
    uint64_t rays = 0;             // rays traced: camera + bounce + shadow (one per ray, whatever
                                   // the number of velocity groups it is tested against)
    uint64_t nonFiniteSamples = 0; // NaN/Inf estimates: counted, written as zero
    uint64_t lostPixels = 0;       // snapshot: a moving body on the ray, no snapshot accepted
    uint64_t smearedPixels = 0;    // snapshot: hits accepted on more than one snapshot
    bool cancelled = false;        // stopped by the caller's flag (a signal)
    bool timedOut = false;         // stopped by the time limit
    bool satisfied = false;        // stopped between passes by the caller's PassCallback
};

// The share of the render's samples done, in [0, 1]; called from worker threads, serialised,
// at most every 100 ms.
using ProgressCallback = std::function<void(double fraction)>;

// Called between passes, when no worker touches the film: a consistent moment to save it
// (checkpoints) or to judge it. Returns true when the film has what the caller needs (a target
// error reached): the render stops there, every pixel with the same whole passes.
using PassCallback = std::function<bool()>;

// Renders `scene` under `model` (built once for the scene, shared by every frame) into `film`,
// which may be a tile of the image and may already hold samples (film.h): each pixel continues
// at the range's first sample plus those it holds.
// std::invalid_argument when the sample range is not within [0, spp).
RenderStats render(const Scene& scene, const Model& model, const Camera& camera,
                   const RenderSettings& settings, Film& film,
                   const ProgressCallback& progress = {},
                   const std::atomic<bool>* cancel = nullptr,
                   const PassCallback& betweenPasses = {});

// The camera events a render from `camera` starts rays from, over camera times [tMin, tMax].
ViewRange viewOf(const Camera& camera, double tMin, double tMax);
inline ViewRange viewOf(const Camera& camera) { return viewOf(camera, camera.time(), camera.time()); }

}  // namespace terrell
