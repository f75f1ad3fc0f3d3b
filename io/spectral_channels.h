// Spectral EXR channels in the layout of Fichet, Pacanowski & Wilkie, "An OpenEXR Layout for
// Spectral Images" (JCGT 10(3), 2021): one channel per wavelength, named "S0.<λ>nm" with a comma
// as the decimal separator (S0 = the first Stokes component, i.e. unpolarised emissive
// radiance), e.g. "S0.550,000000nm", plus two header attributes. The renderer writes these
// names and `terrell compare` reads them through the same two functions, so they always agree.
#pragma once
#include <optional>
#include <string>

namespace terrell {

// Header attributes of a spectral file (strings).
constexpr const char* kSpectralLayoutVersionKey = "spectralLayoutVersion";
constexpr const char* kSpectralLayoutVersion = "1.0";
constexpr const char* kEmissiveUnitsKey = "emissiveUnits";
constexpr const char* kEmissiveUnits = "W.m^-2.sr^-1";

// "S0.<integer part>,<six decimals>nm", rounded to 1e-6 nm, whatever the C locale:
// 550 -> "S0.550,000000nm", 380.25 -> "S0.380,250000nm". Throws std::invalid_argument for a
// wavelength that is not finite and positive.
std::string spectralChannelName(double nm);

// The wavelength in nm of a channel named exactly as spectralChannelName writes it ("S0.",
// one or more digits, ',', six digits, "nm"); nullopt for any other name (other Stokes
// components, other units, a '.' separator, more or fewer decimals, a wavelength of zero).
std::optional<double> parseSpectralChannel(const std::string& name);

}  // namespace terrell
