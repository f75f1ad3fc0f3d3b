#include "core/motion_tolerance.h"

#include <algorithm>
#include <cmath>

#include "core/lorentz.h"
#include "core/visibility.h"

namespace terrell {

MotionEffect motionEffect(const Vec3& beta, const Vec3& centre, double radius, const ViewRange& view) {
    MotionEffect e;
    Boost b(beta);
    if (b.isIdentity()) return e;
    double speed = length(beta);
    double D = std::sqrt((1 + speed) / (1 - speed));
    e.radiance = std::pow(D, 5) - 1;
    double distance = length(centre - view.camera);
    double sNear = std::max(0.0, distance - radius - view.apertureRadius);
    double sFar = distance + radius + view.apertureRadius;
    double lag = 0;  // max |t_c − s| over the camera times and look-back distances
    for (double t : {view.tMin, view.tMax})
        for (double s : {sNear, sFar}) lag = std::max(lag, std::abs(t - s));
    double contraction = b.gammaMinusOne() / b.gamma() * radius;  // (1 − 1/γ) r
    e.angle = (speed * lag + contraction) / std::max(sNear, radius);
    // A moving camera sees a world angle dθ as dθ′ = dθ / D_c, up to √((1+|β_c|)/(1−|β_c|)) times
    // larger (looking back along its motion).
    if (view.cameraSpeed > 0) e.angle *= std::sqrt((1 + view.cameraSpeed) / (1 - view.cameraSpeed));
    return e;
}

MotionAtRest applyMotionTolerance(SceneDesc& desc, const ViewRange& view, double tolerance) {
    MotionAtRest out;
    if (!(tolerance > 0)) return out;
    // Groups by exact β, as the scene groups them (core/scene.cpp), with their t = 0 bounds.
    struct Group {
        Vec3 beta, lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    };
    std::vector<Group> groups;
    auto same = [](const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
    for (const MeshDesc& m : desc.meshes) {
        if (lengthSquared(m.velocity) == 0) continue;
        auto g = std::find_if(groups.begin(), groups.end(), [&](const Group& x) { return same(x.beta, m.velocity); });
        if (g == groups.end()) g = groups.insert(groups.end(), Group{m.velocity});
        for (size_t k = 0; k + 2 < m.positions.size(); k += 3)
            for (int c = 0; c < 3; ++c) {
                g->lo[c] = std::min(g->lo[c], double(m.positions[k + c]));
                g->hi[c] = std::max(g->hi[c], double(m.positions[k + c]));
            }
    }
    for (const Group& g : groups) {
        MotionEffect e = motionEffect(g.beta, (g.lo + g.hi) * 0.5, 0.5 * length(g.hi - g.lo), view);
        if (e.radiance > tolerance || e.angle > tolerance) continue;
        out.velocities.push_back(g.beta);
        for (MeshDesc& m : desc.meshes)
            if (same(m.velocity, g.beta)) {
                m.velocity = Vec3();
                if (std::find(out.nodes.begin(), out.nodes.end(), m.nodeName) == out.nodes.end())
                    out.nodes.push_back(m.nodeName);
            }
    }
    return out;
}

}  // namespace terrell
