// The parts of one render — sample ranges, tiles, both — combined into the image a single
// process would have made: sums add (Film::accumulate), so the merge equals the whole render up
// to float summation order. Parts that do not belong together are refused, never averaged.
#pragma once
#include <string>
#include <vector>

#include "core/film.h"
#include "io/image_output.h"

namespace terrell {

struct MergedImage {
    Film film;
    // The parts' common metadata, with the per-part attributes merged: terrell:samples the
    // whole range, terrell:spp, terrell:renderSeconds and terrell:nonFiniteSamples the sums,
    // the snapshot shares weighted by pixels, terrell:outsideData:* summed, terrell:parts.
    ImageOutput output;
    int parts = 0, tiles = 0;
};

// Reads and checks `paths`: every part carries its film state, agrees with the first part on
// everything but its range and tile (io/film_state.h, partMismatch), is complete over its
// range, and together the parts cover every pixel's samples [0, spp) exactly once. Throws
// InputError "PART: ..." naming the part and the field otherwise.
MergedImage mergeParts(const std::vector<std::string>& paths);

}  // namespace terrell
