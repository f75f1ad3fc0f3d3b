// glTF 2.0 scene loader (scene-format.md): tinygltf parses the JSON / GLB container and
// decodes images; everything else — accessors, transforms, extras — is validated before it is
// used, so a malformed or hostile file ends in one InputError line, never a crash.
//
// This file runs the stages in order. They live in io/gltf/, which with this file is the only
// code that sees tinygltf; the extras values are parsed by io/extras.h, which knows no glTF.
//   file_access  the scene file under its limits, the sandboxed file callbacks, content hash
//   images       bufferView and size checks before an image is decoded
//   accessors    accessor decoding with its bounds
//   materials    materials and textures
//   scene_walk   nodes, meshes, lights, cameras, scene extras
//   schema       the JSON text against glTF's schema: integer properties, unknown properties
//   json         the extras and extensions as written -> JsonValue, for the extras parser
//
// Message shape: "FILE: JSON.path: value: reason" (io/messages.h).
#include "io/gltf_loader.h"

#include <tiny_gltf.h>

#include <new>
#include <set>
#include <sstream>

#include "io/content_hash.h"
#include "io/extras.h"
#include "io/gltf/context.h"
#include "io/gltf/file_access.h"
#include "io/gltf/images.h"
#include "io/gltf/materials.h"
#include "io/gltf/scene_walk.h"
#include "io/gltf/schema.h"
#include "io/messages.h"
#include "io/one_line.h"
#include "io/scene_folder.h"
#include "util/error.h"

namespace terrell {
namespace {

// The container: tinygltf parses `file` into `model`, reading buffers and images through the
// sandboxed callbacks; its error text becomes one InputError line, its warnings go to `out`.
void parseContainer(const std::string& path, const gltf::SceneFile& file,
                    const SceneFolder& folder, ContentHash& content, tinygltf::Model& model,
                    SceneDesc& out) {
    gltf::FsContext fs;
    fs.prefix = folder.dir.back() == '/' ? folder.dir : folder.dir + "/";
    fs.allowExternal = folder.allowExternalFiles;
    fs.content = &content;
    gltf::ImageContext images;
    images.option.preserve_channels = true;
    images.model = &model;

    tinygltf::TinyGLTF gltf;
    gltf.SetFsCallbacks(gltf::sandboxedFs(fs));
    // extras and extensions are read from the text they were written as (io/gltf/json.h).
    gltf.SetStoreOriginalJSONForExtrasAndExtensions(true);
    gltf.SetImageLoader(&gltf::loadImageChecked, &images);

    const std::vector<unsigned char>& bytes = file.bytes;
    std::string err, warn;
    bool ok = false;
    try {
        if (file.glb)
            ok = gltf.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                           static_cast<unsigned int>(bytes.size()), folder.dir);
        else
            ok = gltf.LoadASCIIFromString(&model, &err, &warn,
                                          reinterpret_cast<const char*>(bytes.data()),
                                          static_cast<unsigned int>(bytes.size()), folder.dir);
    } catch (const std::bad_alloc&) {
        throw InputError(path + ": out of memory while parsing");
    } catch (const std::exception& e) {
        ok = false;
        err += std::string("parser exception: ") + e.what();
    }

    if (!fs.refused.empty()) throw InputError(path + ": " + refusal(fs.refused.front()));
    if (!images.error.empty()) throw InputError(path + ": " + images.error);
    if (!ok) {
        std::string reason = joinLines(err);
        if (reason.empty()) reason = "cannot parse the file";
        if (reason.find("File not found") != std::string::npos ||
            reason.find("File size mismatch") != std::string::npos ||
            reason.find("File read error") != std::string::npos ||
            reason.find("File is empty") != std::string::npos)
            throw InputError(path + ": " + indexed("buffers", model.buffers.size(), "") +
                             ".uri: " + reason);
        // nlohmann's "[json.exception.parse_error.101] parse error at line 1, ..." -> the text.
        if (reason.compare(0, 16, "[json.exception.") == 0) {
            size_t close = reason.find("] ");
            if (close != std::string::npos) reason = "JSON: " + reason.substr(close + 2);
            if (reason.find("number overflow") != std::string::npos)
                reason += " (JSON has no infinity)";
        }
        throw InputError(path + ": " + (file.glb ? "invalid GLB: " : "invalid glTF: ") + reason);
    }
    if (!err.empty()) out.warnings.push_back(path + ": " + joinLines(err));
    std::istringstream w(warn);
    std::string line;
    while (std::getline(w, line))
        if (line.find_first_not_of(" \t\r") != std::string::npos)
            out.warnings.push_back(path + ": " + line);
}

void checkExtensions(const tinygltf::Model& model, const Diagnostics& d) {
    static const std::set<std::string> supported = {
        "KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_ior",
        "KHR_materials_specular",
        "KHR_materials_transmission", "KHR_mesh_quantization", "KHR_texture_transform"};
    for (size_t i = 0; i < model.extensionsRequired.size(); ++i)
        if (!supported.count(model.extensionsRequired[i]))
            d.fail("extensionsRequired[" + std::to_string(i) + "]",
                   quoted(model.extensionsRequired[i]) + ": extension not supported");
    for (size_t i = 0; i < model.extensionsUsed.size(); ++i)
        if (!supported.count(model.extensionsUsed[i]))
            d.warn("extensionsUsed[" + std::to_string(i) + "]",
                   quoted(model.extensionsUsed[i]) + ": extension not supported, ignored");
}

void load(const std::string& path, const LoadOptions& options, SceneDesc& out, SceneNodes& nodes) {
    const SceneFolder folder = SceneFolder::of(path, options.allowExternalFiles);
    const Diagnostics diag(path, &out.warnings);
    ContentHash content;
    tinygltf::Model model;

    out.path = path;
    const gltf::SceneFile file = gltf::readSceneFile(path, content);
    // Before tinygltf, which would cast a bad integer property; the warnings wait for its parse,
    // so that a malformed file is its parse error alone.
    const std::vector<gltf::UnknownProperty> unknown = gltf::scanSchema(file, diag);
    parseContainer(path, file, folder, content, model, out);
    checkExtensions(model, diag);
    for (const gltf::UnknownProperty& u : unknown) diag.warn(u.where, u.what);

    ExtrasParser extras(diag, folder, &content);
    gltf::LoadContext cx{model, options, diag, extras, out, nodes};
    gltf::checkVelocityOverrides(cx);
    gltf::loadMaterials(cx);
    gltf::walkScene(cx);
    out.contentHash = content.hex();
}

}  // namespace

SceneDesc loadGltf(const std::string& path, const LoadOptions& options) {
    SceneNodes nodes;
    return loadGltf(path, options, &nodes);
}

SceneDesc loadGltf(const std::string& path, const LoadOptions& options, SceneNodes* nodes) {
    SceneDesc scene;
    try {
        load(path, options, scene, *nodes);
    } catch (const InputError&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw InputError(path + ": out of memory while loading the scene");
    } catch (const std::exception& e) {
        throw InputError(path + ": " + e.what());
    }
    return scene;
}

}  // namespace terrell
