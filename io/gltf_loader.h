#pragma once
#include <string>

#include "core/scene_desc.h"
#include "io/scene_nodes.h"

namespace terrell {

// Reads a .gltf or .glb with every key of scene-format.md. Throws InputError with one line
// "FILE: JSON.path: value: reason" for any malformed input; unknown extras keys are warnings.
SceneDesc loadGltf(const std::string& path, const LoadOptions& options = {});
// The same, and the node tree, for changing velocities later (io/scene_nodes.h).
SceneDesc loadGltf(const std::string& path, const LoadOptions& options, SceneNodes* nodes);

}  // namespace terrell
