// How far an image is from its own converged value, estimated from the image alone
// (docs/physics.md 12): from each pixel's estimated covariance of its mean CIE XYZ (Film::error,
// the spread of its independent replicates).
//
//   deltaE2000    the expected mean CIEDE2000 of the image against its converged value, in the
//                 convention of `terrell compare` (io/cie_lab.h) with the image's own white
//                 (the 99th percentile of its Y). Per pixel, the mean of ΔE2000(m, m ± d_c) over
//                 the contrasts d_c of its replicates (error_estimate.cpp: sums of replicate
//                 errors in which the converged value cancels, each with the variance of the
//                 pixel's mean), then averaged over the pixels: a resampling through ΔE2000
//                 itself, which bends too much at dark and saturated pixels for a Jacobian.
//   relativeRmsY  sqrt(mean over pixels of Var(Y)) / (mean over pixels of Y): the relative RMS
//                 error of the luminance, what `terrell compare` would measure as
//                 sqrt(mean (Y − Y_converged)²) / mean Y_converged.
// Both assume that the converged value is the image's expectation: they measure noise, not bias
// (a model's approximation, a wrong formula), and paths too rare for any replicate to have met
// them yet are in neither the image nor its error bar. The ΔE estimate reads low where chroma
// noise is large (by up to 20 % on the glass of materials.gltf, docs/physics.md 12): CIEDE2000
// weighs a chroma difference by the mean chroma of its two colours, and both of the estimate's
// are noisy where one of the measurement's is the converged colour.
#pragma once
#include <cstddef>
#include <map>
#include <string>

#include "core/film.h"
#include "io/cie_lab.h"

namespace terrell {

struct ErrorEstimate {
    double deltaE2000 = 0;
    double relativeRmsY = 0;
    double whiteY = 1;
    WhiteRule whiteRule = WhiteRule::Black;
    size_t pixels = 0;           // pixels with an estimate (at least two replicates hold samples)
    size_t withoutEstimate = 0;  // pixels without one (fewer than two samples): not in the means
    bool valid() const { return pixels > 0; }
};

// A function of the film's sums alone: the same film gives the same estimate.
ErrorEstimate estimateError(const Film& film);

// The estimate's metadata (terrell:estimatedDeltaE, terrell:estimatedRelativeRmsY and
// terrell:estimatedPixelShare, the share of the pixels it covers), when it has one.
void recordErrorEstimate(const ErrorEstimate& estimate, std::map<std::string, double>& doubles);

}  // namespace terrell
