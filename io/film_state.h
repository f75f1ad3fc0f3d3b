// A film's whole state in its EXR, so that a render can be split, merged and resumed exactly
// (README "Rendering on a cluster"). The averages an EXR holds lose the sample counts behind
// them; a part — a sample range, a tile, a render cut short — therefore also carries, per
// pixel, CIE XYZ itself (RGB went through a colour space in float), the samples it holds and
// how many hit something (the AOVs average over hits), and its replicates' means. Film::restore turns them back into
// sums, Film::accumulate adds parts, and the renderer continues a restored film where it
// stopped.
#pragma once
#include <string>

#include "core/film.h"
#include "io/exr_image.h"

namespace terrell {

inline constexpr const char* kStateChannels[] = {"terrell.X", "terrell.Y", "terrell.Z",
                                                 "terrell.samples", "terrell.hits"};

// Besides those, each replicate's means (core/replicates.h), from which the error estimate of a
// merged or resumed film is made as it is of one render: CIE XYZ as terrell.r<k>.X/Y/Z, and each
// spectral bin as terrell.r<k>.<its spectral channel's name>.
std::string replicateChannelName(int replicate, char axis);
std::string replicateSpectralChannelName(int replicate, double lambda);

// Appends the state channels of `film` to `image` (exrImageOf does, for ImageOutput::filmState).
void addFilmState(const Film& film, ExrImage& image);
bool hasFilmState(const ExrImage& image);

// The film an EXR written with its state holds: its image size and tile (data and display
// windows), AOVs (terrell:aovs) and spectral bins (terrell:spectral), restored to sums.
// InputError "PATH: ..." when the state channels, or a channel its metadata names, are missing.
Film filmFromExr(const ExrImage& image, const std::string& path);

// Whether two parts belong to one render: every metadata attribute must agree except those
// that describe the part itself (its sample range, tile, achieved spp, time, warnings counts,
// preview). Returns "" or the first differing attribute as "KEY: 'A' in aName, 'B' in bName".
std::string partMismatch(const ExrImage& a, const ExrImage& b, const std::string& aName, const std::string& bName);
// True for the attributes partMismatch ignores (per part; merged by `terrell merge`).
bool isPerPartAttribute(const std::string& key);

}  // namespace terrell
