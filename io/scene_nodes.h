// The node tree of a loaded scene as far as motion needs it, so that a node's velocity can be
// changed after loading without reading the file again (the Python module's
// Scene.set_velocity): docs/scene-format.md 5's rules for bodies, pivots and anchors, in the
// one place the loader's walk applies them too.
#pragma once
#include <memory>
#include <map>
#include <string>
#include <vector>

#include "core/scene_desc.h"

namespace terrell {

class Diagnostics;

constexpr int kAnchorUnset = -1;  // a node without extras.anchor: its body's, or the scene's

// The body a node belongs to, as it hands it down to the children that inherit its velocity.
struct NodeMotion {
    Vec3 velocity;
    Vec3 pivot;                 // world translation of the body's root (physics.md 2)
    int anchor = kAnchorUnset;  // Anchor of the body's root
    // The body's root's world line when an animation moves it (physics.md 13); velocity is
    // then zero and pivot the root's authored translation, which its rest shape is about.
    std::shared_ptr<const WorldLine> worldLine;
};

// A node's motion from its parent's: a node that sets a velocity (ownVelocity not null), or is
// at rest, roots a body of its own — pivot at its translation, its own anchor — and any other
// inherits its parent's body. *anchorIgnored: it states an anchor that is not its body's.
// A node with a world line of its own (ownWorldLine not null) roots a body as one with a velocity.
NodeMotion nodeMotion(const NodeMotion& parent, const Vec3* ownVelocity, int ownAnchor,
                      const Vec3& translation, bool* anchorIgnored,
                      std::shared_ptr<const WorldLine> ownWorldLine = nullptr);

// A camera on node `translation` whose body is `motion` (physics.md 10): it moves with the body,
// and its position at world time 0 is the body's pivot plus its rest-frame offset r from it,
// contracted (r⊥ + r∥/γ); a camera that sets its own velocity is its own pivot. Its anchor is
// its body's, or the scene's. Returns false for a camera riding a body anchored "apparent"
// (whose pivot is placed by what this camera sees, which moves the camera): the caller's error.
bool placeCamera(CameraDesc& camera, const NodeMotion& motion, const Vec3& translation,
                 Anchor sceneAnchor);
std::string cameraOnApparentBodyMessage();

struct SceneNode {
    std::string name;
    int parent = -1;             // glTF index; -1 for a root of the scene
    Vec3 translation;            // world
    bool setsVelocity = false;   // extras.velocity in the file
    Vec3 velocity;               // that velocity
    int anchor = kAnchorUnset;   // its own extras.anchor
};

struct SceneNodes {
    std::vector<std::string> names;  // every node of the file, by glTF index ("" unnamed)
    std::vector<int> order;          // the nodes of the scene as the walk met them, parents first
    std::map<int, SceneNode> nodes;  // by glTF index, those in `order`
    Anchor sceneAnchor = Anchor::T0;
    // Per SceneDesc::lights: the JSON path of its node's extension and the light's label, for
    // the message that refuses a punctual light under a moving node.
    std::vector<std::string> lightPaths, lightLabels;
    std::vector<std::string> cameraPaths;  // per SceneDesc::cameras: its node's JSON path
};

// "light 0(Bulb) under a node moving with [0.5,0,0]: ...": punctual lights are at rest.
std::string movingLightMessage(const std::string& lightLabel, const Vec3& velocity);

// --velocity NAME=beta on a file with these node names: finite, |beta| < 1, NAME names a node;
// Diagnostics' InputError ("FILE: --velocity NAME: ...") otherwise.
void checkVelocityOverride(const Diagnostics& diag, const std::string& name, const Vec3& beta,
                           const std::vector<std::string>& names);

// Every mesh's and camera's velocity, pivot and anchor from the file's velocities and `overrides`, exactly
// as loadGltf with LoadOptions::velocityOverrides = overrides gives them. `desc` is unchanged
// when it throws the loader's InputError (a punctual light under a moving node).
void applyVelocities(SceneDesc& desc, const SceneNodes& nodes,
                     const std::map<std::string, Vec3>& overrides);

}  // namespace terrell
