#include "io/scene_folder.h"

#include <sys/stat.h>

namespace terrell {

bool leavesSceneFolder(const std::string& uri) {
    if (uri.empty()) return false;
    if (uri[0] == '/' || uri[0] == '\\') return true;
    if (uri.size() > 1 && uri[1] == ':') return true;  // C:\...
    if (uri.find("://") != std::string::npos) return true;
    size_t start = 0;
    while (start <= uri.size()) {
        size_t end = uri.find_first_of("/\\", start);
        if (end == std::string::npos) end = uri.size();
        if (uri.compare(start, end - start, "..") == 0 && end - start == 2) return true;
        start = end + 1;
    }
    return false;
}

bool isRegularFile(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string refusal(const std::string& uri) {
    return quoted(uri) + ": refusing a file outside the scene's folder (absolute path, '..' or "
                         "a network URI); pass --allow-external-files to permit it";
}

SceneFolder SceneFolder::of(const std::string& path, bool allowExternalFiles) {
    SceneFolder f;
    size_t slash = path.find_last_of('/');
    f.dir = slash == std::string::npos ? std::string(".") : path.substr(0, slash);
    if (f.dir.empty()) f.dir = "/";
    f.allowExternalFiles = allowExternalFiles;
    return f;
}

std::string SceneFolder::resolve(const std::string& rel, const std::string& where,
                                 const Diagnostics& d) const {
    if (rel.empty()) d.fail(where, "\"\": empty file name");
    if (leavesSceneFolder(rel) && !allowExternalFiles) d.fail(where, refusal(rel));
    std::string full = rel[0] == '/' ? rel : dir + "/" + rel;
    if (!isRegularFile(full))
        d.fail(where, quoted(rel) + ": file not found (looked for " + full + ")");
    return full;
}

}  // namespace terrell
