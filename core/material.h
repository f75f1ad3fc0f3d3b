// A material at render time: turns a rest-frame hit and the path's rest-frame wavelengths into
// a Bsdf and an emitted radiance (physics.md 4.4 steps 2 and 4). RGB inputs (factors and
// textures) become spectra by the sigmoid upsampling of spectral/.
#pragma once
#include <vector>

#include "core/bsdf/bsdf.h"
#include "core/scene_desc.h"
#include "spectral/spectrum.h"

namespace terrell {

struct ShadingGeometry {
    Vec3 ng;      // geometric normal (winding order), unit
    Vec3 ns;      // interpolated shading normal, unit, same side as ng
    Vec3 dpdu;    // tangent along increasing u (for normal maps), may be zero
    // glTF's handedness of the tangent frame, bitangent = cross(ns, tangent) · sign: the
    // TANGENT attribute's w, or from the uv parametrisation when there is none (−1 where the
    // uvs are mirrored), so normal maps stay right on mirrored uvs.
    double bitangentSign = 1;
    Vec2 uv;
};

class Material {
public:
    // colourTextures: sRGB-decoded copies (for baseColor/emissive), dataTextures: as stored;
    // both are referenced, not copied (the scene owns them), and must outlive the material.
    Material(const MaterialDesc& desc, const std::vector<TextureDesc>& colourTextures,
             const std::vector<TextureDesc>& dataTextures);

    // May terminate the secondary wavelengths of both sets (dispersive glass).
    Bsdf bsdf(const ShadingGeometry& g, SampledWavelengths& restLambda,
              SampledWavelengths& cameraLambda) const;
    bool isEmissive() const { return emissive_; }
    bool emitsFromBack() const { return desc_.doubleSided; }
    // Rest-frame spectral radiance leaving the front face.
    SampledSpectrum emitted(const Vec2& uv, const SampledWavelengths& restLambda) const;
    // Rough luminance of the emission, for choosing lights by power.
    double emittedLuminance() const { return emittedLuminance_; }
    // The same for emission arriving Doppler-shifted by D = ν_received/ν_emitted: the
    // luminance of its spectrum at D λ (Spectrum::luminance), without the radiance factor.
    double emittedLuminance(double D) const { return emissive_ ? emissionSpectrum_.luminance(D) : 0.0; }
    // Shading normal after the normal map (tangent space per glTF), unit.
    Vec3 shadingNormal(const ShadingGeometry& g) const;
    const MaterialDesc& desc() const { return desc_; }

private:
    SampledSpectrum albedo(const Vec2& uv, const SampledWavelengths& l) const;

    MaterialDesc desc_;
    const TextureDesc* baseColorTex_ = nullptr;
    const TextureDesc* metallicRoughnessTex_ = nullptr;
    const TextureDesc* emissiveTex_ = nullptr;
    const TextureDesc* normalTex_ = nullptr;
    Spectrum albedoSpectrum_;    // untextured albedo (spectral or upsampled baseColorFactor)
    Spectrum emissionSpectrum_;  // untextured emission
    Spectrum specularF0_;        // KHR_materials_specular's dielectric F0
    bool emissive_ = false;
    bool dispersive_ = false;
    double emittedLuminance_ = 0;
};

}  // namespace terrell
