// glTF 2.0's own properties, so that a typo in one ("roughness" for roughnessFactor) is a
// warning naming it, with the property meant, instead of being dropped without a word: tinygltf
// keeps only the properties it knows. The file's JSON is walked once more, with nlohmann::json
// (the parser tinygltf itself uses), against the specification's property names and those of
// the extensions terrell reads.
#pragma once
#include "io/gltf/file_access.h"
#include "io/messages.h"

namespace terrell::gltf {

// A warning per property of `file`'s JSON that glTF 2.0 (and the extensions read) does not
// define, named by its JSON path; extras and extension objects are not looked into here.
void warnUnknownProperties(const SceneFile& file, const Diagnostics& d);

}  // namespace terrell::gltf
