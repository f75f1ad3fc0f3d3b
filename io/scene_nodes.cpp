#include "io/scene_nodes.h"

#include "core/lorentz.h"
#include "io/messages.h"

namespace terrell {

NodeMotion nodeMotion(const NodeMotion& parent, const Vec3* ownVelocity, int ownAnchor,
                      const Vec3& translation, bool* anchorIgnored,
                      std::shared_ptr<const WorldLine> ownWorldLine) {
    *anchorIgnored = false;
    NodeMotion m = parent;
    if (ownWorldLine) {
        m.velocity = Vec3();
        m.worldLine = std::move(ownWorldLine);
        m.pivot = translation;
        m.anchor = ownAnchor;
        return m;
    }
    if (ownVelocity) {
        m.velocity = *ownVelocity;
        m.worldLine.reset();
    }
    if (m.worldLine) return m;  // a child of an animated body: its pivot and world line
    if (ownVelocity || lengthSquared(m.velocity) == 0) {
        m.pivot = translation;
        m.anchor = ownAnchor;
    } else if (ownAnchor != kAnchorUnset) {
        *anchorIgnored = true;
    }
    return m;
}

bool placeCamera(CameraDesc& camera, const NodeMotion& motion, const Vec3& translation,
                 Anchor sceneAnchor) {
    camera.velocity = motion.velocity;
    camera.anchor = motion.anchor == kAnchorUnset ? sceneAnchor : Anchor(motion.anchor);
    const Vec3 r = translation - motion.pivot;
    if (r.x == 0 && r.y == 0 && r.z == 0) {
        camera.position = translation;
        return true;
    }
    const double b2 = dot(motion.velocity, motion.velocity);
    const Vec3 along = b2 > 0 ? motion.velocity * (dot(r, motion.velocity) / b2) : Vec3();
    camera.position = motion.pivot + (r - along) + along / Boost(motion.velocity).gamma();
    return camera.anchor != Anchor::Apparent || b2 == 0;
}

std::string cameraOnApparentBodyMessage() {
    return "a camera riding a body anchored \"apparent\": that body is placed by where this camera "
           "sees it, which moves the camera; anchor the body \"t0\", or give the camera its own "
           "extras.velocity";
}

std::string movingLightMessage(const std::string& lightLabel, const Vec3& velocity) {
    return "light " + lightLabel + " under a node moving with " + vecJson(velocity) +
           ": punctual lights are at rest in the world frame; use an emissive mesh instead (it "
           "may move)";
}

void checkVelocityOverride(const Diagnostics& diag, const std::string& name, const Vec3& b,
                           const std::vector<std::string>& names) {
    const std::string op = "--velocity " + name;
    if (!isFinite(b)) diag.fail(op, vecJson(b) + ": components must be finite");
    if (!(dot(b, b) < 1.0)) diag.fail(op, vecJson(b) + ": |beta| must be < 1");
    for (const auto& n : names)
        if (!name.empty() && n == name) return;
    std::string list;
    int listed = 0;
    for (const auto& n : names)
        if (!n.empty() && listed++ < 24) list += (list.empty() ? "" : ", ") + quoted(n);
    if (listed > 24) list += ", ...";
    diag.fail(op, quoted(name) + ": no node of that name (nodes: " +
                      (list.empty() ? std::string("none named") : list) + ")");
}

void applyVelocities(SceneDesc& desc, const SceneNodes& nodes,
                     const std::map<std::string, Vec3>& overrides) {
    std::map<int, NodeMotion> motion;
    for (int i : nodes.order) {
        const SceneNode& n = nodes.nodes.at(i);
        const Vec3* own = n.setsVelocity ? &n.velocity : nullptr;
        auto o = overrides.find(n.name);
        if (!n.name.empty() && o != overrides.end()) own = &o->second;
        bool anchorIgnored;
        motion[i] = nodeMotion(n.parent >= 0 ? motion.at(n.parent) : NodeMotion{}, own, n.anchor,
                               n.translation, &anchorIgnored);
    }
    const Diagnostics diag(desc.path, &desc.warnings);
    for (size_t k = 0; k < desc.lights.size(); ++k) {
        const Vec3& beta = motion.at(desc.lights[k].node).velocity;
        if (lengthSquared(beta) > 0)
            diag.fail(nodes.lightPaths.at(k), movingLightMessage(nodes.lightLabels.at(k), beta));
    }
    std::vector<CameraDesc> cameras = desc.cameras;
    for (size_t k = 0; k < cameras.size(); ++k) {
        CameraDesc& c = cameras[k];
        if (!placeCamera(c, motion.at(c.node), nodes.nodes.at(c.node).translation, nodes.sceneAnchor))
            diag.fail(nodes.cameraPaths.at(k), cameraOnApparentBodyMessage());
    }
    desc.cameras = std::move(cameras);
    for (MeshDesc& m : desc.meshes) {
        const NodeMotion& nm = motion.at(m.node);
        m.velocity = nm.velocity;
        m.pivot = nm.pivot;
        m.anchor = nm.anchor == kAnchorUnset ? nodes.sceneAnchor : Anchor(nm.anchor);
    }
}

}  // namespace terrell
