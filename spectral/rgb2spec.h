// RGB -> spectrum by the sigmoid polynomial of Jakob & Hanika 2019, "A Low-Dimensional
// Function Space for Efficient Spectral Upsampling":
//     S(λ) = ½ + x / (2 √(1 + x²)),   x = c0 λ² + c1 λ + c2   (λ in nm),
// a smooth function in [0, 1] for every λ. The coefficients of a linear Rec.709 colour are
// interpolated (trilinearly) in a table that apps/rgb2spec_opt.cpp computes at build time
// (CMake target `rgb2spec_table`) and writes to generatedDataPath(kRgb2SpecFile).
//
// Binary layout of rgb2spec_srgb.bin (native = little-endian on every supported target,
// no padding; the file is a build product, never shipped):
//     offset 0   char[8]   magic "TRLR2SPC"
//     offset 8   uint32    version (kRgb2SpecVersion)
//     offset 12  uint32    res, the grid resolution along each axis (>= 2)
//     offset 16  float32   z[res]: the grid of the largest component, ascending, z[0] = 0,
//                          z[res-1] = 1 (smoothstep(smoothstep(k/(res-1))), denser near 0 and 1)
//     then       float32   coeffs[3][res][res][res][3], indexed [m][k][j][i][c]:
//                 m = index of the largest of (r, g, b), k = index in z of that value,
//                 i, j = the two other components divided by the largest, on the uniform grid
//                 i/(res-1): i for component (m+1)%3, j for component (m+2)%3,
//                 c = c0, c1, c2 of the polynomial in nm (as in S(λ) above).
//     The file size is exactly 16 + 4 res + 36 res³ bytes.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "spectral/float4.h"

namespace terrell {

inline constexpr char kRgb2SpecMagic[8] = {'T', 'R', 'L', 'R', '2', 'S', 'P', 'C'};
inline constexpr std::uint32_t kRgb2SpecVersion = 1;
inline constexpr const char* kRgb2SpecFile = "rgb2spec_srgb.bin";

struct SigmoidCoefficients {
    double c0 = 0, c1 = 0, c2 = 0;
};

// S(x) = ½ + x / (2 √(1 + x²)) without cancellation for x ≪ 0 and without overflow for any x
// (±inf give 1 and 0).
inline double sigmoid(double x) {
    if (std::isinf(x)) return x > 0 ? 1.0 : 0.0;
    const double ax = std::abs(x);
    // ½ (1 − |x|/√(1+x²)) = 1 / (2 √(1+x²) (√(1+x²) + |x|)); ~ 1/(4x²) for large |x|.
    const double low = ax > 1e150 ? 0.0 : ax > 1e8 ? 0.25 / (ax * ax)
                                                    : 0.5 / (std::sqrt(1 + x * x) * (std::sqrt(1 + x * x) + ax));
    return x < 0 ? low : 1.0 - low;
}

inline double evalSigmoidPolynomial(const SigmoidCoefficients& c, double lambda) {
    return sigmoid((c.c0 * lambda + c.c1) * lambda + c.c2);
}

// The same polynomial for the float evaluation at a path's wavelengths (Spectrum::sample,
// sampleRgbReflectance): x = (c0 d + c1) d + c2 in d = λ − centre, the coefficients re-centred
// in double on the parabola's vertex −c1/(2 c0) (held to 360–830 nm; 550 nm for a line). In λ
// itself the terms c0 λ² and c1 λ of a saturated colour are hundreds where x is of order 1 and
// cancel: float would err by up to 1.5e-5 in S (pure green). About the vertex x = c0 d² +
// x_vertex has no linear term and errs by a few ulps of |c0 d²| + |x_vertex|: 3e-7 in S on
// 360–830 nm, about 1e-6 at worst (tests/test_spectral_float.cpp).
struct SigmoidFloat {
    float c0 = 0, c1 = 0, c2 = 0, centre = 550.0f;
};
inline SigmoidFloat centred(const SigmoidCoefficients& c) {
    double m = 550.0;
    if (c.c0 != 0 && std::isfinite(c.c0) && std::isfinite(c.c1)) {
        const double vertex = -c.c1 / (2 * c.c0);
        m = vertex > 360.0 ? (vertex < 830.0 ? vertex : 830.0) : 360.0;
    }
    m = double(float(m));  // the centre the float evaluation subtracts, exactly
    // c0 λ² + c1 λ + c2 with λ = d + m; ±inf (greys 0 and 1) stay in c2 (c0 = c1 = 0).
    return {float(c.c0), float(2.0 * c.c0 * m + c.c1), float((c.c0 * m + c.c1) * m + c.c2),
            float(m)};
}

// sigmoid(x) in float, stable as the double one: ½ (1 − |x|/√(1+x²)) = 1/(2 s (s + |x|)),
// s = √(1 + x²), for the side that would cancel; 0 and 1 for |x| beyond 1.3e19 and ±inf.
inline Float4 sigmoid(Float4 x) {
    const Float4 one = Float4::broadcast(1.0f);
    const Float4 s = sqrt(one + x * x);
    const Float4 low = Float4::broadcast(0.5f) / (s * (s + abs(x)));
    return select(x < Float4::zero(), low, one - low);
}

inline Float4 evalSigmoidPolynomial(const SigmoidFloat& c, Float4 lambda) {
    const Float4 d = lambda - Float4::broadcast(c.centre);
    return sigmoid((Float4::broadcast(c.c0) * d + Float4::broadcast(c.c1)) * d +
                   Float4::broadcast(c.c2));
}

// Sigmoid coefficients of a linear Rec.709 reflectance; r, g, b should be in [0, 1] (they are
// clamped, NaN counts as 0). Thread-safe, no allocation: cheap enough to call per hit.
// Greys (r = g = b = v) are exact and need no table: c0 = c1 = 0, c2 = (v − ½)/√(v(1 − v))
// (±inf for v = 1 and v = 0). Anything else loads the table on first use (thread-safe) and
// throws InputError naming its path if it is missing or corrupt.
SigmoidCoefficients rgbToSigmoid(double r, double g, double b);

// Where the table is looked for (generatedDataPath(kRgb2SpecFile)).
std::string rgb2specTablePath();

// Loads the table now (otherwise done lazily); throws InputError as rgbToSigmoid does.
// The CLI can call it up front to fail before a long scene load.
void preloadRgb2SpecTable();

// Offset (in floats, from the start of coeffs) of grid entry [m][k][j][i][0].
inline std::size_t rgb2specIndex(int res, int m, int k, int j, int i) {
    return 3 * ((((std::size_t(m) * res + k) * res + j) * res) + i);
}

// The z grid: smoothstep(smoothstep(k/(res-1))).
inline double rgb2specZNode(int res, int k) {
    auto smoothstep = [](double x) { return x * x * (3.0 - 2.0 * x); };
    return smoothstep(smoothstep(double(k) / double(res - 1)));
}

}  // namespace terrell
