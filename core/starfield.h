// The stars of a scene as one frame's camera sees them (physics.md 10.4): point sources at
// infinity at rest in the world frame, each seen in the one pixel its aberrated direction falls
// in, Doppler-shifted and beamed, unless the scene occludes it along the camera's light cone.
//
// What a star gives a pixel depends on the frame alone (the exposure event, the camera's
// velocity), not on the sample: it is worked out once per frame, and every camera sample of
// that pixel then adds the star's radiance-equivalent E_camera(λ) / Ω_pixel at its own
// wavelengths, before XYZ. Each sample stays a function of (seed, pixel, index): sample ranges,
// tiles, thread counts and resumed renders give the image bit for bit.
#pragma once
#include <vector>

#include "core/camera.h"
#include "core/film.h"
#include "core/scene_desc.h"
#include "spectral/sampled_spectrum.h"
#include "spectral/spectrum.h"
#include "spectral/wavelengths.h"

namespace terrell {

class DopplerRule;
class VisibilityStrategy;

class Starfield {
public:
    Starfield() = default;
    // The stars of `stars` that `camera` (perspective; an orthographic camera sees none) sees
    // in the film pixels `bounds` of the image at its exposure: one occlusion query each, from
    // the exposure event along the star's world look direction. `doppler` is the model's rule:
    // `none` keeps the stars' spectra and radiance (aberration alone).
    Starfield(const std::vector<StarDesc>& stars, const Camera& camera,
              const VisibilityStrategy& visibility, const DopplerRule& doppler,
              const PixelBounds& bounds);

    // A star in a pixel: its camera-frame spectral radiance-equivalent over the pixel at the
    // camera's λ is factor · irradiance(λ_world), λ_world = inSource(λ, toCamera) = ρ λ.
    struct Seen {
        int pixel = 0;            // film pixel index y · width + x
        double doppler = 1;       // the ρ = ν_camera / ν_world the rule applies (D, or 1)
        FrameChange toCamera;     // its light, world → camera, as the rule applies it
        Spectrum irradiance;      // world spectral irradiance, W·m⁻²·nm⁻¹ (a blackbody)
        double factor = 0;        // ρ⁵ (radiance) / D² (solid angle) / Ω_pixel, sr⁻¹
    };
    const std::vector<Seen>& seen() const { return seen_; }  // sorted by pixel
    bool empty() const { return seen_.empty(); }

    // Adds to L (camera-frame spectral radiance at the camera's wavelengths) the stars of film
    // pixel (x, y).
    void addRadiance(int x, int y, const SampledWavelengths& lambda, SampledSpectrum& L) const;

private:
    std::vector<Seen> seen_;
    int width_ = 0;
};

}  // namespace terrell
