// The physical model of a render: a visibility strategy (where the bodies are seen,
// core/visibility.h) and a Doppler rule (how wavelengths and radiance change at a moving
// surface, core/doppler_rule.h), chosen once per render as two objects. `lorentz` is exact
// special relativity (physics.md 4), `sfarti2009` the seed paper's prescription (physics.md 5);
// every one of the 4 × 3 combinations of the switches is a consistent model, for ablations.
#pragma once
#include <memory>
#include <string>

#include "core/lights.h"

namespace terrell {

class Scene;
class VisibilityStrategy;
class DopplerRule;
struct ViewRange;

enum class GeometryModel {
    Exact,       // backward light cone, one query per velocity group (physics.md 4.1)
    Snapshot,    // the paper's fusion of Lorentz-contracted snapshots t_c − jδ (physics.md 5)
    Contracted,  // Lorentz-contracted at the camera time, no light-travel delay
    Galilean,    // at the camera time, uncontracted: no relativity at all
};

enum class DopplerModel {
    Exact,  // shade in the rest frame; every frame change shifts λ and scales L by ρ⁻⁵
    Paper,  // specular unshifted; diffuse and emitters by D_p = γ(1 + β cos ψ), radiance × D_p
    None,   // no shift, no intensity change (geometry effects alone)
};

struct ModelSettings {
    GeometryModel geometry = GeometryModel::Exact;
    DopplerModel doppler = DopplerModel::Exact;
    double sliceDt = 0;    // snapshot δ in scene units; 0 = scene extent / 128
    double epsilon = -1;   // snapshot ε; negative = δ/2 (the value that converges, physics.md 5)
    int maxSlices = 2048;  // cap on the number of snapshots

    // "lorentz" = exact + exact, "sfarti2009" = snapshot + paper. Throws InputError otherwise.
    static ModelSettings named(const std::string& model);
    std::string modelName() const;  // "lorentz", "sfarti2009" or "custom"
};

// The two strategies and the light selection that goes with them, built once per scene and
// model (the BVHs are the visibility strategy's) and shared by every frame and thread.
// Must not outlive its scene.
struct Model {
    Model(const Scene& scene, const ModelSettings& settings, const ViewRange& view);
    ~Model();
    ModelSettings settings;
    std::unique_ptr<VisibilityStrategy> visibility;
    std::unique_ptr<DopplerRule> doppler;
    LightSampler lights;  // moving emitters only where the visibility can sample them
};

// A camera moving at β_c (physics.md 10) is rendered by the light-cone geometry with the exact or
// no Doppler rule; the others place or shade bodies in the camera's frame, which is then not the
// world's: InputError naming the option.
void requireMovingObserverSupport(const ModelSettings& settings, const Vec3& cameraVelocity);
// A body whose motion changes (pieces of a world line, physics.md 13) is met where the past
// light cone crosses its world line: the exact geometry's question. InputError naming
// --geometry for the others.
void requireWorldLineSupport(const ModelSettings& settings, const SceneDesc& scene);

// Parsing and naming of the switches (InputError names the option and value).
GeometryModel parseGeometryModel(const std::string& option, const std::string& value);
DopplerModel parseDopplerModel(const std::string& option, const std::string& value);
const char* name(GeometryModel m);
const char* name(DopplerModel m);

}  // namespace terrell
