// The single GGX lobe's albedo by quadrature (physics.md 14.2): what the table of
// energy_compensation.h holds, computed at build time by apps/ggx_albedo_table.cpp and compiled
// in, so no render pays for it.
#pragma once
#include <vector>

#include "core/bsdf/energy_compensation.h"

namespace terrell {

// The table's nodes and row averages, [i kMu + j] and [i], as GgxAlbedoTable lays them out;
// deterministic (each row on its own, in the same order of operations, whatever the threads).
struct GgxAlbedoNodes {
    std::vector<GgxAlbedo> nodes, averages;
};
GgxAlbedoNodes ggxAlbedoByQuadrature();

}  // namespace terrell
