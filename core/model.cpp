#include "core/model.h"

#include <cmath>
#include <cstdio>

#include "core/doppler_rule.h"
#include "core/scene.h"
#include "core/visibility.h"
#include "util/error.h"

namespace terrell {

Model::Model(const Scene& scene, const ModelSettings& s, const ViewRange& view)
    : settings(s), visibility(makeVisibility(scene, s, view)),
      doppler(makeDopplerRule(scene, s.doppler)),
      lights(scene, visibility->samplesMovingEmitters()) {}

Model::~Model() = default;

ModelSettings ModelSettings::named(const std::string& model) {
    ModelSettings m;
    if (model == "lorentz") return m;
    if (model == "sfarti2009") {
        m.geometry = GeometryModel::Snapshot;
        m.doppler = DopplerModel::Paper;
        return m;
    }
    throw InputError("--model: '" + model + "': unknown model (known: lorentz, sfarti2009)");
}

std::string ModelSettings::modelName() const {
    if (geometry == GeometryModel::Exact && doppler == DopplerModel::Exact) return "lorentz";
    if (geometry == GeometryModel::Snapshot && doppler == DopplerModel::Paper) return "sfarti2009";
    return "custom";
}

GeometryModel parseGeometryModel(const std::string& option, const std::string& v) {
    if (v == "exact") return GeometryModel::Exact;
    if (v == "snapshot") return GeometryModel::Snapshot;
    if (v == "contracted") return GeometryModel::Contracted;
    if (v == "galilean") return GeometryModel::Galilean;
    throw InputError(option + ": '" + v + "': unknown (known: exact, snapshot, contracted, galilean)");
}

DopplerModel parseDopplerModel(const std::string& option, const std::string& v) {
    if (v == "exact") return DopplerModel::Exact;
    if (v == "paper") return DopplerModel::Paper;
    if (v == "none") return DopplerModel::None;
    throw InputError(option + ": '" + v + "': unknown (known: exact, paper, none)");
}

const char* name(GeometryModel m) {
    switch (m) {
    case GeometryModel::Exact: return "exact";
    case GeometryModel::Snapshot: return "snapshot";
    case GeometryModel::Contracted: return "contracted";
    case GeometryModel::Galilean: return "galilean";
    }
    return "?";
}

const char* name(DopplerModel m) {
    switch (m) {
    case DopplerModel::Exact: return "exact";
    case DopplerModel::Paper: return "paper";
    case DopplerModel::None: return "none";
    }
    return "?";
}

void requireWorldLineSupport(const ModelSettings& s, const SceneDesc& scene) {
    if (s.geometry == GeometryModel::Exact) return;
    for (const MeshDesc& m : scene.meshes)
        if (std::isfinite(m.windowBegin) || std::isfinite(m.windowEnd))
            throw InputError(std::string("--geometry ") + name(s.geometry) + ": \"" + m.nodeName +
                             "\" is animated (its motion changes), which the exact model alone renders "
                             "(--model lorentz)");
}

void requireMovingObserverSupport(const ModelSettings& s, const Vec3& cameraVelocity) {
    if (lengthSquared(cameraVelocity) == 0) return;
    const bool paper = s.modelName() == "sfarti2009";
    std::string option, why;
    if (s.geometry != GeometryModel::Exact) {
        option = paper ? "--model sfarti2009" : std::string("--geometry ") + name(s.geometry);
        why = "places bodies at camera-frame times (snapshots, or the camera time), and a moving "
              "camera's frame is not the world's";
    } else if (s.doppler == DopplerModel::Paper) {
        option = "--doppler paper";
        why = "shifts light by the body's velocity relative to a camera at rest in the world";
    } else {
        return;
    }
    char beta[96];
    std::snprintf(beta, sizeof beta, "%.6g,%.6g,%.6g", cameraVelocity.x, cameraVelocity.y, cameraVelocity.z);
    throw InputError(option + ": a moving camera (velocity " + beta +
                     ") needs --geometry exact with --doppler exact or none: this rule " + why +
                     " (physics.md 10)");
}

}  // namespace terrell
