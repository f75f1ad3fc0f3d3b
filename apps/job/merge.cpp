#include "apps/job/merge.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <tuple>

#include "io/error_estimate.h"
#include "io/exr_reader.h"
#include "io/film_state.h"
#include "util/error.h"

namespace terrell {

namespace {

struct Part {
    std::string path;
    ExrImage header;
    int first = 0, end = 0;  // its sample range
    PixelBounds tile;        // its pixels in the image
};

std::string rangeText(int a, int b) { return std::to_string(a) + ":" + std::to_string(b); }

template <class Map>
auto valueOr(const Map& m, const std::string& key, typename Map::mapped_type fallback) {
    auto it = m.find(key);
    return it == m.end() ? fallback : it->second;
}

Part readPart(const std::string& path) {
    Part p;
    p.path = path;
    p.header = readExrHeader(path);
    const ExrImage& h = p.header;
    if (!hasFilmState(h))
        throw InputError(path + ": not a part: no film state (terrell.samples, ...); only renders with "
                                "--samples or --crop, and renders cut short, can be merged");
    const std::string samples = valueOr(h.strings, "terrell:samples", std::string());
    char extra;
    if (std::sscanf(samples.c_str(), "%d:%d%c", &p.first, &p.end, &extra) != 2 || p.first < 0 || p.end <= p.first)
        throw InputError(path + ": terrell:samples: '" + samples + "': not a sample range A:B");
    const int spp = valueOr(h.ints, "terrell:spp", 0);
    if (spp < p.end - p.first)
        throw InputError(path + ": terrell:spp: " + std::to_string(spp) + " of samples " + samples +
                         (valueOr(h.ints, "terrell:interrupted", 0) ? " (interrupted)"
                          : valueOr(h.ints, "terrell:timeLimited", 0) ? " (stopped by --time-limit)"
                                                                       : " (a checkpoint)") +
                         ": incomplete; finish it with the same render command and --resume " + path);
    p.tile = PixelBounds{h.x0, h.y0, h.x0 + h.width, h.y0 + h.height};
    return p;
}

bool overlap(const PixelBounds& a, const PixelBounds& b) {
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

// "a/b" counts, as the renderer writes terrell:outsideData:*.
std::pair<unsigned long long, unsigned long long> counts(const std::string& s) {
    unsigned long long a = 0, b = 0;
    std::sscanf(s.c_str(), "%llu/%llu", &a, &b);
    return {a, b};
}

}  // namespace

MergedImage mergeParts(const std::vector<std::string>& paths) {
    if (paths.empty()) throw InputError("merge: no parts given");
    std::vector<Part> parts;
    for (const std::string& path : paths) parts.push_back(readPart(path));
    const Part& ref = parts.front();
    for (const Part& p : parts)
        if (std::string why = partMismatch(p.header, ref.header, "it", ref.path); !why.empty())
            throw InputError(p.path + ": does not belong with " + ref.path + ": " + why);
    const int spp = valueOr(ref.header.ints, "terrell:sppRequested", 0);
    const int width = ref.header.displayWidth > 0 ? ref.header.displayWidth : ref.header.width;
    const int height = ref.header.displayWidth > 0 ? ref.header.displayHeight : ref.header.height;

    // Tiles: equal or disjoint, covering the image; in each, ranges that chain 0 → spp.
    std::map<std::tuple<int, int, int, int>, std::vector<const Part*>> tiles;
    for (const Part& p : parts) tiles[{p.tile.y0, p.tile.x0, p.tile.y1, p.tile.x1}].push_back(&p);
    long long covered = 0;
    for (auto a = tiles.begin(); a != tiles.end(); ++a) {
        const PixelBounds& ta = a->second.front()->tile;
        covered += (long long)ta.width() * ta.height();
        for (auto b = std::next(a); b != tiles.end(); ++b)
            if (overlap(ta, b->second.front()->tile))
                throw InputError(b->second.front()->path + ": pixels " + b->second.front()->tile.text() +
                                 " overlap pixels " + ta.text() + " of " + a->second.front()->path +
                                 " (tiles must be equal or disjoint)");
        std::vector<const Part*>& ranges = a->second;
        std::sort(ranges.begin(), ranges.end(), [](const Part* x, const Part* y) { return x->first < y->first; });
        int next = 0;
        const Part* previous = nullptr;
        for (const Part* p : ranges) {
            if (p->first < next)
                throw InputError(p->path + ": samples " + rangeText(p->first, p->end) + " overlap samples " +
                                 rangeText(previous->first, previous->end) + " of " + previous->path +
                                 " (pixels " + ta.text() + ")");
            if (p->first > next)
                throw InputError("merge: pixels " + ta.text() + ": samples " + rangeText(next, p->first) +
                                 " missing (before " + p->path + ")");
            next = p->end;
            previous = p;
        }
        if (next != spp)
            throw InputError("merge: pixels " + ta.text() + ": samples " + rangeText(next, spp) + " of " +
                             std::to_string(spp) + " missing (after " + previous->path + ")");
    }
    if (covered != (long long)width * height)
        throw InputError("merge: " + std::to_string((long long)width * height - covered) + " of the " +
                         std::to_string(width) + " x " + std::to_string(height) +
                         " pixels are in no part (a tile is missing)");

    // The sums, tile by tile, each tile's ranges in sample order (object.id is the first hit's).
    const AovSet aovs = AovSet::parse(valueOr(ref.header.strings, "terrell:aovs", std::string()));
    const std::string spectral = valueOr(ref.header.strings, "terrell:spectral", std::string());
    MergedImage merged{Film(width, height, aovs,
                            spectral.empty() ? SpectralBins{} : SpectralBins::parse("terrell:spectral", spectral)),
                       {}, int(parts.size()), int(tiles.size())};
    for (const auto& [key, ranges] : tiles) {
        std::optional<Film> tile;
        for (const Part* p : ranges) {
            Film f = filmFromExr(readExr(p->path), p->path);
            if (!tile) tile.emplace(std::move(f));
            else tile->accumulate(f);
        }
        merged.film.accumulate(*tile);
    }

    // Metadata: the common attributes, then the per-part ones merged.
    ImageOutput& out = merged.output;
    for (const auto& [k, v] : ref.header.strings)
        if (!isPerPartAttribute(k)) out.strings[k] = v;
    for (const auto& [k, v] : ref.header.ints)
        if (!isPerPartAttribute(k)) out.ints[k] = v;
    for (const auto& [k, v] : ref.header.doubles)
        if (!isPerPartAttribute(k)) out.doubles[k] = v;
    out.colorspace = valueOr(ref.header.strings, "oiio:ColorSpace", out.colorspace);
    out.halfFloat = ref.header.halfFloat;
    out.strings["terrell:scene"] = valueOr(ref.header.strings, "terrell:scene", std::string());
    out.strings["terrell:samples"] = rangeText(0, spp);
    out.ints["terrell:spp"] = spp;
    out.ints["terrell:parts"] = int(parts.size());
    out.ints["terrell:interrupted"] = 0;
    out.ints["terrell:timeLimited"] = 0;
    double seconds = 0, lost = 0, smeared = 0;
    long long nonFinite = 0;
    bool snapshot = ref.header.doubles.count("terrell:lostPixelShare") > 0;
    std::map<std::string, std::pair<unsigned long long, unsigned long long>> outside;
    for (const Part& p : parts) {
        seconds += valueOr(p.header.doubles, "terrell:renderSeconds", 0.0);
        nonFinite += valueOr(p.header.ints, "terrell:nonFiniteSamples", 0);
        // The snapshot statistics come from each pixel's first sample of a range: those of the
        // parts that start at sample 0 describe the image, weighted by their pixels.
        if (snapshot && p.first == 0) {
            double share = double(p.tile.width()) * p.tile.height() / (double(width) * height);
            lost += share * valueOr(p.header.doubles, "terrell:lostPixelShare", 0.0);
            smeared += share * valueOr(p.header.doubles, "terrell:smearedPixelShare", 0.0);
        }
        for (const auto& [k, v] : p.header.strings)
            if (k.rfind("terrell:outsideData:", 0) == 0) {
                auto [a, b] = counts(v);
                outside[k].first += a;
                outside[k].second += b;
            }
    }
    out.doubles["terrell:renderSeconds"] = seconds;
    out.ints["terrell:nonFiniteSamples"] = int(std::min<long long>(nonFinite, INT32_MAX));
    if (snapshot) {
        out.doubles["terrell:lostPixelShare"] = lost;
        out.doubles["terrell:smearedPixelShare"] = smeared;
    }
    for (const auto& [k, c] : outside) out.strings[k] = std::to_string(c.first) + "/" + std::to_string(c.second);
    recordErrorEstimate(estimateError(merged.film), out.doubles);
    return merged;
}

}  // namespace terrell
