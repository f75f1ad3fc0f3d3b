#include "core/bsdf/energy_compensation.h"

#include <algorithm>
#include <cmath>

namespace terrell {

namespace {

// The table, computed when terrell was built (apps/ggx_albedo_table.cpp, by
// ggxAlbedoByQuadrature, every double written exactly): constexpr GgxAlbedo
// kGgxAlbedoNodes[kRoughness kMu] and kGgxAlbedoAverages[kRoughness].
#include "ggx_albedo_table.inc"

}  // namespace

GgxAlbedoTable::GgxAlbedoTable() : nodes_(kGgxAlbedoNodes), averages_(kGgxAlbedoAverages) {
    static_assert(sizeof kGgxAlbedoNodes == sizeof(GgxAlbedo) * kMu * kRoughness);
    static_assert(sizeof kGgxAlbedoAverages == sizeof(GgxAlbedo) * kRoughness);
}

const GgxAlbedoTable& GgxAlbedoTable::get() {
    static const GgxAlbedoTable table;
    return table;
}

GgxAlbedoTable::Slice GgxAlbedoTable::slice(double roughness) const {
    // !(r > 0) also takes a NaN to row 0: int(NaN) would index outside the table.
    const double y = (roughness > 0 ? std::min(roughness, 1.0) : 0.0) * (kRoughness - 1);
    const int i = std::min(int(y), kRoughness - 2);
    Slice s;
    s.row0_ = &nodes_[i * kMu];
    s.row1_ = &nodes_[(i + 1) * kMu];
    s.w_ = y - i;
    const GgxAlbedo &a0 = averages_[i], &a1 = averages_[i + 1];
    s.average_ = {a0.a + s.w_ * (a1.a - a0.a), a0.b + s.w_ * (a1.b - a0.b)};
    return s;
}

GgxAlbedo GgxAlbedoTable::Slice::at(double mu) const {
    // A NaN μ (a NaN direction upstream) reads node 0, as the form as specified would give NaN
    // rather than an index outside the table.
    const double x = std::sqrt(mu > 0 ? std::min(mu, 1.0) : 0.0) * (kMu - 1);
    const int j = std::min(int(x), kMu - 2);
    const double f = x - j;
    auto lerp = [f](const GgxAlbedo* row, int j) {
        return GgxAlbedo{row[j].a + f * (row[j + 1].a - row[j].a),
                         row[j].b + f * (row[j + 1].b - row[j].b)};
    };
    const GgxAlbedo e0 = lerp(row0_, j), e1 = lerp(row1_, j);
    return {e0.a + w_ * (e1.a - e0.a), e0.b + w_ * (e1.b - e0.b)};
}

}  // namespace terrell
