// glTF accessors decoded to doubles, every byte they touch checked first: the bufferView and
// its buffer, the stride, count × stride against the view, sparse indices, finite floats.
// Accessors backed by a bufferView are bounded by the buffer itself; the limits below cap what
// a small file could otherwise make us allocate.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "io/messages.h"

namespace terrell::gltf {

constexpr size_t kMaxZeroAccessorElements = size_t(1) << 24;  // accessor without bufferView
constexpr size_t kMaxSceneVertices = size_t(1) << 28;  // vertices + indices, all MeshDescs

struct AccessorData {
    int components = 0;
    size_t count = 0;
    std::vector<double> values;  // count × components, normalisation applied
};

// Accessor `index`, read for `user` (the JSON path that refers to it): `indices` requires
// SCALAR unsigned components; otherwise (a vertex attribute) unsigned int is refused.
// `verticesSoFar` is the scene's vertex and index total before this accessor, held to
// kMaxSceneVertices. Errors through d.fail.
AccessorData readAccessor(const tinygltf::Model& model, const Diagnostics& d, int index,
                          const std::string& user, bool indices, size_t verticesSoFar);

}  // namespace terrell::gltf
