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
// dimension 9 + 7k whatever happened before. Sampler::camera draws dimensions 0–2 together and
// Sampler::bounce a bounce's 7, the same numbers for a third to a half of the instructions.
#pragma once
#include <cstdint>
#include <vector>

#include "core/replicates.h"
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
    // The keys of the camera's dimensions (0–2) and of a bounce's (slots 0, 1, 3, 4, 6), laid
    // out for the lanes of Sampler::camera and Sampler::bounce (core/sobol02.h, lanes).
    // Four Laine–Karras keys, their multipliers (key >> 16) | 1, and both with lanes 1 and 3
    // moved to 0 and 2:
    struct alignas(16) LaneKeys {
        uint32_t key[4], keyOdds[4], mul[4], mulOdds[4];
    };
    struct alignas(16) CameraKeys {
        LaneKeys hashes;    // of S under dimensions 0's and 2's scrambles, then of M
        uint32_t first[4];  // the first coordinates' Owen scrambles: 0, 2, and two unused
        uint32_t second;    // dimension 0's second coordinate's
    };
    struct alignas(16) BounceKeys {
        LaneKeys sample, pixel;  // slots 0, 1, 3, 4: the scrambles of S, of M
        LaneKeys first;          // the same slots' first coordinates' Owen scrambles
        uint32_t rouletteKey[4], rouletteMul[4];  // slot 6's of S in lane 0, of M in lane 2
        uint32_t rouletteFirst;  // slot 6's first coordinate's
        uint32_t second[2];      // slots 1 and 4: the second coordinates'
    };
    static constexpr int kTabulatedBounces = 64;

    explicit SamplerKeys(uint64_t seed);
    Dimension operator[](int dimension) const {
        return size_t(dimension) < table_.size() ? table_[size_t(dimension)] : hashed(dimension);
    }
    const CameraKeys& camera() const { return camera_; }
    // Bounce `depth`'s keys: tabulated, or hashed into `scratch` for the deepest paths.
    const BounceKeys& bounce(int depth, BounceKeys& scratch) const {
        if (unsigned(depth) < unsigned(kTabulatedBounces)) return bounces_[size_t(depth)];
        scratch = bounceKeys(depth);
        return scratch;
    }

private:
    Dimension hashed(int dimension) const;
    BounceKeys bounceKeys(int depth) const;
    uint64_t seedHash_;
    std::vector<Dimension> table_;
    std::vector<BounceKeys> bounces_;
    CameraKeys camera_;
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

    // The same numbers drawn together, bit for bit those of the draws above: the camera's
    // (getPixel2D, then get1D for the wavelength) and all of bounce `depth`'s slots (after
    // startBounce(depth), get1D/get2D of each Bounce slot). Each dimension hashes the same
    // pixel and sample index under its own keys; drawn together, their hashes share the
    // key-independent steps and run four lanes at a time (core/sobol02.h, lanes). They leave
    // dimension() and the current bounce as they are.
    struct CameraSample {
        Vec2 pixel;         // dimensions 0, 1
        double wavelength;  // dimension 2
    };
    struct BounceSample {
        double lightChoice;  // slot 0
        Vec2 lightPosition;  // slots 1, 2
        double lobe;         // slot 3
        Vec2 direction;      // slots 4, 5
        double roulette;     // slot 6
    };
    CameraSample camera() const;
    BounceSample bounce(int depth) const;

private:
    // Inline below: a path draws some 30 of them, and as calls they were a tenth of its time.
    uint32_t firstFraction(const SamplerKeys::Dimension& k, uint32_t W) const;  // W: S hashed
    // The Owen scramble of a 2D dimension's second coordinate, keyed by the pixel too.
    uint32_t pixelKey(uint32_t second) const {
        return uint32_t(mixBits((uint64_t(second) << 32) | reversedMorton_));
    }
    double sample1D(int dimension) const;
    Vec2 sample2D(int dimension) const;

    const SamplerKeys* keys_;
    // M and S bit-reversed, as their scrambles begin, and through the first, key-independent
    // step of every dimension's Laine–Karras hash (laineKarrasPremix).
    uint32_t reversedMorton_, premixedMorton_, premixedSample_;
    int dimension_ = 0, bounce_ = kFirstBounceDimension;
};

// A render's samplers: kReplicates independent scrambles of the sequence above, interleaved
// (core/replicates.h, docs/physics.md 12). Sample s of a pixel is sample s div R of replicate
// s mod R. Replicate 0 has the keys of the render's seed, the others keys of hashes of (seed,
// replicate), so every replicate is a sequence with all the properties above (its prefixes,
// aligned blocks and pixel squares stratified) and the replicates are independent of each other.
// The price is stratification across replicates: a pixel's n samples are R nets of n / R points,
// not one net of n.
class ReplicatedSampler {
public:
    explicit ReplicatedSampler(uint64_t seed);
    Sampler at(int x, int y, int sampleIndex) const {
        return Sampler(keys_[size_t(replicateOf(sampleIndex))], x, y, indexInReplicate(sampleIndex));
    }

private:
    std::vector<SamplerKeys> keys_;
};

// With W = S reversed and L = M reversed (each a Laine–Karras permutation of the reversed
// input), the first coordinate's digits M ⊕ Pᵀ S read as a fraction are L ⊕ supersetSums(W):
// reversing the 5-bit digit position complements it, which turns subsets into supersets. The
// second coordinate's, P S, are subsetSums(W).
inline uint32_t Sampler::firstFraction(const SamplerKeys::Dimension& k, uint32_t W) const {
    return laineKarrasKeyed(premixedMorton_, k.pixel) ^ supersetSums(W);
}

inline double Sampler::sample1D(int dimension) const {
    const SamplerKeys::Dimension k = (*keys_)[dimension];
    return owenScrambledUnit(firstFraction(k, laineKarrasKeyed(premixedSample_, k.sample)), k.first);
}

inline Vec2 Sampler::sample2D(int dimension) const {
    const SamplerKeys::Dimension k = (*keys_)[dimension];
    const uint32_t W = laineKarrasKeyed(premixedSample_, k.sample);
    // P S is the same in every pixel: its scramble is keyed by the pixel too, so that pixels do
    // not share their second coordinates (within a pixel a scramble keeps the net a net). The
    // key is a hash of both: one linear in the pixel would tie the dimensions together.
    Vec2 u;
    owenScrambledUnits(firstFraction(k, W), k.first, subsetSums(W), pixelKey(k.second), &u.x, &u.y);
    return u;
}

}  // namespace terrell
