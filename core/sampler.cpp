// The sampler's keys and pixel indexing (core/sampler.h has the design and the draws).
#include "core/sampler.h"

namespace terrell {
namespace {

constexpr int kTabulatedDimensions =
    Sampler::kFirstBounceDimension + Sampler::kBounceDimensions * SamplerKeys::kTabulatedBounces;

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

uint32_t laineKarrasMultiplier(uint32_t key) { return (key >> 16) | 1u; }

SamplerKeys::LaneKeys laneKeys(uint32_t k0, uint32_t k1, uint32_t k2, uint32_t k3) {
    const uint32_t m0 = laineKarrasMultiplier(k0), m1 = laineKarrasMultiplier(k1),
                   m2 = laineKarrasMultiplier(k2), m3 = laineKarrasMultiplier(k3);
    return {{k0, k1, k2, k3}, {k1, 0, k3, 0}, {m0, m1, m2, m3}, {m1, 0, m3, 0}};
}

SamplerKeys::SamplerKeys(uint64_t seed) : seedHash_(mixBits(seed ^ 0x6a09e667f3bcc909ULL)) {
    table_.reserve(kTabulatedDimensions);
    for (int d = 0; d < kTabulatedDimensions; ++d) table_.push_back(hashed(d));
    bounces_.reserve(kTabulatedBounces);
    for (int k = 0; k < kTabulatedBounces; ++k) bounces_.push_back(bounceKeys(k));
    const Dimension pixel = table_[Sampler::kPixelDimension];
    const Dimension lambda = table_[Sampler::kWavelengthDimension];
    camera_ = {laneKeys(pixel.sample, lambda.sample, pixel.pixel, lambda.pixel),
               {pixel.first, lambda.first, 0, 0},
               pixel.second};
}

SamplerKeys::Dimension SamplerKeys::hashed(int dimension) const {
    uint64_t a = mixBits(seedHash_ + uint64_t(dimension) * 0x9e3779b97f4a7c15ULL);
    uint64_t b = mixBits(a ^ 0xbb67ae8584caa73bULL);
    return {uint32_t(a), uint32_t(a >> 32), uint32_t(b), uint32_t(b >> 32)};
}

SamplerKeys::BounceKeys SamplerKeys::bounceKeys(int depth) const {
    const int first = Sampler::kFirstBounceDimension + Sampler::kBounceDimensions * depth;
    auto slot = [&](Sampler::Bounce s) { return (*this)[first + int(s)]; };
    using B = Sampler::Bounce;
    const Dimension d[4] = {slot(B::LightChoice), slot(B::LightPosition), slot(B::Lobe),
                            slot(B::Direction)};
    const Dimension roulette = slot(B::Roulette);
    BounceKeys k{};
    k.sample = laneKeys(d[0].sample, d[1].sample, d[2].sample, d[3].sample);
    k.pixel = laneKeys(d[0].pixel, d[1].pixel, d[2].pixel, d[3].pixel);
    k.first = laneKeys(d[0].first, d[1].first, d[2].first, d[3].first);
    k.rouletteKey[0] = roulette.sample;
    k.rouletteKey[2] = roulette.pixel;
    k.rouletteMul[0] = laineKarrasMultiplier(roulette.sample);
    k.rouletteMul[2] = laineKarrasMultiplier(roulette.pixel);
    k.rouletteFirst = roulette.first;
    k.second[0] = d[1].second;
    k.second[1] = d[3].second;
    return k;
}

ReplicatedSampler::ReplicatedSampler(uint64_t seed) {
    keys_.reserve(kReplicates);
    keys_.emplace_back(seed);
    for (int r = 1; r < kReplicates; ++r) keys_.emplace_back(mixBits(seed ^ (0x243f6a8885a308d3ULL * uint64_t(r))));
}

// The pixel and the sample index are kept bit-reversed, as their scrambles begin.
Sampler::Sampler(const SamplerKeys& keys, int x, int y, int sampleIndex)
    : keys_(&keys), reversedMorton_(reverseBits32(morton(x, y))),
      premixedMorton_(laineKarrasPremix(reversedMorton_)),
      premixedSample_(laineKarrasPremix(reverseBits32(uint32_t(sampleIndex)))) {}

#if defined(__SSE2__)
namespace {

lanes::U32x4 load(const uint32_t* p) { return _mm_load_si128(reinterpret_cast<const lanes::U32x4*>(p)); }
lanes::Split keys(const SamplerKeys::LaneKeys& k) { return {load(k.key), load(k.keyOdds)}; }
lanes::Split muls(const SamplerKeys::LaneKeys& k) { return {load(k.mul), load(k.mulOdds)}; }

}  // namespace

// Four lanes at a time (core/sobol02.h, lanes): the Laine–Karras hashes of S and M under
// their keys (W and L of firstFraction), the first coordinates' digits L ⊕ supersetSums(W) and
// the second's subsetSums(W), then their Owen scrambles, reversed in, hashed, reversed out.
Sampler::CameraSample Sampler::camera() const {
    using namespace lanes;
    const SamplerKeys::CameraKeys& k = keys_->camera();
    // (S, S, M, M) under dimension 0's and 2's keys: (W0, W2, L0, L2).
    const U32x4 in = _mm_unpacklo_epi64(splat(premixedSample_), splat(premixedMorton_));
    const U32x4 hashed = laineKarrasKeyed(split(in), keys(k.hashes), muls(k.hashes));
    const U32x4 first = _mm_xor_si128(supersetSums(hashed), _mm_srli_si128(hashed, 8));
    // (first 0, first 2, second 0, -)
    const U32x4 digits = _mm_unpacklo_epi64(first, subsetSums(hashed));
    const U32x4 key = _mm_unpacklo_epi64(load(k.first), _mm_cvtsi32_si128(int(pixelKey(k.second))));
    const U32x4 u = reverseBits32(laineKarras(reverseBits32(digits), key, laineKarrasMultiplier(key)));
    CameraSample out;
    alignas(16) double low[2], high[2];
    _mm_store_pd(low, toUnitLow(u));
    _mm_store_pd(high, toUnitHigh(u));
    out.pixel = {low[0], high[0]};
    out.wavelength = low[1];
    return out;
}

Sampler::BounceSample Sampler::bounce(int depth) const {
    using namespace lanes;
    SamplerKeys::BounceKeys scratch;
    const SamplerKeys::BounceKeys& k = keys_->bounce(depth, scratch);
    const U32x4 S = splat(premixedSample_), M = splat(premixedMorton_);
    // Slots 0, 1, 3, 4: W and L; slot 6's W and L in the even lanes of one more.
    const U32x4 W = laineKarrasKeyed(Split{S, S}, keys(k.sample), muls(k.sample));
    const U32x4 L = laineKarrasKeyed(Split{M, M}, keys(k.pixel), muls(k.pixel));
    const U32x4 R = laineKarrasKeyedEvens(_mm_unpacklo_epi64(S, M), load(k.rouletteKey),
                                          load(k.rouletteMul));
    // The first coordinates of slots 0, 1, 3, 4, and (slot 6's first, slot 1's second, slot 4's
    // second, -).
    const U32x4 firsts = _mm_xor_si128(L, supersetSums(W));
    const U32x4 roulette = _mm_xor_si128(supersetSums(R), _mm_srli_si128(R, 8));
    const U32x4 seconds = _mm_shuffle_epi32(subsetSums(W), _MM_SHUFFLE(3, 3, 1, 0));
    const U32x4 rest = _mm_castps_si128(
        _mm_move_ss(_mm_castsi128_ps(seconds), _mm_castsi128_ps(roulette)));
    const U32x4 restKeys = _mm_set_epi32(0, int(pixelKey(k.second[1])), int(pixelKey(k.second[0])),
                                         int(k.rouletteFirst));
    const U32x4 u = reverseBits32(laineKarras(reverseBits32(firsts), keys(k.first), muls(k.first)));
    const U32x4 v = reverseBits32(laineKarras(reverseBits32(rest), restKeys, laineKarrasMultiplier(restKeys)));
    BounceSample out;
    alignas(16) double a[2], b[2], c[2], d[2];
    _mm_store_pd(a, toUnitLow(u));
    _mm_store_pd(b, toUnitHigh(u));
    _mm_store_pd(c, toUnitLow(v));
    _mm_store_pd(d, toUnitHigh(v));
    out.lightChoice = a[0];
    out.lightPosition = {a[1], c[1]};
    out.lobe = b[0];
    out.direction = {b[1], d[0]};
    out.roulette = c[0];
    return out;
}

#else

Sampler::CameraSample Sampler::camera() const {
    const Vec2 pixel = sample2D(kPixelDimension);
    return {pixel, sample1D(kWavelengthDimension)};
}

Sampler::BounceSample Sampler::bounce(int depth) const {
    const int first = kFirstBounceDimension + kBounceDimensions * depth;
    return {sample1D(first + int(Bounce::LightChoice)), sample2D(first + int(Bounce::LightPosition)),
            sample1D(first + int(Bounce::Lobe)), sample2D(first + int(Bounce::Direction)),
            sample1D(first + int(Bounce::Roulette))};
}

#endif

}  // namespace terrell
