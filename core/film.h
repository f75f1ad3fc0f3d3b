// The image being made: per-pixel sums of the XYZ estimates (physics.md 8) and of the AOVs.
// Each pixel is only ever written by one thread at a time and passes are summed in order,
// so the result does not depend on the thread count.
#pragma once
#include <string>
#include <vector>

#include "core/integrator.h"
#include "spectral/cie.h"

namespace terrell {

struct AovSet {
    bool alpha = false, depth = false, normal = false, object = false, doppler = false,
         time = false;
    // "alpha,depth,normal,object,doppler,time"; throws InputError on an unknown name.
    static AovSet parse(const std::string& list);
    std::string names() const;
};

// The wavelength bins of a spectral film (--spectral START:END:STEP, nm): channel k, at
// λ_k = START + k·STEP up to END, holds the spectral radiance averaged over
// [λ_k − STEP/2, λ_k + STEP/2] ∩ [360, 830] nm, the range wavelengths are sampled in
// (spectral/wavelengths.h), in the scene's radiometric units (W·m⁻²·sr⁻¹·nm⁻¹, physics.md 8).
struct SpectralBins {
    double start = 0, end = 0, step = 0;

    // "START:END:STEP" with kLambdaMin <= START <= END <= kLambdaMax, STEP > 0, at most 2048
    // bins; InputError naming `option` and the value otherwise.
    static SpectralBins parse(const std::string& option, const std::string& value);
    int count() const;  // 0: no spectral channels
    double centre(int k) const { return start + k * step; }
    double lo(int k) const;
    double hi(int k) const;
    int binOf(double lambda) const;  // -1 when λ is in no bin
    std::string text() const;        // "START:END:STEP"
};

class Film {
public:
    Film(int width, int height, AovSet aovs, SpectralBins bins = {});

    int width() const { return width_; }
    int height() const { return height_; }
    const AovSet& aovs() const { return aovs_; }
    const SpectralBins& bins() const { return bins_; }
    void addSample(int x, int y, const XYZ& xyz, const FirstHit& first);
    // The spectral estimate of one sample (after addSample for the same sample): each
    // wavelength's L/pdf, averaged over the path's wavelengths as cie::toXYZ does, into its bin.
    void addSpectrum(int x, int y, const SampledSpectrum& radiance, const SampledWavelengths& lambda);

    // Averages over the samples each pixel received.
    std::vector<float> xyz() const;             // interleaved, width*height*3
    std::vector<float> alpha() const;
    std::vector<float> depth() const;
    std::vector<float> normal(int axis) const;
    std::vector<float> object() const;
    std::vector<float> doppler() const;
    std::vector<float> time() const;
    std::vector<float> spectral(int bin) const;  // bin average, W·m⁻²·sr⁻¹·nm⁻¹

private:
    struct Pixel {
        double X = 0, Y = 0, Z = 0;
        unsigned samples = 0, hits = 0;
        double depth = 0, doppler = 0, time = 0;
        Vec3 normal;
        int object = -1;
    };
    template <class F>
    std::vector<float> channel(F f) const;

    int width_, height_;
    AovSet aovs_;
    SpectralBins bins_;
    std::vector<Pixel> pixels_;
    std::vector<double> spectral_;  // per pixel, bins_.count() sums of L/pdf
};

}  // namespace terrell
