// Values of a spectrum at the wavelengths a path carries (physics.md 4.4: all hero
// wavelengths of a path scale by the same Doppler factor, so they travel together).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

namespace terrell {

inline constexpr int kMaxWavelengths = 16;

class SampledSpectrum {
public:
    SampledSpectrum() = default;
    explicit SampledSpectrum(int n, double v = 0.0) : n_(n) { v_.fill(v); }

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
    std::array<double, kMaxWavelengths> v_{};
};

inline SampledSpectrum operator+(SampledSpectrum a, const SampledSpectrum& b) { return a += b; }
inline SampledSpectrum operator-(SampledSpectrum a, const SampledSpectrum& b) { return a -= b; }
inline SampledSpectrum operator*(SampledSpectrum a, const SampledSpectrum& b) { return a *= b; }
inline SampledSpectrum operator*(SampledSpectrum a, double s) { return a *= s; }
inline SampledSpectrum operator*(double s, SampledSpectrum a) { return a *= s; }

}  // namespace terrell
