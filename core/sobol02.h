// A digital (0,2)-sequence in base 2 and hash-based Owen scrambling: the ingredients of the
// sampler (core/sampler.h).
//
// Points are built digit by digit: a 32-bit word whose bit i is the digit of weight 2^-(i+1),
// turned into a binary fraction by reversing it (32 digits: a stratum of 2^-32 is finer than
// any the renderer needs; pbrt-v4 stops at float's 24). With s_c the bits of the index, the
// sequence's generator matrices are Pascal's triangle mod 2 and its transpose:
//     first coordinate   digit i = Σ_c C(i, c) s_c   (lower triangular, Pᵀ)
//     second coordinate  digit i = Σ_c C(c, i) s_c   (upper triangular, P: Sobol's dimension 1)
// Every aligned block of 2^m indices is a (0,m,2)-net — one point in every elementary interval
// [a/2^k, (a+1)/2^k) × [b/2^(m−k), (b+1)/2^(m−k)) — because every square window of P made of
// consecutive columns, [C(k + c, i)] for i, c < n, has determinant 1 (its columns are the
// binomial polynomials of degree i at n consecutive integers). The same determinant makes the
// transpose spread an index's low bits into all finer digits, which the sampler needs to
// stratify pixels and samples jointly. C(i, c) is odd iff the bits of c are a subset of those
// of i (Lucas' theorem), so each coordinate is a sum over subsets (supersets) of the 5-bit
// digit position: five butterfly steps over a word, no direction-number table.
#pragma once
#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace terrell {

inline uint32_t reverseBits32(uint32_t v) {
    v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
    v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
    v = ((v >> 4) & 0x0F0F0F0Fu) | ((v & 0x0F0F0F0Fu) << 4);
    return __builtin_bswap32(v);
}

inline uint64_t reverseBits64(uint64_t v) {
    v = ((v >> 1) & 0x5555555555555555ULL) | ((v & 0x5555555555555555ULL) << 1);
    v = ((v >> 2) & 0x3333333333333333ULL) | ((v & 0x3333333333333333ULL) << 2);
    v = ((v >> 4) & 0x0F0F0F0F0F0F0F0FULL) | ((v & 0x0F0F0F0F0F0F0F0FULL) << 4);
    return __builtin_bswap64(v);
}

// Bit i = ⊕ of the bits c ⊆ i: the first coordinate's digits of an index.
inline uint32_t subsetSums(uint32_t index) {
    uint32_t d = index;
    d ^= (d << 1) & 0xAAAAAAAAu;
    d ^= (d << 2) & 0xCCCCCCCCu;
    d ^= (d << 4) & 0xF0F0F0F0u;
    d ^= (d << 8) & 0xFF00FF00u;
    d ^= d << 16;
    return d;
}

// Bit i = ⊕ of the bits c ⊇ i: the second coordinate's digits of an index.
inline uint32_t supersetSums(uint32_t index) {
    uint32_t d = index;
    d ^= (d >> 1) & 0x55555555u;
    d ^= (d >> 2) & 0x33333333u;
    d ^= (d >> 4) & 0x0F0F0F0Fu;
    d ^= (d >> 8) & 0x00FF00FFu;
    d ^= d >> 16;
    return d;
}

// A Laine–Karras permutation: each bit is changed by a function of the key and of the bits
// below it only (additions, odd multiplications, v ^= v·even), so read from the top bit down
// after a reversal it is a nested uniform (Owen) scramble (Laine & Karras 2011; Burley 2020,
// "Practical Hash-based Owen Scrambling", JCGT 9(4)). This one is Vegdahl's (2021, "Building a
// better LK hash", psychopath.io), the one pbrt-v4 and Cycles use.
//
// Its first step does not depend on the key: where one input is permuted under many keys (the
// sample index and the pixel, in every dimension) that step is taken once (laineKarrasPremix)
// and the rest per key (laineKarrasKeyed).
inline uint32_t laineKarrasPremix(uint32_t v) { return v ^ v * 0x3d20adeau; }
inline uint32_t laineKarrasKeyed(uint32_t premixed, uint32_t key) {
    uint32_t v = premixed + key;
    v *= (key >> 16) | 1u;
    v ^= v * 0x05526c56u;
    v ^= v * 0x53a22864u;
    return v;
}
inline uint32_t laineKarras(uint32_t v, uint32_t key) {
    return laineKarrasKeyed(laineKarrasPremix(v), key);
}

// A nested uniform scramble of a word read most significant bit first: bit b is flipped by a
// function of the key and of the bits above b, so aligned blocks of 2^k values map onto
// aligned blocks; with a random key it is Owen's (1995) scrambling of the binary digits.
inline uint32_t nestedUniformScramble(uint32_t v, uint32_t key) {
    return reverseBits32(laineKarras(reverseBits32(v), key));
}

// The binary fraction (bit 31 = 1/2) whose digits are those of the digit word, Owen-scrambled:
// nets stay nets, and every point is uniform over the key.
inline uint32_t owenScrambledFraction(uint32_t digits, uint32_t key) {
    return reverseBits32(laineKarras(digits, key));
}

// splitmix64's finaliser (Steele, Lea & Flood 2014): keys from seeds, dimensions and pixels.
inline uint64_t mixBits(uint64_t v) {
    v ^= v >> 31;
    v *= 0x7fb5d329728ea185ULL;
    v ^= v >> 27;
    v *= 0x81dadef4bc2dd44dULL;
    v ^= v >> 33;
    return v;
}

// [0, 1).
inline double toUnit(uint32_t fraction) { return fraction * 0x1p-32; }

// Owen scrambling of an unscrambled binary fraction (bit 31 = 1/2): reversed into its digits,
// permuted (owenScrambledFraction), reversed back; in [0, 1).
inline double owenScrambledUnit(uint32_t fraction, uint32_t key) {
    return toUnit(owenScrambledFraction(reverseBits32(fraction), key));
}

// The same for two fractions, the four reversals two at a time in one 64-bit word.
inline void owenScrambledUnits(uint32_t a, uint32_t keyA, uint32_t b, uint32_t keyB, double* ua,
                               double* ub) {
    const uint64_t digits = reverseBits64((uint64_t(a) << 32) | b);  // b's digits : a's digits
    const uint64_t permuted = (uint64_t(laineKarras(uint32_t(digits >> 32), keyB)) << 32) |
                              laineKarras(uint32_t(digits), keyA);
    const uint64_t both = reverseBits64(permuted);
    *ua = toUnit(uint32_t(both >> 32));
    *ub = toUnit(uint32_t(both));
}

#if defined(__SSE2__)
// The same functions on four 32-bit lanes of an SSE2 register, bit for bit: the sampler draws
// a bounce's dimensions together (Sampler::bounce). SSE2 is baseline x86-64; it has no 32-bit
// lane multiplication (pmulld is SSE4.1), only pmuludq, which multiplies lanes 0 and 2 into
// 64-bit products. Low 32 bits depend on low 32 bits alone under +, ^ and ×, so a
// Laine–Karras hash runs on a word's even lanes and on its odd lanes shifted down (two
// registers whose high halves are junk) and is packed back once at the end.
namespace lanes {

using U32x4 = __m128i;

inline U32x4 splat(uint32_t v) { return _mm_set1_epi32(int(v)); }

// Lanes (0, 2) of a and the same of b, as (0, 1, 2, 3) = (a0, b0, a2, b2).
inline U32x4 packEvens(U32x4 a, U32x4 b) {
    return _mm_or_si128(_mm_and_si128(a, _mm_set_epi32(0, -1, 0, -1)), _mm_slli_epi64(b, 32));
}

// laineKarrasKeyed on the even lanes' low halves (the odd lanes are junk on input and output).
// mul = (key >> 16) | 1 per lane.
inline U32x4 laineKarrasKeyedEvens(U32x4 premixed, U32x4 key, U32x4 mul) {
    U32x4 v = _mm_mul_epu32(_mm_add_epi32(premixed, key), mul);
    v = _mm_xor_si128(v, _mm_mul_epu32(v, splat(0x05526c56u)));
    return _mm_xor_si128(v, _mm_mul_epu32(v, splat(0x53a22864u)));
}
inline U32x4 laineKarrasPremixEvens(U32x4 v) {
    return _mm_xor_si128(v, _mm_mul_epu32(v, splat(0x3d20adeau)));
}

// The even and the odd lanes of a word, the odd ones shifted into the even places (a table of
// keys can store both, and save the shift).
struct Split {
    U32x4 evens, odds;
};
inline Split split(U32x4 v) { return {v, _mm_srli_epi64(v, 32)}; }

// laineKarrasKeyed lane by lane.
inline U32x4 laineKarrasKeyed(Split premixed, Split key, Split mul) {
    return packEvens(laineKarrasKeyedEvens(premixed.evens, key.evens, mul.evens),
                     laineKarrasKeyedEvens(premixed.odds, key.odds, mul.odds));
}
inline U32x4 laineKarrasKeyed(U32x4 premixed, U32x4 key, U32x4 mul) {
    return laineKarrasKeyed(split(premixed), split(key), split(mul));
}
// laineKarras lane by lane.
inline U32x4 laineKarras(U32x4 v, Split key, Split mul) {
    const Split in = split(v);
    return laineKarrasKeyed(Split{laineKarrasPremixEvens(in.evens), laineKarrasPremixEvens(in.odds)},
                            key, mul);
}
inline U32x4 laineKarras(U32x4 v, U32x4 key, U32x4 mul) { return laineKarras(v, split(key), split(mul)); }
// (key >> 16) | 1, the multiplier laineKarras takes from its key.
inline U32x4 laineKarrasMultiplier(U32x4 key) {
    return _mm_or_si128(_mm_srli_epi32(key, 16), splat(1));
}

inline U32x4 reverseBits32(U32x4 v) {
    const U32x4 m1 = splat(0x55555555u), m2 = splat(0x33333333u), m4 = splat(0x0F0F0F0Fu);
    v = _mm_or_si128(_mm_and_si128(_mm_srli_epi32(v, 1), m1), _mm_slli_epi32(_mm_and_si128(v, m1), 1));
    v = _mm_or_si128(_mm_and_si128(_mm_srli_epi32(v, 2), m2), _mm_slli_epi32(_mm_and_si128(v, m2), 2));
    v = _mm_or_si128(_mm_and_si128(_mm_srli_epi32(v, 4), m4), _mm_slli_epi32(_mm_and_si128(v, m4), 4));
    v = _mm_or_si128(_mm_srli_epi16(v, 8), _mm_slli_epi16(v, 8));  // the bytes of each half
    return _mm_shufflehi_epi16(_mm_shufflelo_epi16(v, 0xB1), 0xB1);  // the halves
}

inline U32x4 subsetSums(U32x4 d) {
    d = _mm_xor_si128(d, _mm_and_si128(_mm_slli_epi32(d, 1), splat(0xAAAAAAAAu)));
    d = _mm_xor_si128(d, _mm_and_si128(_mm_slli_epi32(d, 2), splat(0xCCCCCCCCu)));
    d = _mm_xor_si128(d, _mm_and_si128(_mm_slli_epi32(d, 4), splat(0xF0F0F0F0u)));
    d = _mm_xor_si128(d, _mm_and_si128(_mm_slli_epi32(d, 8), splat(0xFF00FF00u)));
    return _mm_xor_si128(d, _mm_slli_epi32(d, 16));
}

inline U32x4 supersetSums(U32x4 d) {
    d = _mm_xor_si128(d, _mm_and_si128(_mm_srli_epi32(d, 1), splat(0x55555555u)));
    d = _mm_xor_si128(d, _mm_and_si128(_mm_srli_epi32(d, 2), splat(0x33333333u)));
    d = _mm_xor_si128(d, _mm_and_si128(_mm_srli_epi32(d, 4), splat(0x0F0F0F0Fu)));
    d = _mm_xor_si128(d, _mm_and_si128(_mm_srli_epi32(d, 8), splat(0x00FF00FFu)));
    return _mm_xor_si128(d, _mm_srli_epi32(d, 16));
}

// toUnit of lanes (0, 1) and of lanes (2, 3): the double whose high word is 2^20's and whose
// low word is the fraction f is 2^20 + f 2^-32, and subtracting 2^20 leaves f 2^-32 exactly.
inline __m128d toUnitLow(U32x4 f) {
    return _mm_sub_pd(_mm_castsi128_pd(_mm_unpacklo_epi32(f, splat(0x41300000u))),
                      _mm_set1_pd(0x1p20));
}
inline __m128d toUnitHigh(U32x4 f) {
    return _mm_sub_pd(_mm_castsi128_pd(_mm_unpackhi_epi32(f, splat(0x41300000u))),
                      _mm_set1_pd(0x1p20));
}

}  // namespace lanes
#endif

}  // namespace terrell
