#include "io/gltf/file_access.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>

#include "io/scene_folder.h"
#include "util/error.h"

namespace terrell::gltf {
namespace {

// Hostile-input limits on the scene file.
constexpr size_t kMaxSceneFileBytes = size_t(2) << 30;  // .gltf / .glb
constexpr size_t kMaxJsonDepth = 256;

// Deepest [ / { nesting of a JSON text (brackets inside strings skipped). The JSON parser and
// tinygltf's conversion of extras recurse per level: a hostile 100000-deep array would
// overflow the stack, so depth is checked before parsing.
size_t jsonDepth(const unsigned char* p, size_t n) {
    size_t depth = 0, deepest = 0;
    bool inString = false, escape = false;
    for (size_t i = 0; i < n; ++i) {
        const unsigned char c = p[i];
        if (inString) {
            if (escape) escape = false;
            else if (c == '\\') escape = true;
            else if (c == '"') inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return deepest;
}

// tinygltf asks for JoinPath(folder, uri) and then, as a fallback, for JoinPath(".", uri) in
// the working directory; we answer only the former, and apply the external-file rule.
std::string fsExpand(const std::string& joined, void* user) {
    auto* c = static_cast<FsContext*>(user);
    if (joined.compare(0, c->prefix.size(), c->prefix) != 0) return std::string();
    std::string rel = joined.substr(c->prefix.size());
    if (leavesSceneFolder(rel)) {
        if (!c->allowExternal) {
            if (std::find(c->refused.begin(), c->refused.end(), rel) == c->refused.end())
                c->refused.push_back(rel);
            return std::string();
        }
        if (rel[0] == '/') return rel;
    }
    return joined;
}

bool fsExists(const std::string& path, void*) { return !path.empty() && isRegularFile(path); }

bool fsRead(std::vector<unsigned char>* out, std::string* err, const std::string& path,
            void* user) {
    if (!tinygltf::ReadWholeFile(out, err, path, user)) return false;
    auto* c = static_cast<FsContext*>(user);
    if (c->content) c->content->add(out->data(), out->size());
    return true;
}

bool fsWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "writing is not supported";
    return false;
}

}  // namespace

SceneFile readSceneFile(const std::string& path, ContentHash& content) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) throw InputError(path + ": cannot open the file");
    if (!S_ISREG(st.st_mode)) throw InputError(path + ": not a regular file");
    if (st.st_size == 0) throw InputError(path + ": empty file, not a glTF scene");
    if (size_t(st.st_size) > kMaxSceneFileBytes)
        throw InputError(path + ": file too large (" + std::to_string(st.st_size) + " bytes)");
    SceneFile f;
    std::vector<unsigned char>& bytes = f.bytes;
    bytes.resize(static_cast<size_t>(st.st_size));
    {
        std::ifstream in(path, std::ios::binary);
        if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size())))
            throw InputError(path + ": cannot read the file");
    }

    f.glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    if (!f.glb) {
        size_t i = 0;
        if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF)
            i = 3;  // UTF-8 BOM
        while (i < bytes.size() && std::isspace(bytes[i])) ++i;
        if (i == bytes.size()) throw InputError(path + ": empty file, not a glTF scene");
        if (bytes[i] != '{')
            throw InputError(path + ": not a glTF file (neither a JSON object nor GLB)");
    }

    const unsigned char* json = bytes.data();
    size_t jsonSize = bytes.size();
    if (f.glb && bytes.size() >= 20) {
        uint32_t chunk0 = uint32_t(bytes[12]) | (uint32_t(bytes[13]) << 8) |
                          (uint32_t(bytes[14]) << 16) | (uint32_t(bytes[15]) << 24);
        json = bytes.data() + 20;
        jsonSize = std::min<size_t>(chunk0, bytes.size() - 20);
    }
    if (jsonDepth(json, jsonSize) > kMaxJsonDepth)
        throw InputError(path + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                         " levels");

    content.add(bytes.data(), bytes.size());
    return f;
}

tinygltf::FsCallbacks sandboxedFs(FsContext& fs) {
    return {&fsExists, &fsExpand, &fsRead, &fsWrite, &fs};
}

}  // namespace terrell::gltf
