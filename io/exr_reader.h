// Reading an OpenEXR file back into an ExrImage (io/exr_image.h), for comparing renders.
#pragma once
#include <string>

#include "io/exr_image.h"

namespace terrell {

// The first part's data window: every channel as float (OpenEXR converts HALF and UINT), in the
// file's channel order (alphabetical); halfFloat is true when R, G or B is stored as HALF. The
// header's string, double, int and float attributes (floats widened to double) go to
// strings/doubles/ints, except the standard attributes that describe the layout, which the
// struct already says or does not keep (channels, compression, dataWindow, displayWindow,
// lineOrder, pixelAspectRatio, screenWindowCenter, screenWindowWidth, tiles, chromaticities,
// and the multi-part name/type/version/chunkCount); so writeExr followed by readExr gives back
// the image written, with its channels sorted by name.
// Throws InputError "PATH: cannot read EXR: REASON" (one line): missing or unreadable file, not
// an OpenEXR file, truncated or corrupt data, deep data.
ExrImage readExr(const std::string& path);
// The same without the pixels: every channel named, with no pixels (for checks before reading).
ExrImage readExrHeader(const std::string& path);

}  // namespace terrell
