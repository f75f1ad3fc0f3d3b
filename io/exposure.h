// Exposure of the display preview (physics.md 8: the EXR is absolute; exposure belongs to the
// display and the preview only). In stops: the preview shows the radiance times 2^EV.
#pragma once
#include <optional>
#include <vector>

namespace terrell {

// Reinhard, Stark, Shirley & Ferwerda 2002, "Photographic tone reproduction for digital
// images": the key value a = 0.18 maps the log-average luminance exp(mean log Y) of the image
// to middle grey, EV = log2(0.18 / exp(mean log Y)). Pixels with Y <= 0 (an empty black sky)
// are left out of the mean, rather than shifted by Reinhard's δ, so that they do not brighten
// the rest; an image with no lit pixel gets EV 0. `xyz` interleaved, as the film gives it.
double autoExposure(const std::vector<float>& xyz);
// The preview's exposure: `ev` as asked, or autoExposure(xyz) where none is (--exposure auto).
double previewExposure(const std::optional<double>& ev, const std::vector<float>& xyz);

}  // namespace terrell
