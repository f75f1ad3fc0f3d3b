// Image comparison (io/image_compare.h): first every reason the two images cannot be compared,
// each a one-line CompareError naming B (the test) and the field, then the metrics.
#include "io/image_compare.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "io/spectral_channels.h"

namespace terrell {

namespace {

constexpr const char* kColorSpaceKey = "oiio:ColorSpace";
// OpenEXR's default when a file has no chromaticities: Rec.709 primaries, D65 white.
constexpr const char* kDefaultColorSpace = "Linear Rec.709 (sRGB)";
// The two strategies first: they say what differs; terrell:model only names the pair.
constexpr const char* kModelKeys[] = {"terrell:geometry", "terrell:doppler", "terrell:model"};
// Groups reported first, in this order; any other group follows, by name.
constexpr const char* kGroupOrder[] = {"rgb", "alpha", "depth", "normal", "object",
                                       "doppler", "time", "spectral"};

std::string groupOf(const std::string& channel) {
    if (channel == "R" || channel == "G" || channel == "B") return "rgb";
    if (channel == "A") return "alpha";
    if (channel == "Z") return "depth";
    if (parseSpectralChannel(channel)) return "spectral";
    return channel.substr(0, channel.find('.'));
}

// "'VALUE'" or `absent` for a string attribute, as the error messages quote it.
std::string quoted(const ExrImage& image, const std::string& key, const char* absent) {
    auto it = image.strings.find(key);
    return it == image.strings.end() ? absent : "'" + it->second + "'";
}

// Channel name -> index.
std::map<std::string, size_t> channelIndex(const ExrImage& image) {
    std::map<std::string, size_t> index;
    for (size_t i = 0; i < image.channels.size(); ++i) index[image.channels[i].name] = i;
    return index;
}

void requireWellFormed(const ExrImage& image, const std::string& name) {
    const size_t pixels = size_t(std::max(image.width, 0)) * size_t(std::max(image.height, 0));
    for (const ExrChannel& ch : image.channels)
        if (ch.pixels.size() != pixels)
            throw std::invalid_argument(name + ": channel '" + ch.name + "' has " +
                                        std::to_string(ch.pixels.size()) + " values, not " +
                                        std::to_string(pixels));
}

}  // namespace

// Every reason A and B cannot be compared, in the order a user would fix them.
void requireComparable(const ExrImage& a, const std::string& aName, const ExrImage& b,
                       const std::string& bName, const CompareOptions& options) {
    requireWellFormed(a, aName);
    requireWellFormed(b, bName);
    if (a.width != b.width || a.height != b.height)
        throw CompareError(bName + ": size is " + std::to_string(b.width) + "x" +
                           std::to_string(b.height) + ", " + aName + " is " +
                           std::to_string(a.width) + "x" + std::to_string(a.height));
    const auto aIndex = channelIndex(a), bIndex = channelIndex(b);
    // Spectral channels first, so a wavelength mismatch is called one rather than a missing
    // channel.
    for (bool spectralPass : {true, false}) {
        const std::string why = spectralPass ? " (spectral channels at different wavelengths)" : "";
        for (const auto& [name, i] : bIndex)
            if (bool(parseSpectralChannel(name)) == spectralPass && !aIndex.count(name))
                throw CompareError(bName + ": channel '" + name + "' is not in " + aName + why);
        for (const auto& [name, i] : aIndex)
            if (bool(parseSpectralChannel(name)) == spectralPass && !bIndex.count(name))
                throw CompareError(bName + ": no channel '" + name + "', " + aName + " has one" +
                                   why);
    }
    // quoted(.., "") tells an absent attribute ("") from an empty one ("''").
    if (quoted(a, kColorSpaceKey, "") != quoted(b, kColorSpaceKey, ""))
        throw CompareError(bName + ": " + kColorSpaceKey + " is " +
                           quoted(b, kColorSpaceKey, "absent") + ", " + aName + " has " +
                           quoted(a, kColorSpaceKey, "none"));
    if (options.crossModel) return;
    for (const char* key : kModelKeys)
        if (quoted(a, key, "") != quoted(b, key, ""))
            throw CompareError(bName + ": " + key + " is " + quoted(b, key, "absent") + ", " +
                               aName + " has " + quoted(a, key, "none") +
                               " (use --cross-model to compare different models)");
}

namespace {

struct GroupSums {
    double squared = 0, relative = 0, referenceSquared = 0;
    size_t count = 0;
};

}  // namespace

std::string rgbColorspace(const ExrImage& a, const std::string& aName,
                          const ColorPipeline& colour) {
    auto cs = a.strings.find(kColorSpaceKey);
    const std::string colorspace = cs == a.strings.end() ? kDefaultColorSpace : cs->second;
    if (!colour.hasColorspace(colorspace)) {
        std::string known;
        for (const std::string& n : colour.colorspaces()) known += (known.empty() ? "" : ", ") + n;
        throw CompareError(aName + ": " + kColorSpaceKey + " '" + colorspace +
                           "' is not a colour space of " + colour.configPath() + " (known: " +
                           known + ")");
    }
    return colorspace;
}

std::vector<float> xyzOfRgb(const ExrImage& image, const std::string& colorspace,
                            const ColorPipeline& colour) {
    const size_t pixels = size_t(image.width) * size_t(image.height);
    std::vector<float> xyz(3 * pixels);
    const char* rgb[] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
        const std::vector<float>& src = image.channel(rgb[c])->pixels;
        for (size_t i = 0; i < pixels; ++i) xyz[3 * i + c] = src[i];
    }
    colour.toXyz(colorspace, xyz.data(), pixels);
    return xyz;
}

std::optional<double> ImageComparison::metric(const std::string& name) const {
    for (const Metric& m : metrics)
        if (m.name == name) return m.value;
    return std::nullopt;
}

ImageComparison compareImages(const ExrImage& a, const std::string& aName, const ExrImage& b,
                              const std::string& bName, const ColorPipeline& colour,
                              const CompareOptions& options) {
    if (options.white && !(std::isfinite(*options.white) && *options.white > 0))
        throw std::invalid_argument("compareImages: white Y_w must be finite and > 0");
    requireComparable(a, aName, b, bName, options);

    ImageComparison result;
    result.width = a.width;
    result.height = a.height;
    const auto aIndex = channelIndex(a), bIndex = channelIndex(b);
    const size_t pixels = size_t(a.width) * size_t(a.height);

    // Sums per group, reported below in the order the header gives.
    std::map<std::string, GroupSums> sums;
    for (const ExrChannel& ca : a.channels) {
        const std::vector<float>& pb = b.channels[bIndex.at(ca.name)].pixels;
        GroupSums& s = sums[groupOf(ca.name)];
        for (size_t i = 0; i < pixels; ++i) {
            const double x = ca.pixels[i], d = x - double(pb[i]);
            s.squared += d * d;
            s.relative += d * d / (x * x + kRelMseEpsilon);
            s.referenceSquared += x * x;
        }
        s.count += pixels;
    }
    std::vector<std::string> groups;
    for (const char* g : kGroupOrder)
        if (sums.count(g)) groups.push_back(g);
    for (const auto& [g, s] : sums)
        if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
    for (const std::string& g : groups) {
        const GroupSums& s = sums[g];
        result.metrics.push_back({g + ".rmse", std::sqrt(s.squared / double(s.count))});
        result.metrics.push_back({g + ".relmse", s.relative / double(s.count)});
    }

    if (aIndex.count("R") && aIndex.count("G") && aIndex.count("B")) {
        result.colorspace = rgbColorspace(a, aName, colour);
        const std::vector<float> xyzA = xyzOfRgb(a, result.colorspace, colour);
        const std::vector<float> xyzB = xyzOfRgb(b, result.colorspace, colour);
        if (options.white) {
            result.white = *options.white;
            result.whiteRule = WhiteRule::Given;
        } else {
            const auto [white, rule] = whiteLuminance(xyzA);
            result.white = white;
            result.whiteRule = rule;
        }
        const CieLab lab(*result.white);
        std::vector<double> de(pixels);
        tbb::parallel_for(size_t(0), pixels, [&](size_t i) {
            de[i] = CieLab::deltaE2000(lab(xyzA[3 * i], xyzA[3 * i + 1], xyzA[3 * i + 2]),
                                       lab(xyzB[3 * i], xyzB[3 * i + 1], xyzB[3 * i + 2]));
        });
        double mean = 0, p95 = std::numeric_limits<double>::quiet_NaN();
        for (double v : de) mean += v;
        mean /= double(pixels);
        if (std::isfinite(mean)) p95 = percentile(std::move(de), 95);
        result.metrics.push_back({"de2000.mean", mean});
        result.metrics.push_back({"de2000.p95", p95});
    }

    if (sums.count("spectral")) {
        const GroupSums& s = sums["spectral"];
        const double relerr = s.squared == 0 ? 0.0 : std::sqrt(s.squared / s.referenceSquared);
        result.metrics.push_back({"spectral.relerr", relerr});
    }
    return result;
}

}  // namespace terrell
