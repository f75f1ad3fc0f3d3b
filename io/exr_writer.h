#pragma once
#include <string>
#include <vector>

#include "io/exr_image.h"

namespace terrell {

// ZIP-compressed scanline EXR. Written to a temporary file in the target folder and renamed
// into place, so the target is never half-written. Throws InputError naming the path.
void writeExr(const std::string& path, const ExrImage& image);

// Throws InputError when `path` cannot be created (missing folder, no permission), before
// a render starts. Leaves nothing behind.
void checkWritable(const std::string& path);

// 8-bit sRGB-encoded (already display-referred) RGB preview; atomic like writeExr.
// `text` becomes tEXt chunks (keyword, value), e.g. the exposure the preview was made with.
void writePng(const std::string& path, int width, int height, const std::vector<float>& rgb,
              const std::map<std::string, std::string>& text = {});

}  // namespace terrell
