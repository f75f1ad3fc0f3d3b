#include "python/image.h"

#include <pybind11/numpy.h>

#include "apps/job/render_options.h"
#include "io/spectral_channels.h"

namespace py = pybind11;

namespace terrell::python {

namespace {

// A (h, w, channels) float32 array owning a copy of the channels' pixels, interleaved.
py::array_t<float> interleaved(int w, int h, const std::vector<const std::vector<float>*>& channels) {
    const size_t n = channels.size();
    py::array_t<float> a(n == 1 ? std::vector<py::ssize_t>{h, w} : std::vector<py::ssize_t>{h, w, py::ssize_t(n)});
    float* out = a.mutable_data();
    const size_t pixels = size_t(w) * h;
    for (size_t i = 0; i < pixels; ++i)
        for (size_t c = 0; c < n; ++c) out[i * n + c] = (*channels[c])[i];
    return a;
}

}  // namespace

Image::Image(const RenderJob& job, RenderJob::Frame frame, std::shared_ptr<const ColorPipeline> colour)
    : film_(frame.film), colour_(std::move(colour)) {
    output_ = job.output(frame, job.previewExposure(frame));
    // The EXR as writeImages would write it: its R, G, B are the arrays' RGB, its attributes
    // the metadata.
    const ExrImage exr = exrImageOf(film_, *colour_, output_);
    const int w = exr.width, h = exr.height;
    std::map<std::string, const std::vector<float>*> channel;
    for (const ExrChannel& c : exr.channels) channel[c.name] = &c.pixels;
    auto of = [&](std::initializer_list<const char*> names) {
        std::vector<const std::vector<float>*> list;
        for (const char* n : names) list.push_back(channel.at(n));
        return interleaved(w, h, list);
    };
    rgb = of({"R", "G", "B"});
    const std::vector<float> xyzPixels = film_.xyz();
    xyz = py::array_t<float>(std::vector<py::ssize_t>{h, w, 3}, xyzPixels.data());
    std::vector<float> se[3] = {film_.standardError(0), film_.standardError(1), film_.standardError(2)};
    stderror = interleaved(w, h, {&se[0], &se[1], &se[2]});
    const AovSet& a = film_.aovs();
    if (a.alpha) aov["alpha"] = of({"A"});
    if (a.depth) aov["depth"] = of({"Z"});
    if (a.normal) aov["normal"] = of({"normal.X", "normal.Y", "normal.Z"});
    if (a.object) aov["object"] = of({"object.id"}).attr("astype")("int32");
    if (a.doppler) aov["doppler"] = of({"doppler.D"});
    if (a.time) aov["time"] = of({"time.T"});
    const SpectralBins& bins = film_.bins();
    if (bins.count() > 0) {
        std::vector<const std::vector<float>*> list;
        py::array_t<double> lambda(bins.count());
        for (int k = 0; k < bins.count(); ++k) {
            list.push_back(channel.at(spectralChannelName(bins.centre(k))));
            lambda.mutable_data()[k] = bins.centre(k);
        }
        py::array_t<float> s = interleaved(w, h, list);
        spectral = bins.count() == 1 ? s.attr("reshape")(h, w, 1) : py::object(s);
        wavelengths = lambda;
    } else {
        spectral = py::none();
        wavelengths = py::none();
    }
    for (const auto& [k, v] : exr.strings) metadata[py::str(k)] = v;
    for (const auto& [k, v] : exr.doubles) metadata[py::str(k)] = v;
    for (const auto& [k, v] : exr.ints) metadata[py::str(k)] = v;

    const RenderStats& s = frame.stats;
    stats["spp"] = s.sppCompleted;
    stats["render_seconds"] = s.seconds;
    stats["build_seconds"] = job.buildSeconds();
    stats["bvhs_built"] = job.bvhsBuilt();
    stats["bvhs_reused"] = job.bvhsReused();
    stats["camera_samples"] = s.cameraSamples;
    stats["rays"] = s.rays;
    stats["non_finite_samples"] = s.nonFiniteSamples;
    stats["interrupted"] = s.cancelled;
    stats["time_limited"] = s.timedOut;
    // The image's estimated error against its converged value (io/error_estimate.h); None
    // when no pixel has two samples.
    stats["estimated_delta_e"] = frame.error.valid() ? py::object(py::float_(frame.error.deltaE2000)) : py::none();
    stats["estimated_relative_rms_y"] =
        frame.error.valid() ? py::object(py::float_(frame.error.relativeRmsY)) : py::none();
}

void Image::save(const std::string& path, const std::string& preview) const {
    requireExtension("save: path", path, ".exr");
    if (!preview.empty()) requireExtension("save: preview", preview, ".png");
    ImageOutput out = output_;
    out.exrPath = path;
    out.pngPath = preview;
    writeImages(film_, *colour_, out);
}

}  // namespace terrell::python
