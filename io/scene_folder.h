// The files a scene may read (docs/scene-format.md 6): those in its own folder and below.
// A buffer, image or spectrum-file URI that leaves it — an absolute path, a ".." component,
// a scheme:// — is refused unless LoadOptions::allowExternalFiles (--allow-external-files);
// even then nothing is fetched over a network. The glTF file callbacks (io/gltf/file_access.h)
// and the extras parser's {"file": ...} spectra (io/extras.h) apply the same rule.
#pragma once
#include <string>

#include "io/messages.h"

namespace terrell {

// URIs that leave the scene's folder: absolute paths, ".." components, scheme://.
bool leavesSceneFolder(const std::string& uri);
bool isRegularFile(const std::string& path);
// What a message says of a URI the rule refuses: "\"URI\": refusing a file outside ...".
std::string refusal(const std::string& uri);

struct SceneFolder {
    std::string dir;  // the scene file's folder, no trailing '/' except for "/" itself
    bool allowExternalFiles = false;

    // The folder of the scene file `path` ("." when it has none).
    static SceneFolder of(const std::string& path, bool allowExternalFiles);

    // The path to open for a data file the scene names `rel` (relative to dir); `where`, its
    // JSON path, names it when it is empty, refused or not a regular file (d.fail).
    std::string resolve(const std::string& rel, const std::string& where,
                        const Diagnostics& d) const;
};

}  // namespace terrell
