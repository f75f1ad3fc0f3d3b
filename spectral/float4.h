// Float4: four floats in one SSE register, the block in which a path's spectral values,
// wavelengths and pdfs are stored and computed (sampled_spectrum.h; docs/physics.md,
// "Precision: where float and where double"). Every operation is one packed instruction
// (mulps, addps, ...) under SSE2, which every x86-64 target has; elsewhere a loop of four.
// The transcendental functions below (exp, expm1, log) are Cephes' single-precision
// polynomials, vectorised: within 2 ulps of the correctly rounded result over the ranges
// their callers use (tests/test_spectral.cpp, FloatMath.*).
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace terrell {

struct Float4 {
#if defined(__SSE2__)
    __m128 v;
    Float4() = default;
    explicit Float4(__m128 x) : v(x) {}
    static Float4 broadcast(float x) { return Float4(_mm_set1_ps(x)); }
    static Float4 zero() { return Float4(_mm_setzero_ps()); }
    static Float4 set(float a, float b, float c, float d) {
        return Float4(_mm_setr_ps(a, b, c, d));
    }
    static Float4 load(const float* p) { return Float4(_mm_load_ps(p)); }  // 16-byte aligned
    void store(float* p) const { _mm_store_ps(p, v); }
    float lane(int i) const {
        alignas(16) float a[4];
        store(a);
        return a[i];
    }
    float first() const { return _mm_cvtss_f32(v); }

    friend Float4 operator+(Float4 a, Float4 b) { return Float4(_mm_add_ps(a.v, b.v)); }
    friend Float4 operator-(Float4 a, Float4 b) { return Float4(_mm_sub_ps(a.v, b.v)); }
    friend Float4 operator*(Float4 a, Float4 b) { return Float4(_mm_mul_ps(a.v, b.v)); }
    friend Float4 operator/(Float4 a, Float4 b) { return Float4(_mm_div_ps(a.v, b.v)); }
    friend Float4 min(Float4 a, Float4 b) { return Float4(_mm_min_ps(a.v, b.v)); }  // b if NaN
    friend Float4 max(Float4 a, Float4 b) { return Float4(_mm_max_ps(a.v, b.v)); }  // b if NaN
    friend Float4 sqrt(Float4 a) { return Float4(_mm_sqrt_ps(a.v)); }
    friend Float4 abs(Float4 a) { return Float4(_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)); }

    // Masks: all ones where true. NaN compares false, except with !=.
    friend Float4 operator<(Float4 a, Float4 b) { return Float4(_mm_cmplt_ps(a.v, b.v)); }
    friend Float4 operator<=(Float4 a, Float4 b) { return Float4(_mm_cmple_ps(a.v, b.v)); }
    friend Float4 operator>(Float4 a, Float4 b) { return Float4(_mm_cmpgt_ps(a.v, b.v)); }
    friend Float4 operator>=(Float4 a, Float4 b) { return Float4(_mm_cmpge_ps(a.v, b.v)); }
    friend Float4 operator==(Float4 a, Float4 b) { return Float4(_mm_cmpeq_ps(a.v, b.v)); }
    friend Float4 operator!=(Float4 a, Float4 b) { return Float4(_mm_cmpneq_ps(a.v, b.v)); }
    friend Float4 operator&(Float4 a, Float4 b) { return Float4(_mm_and_ps(a.v, b.v)); }
    friend Float4 operator|(Float4 a, Float4 b) { return Float4(_mm_or_ps(a.v, b.v)); }
    friend Float4 andNot(Float4 mask, Float4 a) { return Float4(_mm_andnot_ps(mask.v, a.v)); }
    friend Float4 operator~(Float4 mask) {
        return Float4(_mm_xor_ps(mask.v, _mm_castsi128_ps(_mm_set1_epi32(-1))));
    }
    // mask ? a : b, lane by lane (mask from a comparison).
    friend Float4 select(Float4 mask, Float4 a, Float4 b) {
        return Float4(_mm_or_ps(_mm_and_ps(mask.v, a.v), _mm_andnot_ps(mask.v, b.v)));
    }
    friend int signMask(Float4 mask) { return _mm_movemask_ps(mask.v); }  // bit i: lane i
#else
    float v[4];
    Float4() = default;
    static Float4 broadcast(float x) { return set(x, x, x, x); }
    static Float4 zero() { return broadcast(0.0f); }
    static Float4 set(float a, float b, float c, float d) {
        Float4 r;
        r.v[0] = a, r.v[1] = b, r.v[2] = c, r.v[3] = d;
        return r;
    }
    static Float4 load(const float* p) {
        Float4 r;
        std::memcpy(r.v, p, sizeof r.v);
        return r;
    }
    void store(float* p) const { std::memcpy(p, v, sizeof v); }
    float lane(int i) const { return v[i]; }
    float first() const { return v[0]; }

    template <class F>
    static Float4 map(F f) {
        Float4 r;
        for (int i = 0; i < 4; ++i) r.v[i] = f(i);
        return r;
    }
    static float fromBits(std::uint32_t b) {
        float f;
        std::memcpy(&f, &b, 4);
        return f;
    }
    static std::uint32_t bits(float f) {
        std::uint32_t b;
        std::memcpy(&b, &f, 4);
        return b;
    }
    static float truth(bool t) { return fromBits(t ? ~0u : 0u); }
    friend Float4 operator+(Float4 a, Float4 b) {
        return map([&](int i) { return a.v[i] + b.v[i]; });
    }
    friend Float4 operator-(Float4 a, Float4 b) {
        return map([&](int i) { return a.v[i] - b.v[i]; });
    }
    friend Float4 operator*(Float4 a, Float4 b) {
        return map([&](int i) { return a.v[i] * b.v[i]; });
    }
    friend Float4 operator/(Float4 a, Float4 b) {
        return map([&](int i) { return a.v[i] / b.v[i]; });
    }
    friend Float4 min(Float4 a, Float4 b) {
        return map([&](int i) { return a.v[i] < b.v[i] ? a.v[i] : b.v[i]; });
    }
    friend Float4 max(Float4 a, Float4 b) {
        return map([&](int i) { return a.v[i] > b.v[i] ? a.v[i] : b.v[i]; });
    }
    friend Float4 sqrt(Float4 a) {
        return map([&](int i) { return std::sqrt(a.v[i]); });
    }
    friend Float4 abs(Float4 a) {
        return map([&](int i) { return std::fabs(a.v[i]); });
    }
    friend Float4 operator<(Float4 a, Float4 b) {
        return map([&](int i) { return truth(a.v[i] < b.v[i]); });
    }
    friend Float4 operator<=(Float4 a, Float4 b) {
        return map([&](int i) { return truth(a.v[i] <= b.v[i]); });
    }
    friend Float4 operator>(Float4 a, Float4 b) {
        return map([&](int i) { return truth(a.v[i] > b.v[i]); });
    }
    friend Float4 operator>=(Float4 a, Float4 b) {
        return map([&](int i) { return truth(a.v[i] >= b.v[i]); });
    }
    friend Float4 operator==(Float4 a, Float4 b) {
        return map([&](int i) { return truth(a.v[i] == b.v[i]); });
    }
    friend Float4 operator!=(Float4 a, Float4 b) {
        return map([&](int i) { return truth(a.v[i] != b.v[i]); });
    }
    friend Float4 operator&(Float4 a, Float4 b) {
        return map([&](int i) { return fromBits(bits(a.v[i]) & bits(b.v[i])); });
    }
    friend Float4 operator|(Float4 a, Float4 b) {
        return map([&](int i) { return fromBits(bits(a.v[i]) | bits(b.v[i])); });
    }
    friend Float4 andNot(Float4 m, Float4 a) {
        return map([&](int i) { return fromBits(~bits(m.v[i]) & bits(a.v[i])); });
    }
    friend Float4 operator~(Float4 m) {
        return map([&](int i) { return fromBits(~bits(m.v[i])); });
    }
    friend Float4 select(Float4 m, Float4 a, Float4 b) { return (m & a) | andNot(m, b); }
    friend int signMask(Float4 m) {
        int r = 0;
        for (int i = 0; i < 4; ++i) r |= int(bits(m.v[i]) >> 31) << i;
        return r;
    }
#endif
    Float4& operator+=(Float4 o) { return *this = *this + o; }
    Float4& operator-=(Float4 o) { return *this = *this - o; }
    Float4& operator*=(Float4 o) { return *this = *this * o; }
};

// Helpers in a namespace of their own, so that no name here hides a <cmath> function from an
// unqualified call elsewhere in terrell.
namespace simd {

// The lanes' indices 0, 1, 2, 3.
inline Float4 laneIndices() { return Float4::set(0.0f, 1.0f, 2.0f, 3.0f); }
// Mask of the lanes 4 b + j < n of block b.
inline Float4 lanesBelow(int n, int block) {
    return laneIndices() < Float4::broadcast(float(n - 4 * block));
}

// Integer lanes: truncation of x towards zero (x within the int range) and 2^k for integer k
// in [−126, 127] (as floats, k exact).
#if defined(__SSE2__)
struct Int4 {
    __m128i v;
};
inline Int4 truncateToInt(Float4 x) { return {_mm_cvttps_epi32(x.v)}; }
inline Int4 roundToInt(Float4 x) { return {_mm_cvtps_epi32(x.v)}; }  // to nearest, ties to even
inline Float4 toFloat(Int4 i) { return Float4(_mm_cvtepi32_ps(i.v)); }
inline Float4 pow2(Int4 k) {
    return Float4(_mm_castsi128_ps(_mm_slli_epi32(_mm_add_epi32(k.v, _mm_set1_epi32(127)), 23)));
}
inline void store(Int4 i, std::int32_t* p) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), i.v); }
#else
struct Int4 {
    std::int32_t v[4];
};
inline Int4 truncateToInt(Float4 x) {
    Int4 r;
    for (int i = 0; i < 4; ++i) r.v[i] = std::int32_t(x.v[i]);
    return r;
}
inline Int4 roundToInt(Float4 x) {
    Int4 r;
    for (int i = 0; i < 4; ++i) r.v[i] = std::int32_t(std::nearbyint(x.v[i]));
    return r;
}
inline Float4 toFloat(Int4 k) {
    return Float4::map([&](int i) { return float(k.v[i]); });
}
inline Float4 pow2(Int4 k) {
    return Float4::map([&](int i) { return Float4::fromBits(std::uint32_t(k.v[i] + 127) << 23); });
}
inline void store(Int4 i, std::int32_t* p) { std::memcpy(p, i.v, sizeof i.v); }
#endif

// num / den for each lane, computed in double and returned as hi + lo, hi = float(q) and lo =
// float(q − hi): q to about 2^-48 where one float division would give 2^-24 (the blackbody's
// e^{−x} turns x's rounding into x times as large a relative error, spectrum.cpp).
#if defined(__SSE2__)
inline void divideInDouble(double num, Float4 den, Float4* hi, Float4* lo) {
    const __m128d n = _mm_set1_pd(num);
    const __m128d q01 = _mm_div_pd(n, _mm_cvtps_pd(den.v));
    const __m128d q23 = _mm_div_pd(n, _mm_cvtps_pd(_mm_movehl_ps(den.v, den.v)));
    const __m128 h = _mm_movelh_ps(_mm_cvtpd_ps(q01), _mm_cvtpd_ps(q23));
    const __m128d r01 = _mm_sub_pd(q01, _mm_cvtps_pd(h));
    const __m128d r23 = _mm_sub_pd(q23, _mm_cvtps_pd(_mm_movehl_ps(h, h)));
    *hi = Float4(h);
    *lo = Float4(_mm_movelh_ps(_mm_cvtpd_ps(r01), _mm_cvtpd_ps(r23)));
}
#else
inline void divideInDouble(double num, Float4 den, Float4* hi, Float4* lo) {
    for (int i = 0; i < 4; ++i) {
        const double q = num / double(den.v[i]);
        hi->v[i] = float(q);
        lo->v[i] = float(q - double(hi->v[i]));
    }
}
#endif

namespace float4_detail {
// ln 2 split so that k · kLn2Hi is exact for |k| < 2^15 (Cephes).
inline constexpr float kLn2Hi = 0.693359375f, kLn2Lo = -2.12194440e-4f;
inline constexpr float kLog2e = 1.44269504088896341f;

// x = k ln 2 + r, |r| <= ln 2 / 2 (k as a float and as an integer).
inline Float4 reduce(Float4 x, Int4* k) {
    *k = roundToInt(x * Float4::broadcast(kLog2e));
    const Float4 fk = toFloat(*k);
    return x - fk * Float4::broadcast(kLn2Hi) - fk * Float4::broadcast(kLn2Lo);
}
// e^r − 1 for |r| <= ln 2 / 2: Taylor to r⁷ (the next term is below 1.3e-8 relative).
inline Float4 expm1Reduced(Float4 r) {
    Float4 p = Float4::broadcast(1.0f / 5040.0f);
    p = p * r + Float4::broadcast(1.0f / 720.0f);
    p = p * r + Float4::broadcast(1.0f / 120.0f);
    p = p * r + Float4::broadcast(1.0f / 24.0f);
    p = p * r + Float4::broadcast(1.0f / 6.0f);
    p = p * r + Float4::broadcast(0.5f);
    return r + p * r * r;
}
}  // namespace float4_detail

// e^x (Cephes expf: e^r = 1 + r + r² P(r)), x held to [−87.3, 88] (the results there are
// float's smallest normal and 1.65e38), NaN to −87.3.
inline Float4 exp(Float4 x) {
    using namespace float4_detail;
    x = min(max(x, Float4::broadcast(-87.3f)), Float4::broadcast(88.0f));
    Int4 k;
    const Float4 r = reduce(x, &k);
    Float4 p = Float4::broadcast(1.9875691500e-4f);
    p = p * r + Float4::broadcast(1.3981999507e-3f);
    p = p * r + Float4::broadcast(8.3334519073e-3f);
    p = p * r + Float4::broadcast(4.1665795894e-2f);
    p = p * r + Float4::broadcast(1.6666665459e-1f);
    p = p * r + Float4::broadcast(5.0000001201e-1f);
    const Float4 er = p * r * r + r + Float4::broadcast(1.0f);
    return er * pow2(k);
}

// e^x − 1 for x in [−87, 88], accurate relative to the result also for x near 0:
// 2^k (e^r − 1) + (2^k − 1), both terms of one sign wherever the result is not within a factor
// 2 of them.
inline Float4 expm1(Float4 x) {
    using namespace float4_detail;
    Int4 k;
    const Float4 r = reduce(x, &k);
    const Float4 s = pow2(k);
    return s * expm1Reduced(r) + (s - Float4::broadcast(1.0f));
}

// ln x for finite x > 0 of normal size (Cephes logf: x = m 2^e, m in [√½, √2)).
inline Float4 log(Float4 x) {
#if defined(__SSE2__)
    const __m128i bits = _mm_castps_si128(x.v);
    Float4 e(_mm_cvtepi32_ps(_mm_sub_epi32(_mm_srli_epi32(bits, 23), _mm_set1_epi32(126))));
    // m in [0.5, 1): the mantissa with the exponent of 0.5.
    Float4 m(_mm_castsi128_ps(
        _mm_or_si128(_mm_and_si128(bits, _mm_set1_epi32(0x807fffff)), _mm_set1_epi32(0x3f000000))));
#else
    Float4 e = Float4::map([&](int i) { return float(int(Float4::bits(x.v[i]) >> 23) - 126); });
    Float4 m = Float4::map([&](int i) {
        return Float4::fromBits((Float4::bits(x.v[i]) & 0x807fffffu) | 0x3f000000u);
    });
#endif
    const Float4 one = Float4::broadcast(1.0f);
    const Float4 small = m < Float4::broadcast(0.707106781186547524f);
    // m < √½: use 2m − 1 and e − 1, else m − 1.
    e = e - (one & small);
    m = m - one + (m & small);
    const Float4 z = m * m;
    Float4 y = Float4::broadcast(7.0376836292e-2f);
    y = y * m + Float4::broadcast(-1.1514610310e-1f);
    y = y * m + Float4::broadcast(1.1676998740e-1f);
    y = y * m + Float4::broadcast(-1.2420140846e-1f);
    y = y * m + Float4::broadcast(1.4249322787e-1f);
    y = y * m + Float4::broadcast(-1.6668057665e-1f);
    y = y * m + Float4::broadcast(2.0000714765e-1f);
    y = y * m + Float4::broadcast(-2.4999993993e-1f);
    y = y * m + Float4::broadcast(3.3333331174e-1f);
    y = y * m * z;
    y = y + e * Float4::broadcast(float4_detail::kLn2Lo);
    y = y - Float4::broadcast(0.5f) * z;
    return m + y + e * Float4::broadcast(float4_detail::kLn2Hi);
}

}  // namespace simd
}  // namespace terrell
