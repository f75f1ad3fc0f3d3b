// Star lists (docs/scene-format.md 3, "Star lists"): the scene key
// extras.terrell.stars {"file": "stars.csv", "scale": s} and the CSV it names, one star a row:
// a direction (ra_deg, dec_deg, or x, y, z in world axes), a brightness (vmag, or irradiance at
// 545 nm) and a blackbody temperature (temperature_k). Every error is one InputError line naming
// the file, the line, the column and the value.
#pragma once
#include <string>
#include <vector>

#include "core/scene_desc.h"
#include "io/extras.h"

namespace terrell {

// The V = 0 zero point: spectral irradiance at λ_V = 545 nm, W·m⁻²·nm⁻¹ (Bessell, Castelli &
// Plez 1998, A&A 333, 231, table A2: 363.1·10⁻¹¹ erg·cm⁻²·s⁻¹·Å⁻¹).
inline constexpr double kVegaIrradianceV = 3.631e-11;
inline constexpr long kMaxStars = 1000000;             // rows
inline constexpr long long kMaxStarListBytes = 64ll << 20;

// A star list's direction from right ascension and declination (degrees, equatorial J2000):
// the celestial north pole is world +Y, (α, δ) = (0, 0) is +X and (90°, 0) is −Z:
// (cos δ cos α, sin δ, −cos δ sin α) — equatorial (x, y, z) → glTF (x, z, −y).
Vec3 equatorialDirection(double raDegrees, double decDegrees);

// The stars of the CSV at `file` (opened as is), every irradiance multiplied by `scale`;
// InputError "star list 'FILE' line N column C (NAME): 'VALUE': reason" otherwise.
std::vector<StarDesc> readStarList(const std::string& file, double scale);

// extras.terrell.stars at `path`: {"file": name, "scale": s >= 0 (default 1)}, the file looked up
// in the scene's folder (and hashed) through `extras`; unknown keys are warnings.
std::vector<StarDesc> parseStars(const JsonValue& v, const std::string& path, ExtrasParser& extras);

}  // namespace terrell
