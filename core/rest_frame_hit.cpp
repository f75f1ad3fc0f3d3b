#include "core/rest_frame_hit.h"

#include "core/scene.h"

namespace terrell {

namespace {
Vec3 attribute3(const std::vector<float>& a, uint32_t i, int stride = 3) {
    return {a[stride * i], a[stride * i + 1], a[stride * i + 2]};
}
}  // namespace

Vec3 computeTriangleNormal(const RestMesh& m, int prim) {
    uint32_t i0 = m.indices[3 * prim], i1 = m.indices[3 * prim + 1], i2 = m.indices[3 * prim + 2];
    Vec3 p0 = m.vertex(i0);
    Vec3 n = cross(m.vertex(i1) - p0, m.vertex(i2) - p0);
    double len = length(n);
    n = len > 0 ? n / len : Vec3(0, 0, 1);
    if (!m.normals.empty()) {
        Vec3 avg = attribute3(m.normals, i0) + attribute3(m.normals, i1) + attribute3(m.normals, i2);
        if (dot(avg, n) < 0) n = -n;
    }
    return n;
}

Vec3 restPoint(const RestMesh& m, int prim, double b1, double b2) {
    uint32_t i0 = m.indices[3 * prim], i1 = m.indices[3 * prim + 1], i2 = m.indices[3 * prim + 2];
    double b0 = 1 - b1 - b2;
    return m.vertex(i0) * b0 + m.vertex(i1) * b1 + m.vertex(i2) * b2;
}

void restGeometry(const Scene& scene, const RestMesh& m, int prim, double b1, double b2,
                  ShadingGeometry* out) {
    uint32_t i0 = m.indices[3 * prim], i1 = m.indices[3 * prim + 1], i2 = m.indices[3 * prim + 2];
    double b0 = 1 - b1 - b2;
    ShadingGeometry& g = *out;
    g.ng = triangleNormal(m, prim);
    g.ns = g.ng;
    g.dpdu = Vec3();
    g.bitangentSign = 1;
    g.uv = Vec2();
    if (!m.normals.empty()) {
        Vec3 n = attribute3(m.normals, i0) * b0 + attribute3(m.normals, i1) * b1 +
                 attribute3(m.normals, i2) * b2;
        if (lengthSquared(n) > 0) g.ns = normalize(n);
        if (dot(g.ns, g.ng) < 0) g.ns = -g.ns;
    }
    if (!m.uvs.empty()) {
        double u0 = m.uvs[2 * i0], v0 = m.uvs[2 * i0 + 1], u1 = m.uvs[2 * i1],
               v1 = m.uvs[2 * i1 + 1], u2 = m.uvs[2 * i2], v2 = m.uvs[2 * i2 + 1];
        g.uv = {u0 * b0 + u1 * b1 + u2 * b2, v0 * b0 + v1 * b1 + v2 * b2};
        if (!m.tangents.empty()) {
            g.dpdu = attribute3(m.tangents, i0, 4) * b0 + attribute3(m.tangents, i1, 4) * b1 +
                     attribute3(m.tangents, i2, 4) * b2;
            g.bitangentSign = m.tangents[4 * i0 + 3] < 0 ? -1.0 : 1.0;
        } else {
            // dp/du and dp/dv from the uv parametrisation of the triangle. glTF's v runs down the
            // image, so an unmirrored mapping has dp/dv against cross(n, dp/du); where it runs
            // with it the uvs are mirrored.
            Vec3 p0 = m.vertex(i0), p1 = m.vertex(i1), p2 = m.vertex(i2);
            double du1 = u1 - u0, dv1 = v1 - v0, du2 = u2 - u0, dv2 = v2 - v0;
            double det = du1 * dv2 - dv1 * du2;
            if (det != 0) {
                g.dpdu = ((p1 - p0) * dv2 - (p2 - p0) * dv1) / det;
                Vec3 dpdv = ((p2 - p0) * du1 - (p1 - p0) * du2) / det;
                if (dot(cross(g.ns, g.dpdu), dpdv) > 0) g.bitangentSign = -1;
            }
        }
    }
    g.ns = scene.materialOf(m).shadingNormal(g);
}

}  // namespace terrell
