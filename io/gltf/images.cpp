#include "io/gltf/images.h"

#include <cstdint>
#include <cstring>

#include "core/texture.h"
#include "io/messages.h"
#include "io/one_line.h"

namespace terrell::gltf {
namespace {


uint32_t be32(const unsigned char* p) {
    return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3];
}

// Width and height from a PNG or JPEG header; false when the format is not recognised.
bool probeImageSize(const unsigned char* b, size_t n, long long* w, long long* h) {
    static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (n >= 24 && std::memcmp(b, png, 8) == 0) {
        *w = be32(b + 16);
        *h = be32(b + 20);
        return true;
    }
    if (n >= 4 && b[0] == 0xFF && b[1] == 0xD8) {
        size_t i = 2;
        while (i + 9 < n) {
            if (b[i] != 0xFF) { ++i; continue; }
            unsigned char m = b[i + 1];
            if (m == 0xFF) { ++i; continue; }
            if (m == 0xD8 || m == 0x01 || (m >= 0xD0 && m <= 0xD7)) { i += 2; continue; }
            size_t len = (size_t(b[i + 2]) << 8) | b[i + 3];
            if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
                *h = (static_cast<long long>(b[i + 5]) << 8) | b[i + 6];
                *w = (static_cast<long long>(b[i + 7]) << 8) | b[i + 8];
                return true;
            }
            if (len < 2) return false;
            i += 2 + len;
        }
    }
    return false;
}

}  // namespace

bool loadImageChecked(tinygltf::Image* image, const int index, std::string* err,
                      std::string* warn, int reqW, int reqH, const unsigned char* bytes,
                      int size, void* user) {
    auto* c = static_cast<ImageContext*>(user);
    std::string what = indexed("images", size_t(index),
                               image->uri.empty() ? image->name : image->uri);
    if (image->bufferView >= 0 && c->model) {
        const auto& m = *c->model;
        bool ok = size_t(image->bufferView) < m.bufferViews.size();
        if (ok) {
            const auto& bv = m.bufferViews[size_t(image->bufferView)];
            ok = bv.buffer >= 0 && size_t(bv.buffer) < m.buffers.size();
            if (ok) {
                size_t bsize = m.buffers[size_t(bv.buffer)].data.size();
                ok = bv.byteOffset <= bsize && bv.byteLength <= bsize - bv.byteOffset;
            }
        }
        if (!ok) {
            if (c->error.empty())
                c->error = what + ".bufferView: " + std::to_string(image->bufferView) +
                           ": bufferView is missing or lies outside its buffer";
            return false;
        }
    }
    if (!bytes || size <= 0) {
        if (c->error.empty()) c->error = what + ": image data is empty";
        return false;
    }
    long long w = 0, h = 0;
    if (probeImageSize(bytes, size_t(size), &w, &h) && !imageSizeInRange(w, h)) {
        if (c->error.empty())
            c->error = what + ": " + std::to_string(w) + "x" + std::to_string(h) +
                       ": image size out of range (at most " +
                       std::to_string(kMaxImageSide) + " per side)";
        return false;
    }
    std::string localErr;
    bool ok = tinygltf::LoadImageData(image, index, &localErr, warn, reqW, reqH, bytes, size,
                                      &c->option);
    if (!ok && c->error.empty())
        c->error = what + ": cannot decode image (" + joinLines(localErr) + ")";
    if (err && !localErr.empty()) *err += localErr;
    return ok;
}

}  // namespace terrell::gltf
