// The physical model of a render: a geometry strategy (where the bodies are seen) and a
// per-bounce Doppler rule (how wavelengths and radiance change at a moving surface), chosen
// once per render. `lorentz` is exact special relativity (physics.md 4), `sfarti2009` the
// seed paper's prescription (physics.md 5); the switches exist for ablation studies.
#pragma once
#include <string>

namespace terrell {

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

// Parsing and naming of the switches (InputError names the option and value).
GeometryModel parseGeometryModel(const std::string& option, const std::string& value);
DopplerModel parseDopplerModel(const std::string& option, const std::string& value);
const char* name(GeometryModel m);
const char* name(DopplerModel m);

}  // namespace terrell
