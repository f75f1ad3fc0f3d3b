// Comparing two EXR images, A (the reference) and B (the test), channel group by channel group,
// in CIEDE2000 and, for spectral images, over the whole spectrum: the library behind
// `terrell compare` (and later a study command and a Python module, hence no printing here).
//
// Channel groups: rgb (R, G, B), alpha (A), depth (Z), spectral (channels named as
// io/spectral_channels.h says, "S0.<λ>nm"), and every other channel in the group named by its
// prefix before the first '.' (normal.X/Y/Z -> normal, object.id -> object, doppler.D ->
// doppler, time.T -> time; a name without '.' is its own group). For each group present, over
// all its pixels and channels (n values):
//   <group>.rmse    sqrt(Σ (a − b)² / n)
//   <group>.relmse  Σ [(a − b)² / (a² + ε)] / n, ε = kRelMseEpsilon = 1e-2: Rousselle, Knaus &
//                   Zwicker's relative MSE (2011), normalised by the reference only; ε keeps
//                   black reference pixels from dominating (at a = 0 it is the squared error
//                   over 0.01, i.e. a 0.1 error counts as a relative error of 1).
// With R, G and B:
//   de2000.mean, de2000.p95   CIEDE2000 per pixel, its mean and 95th percentile: RGB in the
//                   files' colour space -> CIE XYZ (D65) through OpenColorIO, divided by a white
//                   luminance Y_w, -> CIELAB against the D65 white (xy 0.3127, 0.3290; Y = 1)
//                   by Little CMS's cmsXYZ2Lab, -> cmsCIE2000DeltaE(kL = kC = kH = 1).
//                   The images are absolute (Y = 1 is 72,983 cd/m²: a radiance of 1 W·m⁻²·sr⁻¹·
//                   nm⁻¹ at every wavelength), so CIELAB needs a white: Y_w is the 99th
//                   percentile of the reference's Y (the brightest percent — highlights, lamps
//                   seen directly — maps above L* = 100 rather than setting the white), else its
//                   maximum when that percentile is not positive, else 1 when the reference is
//                   black; CompareOptions::white overrides it. The same Y_w is applied to both
//                   images, so a test image that is uniformly brighter shows as a difference.
// With spectral channels in both:
//   spectral.relerr ||A − B||₂ / ||A||₂ over all pixels and wavelengths (0 when both are zero,
//                   +inf when only A is).
// Percentiles are nearest-rank (the smallest value with at least p of the values at or below
// it). A NaN or infinity in the inputs makes the metrics it enters NaN or infinite: the caller
// decides what a non-finite metric means (`terrell compare` fails it).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "io/cie_lab.h"
#include "io/color_pipeline.h"
#include "io/exr_image.h"
#include "util/error.h"

namespace terrell {

constexpr double kRelMseEpsilon = 1e-2;

// Two images that cannot be compared — different sizes, channel sets, spectral wavelengths,
// oiio:ColorSpace, or model metadata — as one line naming the file and the field. A user error
// (an InputError), distinct from images that were compared and differ, which is a result.
struct CompareError : InputError {
    using InputError::InputError;
};

struct CompareOptions {
    // Allow different terrell:model, terrell:geometry, terrell:doppler (a colour-shift study
    // compares the same scene under two models on purpose). Off: a difference is a CompareError.
    bool crossModel = false;
    // Y_w for CIEDE2000 (finite, > 0); unset: the rule above.
    std::optional<double> white;
};

struct Metric {
    std::string name;  // "rgb.rmse", "de2000.p95", "spectral.relerr", ...
    double value;
};

struct ImageComparison {
    int width = 0, height = 0;
    std::string colorspace;       // of the RGB of both (oiio:ColorSpace; absent: Linear Rec.709)
    std::optional<double> white;  // Y_w used for CIEDE2000; unset when there is no R, G, B
    WhiteRule whiteRule = WhiteRule::Given;
    // Groups in the order rgb, alpha, depth, normal, object, doppler, time, spectral, then the
    // others by name, each as .rmse, .relmse; then de2000.mean, de2000.p95, spectral.relerr.
    std::vector<Metric> metrics;

    std::optional<double> metric(const std::string& name) const;
};

// `referenceName` and `testName` (usually the paths) name the files in CompareError messages,
// e.g. "b.exr: terrell:doppler is 'paper', a.exr has 'exact' (use --cross-model to compare
// different models)". Throws CompareError (above, and when the files' colour space is not in
// `colour`'s config). Both images must be well formed (every channel width × height values;
// std::invalid_argument otherwise).
ImageComparison compareImages(const ExrImage& reference, const std::string& referenceName,
                              const ExrImage& test, const std::string& testName,
                              const ColorPipeline& colour, const CompareOptions& options = {});

// The steps compareImages begins with, shared with the other comparisons of two files
// (io/statistical_compare.h) so that every one refuses the same pairs with the same line.
//
// Both images well formed (std::invalid_argument otherwise), then every reason they cannot be
// compared (size, channel sets, spectral wavelengths, oiio:ColorSpace, and without
// options.crossModel the model metadata), as CompareError naming the test file.
void requireComparable(const ExrImage& reference, const std::string& referenceName,
                       const ExrImage& test, const std::string& testName,
                       const CompareOptions& options);
// The colour space of the reference's R, G, B: its oiio:ColorSpace, absent: OpenEXR's default
// "Linear Rec.709 (sRGB)". CompareError naming the reference when `colour`'s config lacks it.
std::string rgbColorspace(const ExrImage& reference, const std::string& referenceName,
                          const ColorPipeline& colour);
// Interleaved CIE XYZ (D65) of the image's R, G, B (which it must have) in `colorspace`, through
// OpenColorIO: the XYZ the render mapped to that RGB.
std::vector<float> xyzOfRgb(const ExrImage& image, const std::string& colorspace,
                            const ColorPipeline& colour);

}  // namespace terrell
