// tinygltf's JSON values -> JsonValue: the one adapter between tinygltf and the format-agnostic
// extras parser (io/extras.h). tinygltf has already dropped nulls and empty arrays and objects
// inside its tree, and cut integers to 32 bits; the copy keeps what it was given.
#pragma once
#include <tiny_gltf.h>

#include "io/json_value.h"

namespace terrell::gltf {

JsonValue jsonOf(const tinygltf::Value& v);

}  // namespace terrell::gltf
