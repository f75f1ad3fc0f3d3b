// The render-time scene: rest-frame meshes grouped by velocity, materials, lights. Built once
// from a SceneDesc, whatever the model; immutable and shared by all render threads afterwards.
// The BVHs belong to the visibility strategy a render chooses (core/visibility.h): each places
// the rest shapes as its geometry needs them, on this scene's Embree device.
#pragma once
#include <embree3/rtcore.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/environment.h"
#include "core/lights.h"
#include "core/material.h"
#include "core/rest_mesh.h"
#include "core/scene_desc.h"
#include "core/velocity_group.h"

namespace terrell {

class BvhPool;
struct EmbreeDevice;

class Scene {
public:
    // memoryLimit (bytes, 0 = none) bounds the mesh data and Embree's allocations together,
    // the BVHs the render's strategies build later included; exceeding it throws InputError.
    // With a pool, the strategies reuse the BVHs of earlier scenes that hold exactly the
    // triangles they would build (core/bvh_pool.h); a reused BVH allocates nothing here.
    explicit Scene(SceneDesc desc, size_t memoryLimit = 0, std::shared_ptr<BvhPool> bvhPool = nullptr);
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    const SceneDesc& desc() const { return desc_; }
    const std::vector<VelocityGroup>& groups() const { return groups_; }
    const std::vector<RestMesh>& meshes() const { return meshes_; }
    const Material& material(int index) const {
        return index >= 0 ? materials_[index] : materials_.back();  // last = glTF default
    }
    const Material& materialOf(const RestMesh& m) const { return material(m.material); }

    const std::vector<PunctualLight>& punctualLights() const { return punctualLights_; }
    const std::vector<TriangleLight>& triangleLights() const { return triangleLights_; }
    // Every light, with the power next-event estimation chooses it by (LightSampler).
    const std::vector<LightRef>& lights() const { return lights_; }
    const std::vector<double>& lightPowers() const { return lightPowers_; }
    int environmentLightIndex() const { return environmentLight_; }

    bool hasEnvironment() const { return desc_.hasEnvironment; }
    // The sky, uniform or a map (black without one).
    const Environment& environment() const { return environment_; }

    // World-frame bounds at t = 0 (rest shapes at their pivots), for power heuristics.
    Vec3 boundsCenter() const { return center_; }
    double boundsRadius() const { return radius_; }
    size_t triangleCount() const { return triangleCount_; }
    bool hasMotion() const;

    // The Embree device BVHs are built on, and the check that turns what its callbacks recorded
    // during a build (memory limit, errors) into exceptions.
    RTCDevice device() const;
    // The device's owner: BVHs built on it hold it, so a pooled BVH may outlive this scene.
    const std::shared_ptr<EmbreeDevice>& sharedDevice() const { return device_; }
    void checkBuild() const;
    BvhPool* bvhPool() const { return bvhPool_.get(); }

    // What Embree's callbacks record while BVHs are built.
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
    std::shared_ptr<EmbreeDevice> device_;
    std::shared_ptr<BvhPool> bvhPool_;
    std::vector<RestMesh> meshes_;
    std::vector<VelocityGroup> groups_;
    std::vector<TextureDesc> colourTextures_;
    std::vector<Material> materials_;
    std::vector<PunctualLight> punctualLights_;  // of desc_.lights
    std::vector<TriangleLight> triangleLights_;
    std::vector<LightRef> lights_;
    std::vector<double> lightPowers_;
    Environment environment_;
    int environmentLight_ = -1;
    Vec3 center_;
    double radius_ = 1;
    size_t triangleCount_ = 0;
};

// An Embree device with the monitor its callbacks write to, which lives as long as the device:
// released with the scene and the last BVH built on it.
struct EmbreeDevice {
    EmbreeDevice();
    ~EmbreeDevice();
    EmbreeDevice(const EmbreeDevice&) = delete;
    EmbreeDevice& operator=(const EmbreeDevice&) = delete;
    RTCDevice handle = nullptr;
    Scene::BuildMonitor monitor;
};

}  // namespace terrell
