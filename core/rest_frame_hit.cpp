#include "core/rest_frame_hit.h"

#include "core/sfarti2009.h"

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

RestFrameHit makeRestFrameHit(const Scene& scene, const WorldRay& ray, const ConeHit& hit,
                              bool restFrame, bool paperNormals) {
    const RestMesh& m = scene.meshes()[hit.mesh];
    RestFrameHit h;
    h.group = hit.group;
    h.mesh = hit.mesh;
    h.prim = hit.prim;
    h.s = hit.s;
    h.event = {ray.origin.t - hit.s, ray.origin.x + ray.direction * hit.s};
    h.placement = hit.placement;
    h.entered = hit.toRest;
    const Boost& body = scene.groups()[hit.group].boost();
    if (scene.geometry() != GeometryModel::Exact && restFrame) h.entered = body.lookToRest(ray.direction);
    h.wo = -h.entered.direction;

    uint32_t i0 = m.indices[3 * hit.prim], i1 = m.indices[3 * hit.prim + 1],
             i2 = m.indices[3 * hit.prim + 2];
    double b1 = hit.u, b2 = hit.v, b0 = 1 - b1 - b2;
    Vec3 p0 = m.vertex(i0), p1 = m.vertex(i1), p2 = m.vertex(i2);
    h.p = p0 * b0 + p1 * b1 + p2 * b2;

    ShadingGeometry& g = h.geometry;
    g.ng = triangleNormal(m, hit.prim);
    bool contracted = scene.geometry() == GeometryModel::Contracted ||
                      scene.geometry() == GeometryModel::Snapshot;
    if (restFrame && contracted && !body.isIdentity()) {
        // The BVH holds the contracted shape, whose normals are N⊥ + γ N∥ of the rest ones
        // (covectors, physics.md 6); shading in the rest frame needs the rest normal back.
        Vec3 u = normalize(body.beta());
        g.ng = normalize(g.ng - u * (dot(u, g.ng) * (1 - 1 / body.gamma())));
    }
    g.ns = g.ng;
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
        } else {
            // dp/du from the uv parametrisation of the triangle.
            double du1 = u1 - u0, dv1 = v1 - v0, du2 = u2 - u0, dv2 = v2 - v0;
            double det = du1 * dv2 - dv1 * du2;
            if (det != 0) g.dpdu = ((p1 - p0) * dv2 - (p2 - p0) * dv1) / det;
        }
    }
    if (paperNormals && !body.isIdentity()) {
        // The paper shades the moving body in the world frame with (2.5)'s normal.
        g.ns = sfarti2009::normal(g.ns, body.beta());
        if (dot(g.ns, g.ng) < 0) g.ns = -g.ns;
    }
    g.ns = scene.materialOf(m).shadingNormal(g);
    return h;
}

}  // namespace terrell
