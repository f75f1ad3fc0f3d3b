// Film -> files: RGB through OpenColorIO (never a hand-written matrix), AOV channels, metadata,
// and the display-referred PNG preview.
#pragma once
#include <map>
#include <string>

#include "core/film.h"
#include "io/color_pipeline.h"
#include "io/exr_image.h"

namespace terrell {

struct ImageOutput {
    std::string exrPath;          // empty: no EXR
    std::string pngPath;          // empty: no preview
    std::string colorspace = "Linear Rec.709 (sRGB)";
    bool halfFloat = false;
    // Also write the film's state (io/film_state.h): for parts and renders cut short, which
    // `terrell merge` and --resume continue exactly.
    bool filmState = false;
    // The PNG preview: XYZ × 2^previewExposure through the display's `previewView` (empty: its
    // default view); both are written into the PNG's text, never into the EXR's pixels.
    double previewExposure = 0;
    std::string previewView;
    std::map<std::string, std::string> strings;  // metadata
    std::map<std::string, double> doubles;
    std::map<std::string, int> ints;
};

// The EXR image of a film as writeImages writes it (RGB in out.colorspace, AOVs, spectral
// channels, metadata), in memory: for tools that score renders without files (studies).
ExrImage exrImageOf(const Film& film, const ColorPipeline& colour, const ImageOutput& out);
void writeImages(const Film& film, const ColorPipeline& colour, const ImageOutput& out);

}  // namespace terrell
