#include "io/gltf/accessors.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace terrell::gltf {
namespace {

int componentBytes(int ct) {
    switch (ct) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

int typeComponents(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        case TINYGLTF_TYPE_MAT2: return 4;
        case TINYGLTF_TYPE_MAT3: return 9;
        case TINYGLTF_TYPE_MAT4: return 16;
        default: return 0;
    }
}

double readComponent(const unsigned char* p, int ct, bool normalized) {
    switch (ct) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t v; std::memcpy(&v, p, 1);
            return normalized ? std::max(v / 127.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            uint8_t v = *p;
            return normalized ? v / 255.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t v; std::memcpy(&v, p, 2);
            return normalized ? std::max(v / 32767.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v; std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t v; std::memcpy(&v, p, 4);
            return v;
        }
        default: {
            float v; std::memcpy(&v, p, 4);
            return v;
        }
    }
}

// Checks that `count` elements of `elemSize` bytes at `byteOffset` with the view's stride (or
// tightly packed) lie inside the bufferView and its buffer; returns the first element.
const unsigned char* viewRange(const tinygltf::Model& model, const Diagnostics& d, int view,
                               size_t byteOffset, size_t elemSize, size_t count, size_t* stride,
                               bool packed, const std::string& what) {
    if (view < 0 || size_t(view) >= model.bufferViews.size())
        d.fail(what + ".bufferView", std::to_string(view) + ": no such bufferView");
    const auto& bv = model.bufferViews[size_t(view)];
    const std::string bvPath = indexed("bufferViews", size_t(view), bv.name);
    if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size())
        d.fail(bvPath + ".buffer", std::to_string(bv.buffer) + ": no such buffer");
    const auto& buf = model.buffers[size_t(bv.buffer)];
    if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
        d.fail(bvPath, "byteOffset " + std::to_string(bv.byteOffset) + " + byteLength " +
                           std::to_string(bv.byteLength) + " exceeds " +
                           indexed("buffers", size_t(bv.buffer), buf.name) + " of " +
                           std::to_string(buf.data.size()) + " bytes");
    size_t s = elemSize;
    if (!packed && bv.byteStride != 0) {
        if (bv.byteStride < elemSize || bv.byteStride > 252)
            d.fail(bvPath + ".byteStride", std::to_string(bv.byteStride) +
                                               ": must be between the element size (" +
                                               std::to_string(elemSize) + ") and 252");
        s = bv.byteStride;
    }
    *stride = s;
    const size_t len = bv.byteLength;
    if (count == 0) return buf.data.data() + bv.byteOffset;
    if (byteOffset > len || elemSize > len - byteOffset ||
        (count - 1) > (len - byteOffset - elemSize) / s)
        d.fail(what, "count " + std::to_string(count) + " × stride " + std::to_string(s) +
                         " from byteOffset " + std::to_string(byteOffset) +
                         " runs past the end of " + bvPath + " (byteLength " +
                         std::to_string(len) + ")");
    return buf.data.data() + bv.byteOffset + byteOffset;
}

}  // namespace

AccessorData readAccessor(const tinygltf::Model& model, const Diagnostics& d, int index,
                          const std::string& user, bool indices, size_t verticesSoFar) {
    if (index < 0 || size_t(index) >= model.accessors.size())
        d.fail(user, std::to_string(index) + ": no such accessor");
    const auto& a = model.accessors[size_t(index)];
    const std::string path = indexed("accessors", size_t(index), a.name);

    const int cb = componentBytes(a.componentType);
    const int nc = typeComponents(a.type);
    if (cb == 0) d.fail(path + ".componentType", std::to_string(a.componentType) + ": invalid");
    if (nc == 0) d.fail(path + ".type", std::to_string(a.type) + ": invalid");
    if (a.count == 0) d.fail(path + ".count", "0: must be at least 1");
    if (indices) {
        if (nc != 1) d.fail(path + ".type", "indices must be SCALAR (used by " + user + ")");
        if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            d.fail(path + ".componentType", std::to_string(a.componentType) +
                                                ": indices must be unsigned byte, short or int");
    } else if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
        d.fail(path + ".componentType", "5125: unsigned int is not valid for a vertex attribute");
    }
    const bool normalized = a.normalized && a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (a.normalized && a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
        d.fail(path + ".normalized", "true: not allowed for float components");

    const size_t elemSize = size_t(cb) * size_t(nc);
    AccessorData data;
    data.components = nc;
    data.count = a.count;
    if (a.bufferView < 0) {
        // All zeros (then usually sparse): nothing bounds count but our limit.
        if (a.count > kMaxZeroAccessorElements)
            d.fail(path + ".count", std::to_string(a.count) +
                                        ": too large for an accessor without bufferView");
        data.values.assign(a.count * size_t(nc), 0.0);
    } else {
        size_t stride = 0;
        const unsigned char* p = viewRange(model, d, a.bufferView, a.byteOffset, elemSize,
                                           a.count, &stride, false, path);
        if (verticesSoFar + a.count > kMaxSceneVertices)
            d.fail(path + ".count", std::to_string(a.count) + ": scene too large");
        data.values.resize(a.count * size_t(nc));
        for (size_t i = 0; i < a.count; ++i, p += stride)
            for (int c = 0; c < nc; ++c)
                data.values[i * size_t(nc) + size_t(c)] =
                    readComponent(p + size_t(c) * size_t(cb), a.componentType, normalized);
    }

    if (a.sparse.isSparse) {
        const std::string sp = path + ".sparse";
        const int sc = a.sparse.count;
        if (sc < 1 || size_t(sc) > a.count)
            d.fail(sp + ".count",
                   std::to_string(sc) + ": must be in 1.." + std::to_string(a.count));
        const int ict = a.sparse.indices.componentType;
        if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            d.fail(sp + ".indices.componentType", std::to_string(ict) + ": invalid");
        if (a.sparse.indices.byteOffset < 0)
            d.fail(sp + ".indices.byteOffset", std::to_string(a.sparse.indices.byteOffset));
        if (a.sparse.values.byteOffset < 0)
            d.fail(sp + ".values.byteOffset", std::to_string(a.sparse.values.byteOffset));
        size_t istride = 0, vstride = 0;
        const unsigned char* ip = viewRange(
            model, d, a.sparse.indices.bufferView, size_t(a.sparse.indices.byteOffset),
            size_t(componentBytes(ict)), size_t(sc), &istride, true, sp + ".indices");
        const unsigned char* vp =
            viewRange(model, d, a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset),
                      elemSize, size_t(sc), &vstride, true, sp + ".values");
        long long prev = -1;
        for (int k = 0; k < sc; ++k) {
            const double target = readComponent(ip + size_t(k) * istride, ict, false);
            if (target >= double(a.count) || (long long)target <= prev)
                d.fail(sp + ".indices", "element " + std::to_string(k) + " = " +
                                            fmtNum(target) +
                                            ": indices must increase and be < count " +
                                            std::to_string(a.count));
            prev = (long long)target;
            for (int c = 0; c < nc; ++c)
                data.values[size_t(target) * size_t(nc) + size_t(c)] = readComponent(
                    vp + size_t(k) * vstride + size_t(c) * size_t(cb), a.componentType,
                    normalized);
        }
    }

    if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
        for (size_t i = 0; i < data.values.size(); ++i)
            if (!std::isfinite(data.values[i]))
                d.fail(path, "element " + std::to_string(i / size_t(nc)) + " component " +
                                 std::to_string(i % size_t(nc)) + " is " +
                                 fmtNum(data.values[i]) + ": values must be finite");
    return data;
}

}  // namespace terrell::gltf
