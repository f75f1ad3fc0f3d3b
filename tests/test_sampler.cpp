// The sampler (core/sampler.h) and its (0,2)-sequence (core/sobol02.h): the generator matrices
// against Sobol's recurrence, the net property of every aligned block, the stratification of
// every power-of-two prefix of a pixel and across pixels, uniformity (chi-square), the absence
// of correlation between dimensions, and that a sample depends on (seed, pixel, index,
// dimension) alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "core/sampler.h"
#include "core/sobol02.h"

using namespace terrell;

namespace {

// Every number one sample draws, in the order of the dimension layout (core/sampler.h), for
// `bounces` bounces: the vector's index is the dimension.
std::vector<double> draw(const SamplerKeys& keys, int x, int y, int s, int bounces) {
    Sampler sampler(keys, x, y, s);
    Vec2 pixel = sampler.getPixel2D();
    std::vector<double> v = {pixel.x, pixel.y, sampler.get1D()};
    for (int k = 0; k < bounces; ++k) {
        sampler.startBounce(k);
        double light = sampler.get1D(Sampler::Bounce::LightChoice);
        Vec2 position = sampler.get2D(Sampler::Bounce::LightPosition);
        double lobe = sampler.get1D(Sampler::Bounce::Lobe);
        Vec2 direction = sampler.get2D(Sampler::Bounce::Direction);
        double roulette = sampler.get1D(Sampler::Bounce::Roulette);
        v.insert(v.end(),
                 {light, position.x, position.y, lobe, direction.x, direction.y, roulette});
    }
    return v;
}

constexpr int kLambda = Sampler::kWavelengthDimension;
int bounceDimension(int k, int slot) { return Sampler::kFirstBounceDimension + 7 * k + slot; }

// True when the values fall one per stratum of [0, 1) / n (n = values.size()).
bool onePerStratum(const std::vector<double>& values) {
    std::set<long> strata;
    for (double v : values) strata.insert(long(std::floor(v * double(values.size()))));
    return strata.size() == values.size() && *strata.begin() >= 0 &&
           *strata.rbegin() < long(values.size());
}

// True when the 2^m points are a (0,m,2)-net in base 2: one point in every elementary
// interval of area 2^-m, for each of the m + 1 shapes 2^-k × 2^-(m−k).
bool isNet(const std::vector<Vec2>& points, int m) {
    if (points.size() != (size_t(1) << m)) return false;
    for (int k = 0; k <= m; ++k) {
        std::set<long> cells;
        for (const Vec2& p : points)
            cells.insert((long(std::ldexp(p.x, k)) << (m - k)) | long(std::ldexp(p.y, m - k)));
        if (cells.size() != points.size()) return false;
    }
    return true;
}

// The sequence's point of `index`, Owen-scrambled with keys a and b.
Vec2 point(uint32_t index, uint32_t a, uint32_t b) {
    return {toUnit(owenScrambledFraction(subsetSums(index), a)),
            toUnit(owenScrambledFraction(supersetSums(index), b))};
}

// Upper quantile of χ² with `dof` degrees of freedom at normal deviate z (Wilson & Hilferty
// 1931): accurate to a few tenths of a percent for dof ≈ 60.
double chiSquareQuantile(int dof, double z) {
    double a = 2.0 / (9.0 * dof);
    return dof * std::pow(1 - a + z * std::sqrt(a), 3);
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
    double n = double(a.size()), ma = 0, mb = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        ma += a[i] / n;
        mb += b[i] / n;
    }
    double sab = 0, saa = 0, sbb = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / std::sqrt(saa * sbb);
}

}  // namespace

// The generator matrices, digit by digit, against binomial coefficients mod 2 from Pascal's
// rule C(n, k) = C(n − 1, k − 1) + C(n − 1, k): the first coordinate's digit i is
// Σ_c C(i, c) s_c, the second's Σ_c C(c, i) s_c.
TEST(Sobol02, DigitsArePascalsTriangleAndItsTranspose) {
    int C[32][32] = {};
    for (int n = 0; n < 32; ++n) {
        C[n][0] = 1;
        for (int k = 1; k <= n; ++k) C[n][k] = (C[n - 1][k - 1] + C[n - 1][k]) % 2;
    }
    uint32_t index = 1;
    for (int t = 0; t < 5000; ++t, index = index * 747796405u + 2891336453u) {
        uint32_t first = 0, second = 0;
        for (int i = 0; i < 32; ++i) {
            int a = 0, b = 0;
            for (int c = 0; c < 32; ++c) {
                if (!(index >> c & 1)) continue;
                a ^= C[i][c];
                b ^= C[c][i];
            }
            first |= uint32_t(a) << i;
            second |= uint32_t(b) << i;
        }
        ASSERT_EQ(subsetSums(index), first) << index;
        ASSERT_EQ(supersetSums(index), second) << index;
    }
}

// The second coordinate is Sobol's dimension 1, built from its direction numbers for the
// primitive polynomial x + 1 with m_1 = 1: v_1 = 1/2, v_k = v_(k−1) ⊕ v_(k−1)/2 (Bratley & Fox
// 1988, ACM TOMS 14), the point the ⊕ of v_(j+1) over the set bits j of the index.
TEST(Sobol02, SecondCoordinateIsSobolsDimensionOne) {
    uint32_t v[32];
    v[0] = 1u << 31;
    for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
    EXPECT_EQ(v[3] >> 28, 0xFu);  // the familiar 1/2, 3/4, 5/8, 15/16
    uint32_t i = 1;
    for (int n = 0; n < 20000; ++n, i = i * 747796405u + 2891336453u) {
        for (uint32_t index : {uint32_t(n), i}) {
            uint32_t expected = 0;
            for (int j = 0; j < 32; ++j)
                if (index >> j & 1) expected ^= v[j];
            ASSERT_EQ(reverseBits32(supersetSums(index)), expected) << index;
        }
    }
}

// The (0,2)-sequence property: every aligned block of 2^m indices is a (0,m,2)-net, and Owen
// scrambling keeps it one.
TEST(Sobol02, AlignedBlocksAreNetsScrambledOrNot) {
    for (int m = 0; m <= 12; ++m)
        for (uint32_t block : {0u, 1u, 7u, 0x12345u, 0xABCDEu}) {
            std::vector<Vec2> plain, scrambled;
            for (uint32_t i = block << m; i < (block + 1) << m; ++i) {
                plain.push_back({toUnit(reverseBits32(subsetSums(i))),
                                 toUnit(reverseBits32(supersetSums(i)))});
                scrambled.push_back(point(i, 0x9e3779b9u, 0x7f4a7c15u));
            }
            EXPECT_TRUE(isNet(plain, m)) << "m " << m << " block " << block;
            EXPECT_TRUE(isNet(scrambled, m)) << "m " << m << " block " << block;
        }
}

// A nested uniform scramble is a permutation that maps every aligned block of 2^k values onto
// an aligned block (bit b depends only on the bits above it), and changes with the key.
TEST(Sobol02, NestedUniformScrambleKeepsAlignedBlocks) {
    for (uint32_t key : {0u, 1u, 0xdeadbeefu, 0x80000000u}) {
        std::set<uint32_t> image;
        for (uint32_t v = 0; v < (1u << 16); ++v) image.insert(nestedUniformScramble(v, key));
        EXPECT_EQ(image.size(), size_t(1) << 16) << key;
        for (int k = 0; k <= 16; ++k)
            for (uint32_t block : {0u, 3u, 0x1234u}) {
                std::set<uint32_t> high;
                for (uint32_t v = block << k; v < (block + 1) << k; ++v)
                    high.insert(nestedUniformScramble(v, key) >> k);
                EXPECT_EQ(high.size(), 1u) << "key " << key << " k " << k;
            }
    }
    int moved = 0;
    for (uint32_t v = 0; v < 256; ++v)
        moved += nestedUniformScramble(v, 1) != nestedUniformScramble(v, 2);
    EXPECT_GT(moved, 200);
}

// Every power-of-two prefix of a pixel's samples is stratified: the first 2^k
// wavelengths (and lobe choices) one per 1/2^k stratum (k <= 10), the first 2^m pixel
// positions (and BSDF directions) a (0,m,2)-net, so the first 4^k one per cell of the
// 2^k × 2^k grid. Also an aligned block of samples that does not start at 0 (what one process
// of a split render draws).
TEST(Sampler, PowerOfTwoPrefixesOfAPixelAreStratified) {
    const SamplerKeys keys(17);
    for (int p : {0, 1, 37, 4095}) {
        const int x = p % 64, y = p / 64;
        std::vector<std::vector<double>> samples;
        for (int s = 0; s < 1024; ++s) samples.push_back(draw(keys, x, y, s, 2));
        for (int k = 0; k <= 10; ++k) {
            std::vector<double> lambda, lobe;
            std::vector<Vec2> pixel, direction;
            for (int s = 0; s < (1 << k); ++s) {
                lambda.push_back(samples[s][kLambda]);
                lobe.push_back(samples[s][bounceDimension(1, 3)]);
                pixel.push_back({samples[s][0], samples[s][1]});
                direction.push_back(
                    {samples[s][bounceDimension(1, 4)], samples[s][bounceDimension(1, 5)]});
            }
            EXPECT_TRUE(onePerStratum(lambda)) << "pixel " << p << ", 2^" << k << " samples";
            EXPECT_TRUE(onePerStratum(lobe)) << "pixel " << p << ", 2^" << k << " samples";
            EXPECT_TRUE(isNet(pixel, k)) << "pixel " << p << ", 2^" << k << " samples";
            EXPECT_TRUE(isNet(direction, k)) << "pixel " << p << ", 2^" << k << " samples";
        }
        std::vector<double> lambda;
        for (int s = 256; s < 512; ++s) lambda.push_back(samples[s][kLambda]);
        EXPECT_TRUE(onePerStratum(lambda)) << "samples [256, 512) of pixel " << p;
    }
}

// The render's samplers (docs/physics.md 12): sample s of a pixel is sample s / 4 of replicate
// s mod 4, replicate 0 under the seed's own keys; each replicate keeps the stratification of a
// sequence (its samples r, r + 4, r + 8, ... are a net at every power of two), and the four
// are different sequences.
TEST(ReplicatedSampler, EachReplicateIsASequenceOfItsOwn) {
    const uint64_t seed = 17;
    const ReplicatedSampler samplers(seed);
    const SamplerKeys own(seed);
    for (int s = 0; s < 64; s += kReplicates) {
        const Sampler::CameraSample a = samplers.at(5, 9, s).camera(), b = Sampler(own, 5, 9, s / 4).camera();
        EXPECT_EQ(a.pixel.x, b.pixel.x) << s;
        EXPECT_EQ(a.pixel.y, b.pixel.y) << s;
        EXPECT_EQ(a.wavelength, b.wavelength) << s;
    }
    for (int r = 0; r < kReplicates; ++r) {
        for (int k = 0; k <= 8; ++k) {
            std::vector<Vec2> pixel;
            std::vector<double> lambda;
            for (int j = 0; j < (1 << k); ++j) {
                const Sampler::CameraSample c = samplers.at(5, 9, r + kReplicates * j).camera();
                pixel.push_back(c.pixel);
                lambda.push_back(c.wavelength);
            }
            EXPECT_TRUE(isNet(pixel, k)) << "replicate " << r << ", 2^" << k << " samples";
            EXPECT_TRUE(onePerStratum(lambda)) << "replicate " << r << ", 2^" << k << " samples";
        }
        // Different sequences: no two replicates share their first samples.
        for (int q = 0; q < r; ++q)
            EXPECT_NE(samplers.at(5, 9, r).camera().wavelength, samplers.at(5, 9, q).camera().wavelength);
    }
    // Interleaved, the replicates are not one net: 16 samples of four replicates of 4 are
    // stratified within each replicate only (the price of docs/physics.md 12).
    int nets = 0;
    for (int p = 0; p < 32; ++p) {
        std::vector<Vec2> pixel;
        for (int s = 0; s < 16; ++s) pixel.push_back(samplers.at(p, 0, s).camera().pixel);
        nets += isNet(pixel, 4);
    }
    EXPECT_LT(nets, 32);
}

// Across pixels: the first 2^k samples of the pixels of an aligned 2^j × 2^j square fall
// jointly one per 1/(4^j 2^k) stratum of a 1D dimension (and of the first coordinate of a 2D
// one) — at k = 0 sample 0 of the square alone — so an image stopped after a few samples per
// pixel is stratified over the image, and neighbouring pixels do not repeat each other's
// values at any prefix.
TEST(Sampler, PixelSquaresAndPrefixesAreStratifiedJointly) {
    const SamplerKeys keys(3);
    for (int j : {0, 1, 2, 3})
        for (int k : {0, 1, 2, 4}) {
            const int n = 1 << j, x0 = 8, y0 = 16;
            std::vector<double> lambda, roulette, lightX;
            for (int y = y0; y < y0 + n; ++y)
                for (int x = x0; x < x0 + n; ++x)
                    for (int s = 0; s < (1 << k); ++s) {
                        std::vector<double> v = draw(keys, x, y, s, 3);
                        lambda.push_back(v[kLambda]);
                        roulette.push_back(v[bounceDimension(2, 6)]);
                        lightX.push_back(v[bounceDimension(1, 1)]);
                    }
            const std::string what = std::to_string(n) + " x " + std::to_string(n) +
                                     " pixels, 2^" + std::to_string(k) + " samples";
            EXPECT_TRUE(onePerStratum(lambda)) << what;
            EXPECT_TRUE(onePerStratum(roulette)) << what;
            EXPECT_TRUE(onePerStratum(lightX)) << what;
        }
    // Sample 5 alone, over a 16 × 16 square: 256 strata.
    std::vector<double> lambda;
    for (int y = 32; y < 48; ++y)
        for (int x = 16; x < 32; ++x) lambda.push_back(draw(keys, x, y, 5, 0)[kLambda]);
    EXPECT_TRUE(onePerStratum(lambda));
}

// Each dimension is uniform: chi-square of a 64-bin histogram at p = 1e-6, over
// 64 × 64 pixels × 16 samples, over 128 × 128 pixels × the one sample index 5, and over the
// 16 samples [1000, 1016) of 32 × 32 pixels at odd offsets (no aligned structure to hide in).
TEST(Sampler, EveryDimensionIsUniform) {
    const SamplerKeys keys(99);
    const int bins = 64;
    const double limit = chiSquareQuantile(bins - 1, 4.753);
    EXPECT_NEAR(limit, 131.6, 1.0);
    struct Case {
        int x0, size, first, count;
    };
    for (Case c : {Case{0, 64, 0, 16}, Case{0, 128, 5, 1}, Case{3, 32, 1000, 16}}) {
        const int dims = Sampler::kFirstBounceDimension + 7 * 4;
        std::vector<std::vector<int>> histogram(dims, std::vector<int>(bins, 0));
        int n = 0;
        for (int y = c.x0; y < c.x0 + c.size; ++y)
            for (int x = c.x0; x < c.x0 + c.size; ++x)
                for (int s = c.first; s < c.first + c.count; ++s, ++n) {
                    std::vector<double> v = draw(keys, x, y, s, 4);
                    for (int d = 0; d < dims; ++d) ++histogram[d][int(v[d] * bins)];
                }
        for (int d = 0; d < dims; ++d) {
            double expected = double(n) / bins, chi2 = 0;
            for (int b = 0; b < bins; ++b)
                chi2 += (histogram[d][b] - expected) * (histogram[d][b] - expected) / expected;
            EXPECT_LT(chi2, limit) << "dimension " << d << ", " << c.size << "² pixels from "
                                   << c.x0 << ", samples [" << c.first << ", "
                                   << c.first + c.count << ")";
        }
    }
}

// Different dimensions are uncorrelated: over the 4096 samples of one pixel, and over
// sample 0 of 64 × 64 pixels, |r| < 0.12 for every pair. For 4096 independent pairs r has
// σ = 1/64; nested permutations pair two dimensions a little less freely, σ ≈ 0.02 (measured
// over 276 pairs and 8 seeds, worst 0.089), so the bound is 6σ. The pairs include those a
// shared scramble would tie: two 1D dimensions (wavelength and light choice), the same slot in
// consecutive bounces (roulette at bounces 0 and 1), the first coordinates of two 2D
// dimensions (light position and direction); a sample or pixel scramble shared by all
// dimensions, or keyed by the slot instead of the dimension, gives |r| near 1.
TEST(Sampler, DimensionsAreUncorrelated) {
    const SamplerKeys keys(5);
    const int dims = Sampler::kFirstBounceDimension + 7 * 3;
    std::vector<std::vector<double>> inPixel(dims), acrossPixels(dims);
    for (int s = 0; s < 4096; ++s) {
        std::vector<double> v = draw(keys, 21, 7, s, 3);
        for (int d = 0; d < dims; ++d) inPixel[d].push_back(v[d]);
    }
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            std::vector<double> v = draw(keys, x, y, 0, 3);
            for (int d = 0; d < dims; ++d) acrossPixels[d].push_back(v[d]);
        }
    for (int a = 0; a < dims; ++a)
        for (int b = a + 1; b < dims; ++b) {
            EXPECT_LT(std::abs(correlation(inPixel[a], inPixel[b])), 0.12)
                << "dimensions " << a << ", " << b << " in one pixel";
            EXPECT_LT(std::abs(correlation(acrossPixels[a], acrossPixels[b])), 0.12)
                << "dimensions " << a << ", " << b << " across pixels";
        }
}

// A sample depends on (seed, pixel, sample index, dimension) only: drawn in another
// order, by another Sampler, after other samples or dimensions, it is the same number; another
// seed, pixel or index gives another.
TEST(Sampler, ASampleDependsOnlyOnSeedPixelIndexAndDimension) {
    const SamplerKeys keys(42);
    std::vector<std::vector<double>> forward;
    for (int s = 0; s < 256; ++s) forward.push_back(draw(keys, 5, 9, s, 4));
    for (int s = 255; s >= 0; --s) {
        // Bounces and slots in reverse order, with keys of their own.
        SamplerKeys again(42);
        Sampler sampler(again, 5, 9, s);
        for (int k = 3; k >= 0; --k) {
            sampler.startBounce(k);
            EXPECT_EQ(sampler.get1D(Sampler::Bounce::Roulette), forward[s][bounceDimension(k, 6)]);
            Vec2 d = sampler.get2D(Sampler::Bounce::Direction);
            EXPECT_EQ(d.y, forward[s][bounceDimension(k, 5)]);
            EXPECT_EQ(sampler.get1D(Sampler::Bounce::LightChoice),
                      forward[s][bounceDimension(k, 0)]);
        }
        EXPECT_EQ(sampler.get1D(), forward[s][bounceDimension(0, 1)]);  // the slot's next dimension
        EXPECT_EQ(sampler.getPixel2D().y, forward[s][1]);
        EXPECT_EQ(sampler.get1D(), forward[s][kLambda]);
        EXPECT_EQ(sampler.dimension(), kLambda + 1);
    }
    std::vector<double> other = draw(SamplerKeys(43), 5, 9, 3, 4), left = draw(keys, 4, 9, 3, 4),
                        next = draw(keys, 5, 9, 4, 4);
    for (size_t d = 0; d < other.size(); ++d) {
        EXPECT_NE(other[d], forward[3][d]) << "seed, dimension " << d;
        EXPECT_NE(left[d], forward[3][d]) << "pixel, dimension " << d;
        EXPECT_NE(next[d], forward[3][d]) << "index, dimension " << d;
    }
}

namespace {

uint64_t bitsOf(double v) {
    uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

// Seeds, pixels (corners of the 65536² range included), sample indices (0 to INT_MAX) and
// depths (within the table of SamplerKeys, at its end, and far beyond it).
const std::vector<uint64_t> kSeeds = {0, 1, 42, 0x123456789abcdefULL, ~0ULL};
const std::vector<int> kIndices = {0, 1, 2, 3, 7, 255, 256, 1000, 65535, 1 << 20, 2147483647};
const std::vector<int> kDepths = {0, 1, 2, 3, 8, 31, 62, 63, 64, 65, 100, 1000, 100000};
std::vector<std::pair<int, int>> pixels() {
    std::vector<std::pair<int, int>> p = {{0, 0}, {65535, 65535}, {65535, 0}, {0, 65535}, {1, 2}};
    for (int i = 0; i < 20; ++i) p.push_back({(i * 7919 + 13) % 65536, (i * 104729 + 5) % 65536});
    return p;
}

}  // namespace

// The draws together (Sampler::camera, Sampler::bounce) are the draws one by one, bit for bit,
// whatever the seed, pixel, index or depth, and leave the sampler's position alone.
TEST(Sampler, BundledDrawsAreTheSingleDrawsBitForBit) {
    for (uint64_t seed : kSeeds) {
        const SamplerKeys keys(seed);
        for (auto [x, y] : pixels())
            for (int s : kIndices) {
                Sampler single(keys, x, y, s), bundled(keys, x, y, s);
                const Vec2 pixel = single.getPixel2D();
                const double lambda = single.get1D();
                const Sampler::CameraSample c = bundled.camera();
                ASSERT_EQ(bitsOf(c.pixel.x), bitsOf(pixel.x)) << seed << " " << x << " " << y << " " << s;
                ASSERT_EQ(bitsOf(c.pixel.y), bitsOf(pixel.y)) << seed << " " << x << " " << y << " " << s;
                ASSERT_EQ(bitsOf(c.wavelength), bitsOf(lambda)) << seed << " " << x << " " << y << " " << s;
                for (int depth : kDepths) {
                    single.startBounce(depth);
                    const double light = single.get1D(Sampler::Bounce::LightChoice);
                    const Vec2 position = single.get2D(Sampler::Bounce::LightPosition);
                    const double lobe = single.get1D(Sampler::Bounce::Lobe);
                    const Vec2 direction = single.get2D(Sampler::Bounce::Direction);
                    const double roulette = single.get1D(Sampler::Bounce::Roulette);
                    const Sampler::BounceSample b = bundled.bounce(depth);
                    const std::string at = std::to_string(seed) + " (" + std::to_string(x) + ", " +
                                           std::to_string(y) + ") sample " + std::to_string(s) +
                                           " depth " + std::to_string(depth);
                    ASSERT_EQ(bitsOf(b.lightChoice), bitsOf(light)) << at;
                    ASSERT_EQ(bitsOf(b.lightPosition.x), bitsOf(position.x)) << at;
                    ASSERT_EQ(bitsOf(b.lightPosition.y), bitsOf(position.y)) << at;
                    ASSERT_EQ(bitsOf(b.lobe), bitsOf(lobe)) << at;
                    ASSERT_EQ(bitsOf(b.direction.x), bitsOf(direction.x)) << at;
                    ASSERT_EQ(bitsOf(b.direction.y), bitsOf(direction.y)) << at;
                    ASSERT_EQ(bitsOf(b.roulette), bitsOf(roulette)) << at;
                }
                EXPECT_EQ(bundled.dimension(), 0);
            }
    }
    // Every sample index of a few pixels at the first bounces (all the bits of small indices).
    const SamplerKeys keys(7);
    for (int s = 0; s < 4096; ++s)
        for (int depth = 0; depth < 3; ++depth) {
            Sampler single(keys, 3, 5, s), bundled(keys, 3, 5, s);
            single.startBounce(depth);
            const Sampler::BounceSample b = bundled.bounce(depth);
            ASSERT_EQ(bitsOf(b.lightChoice), bitsOf(single.get1D(Sampler::Bounce::LightChoice))) << s;
            ASSERT_EQ(bitsOf(b.roulette), bitsOf(single.get1D(Sampler::Bounce::Roulette))) << s;
            const Vec2 d = single.get2D(Sampler::Bounce::Direction);
            ASSERT_EQ(bitsOf(b.direction.x), bitsOf(d.x)) << s;
            ASSERT_EQ(bitsOf(b.direction.y), bitsOf(d.y)) << s;
        }
}

// The numbers themselves, as a hash of their bits: a change to how they are computed (the
// bundled draws, the hoisted first step of the hashes) must leave every image as it was.
// The hash is of the draws of the sampler as it was before either (git 61f1222).
TEST(Sampler, TheSequenceIsTheSameAsBefore) {
    uint64_t h = 1469598103934665603ULL;  // FNV-1a over the bytes of every value
    auto mix = [&](double v) {
        const uint64_t b = bitsOf(v);
        for (int i = 0; i < 8; ++i) {
            h ^= (b >> (8 * i)) & 0xFF;
            h *= 1099511628211ULL;
        }
    };
    for (uint64_t seed : {0ULL, 1ULL, 0x123456789abcdefULL}) {
        SamplerKeys keys(seed);
        for (int p = 0; p < 40; ++p) {
            const int x = (p * 7919) % 65536, y = (p * 104729) % 65536;
            for (int s : {0, 1, 2, 3, 255, 1000, 65535, 1 << 20, 2147483647}) {
                Sampler sampler(keys, x, y, s);
                const Vec2 px = sampler.getPixel2D();
                mix(px.x);
                mix(px.y);
                mix(sampler.get1D());
                for (int k : {0, 1, 2, 7, 63, 64, 65, 200}) {
                    sampler.startBounce(k);
                    mix(sampler.get1D(Sampler::Bounce::LightChoice));
                    const Vec2 a = sampler.get2D(Sampler::Bounce::LightPosition);
                    mix(a.x);
                    mix(a.y);
                    mix(sampler.get1D(Sampler::Bounce::Lobe));
                    const Vec2 b = sampler.get2D(Sampler::Bounce::Direction);
                    mix(b.x);
                    mix(b.y);
                    mix(sampler.get1D(Sampler::Bounce::Roulette));
                }
            }
        }
    }
    EXPECT_EQ(h, 0x746d069b360d6b7eULL);
}

#if defined(__SSE2__)
// The four-lane functions (core/sobol02.h, lanes) are the scalar ones lane by lane.
TEST(Sobol02, LanesAreTheScalarFunctions) {
    uint32_t r = 12345;
    auto next = [&] { return r = r * 747796405u + 2891336453u, r ^ (r >> 13); };
    auto get = [](lanes::U32x4 v, int i) {
        alignas(16) uint32_t a[4];
        _mm_store_si128(reinterpret_cast<lanes::U32x4*>(a), v);
        return a[i];
    };
    for (int t = 0; t < 20000; ++t) {
        alignas(16) uint32_t v[4], k[4];
        for (int i = 0; i < 4; ++i) {
            v[i] = t < 4 ? uint32_t(-t) : next();  // 0, ~0 and neighbours too
            k[i] = t < 8 ? uint32_t(t * 0x80000000u) : next();
        }
        const lanes::U32x4 V = _mm_load_si128(reinterpret_cast<const lanes::U32x4*>(v));
        const lanes::U32x4 K = _mm_load_si128(reinterpret_cast<const lanes::U32x4*>(k));
        const lanes::U32x4 mul = lanes::laineKarrasMultiplier(K);
        const lanes::U32x4 lk = lanes::laineKarras(V, K, mul), keyed = lanes::laineKarrasKeyed(V, K, mul);
        const lanes::U32x4 rev = lanes::reverseBits32(V), sub = lanes::subsetSums(V),
                           sup = lanes::supersetSums(V);
        alignas(16) double lo[2], hi[2];
        _mm_store_pd(lo, lanes::toUnitLow(V));
        _mm_store_pd(hi, lanes::toUnitHigh(V));
        for (int i = 0; i < 4; ++i) {
            ASSERT_EQ(get(mul, i), (k[i] >> 16) | 1u);
            ASSERT_EQ(get(lk, i), laineKarras(v[i], k[i])) << v[i] << " " << k[i];
            ASSERT_EQ(get(keyed, i), laineKarrasKeyed(v[i], k[i]));
            ASSERT_EQ(get(rev, i), reverseBits32(v[i]));
            ASSERT_EQ(get(sub, i), subsetSums(v[i]));
            ASSERT_EQ(get(sup, i), supersetSums(v[i]));
            ASSERT_EQ(bitsOf(i < 2 ? lo[i] : hi[i - 2]), bitsOf(toUnit(v[i])));
        }
    }
}
#endif
