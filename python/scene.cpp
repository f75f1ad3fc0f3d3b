#include "python/scene.h"

#include "apps/job/option_values.h"
#include "io/gltf_loader.h"
#include "io/messages.h"
#include "spectral/rgb2spec.h"

namespace terrell::python {

Scene::Scene(const std::string& path, bool allowExternalFiles) {
    load_.allowExternalFiles = allowExternalFiles;
    preloadRgb2SpecTable();
    desc_ = loadGltf(path, load_, &nodes_);
}

std::map<std::string, Vec3> Scene::velocities() const {
    std::map<std::string, Vec3> v;
    for (const MeshDesc& m : desc_.meshes) v[m.nodeName] = m.velocity;
    return v;
}

std::vector<std::string> Scene::cameras() const {
    std::vector<std::string> names;
    for (const CameraDesc& c : desc_.cameras) names.push_back(c.name);
    return names;
}

void Scene::setVelocity(const std::string& name, const std::string& beta) {
    // In the order the command line meets them: the value when the option is read, the name
    // when the scene is loaded.
    const Vec3 b = parseVelocity("--velocity", name + "=" + beta).second;
    std::vector<std::string> unused;
    checkVelocityOverride(Diagnostics(desc_.path, &unused), name, b, nodes_.names);
    std::map<std::string, Vec3> velocities = velocities_;
    velocities[name] = b;
    applyVelocities(desc_, nodes_, velocities);  // unchanged if it throws
    velocities_ = std::move(velocities);
}

}  // namespace terrell::python
