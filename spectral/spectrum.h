// Spectrum: a function of wavelength (nm) defined for every λ > 0 (physics.md 7).
//
// Value type, cheap to copy (table data is shared). Kinds: constant, blackbody, RGB sigmoid
// (reflectance or illuminant), CIE illuminant, table/file, Sellmeier (glass IOR).
// Tables hold their edge value (reflectance, unitless) or are zero (emission) outside their
// data; every lookup outside is counted so the render can report extrapolation.
#pragma once
#include <atomic>
#include <istream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "spectral/wavelengths.h"

namespace terrell {

enum class SpectrumRole { Reflectance, Emission, Unitless };

struct SpectrumLookupStats {
    std::string name;         // e.g. "material 'Paint' reflectance"
    unsigned long long lookups = 0;
    unsigned long long outside = 0;  // lookups outside the data range of a table
};

class Spectrum {
public:
    Spectrum();  // zero everywhere

    static Spectrum constant(double value);
    // s · B(λ, T) / B(λ_peak(T), T): 1 at its own peak (scene-format.md), λ_peak = b/T with
    // b = 2.8977719e6 nm·K. Finite for every λ > 0 and T > 0; T <= 0 gives zero.
    static Spectrum blackbody(double kelvin, double scale = 1.0);
    // Linear Rec.709 reflectance, each channel clamped to [0, 1], Jakob & Hanika 2019 sigmoid
    // (spectral/rgb2spec.h). Greys are exactly constant. Needs the generated table for
    // non-greys: InputError naming it if missing.
    static Spectrum rgbReflectance(double r, double g, double b);
    // Linear Rec.709 emission: sigmoid(rgb / 2m) · 2m · D65 normalised to Y = 1 (m = max rgb),
    // so rgb (1,1,1) is D65 with luminance 1 (pbrt-v4's RGBIlluminantSpectrum).
    static Spectrum rgbIlluminant(double r, double g, double b);
    // Named CIE illuminant shipped in data/ ("D65", case-insensitive), scaled to 1 at 560 nm,
    // zero outside its data (300–830 nm). Unknown name: InputError.
    static Spectrum cieIlluminant(const std::string& name);
    // Piecewise-linear table, wavelengths strictly ascending (nm, > 0), values finite, at least
    // one point; InputError naming `name` otherwise.
    static Spectrum table(std::vector<double> nm, std::vector<double> values, SpectrumRole role,
                          std::string name);
    // Two-column CSV (nm,value), a header line, blank lines and '#' comments allowed. Throws
    // InputError naming the file (and line) on a missing file or bad content. An empty name
    // becomes the path.
    static Spectrum fromCsv(const std::string& path, SpectrumRole role, std::string name);
    // The same, from the file's text already read (`path` names it in messages).
    static Spectrum fromCsv(std::istream& text, const std::string& path, SpectrumRole role,
                            std::string name);
    // BK7 glass IOR by its Sellmeier formula, valid 300–2500 nm; clamped (and counted) outside.
    static Spectrum sellmeierBK7();

    Spectrum scaled(double s) const;
    // The spectrum, but nowhere above `ceiling` (a reflectance held to 1: above it a surface
    // would create energy). Applies after scaled().
    Spectrum clampedTo(double ceiling) const;

    double operator()(double lambda) const;  // counts out-of-range lookups
    SampledSpectrum sample(const SampledWavelengths& lambdas) const;

    bool isConstant() const;   // constant over λ (so no dispersion for IOR)
    bool isBlack() const;      // zero everywhere
    double maxValue() const;   // upper bound over all λ (light power heuristics)
    // ∫ s(λ) ȳ(λ) dλ / ∫ ȳ dλ over the CIE table: the luminance a radiance spectrum has.
    // With `shift`, ∫ s(shift · λ) ȳ(λ) dλ / ∫ ȳ dλ: the luminance of its shape when every
    // wavelength arrives divided by `shift` (a Doppler factor; the ρ⁵ of radiance not included).
    double luminance(double shift = 1.0) const;

    // Only spectra backed by data have a data range and count lookups (operator() and
    // sample(), one per wavelength): tables and files, CIE illuminants, rgbIlluminant (its
    // D65 factor, 300–830 nm) and Sellmeier (300–2500 nm). The others report 0 lookups.
    // Copies and scaled() copies share one set of counters. luminance() and maxValue() do
    // not count.
    SpectrumLookupStats stats() const;
    // Counts lookups at these wavelengths as sample() would, without evaluating: for spectra
    // evaluated elsewhere on the same data (textured RGB emission shares rgbIlluminant's D65).
    void countLookups(const SampledWavelengths& lambdas) const;
    // Renames the spectrum (shared by its copies) in stats() and allSpectrumLookupStats().
    void setName(std::string name);

private:
    struct Impl;
    std::shared_ptr<const Impl> impl_;
    double scale_ = 1.0;
    double ceiling_ = std::numeric_limits<double>::infinity();
};

// Stats of every counting spectrum (see stats()) still alive that saw at least one lookup
// (physics.md 7: the render reports the share of lookups that fell outside each table).
// Thread-safe; the registry holds weak references, so spectra destroyed are forgotten.
std::vector<SpectrumLookupStats> allSpectrumLookupStats();
// Zeroes the counters of every living counting spectrum (e.g. between renders of a sweep).
void resetSpectrumLookupStats();

}  // namespace terrell
