// glTF 2.0's own properties, read from the file's JSON text before tinygltf parses it, for two
// things tinygltf does not do:
//  - a typo in a property ("roughness" for roughnessFactor) is a warning naming it, with the
//    property meant, instead of being dropped without a word: tinygltf keeps only the
//    properties it knows;
//  - a number at an integer property (an index, enum, count, offset or size) is checked as the
//    double it is before tinygltf casts it: tinygltf cuts 4294967296 to index 0 and drops 1.5.
// One scan of the text, no tree (tinygltf's parse is its own: it can be neither handed a tree
// nor asked for its tree, which has lost the unknown keys anyway).
#pragma once
#include <string>
#include <vector>

#include "io/gltf/file_access.h"
#include "io/messages.h"

namespace terrell::gltf {

struct UnknownProperty {
    std::string where;  // JSON path
    std::string what;   // "unknown glTF property, ignored (did you mean "...")"
};

// Fails through `d` (one line: path, value as written, the range) on the first integer
// property whose value tinygltf would change or drop; otherwise returns a warning per property
// that glTF 2.0 (and the extensions read) does not define, for the caller to give once tinygltf
// has parsed the file. Extras and extension objects are not looked into. A file whose JSON is
// malformed gets neither: tinygltf's parse error is the message.
std::vector<UnknownProperty> scanSchema(const SceneFile& file, const Diagnostics& d);

}  // namespace terrell::gltf
