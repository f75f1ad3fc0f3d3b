// BVHs kept from earlier scenes for the scenes that follow them: a β sweep changes the motion of
// one body, and every other velocity group would otherwise be rebuilt, BVH and all, for each
// speed. A group's BVH depends on nothing but the triangles it holds as its strategy places
// them (core/visibility.h) — under the exact model the rest shapes, which for a group whose
// motion did not change are the same bit for bit — so a BVH holding exactly the triangles a
// new one would hold is reused, whatever changed elsewhere; any other is built anew.
#pragma once
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

#include "core/bvh.h"

namespace terrell {

class BvhPool {
public:
    struct Triangles {
        const std::vector<float>* positions;  // as the BVH is to hold them
        const std::vector<uint32_t>* indices;
    };
    // A BVH whose k-th mesh holds exactly meshes[k], for every k, shared with its k-th mesh
    // reported as meshIndices[k]; none when the pool has none.
    std::optional<GroupBvh> find(const std::vector<Triangles>& meshes,
                                 const std::vector<int>& meshIndices);
    void add(GroupBvh bvh);
    // Drops the BVHs that no build found or added since the last call, so that the pool holds
    // what the latest model uses.
    void prune();

    // BVHs built and reused since the pool was made.
    int built() const;
    int reused() const;

private:
    struct Entry {
        GroupBvh bvh;
        bool used = true;
    };
    mutable std::mutex mutex_;
    std::vector<Entry> entries_;
    int built_ = 0, reused_ = 0;
};

}  // namespace terrell
