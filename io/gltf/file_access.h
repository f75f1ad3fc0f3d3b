// Every byte the loader reads from disk, apart from spectrum files (io/extras.h): the scene file
// itself, checked against hostile-input limits before tinygltf sees it, and the buffers and
// images tinygltf asks for through file callbacks that apply the scene-folder rule
// (io/scene_folder.h). All of it is added to the scene's content hash (io/content_hash.h).
#pragma once
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "io/content_hash.h"

namespace terrell::gltf {

struct SceneFile {
    std::vector<unsigned char> bytes;
    bool glb = false;  // starts with the GLB magic "glTF"; otherwise a JSON object
};

// Reads `path` whole and adds it to `content`: a regular, non-empty file of at most 2 GiB,
// a GLB or a JSON object, its JSON nested at most 256 deep (the JSON parser and tinygltf's
// conversion of extras recurse per level). InputError "PATH: reason" otherwise.
SceneFile readSceneFile(const std::string& path, ContentHash& content);

// The state of tinygltf's file callbacks during one parse.
struct FsContext {
    std::string prefix;  // scene folder with a trailing '/'
    bool allowExternal = false;
    std::vector<std::string> refused;  // URIs refused by the rule, each once, in order
    ContentHash* content = nullptr;    // every file read is part of the scene's content
};

// Callbacks for tinygltf::TinyGLTF::SetFsCallbacks over `fs`, which must outlive the parse.
tinygltf::FsCallbacks sandboxedFs(FsContext& fs);

}  // namespace terrell::gltf
