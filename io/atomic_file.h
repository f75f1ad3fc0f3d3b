// Files written so that a reader never sees half of one: into a temporary file in the target's
// folder (so the rename is atomic), renamed into place; a failed write leaves nothing behind.
// Used for every output: EXR and PNG images (io/exr_writer.h), the farm's manifest and task
// states.
#pragma once
#include <string>

namespace terrell {

struct SplitPath {
    std::string dir;   // "." when the path has no folder part
    std::string name;  // file name
};
SplitPath splitPath(const std::string& path);

// Empty when `path` can be the target of an atomic write, else the reason it cannot.
std::string targetProblem(const std::string& path);

// "<dir>/.<name>.tmp-<pid>-<random>": same folder, hidden, unique.
std::string temporaryPathFor(const std::string& path);

// Renames tmp onto path; on failure removes tmp and returns the reason ("" on success).
std::string renameIntoPlace(const std::string& tmp, const std::string& path);

// `bytes` into `path`, atomically; InputError "PATH: REASON" on failure.
void writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace terrell
