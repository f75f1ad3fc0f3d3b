// SceneDesc: everything io/gltf_loader reads from a glTF file, flattened to world axes and
// free of tinygltf types. core/ builds the render-time Scene (Embree, lights) from it.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <limits>
#include <string>
#include <vector>

#include "core/vecmath.h"
#include "core/world_line.h"
#include "spectral/spectrum.h"

namespace terrell {

struct TextureDesc {
    std::string name;       // file name or "image N", for messages
    int width = 0, height = 0;
    int channels = 0;       // 1..4
    std::vector<float> texels;  // width*height*channels, as stored (sRGB decoding is the user's)
    bool wrapRepeatS = true, wrapRepeatT = true;   // glTF REPEAT (default) vs CLAMP_TO_EDGE
    bool mirrorS = false, mirrorT = false;         // MIRRORED_REPEAT
    bool nearest = false;   // magFilter NEAREST
};

struct TextureRef {
    int texture = -1;  // index into SceneDesc::textures, -1 = none
    int texCoord = 0;  // only TEXCOORD_0 is loaded; others are a warning
    // KHR_texture_transform: uv' = T(offset) R(rotation) S(scale) uv, the extension's matrix,
    // row-major 2 × 3 (identity without the extension).
    double uvMatrix[6] = {1, 0, 0, 0, 1, 0};
    Vec2 transformed(const Vec2& uv) const {
        return {uvMatrix[0] * uv.x + uvMatrix[1] * uv.y + uvMatrix[2],
                uvMatrix[3] * uv.x + uvMatrix[4] * uv.y + uvMatrix[5]};
    }
};

enum class BsdfKind { Gltf, Lambert, Mirror, Glass };
// The glTF model energy-conserving (physics.md 14) or as the glTF specification writes it.
enum class GltfEnergy { Conserving, Specified };

struct MaterialDesc {
    std::string name;
    BsdfKind bsdf = BsdfKind::Gltf;
    GltfEnergy energy = GltfEnergy::Conserving;  // extras.terrell.energy, for BsdfKind::Gltf

    // Spectral albedo from extras.terrell.reflectance; when set it replaces baseColor.
    bool hasSpectralReflectance = false;
    Spectrum reflectance;
    double baseColor[4] = {1, 1, 1, 1};   // linear Rec.709 + alpha (glTF baseColorFactor)
    TextureRef baseColorTexture;          // sRGB-encoded

    double metallic = 1.0, roughness = 1.0;  // glTF defaults
    TextureRef metallicRoughnessTexture;     // B = metallic, G = roughness (linear)

    // Emission: extras.terrell.emission (rest-frame spectral radiance) when set, otherwise
    // emissiveFactor × KHR_materials_emissive_strength upsampled as an illuminant.
    bool hasSpectralEmission = false;
    Spectrum emission;
    double emissiveFactor[3] = {0, 0, 0};
    double emissiveStrength = 1.0;
    TextureRef emissiveTexture;           // sRGB-encoded

    Spectrum ior = Spectrum::constant(1.5);  // glass (default BK7) or KHR_materials_ior
    double transmission = 0.0;            // KHR_materials_transmission factor
    // KHR_materials_specular: specularFactor and specularColorFactor (linear Rec.709, may
    // exceed 1); hasSpecular false: the extension's defaults, F0 from the IOR alone.
    bool hasSpecular = false;
    double specular = 1.0;
    double specularColor[3] = {1, 1, 1};
    TextureRef normalTexture;
    double normalScale = 1.0;
    bool doubleSided = false;

    bool isEmissive() const;
};

// One glTF primitive (mode TRIANGLES) under one node, in world axes: the node's world matrix
// applied, so positions are the rest-frame shape placed at its pivot event (physics.md 2).
// What a moving body's authored translation means (physics.md 2): its pivot at world time 0
// (t0), or where the camera sees the pivot at the camera time (apparent).
enum class Anchor { T0, Apparent };

struct MeshDesc {
    int node = -1;            // glTF node index (the `object` AOV)
    std::string nodeName;
    int material = -1;        // into SceneDesc::materials; -1 = glTF default material
    Vec3 velocity;            // β in world axes, |β| < 1 (inherited or from --velocity)
    Vec3 pivot;               // world translation of the node that sets the velocity (the body's pivot)
    // The world times [windowBegin, windowEnd) at which the body moves so: one piece of its
    // world line (physics.md 13); always, for uniform motion.
    double windowBegin = -std::numeric_limits<double>::infinity();
    double windowEnd = std::numeric_limits<double>::infinity();
    // The body's world line when an animation moves it (physics.md 13): expandWorldLines makes
    // one mesh of each piece. Null for uniform motion (velocity, pivot).
    std::shared_ptr<const WorldLine> worldLine;
    Anchor anchor = Anchor::T0;  // what `pivot` means until resolveApparentAnchors
    std::vector<float> positions;   // xyz per vertex, world axes
    std::vector<float> normals;     // xyz per vertex, or empty (flat shading)
    std::vector<float> tangents;    // xyzw per vertex, or empty
    std::vector<float> uvs;         // uv per vertex (TEXCOORD_0), or empty
    std::vector<uint32_t> indices;  // 3 per triangle
};

enum class LightKind { Point, Spot, Directional };

// KHR_lights_punctual, at rest in the world frame (a light under a moving node is an error).
struct LightDesc {
    std::string name;
    int node = -1;
    LightKind kind = LightKind::Point;
    Vec3 position;            // world
    Vec3 direction{0, 0, -1};  // world, the direction light travels (node's -Z)
    // Intensity W·sr⁻¹·nm⁻¹ (point, spot) or irradiance W·m⁻²·nm⁻¹ (directional):
    // extras.terrell.spectrum, else color × intensity upsampled as an illuminant.
    Spectrum spectrum;
    double innerConeAngle = 0.0, outerConeAngle = kPi / 4;  // spot, radians
    double range = 0.0;       // 0 = infinite
};

// The camera's own frame is its rest frame (physics.md 10): the orientation, field of view and
// image are the camera's, and it moves through the world (the scene's frame) at `velocity`.
// A star of extras.terrell.stars (scene-format.md 3, physics.md 10.4): a point source at
// infinity at rest in the world frame, a blackbody of `temperature` whose spectral irradiance on
// a surface facing it is irradianceV · B(λ, T) / B(545 nm, T).
struct StarDesc {
    Vec3 direction;          // unit, world axes, from the scene towards the star
    double irradianceV = 0;  // W·m⁻²·nm⁻¹ at λ_V = 545 nm, the list's scale included
    double temperature = 0;  // K
};

struct CameraDesc {
    std::string name;         // node name (falls back to the camera's own name)
    int node = -1;
    // World position at world time 0 (anchor t0), or at the exposure (apparent) until
    // resolveApparentAnchors; its world line is position + velocity t.
    Vec3 position;
    Vec3 velocity;            // β_c in world axes, |β_c| < 1 (extras.velocity, inherited, or
                              // --camera-velocity)
    Anchor anchor = Anchor::T0;
    Vec3 translation;         // the node's world translation, as authored
    // An animated camera (physics.md 13): the world line of the body it rides and its offset
    // from that body's pivot; atTime(t) is the uniform motion of the piece that holds t.
    std::shared_ptr<const WorldLine> worldLine;
    Vec3 offset;
    CameraDesc atTime(double t) const;
    bool moving() const { return velocity.x != 0 || velocity.y != 0 || velocity.z != 0; }
    // Where the camera is at world time t (its anchor resolved).
    Vec3 positionAt(double t) const { return moving() ? position + velocity * t : position; }
    Vec3 right{1, 0, 0}, up{0, 1, 0}, forward{0, 0, -1};  // orthonormal, from the node matrix
    bool perspective = true;
    double yfov = 0.8;        // radians
    double aspectRatio = 0;   // 0 = take it from the image size
    double xmag = 1, ymag = 1;  // orthographic half extents
};

// An equirectangular (latitude-longitude) sky map, extras.terrell.environment {"image": ...}
// (scene-format.md 3): at rest in the world frame, texel × scale the radiance of the RGB
// illuminant rule. Row 0 is the top of the image, around +Y; core/environment.h maps it.
struct EnvironmentMapDesc {
    std::string name;         // its JSON path, for the spectral lookup report
    int width = 0, height = 0;
    // width*height*3, linear Rec.709, finite and >= 0, top row first; shared by the copies of a
    // SceneDesc (a study or the Python module copies it for every render).
    std::shared_ptr<const std::vector<float>> rgb;
    double scale = 1.0;
    double rotationDegrees = 0.0;  // about world +Y, right-handed (90: the centre to -Z)
};

struct SceneDesc {
    std::string path;         // the file loaded, for messages
    std::string contentHash;  // digest of every byte the scene was read from (io/content_hash.h)
    std::vector<MeshDesc> meshes;
    std::vector<MaterialDesc> materials;
    std::vector<TextureDesc> textures;
    std::vector<LightDesc> lights;
    std::vector<StarDesc> stars;  // extras.terrell.stars: seen directly, they light nothing
    std::vector<CameraDesc> cameras;
    bool hasEnvironment = false;
    Spectrum environment;     // uniform sky radiance, world frame (unless a map is given)
    EnvironmentMapDesc environmentMap;  // width 0: none; else the sky (hasEnvironment true)
    std::string defaultCamera;  // scenes[i].extras.terrell.camera
    std::vector<std::string> warnings;  // unknown keys, ignored features
};

// Moves body m, rest shape unchanged, so that its pivot is at `pivot`: every position shifts by
// pivot − m.pivot.
void moveBody(MeshDesc& m, const Vec3& pivot);

// Each mesh with a world line becomes one mesh per piece (physics.md 13): the rest shape moved
// to the piece's pivot at t = 0, its velocity and window; meshes without one are kept as they
// are, in order.
void expandWorldLines(SceneDesc& scene);

// Resolves the anchors at the exposure, world time t_c: a camera anchored "apparent" was
// authored where it is at t_c, so its position at t = 0 is q − β_c t_c; then every body anchored
// "apparent" moves so that the camera, at c = camera.positionAt(t_c), sees its pivot where it
// was authored: p0 = q − β (t_c − |q − c|) (physics.md 2). Every anchor then means t = 0.
void resolveApparentAnchors(SceneDesc& scene, CameraDesc& camera, double cameraTime);

// The camera moving at β of its own (--camera-velocity): its own pivot, whatever body it rode.
void setCameraVelocity(CameraDesc& camera, const Vec3& beta);

struct LoadOptions {
    // --velocity NAME=bx,by,bz: sets node NAME and the children that inherit from it.
    std::map<std::string, Vec3> velocityOverrides;
    bool allowExternalFiles = false;  // buffer/image URIs outside the scene's folder
};

}  // namespace terrell
