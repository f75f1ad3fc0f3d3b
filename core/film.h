// The image being made: per-pixel sums of the XYZ estimates (physics.md 8) and of the AOVs.
// Each pixel is only ever written by one thread at a time and passes are summed in order,
// so the result does not depend on the thread count.
#pragma once
#include <string>
#include <vector>

#include "core/integrator.h"
#include "core/replicates.h"
#include "spectral/cie.h"

namespace terrell {

struct AovSet {
    bool alpha = false, depth = false, normal = false, object = false, doppler = false,
         time = false, stderror = false;
    // "alpha,depth,normal,object,doppler,time,stderr"; throws InputError on an unknown name.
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

// The pixels of the full image a film covers, [x0, x1) × [y0, y1): the whole image, or a tile
// of it (--crop; a split render's part). Pixel (x, y) of the film is pixel (x0 + x, y0 + y) of
// the image: the camera and the sampler see the image's coordinates, so a tile holds exactly
// the samples the whole render gives those pixels.
struct PixelBounds {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    bool operator==(const PixelBounds& o) const {
        return x0 == o.x0 && y0 == o.y0 && x1 == o.x1 && y1 == o.y1;
    }
    // "X0,Y0,X1,Y1" with 0 <= X0 < X1 and 0 <= Y0 < Y1; InputError naming `option`.
    static PixelBounds parse(const std::string& option, const std::string& value);
    std::string text() const;  // "X0,Y0,X1,Y1"
};

class Film {
public:
    // A film of the image (imageWidth × imageHeight) over `bounds` (empty: the whole image).
    Film(int imageWidth, int imageHeight, AovSet aovs, SpectralBins bins = {}, PixelBounds bounds = {});

    // The film's own pixels: bounds().width() × bounds().height().
    int width() const { return width_; }
    int height() const { return height_; }
    int imageWidth() const { return imageWidth_; }
    int imageHeight() const { return imageHeight_; }
    const PixelBounds& bounds() const { return bounds_; }
    // The samples a pixel holds. A film holds samples [first, first + n) of its pixels, first the
    // start of the render's range: the renderer continues each pixel where its film stopped,
    // which is how an interrupted render is resumed exactly.
    unsigned samples(int x, int y) const { return pixels_[size_t(y) * width_ + x].samples; }
    unsigned minSamples() const;
    unsigned maxSamples() const;
    const AovSet& aovs() const { return aovs_; }
    const SpectralBins& bins() const { return bins_; }
    // Sample `sampleIndex` of pixel (x, y): its estimate goes to the pixel's sums and to those
    // of its replicate (core/replicates.h).
    void addSample(int x, int y, int sampleIndex, const XYZ& xyz, const FirstHit& first);
    // The spectral estimate of one sample (after addSample for the same sample): each
    // wavelength's L/pdf, averaged over the path's wavelengths as cie::toXYZ does, into its bin.
    void addSpectrum(int x, int y, int sampleIndex, const SampledSpectrum& radiance,
                     const SampledWavelengths& lambda);

    // Averages over the samples each pixel received.
    std::vector<float> xyz() const;             // interleaved, width*height*3
    std::vector<float> alpha() const;
    std::vector<float> depth() const;
    std::vector<float> normal(int axis) const;
    std::vector<float> object() const;
    std::vector<float> doppler() const;
    std::vector<float> time() const;
    std::vector<float> spectral(int bin) const;  // bin average, W·m⁻²·sr⁻¹·nm⁻¹

    // The error of a pixel's mean (docs/physics.md 12), from the spread of its replicates'
    // means: replicates = how many of them hold samples (an estimate needs two), covariance
    // the estimated covariance of the mean CIE XYZ (XX, YY, ZZ, XY, XZ, YZ). With replicates
    // of n_r samples and means m_r, m = Σ n_r m_r / n:
    //     Cov(m) ≈ n² / (n² − Σ n_r²) · Σ_r (n_r / n)² (m_r − m)(m_r − m)ᵀ,
    // unbiased for replicates of equal counts (the factor is then R'/(R' − 1)) whatever the
    // sampler's stratification, and for unequal counts (they differ by one at most) when a
    // replicate's variance is proportional to 1/n_r, as for independent samples.
    struct PixelError {
        XYZ mean;
        double covariance[6] = {0, 0, 0, 0, 0, 0};
        int replicates = 0;
        XYZ replicateMean[kReplicates];  // each replicate's mean (0 where it has no sample)
        unsigned replicateSamples[kReplicates] = {};
    };
    PixelError error(int x, int y) const;
    // Standard errors, NaN (unknown) where a pixel has fewer than two replicates: of the mean
    // CIE XYZ (axis 0–2) and of a spectral bin's average.
    std::vector<float> standardError(int axis) const;
    std::vector<float> spectralStandardError(int bin) const;
    // Per pixel: the samples it holds and how many of them hit something (AOVs average over
    // hits): with the averages above, a film's whole state (io/film_state.h).
    std::vector<float> sampleCounts() const;
    std::vector<float> hitCounts() const;

    // The film's state from its averages and counts (io/film_state.h reads them from an EXR):
    // each channel as the accessors above return it, sizes width × height (× 3 for xyz; empty
    // for AOVs the set does not hold).
    // replicateXyz[r] and replicateSpectral[r][bin] are replicate r's means, as
    // replicateXyz and replicateSpectral return them; firstSample the start of the samples each
    // pixel holds.
    struct State {
        std::vector<float> xyz, samples, hits, depth, normalX, normalY, normalZ, object, doppler, time;
        std::vector<std::vector<float>> replicateXyz;
        std::vector<std::vector<std::vector<float>>> replicateSpectral;
        int firstSample = 0;
    };
    void restore(const State& state);
    // Replicate r's means: CIE XYZ interleaved (width*height*3), or a spectral bin's average;
    // 0 where the replicate holds no sample.
    std::vector<float> replicateXyz(int replicate) const;
    std::vector<float> replicateSpectral(int replicate, int bin) const;

    // Adds `later`'s samples, whose indices follow this film's in every pixel (the next sample
    // range of a split render), or a tile within this film's bounds: sums add, and object.id
    // stays the first hit's. The films must have the same image size, AOVs and bins.
    void accumulate(const Film& later);

private:
    struct Pixel {
        double X = 0, Y = 0, Z = 0;
        unsigned samples = 0, hits = 0;
        double replicate[kReplicates][3] = {};  // each replicate's sums of X, Y, Z
        unsigned replicateSamples[kReplicates] = {};
        double depth = 0, doppler = 0, time = 0;
        Vec3 normal;
        int object = -1;
    };
    template <class F>
    std::vector<float> channel(F f) const;

    int imageWidth_, imageHeight_;
    PixelBounds bounds_;
    int width_, height_;
    AovSet aovs_;
    SpectralBins bins_;
    std::vector<Pixel> pixels_;
    // Per pixel and bin, kReplicates sums of L/pdf, one per replicate.
    std::vector<double> spectral_;
    double spectralSum(size_t pixel, int bin) const;
    double spectralStandardError(size_t pixel, int bin) const;
};

}  // namespace terrell
