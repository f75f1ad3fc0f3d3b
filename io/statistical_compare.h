// Whether two renders of one picture agree within their own noise — `terrell compare A B
// --statistical`. A render that records its error bars holds, beside each pixel's mean, the
// estimated standard error of that mean's CIE XYZ (channels stderr.X, stderr.Y, stderr.Z: the
// same absolute XYZ that OpenColorIO maps to the file's R, G, B in its oiio:ColorSpace), with
// the int attributes terrell:spp (n, the samples per pixel) and terrell:replicates (R): sample s
// of a pixel belongs to replicate s mod R, and the variance is estimated from the R replicate
// means, so it has ν = min(n, R) − 1 degrees of freedom (ν = n − 1 when terrell:replicates is
// absent). A file with ν = 0 (n < 2, or R = 1) has an estimate in no pixel and is refused; a
// pixel whose standard error is negative or not finite has none either: it is skipped and
// counted.
//
// The image is cut into regions of `region` × `region` pixels from the top left (those at the
// right and bottom edges smaller). For each region and each of X, Y, Z, over the m pixels that
// have an estimate in both images, Welch's t-test of A's region mean against B's:
//   mean      x̄ = Σ x_i / m, the mean of the pixels' means;
//   variance  s² = Σ se_i² / m², the pixels' errors taken as independent;
//   t         (x̄_A − x̄_B) / sqrt(s_A² + s_B²);
//   ν         Welch–Satterthwaite's (s_A² + s_B²)² / Σ_i (se_i² / m²)² / ν_i over the pixels
//             of both images;
//   p         two-sided, from Student's t with that ν (util/student_t.h).
// A test in which both variances are 0 is skipped when the means are equal (nothing to test) and
// has p = 0 when they differ. The images differ when Šidák's family p, 1 − (1 − p_min)^m over
// the m tests made, is below alpha (or when a pixel's mean is NaN or infinite: a render that
// made one is not within its noise of anything).
//
// What it assumes: the replicates are independent, so each pixel's variance estimate is
// unbiased; a region mean of m pixels is close to normal (the central limit theorem over the
// pixels and the samples in them); the pixels' errors are independent of one another. Each
// sample falls in one pixel (a box filter), so neighbours are correlated only through the
// sampler, whose stratification across pixels makes their errors negatively correlated if at
// all: then the true variance of a region mean is below Σ var_i / m² and the test is
// conservative (it calls "differ" less often than alpha). Rounding is not in the error bars: a
// file whose R, G, B are HALF (halfRgb below) rounds each by up to 2⁻¹¹ relative.
//
// Per pixel, as a second look: the share of the pixels with an estimate in both whose worst
// channel differs by more than k standard errors of the difference,
// max_c |x_A − x_B| / sqrt(se_A² + se_B²) > k, beside two expectations for images that agree:
//   normalShare   1 − (1 − 2Φ(−k))³, the worst of three independent normal channels. X, Y and Z
//                 of a pixel are correlated (the same paths make them); by Šidák's inequality
//                 the share of the worst of three correlated normal channels is at most this
//                 and at least the single channel's 2Φ(−k) (0.27 % at k = 3; 0.81 % for three).
//   studentShare  the same with Student's t in place of the normal, averaged over the pixels:
//                 a variance estimated from R = 4 replicates makes the ratio heavy-tailed (at
//                 ν = 6, P(|t| > 3) = 2.4 % against the normal's 0.27 %), so this is what an
//                 agreeing pair of such renders shows. Each channel of a pixel takes Welch's ν
//                 of its region's mean pixel variances in A and B, (v_A + v_B)² / (v_A²/ν_A +
//                 v_B²/ν_B): the same formula with the pixel's own estimates would be biased low
//                 (for two 4-replicate pixels of equal noise: exactly 6, but 5.0 on average
//                 from the estimates, and the share 9 % instead of 7 % at k = 3). A channel
//                 without noise in either counts 0.
#pragma once
#include <string>
#include <vector>

#include "io/color_pipeline.h"
#include "io/exr_image.h"
#include "io/image_compare.h"

namespace terrell {

struct StatisticalOptions {
    int region = 8;        // side of a region in pixels (>= 1)
    double alpha = 0.01;   // significance for the family of all tests (0 < alpha < 1)
    double sigma = 3;      // k of the per-pixel share (finite, > 0)
    bool crossModel = false;  // as CompareOptions::crossModel
};

// One Welch test: one channel's mean over one region, A against B.
struct RegionTest {
    int x0 = 0, y0 = 0, width = 0, height = 0;  // the region
    int channel = 0;                            // 0, 1, 2: X, Y, Z
    int pixels = 0;                             // m: those with an estimate in both images
    double meanA = 0, meanB = 0;                // x̄
    double varianceA = 0, varianceB = 0;        // s², of the region means
    double t = 0, dof = 0, p = 1;               // dof +inf when both variances are 0
};

struct StatisticalComparison {
    int width = 0, height = 0;
    std::string colorspace;  // of both files' R, G, B
    StatisticalOptions options;
    double dofA = 0, dofB = 0;    // ν of each file's per-pixel variance estimates
    bool halfRgb = false;         // either file stores R, G, B as HALF
    size_t skippedPixels = 0;     // no estimate in A or in B (and a finite mean in both)
    size_t nonFinitePixels = 0;   // a NaN or infinite mean XYZ in A or in B
    size_t regions = 0;           // ceil(width / region) · ceil(height / region)
    size_t skippedTests = 0;      // both variances 0 and equal means
    std::vector<RegionTest> tests;  // the tests made: regions by rows from the top, X, Y, Z each
    double pMin = 1;              // the smallest p of the tests (1 when none was made)
    double pFamily = 1;           // Šidák: 1 − (1 − pMin)^tests.size()
    bool differ = false;          // pFamily < alpha, or nonFinitePixels > 0
    // Per pixel, over the pixels with an estimate in both (the header's second look).
    size_t pixelsBeyond = 0;
    double shareBeyond = 0, normalShare = 0, studentShare = 0;

    size_t estimatedPixels() const;   // width · height − skipped − non-finite
    const RegionTest* smallest() const;  // the test of pMin, null when none was made
};

// Throws CompareError, one line naming the file and the channel or attribute: when either
// image lacks R, G, B or stderr.X, stderr.Y, stderr.Z; then for every reason compareImages
// refuses the pair (io/image_compare.h: size, channels, colour space, and without
// options.crossModel the model metadata); when either lacks terrell:spp, has a terrell:spp or
// terrell:replicates that is not a count, or has ν = 0; and when no pixel has an estimate in
// both. std::invalid_argument for options out of range or a malformed image.
StatisticalComparison compareStatistically(const ExrImage& a, const std::string& aName,
                                           const ExrImage& b, const std::string& bName,
                                           const ColorPipeline& colour,
                                           const StatisticalOptions& options = {});

}  // namespace terrell
