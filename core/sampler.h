// The sampler: every number a camera path uses (pixel position, wavelength, light choice and
// position, BSDF lobe and direction, Russian roulette) is one dimension of an Owen-scrambled
// (0,2)-sequence (core/sobol02.h), computed from (seed, pixel, sample index, dimension) alone.
// No state carries from one sample to the next and nothing depends on the spp or the image
// size, so sample i of a pixel is the same whatever the thread count, the tile order, the pass
// schedule, the process that draws it or the spp the render asked for.
//
// Indexing, after pbrt-v4's ZSobolSampler (Ahmed & Wonka 2020, "Screen-space blue-noise
// diffusion of Monte Carlo sampling error via hierarchical ordering of pixels") and Burley's
// (2020) shuffled, scrambled Sobol'. In dimension d, sample s of pixel (x, y) has the
// sequence index S = scramble(s) and the pixel has M = scramble(morton(x, y)), both nested
// uniform permutations keyed by (seed, d), so aligned blocks of samples and aligned squares
// of pixels stay aligned blocks. The point's digits are
//     first coordinate (and every 1D dimension)   M ⊕ Pᵀ S
//     second coordinate of a 2D dimension         P S, Owen-scrambled with a key of the pixel
// and both are Owen-scrambled with keys of (seed, d). Then:
//   - within a pixel, the samples [0, 2^k) — any aligned block of 2^k sample indices — are a
//     (0,k,2)-net in a 2D dimension (one point per cell of the 2^(k/2) × 2^(k/2) grid for
//     even k) and one value per 1/2^k stratum in a 1D one;
//   - every sample is uniform over the keys, so every prefix 1, 2, 3, ... is unbiased;
//   - in a 1D dimension (and the first coordinate of a 2D one) the first 2^k samples of the
//     pixels of an aligned 2^j × 2^j square are jointly one value per 1/(4^j 2^k) stratum:
//     Pᵀ puts a sample's bits into digits below the pixel's (the windows of Pᵀ are invertible),
//     so an image stopped after a few samples per pixel is stratified over the image, colour
//     included, and neighbouring pixels never repeat each other's values (the hierarchical
//     ordering of pixels behind ZSobol's blue noise, which it has at the full spp only);
//   - different dimensions use independent keys, so they are uncorrelated.
//
// Dimension layout, the same in every path so that a dimension is always the same decision:
//   0, 1            pixel position (getPixel2D)
//   2               hero wavelength
//   3 + 7k + slot   bounce k (k = 0 at the first surface): slot 0 light choice, 1–2 light
//                   position, 3 BSDF lobe, 4–5 BSDF direction, 6 Russian roulette
// A bounce always owns its 7 dimensions, whether or not it draws them (a delta BSDF skips
// next-event estimation, a point light needs no position), so roulette at bounce k is
// dimension 9 + 7k whatever happened before.
#pragma once
#include <cstdint>
#include <vector>

#include "core/sobol02.h"
#include "core/vecmath.h"

namespace terrell {

// The scrambling keys of a render's dimensions, a function of its seed alone. Hashed once per
// render for the first dimensions (a path of 64 bounces) rather than at every draw, where
// they were 15 % of a draw's cost; deeper dimensions are hashed when asked.
class SamplerKeys {
public:
    struct Dimension {
        uint32_t pixel, sample;  // the scrambles of M and S
        uint32_t first, second;  // the Owen scrambles of the two coordinates
    };
    explicit SamplerKeys(uint64_t seed);
    Dimension operator[](int dimension) const {
        return size_t(dimension) < table_.size() ? table_[size_t(dimension)] : hashed(dimension);
    }

private:
    Dimension hashed(int dimension) const;
    uint64_t seedHash_;
    std::vector<Dimension> table_;
};

class Sampler {
public:
    static constexpr int kPixelDimension = 0;
    static constexpr int kWavelengthDimension = 2;
    static constexpr int kFirstBounceDimension = 3;
    static constexpr int kBounceDimensions = 7;
    enum class Bounce : int {
        LightChoice = 0, LightPosition = 1, Lobe = 3, Direction = 4, Roulette = 6
    };

    // Sample `sampleIndex` (>= 0) of pixel (x, y), 0 <= x, y < 65536, of the render whose keys
    // are given (they must outlive the sampler), at dimension 0.
    Sampler(const SamplerKeys& keys, int x, int y, int sampleIndex);

    // The next one or two dimensions, in [0, 1).
    double get1D() { return sample1D(dimension_++); }
    Vec2 get2D() {
        Vec2 u = sample2D(dimension_);
        dimension_ += 2;
        return u;
    }
    // Dimensions 0 and 1, the position in the pixel.
    Vec2 getPixel2D() {
        dimension_ = kPixelDimension;
        return get2D();
    }
    // Bounce `depth`'s block of dimensions, and its slots.
    void startBounce(int depth) { bounce_ = kFirstBounceDimension + kBounceDimensions * depth; }
    double get1D(Bounce slot) {
        dimension_ = bounce_ + int(slot);
        return get1D();
    }
    Vec2 get2D(Bounce slot) {
        dimension_ = bounce_ + int(slot);
        return get2D();
    }
    int dimension() const { return dimension_; }

private:
    // Inline below: a path draws some 30 of them, and as calls they were a tenth of its time.
    uint32_t firstFraction(const SamplerKeys::Dimension& k, uint32_t W) const;  // W: S reversed
    double sample1D(int dimension) const;
    Vec2 sample2D(int dimension) const;

    const SamplerKeys* keys_;
    uint32_t reversedMorton_, reversedSample_;
    int dimension_ = 0, bounce_ = kFirstBounceDimension;
};

// With W = S reversed and L = M reversed (each a Laine–Karras permutation of the reversed
// input), the first coordinate's digits M ⊕ Pᵀ S read as a fraction are L ⊕ supersetSums(W):
// reversing the 5-bit digit position complements it, which turns subsets into supersets. The
// second coordinate's, P S, are subsetSums(W).
inline uint32_t Sampler::firstFraction(const SamplerKeys::Dimension& k, uint32_t W) const {
    return laineKarras(reversedMorton_, k.pixel) ^ supersetSums(W);
}

inline double Sampler::sample1D(int dimension) const {
    const SamplerKeys::Dimension k = (*keys_)[dimension];
    return owenScrambledUnit(firstFraction(k, laineKarras(reversedSample_, k.sample)), k.first);
}

inline Vec2 Sampler::sample2D(int dimension) const {
    const SamplerKeys::Dimension k = (*keys_)[dimension];
    const uint32_t W = laineKarras(reversedSample_, k.sample);
    // P S is the same in every pixel: its scramble is keyed by the pixel too, so that pixels do
    // not share their second coordinates (within a pixel a scramble keeps the net a net). The
    // key is a hash of both: one linear in the pixel would tie the dimensions together.
    const uint32_t pixelKey = uint32_t(mixBits((uint64_t(k.second) << 32) | reversedMorton_));
    Vec2 u;
    owenScrambledUnits(firstFraction(k, W), k.first, subsetSums(W), pixelKey, &u.x, &u.y);
    return u;
}

}  // namespace terrell
