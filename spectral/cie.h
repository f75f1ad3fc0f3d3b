// CIE 1931 2° colour matching and illuminants (physics.md 8).
#pragma once
#include "spectral/sampled_spectrum.h"
#include "spectral/wavelengths.h"

namespace terrell {

struct XYZ {
    double x = 0, y = 0, z = 0;
};

namespace cie {
// Matching functions at λ (nm), linearly interpolated in the 1 nm table, zero outside 360–830.
double xBar(double lambda);
double yBar(double lambda);
double zBar(double lambda);
// ∫ ȳ dλ over the table (1 nm sum), the normalisation of physics.md 8.
double yIntegral();
// Monte Carlo estimate of XYZ = (1/∫ȳ) ∫ L (x̄,ȳ,z̄) dλ from one set of sampled wavelengths:
// (1/n) Σ L_i cmf(λ_i) / pdf_i / ∫ȳ, zero-pdf entries skipped.
XYZ toXYZ(const SampledSpectrum& radiance, const SampledWavelengths& lambdas);
// Relative spectral power of CIE D65 at λ (data/cie_illuminant_d65_300_830_1nm.csv), 0 outside.
double d65(double lambda);
}  // namespace cie

}  // namespace terrell
