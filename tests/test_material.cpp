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
Vec3 mappedNormal(bool mirrored, bool tangents) {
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
