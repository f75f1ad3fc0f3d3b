// A 64-bit FNV-1a digest of the bytes a scene is made of (its file, the buffers, images and
// spectrum files it reads), so that renders, caches and merged parts can tell whether they come
// from the same scene content wherever its folder lies. Not cryptographic: it guards against
// mix-ups, not against an adversary.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

namespace terrell {

class ContentHash {
public:
    void add(const void* data, size_t size) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < size; ++i) {
            h_ ^= p[i];
            h_ *= 0x100000001b3ULL;
        }
    }
    // 16 lowercase hex digits.
    std::string hex() const {
        char buf[17];
        std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
        return buf;
    }

private:
    uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace terrell
