// Error bars (docs/physics.md 12): the replicates, the film's covariance of a pixel's mean, its
// survival through split and merge, and the image's estimated error against a measured one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/film.h"
#include "core/replicates.h"
#include "io/cie_lab.h"
#include "io/error_estimate.h"

namespace terrell {
namespace {

TEST(Replicates, CountsOfARangeAreThoseOfItsIndices) {
    for (int first = 0; first < 13; ++first)
        for (int count = 0; count < 19; ++count)
            for (int r = 0; r < kReplicates; ++r) {
                unsigned expected = 0;
                for (int s = first; s < first + count; ++s) expected += replicateOf(s) == r;
                EXPECT_EQ(replicateCount(r, first, count), expected) << first << " " << count << " " << r;
            }
}

// A 1 × 1 film fed known values: its covariance is the sample covariance of the replicate
// means over R, computed here from the values by hand.
TEST(FilmError, CovarianceIsThatOfTheReplicateMeans) {
    Film film(1, 1, AovSet{});
    std::mt19937 rng(7);
    std::normal_distribution<double> g(0, 1);
    const int n = 12;  // three samples per replicate
    std::vector<XYZ> v;
    for (int s = 0; s < n; ++s) {
        XYZ x{1 + g(rng), 2 + 0.5 * g(rng), 3 + g(rng)};
        v.push_back(x);
        film.addSample(0, 0, s, x, FirstHit{});
    }
    double m[kReplicates][3] = {}, mean[3] = {};
    for (int s = 0; s < n; ++s) {
        const double c[3] = {v[s].x, v[s].y, v[s].z};
        for (int a = 0; a < 3; ++a) {
            m[s % kReplicates][a] += c[a] / (n / kReplicates);
            mean[a] += c[a] / n;
        }
    }
    auto cov = [&](int a, int b) {
        double sum = 0;
        for (int r = 0; r < kReplicates; ++r) sum += (m[r][a] - mean[a]) * (m[r][b] - mean[b]);
        return sum / (kReplicates - 1) / kReplicates;
    };
    const Film::PixelError e = film.error(0, 0);
    EXPECT_EQ(e.replicates, kReplicates);
    EXPECT_NEAR(e.mean.x, mean[0], 1e-12);
    EXPECT_NEAR(e.mean.z, mean[2], 1e-12);
    const int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(e.covariance[k], cov(pairs[k][0], pairs[k][1]), 1e-12) << k;
    EXPECT_NEAR(film.standardError(1)[0], std::sqrt(cov(1, 1)), 1e-6 * std::sqrt(cov(1, 1)));
}

// One sample: no estimate. Two: the difference of two single samples, (a − b)² / 4.
TEST(FilmError, OneSampleHasNoEstimateAndTwoHaveTheirDifference) {
    Film film(1, 1, AovSet{});
    film.addSample(0, 0, 0, XYZ{1, 1, 1}, FirstHit{});
    EXPECT_EQ(film.error(0, 0).replicates, 1);
    EXPECT_TRUE(std::isnan(film.standardError(0)[0]));
    EXPECT_FALSE(estimateError(film).valid());
    film.addSample(0, 0, 1, XYZ{3, 1, 1}, FirstHit{});
    EXPECT_EQ(film.error(0, 0).replicates, 2);
    EXPECT_NEAR(film.error(0, 0).covariance[0], 1.0, 1e-15);  // (3 − 1)² / 4
    EXPECT_EQ(film.error(0, 0).covariance[1], 0.0);
}

// Replicates of unequal counts (n = 5, 6, 7: counts differing by one): over many pixels of
// independent normal samples of variance 1 the estimated variance of the mean averages 1/n.
// (With the equal-count factor R'/(R' − 1) it would read 4 % low at n = 5, 3.7 % at 6.)
TEST(FilmError, UnequalReplicateCountsGiveAnUnbiasedVariance) {
    std::mt19937 rng(5);
    std::normal_distribution<double> g(0, 1);
    const int w = 200, h = 200;
    for (int n : {5, 6, 7, 9}) {
        Film film(w, h, AovSet{});
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int s = 0; s < n; ++s) film.addSample(x, y, s, XYZ{g(rng), g(rng), g(rng)}, FirstHit{});
        double sum = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) sum += film.error(x, y).covariance[1];
        EXPECT_NEAR(sum / (w * h) * n, 1.0, 0.015) << n << " samples";
    }
}

// The samples [0, 11) fed in one film, and as the parts [0, 3), [3, 7), [7, 11) accumulated:
// the same sums, so the same covariance (to the rounding of a different order of addition).
TEST(FilmError, PartsAccumulateToTheSingleFilmsError) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 2);
    std::vector<XYZ> v(11);
    for (XYZ& x : v) x = XYZ{u(rng), u(rng), u(rng)};
    const SpectralBins none{};
    Film one(2, 1, AovSet{}, none), merged(2, 1, AovSet{}, none);
    for (int s = 0; s < 11; ++s) one.addSample(1, 0, s, v[s], FirstHit{});
    const int cuts[4] = {0, 3, 7, 11};
    for (int p = 0; p < 3; ++p) {
        Film part(2, 1, AovSet{}, none);
        for (int s = cuts[p]; s < cuts[p + 1]; ++s) part.addSample(1, 0, s, v[s], FirstHit{});
        merged.accumulate(part);
    }
    const Film::PixelError a = one.error(1, 0), b = merged.error(1, 0);
    EXPECT_EQ(a.replicates, b.replicates);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(a.covariance[k], b.covariance[k], 1e-14) << k;
}

// The estimate against a measurement made another way: a film of 64 × 64 pixels, each fed
// samples N(μ, Σ) of a known colour μ; the mean CIEDE2000 of the film's means against μ
// (measured) agrees with the estimate from the film alone, at 4, 16 and 64 samples, within a
// few per cent (the mean over pixels of either is an average of 4,096 pixels' values).
TEST(ErrorEstimate, AgreesWithTheMeasuredErrorOfGaussianPixels) {
    const int w = 64, h = 64;
    std::mt19937 rng(11);
    std::normal_distribution<double> g(0, 1);
    std::uniform_real_distribution<double> u(0.05, 1);
    for (int n : {4, 5, 7, 16, 64}) {
        Film film(w, h, AovSet{});
        std::vector<XYZ> mu(size_t(w) * h);
        for (int i = 0; i < w * h; ++i) {
            const double y = u(rng);
            mu[size_t(i)] = XYZ{0.9 * y, y, 1.1 * y * u(rng)};
            for (int s = 0; s < n; ++s) {
                const double l = 0.2 * y * g(rng), c = 0.05 * g(rng);
                film.addSample(i % w, i / w, s,
                               XYZ{mu[size_t(i)].x + 0.9 * l + c, mu[size_t(i)].y + l, mu[size_t(i)].z + 0.5 * l - c},
                               FirstHit{});
            }
        }
        const ErrorEstimate est = estimateError(film);
        ASSERT_TRUE(est.valid());
        EXPECT_EQ(est.pixels, size_t(w) * h);
        const CieLab lab(est.whiteY);
        const std::vector<float> means = film.xyz();
        double measured = 0, sq = 0, ySum = 0;
        for (int i = 0; i < w * h; ++i) {
            const XYZ& m = mu[size_t(i)];
            measured += CieLab::deltaE2000(lab(means[3 * i], means[3 * i + 1], means[3 * i + 2]), lab(m.x, m.y, m.z));
            sq += (means[3 * i + 1] - m.y) * (means[3 * i + 1] - m.y);
            ySum += m.y;
        }
        measured /= w * h;
        const double rms = std::sqrt(sq / (w * h)) / (ySum / (w * h));
        EXPECT_NEAR(est.deltaE2000 / measured, 1.0, 0.06) << n << " spp: " << est.deltaE2000 << " vs " << measured;
        EXPECT_NEAR(est.relativeRmsY / rms, 1.0, 0.06) << n << " spp";
    }
}

}  // namespace
}  // namespace terrell
