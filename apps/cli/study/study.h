// What the three studies (speed-accuracy, stability, sweep) share: the scene as loaded once,
// in-process renders scored by the comparison library (io/image_compare.h) against a converged
// reference cached in the study's folder, a CSV writer, and the chart drawn by
// apps/study_plot.py (Debian's python3 with matplotlib).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "apps/cli/options.h"
#include "core/film.h"
#include "core/model.h"
#include "core/renderer.h"
#include "core/scene_desc.h"
#include "io/color_pipeline.h"
#include "io/error_estimate.h"
#include "io/exr_image.h"
#include "io/image_compare.h"

namespace terrell::cli::study {

// Options every study takes.
struct CommonOptions {
    std::string scene, outDir, camera;
    int width = 0, height = 0, threads = 0, maxDepth = 8;  // 0 x 0: 96 wide
    double time = 0;
    uint64_t seed = 0;
    LoadOptions load;
    bool chart = true;
};
// Consumes `arg` (and its value from a) when it is a common option; false otherwise.
bool parseCommon(Args& a, const std::string& arg, CommonOptions& o);
extern const char* const kCommonHelp;

// One render of a study.
struct Run {
    ModelSettings model;
    int spp = 16, wavelengths = 4;
    SpectralBins bins;
    AovSet aovs;
};

struct RunResult {
    ExrImage image;                 // RGB (Linear Rec.709) + AOVs + spectral channels
    std::vector<float> xyz;         // the film's CIE XYZ, interleaved
    std::vector<Film::PixelError> errors;  // each pixel's error bars (core/film.h)
    ErrorEstimate error;            // the image's own estimate of its error (io/error_estimate.h)
    RenderStats stats;
    std::vector<SpectrumLookupStats> lookups;
    double outsideShare() const;    // lookups outside any table's data / all lookups
    double meanY() const;
};

class Study {
public:
    // Loads the scene (once), chooses the camera and size, opens the colour pipeline and makes
    // the output folder (default "study-KIND-SCENE").
    Study(const CommonOptions& options, const std::string& kind);
    ~Study();

    const CommonOptions& options() const { return o_; }
    const SceneDesc& desc() const { return desc_; }
    const CameraDesc& camera() const { return camera_; }
    int width() const { return width_; }
    int height() const { return height_; }
    const ColorPipeline& colour() const { return colour_; }
    std::string path(const std::string& file) const;  // inside the output folder

    // Renders `scene` (built from desc() or a variation of it) as `run` says, from the study's
    // camera at its size and time, or from another camera at another size and time.
    RunResult render(const Scene& scene, const Run& run) const;
    RunResult render(const Scene& scene, const Run& run, const CameraDesc& camera, int width,
                     int height, double cameraTime) const;
    // The converged reference of `run` on `scene`, read from the output folder when a file made
    // from the same scene content, camera and settings is there, else rendered and written.
    ExrImage reference(const Scene& scene, const Run& run, const std::string& file) const;
    // The comparison library, the reference first; models may differ (that is the point).
    ImageComparison score(const ExrImage& reference, const ExrImage& test) const;

    // RESULTS.csv in the output folder; cells as given.
    void writeCsv(const std::string& file, const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows) const;
    // chart.png and chart.svg in the output folder from the CSV, by apps/study_plot.py. Throws
    // InputError with the reason (and the packages to install) when it cannot.
    void chart(const std::string& kind, const std::string& csv, const std::string& title) const;

private:
    CommonOptions o_;
    std::string kind_;
    SceneDesc desc_;
    CameraDesc camera_;
    int width_ = 0, height_ = 0;
    ColorPipeline colour_;
    std::unique_ptr<class ThreadLimit> threads_;
};

// A number as a CSV cell: shortest round-trip form, "nan"/"inf" for non-finite values.
std::string cell(double v);
// The metric `name` of a comparison, NaN when absent.
double metric(const ImageComparison& c, const std::string& name);

int speedAccuracy(const std::vector<std::string>& args);
int stability(const std::vector<std::string>& args);
int sweep(const std::vector<std::string>& args);

}  // namespace terrell::cli::study
