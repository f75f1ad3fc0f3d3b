// The sky: light from infinitely far away, at rest in the world frame (physics.md 1), either
// uniform (a spectrum, the same in every direction) or an equirectangular map (scene-format.md
// 3). Everything here is in the world frame: look directions (where on the sky a ray looks,
// the photon travelling along −look), wavelengths and solid-angle pdfs. The integrator turns
// them into a shading frame with core/lorentz.h.
//
// The map's lat-long convention, in glTF's Y-up world axes, before its rotation: texel column
// u ∈ [0, 1) and row v ∈ [0, 1] (v = 0 the image's top row) look along
//     θ = π v (from +Y), φ = 2π (u − ½),  d = (sin θ cos φ, cos θ, sin θ sin φ),
// so the image centre looks along +X, u grows towards +Z (the map seen unmirrored from
// inside) and the left and right edges meet at −X (Blender's convention for its World). A
// rotation α turns the map about +Y by the right-hand rule: d_world = R_y(α) d (α = 90° puts
// the centre at −Z, in front of a glTF camera that has not been turned).
// Lookups are bilinear between texel centres, wrapping in u and clamped in v. The map is
// importance-sampled by luminance: a piecewise-constant density over its texels, each weighted
// by the mean of its bilinear luminance over the texel and by sin θ at its centre (so every
// direction with light has a pdf > 0), p_Ω = p(u, v) / (2π² sin θ).
#pragma once
#include <memory>

#include "core/distribution.h"
#include "core/scene_desc.h"
#include "spectral/spectrum.h"

namespace terrell {

class Environment {
public:
    Environment() = default;  // no sky: black
    // The map when it has texels, else the uniform spectrum (SceneDesc's environment fields).
    Environment(bool hasEnvironment, const Spectrum& uniform, const EnvironmentMapDesc& map);

    bool isBlack() const { return black_; }
    // A map: sampled by sample() and pdf(). Otherwise uniform (or black).
    bool isMap() const { return map_ != nullptr; }

    // World-frame spectral radiance arriving from the world look direction `look` (unit), at
    // world wavelengths.
    SampledSpectrum radiance(const Vec3& look, const SampledWavelengths& lambda) const;

    // A map's importance sample for u ∈ [0, 1)²: a world look direction and its world-frame
    // solid-angle pdf (0: no sample, at a pole).
    struct Sample {
        Vec3 look;
        double pdf = 0;
    };
    Sample sample(const Vec2& u) const;
    // The map's world-frame solid-angle pdf of sampling `look`.
    double pdf(const Vec3& look) const;

    // The mean over the sphere of the radiance's luminance (∫ L ȳ / ∫ ȳ), for light selection
    // by power.
    double meanLuminance() const { return meanLuminance_; }

private:
    struct Map;
    Spectrum uniform_;
    std::shared_ptr<const Map> map_;
    bool black_ = true;
    double meanLuminance_ = 0;
};

}  // namespace terrell
