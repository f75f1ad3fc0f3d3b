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
// 16, so copies and constructors touch only the blocks of 4 that hold them (a whole-capacity
// copy was a 264-byte rep movs per SampledWavelengths, several per bounce). Values past
// roundUp(n) are never read; those in [n, roundUp(n)) are initialised.
inline constexpr int kValueBlock = 4;
static_assert(kMaxWavelengths % kValueBlock == 0);
inline int usedBlocks(int n) { return (n + kValueBlock - 1) / kValueBlock; }
inline void copyValues(double* dst, const double* src, int n) {
    for (int b = 0, e = usedBlocks(n); b < e; ++b)
        std::memcpy(dst + kValueBlock * b, src + kValueBlock * b, kValueBlock * sizeof(double));
}
inline void fillValues(double* dst, int n, double v) {
    const int used = kValueBlock * usedBlocks(n);
    for (int i = 0; i < used; ++i) dst[i] = i < n ? v : 0.0;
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

    int size() const { return n_; }
    double operator[](int i) const { return v_[i]; }
    double& operator[](int i) { return v_[i]; }

    SampledSpectrum& operator+=(const SampledSpectrum& o) {
        for (int i = 0; i < n_; ++i) v_[i] += o.v_[i];
        return *this;
    }
    SampledSpectrum& operator-=(const SampledSpectrum& o) {
        for (int i = 0; i < n_; ++i) v_[i] -= o.v_[i];
        return *this;
    }
    SampledSpectrum& operator*=(const SampledSpectrum& o) {
        for (int i = 0; i < n_; ++i) v_[i] *= o.v_[i];
        return *this;
    }
    SampledSpectrum& operator*=(double s) {
        for (int i = 0; i < n_; ++i) v_[i] *= s;
        return *this;
    }
    // Division that treats 0/0 as 0: a zero pdf only ever pairs with a zero contribution.
    SampledSpectrum& safeDivide(const SampledSpectrum& o) {
        for (int i = 0; i < n_; ++i) v_[i] = o.v_[i] != 0.0 ? v_[i] / o.v_[i] : 0.0;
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

inline SampledSpectrum operator+(SampledSpectrum a, const SampledSpectrum& b) { return a += b; }
inline SampledSpectrum operator-(SampledSpectrum a, const SampledSpectrum& b) { return a -= b; }
inline SampledSpectrum operator*(SampledSpectrum a, const SampledSpectrum& b) { return a *= b; }
inline SampledSpectrum operator*(SampledSpectrum a, double s) { return a *= s; }
inline SampledSpectrum operator*(double s, SampledSpectrum a) { return a *= s; }

}  // namespace terrell
