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
    int width = 0, height = 0;
    bool halfFloat = false;    // HALF for R, G, B only; every other channel (A, AOVs) stays FLOAT
    std::vector<ExrChannel> channels;
    // Header attributes (e.g. oiio:ColorSpace). An oiio:ColorSpace of "Linear Rec.709 (sRGB)",
    // "ACEScg", "ACES2065-1" or "CIE-XYZ-D65" also sets the standard `chromaticities`.
    std::map<std::string, std::string> strings;
    std::map<std::string, double> doubles;
    std::map<std::string, int> ints;
};

// ZIP-compressed scanline EXR. Written to a temporary file in the target folder and renamed
// into place, so the target is never half-written. Throws InputError naming the path.
void writeExr(const std::string& path, const ExrImage& image);

// Throws InputError when `path` cannot be created (missing folder, no permission), before
// a render starts. Leaves nothing behind.
void checkWritable(const std::string& path);

// 8-bit sRGB-encoded (already display-referred) RGB preview; atomic like writeExr.
void writePng(const std::string& path, int width, int height, const std::vector<float>& rgb);

}  // namespace terrell
