#include "core/material.h"

#include "core/texture.h"
#include "spectral/photometry.h"
#include "spectral/rgb_sampled.h"

namespace terrell {

namespace {
const TextureDesc* pick(const TextureRef& ref, const std::vector<TextureDesc>& textures) {
    return ref.texture >= 0 && ref.texture < int(textures.size()) ? &textures[ref.texture]
                                                                   : nullptr;
}
}  // namespace

Material::Material(const MaterialDesc& desc, const std::vector<TextureDesc>& colourTextures,
                   const std::vector<TextureDesc>& dataTextures)
    : desc_(desc) {
    baseColorTex_ = pick(desc.baseColorTexture, colourTextures);
    emissiveTex_ = pick(desc.emissiveTexture, colourTextures);
    metallicRoughnessTex_ = pick(desc.metallicRoughnessTexture, dataTextures);
    normalTex_ = pick(desc.normalTexture, dataTextures);
    albedoSpectrum_ = desc.hasSpectralReflectance
                          ? desc.reflectance
                          : Spectrum::rgbReflectance(desc.baseColor[0], desc.baseColor[1],
                                                     desc.baseColor[2]);
    emissive_ = desc.isEmissive();
    if (desc.hasSpectralEmission) {
        emissionSpectrum_ = desc.emission;
    } else if (emissive_) {
        // glTF emission is photometric: emissiveFactor × emissiveStrength in cd/m² (the factor's
        // luminance times the strength, physics.md 9), upsampled as an illuminant.
        emissionSpectrum_ = Spectrum::rgbIlluminant(desc.emissiveFactor[0], desc.emissiveFactor[1],
                                                    desc.emissiveFactor[2])
                                .scaled(desc.emissiveStrength / luminancePerY());
        emissionSpectrum_.setName("material '" + desc.name + "' emission");
    }
    emittedLuminance_ = emissive_ ? emissionSpectrum_.luminance() : 0.0;
    if (desc.hasSpecular) {
        // KHR_materials_specular: F0 = min(F0(ior) · specularColor, 1) · specular per channel,
        // a reflectance in [0, 1] upsampled like a base colour (the IOR at 550 nm if dispersive).
        const double r = (desc.ior(550.0) - 1) / (desc.ior(550.0) + 1);
        double f0[3];
        for (int c = 0; c < 3; ++c) f0[c] = std::min(r * r * desc.specularColor[c], 1.0) * desc.specular;
        specularF0_ = Spectrum::rgbReflectance(f0[0], f0[1], f0[2]);
    }
    bool refracts = desc.bsdf == BsdfKind::Glass ||
                    (desc.bsdf == BsdfKind::Gltf && desc.transmission > 0);
    dispersive_ = refracts && !desc.ior.isConstant();
}

SampledSpectrum Material::albedo(const Vec2& uv, const SampledWavelengths& l) const {
    if (baseColorTex_ && !desc_.hasSpectralReflectance) {
        auto t = sampleTexture(*baseColorTex_, desc_.baseColorTexture.transformed(uv));
        return sampleRgbReflectance(t[0] * desc_.baseColor[0], t[1] * desc_.baseColor[1],
                                    t[2] * desc_.baseColor[2], l);
    }
    return albedoSpectrum_.sample(l);
}

Vec3 Material::shadingNormal(const ShadingGeometry& g) const {
    if (!normalTex_ || lengthSquared(g.dpdu) == 0) return g.ns;
    const TextureRef& ref = desc_.normalTexture;
    auto t = sampleTexture(*normalTex_, ref.transformed(g.uv));
    Vec3 n = g.ns;
    Vec3 tangent = g.dpdu - n * dot(n, g.dpdu);
    if (lengthSquared(tangent) == 0) return n;
    tangent = normalize(tangent);
    Vec3 bitangent = cross(n, tangent) * g.bitangentSign;
    // The map's tangent frame is that of the transformed coordinates uv' = L uv + offset:
    // ∂p/∂u' and ∂p/∂v' are the columns of (∂p/∂u, ∂p/∂v) L⁻¹ (a rotated or mirrored map turns
    // its frame with it).
    const double* L = ref.uvMatrix;
    if (!(L[0] == 1 && L[1] == 0 && L[3] == 0 && L[4] == 1)) {
        const double det = L[0] * L[4] - L[1] * L[3];
        if (det == 0) return n;
        const Vec3 tu = tangent * (L[4] / det) + bitangent * (-L[3] / det);
        const Vec3 tv = tangent * (-L[1] / det) + bitangent * (L[0] / det);
        tangent = normalize(tu);
        bitangent = normalize(tv);
    }
    double s = desc_.normalScale;
    Vec3 m = tangent * ((2 * t[0] - 1) * s) + bitangent * ((2 * t[1] - 1) * s) + n * (2 * t[2] - 1);
    if (lengthSquared(m) == 0) return n;
    m = normalize(m);
    // Never let the map turn the shading normal to the other side of the surface.
    return dot(m, g.ng) > 0 ? m : n;
}

Bsdf Material::bsdf(const ShadingGeometry& g, SampledWavelengths& restLambda,
                    SampledWavelengths& cameraLambda) const {
    if (dispersive_ && !restLambda.secondaryTerminated()) {
        restLambda.terminateSecondary();
        cameraLambda.terminateSecondary();
    }
    int n = restLambda.size();
    switch (desc_.bsdf) {
    case BsdfKind::Lambert: return Bsdf(LambertBsdf{albedo(g.uv, restLambda)});
    case BsdfKind::Mirror: return Bsdf(MirrorBsdf{albedo(g.uv, restLambda)});
    case BsdfKind::Glass: return Bsdf(DielectricBsdf{desc_.ior(restLambda[0]), n});
    case BsdfKind::Gltf: break;
    }
    double metallic = desc_.metallic, roughness = desc_.roughness;
    if (metallicRoughnessTex_) {
        auto t = sampleTexture(*metallicRoughnessTex_, desc_.metallicRoughnessTexture.transformed(g.uv));
        roughness *= t[1];
        metallic *= t[2];
    }
    double ior = desc_.ior(restLambda[0]);
    GltfPbrBsdf pbr{albedo(g.uv, restLambda), std::clamp(metallic, 0.0, 1.0), std::clamp(roughness, 0.0, 1.0),
                    ior, std::clamp(desc_.transmission, 0.0, 1.0)};
    if (desc_.energy == GltfEnergy::Specified) pbr.compensation = nullptr;
    if (desc_.hasSpecular) {
        pbr.hasSpecular = true;
        pbr.specularF0 = specularF0_.sample(restLambda);
        pbr.specularF90 = desc_.specular;
    }
    return Bsdf(pbr);
}

SampledSpectrum Material::emitted(const Vec2& uv, const SampledWavelengths& l) const {
    if (!emissive_) return SampledSpectrum(l.size(), 0.0);
    if (emissiveTex_ && !desc_.hasSpectralEmission) {
        // Each texel is its own RGB illuminant on the same D65 data: counted as the material's
        // emission (physics.md 7).
        emissionSpectrum_.countLookups(l);
        auto t = sampleTexture(*emissiveTex_, desc_.emissiveTexture.transformed(uv));
        return sampleRgbIlluminant(t[0] * desc_.emissiveFactor[0], t[1] * desc_.emissiveFactor[1],
                                   t[2] * desc_.emissiveFactor[2], l) *
               (desc_.emissiveStrength / luminancePerY());
    }
    return emissionSpectrum_.sample(l);
}

}  // namespace terrell
