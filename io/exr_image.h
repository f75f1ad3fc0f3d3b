// An EXR image in memory, as terrell writes it (io/exr_writer.h) and reads it back
// (io/exr_reader.h): named float channels and the header's plain attributes.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace terrell {

struct ExrChannel {
    std::string name;          // "R", "G", "B", "A", "Z", "normal.X", "object.id", ...
    std::vector<float> pixels; // width*height, row-major, top row first
};

struct ExrImage {
    int width = 0, height = 0;  // of the data window: the pixels held
    // Where the data window lies in the display window (a crop: one tile of a bigger image, as
    // Nuke and OpenImageIO read it). displayWidth 0: the display window is the data window.
    int x0 = 0, y0 = 0, displayWidth = 0, displayHeight = 0;
    // Writing: store R, G, B as HALF (every other channel, A and the AOVs, stays FLOAT).
    // Reading: the file stores R, G or B as HALF (the pixels are floats either way).
    bool halfFloat = false;
    std::vector<ExrChannel> channels;
    // Header attributes (e.g. oiio:ColorSpace). An oiio:ColorSpace of "Linear Rec.709 (sRGB)",
    // "ACEScg", "ACES2065-1" or "CIE-XYZ-D65" also sets the standard `chromaticities`.
    std::map<std::string, std::string> strings;
    std::map<std::string, double> doubles;
    std::map<std::string, int> ints;

    // The channel called `name`, or null.
    const ExrChannel* channel(const std::string& name) const {
        for (const ExrChannel& c : channels)
            if (c.name == name) return &c;
        return nullptr;
    }
};

}  // namespace terrell
