#include "io/image_output.h"

#include <cmath>
#include <cstdio>

#include "io/exr_writer.h"
#include "io/film_state.h"
#include "io/spectral_channels.h"

namespace terrell {

ExrImage exrImageOf(const Film& film, const ColorPipeline& colour, const ImageOutput& out) {
    const int w = film.width(), h = film.height();
    const size_t n = size_t(w) * h;
    std::vector<float> rgb = film.xyz();
    colour.xyzTo(out.colorspace, rgb.data(), n);
    ExrImage img;
    img.width = w;
    img.height = h;
    if (w != film.imageWidth() || h != film.imageHeight()) {  // a tile: its place in the image
        img.x0 = film.bounds().x0;
        img.y0 = film.bounds().y0;
        img.displayWidth = film.imageWidth();
        img.displayHeight = film.imageHeight();
    }
    img.halfFloat = out.halfFloat;
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
        ExrChannel ch{names[c], std::vector<float>(n)};
        for (size_t i = 0; i < n; ++i) ch.pixels[i] = rgb[3 * i + c];
        img.channels.push_back(std::move(ch));
    }
    const AovSet& a = film.aovs();
    if (a.alpha) img.channels.push_back({"A", film.alpha()});
    if (a.depth) img.channels.push_back({"Z", film.depth()});
    if (a.normal) {
        img.channels.push_back({"normal.X", film.normal(0)});
        img.channels.push_back({"normal.Y", film.normal(1)});
        img.channels.push_back({"normal.Z", film.normal(2)});
    }
    if (a.object) img.channels.push_back({"object.id", film.object()});
    if (a.doppler) img.channels.push_back({"doppler.D", film.doppler()});
    if (a.time) img.channels.push_back({"time.T", film.time()});
    // Spectral radiance in the layout of Fichet et al. (io/spectral_channels.h).
    const SpectralBins& bins = film.bins();
    for (int k = 0; k < bins.count(); ++k)
        img.channels.push_back({spectralChannelName(bins.centre(k)), film.spectral(k)});
    // The standard error of each pixel's mean (docs/physics.md 12), in the units of the
    // channel it belongs to: of CIE XYZ (the film's, before the colour space) and of each bin.
    if (a.stderror) {
        img.channels.push_back({"stderr.X", film.standardError(0)});
        img.channels.push_back({"stderr.Y", film.standardError(1)});
        img.channels.push_back({"stderr.Z", film.standardError(2)});
        for (int k = 0; k < bins.count(); ++k)
            img.channels.push_back({"stderr." + spectralChannelName(bins.centre(k)), film.spectralStandardError(k)});
    }
    if (out.filmState) addFilmState(film, img);
    img.strings = out.strings;
    if (bins.count() > 0) {
        img.strings[kSpectralLayoutVersionKey] = kSpectralLayoutVersion;
        img.strings[kEmissiveUnitsKey] = kEmissiveUnits;
        img.strings["terrell:spectral"] = bins.text();
    }
    img.strings["oiio:ColorSpace"] = out.colorspace;
    img.doubles = out.doubles;
    img.ints = out.ints;
    img.ints["terrell:replicates"] = kReplicates;
    return img;
}

void writeImages(const Film& film, const ColorPipeline& colour, const ImageOutput& out) {
    if (!out.exrPath.empty()) writeExr(out.exrPath, exrImageOf(film, colour, out));
    if (!out.pngPath.empty()) {
        std::vector<float> display = film.xyz();
        const float scale = float(std::exp2(out.previewExposure));
        for (float& v : display) v *= scale;
        const std::string view = out.previewView.empty() ? colour.defaultView() : out.previewView;
        colour.xyzToDisplay(view, display.data(), size_t(film.width()) * film.height());
        char ev[32];
        std::snprintf(ev, sizeof ev, "%+.3f", out.previewExposure);
        writePng(out.pngPath, film.width(), film.height(), display,
                 {{"Software", "terrell"}, {"terrell:exposure", ev}, {"terrell:view", view}});
    }
}

}  // namespace terrell
