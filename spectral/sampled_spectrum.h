// Values of a spectrum at the wavelengths a path carries (physics.md 4.4: all hero
// wavelengths of a path scale by the same Doppler factor, so they travel together).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace terrell {

inline constexpr int kMaxWavelengths = 16;

namespace detail {
// Storage of up to kMaxWavelengths values of which the first n are in use: a path carries 4 of
// 16, so copies, constructors and arithmetic touch only the blocks of 4 that hold them (a
// whole-capacity copy was a 264-byte rep movs per SampledWavelengths, several per bounce), a
// whole block at a time: loops of a fixed width of 4 compile to packed instructions where one
// over n did not (element by element, with a run-time trip count). Values past roundUp(n) are
// never read; those in [n, roundUp(n)) are initialised and only ever take part in the
// element-wise arithmetic of their block, never in a result (the reductions stop at n).
inline constexpr int kValueBlock = 4;
static_assert(kMaxWavelengths % kValueBlock == 0);
inline int usedBlocks(int n) { return (n + kValueBlock - 1) / kValueBlock; }
inline int usedValues(int n) { return kValueBlock * usedBlocks(n); }
inline void copyValues(double* dst, const double* src, int n) {
    for (int b = 0, e = usedBlocks(n); b < e; ++b)
        std::memcpy(dst + kValueBlock * b, src + kValueBlock * b, kValueBlock * sizeof(double));
}
inline void fillValues(double* dst, int n, double v) {
    const int used = usedValues(n);
    for (int i = 0; i < used; ++i) dst[i] = i < n ? v : 0.0;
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
    explicit SampledSpectrum(int n, double v = 0.0) : n_(n) { detail::fillValues(v_.data(), n, v); }
    SampledSpectrum(const SampledSpectrum& o) : n_(o.n_) { detail::copyValues(v_.data(), o.v_.data(), n_); }
    SampledSpectrum& operator=(const SampledSpectrum& o) {
        n_ = o.n_;
        detail::copyValues(v_.data(), o.v_.data(), n_);
        return *this;
    }

    // Values f(i), i < n (and f of the rest of the last block, see detail).
    template <class F>
    static SampledSpectrum generate(int n, F f) {
        SampledSpectrum r;
        r.n_ = n;
        detail::forUsedValues(n, [&](int i) { r.v_[i] = f(i); });
        return r;
    }

    int size() const { return n_; }
    double operator[](int i) const { return v_[i]; }
    double& operator[](int i) { return v_[i]; }

    SampledSpectrum& operator+=(const SampledSpectrum& o) {
        detail::forUsedValues(n_, [&](int i) { v_[i] += o.v_[i]; });
        return *this;
    }
    SampledSpectrum& operator-=(const SampledSpectrum& o) {
        detail::forUsedValues(n_, [&](int i) { v_[i] -= o.v_[i]; });
        return *this;
    }
    SampledSpectrum& operator*=(const SampledSpectrum& o) {
        detail::forUsedValues(n_, [&](int i) { v_[i] *= o.v_[i]; });
        return *this;
    }
    SampledSpectrum& operator*=(double s) {
        detail::forUsedValues(n_, [&](int i) { v_[i] *= s; });
        return *this;
    }
    // Division that treats 0/0 as 0: a zero pdf only ever pairs with a zero contribution.
    SampledSpectrum& safeDivide(const SampledSpectrum& o) {
        detail::forUsedValues(n_, [&](int i) { v_[i] = o.v_[i] != 0.0 ? v_[i] / o.v_[i] : 0.0; });
        return *this;
    }

    bool isBlack() const {
        for (int i = 0; i < n_; ++i)
            if (v_[i] != 0.0) return false;
        return true;
    }
    bool isFinite() const {
        for (int i = 0; i < n_; ++i)
            if (!std::isfinite(v_[i])) return false;
        return true;
    }
    double maxValue() const {
        if (n_ == 0) return 0.0;
        double m = v_[0];
        for (int i = 1; i < n_; ++i) m = std::max(m, v_[i]);
        return m;
    }
    double average() const {
        double s = 0;
        for (int i = 0; i < n_; ++i) s += v_[i];
        return n_ ? s / n_ : 0.0;
    }

private:
    int n_ = 0;
    std::array<double, kMaxWavelengths> v_;  // see detail: only the blocks in use are set
};

// Built in place (generate): an operand taken by value was one more copy per operator.
inline SampledSpectrum operator+(const SampledSpectrum& a, const SampledSpectrum& b) {
    return SampledSpectrum::generate(a.size(), [&](int i) { return a[i] + b[i]; });
}
inline SampledSpectrum operator-(const SampledSpectrum& a, const SampledSpectrum& b) {
    return SampledSpectrum::generate(a.size(), [&](int i) { return a[i] - b[i]; });
}
inline SampledSpectrum operator*(const SampledSpectrum& a, const SampledSpectrum& b) {
    return SampledSpectrum::generate(a.size(), [&](int i) { return a[i] * b[i]; });
}
inline SampledSpectrum operator*(const SampledSpectrum& a, double s) {
    return SampledSpectrum::generate(a.size(), [&](int i) { return a[i] * s; });
}
inline SampledSpectrum operator*(double s, const SampledSpectrum& a) {
    return SampledSpectrum::generate(a.size(), [&](int i) { return s * a[i]; });
}

}  // namespace terrell
