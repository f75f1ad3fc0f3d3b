// The render-time scene: velocity groups with their Embree scenes, materials, lights.
// Built once from a SceneDesc; immutable and shared by all render threads afterwards.
#pragma once
#include <embree3/rtcore.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/lights.h"
#include "core/material.h"
#include "core/model.h"
#include "core/velocity_group.h"

namespace terrell {

class Scene {
public:
    // The geometry model decides the shape each group's BVH holds: the rest shape (exact),
    // the Lorentz-contracted shape about each pivot (snapshot, contracted) or the authored
    // shape (galilean); the non-exact BVHs are world-frame shapes at t = 0, moved by β t.
    // memoryLimit (bytes, 0 = none) bounds the mesh data and Embree's allocations together;
    // exceeding it throws InputError.
    explicit Scene(SceneDesc desc, GeometryModel geometry = GeometryModel::Exact,
                   size_t memoryLimit = 0);
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    const SceneDesc& desc() const { return desc_; }
    const std::vector<VelocityGroup>& groups() const { return groups_; }
    // Under the snapshot model only: the exact model's rest-frame BVHs, same indices.
    const std::vector<VelocityGroup>& referenceGroups() const { return referenceGroups_; }
    const std::vector<RestMesh>& meshes() const { return meshes_; }
    const Material& material(int index) const {
        return index >= 0 ? materials_[index] : materials_.back();  // last = glTF default
    }
    const Material& materialOf(const RestMesh& m) const { return material(m.material); }

    const std::vector<LightDesc>& punctualLights() const { return desc_.lights; }
    const std::vector<TriangleLight>& triangleLights() const { return triangleLights_; }
    const std::vector<LightRef>& lights() const { return lights_; }
    const Distribution1D& lightDistribution() const { return lightDistribution_; }
    // Probability that next-event estimation picks the given light.
    double lightProbability(size_t lightIndex) const {
        return lightDistribution_.probability(lightIndex);
    }
    int environmentLightIndex() const { return environmentLight_; }

    bool hasEnvironment() const { return desc_.hasEnvironment; }
    const Spectrum& environment() const { return desc_.environment; }

    // World-frame bounds at t = 0 (rest shapes at their pivots), for power heuristics.
    Vec3 boundsCenter() const { return center_; }
    double boundsRadius() const { return radius_; }
    size_t triangleCount() const { return triangleCount_; }
    bool hasMotion() const;
    GeometryModel geometry() const { return geometry_; }

    // What Embree's callbacks record while the scene is built.
    struct BuildMonitor {
        std::atomic<long long> bytes{0};
        long long limit = 0;
        std::atomic<bool> exceeded{false};
        mutable std::mutex mutex;
        std::string error;
        void check() const;  // throws what was recorded
    };

private:
    SceneDesc desc_;
    GeometryModel geometry_;
    std::unique_ptr<BuildMonitor> monitor_;  // outlives the device that calls into it
    RTCDevice device_ = nullptr;
    std::vector<RestMesh> meshes_;
    std::vector<VelocityGroup> groups_, referenceGroups_;
    std::vector<TextureDesc> colourTextures_;
    std::vector<Material> materials_;
    std::vector<TriangleLight> triangleLights_;
    std::vector<LightRef> lights_;
    Distribution1D lightDistribution_;
    int environmentLight_ = -1;
    Vec3 center_;
    double radius_ = 1;
    size_t triangleCount_ = 0;
};

}  // namespace terrell
