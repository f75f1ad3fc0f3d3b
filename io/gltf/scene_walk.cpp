#include "io/gltf/scene_walk.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "io/gltf/accessors.h"
#include "io/gltf/json.h"
#include "io/star_list.h"
#include "spectral/photometry.h"
#include "spectral/rgb_sampled.h"
#include "util/error.h"

namespace terrell::gltf {
namespace {


// One walk over the nodes; the vertex total across all meshes, which the accessor limit needs,
// is its own state.
class SceneWalker {
public:
    explicit SceneWalker(LoadContext& cx) : cx_(cx), model_(cx.model) {}

    void walkScene();

private:
    [[noreturn]] void fail(const std::string& where, const std::string& what) const {
        cx_.diag.fail(where, what);
    }
    void warn(const std::string& where, const std::string& what) const {
        cx_.diag.warn(where, what);
    }

    void addMesh(int nodeIndex, const Mat4& world, const Vec3& velocity, const Vec3& pivot,
                 int anchor);
    // lightIndex: checked by the caller to name a light of the file.
    void addLight(int nodeIndex, int lightIndex, const Mat4& world, const Vec3& velocity,
                  const std::string& path);
    void addCamera(int nodeIndex, const Mat4& world, const NodeMotion& motion);
    void loadSceneExtras(int sceneIndex);
    // The animations' translation channels by node (physics.md 13), their keyframe times in
    // world time; other channels warn. timeScale from the scene's extras.terrell.timeScale.
    struct TranslationChannel {
        std::string path;             // animations[a].channels[c]
        bool cubic = false;
        std::vector<double> times;    // world time
        std::vector<Vec3> values;     // LINEAR: a translation per keyframe; CUBICSPLINE: in, value, out
    };
    void readAnimations(int sceneIndex);
    // Node i's world line from its channel, under its parent's world matrix.
    std::shared_ptr<const WorldLine> worldLineOf(size_t i, const Mat4& parent) const;
    static std::shared_ptr<const WorldLine> worldLineOf(const TranslationChannel& t, const Mat4& parent,
                                                        const std::string& where);
    std::map<int, TranslationChannel> channels_;

    Mat4 localMatrix(size_t nodeIndex) const;
    bool nodeVelocity(size_t nodeIndex, Vec3* beta, int* anchor);
    // "t0" or "apparent" (Anchor's values); InputError naming the path otherwise.
    int parseAnchor(const JsonValue& v, const std::string& path) const {
        if (v.isString() && v.asString() == "t0") return int(Anchor::T0);
        if (v.isString() && v.asString() == "apparent") return int(Anchor::Apparent);
        fail(path, toJson(v) + ": must be \"t0\" (the pivot at t = 0) or \"apparent\" (where the "
                               "camera sees it)");
    }
    AccessorData readAccessor(int index, const std::string& user, bool indices) const {
        return gltf::readAccessor(model_, cx_.diag, index, user, indices, totalVertices_);
    }

    std::string nodePath(size_t i) const {
        return indexed("nodes", i, i < model_.nodes.size() ? model_.nodes[i].name : "");
    }

    LoadContext& cx_;
    const tinygltf::Model& model_;
    size_t totalVertices_ = 0;  // vertices and indices of all MeshDescs, <= kMaxSceneVertices
    std::vector<int> meshAnchors_;  // per MeshDesc: its body's extras.anchor, or kAnchorUnset
    std::vector<NodeMotion> cameraMotions_;  // per CameraDesc: its body
    Anchor sceneAnchor_ = Anchor::T0;  // scenes[i].extras.terrell.anchor
};

Mat4 SceneWalker::localMatrix(size_t i) const {
    const auto& n = model_.nodes[i];
    const std::string np = nodePath(i);
    auto finite = [&](const std::vector<double>& v, const char* key) {
        for (double x : v)
            if (!std::isfinite(x)) fail(np + "." + key, fmtNum(x) + ": must be finite");
    };
    Mat4 m;
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16) fail(np + ".matrix", "must have 16 numbers");
        finite(n.matrix, "matrix");
        for (int k = 0; k < 16; ++k) m.m[k] = n.matrix[size_t(k)];
        return m;
    }
    Vec3 t(0, 0, 0), s(1, 1, 1);
    double q[4] = {0, 0, 0, 1};
    if (!n.translation.empty()) {
        if (n.translation.size() != 3) fail(np + ".translation", "must have 3 numbers");
        finite(n.translation, "translation");
        t = {n.translation[0], n.translation[1], n.translation[2]};
    }
    if (!n.scale.empty()) {
        if (n.scale.size() != 3) fail(np + ".scale", "must have 3 numbers");
        finite(n.scale, "scale");
        s = {n.scale[0], n.scale[1], n.scale[2]};
    }
    if (!n.rotation.empty()) {
        if (n.rotation.size() != 4) fail(np + ".rotation", "must have 4 numbers (x, y, z, w)");
        finite(n.rotation, "rotation");
        double len = std::sqrt(n.rotation[0] * n.rotation[0] + n.rotation[1] * n.rotation[1] +
                               n.rotation[2] * n.rotation[2] + n.rotation[3] * n.rotation[3]);
        if (!(len > 1e-12)) fail(np + ".rotation", "zero quaternion");
        for (int k = 0; k < 4; ++k) q[k] = n.rotation[size_t(k)] / len;
    }
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                            {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                            {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) m(row, col) = r[row][col] * s[col];
        m(row, 3) = t[row];
    }
    return m;
}

// The node's own extras.velocity; false when it sets none. Its own extras.anchor, if any, into
// *anchor (kAnchorUnset otherwise).
bool SceneWalker::nodeVelocity(size_t i, Vec3* beta, int* anchor) {
    const auto& n = model_.nodes[i];
    const std::string np = nodePath(i);
    bool own = false;
    *anchor = kAnchorUnset;
    const JsonValue extras = jsonOf(n.extras_json_string);
    if (extras.isObject()) {
        for (const auto& kv : extras.asObject()) {
            if (kv.first == "velocity") {
                *beta = cx_.extras.velocity(kv.second, np + ".extras.velocity");
                own = true;
            } else if (kv.first == "anchor") {
                *anchor = parseAnchor(kv.second, np + ".extras.anchor");
            } else if (kv.first == "terrell" && kv.second.isObject() && kv.second.has("velocity")) {
                warn(np + ".extras.terrell.velocity",
                     "ignored: a node's velocity goes in extras.velocity ([bx, by, bz], units of c)");
            } else {
                warn(np + ".extras." + kv.first, "unknown key, ignored");
            }
        }
    }
    return own;
}

void SceneWalker::readAnimations(int sceneIndex) {
    for (size_t a = 0; a < model_.animations.size(); ++a) {
        const auto& anim = model_.animations[a];
        for (size_t c = 0; c < anim.channels.size(); ++c) {
            const auto& ch = anim.channels[c];
            const std::string cp = indexed("animations", a, anim.name) + ".channels[" + std::to_string(c) + "]";
            if (ch.target_path != "translation") {
                warn(cp + ".target.path", quoted(ch.target_path) +
                                              ": only translation is rendered (physics.md 13); rotation, scale and "
                                              "morph weights are ignored");
                continue;
            }
            if (ch.target_node < 0 || size_t(ch.target_node) >= model_.nodes.size())
                fail(cp + ".target.node", std::to_string(ch.target_node) + ": no such node");
            if (ch.sampler < 0 || size_t(ch.sampler) >= anim.samplers.size())
                fail(cp + ".sampler", std::to_string(ch.sampler) + ": no such sampler");
            const auto& s = anim.samplers[size_t(ch.sampler)];
            const std::string sp = indexed("animations", a, anim.name) + ".samplers[" + std::to_string(ch.sampler) + "]";
            if (s.interpolation == "STEP")
                fail(sp + ".interpolation", "\"STEP\": a jump in position is faster than light; use LINEAR "
                                            "or CUBICSPLINE");
            if (channels_.count(ch.target_node))
                fail(cp + ".target.node", std::to_string(ch.target_node) +
                                              ": a second translation channel for this node (one world line each)");
            TranslationChannel t;
            t.path = cp;
            t.cubic = s.interpolation == "CUBICSPLINE";
            const AccessorData in = readAccessor(s.input, sp + ".input", false);
            const AccessorData out = readAccessor(s.output, sp + ".output", false);
            if (in.components != 1 || out.components != 3 || out.count != in.count * (t.cubic ? 3 : 1))
                fail(sp, "input must be SCALAR times and output VEC3 translations (three per keyframe for "
                         "CUBICSPLINE)");
            t.times.assign(in.values.begin(), in.values.end());
            for (size_t k = 0; k < out.count; ++k)
                t.values.push_back(Vec3(out.values[3 * k], out.values[3 * k + 1], out.values[3 * k + 2]));
            channels_[ch.target_node] = std::move(t);
        }
    }
    if (channels_.empty()) return;
    // The time scale: metres of light-travel time per animation second.
    double scale = 0;
    if (sceneIndex >= 0) {
        const JsonValue extras = jsonOf(model_.scenes[size_t(sceneIndex)].extras_json_string);
        if (extras.isObject() && extras.has("terrell") && extras["terrell"].isObject() &&
            extras["terrell"].has("timeScale")) {
            const JsonValue& v = extras["terrell"]["timeScale"];
            if (!v.isNumber() || !(v.asNumber() > 0) || !std::isfinite(v.asNumber()))
                fail(indexed("scenes", size_t(sceneIndex), model_.scenes[size_t(sceneIndex)].name) +
                         ".extras.terrell.timeScale",
                     toJson(v) + ": must be a number > 0 (metres of light-travel time per animation second)");
            scale = v.asNumber();
        }
    }
    if (!(scale > 0))
        fail(channels_.begin()->second.path,
             "a translation animation needs the scene's extras.terrell.timeScale: metres of light-travel time "
             "per animation second (physics.md 13; e.g. 1.25 makes 1 m/s of animation 0.8 c)");
    for (auto& [node, t] : channels_) {
        for (double& v : t.times) v *= scale;
        if (t.cubic)  // tangents per animation second -> per unit of world time
            for (size_t k = 0; k < t.values.size(); k += 3) {
                t.values[k] = t.values[k] / scale;
                t.values[k + 2] = t.values[k + 2] / scale;
            }
    }
}

std::shared_ptr<const WorldLine> SceneWalker::worldLineOf(size_t i, const Mat4& parent) const {
    auto it = channels_.find(int(i));
    if (it == channels_.end()) return nullptr;
    const TranslationChannel& t = it->second;
    const std::string& where = t.path;
    try {
        return worldLineOf(t, parent, where);
    } catch (const InputError& e) {
        fail(nodePath(i), e.what());  // "FILE: nodes[i](name): animations[a].channels[c]: ..."
    }
    return nullptr;
}

std::shared_ptr<const WorldLine> SceneWalker::worldLineOf(const TranslationChannel& t, const Mat4& parent,
                                                          const std::string& where) {
    if (!t.cubic) {
        std::vector<Vec3> p;
        for (const Vec3& v : t.values) p.push_back(parent.point(v));
        return std::make_shared<const WorldLine>(WorldLine::linear(t.times, p, where));
    }
    // Tangents are per animation second in glTF, per world time here; values under the parent.
    std::vector<Vec3> in, value, out;
    double extent = 0;
    for (size_t k = 0; k < t.times.size(); ++k) {
        in.push_back(parent.vector(t.values[3 * k]));
        value.push_back(parent.point(t.values[3 * k + 1]));
        out.push_back(parent.vector(t.values[3 * k + 2]));
        extent = std::max(extent, length(value.back() - value.front()));
    }
    return std::make_shared<const WorldLine>(
        WorldLine::cubic(t.times, in, value, out, 1e-4 * std::max(extent, 1e-3), where));
}

void SceneWalker::walkScene() {
    const size_t nn = model_.nodes.size();
    for (size_t i = 0; i < nn; ++i)
        for (size_t k = 0; k < model_.nodes[i].children.size(); ++k) {
            int c = model_.nodes[i].children[k];
            if (c < 0 || size_t(c) >= nn)
                fail(nodePath(i) + ".children[" + std::to_string(k) + "]",
                     std::to_string(c) + ": no such node");
        }

    std::vector<int> roots;
    int sceneIndex = -1;
    if (!model_.scenes.empty()) {
        sceneIndex = model_.defaultScene;
        if (sceneIndex < 0) sceneIndex = 0;
        if (size_t(sceneIndex) >= model_.scenes.size())
            fail("scene", std::to_string(sceneIndex) + ": no such scene");
        const auto& sc = model_.scenes[size_t(sceneIndex)];
        for (size_t k = 0; k < sc.nodes.size(); ++k) {
            int r = sc.nodes[k];
            if (r < 0 || size_t(r) >= nn)
                fail(indexed("scenes", size_t(sceneIndex), sc.name) + ".nodes[" +
                         std::to_string(k) + "]",
                     std::to_string(r) + ": no such node");
            roots.push_back(r);
        }
    } else {
        std::vector<char> isChild(nn, 0);
        for (const auto& n : model_.nodes)
            for (int c : n.children) isChild[size_t(c)] = 1;
        for (size_t i = 0; i < nn; ++i)
            if (!isChild[i]) roots.push_back(int(i));
    }

    readAnimations(sceneIndex);

    // A body is the subtree below the node that sets its velocity: all of it is authored as
    // one rest-frame shape, and its pivot event is that node's (physics.md 2). Children that
    // inherit the velocity inherit the pivot too, so a multi-node body stays rigid.
    // The anchor belongs to the body too: the node that sets the velocity states it (or the
    // scene's default does, resolved after the walk), and its children inherit it.
    struct Item {
        int node;
        int parent;
        Mat4 parentMatrix;
        NodeMotion motion;
    };
    std::vector<Item> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, -1, Mat4(), {}});
    cx_.nodes.names.clear();
    for (const auto& n : model_.nodes) cx_.nodes.names.push_back(n.name);
    std::vector<char> visited(nn, 0);
    while (!stack.empty()) {
        Item item = stack.back();
        stack.pop_back();
        const size_t i = size_t(item.node);
        if (visited[i])
            fail(nodePath(i), "node reached twice (a cycle, or more than one parent)");
        visited[i] = 1;
        const auto& n = model_.nodes[i];
        const Mat4 world = item.parentMatrix * localMatrix(i);
        SceneNode node;
        node.name = n.name;
        node.parent = item.parent;
        node.translation = world.translation();
        node.setsVelocity = nodeVelocity(i, &node.velocity, &node.anchor);
        const Vec3* own = node.setsVelocity ? &node.velocity : nullptr;
        auto o = cx_.options.velocityOverrides.find(n.name);
        if (!n.name.empty() && o != cx_.options.velocityOverrides.end()) own = &o->second;
        std::shared_ptr<const WorldLine> line = worldLineOf(i, item.parentMatrix);
        if (line && own)
            fail(nodePath(i), "both a translation animation and a velocity: one motion per body (physics.md 13)");
        if (line && node.anchor == int(Anchor::Apparent))
            fail(nodePath(i) + ".extras.anchor", "\"apparent\": an animated body's keyframes are where it is, at "
                                                  "their times; use \"t0\"");
        bool anchorIgnored;
        const NodeMotion motion =
            nodeMotion(item.motion, own, node.anchor, node.translation, &anchorIgnored, std::move(line));
        if (anchorIgnored)
            warn(nodePath(i) + ".extras.anchor",
                 "ignored: the anchor belongs to the node that sets the velocity (its body's pivot)");
        cx_.nodes.order.push_back(int(i));
        cx_.nodes.nodes[int(i)] = node;
        const Vec3& beta = motion.velocity;
        const Vec3& pivot = motion.pivot;
        const int anchor = motion.anchor;

        if (n.mesh >= 0) {
            const size_t before = cx_.out.meshes.size();
            addMesh(int(i), world, beta, pivot, anchor);
            for (size_t k = before; k < cx_.out.meshes.size(); ++k) cx_.out.meshes[k].worldLine = motion.worldLine;
        }
        const JsonValue extensions = jsonOf(n.extensions_json_string);
        if (motion.worldLine && extensions.has("KHR_lights_punctual"))
            fail(nodePath(i) + ".extensions.KHR_lights_punctual",
                 "a light must be at rest in the world frame; this node is animated");
        else if (n.mesh < -1) fail(nodePath(i) + ".mesh", std::to_string(n.mesh) + ": no such mesh");
        if (n.camera >= 0) addCamera(int(i), world, motion);
        if (extensions.has("KHR_lights_punctual")) {
            const std::string lp = nodePath(i) + ".extensions.KHR_lights_punctual";
            const JsonValue& v = extensions["KHR_lights_punctual"];
            if (!v.isObject() || !v["light"].isNumber())
                fail(lp, toJson(v) + ": must be {\"light\": index}");
            // The number as written, checked before any conversion: an int would have cut
            // 4294967296 to light 0 and 0.5 to light 0, and converting 1e300 to int is undefined.
            const JsonValue& index = v["light"];
            const double k = index.asNumber();
            if (!(k >= 0 && k < double(model_.lights.size())) || k != std::floor(k))
                fail(lp + ".light", toJson(index) + ": no such light (" +
                                        std::to_string(model_.lights.size()) + " defined)");
            addLight(int(i), int(k), world, beta, lp);
        }
        for (const auto& kv : extensions.asObject())
            if (kv.first != "KHR_lights_punctual")
                warn(nodePath(i) + ".extensions." + kv.first, "extension not supported, ignored");
        if (n.skin >= 0) warn(nodePath(i) + ".skin", "skinning is not supported, rest pose used");
        for (auto c = n.children.rbegin(); c != n.children.rend(); ++c)
            stack.push_back({*c, int(i), world, motion});
    }

    if (sceneIndex >= 0) loadSceneExtras(sceneIndex);
    cx_.nodes.sceneAnchor = sceneAnchor_;
    for (size_t k = 0; k < cx_.out.cameras.size(); ++k) {
        CameraDesc& c = cx_.out.cameras[k];
        const NodeMotion& motion = cameraMotions_[k];
        const Vec3 translation = cx_.nodes.nodes.at(c.node).translation;
        if (motion.worldLine) {  // an accelerating observer: its motion per frame (physics.md 13)
            c.worldLine = motion.worldLine;
            c.offset = translation - motion.pivot;
            c.position = translation;
            c.velocity = Vec3();
            c.anchor = Anchor::T0;
            continue;
        }
        if (!placeCamera(c, motion, translation, sceneAnchor_))
            fail(cx_.nodes.cameraPaths[k], cameraOnApparentBodyMessage());
    }
    for (size_t k = 0; k < cx_.out.meshes.size(); ++k) {
        MeshDesc& m = cx_.out.meshes[k];
        m.anchor = meshAnchors_[k] == kAnchorUnset ? sceneAnchor_ : Anchor(meshAnchors_[k]);
        if (m.worldLine && m.anchor == Anchor::Apparent) m.anchor = Anchor::T0;  // keyframes are events
    }
    expandWorldLines(cx_.out);
}

void SceneWalker::addMesh(int nodeIndex, const Mat4& world, const Vec3& velocity, const Vec3& pivot,
                          int anchor) {
    const auto& node = model_.nodes[size_t(nodeIndex)];
    if (size_t(node.mesh) >= model_.meshes.size())
        fail(nodePath(size_t(nodeIndex)) + ".mesh", std::to_string(node.mesh) + ": no such mesh");
    const auto& mesh = model_.meshes[size_t(node.mesh)];
    const std::string mp = indexed("meshes", size_t(node.mesh), mesh.name);

    // Normals by the cofactor matrix (det · inverse-transpose): valid even for a singular
    // matrix; the sign of det restores the orientation. A mirroring matrix (det < 0) flips
    // the winding, so triangles are re-ordered to stay counter-clockwise (glTF 3.7.2.1).
    double a[3][3];
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) a[r][c] = world(r, c);
    double cof[3][3];
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            cof[r][c] = a[(r + 1) % 3][(c + 1) % 3] * a[(r + 2) % 3][(c + 2) % 3] -
                        a[(r + 1) % 3][(c + 2) % 3] * a[(r + 2) % 3][(c + 1) % 3];
    const double det = a[0][0] * cof[0][0] + a[0][1] * cof[0][1] + a[0][2] * cof[0][2];
    const double sign = det < 0 ? -1.0 : 1.0;

    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const auto& prim = mesh.primitives[p];
        const std::string pp = mp + ".primitives[" + std::to_string(p) + "]";
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES) {
            warn(pp + ".mode", std::to_string(mode) + ": only TRIANGLES (4) is rendered, skipped");
            continue;
        }
        if (!prim.targets.empty()) warn(pp + ".targets", "morph targets are not supported");
        if (prim.material < -1 || prim.material >= int(model_.materials.size()))
            fail(pp + ".material", std::to_string(prim.material) + ": no such material");
        auto attr = [&](const char* name) {
            auto it = prim.attributes.find(name);
            return it == prim.attributes.end() ? -1 : it->second;
        };
        for (const auto& kv : prim.attributes)
            if (kv.first == "COLOR_0") warn(pp + ".attributes.COLOR_0", "vertex colours are ignored");
        const int posIndex = attr("POSITION");
        if (posIndex < 0) fail(pp + ".attributes", "POSITION is missing");

        MeshDesc d;
        d.node = nodeIndex;
        d.nodeName = node.name;
        d.material = prim.material;
        d.velocity = velocity;
        d.pivot = pivot;

        AccessorData pos = readAccessor(posIndex, pp + ".attributes.POSITION", false);
        if (pos.components != 3) fail(indexed("accessors", size_t(posIndex), model_.accessors[size_t(posIndex)].name) + ".type", "POSITION must be VEC3");
        const size_t nv = pos.count;
        if (nv > size_t(std::numeric_limits<uint32_t>::max()))
            fail(pp + ".attributes.POSITION", "too many vertices");
        if (totalVertices_ + nv > kMaxSceneVertices)
            fail(pp, "scene too large (more than " + std::to_string(kMaxSceneVertices) +
                         " vertices in all)");
        totalVertices_ += nv;
        auto checkCount = [&](int acc, const AccessorData& ad, const char* name, int comps) {
            const std::string ap = indexed("accessors", size_t(acc), model_.accessors[size_t(acc)].name);
            if (ad.components != comps)
                fail(ap + ".type", std::string(name) + " must have " + std::to_string(comps) +
                                       " components");
            if (ad.count != nv)
                fail(ap + ".count", std::to_string(ad.count) + ": " + name +
                                        " must have as many elements as POSITION (" +
                                        std::to_string(nv) + ")");
        };

        d.positions.resize(nv * 3);
        for (size_t v = 0; v < nv; ++v) {
            Vec3 w = world.point({pos.values[3 * v], pos.values[3 * v + 1], pos.values[3 * v + 2]});
            if (!isFinite(w) || std::fabs(w.x) > 3e38 || std::fabs(w.y) > 3e38 ||
                std::fabs(w.z) > 3e38)
                fail(pp + ".attributes.POSITION",
                     "vertex " + std::to_string(v) + " is not finite in world space");
            d.positions[3 * v] = float(w.x);
            d.positions[3 * v + 1] = float(w.y);
            d.positions[3 * v + 2] = float(w.z);
        }

        const int nIndex = attr("NORMAL");
        if (nIndex >= 0) {
            AccessorData nor = readAccessor(nIndex, pp + ".attributes.NORMAL", false);
            checkCount(nIndex, nor, "NORMAL", 3);
            d.normals.resize(nv * 3);
            bool degenerate = false;
            for (size_t v = 0; v < nv && !degenerate; ++v) {
                const double* n = &nor.values[3 * v];
                Vec3 w(sign * (cof[0][0] * n[0] + cof[0][1] * n[1] + cof[0][2] * n[2]),
                       sign * (cof[1][0] * n[0] + cof[1][1] * n[1] + cof[1][2] * n[2]),
                       sign * (cof[2][0] * n[0] + cof[2][1] * n[1] + cof[2][2] * n[2]));
                double len = length(w);
                if (!(len > 0) || !std::isfinite(len)) {
                    degenerate = true;
                    break;
                }
                w = w / len;
                d.normals[3 * v] = float(w.x);
                d.normals[3 * v + 1] = float(w.y);
                d.normals[3 * v + 2] = float(w.z);
            }
            if (degenerate) {
                warn(pp + ".attributes.NORMAL", "zero-length normal; flat shading used");
                d.normals.clear();
            }
        }

        const int tIndex = attr("TANGENT");
        if (tIndex >= 0 && !d.normals.empty()) {
            AccessorData tan = readAccessor(tIndex, pp + ".attributes.TANGENT", false);
            checkCount(tIndex, tan, "TANGENT", 4);
            d.tangents.resize(nv * 4);
            for (size_t v = 0; v < nv; ++v) {
                const double* t = &tan.values[4 * v];
                Vec3 w = world.vector({t[0], t[1], t[2]});
                double len = length(w);
                if (len > 0 && std::isfinite(len)) w = w / len;
                d.tangents[4 * v] = float(w.x);
                d.tangents[4 * v + 1] = float(w.y);
                d.tangents[4 * v + 2] = float(w.z);
                d.tangents[4 * v + 3] = float((t[3] < 0 ? -1.0 : 1.0) * sign);
            }
        }

        const int uvIndex = attr("TEXCOORD_0");
        if (uvIndex >= 0) {
            AccessorData uv = readAccessor(uvIndex, pp + ".attributes.TEXCOORD_0", false);
            checkCount(uvIndex, uv, "TEXCOORD_0", 2);
            d.uvs.assign(uv.values.begin(), uv.values.end());
        }

        if (prim.indices >= 0) {
            AccessorData idx = readAccessor(prim.indices, pp + ".indices", true);
            const std::string ap = indexed("accessors", size_t(prim.indices),
                                           model_.accessors[size_t(prim.indices)].name);
            if (idx.count % 3 != 0)
                fail(ap + ".count", std::to_string(idx.count) +
                                        ": triangle indices must be a multiple of 3");
            if (totalVertices_ + idx.count > kMaxSceneVertices)
                fail(pp, "scene too large (more than " + std::to_string(kMaxSceneVertices) +
                             " vertices and indices in all)");
            totalVertices_ += idx.count;
            d.indices.resize(idx.count);
            for (size_t k = 0; k < idx.count; ++k) {
                double v = idx.values[k];
                if (v >= double(nv))
                    fail(ap, "index " + fmtNum(v) + " at element " + std::to_string(k) +
                                 " is out of range (" + std::to_string(nv) + " vertices)");
                d.indices[k] = uint32_t(v);
            }
        } else {
            if (nv % 3 != 0)
                fail(pp + ".attributes.POSITION",
                     std::to_string(nv) + " vertices: without indices the count must be a "
                                          "multiple of 3");
            d.indices.resize(nv);
            for (size_t k = 0; k < nv; ++k) d.indices[k] = uint32_t(k);
        }
        if (det < 0)
            for (size_t k = 0; k + 2 < d.indices.size(); k += 3) std::swap(d.indices[k + 1], d.indices[k + 2]);
        if (d.indices.empty()) continue;
        cx_.out.meshes.push_back(std::move(d));
        meshAnchors_.push_back(anchor);
    }
    const JsonValue extras = jsonOf(mesh.extras_json_string);
    for (const auto& kv : extras.asObject())
        if (kv.first == "velocity" || kv.first == "terrell")
            warn(mp + ".extras." + kv.first,
                 "ignored here: velocity belongs on the node, terrell on the material");
}

// KHR_lights_punctual intensity is photometric: candela (point, spot) or lux (directional).
// It becomes the spectral intensity W·sr⁻¹·nm⁻¹ (irradiance W·m⁻²·nm⁻¹) of the light's colour
// upsampled as an illuminant, with that luminous value (physics.md 9, spectral/photometry.h).
// extras.terrell.spectrum replaces color × intensity with an absolute radiometric spectrum.
void SceneWalker::addLight(int nodeIndex, int lightIndex, const Mat4& world, const Vec3& velocity,
                      const std::string& path) {
    const auto& l = model_.lights[size_t(lightIndex)];
    const std::string lp = "extensions.KHR_lights_punctual." +
                           indexed("lights", size_t(lightIndex), l.name);
    const std::string label = std::to_string(lightIndex) + (l.name.empty() ? "" : "(" + l.name + ")");
    if (lengthSquared(velocity) > 0) fail(path, movingLightMessage(label, velocity));
    LightDesc d;
    d.node = nodeIndex;
    const auto& node = model_.nodes[size_t(nodeIndex)];
    d.name = !node.name.empty() ? node.name : (!l.name.empty() ? l.name : "light " + std::to_string(lightIndex));
    if (l.type == "point") d.kind = LightKind::Point;
    else if (l.type == "spot") d.kind = LightKind::Spot;
    else if (l.type == "directional") d.kind = LightKind::Directional;
    else fail(lp + ".type", quoted(l.type) + ": must be \"point\", \"spot\" or \"directional\"");
    d.position = world.translation();
    Vec3 dir = world.vector({0, 0, -1});
    if (!(length(dir) > 0) || !isFinite(dir)) {
        if (d.kind != LightKind::Point) fail(path, "degenerate node matrix: no light direction");
        dir = {0, 0, -1};
    }
    d.direction = normalize(dir);

    double color[3] = {1, 1, 1};
    if (!l.color.empty()) {
        if (l.color.size() != 3) fail(lp + ".color", "must have 3 numbers");
        for (int c = 0; c < 3; ++c) {
            color[c] = l.color[size_t(c)];
            if (!std::isfinite(color[c]) || color[c] < 0)
                fail(lp + ".color", fmtNum(color[c]) + ": must be finite and >= 0");
        }
    }
    if (!std::isfinite(l.intensity) || l.intensity < 0)
        fail(lp + ".intensity", fmtNum(l.intensity) + ": must be finite and >= 0");
    if (!std::isfinite(l.range) || l.range < 0)
        fail(lp + ".range", fmtNum(l.range) + ": must be finite and >= 0");
    d.range = l.range;
    if (d.kind == LightKind::Spot) {
        d.innerConeAngle = l.spot.innerConeAngle;
        d.outerConeAngle = l.spot.outerConeAngle;
        // π/2 as a float32 (Blender's 180° spot) is 1.57079637 > π/2: within float rounding
        // of the limit, it is the limit.
        if (d.outerConeAngle > kPi / 2 && d.outerConeAngle <= kPi / 2 + 1e-6) d.outerConeAngle = kPi / 2;
        if (!std::isfinite(d.outerConeAngle) || d.outerConeAngle <= 0 || d.outerConeAngle > kPi / 2)
            fail(lp + ".spot.outerConeAngle", fmtNum(d.outerConeAngle) + ": must be in (0, pi/2]");
        // glTF asks for inner < outer; inner = outer (Blender's hard-edged spot, blend 0) is read
        // as the hard edge it means, with a warning.
        if (!std::isfinite(d.innerConeAngle) || d.innerConeAngle < 0 || d.innerConeAngle > d.outerConeAngle)
            fail(lp + ".spot.innerConeAngle",
                 fmtNum(d.innerConeAngle) + ": must be in [0, outerConeAngle)");
        if (d.innerConeAngle == d.outerConeAngle)
            warn(lp + ".spot.innerConeAngle",
                 fmtNum(d.innerConeAngle) + ": equal to outerConeAngle (glTF wants it smaller): a hard-edged cone");
    }

    bool hasSpectrum = false;
    const JsonValue extras = jsonOf(l.extras_json_string);
    if (extras.isObject()) {
        for (const auto& kv : extras.asObject())
            if (kv.first != "terrell") warn(lp + ".extras." + kv.first, "unknown key, ignored");
        if (extras.has("terrell")) {
            const JsonValue& t = extras["terrell"];
            if (!t.isObject()) fail(lp + ".extras.terrell", toJson(t) + ": must be an object");
            for (const auto& kv : t.asObject()) {
                if (kv.first == "spectrum") {
                    d.spectrum = cx_.extras.spectrum(kv.second, lp + ".extras.terrell.spectrum",
                                          SpectrumRole::Emission);
                    hasSpectrum = true;
                } else {
                    warn(lp + ".extras.terrell." + kv.first, "unknown key, ignored");
                }
            }
        }
    }
    if (!hasSpectrum) {
        if (l.intensity > 0 && (color[0] > 0 || color[1] > 0 || color[2] > 0)) {
            // The colour scales as well as tints (as for emissiveFactor, and as Blender, three.js
            // and Filament read it): the luminous intensity is intensity · Y(colour), Y of
            // linear Rec.709 primaries, the glTF colour space (physics.md 9).
            double Y = rec709Luminance(color[0], color[1], color[2]);
            d.spectrum = fromPhotometric(l.intensity * Y, Spectrum::rgbIlluminant(color[0], color[1], color[2]));
        } else {
            d.spectrum = Spectrum();
            warn(lp, "zero intensity, the light emits nothing");
        }
        d.spectrum.setName(lp);
    }
    cx_.out.lights.push_back(std::move(d));
    cx_.nodes.lightPaths.push_back(path);
    cx_.nodes.lightLabels.push_back(label);
}

// The camera's motion (placeCamera) is settled after the walk, when the scene's anchor is known.
void SceneWalker::addCamera(int nodeIndex, const Mat4& world, const NodeMotion& motion) {
    const auto& node = model_.nodes[size_t(nodeIndex)];
    const std::string np = nodePath(size_t(nodeIndex));
    if (size_t(node.camera) >= model_.cameras.size())
        fail(np + ".camera", std::to_string(node.camera) + ": no such camera");
    const auto& c = model_.cameras[size_t(node.camera)];
    const std::string cp = indexed("cameras", size_t(node.camera), c.name);
    cameraMotions_.push_back(motion);
    cx_.nodes.cameraPaths.push_back(np);
    CameraDesc d;
    d.node = nodeIndex;
    d.name = !node.name.empty() ? node.name
             : !c.name.empty()  ? c.name
                                : "camera " + std::to_string(cx_.out.cameras.size());
    d.position = d.translation = world.translation();
    Vec3 f = world.vector({0, 0, -1}), u = world.vector({0, 1, 0});
    if (!(length(f) > 0) || !isFinite(f)) fail(np, "degenerate camera matrix");
    f = normalize(f);
    u = u - f * dot(u, f);
    if (!(length(u) > 1e-12) || !isFinite(u)) fail(np, "degenerate camera matrix");
    u = normalize(u);
    d.forward = f;
    d.up = u;
    d.right = cross(f, u);
    if (c.type == "perspective") {
        d.perspective = true;
        d.yfov = c.perspective.yfov;
        if (!std::isfinite(d.yfov) || d.yfov <= 0 || d.yfov >= kPi)
            fail(cp + ".perspective.yfov", fmtNum(d.yfov) + ": must be in (0, pi)");
        d.aspectRatio = c.perspective.aspectRatio;
        if (!std::isfinite(d.aspectRatio) || d.aspectRatio < 0)
            fail(cp + ".perspective.aspectRatio", fmtNum(d.aspectRatio) + ": must be > 0");
    } else if (c.type == "orthographic") {
        d.perspective = false;
        d.xmag = std::fabs(c.orthographic.xmag);
        d.ymag = std::fabs(c.orthographic.ymag);
        if (!std::isfinite(d.xmag) || d.xmag == 0)
            fail(cp + ".orthographic.xmag", fmtNum(c.orthographic.xmag) + ": must be non-zero");
        if (!std::isfinite(d.ymag) || d.ymag == 0)
            fail(cp + ".orthographic.ymag", fmtNum(c.orthographic.ymag) + ": must be non-zero");
    } else {
        fail(cp + ".type", quoted(c.type) + ": must be \"perspective\" or \"orthographic\"");
    }
    cx_.out.cameras.push_back(std::move(d));
}

void SceneWalker::loadSceneExtras(int sceneIndex) {
    const auto& sc = model_.scenes[size_t(sceneIndex)];
    const std::string sp = indexed("scenes", size_t(sceneIndex), sc.name);
    const JsonValue extras = jsonOf(sc.extras_json_string);
    if (!extras.isObject()) return;
    for (const auto& kv : extras.asObject())
        if (kv.first != "terrell") warn(sp + ".extras." + kv.first, "unknown key, ignored");
    if (!extras.has("terrell")) return;
    const JsonValue& t = extras["terrell"];
    const std::string tp = sp + ".extras.terrell";
    if (!t.isObject()) fail(tp, toJson(t) + ": must be an object");
    for (const auto& kv : t.asObject()) {
        const std::string kp = tp + "." + kv.first;
        if (kv.first == "environment") {
            if (ExtrasParser::isEnvironmentMap(kv.second))
                cx_.out.environmentMap = cx_.extras.environmentMap(kv.second, kp);
            else
                cx_.out.environment = cx_.extras.spectrum(kv.second, kp, SpectrumRole::Emission);
            cx_.out.hasEnvironment = true;
        } else if (kv.first == "camera") {
            if (!kv.second.isString()) fail(kp, toJson(kv.second) + ": must be a camera name");
            const std::string& name = kv.second.asString();
            std::string names;
            bool found = false;
            for (const auto& c : cx_.out.cameras) {
                if (c.name == name) found = true;
                names += (names.empty() ? "" : ", ") + quoted(c.name);
            }
            if (!found)
                fail(kp, quoted(name) + ": no camera of that name in the scene (cameras: " +
                             (names.empty() ? std::string("none") : names) + ")");
            cx_.out.defaultCamera = name;
        } else if (kv.first == "anchor") {
            sceneAnchor_ = Anchor(parseAnchor(kv.second, kp));
        } else if (kv.first == "stars") {
            cx_.out.stars = parseStars(kv.second, kp, cx_.extras);
        } else if (kv.first == "timeScale") {
            if (channels_.empty()) warn(kp, "no translation animation to scale, ignored");
        } else {
            warn(kp, "unknown key, ignored");
        }
    }
}

}  // namespace

void checkVelocityOverrides(const LoadContext& cx) {
    std::vector<std::string> names;
    for (const auto& n : cx.model.nodes) names.push_back(n.name);
    for (const auto& o : cx.options.velocityOverrides)
        checkVelocityOverride(cx.diag, o.first, o.second, names);
}

void walkScene(LoadContext& cx) { SceneWalker(cx).walkScene(); }

}  // namespace terrell::gltf
