#include "core/bvh_pool.h"

namespace terrell {

std::optional<GroupBvh> BvhPool::find(const std::vector<Triangles>& meshes,
                                      const std::vector<int>& meshIndices) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (Entry& e : entries_) {
        if (e.bvh.meshCount() != meshes.size()) continue;
        bool same = true;
        for (size_t k = 0; k < meshes.size() && same; ++k)
            same = e.bvh.holds(k, *meshes[k].positions, *meshes[k].indices);
        if (!same) continue;
        e.used = true;
        ++reused_;
        return e.bvh.shared(meshIndices);
    }
    return std::nullopt;
}

void BvhPool::add(GroupBvh bvh) {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.push_back({std::move(bvh), true});
    ++built_;
}

void BvhPool::prune() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Entry> kept;
    for (Entry& e : entries_)
        if (e.used) kept.push_back({std::move(e.bvh), false});
    entries_ = std::move(kept);
}

int BvhPool::built() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return built_;
}

int BvhPool::reused() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return reused_;
}

}  // namespace terrell
