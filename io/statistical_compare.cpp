// Statistical comparison (io/statistical_compare.h): the files' requirements first, each a
// one-line CompareError, then the per-pixel estimates, the region tests and the per-pixel share.
#include "io/statistical_compare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "util/student_t.h"

namespace terrell {

namespace {

constexpr const char* kStderrChannels[] = {"stderr.X", "stderr.Y", "stderr.Z"};
constexpr const char* kSppKey = "terrell:spp";
constexpr const char* kReplicatesKey = "terrell:replicates";
constexpr double kInfinity = std::numeric_limits<double>::infinity();

void requireChannels(const ExrImage& image, const std::string& name) {
    for (const char* channel : {"R", "G", "B", "stderr.X", "stderr.Y", "stderr.Z"})
        if (!image.channel(channel))
            throw CompareError(name + ": no channel '" + channel +
                               "' (a statistical comparison needs R, G, B and the standard "
                               "errors stderr.X, stderr.Y, stderr.Z)");
}

// ν of the file's per-pixel variance estimates, min(n, R) − 1 (n − 1 without R). A file whose
// ν is 0 has no estimate in any pixel: nothing can be tested, which is an error, not a pass.
double replicateDof(const ExrImage& image, const std::string& name) {
    auto spp = image.ints.find(kSppKey);
    if (spp == image.ints.end())
        throw CompareError(name + ": no int " + kSppKey +
                           " (the samples per pixel give the standard errors their degrees of "
                           "freedom)");
    if (spp->second < 0)
        throw CompareError(name + ": " + kSppKey + " is " + std::to_string(spp->second) +
                           ", not a count of samples");
    int estimates = spp->second;
    std::string replicatesNote;
    auto replicates = image.ints.find(kReplicatesKey);
    if (replicates != image.ints.end()) {
        if (replicates->second < 1)
            throw CompareError(name + ": " + kReplicatesKey + " is " +
                               std::to_string(replicates->second) + ", must be >= 1");
        estimates = std::min(estimates, replicates->second);
        replicatesNote = std::string(" and ") + kReplicatesKey + " " +
                         std::to_string(replicates->second);
    }
    if (estimates < 2)
        throw CompareError(name + ": " + kSppKey + " " + std::to_string(spp->second) +
                           (replicatesNote.empty() ? " leaves no degrees of freedom (n - 1 = 0)"
                                                   : replicatesNote +
                                                         " leave no degrees of freedom "
                                                         "(min(n, R) - 1 = 0)") +
                           ": its pixels have no standard error");
    return estimates - 1;
}

// One image's per-pixel mean XYZ and variance of that mean (se²), interleaved; variance NaN
// where the pixel has no estimate (a standard error negative or not finite).
struct PixelEstimates {
    std::vector<float> mean;
    std::vector<double> variance;
    double dof = 0;
};

PixelEstimates estimatesOf(const ExrImage& image, const std::string& name,
                           const std::string& colorspace, const ColorPipeline& colour) {
    PixelEstimates e;
    e.mean = xyzOfRgb(image, colorspace, colour);
    e.dof = replicateDof(image, name);
    const size_t pixels = size_t(image.width) * size_t(image.height);
    e.variance.assign(3 * pixels, std::numeric_limits<double>::quiet_NaN());
    for (int c = 0; c < 3; ++c) {
        const std::vector<float>& se = image.channel(kStderrChannels[c])->pixels;
        for (size_t i = 0; i < pixels; ++i)
            if (std::isfinite(se[i]) && se[i] >= 0) e.variance[3 * i + c] = double(se[i]) * se[i];
    }
    return e;
}

// The image with the channels the test reads alone (R, G, B, stderr.X/Y/Z): a checkpoint's
// film state or another list of AOVs does not make two renders incomparable.
ExrImage testedChannels(const ExrImage& image) {
    ExrImage out = image;
    out.channels.erase(std::remove_if(out.channels.begin(), out.channels.end(),
                                      [](const ExrChannel& c) {
                                          for (const char* n : {"R", "G", "B", "stderr.X", "stderr.Y", "stderr.Z"})
                                              if (c.name == n) return false;
                                          return true;
                                      }),
                       out.channels.end());
    return out;
}

enum class PixelState { Estimated, Skipped, NonFinite };

PixelState stateOf(const PixelEstimates& a, const PixelEstimates& b, size_t i) {
    for (int c = 0; c < 3; ++c)
        if (!std::isfinite(a.mean[3 * i + c]) || !std::isfinite(b.mean[3 * i + c]))
            return PixelState::NonFinite;
    for (int c = 0; c < 3; ++c)
        if (std::isnan(a.variance[3 * i + c]) || std::isnan(b.variance[3 * i + c]))
            return PixelState::Skipped;
    return PixelState::Estimated;
}

// Welch–Satterthwaite: the degrees of freedom of a sum of variance estimates v_i with ν_i each,
// (Σ v_i)² / Σ v_i² / ν_i, from the sums Σ v_i and Σ v_i² / ν_i. +inf for a sum known exactly.
double welchDof(double variance, double squaresOverDof) {
    return squaresOverDof > 0 ? variance * variance / squaresOverDof : kInfinity;
}

// The Welch test of one channel of one region (pixels: the estimated ones in it).
RegionTest regionTest(const PixelEstimates& a, const PixelEstimates& b,
                      const std::vector<size_t>& pixels, int channel) {
    RegionTest t;
    t.channel = channel;
    t.pixels = int(pixels.size());
    double sumA = 0, sumB = 0, varA = 0, varB = 0, squaresOverDof = 0;
    for (size_t i : pixels) {
        const size_t k = 3 * i + size_t(channel);
        sumA += a.mean[k];
        sumB += b.mean[k];
        varA += a.variance[k];
        varB += b.variance[k];
        squaresOverDof +=
            a.variance[k] * a.variance[k] / a.dof + b.variance[k] * b.variance[k] / b.dof;
    }
    const double m = double(pixels.size());
    t.meanA = sumA / m;
    t.meanB = sumB / m;
    t.varianceA = varA / (m * m);
    t.varianceB = varB / (m * m);
    const double variance = t.varianceA + t.varianceB, difference = t.meanA - t.meanB;
    // Both zero: p is 0 for any difference (and the caller skips equal means).
    t.t = variance > 0 ? difference / std::sqrt(variance) : std::copysign(kInfinity, difference);
    // The m⁴ of (se_i² / m²)² cancels against the numerator's.
    t.dof = welchDof(varA + varB, squaresOverDof);
    t.p = variance > 0 ? studentTwoSidedP(t.t, t.dof) : 0.0;
    return t;
}

// Whether a pixel's worst channel differs by more than k standard errors of the difference (a
// channel without noise in either image by any amount).
bool beyond(const PixelEstimates& a, const PixelEstimates& b, size_t i, double k) {
    for (size_t j = 3 * i; j < 3 * i + 3; ++j) {
        const double difference = std::abs(double(a.mean[j]) - double(b.mean[j]));
        if (difference > k * std::sqrt(a.variance[j] + b.variance[j])) return true;
    }
    return false;
}

// The chance that an estimated pixel of a region is beyond k when the images agree: each
// channel with noise beyond k with the Student probability `tail` of its region.
double chanceBeyond(const PixelEstimates& a, const PixelEstimates& b, size_t i,
                    const double tail[3]) {
    double within = 1;
    for (size_t c = 0; c < 3; ++c)
        if (a.variance[3 * i + c] + b.variance[3 * i + c] > 0) within *= 1 - tail[c];
    return 1 - within;
}

}  // namespace

size_t StatisticalComparison::estimatedPixels() const {
    return size_t(width) * size_t(height) - skippedPixels - nonFinitePixels;
}

const RegionTest* StatisticalComparison::smallest() const {
    if (tests.empty()) return nullptr;
    return &*std::min_element(tests.begin(), tests.end(),
                              [](const RegionTest& x, const RegionTest& y) { return x.p < y.p; });
}

StatisticalComparison compareStatistically(const ExrImage& aFile, const std::string& aName,
                                           const ExrImage& bFile, const std::string& bName,
                                           const ColorPipeline& colour,
                                           const StatisticalOptions& options) {
    if (options.region < 1)
        throw std::invalid_argument("compareStatistically: region must be >= 1");
    if (!(options.alpha > 0 && options.alpha < 1))
        throw std::invalid_argument("compareStatistically: alpha must be in (0, 1)");
    if (!(std::isfinite(options.sigma) && options.sigma > 0))
        throw std::invalid_argument("compareStatistically: sigma must be finite and > 0");
    requireChannels(aFile, aName);
    requireChannels(bFile, bName);
    const ExrImage a = testedChannels(aFile), b = testedChannels(bFile);
    CompareOptions comparable;
    comparable.crossModel = options.crossModel;
    requireComparable(a, aName, b, bName, comparable);

    StatisticalComparison r;
    r.width = a.width;
    r.height = a.height;
    r.options = options;
    r.colorspace = rgbColorspace(a, aName, colour);
    r.halfRgb = a.halfFloat || b.halfFloat;
    const PixelEstimates ea = estimatesOf(a, aName, r.colorspace, colour);
    const PixelEstimates eb = estimatesOf(b, bName, r.colorspace, colour);
    r.dofA = ea.dof;
    r.dofB = eb.dof;

    const size_t pixels = size_t(a.width) * size_t(a.height);
    std::vector<PixelState> state(pixels);
    for (size_t i = 0; i < pixels; ++i) {
        state[i] = stateOf(ea, eb, i);
        r.skippedPixels += state[i] == PixelState::Skipped;
        r.nonFinitePixels += state[i] == PixelState::NonFinite;
    }
    if (r.estimatedPixels() == 0 && r.nonFinitePixels == 0)
        throw CompareError(bName + ": no pixel has a finite standard error in both " + bName +
                           " and " + aName);

    const int side = options.region;
    std::vector<size_t> estimated;
    double studentSum = 0;  // over the estimated pixels, of chanceBeyond
    for (int y0 = 0; y0 < a.height; y0 += side)
        for (int x0 = 0; x0 < a.width; x0 += side) {
            ++r.regions;
            const int w = std::min(side, a.width - x0), h = std::min(side, a.height - y0);
            estimated.clear();
            for (int y = y0; y < y0 + h; ++y)
                for (int x = x0; x < x0 + w; ++x) {
                    const size_t i = size_t(y) * size_t(a.width) + size_t(x);
                    if (state[i] == PixelState::Estimated) estimated.push_back(i);
                }
            if (estimated.empty()) continue;
            double tail[3];
            for (int c = 0; c < 3; ++c) {
                RegionTest t = regionTest(ea, eb, estimated, c);
                // A pixel's difference has Welch's ν of the region's mean pixel variances of A
                // and B (a pixel's own, from a few replicates each, would bias it low).
                const double vA = t.varianceA * t.pixels, vB = t.varianceB * t.pixels;
                tail[c] = vA + vB > 0 ? studentTwoSidedP(options.sigma,
                                                         welchDof(vA + vB, vA * vA / ea.dof +
                                                                               vB * vB / eb.dof))
                                      : 0.0;
                if (t.varianceA + t.varianceB == 0 && t.meanA == t.meanB) {
                    ++r.skippedTests;
                    continue;
                }
                t.x0 = x0;
                t.y0 = y0;
                t.width = w;
                t.height = h;
                r.pMin = std::min(r.pMin, t.p);
                r.tests.push_back(t);
            }
            for (size_t i : estimated) {
                r.pixelsBeyond += beyond(ea, eb, i, options.sigma);
                studentSum += chanceBeyond(ea, eb, i, tail);
            }
        }
    // 1 − (1 − p)^m without the rounding of 1 − p for a small p.
    const double m = double(r.tests.size());
    r.pFamily = r.tests.empty() ? 1.0 : -std::expm1(m * std::log1p(-r.pMin));
    r.differ = r.pFamily < options.alpha || r.nonFinitePixels > 0;

    const double n = double(r.estimatedPixels());
    r.shareBeyond = n > 0 ? double(r.pixelsBeyond) / n : 0.0;
    r.studentShare = n > 0 ? studentSum / n : 0.0;
    const double withinOne = 1 - studentTwoSidedP(options.sigma, kInfinity);
    r.normalShare = 1 - withinOne * withinOne * withinOne;
    return r;
}

}  // namespace terrell
