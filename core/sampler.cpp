// The sampler's keys, indexing and scrambling (core/sampler.h has the design).
#include "core/sampler.h"

#include "core/sobol02.h"

namespace terrell {
namespace {

constexpr int kTabulatedDimensions =
    Sampler::kFirstBounceDimension + Sampler::kBounceDimensions * 64;

// Bits of v spread to the even positions of a 32-bit word.
uint32_t spreadBits(uint32_t v) {
    v &= 0xFFFFu;
    v = (v | (v << 8)) & 0x00FF00FFu;
    v = (v | (v << 4)) & 0x0F0F0F0Fu;
    v = (v | (v << 2)) & 0x33333333u;
    v = (v | (v << 1)) & 0x55555555u;
    return v;
}

// Z-order: aligned 2^j × 2^j squares of pixels are aligned blocks of 4^j codes.
uint32_t morton(int x, int y) { return spreadBits(uint32_t(x)) | (spreadBits(uint32_t(y)) << 1); }

}  // namespace

SamplerKeys::SamplerKeys(uint64_t seed) : seedHash_(mixBits(seed ^ 0x6a09e667f3bcc909ULL)) {
    table_.reserve(kTabulatedDimensions);
    for (int d = 0; d < kTabulatedDimensions; ++d) table_.push_back(hashed(d));
}

SamplerKeys::Dimension SamplerKeys::hashed(int dimension) const {
    uint64_t a = mixBits(seedHash_ + uint64_t(dimension) * 0x9e3779b97f4a7c15ULL);
    uint64_t b = mixBits(a ^ 0xbb67ae8584caa73bULL);
    return {uint32_t(a), uint32_t(a >> 32), uint32_t(b), uint32_t(b >> 32)};
}

// The pixel and the sample index are kept bit-reversed, as their scrambles begin.
Sampler::Sampler(const SamplerKeys& keys, int x, int y, int sampleIndex)
    : keys_(&keys), reversedMorton_(reverseBits32(morton(x, y))),
      reversedSample_(reverseBits32(uint32_t(sampleIndex))) {}

namespace {

// Owen scrambling of an unscrambled binary fraction (bit 31 = 1/2): reversed into its digits,
// permuted (owenScrambledFraction), reversed back.
double scrambled(uint32_t fraction, uint32_t key) {
    return toUnit(owenScrambledFraction(reverseBits32(fraction), key));
}

// The same for two fractions, the four reversals two at a time in one 64-bit word.
Vec2 scrambled(uint32_t a, uint32_t keyA, uint32_t b, uint32_t keyB) {
    const uint64_t digits = reverseBits64((uint64_t(a) << 32) | b);  // b's digits : a's digits
    const uint64_t permuted = (uint64_t(laineKarras(uint32_t(digits >> 32), keyB)) << 32) |
                              laineKarras(uint32_t(digits), keyA);
    const uint64_t both = reverseBits64(permuted);
    return {toUnit(uint32_t(both >> 32)), toUnit(uint32_t(both))};
}

}  // namespace

// With W = S reversed and L = M reversed (each a Laine–Karras permutation of the reversed
// input), the first coordinate's digits M ⊕ Pᵀ S read as a fraction are L ⊕ supersetSums(W):
// reversing the 5-bit digit position complements it, which turns subsets into supersets. The
// second coordinate's, P S, are subsetSums(W).
uint32_t Sampler::firstFraction(const SamplerKeys::Dimension& k, uint32_t W) const {
    return laineKarras(reversedMorton_, k.pixel) ^ supersetSums(W);
}

double Sampler::sample1D(int dimension) const {
    const SamplerKeys::Dimension k = (*keys_)[dimension];
    return scrambled(firstFraction(k, laineKarras(reversedSample_, k.sample)), k.first);
}

Vec2 Sampler::sample2D(int dimension) const {
    const SamplerKeys::Dimension k = (*keys_)[dimension];
    const uint32_t W = laineKarras(reversedSample_, k.sample);
    // P S is the same in every pixel: its scramble is keyed by the pixel too, so that pixels do
    // not share their second coordinates (within a pixel a scramble keeps the net a net). The
    // key is a hash of both: one linear in the pixel would tie the dimensions together.
    const uint32_t pixelKey = uint32_t(mixBits((uint64_t(k.second) << 32) | reversedMorton_));
    return scrambled(firstFraction(k, W), k.first, subsetSums(W), pixelKey);
}

}  // namespace terrell
