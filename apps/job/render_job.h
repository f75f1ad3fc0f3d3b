// One render as a user asks for it — from the command line, a farm task or Python — and the
// steps every caller takes: the scene made ready once (camera, image size, apparent anchors,
// motion below the tolerance, BVHs, model), then each frame rendered into a film — the whole
// image, a tile, a sample range, or the continuation of a part — and described by the metadata
// its EXR carries.
#pragma once
#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/bvh_pool.h"
#include "core/film.h"
#include "core/model.h"
#include "core/motion_tolerance.h"
#include "core/renderer.h"
#include "core/scene.h"
#include "io/color_pipeline.h"
#include "io/error_estimate.h"
#include "io/gltf_loader.h"
#include "io/image_output.h"
#include "spectral/spectrum.h"

namespace terrell {

struct RenderRequest {
    std::string scene;            // the glTF file (for the metadata; the caller loads it)
    std::string output, preview;  // frame k of a motion picture: NAME.000k.exr / .png
    std::string colorspace = "Linear Rec.709 (sRGB)";  // any case; made canonical by the job
    std::string ocioConfig;       // for the metadata: the config the caller's pipeline read
    std::string camera;           // empty: the scene's camera
    std::optional<Vec3> cameraVelocity;  // --camera-velocity: β_c instead of the file's
    AovSet aovs;
    SpectralBins spectral;
    std::optional<double> exposure;  // preview EV; none: automatic (io/exposure.h)
    std::string view;                // preview view; empty: the display's default
    bool half = false;
    size_t maxMemory = 0;  // bytes; 0: no limit
    int width = 0, height = 0;  // 0: from the camera's aspect (apps/job/scene_setup.h)
    int frames = 1;
    int frameBegin = 0, frameEnd = 0;  // the frames [begin, end) of `frames` to render; end 0: all
    double time = 0, frameDt = 0;
    double tolerance = 1e-4;  // core/motion_tolerance.h
    PixelBounds crop;         // empty: the whole image
    RenderSettings settings;  // spp of the whole render, the sample range of this one, seed, ...
    ModelSettings model;
    std::string resume;         // a part (or a render cut short) to continue; single frame only
    double checkpointSeconds = 0;  // write the film's state to the output this often; 0: never
    // Render passes until the estimated mean CIEDE2000 (io/error_estimate.h) is below this,
    // settings.spp being the cap; 0: no target.
    double targetError = 0;
    LoadOptions load;

    // Option combinations that cannot work, as one-line InputErrors naming the option.
    void validate() const;
};

class RenderJob {
public:
    // Readies `desc` (loaded with request.load) for `request`; throws InputError for a bad
    // camera name, crop or memory limit. With a pool, BVHs of earlier jobs that hold exactly the
    // triangles this one needs are reused (core/bvh_pool.h), and the pool keeps this job's.
    RenderJob(RenderRequest request, SceneDesc desc, const ColorPipeline& colour,
              std::shared_ptr<BvhPool> bvhPool = nullptr);
    ~RenderJob();

    // The request with the image size resolved and the colour space and view made canonical.
    const RenderRequest& request() const { return r_; }
    const Scene& scene() const { return *scene_; }
    const Model& model() const { return *model_; }
    const CameraDesc& camera() const { return camera_; }
    const MotionAtRest& atRest() const { return atRest_; }
    double buildSeconds() const { return buildSeconds_; }
    // The BVHs this job's model built and took from the pool (both 0 without a pool).
    int bvhsBuilt() const { return bvhsBuilt_; }
    int bvhsReused() const { return bvhsReused_; }
    // A sample range or tile of the whole render: its EXR carries its film state.
    bool isPart() const;
    int frameBegin() const { return r_.frameBegin; }
    int frameEnd() const { return r_.frameEnd; }

    struct Frame {
        int index = 0;
        double time = 0;
        Film film;
        RenderStats stats;
        std::vector<SpectrumLookupStats> lookups;
        ErrorEstimate error;  // of the film as rendered (io/error_estimate.h)
        // With a target error: whether the estimate reached it before the cap.
        bool targetReached = false;
    };
    // The camera at world time t: its uniform motion, or the piece of its world line then.
    CameraDesc cameraAt(double time) const;
    // Renders frame k, continuing the --resume part when there is one.
    Frame render(int k, const ProgressCallback& progress, const std::atomic<bool>* cancel) const;
    // The files and metadata of a rendered frame; the film state for parts and renders cut short.
    ImageOutput output(const Frame& frame, double previewExposure) const;
    // The preview's exposure: the request's, else the automatic one of this frame (a motion
    // picture takes its first frame's, so that frames do not flicker).
    double previewExposure(const Frame& frame) const;
    void write(const Frame& frame, double previewExposure) const;

private:
    ViewRange viewOfFrames() const;
    Film newFilm() const;
    Film resumedFilm(int k) const;

    RenderRequest r_;
    const ColorPipeline& colour_;
    CameraDesc camera_;
    MotionAtRest atRest_;
    std::unique_ptr<Scene> scene_;
    std::unique_ptr<Model> model_;
    double buildSeconds_ = 0;
    int bvhsBuilt_ = 0, bvhsReused_ = 0;
    std::optional<Film> resumed_;  // the --resume part's film
};

// "NAME.0003.exr" for frame 3 of a motion picture; the path itself for a single frame.
std::string frameName(const std::string& path, int frame, int frames);

}  // namespace terrell
