// Values of a spectrum at the wavelengths a path carries (physics.md 4.4: all hero
// wavelengths of a path scale by the same Doppler factor, so they travel together).
// Values are float, in 16-byte aligned blocks of four: a path's four wavelengths are one SSE
// register and every operator is one packed instruction per block (physics.md, "Precision:
// where float and where double").
#pragma once
#include <algorithm>
#include <cmath>

#include "spectral/float4.h"

namespace terrell {

inline constexpr int kMaxWavelengths = 16;

namespace detail {
// Storage of up to kMaxWavelengths values of which the first n are in use: a path carries 4 of
// 16, so copies, constructors and arithmetic touch only the blocks of 4 that hold them (a
// whole-capacity copy was a 264-byte rep movs per SampledWavelengths, several per bounce), a
// whole block at a time, as one Float4. Values past roundUp(n) are never read; those in
// [n, roundUp(n)) are initialised (to 0 by the constructors) and only ever take part in the
// element-wise arithmetic of their block, never in a result (the reductions stop at n).
inline constexpr int kValueBlock = 4;
static_assert(kMaxWavelengths % kValueBlock == 0);
inline int usedBlocks(int n) { return (n + kValueBlock - 1) / kValueBlock; }
inline int usedValues(int n) { return kValueBlock * usedBlocks(n); }
// The blocks in use. The first is outside the loop: the usual four wavelengths are one block
// and no loop, and a copy loop that GCC would turn into a call of memcpy (10 instructions and a
// call for 16 bytes, half a million times a render) only runs for more than four.
// Always inlined, as are copyValues and generateBlocks: with link-time optimisation GCC's
// whole-program limits otherwise leave them as calls (2.7 % of a render's instructions).
template <class F>
[[gnu::always_inline]] inline void forUsedBlocks(int n, F f) {
    if (n <= 0) return;
    f(0);
    for (int b = 1, e = usedBlocks(n); b < e; ++b) f(b);
}
[[gnu::always_inline]] inline void copyValues(float* dst, const float* src, int n) {
    forUsedBlocks(n,
                  [&](int b) { Float4::load(src + kValueBlock * b).store(dst + kValueBlock * b); });
}
// v in [0, n), 0 in the rest of the last block.
inline void fillValues(float* dst, int n, float v) {
    const Float4 x = Float4::broadcast(v);
    forUsedBlocks(n, [&](int b) { (x & simd::lanesBelow(n, b)).store(dst + kValueBlock * b); });
}
// f(i) for every i of the blocks in use, block by block.
template <class F>
inline void forUsedValues(int n, F f) {
    for (int b = 0, e = usedBlocks(n); b < e; ++b)
        for (int j = 0; j < kValueBlock; ++j) f(kValueBlock * b + j);
}
}  // namespace detail

class SampledSpectrum {
public:
    SampledSpectrum() = default;
    // The double is converted to float once.
    explicit SampledSpectrum(int n, double v = 0.0) : n_(n) { detail::fillValues(v_, n, float(v)); }
    SampledSpectrum(const SampledSpectrum& o) : n_(o.n_) { detail::copyValues(v_, o.v_, n_); }
    SampledSpectrum& operator=(const SampledSpectrum& o) {
        n_ = o.n_;
        detail::copyValues(v_, o.v_, n_);
        return *this;
    }

    // Values f(i), i < n (and f of the rest of the last block, see detail).
    template <class F>
    static SampledSpectrum generate(int n, F f) {
        SampledSpectrum r;
        r.n_ = n;
        detail::forUsedValues(n, [&](int i) { r.v_[i] = float(f(i)); });
        return r;
    }
    // Blocks f(b), b < usedBlocks(n) (a Float4 each: lanes 4b .. 4b + 3).
    template <class F>
    [[gnu::always_inline]] static SampledSpectrum generateBlocks(int n, F f) {
        SampledSpectrum r;
        r.n_ = n;
        detail::forUsedBlocks(n, [&](int b) { f(b).store(r.v_ + detail::kValueBlock * b); });
        return r;
    }

    int size() const { return n_; }
    float operator[](int i) const { return v_[i]; }
    float& operator[](int i) { return v_[i]; }
    Float4 block(int b) const { return Float4::load(v_ + detail::kValueBlock * b); }
    void setBlock(int b, Float4 x) { x.store(v_ + detail::kValueBlock * b); }

    SampledSpectrum& operator+=(const SampledSpectrum& o) {
        detail::forUsedBlocks(n_, [&](int b) { setBlock(b, block(b) + o.block(b)); });
        return *this;
    }
    SampledSpectrum& operator-=(const SampledSpectrum& o) {
        detail::forUsedBlocks(n_, [&](int b) { setBlock(b, block(b) - o.block(b)); });
        return *this;
    }
    SampledSpectrum& operator*=(const SampledSpectrum& o) {
        detail::forUsedBlocks(n_, [&](int b) { setBlock(b, block(b) * o.block(b)); });
        return *this;
    }
    SampledSpectrum& operator*=(double s) {
        const Float4 f = Float4::broadcast(float(s));
        detail::forUsedBlocks(n_, [&](int b) { setBlock(b, block(b) * f); });
        return *this;
    }
    // Division that treats 0/0 as 0: a zero pdf only ever pairs with a zero contribution.
    SampledSpectrum& safeDivide(const SampledSpectrum& o) {
        const Float4 zero = Float4::zero();
        detail::forUsedBlocks(n_, [&](int b) {
            const Float4 d = o.block(b);
            setBlock(b, (block(b) / d) & (d != zero));
        });
        return *this;
    }

    bool isBlack() const {
        for (int i = 0; i < n_; ++i)
            if (v_[i] != 0.0f) return false;
        return true;
    }
    bool isFinite() const {
        for (int i = 0; i < n_; ++i)
            if (!std::isfinite(v_[i])) return false;
        return true;
    }
    // The reductions are over the n values in use, returned as double (exactly the float).
    double maxValue() const {
        if (n_ == 0) return 0.0;
        float m = v_[0];
        for (int i = 1; i < n_; ++i) m = std::max(m, v_[i]);
        return m;
    }
    double average() const {
        double s = 0;
        for (int i = 0; i < n_; ++i) s += v_[i];
        return n_ ? s / n_ : 0.0;
    }

private:
    alignas(16) float v_[kMaxWavelengths];  // see detail: only the blocks in use are set
    int n_ = 0;
};

// Built in place, a block at a time: an operand taken by value was one more copy per operator.
inline SampledSpectrum operator+(const SampledSpectrum& a, const SampledSpectrum& b) {
    return SampledSpectrum::generateBlocks(a.size(),
                                           [&](int k) { return a.block(k) + b.block(k); });
}
inline SampledSpectrum operator-(const SampledSpectrum& a, const SampledSpectrum& b) {
    return SampledSpectrum::generateBlocks(a.size(),
                                           [&](int k) { return a.block(k) - b.block(k); });
}
inline SampledSpectrum operator*(const SampledSpectrum& a, const SampledSpectrum& b) {
    return SampledSpectrum::generateBlocks(a.size(),
                                           [&](int k) { return a.block(k) * b.block(k); });
}
// The scalar is converted to float once per operation.
inline SampledSpectrum operator*(const SampledSpectrum& a, double s) {
    const Float4 f = Float4::broadcast(float(s));
    return SampledSpectrum::generateBlocks(a.size(), [&](int k) { return a.block(k) * f; });
}
inline SampledSpectrum operator*(double s, const SampledSpectrum& a) {
    const Float4 f = Float4::broadcast(float(s));
    return SampledSpectrum::generateBlocks(a.size(), [&](int k) { return f * a.block(k); });
}

}  // namespace terrell
