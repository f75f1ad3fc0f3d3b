// The images an environment map is read from (scene-format.md 3): OpenEXR, Radiance HDR (RGBE)
// and PNG, recognised by their first bytes, decoded to linear Rec.709 RGB floats, top row
// first. EXR and HDR values are taken as linear Rec.709 as they are (EXR chromaticities and the
// HDR EXPOSURE line are not read, as pbrt and stb_image do); PNG is sRGB-encoded, read at 8
// bits per channel (libpng converts other depths and gamma) and decoded with the sRGB curve;
// alpha is ignored. At most 32768 texels per side and 2^27 in all, checked before decoding.
#pragma once
#include <string>
#include <vector>

namespace terrell {

struct RgbImage {
    int width = 0, height = 0;
    std::vector<float> rgb;  // width*height*3
};


// `bytes` is the file's content; `path` is where it was read (OpenEXR reads it from there).
// Every texel must be finite and >= 0. Throws std::runtime_error with the reason alone (one
// line, no file name): not a known format, corrupt or truncated, too large, a bad texel.
RgbImage decodeEnvironmentImage(const std::string& bytes, const std::string& path);

}  // namespace terrell
