// The node hierarchy -> SceneDesc::meshes, ::lights, ::cameras: world matrices, velocities
// (extras.velocity and --velocity, inherited by children) with the pivot of the node that sets
// them, so a multi-node body stays rigid (physics.md 2); and the scene's extras.terrell
// (environment, default camera).
#pragma once
#include "io/gltf/context.h"

namespace terrell::gltf {

// --velocity NAME=beta: finite, |beta| < 1, and NAME names at least one node.
void checkVelocityOverrides(const LoadContext& cx);

// Walks the default scene (or, without scenes, every root node) depth first, in the file's
// order.
void walkScene(LoadContext& cx);

}  // namespace terrell::gltf
