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
inline uint32_t laineKarras(uint32_t v, uint32_t key) {
    v ^= v * 0x3d20adeau;
    v += key;
    v *= (key >> 16) | 1u;
    v ^= v * 0x05526c56u;
    v ^= v * 0x53a22864u;
    return v;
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

}  // namespace terrell
