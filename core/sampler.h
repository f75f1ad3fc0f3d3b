// Independent sampler whose stream depends only on (seed, pixel, sample index): the image is
// bit-identical whatever the thread count or tile order.
#pragma once
#include <cstdint>

namespace terrell {

inline uint64_t mixBits(uint64_t v) {  // splitmix64 finaliser
    v ^= v >> 31;
    v *= 0x7fb5d329728ea185ULL;
    v ^= v >> 27;
    v *= 0x81dadef4bc2dd44dULL;
    v ^= v >> 33;
    return v;
}

// PCG32 (O'Neill 2014).
class Sampler {
public:
    Sampler(uint64_t seed, uint64_t pixelIndex, uint64_t sampleIndex) {
        uint64_t s = mixBits(seed ^ mixBits(pixelIndex * 0x9e3779b97f4a7c15ULL + sampleIndex));
        state_ = 0;
        inc_ = (mixBits(pixelIndex ^ (seed << 17)) << 1u) | 1u;
        next();
        state_ += s;
        next();
    }
    // Uniform in [0, 1).
    double get1D() {
        uint32_t hi = next() >> 5, lo = next() >> 6;  // sequenced: 53 random bits
        return (hi * 67108864.0 + lo) * 0x1p-53;
    }

private:
    uint32_t next() {
        uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
        uint32_t rot = uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((-rot) & 31));
    }
    uint64_t state_ = 0, inc_ = 1;
};

}  // namespace terrell
