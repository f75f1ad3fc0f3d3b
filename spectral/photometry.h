// glTF's photometric units (physics.md 9) and the absolute scale of the XYZ film (physics.md 8).
// The film's Y = (1/∫ȳ) ∫ L ȳ dλ is a luminance of 683 ∫ȳ dλ ≈ 72,983 cd/m² per unit Y
// (∫ȳ = 106.857 nm over the 1 nm CIE 1931 table, 683 lm/W at 555 nm). A photometric quantity P
// — candela, lux, cd/m² — of a light whose spectrum has the shape S becomes the spectral
// radiometric one P · S(λ) / (683 ∫ S ȳ dλ).
#pragma once
#include "spectral/spectrum.h"

namespace terrell {

inline constexpr double kMaxLuminousEfficacy = 683.0;  // lm/W

// Luminance in cd/m² (or luminous intensity in cd) of Y = 1 (or of a spectral intensity whose
// Y is 1): 683 ∫ȳ dλ.
double luminancePerY();

// The spectral radiometric light whose luminous quantity is P (cd, lux or cd/m²) and whose
// spectrum has the shape `shape`; zero for a black shape.
Spectrum fromPhotometric(double P, const Spectrum& shape);

}  // namespace terrell
