// Materials at render time: what they count and evaluate beyond their BSDFs.
#include <gtest/gtest.h>

#include "core/material.h"
#include "core/rest_frame_hit.h"
#include "core/scene.h"

using namespace terrell;

// A textured RGB emission is an RGB illuminant per texel on CIE D65's data (300–830 nm): its
// lookups outside that range are counted as the material's emission, like an untextured one
// (physics.md 7: every table's extrapolation is reported).
TEST(Material, TexturedEmissionCountsLookupsOutsideItsData) {
    TextureDesc tex;
    tex.name = "glow.png";
    tex.width = tex.height = 1;
    tex.channels = 3;
    tex.texels = {0.5f, 0.8f, 1.0f};
    MaterialDesc d;
    d.name = "glow";
    d.emissiveFactor[0] = d.emissiveFactor[1] = d.emissiveFactor[2] = 1.0;
    d.emissiveTexture.texture = 0;
    const std::vector<TextureDesc> colour = {tex}, data = {tex};  // must outlive the material
    Material m(d, colour, data);
    ASSERT_TRUE(m.isEmissive());
    for (double nm : {290.0, 500.0, 850.0}) {
        SampledWavelengths one = SampledWavelengths::sampleUniform(0.0, 1, nm, nm + 1);
        m.emitted({0.5, 0.5}, one);
    }
    bool found = false;
    for (const SpectrumLookupStats& s : allSpectrumLookupStats())
        if (s.name == "material 'glow' emission") {
            found = true;
            EXPECT_EQ(s.lookups, 3u);
            EXPECT_EQ(s.outside, 2u);
        }
    EXPECT_TRUE(found);
}

namespace {

// A unit quad z = 0 facing +z with uvs mapping the image upright (glTF: v runs down the image)
// or mirrored left-right, a uniform normal map that tilts the normal towards the image's top,
// with or without a TANGENT attribute. The shading normal at the centre.
Vec3 mappedNormal(bool mirrored, bool tangents, double rotation = 0) {
    TextureDesc tex;
    tex.name = "tilt.png";
    tex.width = tex.height = 1;
    tex.channels = 3;
    tex.texels = {0.5f, 0.75f, 1.0f};  // tangent space (0, 0.5, 1): towards +bitangent
    SceneDesc d;
    d.textures.push_back(tex);
    MaterialDesc m;
    m.bsdf = BsdfKind::Lambert;
    m.normalTexture.texture = 0;
    const double c = std::cos(rotation), sn = std::sin(rotation);  // KHR_texture_transform's R
    const double L[6] = {c, sn, 0, -sn, c, 0};
    std::copy(L, L + 6, m.normalTexture.uvMatrix);
    d.materials.push_back(m);
    MeshDesc q;
    q.material = 0;
    q.positions = {0, 1, 0, 0, 0, 0, 1, 0, 0, 1, 1, 0};  // top-left, bottom-left, bottom-right, top-right
    q.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    q.uvs = mirrored ? std::vector<float>{1, 0, 1, 1, 0, 1, 0, 0} : std::vector<float>{0, 0, 0, 1, 1, 1, 1, 0};
    if (tangents) {  // MikkTSpace: dp/du and the handedness that keeps the bitangent image-up
        float tx = mirrored ? -1 : 1, w = mirrored ? -1 : 1;
        q.tangents = {tx, 0, 0, w, tx, 0, 0, w, tx, 0, 0, w, tx, 0, 0, w};
    }
    q.indices = {0, 1, 2, 0, 2, 3};
    d.meshes.push_back(q);
    Scene scene(std::move(d));
    return restGeometry(scene, scene.meshes()[0], 0, 0.5, 0.25).ns;
}

}  // namespace

// glTF's bitangent is cross(normal, tangent) · w: on mirrored uvs the handedness flips, so a
// normal map that tilts towards the top of its image tilts the surface up (+y) either way, with
// tangents from the file or from the uvs.
TEST(Material, NormalMapsKeepTheirHandednessOnMirroredUvs) {
    for (bool tangents : {false, true})
        for (bool mirrored : {false, true}) {
            Vec3 n = mappedNormal(mirrored, tangents);
            EXPECT_GT(n.y, 0.3) << "mirrored " << mirrored << " tangents " << tangents;
            EXPECT_NEAR(n.x, 0, 1e-6);
        }
}

// KHR_texture_transform rotates the map's tangent frame with its coordinates: rotated by π/2,
// u' = v and v' = −u (the extension's matrix), so "towards +v'" — the map's tilt — is towards
// −u, i.e. −x on the upright quad (by hand from the spec's matrix).
TEST(Material, RotatedNormalMapTurnsItsTangentFrame) {
    Vec3 n = mappedNormal(false, false, kPi / 2);
    EXPECT_LT(n.x, -0.3);
    EXPECT_NEAR(n.y, 0, 1e-6);
}

// The transform moves where a texture is read: a 2 × 1 emission texture, red | green, read at
// u = 0.25 glows red, and with offset 0.5 the texel at u = 0.75, green.
TEST(Material, TextureTransformOffsetsTheLookup) {
    TextureDesc tex;
    tex.name = "halves.png";
    tex.width = 2;
    tex.height = 1;
    tex.channels = 3;
    tex.nearest = true;
    tex.texels = {1, 0, 0, 0, 1, 0};
    const std::vector<TextureDesc> colour = {tex}, data = {tex};  // must outlive the materials
    MaterialDesc plain;
    plain.emissiveFactor[0] = plain.emissiveFactor[1] = plain.emissiveFactor[2] = 1.0;
    plain.emissiveTexture.texture = 0;
    MaterialDesc shifted = plain;
    shifted.emissiveTexture.uvMatrix[2] = 0.5;
    Material a(plain, colour, data), b(shifted, colour, data);
    SampledWavelengths red = SampledWavelengths::sampleUniform(0.0, 1, 650, 651);
    SampledWavelengths green = SampledWavelengths::sampleUniform(0.0, 1, 530, 531);
    const Vec2 uv{0.25, 0.5};
    EXPECT_GT(a.emitted(uv, red)[0], 5 * a.emitted(uv, green)[0]);
    EXPECT_GT(b.emitted(uv, green)[0], 5 * b.emitted(uv, red)[0]);
}

// KHR_materials_specular, by hand from the extension: a dielectric's F0 is
// min(F0(ior) · specularColor, 1) · specular and its F90 is specular. specular 0 leaves the bare
// Lambertian base (f = ρ/π in every direction, the specular lobe gone); specularColor 0.5 at
// ior 1.5 halves F0 to 0.02, seen as F = F0 at normal incidence in a smooth material's
// reflected peak — compared against the same material without the extension (F0 = 0.04).
TEST(Material, SpecularExtensionScalesTheDielectricFresnel) {
    const std::vector<TextureDesc> none;
    SampledWavelengths l = SampledWavelengths::sampleUniform(0.3, 4, 400, 700);
    ShadingGeometry g;
    g.ng = g.ns = {0, 0, 1};
    MaterialDesc base;
    base.metallic = 0;
    base.roughness = 0.5;
    base.baseColor[0] = base.baseColor[1] = base.baseColor[2] = 0.5;  // a grey: constant spectrum
    MaterialDesc off = base;
    off.hasSpecular = true;
    off.specular = 0;
    Material noSpecular(off, none, none);
    SampledWavelengths rest = l, camera = l;
    Bsdf b = noSpecular.bsdf(g, rest, camera);
    for (double theta : {0.1, 0.7, 1.3}) {
        SampledSpectrum f = b.f({0, 0, 1}, {std::sin(theta), 0, std::cos(theta)});
        EXPECT_NEAR(f[0], 0.5 / kPi, 1e-6 * 0.5 / kPi) << theta;  // a float spectrum
    }
    MaterialDesc smooth = base;
    smooth.roughness = 0.05;
    smooth.baseColor[0] = smooth.baseColor[1] = smooth.baseColor[2] = 0;  // specular alone
    MaterialDesc half = smooth;
    half.hasSpecular = true;
    half.specularColor[0] = half.specularColor[1] = half.specularColor[2] = 0.5;
    Material plain(smooth, none, none), halved(half, none, none);
    const Vec3 n{0, 0, 1};
    rest = l, camera = l;
    const double f0 = plain.bsdf(g, rest, camera).f(n, n)[0];
    rest = l, camera = l;
    const double fHalf = halved.bsdf(g, rest, camera).f(n, n)[0];
    EXPECT_NEAR(fHalf / f0, 0.02 / 0.04, 1e-6);
}

// extras.terrell.energy reaches the BSDF: a white rough dielectric material is the glTF model
// with its albedo table by default and without it when "specified" (physics.md 14), the same f
// as the lobes built by hand — which differ by a few per cent at a grazing view.
TEST(Material, EnergyFormReachesTheBsdf) {
    MaterialDesc d;
    d.hasSpectralReflectance = true;
    d.reflectance = Spectrum::constant(1.0);
    d.metallic = 0;
    d.roughness = 0.5;
    MaterialDesc s = d;
    s.energy = GltfEnergy::Specified;
    const std::vector<TextureDesc> none;  // must outlive the materials
    const Material conserving(d, none, none), specified(s, none, none);
    GltfPbrBsdf byHand{SampledSpectrum(4, 1.0), 0, 0.5, 1.5, 0};
    GltfPbrBsdf byHandSpecified = byHand;
    byHandSpecified.compensation = nullptr;
    const ShadingGeometry g{{0, 0, 1}, {0, 0, 1}, {1, 0, 0}, 1, {0.5, 0.5}};
    const Vec3 wo(std::sin(1.4), 0, std::cos(1.4)), wi(-0.3, 0.2, std::sqrt(1 - 0.13));
    for (const auto& [m, b] : {std::pair{&conserving, &byHand}, std::pair{&specified, &byHandSpecified}}) {
        SampledWavelengths rest = SampledWavelengths::sampleUniform(0.3, 4, 400, 700), camera = rest;
        EXPECT_NEAR(m->bsdf(g, rest, camera).f(wo, wi)[0], b->f(wo, wi)[0], 1e-6);
    }
    EXPECT_GT(std::abs(byHand.f(wo, wi)[0] / byHandSpecified.f(wo, wi)[0] - 1), 0.02);
}
