// rgb2spec_opt: computes the RGB -> sigmoid-polynomial coefficient table of Jakob & Hanika
// 2019 for linear Rec.709 (sRGB primaries), white point D65, CIE 1931 2° observer.
//
//   usage: rgb2spec_opt OUTPUT.bin [RES]        (RES defaults to 64; layout in spectral/rgb2spec.h)
//
// For every grid point (m, k, j, i) the target colour has its largest component m equal to
// z[k] and the other two equal to z[k]·i/(res−1) and z[k]·j/(res−1). The three coefficients of
// S(λ) = ½ + x/(2√(1+x²)), x = a t² + b t + c with t = (λ − 360)/470, are fitted by
// Levenberg–Marquardt (an almost pure Gauss–Newton step near the solution, with an analytic
// Jacobian) so that the CIELAB colour of the reflectance S under D65 matches the target. As in
// the paper each column of the grid is solved outward along z from k = res/5, each fit starting
// from its neighbour's solution. Coefficients are finally rewritten as a polynomial in nm.
//
// Only the CIE tables in data/ are used (through cie::), never the table being produced.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "spectral/cie.h"
#include "spectral/rgb2spec.h"
#include "spectral/wavelengths.h"

namespace {

using namespace terrell;

constexpr double kTMin = kLambdaMin, kTRange = kLambdaMax - kLambdaMin;
constexpr int kMaxIterations = 40;
constexpr double kTolerance = 1e-8;  // squared CIELAB distance: ΔE = 1e-4

// Linear Rec.709 (D65) -> XYZ: the gamut being fitted.
constexpr double kRgbToXyz[3][3] = {{0.4123907992659595, 0.3575843393838780, 0.1804807884018343},
                                    {0.2126390058715104, 0.7151686787677559, 0.0721923153607337},
                                    {0.0193308187155918, 0.1191947797946259, 0.9505321522496606}};

// Reflectance -> XYZ under D65 by a 1 nm sum, normalised so that S = 1 has Y = 1. Stored as
// arrays (padded with zero weights to an even length) for the two-lane loop in residual().
struct Observer {
    std::vector<double> t, t2, w[3];  // normalised λ, its square, x̄ D65, ȳ D65, z̄ D65
    double white[3] = {0, 0, 0};
    Observer() {
        double norm = 0;
        for (int l = int(kLambdaMin); l <= int(kLambdaMax); ++l) norm += cie::yBar(l) * cie::d65(l);
        for (int l = int(kLambdaMin); l <= int(kLambdaMax); ++l) {
            const double tl = (l - kTMin) / kTRange, e = cie::d65(l) / norm;
            t.push_back(tl);
            t2.push_back(tl * tl);
            const double cmf[3] = {cie::xBar(l), cie::yBar(l), cie::zBar(l)};
            for (int c = 0; c < 3; ++c) {
                w[c].push_back(cmf[c] * e);
                white[c] += cmf[c] * e;
            }
        }
        if (t.size() % 2) {
            t.push_back(0);
            t2.push_back(0);
            for (auto& wc : w) wc.push_back(0);
        }
    }
};

// CIELAB of XYZ, and its Jacobian d(Lab)/d(XYZ).
void lab(const Observer& o, const double xyz[3], double out[3], double d[3][3]) {
    constexpr double delta = 6.0 / 29.0, delta3 = delta * delta * delta;
    double f[3], df[3];
    for (int c = 0; c < 3; ++c) {
        const double v = xyz[c] / o.white[c];
        if (v > delta3) {
            f[c] = std::cbrt(v);
            df[c] = 1.0 / (3.0 * f[c] * f[c] * o.white[c]);
        } else {
            f[c] = v / (3 * delta * delta) + 4.0 / 29.0;
            df[c] = 1.0 / (3 * delta * delta * o.white[c]);
        }
    }
    out[0] = 116 * f[1] - 16;
    out[1] = 500 * (f[0] - f[1]);
    out[2] = 200 * (f[1] - f[2]);
    if (d) {
        const double m[3][3] = {{0, 116 * df[1], 0},
                                {500 * df[0], -500 * df[1], 0},
                                {0, 200 * df[1], -200 * df[2]}};
        std::memcpy(d, m, sizeof m);
    }
}

// Residual r = Lab(S_c) − target and its Jacobian dr/dc; returns |r|².
double residual(const Observer& o, const double c[3], const double target[3], double r[3],
                double jac[3][3]) {
    // X, Y, Z and their derivatives by (a, b, c) of x = a t² + b t + c, accumulated in two
    // lanes (even and odd samples): SSE2 when available, plain doubles otherwise.
    double xyz[3] = {0, 0, 0}, dxyz[3][3] = {{0}};
    const std::size_t n = o.t.size();
#if defined(__SSE2__)
    const __m128d half = _mm_set1_pd(0.5), one = _mm_set1_pd(1.0);
    const __m128d lo = _mm_set1_pd(-1e100), hi = _mm_set1_pd(1e100);
    const __m128d ca = _mm_set1_pd(c[0]), cb = _mm_set1_pd(c[1]), cc = _mm_set1_pd(c[2]);
    __m128d acc[3] = {_mm_setzero_pd(), _mm_setzero_pd(), _mm_setzero_pd()};
    __m128d dacc[3][3];
    for (auto& row : dacc)
        for (auto& v : row) v = _mm_setzero_pd();
    for (std::size_t i = 0; i < n; i += 2) {
        const __m128d t = _mm_loadu_pd(&o.t[i]), t2 = _mm_loadu_pd(&o.t2[i]);
        __m128d x = _mm_add_pd(_mm_mul_pd(_mm_add_pd(_mm_mul_pd(ca, t), cb), t), cc);
        x = _mm_min_pd(_mm_max_pd(x, lo), hi);
        const __m128d s = _mm_div_pd(one, _mm_sqrt_pd(_mm_add_pd(one, _mm_mul_pd(x, x))));
        const __m128d S = _mm_add_pd(half, _mm_mul_pd(half, _mm_mul_pd(x, s)));
        const __m128d dS = _mm_mul_pd(half, _mm_mul_pd(s, _mm_mul_pd(s, s)));
        for (int k = 0; k < 3; ++k) {
            const __m128d wk = _mm_loadu_pd(&o.w[k][i]), d = _mm_mul_pd(dS, wk);
            acc[k] = _mm_add_pd(acc[k], _mm_mul_pd(S, wk));
            dacc[k][0] = _mm_add_pd(dacc[k][0], _mm_mul_pd(d, t2));
            dacc[k][1] = _mm_add_pd(dacc[k][1], _mm_mul_pd(d, t));
            dacc[k][2] = _mm_add_pd(dacc[k][2], d);
        }
    }
    auto sum = [](__m128d v) {
        double lanes[2];
        _mm_storeu_pd(lanes, v);
        return lanes[0] + lanes[1];
    };
    for (int k = 0; k < 3; ++k) {
        xyz[k] = sum(acc[k]);
        for (int q = 0; q < 3; ++q) dxyz[k][q] = sum(dacc[k][q]);
    }
#else
    for (std::size_t i = 0; i < n; ++i) {
        double x = (c[0] * o.t[i] + c[1]) * o.t[i] + c[2];
        x = std::min(std::max(x, -1e100), 1e100);
        const double s = 1.0 / std::sqrt(1.0 + x * x);
        const double S = 0.5 + 0.5 * x * s, dS = 0.5 * s * s * s;
        for (int k = 0; k < 3; ++k) {
            const double d = dS * o.w[k][i];
            xyz[k] += S * o.w[k][i];
            dxyz[k][0] += d * o.t2[i];
            dxyz[k][1] += d * o.t[i];
            dxyz[k][2] += d;
        }
    }
#endif
    double l[3], dl[3][3];
    lab(o, xyz, l, dl);
    double cost = 0;
    for (int k = 0; k < 3; ++k) {
        r[k] = l[k] - target[k];
        cost += r[k] * r[k];
        for (int q = 0; q < 3; ++q)
            jac[k][q] = dl[k][0] * dxyz[0][q] + dl[k][1] * dxyz[1][q] + dl[k][2] * dxyz[2][q];
    }
    return cost;
}

// Solves the 3×3 system M x = v by Gaussian elimination with partial pivoting.
bool solve3(double m[3][3], double v[3], double x[3]) {
    int p[3] = {0, 1, 2};
    for (int col = 0; col < 3; ++col) {
        int best = col;
        for (int row = col + 1; row < 3; ++row)
            if (std::abs(m[p[row]][col]) > std::abs(m[p[best]][col])) best = row;
        std::swap(p[col], p[best]);
        const double piv = m[p[col]][col];
        if (!(std::abs(piv) > 1e-300)) return false;
        for (int row = col + 1; row < 3; ++row) {
            const double f = m[p[row]][col] / piv;
            for (int k = col; k < 3; ++k) m[p[row]][k] -= f * m[p[col]][k];
            v[p[row]] -= f * v[p[col]];
        }
    }
    for (int col = 2; col >= 0; --col) {
        double s = v[p[col]];
        for (int k = col + 1; k < 3; ++k) s -= m[p[col]][k] * x[k];
        x[col] = s / m[p[col]][col];
    }
    return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
}

// Levenberg–Marquardt from c (in/out); returns the final squared CIELAB error.
double fit(const Observer& o, const double target[3], double c[3]) {
    double r[3], jac[3][3];
    double cost = residual(o, c, target, r, jac);
    double mu = 1e-6;
    for (int it = 0; it < kMaxIterations && cost > kTolerance; ++it) {
        double a[3][3], g[3];
        for (int p = 0; p < 3; ++p) {
            g[p] = 0;
            for (int k = 0; k < 3; ++k) g[p] += jac[k][p] * r[k];
            for (int q = 0; q < 3; ++q) {
                a[p][q] = 0;
                for (int k = 0; k < 3; ++k) a[p][q] += jac[k][p] * jac[k][q];
            }
        }
        bool accepted = false;
        while (!accepted && mu < 1e12) {
            double m[3][3], v[3], step[3];
            for (int p = 0; p < 3; ++p) {
                for (int q = 0; q < 3; ++q) m[p][q] = a[p][q];
                m[p][p] += mu * a[p][p] + 1e-14;
                v[p] = -g[p];
            }
            if (solve3(m, v, step)) {
                double cn[3] = {c[0] + step[0], c[1] + step[1], c[2] + step[2]};
                double rn[3], jn[3][3];
                const double costN = residual(o, cn, target, rn, jn);
                if (costN < cost) {
                    std::memcpy(c, cn, sizeof cn);
                    std::memcpy(r, rn, sizeof rn);
                    std::memcpy(jac, jn, sizeof jn);
                    cost = costN;
                    mu = std::max(mu * 0.1, 1e-9);
                    accepted = true;
                    break;
                }
            }
            mu *= 10;
        }
        if (!accepted) break;  // no descent direction left: best reachable
    }
    return cost;
}

// a t² + b t + c with t = (λ − λ0)/Δ, rewritten as c0 λ² + c1 λ + c2.
void toNanometres(const double n[3], float out[3]) {
    const double a = n[0], b = n[1], c = n[2], l0 = kTMin, d = kTRange;
    out[0] = float(a / (d * d));
    out[1] = float(b / d - 2 * a * l0 / (d * d));
    out[2] = float(a * l0 * l0 / (d * d) - b * l0 / d + c);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3) {
        std::fprintf(stderr, "usage: %s OUTPUT.bin [RES]\n", argv[0]);
        return 2;
    }
    const std::string output = argv[1];
    const int res = argc == 3 ? std::atoi(argv[2]) : 64;
    if (res < 2 || res > 1024) {
        std::fprintf(stderr, "rgb2spec_opt: RES must be in [2, 1024]\n");
        return 2;
    }
    const auto start = std::chrono::steady_clock::now();
    try {
        const Observer observer;
        std::vector<float> z(res);
        for (int k = 0; k < res; ++k) z[k] = float(rgb2specZNode(res, k));
        z[0] = 0.0f;
        z[res - 1] = 1.0f;
        std::vector<float> coeffs(std::size_t(9) * res * res * res);
        std::atomic<long> unconverged{0};
        const int kStart = res / 5;

        tbb::parallel_for(tbb::blocked_range<int>(0, 3 * res), [&](const tbb::blocked_range<int>& range) {
            long bad = 0;
            for (int task = range.begin(); task != range.end(); ++task) {
                const int m = task / res, j = task % res;
                const double y = double(j) / (res - 1);
                double neighbour[3] = {0, 0, 0};  // solution at (i − 1, kStart)
                for (int i = 0; i < res; ++i) {
                    const double x = double(i) / (res - 1);
                    for (int dir = 0; dir < 2; ++dir) {
                        // Upward from kStart starting at the (i − 1, kStart) solution, then
                        // downward starting at this column's kStart solution.
                        double c[3] = {neighbour[0], neighbour[1], neighbour[2]};
                        const int k0 = dir == 0 ? kStart : kStart - 1, k1 = dir == 0 ? res : -1;
                        for (int k = k0; k != k1; k += dir == 0 ? 1 : -1) {
                            const double zk = z[k];
                            double rgb[3];
                            rgb[m] = zk;
                            rgb[(m + 1) % 3] = x * zk;
                            rgb[(m + 2) % 3] = y * zk;
                            double xyz[3];
                            for (int p = 0; p < 3; ++p)
                                xyz[p] = kRgbToXyz[p][0] * rgb[0] + kRgbToXyz[p][1] * rgb[1] +
                                         kRgbToXyz[p][2] * rgb[2];
                            double target[3];
                            lab(observer, xyz, target, nullptr);
                            const double cost = fit(observer, target, c);
                            if (cost > 1e-4 && zk > 0) ++bad;  // ΔE > 0.01
                            toNanometres(c, &coeffs[rgb2specIndex(res, m, k, j, i)]);
                            if (dir == 0 && k == kStart) std::memcpy(neighbour, c, sizeof c);
                        }
                    }
                }
            }
            unconverged += bad;
        });

        const std::string tmp = output + ".tmp." + std::to_string(::getpid());
        {
            std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
            if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
            const std::uint32_t version = kRgb2SpecVersion, r = std::uint32_t(res);
            out.write(kRgb2SpecMagic, 8);
            out.write(reinterpret_cast<const char*>(&version), 4);
            out.write(reinterpret_cast<const char*>(&r), 4);
            out.write(reinterpret_cast<const char*>(z.data()), std::streamsize(z.size() * sizeof(float)));
            out.write(reinterpret_cast<const char*>(coeffs.data()),
                      std::streamsize(coeffs.size() * sizeof(float)));
            out.close();
            if (!out) {
                std::remove(tmp.c_str());
                throw std::runtime_error("error writing '" + tmp + "'");
            }
        }
        if (std::rename(tmp.c_str(), output.c_str()) != 0) {
            std::remove(tmp.c_str());
            throw std::runtime_error("cannot rename '" + tmp + "' to '" + output + "'");
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("rgb2spec_opt: %d^3 x 3 fits in %.1f s (%ld with CIELAB error > 0.01, "
                    "outside what a sigmoid reaches) -> %s\n",
                    res, seconds, long(unconverged), output.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "rgb2spec_opt: %s\n", e.what());
        return 1;
    }
    return 0;
}
