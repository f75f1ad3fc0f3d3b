#include "io/gltf/schema.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <map>
#include <vector>

#include "io/messages.h"

namespace terrell::gltf {

namespace {

using Json = nlohmann::json;

// glTF 2.0's properties (the specification's JSON schema) and those of the extensions terrell
// reads, by object type: each key with the type of its value when that is an object (or an
// array of objects, "[]type"); "" for everything else.
using Fields = std::map<std::string, std::string>;
const std::map<std::string, Fields>& schema() {
    static const std::map<std::string, Fields> s = {
        {"glTF", {{"asset", "asset"}, {"scene", ""}, {"scenes", "[]scene"}, {"nodes", "[]node"},
                  {"meshes", "[]mesh"}, {"accessors", "[]accessor"}, {"bufferViews", "[]bufferView"},
                  {"buffers", "[]buffer"}, {"materials", "[]material"}, {"textures", "[]texture"},
                  {"images", "[]image"}, {"samplers", "[]sampler"}, {"cameras", "[]camera"},
                  {"skins", "[]skin"}, {"animations", "[]animation"}, {"extensions", "rootExtensions"},
                  {"extensionsUsed", ""}, {"extensionsRequired", ""}, {"extras", ""}}},
        {"asset", {{"version", ""}, {"minVersion", ""}, {"generator", ""}, {"copyright", ""}}},
        {"scene", {{"nodes", ""}, {"name", ""}}},
        {"node", {{"camera", ""}, {"children", ""}, {"skin", ""}, {"matrix", ""}, {"mesh", ""},
                  {"rotation", ""}, {"scale", ""}, {"translation", ""}, {"weights", ""}, {"name", ""},
                  {"extensions", "nodeExtensions"}}},
        {"mesh", {{"primitives", "[]primitive"}, {"weights", ""}, {"name", ""}}},
        {"primitive", {{"attributes", ""}, {"indices", ""}, {"material", ""}, {"mode", ""},
                       {"targets", ""}}},
        {"accessor", {{"bufferView", ""}, {"byteOffset", ""}, {"componentType", ""},
                      {"normalized", ""}, {"count", ""}, {"type", ""}, {"max", ""}, {"min", ""},
                      {"sparse", "sparse"}, {"name", ""}}},
        {"sparse", {{"count", ""}, {"indices", "sparseIndices"}, {"values", "sparseValues"}}},
        {"sparseIndices", {{"bufferView", ""}, {"byteOffset", ""}, {"componentType", ""}}},
        {"sparseValues", {{"bufferView", ""}, {"byteOffset", ""}}},
        {"bufferView", {{"buffer", ""}, {"byteOffset", ""}, {"byteLength", ""}, {"byteStride", ""},
                        {"target", ""}, {"name", ""}}},
        {"buffer", {{"uri", ""}, {"byteLength", ""}, {"name", ""}}},
        {"material", {{"name", ""}, {"pbrMetallicRoughness", "pbr"}, {"normalTexture", "normalTexture"},
                      {"occlusionTexture", "occlusionTexture"}, {"emissiveTexture", "textureInfo"},
                      {"emissiveFactor", ""}, {"alphaMode", ""}, {"alphaCutoff", ""},
                      {"doubleSided", ""}, {"extensions", "materialExtensions"}}},
        {"pbr", {{"baseColorFactor", ""}, {"baseColorTexture", "textureInfo"}, {"metallicFactor", ""},
                 {"roughnessFactor", ""}, {"metallicRoughnessTexture", "textureInfo"}}},
        {"textureInfo", {{"index", ""}, {"texCoord", ""}, {"extensions", "textureExtensions"}}},
        {"textureExtensions", {{"KHR_texture_transform", "textureTransform"}}},
        {"textureTransform", {{"offset", ""}, {"rotation", ""}, {"scale", ""}, {"texCoord", ""}}},
        {"normalTexture", {{"index", ""}, {"texCoord", ""}, {"scale", ""}, {"extensions", "textureExtensions"}}},
        {"occlusionTexture", {{"index", ""}, {"texCoord", ""}, {"strength", ""}, {"extensions", "textureExtensions"}}},
        {"texture", {{"sampler", ""}, {"source", ""}, {"name", ""}}},
        {"image", {{"uri", ""}, {"mimeType", ""}, {"bufferView", ""}, {"name", ""}}},
        {"sampler", {{"magFilter", ""}, {"minFilter", ""}, {"wrapS", ""}, {"wrapT", ""}, {"name", ""}}},
        {"camera", {{"orthographic", "orthographic"}, {"perspective", "perspective"}, {"type", ""},
                    {"name", ""}}},
        {"perspective", {{"aspectRatio", ""}, {"yfov", ""}, {"zfar", ""}, {"znear", ""}}},
        {"orthographic", {{"xmag", ""}, {"ymag", ""}, {"zfar", ""}, {"znear", ""}}},
        {"skin", {{"inverseBindMatrices", ""}, {"skeleton", ""}, {"joints", ""}, {"name", ""}}},
        {"animation", {{"channels", ""}, {"samplers", ""}, {"name", ""}}},
        // Extensions: only those terrell reads are looked into (others are reported as such).
        {"rootExtensions", {{"KHR_lights_punctual", "lightsExtension"}}},
        {"lightsExtension", {{"lights", "[]light"}}},
        {"light", {{"name", ""}, {"color", ""}, {"intensity", ""}, {"type", ""}, {"range", ""},
                   {"spot", "spot"}}},
        {"spot", {{"innerConeAngle", ""}, {"outerConeAngle", ""}}},
        {"nodeExtensions", {{"KHR_lights_punctual", "nodeLight"}}},
        {"nodeLight", {{"light", ""}}},
        {"materialExtensions", {{"KHR_materials_emissive_strength", "emissiveStrength"},
                                {"KHR_materials_ior", "ior"},
                                {"KHR_materials_specular", "specular"},
                                {"KHR_materials_transmission", "transmission"}}},
        {"specular", {{"specularFactor", ""}, {"specularTexture", "textureInfo"},
                      {"specularColorFactor", ""}, {"specularColorTexture", "textureInfo"}}},
        {"emissiveStrength", {{"emissiveStrength", ""}}},
        {"ior", {{"ior", ""}}},
        {"transmission", {{"transmissionFactor", ""}, {"transmissionTexture", "textureInfo"}}},
    };
    return s;
}

// Every glTF object may carry these; extras and extensions are looked at elsewhere (the extras
// parser; checkExtensions) unless the type lists its extensions above.
bool everywhere(const std::string& key) { return key == "extras" || key == "extensions"; }

size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diagonal = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1,
                               diagonal + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1)});
            diagonal = up;
        }
    }
    return row[b.size()];
}

// The known key a typo most likely meant: one that starts with it ("roughness" for
// roughnessFactor), else the nearest within a third of its length in edits (two at least).
std::string suggestion(const std::string& key, const Fields& known) {
    std::string best;
    size_t bestDistance = std::max<size_t>(2, key.size() / 3) + 1;
    for (const auto& [name, type] : known) {
        if (name.size() > key.size() && name.compare(0, key.size(), key) == 0) return name;
        size_t d = editDistance(key, name);
        if (d < bestDistance) {
            bestDistance = d;
            best = name;
        }
    }
    return best;
}

void walk(const Json& value, const std::string& type, const std::string& path, const Diagnostics& d) {
    auto it = schema().find(type);
    if (it == schema().end() || !value.is_object()) return;
    const Fields& fields = it->second;
    for (const auto& [key, child] : value.items()) {
        const std::string where = path.empty() ? key : path + "." + key;
        auto f = fields.find(key);
        if (f == fields.end()) {
            // Extension names are checkExtensions' to report; extras are the extras parser's.
            if (everywhere(key) || type.find("Extensions") != std::string::npos) continue;
            std::string hint = suggestion(key, fields);
            d.warn(where, "unknown glTF property, ignored" +
                              (hint.empty() ? std::string() : " (did you mean " + terrell::quoted(hint) + "?)"));
            continue;
        }
        const std::string& childType = f->second;
        if (childType.empty()) continue;
        if (childType.compare(0, 2, "[]") == 0) {
            if (!child.is_array()) continue;
            const std::string element = childType.substr(2);
            for (size_t i = 0; i < child.size(); ++i) {
                const Json& item = child[i];
                std::string name = item.is_object() && item.contains("name") && item["name"].is_string()
                                       ? item["name"].get<std::string>()
                                       : "";
                walk(item, element, indexed(where.c_str(), i, name), d);
            }
        } else {
            walk(child, childType, where, d);
        }
    }
}

}  // namespace

void warnUnknownProperties(const SceneFile& file, const Diagnostics& d) {
    const unsigned char* json = file.bytes.data();
    size_t size = file.bytes.size();
    if (file.glb) {
        if (size < 20) return;
        uint32_t chunk = uint32_t(json[12]) | (uint32_t(json[13]) << 8) | (uint32_t(json[14]) << 16) |
                         (uint32_t(json[15]) << 24);
        size = std::min<size_t>(chunk, size - 20);
        json += 20;
    }
    Json root = Json::parse(json, json + size, nullptr, false);
    if (root.is_discarded()) return;  // tinygltf has already said what is wrong with it
    walk(root, "glTF", "", d);
}

}  // namespace terrell::gltf
