#include "io/error_estimate.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <vector>

namespace terrell {

namespace {

// The contrasts of a pixel's replicates (docs/physics.md 12): combinations Σ c_r m_r of the
// replicate means with Σ c_r = 0, so that the converged value cancels and what is left is
// made of the replicates' errors alone, scaled to the variance of the pixel's mean,
// Σ c_r² / n_r = 1 / n for replicates of n_r of its n samples (that of independent samples).
// Four replicates give the three splits into two pairs, ¼(m_a + m_b − m_c − m_d) for equal
// counts: sums of all four errors, like the mean's own error, with its variance and its tails
// (a replicate's own deviation m_r − m is mostly one replicate's error, whose tails are four
// times as heavy, and √ of a variance from four replicates is as biased). Two or three
// replicates give the differences of their pairs. Returns how many contrasts it wrote.
int contrasts(const Film::PixelError& p, XYZ out[3]) {
    int used[kReplicates], k = 0;
    double n = 0;
    for (int r = 0; r < kReplicates; ++r)
        if (p.replicateSamples[r] > 0) {
            used[k++] = r;
            n += p.replicateSamples[r];
        }
    auto combine = [&](const int* plus, const int* minus, int each) {
        double inverse = 0;  // Σ 1 / n_r over the replicates in the contrast
        XYZ d{0, 0, 0};
        for (int j = 0; j < each; ++j) {
            inverse += 1.0 / p.replicateSamples[plus[j]] + 1.0 / p.replicateSamples[minus[j]];
            const XYZ &a = p.replicateMean[plus[j]], &b = p.replicateMean[minus[j]];
            d = XYZ{d.x + a.x - b.x, d.y + a.y - b.y, d.z + a.z - b.z};
        }
        const double c = 1.0 / std::sqrt(n * inverse);  // the scale giving Σ c² / n_r = 1 / n
        return XYZ{c * d.x, c * d.y, c * d.z};
    };
    if (k == 4) {
        const int splits[3][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}};
        for (int s = 0; s < 3; ++s) {
            const int plus[2] = {used[splits[s][0]], used[splits[s][1]]};
            const int minus[2] = {used[splits[s][2]], used[splits[s][3]]};
            out[s] = combine(plus, minus, 2);
        }
        return 3;
    }
    int written = 0;
    for (int a = 0; a < k; ++a)
        for (int b = a + 1; b < k; ++b) out[written++] = combine(&used[a], &used[b], 1);
    return written;
}

}  // namespace

ErrorEstimate estimateError(const Film& film) {
    static_assert(kReplicates == 4, "contrasts() splits four replicates into pairs");
    ErrorEstimate e;
    const auto [white, rule] = whiteLuminance(film.xyz());
    e.whiteY = white;
    e.whiteRule = rule;
    const CieLab lab(white);
    const int w = film.width(), h = film.height();
    const size_t n = size_t(w) * h;
    std::vector<double> de(n, 0.0), varY(n, 0.0), meanY(n, 0.0);
    std::vector<char> has(n, 0);
    tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            const Film::PixelError p = film.error(x, y);
            if (p.replicates < 2) continue;
            has[i] = 1;
            varY[i] = p.covariance[1];
            meanY[i] = p.mean.y;
            // Each contrast, added and subtracted: ΔE2000 is not symmetric about the mean.
            XYZ d[3];
            const int count = contrasts(p, d);
            const XYZ& m = p.mean;
            const Lab at = lab(m.x, m.y, m.z);
            double sum = 0;
            for (int c = 0; c < count; ++c)
                for (double sign : {1.0, -1.0})
                    sum += CieLab::deltaE2000(at, lab(m.x + sign * d[c].x, m.y + sign * d[c].y, m.z + sign * d[c].z));
            de[i] = sum / (2 * count);
        }
    });
    double deSum = 0, varSum = 0, ySum = 0;
    for (size_t i = 0; i < n; ++i) {
        if (!has[i]) {
            ++e.withoutEstimate;
            continue;
        }
        ++e.pixels;
        deSum += de[i];
        varSum += varY[i];
        ySum += meanY[i];
    }
    if (e.pixels > 0) {
        e.deltaE2000 = deSum / double(e.pixels);
        e.relativeRmsY = ySum > 0 ? std::sqrt(varSum / double(e.pixels)) / (ySum / double(e.pixels)) : 0.0;
    }
    return e;
}

void recordErrorEstimate(const ErrorEstimate& estimate, std::map<std::string, double>& doubles) {
    if (!estimate.valid()) return;
    doubles["terrell:estimatedDeltaE"] = estimate.deltaE2000;
    doubles["terrell:estimatedRelativeRmsY"] = estimate.relativeRmsY;
    // The share of the pixels the estimate covers: below 1 in a render cut in its first passes.
    doubles["terrell:estimatedPixelShare"] =
        double(estimate.pixels) / double(estimate.pixels + estimate.withoutEstimate);
}

}  // namespace terrell
