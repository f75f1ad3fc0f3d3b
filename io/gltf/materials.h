// glTF materials and the textures they use -> SceneDesc::materials and ::textures: the
// metallic-roughness model, KHR_materials_emissive_strength / _ior / _transmission, and
// extras.terrell (bsdf, reflectance, emission, ior) (docs/scene-format.md 2-3).
#pragma once
#include "io/gltf/context.h"

namespace terrell::gltf {

// Every material of the model, in order; a texture used by several materials is decoded once.
void loadMaterials(LoadContext& cx);

}  // namespace terrell::gltf
