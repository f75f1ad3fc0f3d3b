#include "io/gltf/materials.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "io/gltf/json.h"

namespace terrell::gltf {
namespace {

// The materials of one model, in order; textureMap_ decodes a texture shared by several
// materials once.
class MaterialLoader {
public:
    explicit MaterialLoader(LoadContext& cx)
        : cx_(cx), model_(cx.model), textureMap_(cx.model.textures.size(), -1) {}

    MaterialDesc loadMaterial(size_t i);

private:
    [[noreturn]] void fail(const std::string& where, const std::string& what) const {
        cx_.diag.fail(where, what);
    }
    void warn(const std::string& where, const std::string& what) const {
        cx_.diag.warn(where, what);
    }

    TextureRef textureRef(int index, int texCoord, const std::string& extensionsJson,
                          const std::string& path);
    int loadTexture(int index, const std::string& path);

    LoadContext& cx_;
    const tinygltf::Model& model_;
    std::vector<int> textureMap_;  // glTF texture -> SceneDesc::textures, -1 = not loaded
};

int MaterialLoader::loadTexture(int index, const std::string& path) {
    if (index < 0 || size_t(index) >= model_.textures.size())
        fail(path + ".index", std::to_string(index) + ": no such texture");
    if (textureMap_[size_t(index)] >= 0) return textureMap_[size_t(index)];
    const auto& t = model_.textures[size_t(index)];
    const std::string tp = indexed("textures", size_t(index), t.name);
    if (t.source < 0 || size_t(t.source) >= model_.images.size())
        fail(tp + ".source", std::to_string(t.source) + ": no such image");
    const auto& img = model_.images[size_t(t.source)];
    const std::string label = !img.uri.empty() && img.uri.compare(0, 5, "data:") != 0
                                  ? img.uri
                                  : (!img.name.empty() ? img.name
                                                       : "image " + std::to_string(t.source));
    const std::string ip = indexed("images", size_t(t.source), label);
    if (img.image.empty())
        fail(ip, (img.uri.empty() ? std::string("image") : quoted(img.uri)) +
                     ": missing or unreadable image file");
    const int bytesPer = img.bits == 8 ? 1 : img.bits == 16 ? 2 : img.bits == 32 ? 4 : 0;
    if (bytesPer == 0 || img.component < 1 || img.component > 4 || img.width <= 0 ||
        img.height <= 0 ||
        size_t(img.width) * size_t(img.height) * size_t(img.component) * size_t(bytesPer) !=
            img.image.size())
        fail(ip, "decoded image has an unexpected layout (" + std::to_string(img.width) + "x" +
                     std::to_string(img.height) + ", " + std::to_string(img.component) +
                     " channels, " + std::to_string(img.bits) + " bits)");

    TextureDesc d;
    d.name = label;
    d.width = img.width;
    d.height = img.height;
    d.channels = img.component;
    const size_t n = size_t(img.width) * size_t(img.height) * size_t(img.component);
    d.texels.resize(n);
    const unsigned char* p = img.image.data();
    for (size_t i = 0; i < n; ++i) {
        if (bytesPer == 1) {
            d.texels[i] = p[i] / 255.0f;
        } else if (bytesPer == 2) {
            uint16_t v; std::memcpy(&v, p + 2 * i, 2);
            d.texels[i] = v / 65535.0f;
        } else {
            float v; std::memcpy(&v, p + 4 * i, 4);
            d.texels[i] = std::isfinite(v) ? v : 0.0f;
        }
    }
    if (t.sampler >= 0) {
        if (size_t(t.sampler) >= model_.samplers.size())
            fail(tp + ".sampler", std::to_string(t.sampler) + ": no such sampler");
        const auto& s = model_.samplers[size_t(t.sampler)];
        d.wrapRepeatS = s.wrapS != TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        d.wrapRepeatT = s.wrapT != TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        d.mirrorS = s.wrapS == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
        d.mirrorT = s.wrapT == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
        d.nearest = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
    }
    cx_.out.textures.push_back(std::move(d));
    textureMap_[size_t(index)] = int(cx_.out.textures.size() - 1);
    return textureMap_[size_t(index)];
}

TextureRef MaterialLoader::textureRef(int index, int texCoord, const std::string& extensionsJson,
                                      const std::string& path) {
    TextureRef r;
    if (index < 0) return r;
    r.texture = loadTexture(index, path);
    r.texCoord = texCoord;
    if (texCoord != 0)
        warn(path + ".texCoord", std::to_string(texCoord) +
                                     ": only TEXCOORD_0 is loaded; the texture uses it instead");
    const JsonValue extensions = jsonOf(extensionsJson);
    if (extensions.isObject())
        for (const auto& kv : extensions.asObject()) {
            const std::string ep = path + ".extensions." + kv.first;
            if (kv.first != "KHR_texture_transform") {
                warn(ep, "extension not supported, ignored");
                continue;
            }
            const JsonValue& e = kv.second;
            if (!e.isObject()) fail(ep, toJson(e) + ": must be an object");
            auto pair = [&](const char* key, double fallback, double out[2]) {
                out[0] = out[1] = fallback;
                if (!e.has(key)) return;
                const JsonValue& v = e[key];
                if (!v.isArray() || v.size() != 2 || !v[0].isNumber() || !v[1].isNumber())
                    fail(ep + "." + key, toJson(v) + ": must be two numbers");
                for (size_t k = 0; k < 2; ++k)
                    out[k] = cx_.extras.number(v[k], ep + "." + key, -std::numeric_limits<double>::infinity(),
                                               std::numeric_limits<double>::infinity());
            };
            double offset[2], scale[2], rotation = 0;
            pair("offset", 0.0, offset);
            pair("scale", 1.0, scale);
            if (e.has("rotation"))
                rotation = cx_.extras.number(e["rotation"], ep + ".rotation", -1e9, 1e9);
            if (e.has("texCoord")) {
                const double k = cx_.extras.number(e["texCoord"], ep + ".texCoord", 0, 64);
                if (k != std::floor(k))
                    fail(ep + ".texCoord", toJson(e["texCoord"]) + ": must be a whole number (a TEXCOORD_n set)");
                const int tc = int(k);
                if (tc != 0)
                    warn(ep + ".texCoord", std::to_string(tc) + ": only TEXCOORD_0 is loaded; the texture uses it instead");
            }
            // The extension's T · R · S, with R = [cos r, sin r; −sin r, cos r].
            const double c = std::cos(rotation), s = std::sin(rotation);
            const double m[6] = {c * scale[0], s * scale[1], offset[0], -s * scale[0], c * scale[1], offset[1]};
            std::copy(m, m + 6, r.uvMatrix);
        }
    return r;
}

MaterialDesc MaterialLoader::loadMaterial(size_t i) {
    const auto& m = model_.materials[i];
    const std::string mp = indexed("materials", i, m.name);
    MaterialDesc d;
    d.name = m.name.empty() ? "material " + std::to_string(i) : m.name;

    const auto& pbr = m.pbrMetallicRoughness;
    const std::string pp = mp + ".pbrMetallicRoughness";
    if (pbr.baseColorFactor.size() != 4)
        fail(pp + ".baseColorFactor", "must have 4 numbers");
    for (int c = 0; c < 4; ++c) {
        double x = pbr.baseColorFactor[size_t(c)];
        if (!std::isfinite(x) || x < 0)
            fail(pp + ".baseColorFactor", fmtNum(x) + ": must be finite and >= 0");
        d.baseColor[c] = std::min(x, 1.0);
    }
    d.baseColorTexture = textureRef(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                    pbr.baseColorTexture.extensions_json_string, pp + ".baseColorTexture");
    d.metallic = pbr.metallicFactor;
    d.roughness = pbr.roughnessFactor;
    if (!std::isfinite(d.metallic) || d.metallic < 0 || d.metallic > 1)
        fail(pp + ".metallicFactor", fmtNum(d.metallic) + ": must be in [0, 1]");
    if (!std::isfinite(d.roughness) || d.roughness < 0 || d.roughness > 1)
        fail(pp + ".roughnessFactor", fmtNum(d.roughness) + ": must be in [0, 1]");
    d.metallicRoughnessTexture =
        textureRef(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                   pbr.metallicRoughnessTexture.extensions_json_string, pp + ".metallicRoughnessTexture");

    if (!m.emissiveFactor.empty()) {
        if (m.emissiveFactor.size() != 3) fail(mp + ".emissiveFactor", "must have 3 numbers");
        for (int c = 0; c < 3; ++c) {
            double x = m.emissiveFactor[size_t(c)];
            if (!std::isfinite(x) || x < 0)
                fail(mp + ".emissiveFactor", fmtNum(x) + ": must be finite and >= 0");
            d.emissiveFactor[c] = x;
        }
    }
    d.emissiveTexture = textureRef(m.emissiveTexture.index, m.emissiveTexture.texCoord,
                                   m.emissiveTexture.extensions_json_string, mp + ".emissiveTexture");
    d.normalTexture = textureRef(m.normalTexture.index, m.normalTexture.texCoord,
                                 m.normalTexture.extensions_json_string, mp + ".normalTexture");
    d.normalScale = m.normalTexture.scale;
    if (!std::isfinite(d.normalScale)) fail(mp + ".normalTexture.scale", fmtNum(d.normalScale));
    d.doubleSided = m.doubleSided;
    if (m.alphaMode != "OPAQUE" && !m.alphaMode.empty())
        warn(mp + ".alphaMode", quoted(m.alphaMode) + ": not supported, rendered OPAQUE");

    ExtrasParser& extras = cx_.extras;
    bool hasKhrIor = false;
    const JsonValue extensions = jsonOf(m.extensions_json_string);
    for (const auto& kv : extensions.asObject()) {
        const std::string ep = mp + ".extensions." + kv.first;
        const JsonValue& e = kv.second;
        if (kv.first.compare(0, 14, "KHR_materials_") == 0 && !e.isObject())
            fail(ep, toJson(e) + ": must be an object");
        if (kv.first == "KHR_materials_emissive_strength") {
            if (e.has("emissiveStrength"))
                d.emissiveStrength =
                    extras.number(e["emissiveStrength"], ep + ".emissiveStrength", 0,
                                  std::numeric_limits<double>::infinity());
        } else if (kv.first == "KHR_materials_ior") {
            double ior = 1.5;
            if (e.has("ior"))
                ior = extras.number(e["ior"], ep + ".ior", 0,
                                    std::numeric_limits<double>::infinity());
            if (ior != 0 && ior < 1) fail(ep + ".ior", fmtNum(ior) + ": must be >= 1 (or 0)");
            // ior 0 is the extension's "infinitely reflective" limit: keep a very large index.
            d.ior = Spectrum::constant(ior == 0 ? 1e6 : ior);
            hasKhrIor = true;
        } else if (kv.first == "KHR_materials_specular") {
            d.hasSpecular = true;
            if (e.has("specularFactor"))
                d.specular = extras.number(e["specularFactor"], ep + ".specularFactor", 0, 1);
            if (e.has("specularColorFactor")) {
                const JsonValue& c = e["specularColorFactor"];
                if (!c.isArray() || c.size() != 3)
                    fail(ep + ".specularColorFactor", toJson(c) + ": must be three numbers");
                for (int k = 0; k < 3; ++k)
                    d.specularColor[k] = extras.number(c[size_t(k)], ep + ".specularColorFactor", 0,
                                                       std::numeric_limits<double>::infinity());
            }
            for (const char* tex : {"specularTexture", "specularColorTexture"})
                if (e.has(tex)) warn(ep + "." + tex, "not supported, the factor alone is used");
        } else if (kv.first == "KHR_materials_transmission") {
            if (e.has("transmissionFactor"))
                d.transmission = extras.number(e["transmissionFactor"],
                                               ep + ".transmissionFactor", 0, 1);
            if (e.has("transmissionTexture"))
                warn(ep + ".transmissionTexture", "not supported, the factor alone is used");
        } else {
            warn(ep, "extension not supported, ignored");
        }
    }

    // extras.terrell
    bool hasIor = false;
    const JsonValue mx = jsonOf(m.extras_json_string);
    if (mx.isObject()) {
        for (const auto& kv : mx.asObject()) {
            if (kv.first != "terrell") warn(mp + ".extras." + kv.first, "unknown key, ignored");
        }
        if (mx.has("terrell")) {
            const JsonValue& t = mx["terrell"];
            const std::string tp = mp + ".extras.terrell";
            if (!t.isObject()) fail(tp, toJson(t) + ": must be an object");
            for (const auto& kv : t.asObject()) {
                const std::string kp = tp + "." + kv.first;
                if (kv.first == "bsdf") {
                    if (!kv.second.isString())
                        fail(kp, toJson(kv.second) +
                                     ": must be \"gltf\", \"lambert\", \"mirror\" or \"glass\"");
                    const std::string& b = kv.second.asString();
                    if (b == "gltf") d.bsdf = BsdfKind::Gltf;
                    else if (b == "lambert") d.bsdf = BsdfKind::Lambert;
                    else if (b == "mirror") d.bsdf = BsdfKind::Mirror;
                    else if (b == "glass") d.bsdf = BsdfKind::Glass;
                    else
                        fail(kp, quoted(b) + ": unknown bsdf (\"gltf\", \"lambert\", "
                                             "\"mirror\" or \"glass\")");
                } else if (kv.first == "energy") {
                    const std::string e = kv.second.isString() ? kv.second.asString() : "";
                    if (e == "conserving") d.energy = GltfEnergy::Conserving;
                    else if (e == "specified") d.energy = GltfEnergy::Specified;
                    else
                        fail(kp, toJson(kv.second) + ": must be \"conserving\" or \"specified\"");
                } else if (kv.first == "reflectance") {
                    d.reflectance = extras.spectrum(kv.second, kp, SpectrumRole::Reflectance);
                    d.hasSpectralReflectance = true;
                } else if (kv.first == "emission") {
                    d.emission = extras.spectrum(kv.second, kp, SpectrumRole::Emission);
                    d.hasSpectralEmission = true;
                } else if (kv.first == "ior") {
                    d.ior = extras.spectrum(kv.second, kp, SpectrumRole::Unitless);
                    hasIor = true;
                } else {
                    warn(kp, "unknown key, ignored");
                }
            }
        }
    } else if (!mx.isBool() && !mx.isNull()) {
        warn(mp + ".extras", toJson(mx) + ": not an object, ignored");
    }
    // IOR precedence: extras.terrell.ior, then KHR_materials_ior, then BK7 for glass.
    if (!hasIor && !hasKhrIor && d.bsdf == BsdfKind::Glass) {
        d.ior = Spectrum::sellmeierBK7();
        d.ior.setName(mp + " ior (BK7)");
    }
    return d;
}

}  // namespace

void loadMaterials(LoadContext& cx) {
    MaterialLoader loader(cx);
    cx.out.materials.reserve(cx.model.materials.size());
    for (size_t i = 0; i < cx.model.materials.size(); ++i)
        cx.out.materials.push_back(loader.loadMaterial(i));
}

}  // namespace terrell::gltf
