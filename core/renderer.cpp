#include "core/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <string>

#include "core/scene.h"
#include "core/starfield.h"

namespace terrell {

namespace {
constexpr int kTile = 16;

struct Counters {
    uint64_t samples = 0, rays = 0, nonFinite = 0, lost = 0, smeared = 0;
};
}  // namespace

ViewRange viewOf(const Camera& camera, double tMin, double tMax) {
    // A moving camera's exposures over [tMin, tMax] lie on its world line: the ball about the
    // middle one holds them all.
    // (--frame-dt may be negative: the frames then run backwards in time.)
    const CameraDesc& c = camera.desc();
    const double spread = camera.apertureTimeSpread();
    const double lo = std::min(tMin, tMax), hi = std::max(tMin, tMax);
    return {c.positionAt(0.5 * (lo + hi)), camera.apertureRadius() + 0.5 * (hi - lo) * length(c.velocity),
            lo - spread, hi + spread, length(c.velocity)};
}

RenderStats render(const Scene& scene, const Model& model, const Camera& camera,
                   const RenderSettings& settings, Film& film, const ProgressCallback& progress,
                   const std::atomic<bool>* cancel, const PassCallback& betweenPasses) {
    auto start = std::chrono::steady_clock::now();
    const int first = settings.firstSample;
    const int end = settings.sampleCount > 0 ? first + settings.sampleCount : settings.spp;
    if (first < 0 || settings.sampleCount < 0 || first >= end || end > settings.spp)
        throw std::invalid_argument("render: samples [" + std::to_string(first) + ", " +
                                    std::to_string(end) + ") not within [0, " +
                                    std::to_string(settings.spp) + ")");
    PathIntegrator integrator(scene, model, settings.integrator);
    const ReplicatedSampler samplers(settings.seed);
    const bool snapshot = model.visibility->snapshots() != nullptr;
    // The stars of this frame, seen once: each sample of a pixel adds its stars (starfield.h).
    const Starfield stars(scene.desc().stars, camera, *model.visibility, *model.doppler, film.bounds());
    // The film may be a tile of the image (film.h, PixelBounds): the camera and the sampler
    // see the image's pixel coordinates, so a tile holds the samples of the whole render.
    const int w = film.width(), h = film.height();
    const int ox = film.bounds().x0, oy = film.bounds().y0;
    const int tilesX = (w + kTile - 1) / kTile, tilesY = (h + kTile - 1) / kTile;
    const int tiles = tilesX * tilesY;
    tbb::enumerable_thread_specific<Counters> counters;
    RenderStats stats;

    // Passes of 1, 1, 2, 4, ... samples (at most 32): early feedback, cheap interruption.
    std::vector<int> passes;
    for (int done = first, size = 1; done < end; done += passes.back()) {
        passes.push_back(std::min(size, end - done));
        if (done > first) size = std::min(size * 2, 32);
    }
    // Progress counts samples, not passes: passes grow 1, 1, 2, 4, ... samples long.
    // A film that already holds samples [first, first + n) of a pixel (a resumed render)
    // continues it at first + n.
    auto heldEnd = [&](int x, int y) { return first + int(film.samples(x, y)); };
    long long totalSamples = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) totalSamples += std::max(0, end - heldEnd(x, y));
    std::atomic<long long> samplesDone{0};
    std::mutex progressMutex;
    auto lastReport = std::chrono::steady_clock::now();

    // A signal (cancel) or the time limit stops the render between tiles; the pixels keep
    // what they received, so the image stays valid with fewer samples.
    // The time limit never cuts the first pass, so a timed render is always a whole image.
    std::atomic<bool> outOfTime{false};
    int passStart = first;
    auto stopped = [&]() {
        if (cancel && cancel->load()) return true;
        if (settings.timeLimit > 0 && passStart > first && !outOfTime.load() &&
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
                settings.timeLimit)
            outOfTime = true;
        return outOfTime.load();
    };
    for (int passSpp : passes) {
        if (stopped()) break;
        tbb::parallel_for(tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& r) {
            Counters& c = counters.local();
            for (int tile = r.begin(); tile != r.end(); ++tile) {
                if (stopped()) return;
                int x0 = (tile % tilesX) * kTile, y0 = (tile / tilesX) * kTile;
                long long tileSamples = 0;
                for (int y = y0; y < std::min(y0 + kTile, h); ++y)
                    for (int x = x0; x < std::min(x0 + kTile, w); ++x) {
                        const int from = std::max(passStart, heldEnd(x, y));
                        tileSamples += std::max(0, passStart + passSpp - from);
                        for (int s = from; s < passStart + passSpp; ++s) {
                            Sampler sampler = samplers.at(ox + x, oy + y, s);
                            const Sampler::CameraSample u = sampler.camera();
                            double px = ox + x + u.pixel.x, py = oy + y + u.pixel.y;
                            // The hero wavelength is the sampler's wavelength dimension, so it
                            // is stratified over every prefix of each replicate's samples and
                            // across pixels; the companions sit at fixed offsets from it.
                            SampledWavelengths lambda =
                                SampledWavelengths::sampleVisible(u.wavelength, settings.wavelengths);
                            // Snapshot statistics from each pixel's first sample of the
                            // range: the share of pixels with holes or smear (physics.md 5).
                            SnapshotCoverage cover;
                            SnapshotCoverage* coverage = snapshot && s == first ? &cover : nullptr;
                            PathSample ps = integrator.trace(camera.generateRay(px, py), lambda,
                                                             sampler, coverage);
                            if (coverage) {
                                c.lost += cover.lost;
                                c.smeared += cover.acceptedSlices > 1;
                            }
                            stars.addRadiance(x, y, lambda, ps.radiance);
                            XYZ xyz = cie::toXYZ(ps.radiance, lambda);
                            bool finite = std::isfinite(xyz.x) && std::isfinite(xyz.y) &&
                                          std::isfinite(xyz.z);
                            if (!finite) ++c.nonFinite;
                            film.addSample(x, y, s, finite ? xyz : XYZ{}, ps.first);
                            if (finite) film.addSpectrum(x, y, s, ps.radiance, lambda);
                            ++c.samples;
                            c.rays += uint64_t(ps.rays);
                        }
                    }
                long long done = samplesDone += tileSamples;
                if (progress && totalSamples > 0) {
                    std::lock_guard<std::mutex> lock(progressMutex);
                    auto now = std::chrono::steady_clock::now();
                    if (now - lastReport > std::chrono::milliseconds(100) || done == totalSamples) {
                        lastReport = now;
                        progress(double(done) / double(totalSamples));
                    }
                }
            }
        });
        if (stopped()) break;
        passStart += passSpp;
        if (betweenPasses && passStart < end && betweenPasses()) {
            stats.satisfied = true;
            break;
        }
    }
    stats.sppCompleted = int(film.minSamples());
    for (const Counters& c : counters) {
        stats.cameraSamples += c.samples;
        stats.rays += c.rays;
        stats.nonFiniteSamples += c.nonFinite;
        stats.lostPixels += c.lost;
        stats.smearedPixels += c.smeared;
    }
    stats.cancelled = cancel && cancel->load();
    stats.timedOut = outOfTime.load();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

}  // namespace terrell
