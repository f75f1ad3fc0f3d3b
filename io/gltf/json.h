// tinygltf's JSON -> JsonValue: the one adapter between tinygltf and the format-agnostic extras
// parser (io/extras.h).
//
// `extras` and `extensions` are read from the JSON text tinygltf keeps of them (the loader turns
// SetStoreOriginalJSONForExtrasAndExtensions on), not from its Value tree: that tree has lost
// nulls and empty arrays and objects, and cut every integer-valued number to a 32-bit int
// (4294967296 becomes 0), so an authored value could be dropped or changed before it is checked.
// The text holds what was written; each number becomes the double it denotes and is range-checked
// as such before anything converts it to an integer.
#pragma once
#include <string>

#include "io/json_value.h"

namespace terrell::gltf {

// The JSON text tinygltf stored (an object's extras_json_string or extensions_json_string);
// "" (the member absent) is null.
JsonValue jsonOf(const std::string& storedJson);

}  // namespace terrell::gltf
