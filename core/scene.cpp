#include "core/scene.h"

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

#include "core/rest_frame_hit.h"
#include "core/texture.h"
#include "util/error.h"

namespace terrell {

namespace {
// Embree reports errors and asks permission for every allocation through these callbacks;
// the scene turns what they recorded into exceptions after each build step.
void onEmbreeError(void* user, RTCError code, const char* message) {
    auto* m = static_cast<Scene::BuildMonitor*>(user);
    std::lock_guard<std::mutex> lock(m->mutex);
    if (m->error.empty())
        m->error = std::string(message ? message : "unknown error") + " (code " +
                   std::to_string(int(code)) + ")";
}

bool onEmbreeMemory(void* user, ssize_t bytes, bool post) {
    auto* m = static_cast<Scene::BuildMonitor*>(user);
    long long total = m->bytes += bytes;
    if (bytes > 0 && !post && m->limit > 0 && total > m->limit) {
        m->bytes -= bytes;  // the allocation is refused, so it is not counted
        m->exceeded = true;
        return false;
    }
    return true;
}

double triangleArea(const RestMesh& m, int prim) {
    Vec3 a = m.vertex(m.indices[3 * prim]), b = m.vertex(m.indices[3 * prim + 1]),
         c = m.vertex(m.indices[3 * prim + 2]);
    return 0.5 * length(cross(b - a, c - a));
}
}  // namespace

void Scene::BuildMonitor::check() const {
    if (exceeded)
        throw InputError("memory limit of " + std::to_string(limit >> 20) +
                         " MiB exceeded while building the scene (mesh data and BVHs)");
    std::lock_guard<std::mutex> lock(mutex);
    if (!error.empty()) throw std::runtime_error("Embree: " + error);
}

EmbreeDevice::EmbreeDevice() {
    handle = rtcNewDevice(nullptr);
    if (!handle) throw std::runtime_error("Embree: cannot create a device");
    rtcSetDeviceErrorFunction(handle, onEmbreeError, &monitor);
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(handle); }

Scene::Scene(SceneDesc desc, size_t memoryLimit, std::shared_ptr<BvhPool> bvhPool)
    : desc_(std::move(desc)), device_(std::make_shared<EmbreeDevice>()), bvhPool_(std::move(bvhPool)) {
    BuildMonitor* monitor = &device_->monitor;
    if (memoryLimit > 0) {
        monitor->limit = (long long)memoryLimit;
        // Our own copy of the meshes counts against the limit as well as Embree's buffers.
        long long own = 0;
        for (const auto& m : desc_.meshes)
            own += (long long)(m.positions.size() + m.normals.size() + m.tangents.size() +
                               m.uvs.size()) * sizeof(float) +
                   (long long)m.indices.size() * sizeof(uint32_t);
        monitor->bytes = own;
        if (own > monitor->limit) {
            monitor->exceeded = true;
            monitor->check();
        }
        rtcSetDeviceMemoryMonitorFunction(device_->handle, onEmbreeMemory, monitor);
    }

    // Colour textures are decoded from sRGB once; which ones are colour is the materials' say.
    std::vector<bool> isColour(desc_.textures.size(), false);
    for (const auto& m : desc_.materials) {
        for (const TextureRef* r : {&m.baseColorTexture, &m.emissiveTexture})
            if (r->texture >= 0 && r->texture < int(isColour.size())) isColour[r->texture] = true;
    }
    colourTextures_ = desc_.textures;
    for (size_t i = 0; i < colourTextures_.size(); ++i) {
        if (!isColour[i]) continue;
        TextureDesc& t = colourTextures_[i];
        for (size_t k = 0; k < t.texels.size(); ++k)
            if (t.channels < 4 || k % 4 != 3) t.texels[k] = float(srgbToLinear(t.texels[k]));
    }
    materials_.reserve(desc_.materials.size() + 1);
    for (const auto& m : desc_.materials)
        materials_.emplace_back(m, colourTextures_, desc_.textures);
    materials_.emplace_back(MaterialDesc{}, colourTextures_, desc_.textures);  // glTF default

    // One group per distinct β and window (physics.md 1, 13): exact equality, as the scene
    // states it. Each mesh is kept in its group's rest coordinates (physics.md 2).
    Vec3 lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
    for (size_t mi = 0; mi < desc_.meshes.size(); ++mi) {
        MeshDesc& d = desc_.meshes[mi];
        int g = -1;
        for (size_t k = 0; k < groups_.size(); ++k) {
            const Vec3& b = groups_[k].boost().beta();
            if (b.x == d.velocity.x && b.y == d.velocity.y && b.z == d.velocity.z &&
                groups_[k].windowBegin() == d.windowBegin && groups_[k].windowEnd() == d.windowEnd)
                g = int(k);
        }
        if (g < 0) {
            groups_.emplace_back(d.velocity, d.windowBegin, d.windowEnd);
            g = int(groups_.size()) - 1;
        }
        RestMesh m;
        m.node = d.node;
        m.material = d.material;
        m.group = g;
        m.pivot = d.pivot;
        Vec3 shift = groups_[g].restShift(d.pivot);
        Vec3 meshLo(1e300, 1e300, 1e300), meshHi(-1e300, -1e300, -1e300);
        m.positions = std::move(d.positions);
        for (size_t k = 0; k + 2 < m.positions.size(); k += 3) {
            Vec3 p(m.positions[k], m.positions[k + 1], m.positions[k + 2]);
            for (int c = 0; c < 3; ++c) {
                meshLo[c] = std::min(meshLo[c], p[c]);
                meshHi[c] = std::max(meshHi[c], p[c]);
            }
            p += shift;
            m.positions[k] = float(p.x);
            m.positions[k + 1] = float(p.y);
            m.positions[k + 2] = float(p.z);
        }
        for (int c = 0; c < 3; ++c) {
            lo[c] = std::min(lo[c], meshLo[c]);
            hi[c] = std::max(hi[c], meshHi[c]);
        }
        groups_[g].add(int(mi), meshLo, meshHi);
        m.normals = std::move(d.normals);
        m.tangents = std::move(d.tangents);
        m.uvs = std::move(d.uvs);
        m.indices = std::move(d.indices);
        m.faceNormals.resize(m.indices.size());
        for (int t = 0; t < m.triangleCount(); ++t) {
            Vec3 n = computeTriangleNormal(m, t);
            for (int c = 0; c < 3; ++c) m.faceNormals[3 * size_t(t) + c] = float(n[c]);
        }
        triangleCount_ += m.indices.size() / 3;
        meshes_.push_back(std::move(m));
    }
    desc_.meshes.clear();  // moved into meshes_
    if (!meshes_.empty()) {
        center_ = (lo + hi) * 0.5;
        radius_ = std::max(1e-3, 0.5 * length(hi - lo));
    }

    // Lights, with power estimates for next-event estimation.
    for (size_t i = 0; i < desc_.lights.size(); ++i) {
        const LightDesc& l = desc_.lights[i];
        double lum = l.spectrum.luminance();
        double p = 0;
        switch (l.kind) {
        case LightKind::Point: p = 4 * kPi * lum; break;
        case LightKind::Spot:
            p = 2 * kPi * (1 - std::cos(0.5 * (l.innerConeAngle + l.outerConeAngle))) * lum;
            break;
        case LightKind::Directional: p = kPi * radius_ * radius_ * lum; break;
        }
        lights_.push_back({LightType::Punctual, int(i)});
        lightPowers_.push_back(p);
        punctualLights_.emplace_back(l);
    }
    for (size_t mi = 0; mi < meshes_.size(); ++mi) {
        RestMesh& m = meshes_[mi];
        const Material& mat = materialOf(m);
        if (!mat.isEmissive()) continue;
        m.firstLight = int(lights_.size());
        double sides = mat.emitsFromBack() ? 2 : 1;
        for (int t = 0; t < m.triangleCount(); ++t) {
            double area = triangleArea(m, t);
            lights_.push_back({LightType::Triangle, int(triangleLights_.size())});
            triangleLights_.push_back({int(mi), t, area, sides * kPi * area});
            lightPowers_.push_back(triangleLights_.back().powerPerLuminance * mat.emittedLuminance());
        }
    }
    environment_ = Environment(desc_.hasEnvironment, desc_.environment, desc_.environmentMap);
    if (!environment_.isBlack()) {
        environmentLight_ = int(lights_.size());
        lights_.push_back({LightType::Environment, 0});
        // The sky's power over the scene's bounding sphere is dominated by a large ground
        // plane's size, not by what the sky contributes where it matters; cap it at the other
        // lights' total so a small lamp keeps at least half of the samples.
        double sky = 4 * kPi * kPi * radius_ * radius_ * environment_.meanLuminance();
        double others = 0;
        for (double p : lightPowers_) others += p;
        lightPowers_.push_back(others > 0 ? std::min(sky, others) : sky);
    }
}

Scene::~Scene() = default;

RTCDevice Scene::device() const { return device_->handle; }

void Scene::checkBuild() const { device_->monitor.check(); }

bool Scene::hasMotion() const {
    for (const auto& g : groups_)
        if (g.isMoving()) return true;
    return false;
}

}  // namespace terrell
