// terrell.Image: one rendered frame as numpy arrays, with the metadata its EXR carries, and the
// film it came from, so that save() writes exactly the files `terrell render` writes.
#pragma once
#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "apps/job/render_job.h"

namespace terrell::python {

class Image {
public:
    // The frame `job` rendered, with the colour pipeline the job used (kept alive for save).
    Image(const RenderJob& job, RenderJob::Frame frame, std::shared_ptr<const ColorPipeline> colour);

    int width() const { return film_.width(); }
    int height() const { return film_.height(); }
    // float32 arrays of shape (H, W, 3), (H, W, 3), (H, W, N) or None, (N,) or None.
    pybind11::object rgb, xyz, stderror, spectral, wavelengths;
    pybind11::dict aov, metadata, stats;

    // The EXR (and a PNG preview) `terrell render -o path --preview preview` would write.
    void save(const std::string& path, const std::string& preview) const;

private:
    Film film_;
    ImageOutput output_;
    std::shared_ptr<const ColorPipeline> colour_;
};

}  // namespace terrell::python
