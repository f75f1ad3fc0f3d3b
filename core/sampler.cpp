// The sampler's keys and pixel indexing (core/sampler.h has the design and the draws).
#include "core/sampler.h"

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

}  // namespace terrell
