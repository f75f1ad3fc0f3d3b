// A mesh as the renderer keeps it: its rest-frame shape in the rest coordinates of its velocity
// group (physics.md 2 and core/velocity_group.h), whatever the model. Each visibility strategy
// places these shapes in its own BVHs (core/visibility.h); shading, light sampling and areas
// always read the rest shape here.
#pragma once
#include <cstdint>
#include <vector>

#include "core/vecmath.h"

namespace terrell {

struct RestMesh {
    int node = -1;
    int material = -1;
    int group = 0;
    Vec3 pivot;                    // world pivot of its body at t = 0 (physics.md 2)
    std::vector<float> positions;  // rest coordinates of its group
    std::vector<float> normals, tangents, uvs;
    std::vector<uint32_t> indices;
    std::vector<float> faceNormals;  // per triangle, unit, oriented (see triangleNormal)
    int firstLight = -1;  // index of its first triangle light in Scene::lights(), -1 if none

    int triangleCount() const { return int(indices.size() / 3); }
    Vec3 vertex(uint32_t i) const {
        return {positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]};
    }
    // The largest coordinate difference between triangle prim's first corner and the others:
    // its corners lie within this of any point on it (the surface offsets' scale,
    // core/visibility.h).
    double triangleExtent(int prim) const {
        const Vec3 a = vertex(indices[3 * size_t(prim)]);
        return std::max(maxAbs(vertex(indices[3 * size_t(prim) + 1]) - a),
                        maxAbs(vertex(indices[3 * size_t(prim) + 2]) - a));
    }
};

}  // namespace terrell
