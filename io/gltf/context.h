// What the loader's stages share: the parsed model, the options, where messages go, the
// extras parser and the SceneDesc being filled.
//
// The stages (materials.h, scene_walk.h) are free functions over this struct rather than
// methods of one Loader class: each stage's header then says what it reads and writes, and
// state that belongs to one stage (the texture map of the materials, the vertex total of the
// node walk) stays inside that stage's file instead of being a member every stage could touch.
#pragma once
#include <tiny_gltf.h>

#include "core/scene_desc.h"
#include "io/extras.h"
#include "io/messages.h"
#include "io/scene_nodes.h"

namespace terrell::gltf {

struct LoadContext {
    const tinygltf::Model& model;
    const LoadOptions& options;
    const Diagnostics& diag;  // "FILE: JSON.path: value: reason"; warnings to out.warnings
    ExtrasParser& extras;     // spectra, numbers and velocities (extras and extensions)
    SceneDesc& out;
    SceneNodes& nodes;        // the node tree, for velocities changed after loading
};

}  // namespace terrell::gltf
