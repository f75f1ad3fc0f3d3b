#include "core/lights.h"

#include <algorithm>
#include <cmath>

#include "core/scene.h"

namespace terrell {

LightSampler::LightSampler(const Scene& scene, bool movingEmitters) {
    std::vector<double> power = scene.lightPowers();
    // The velocity group of each light: -1 for the world's (punctual lights, the sky).
    std::vector<int> group(power.size(), -1);
    for (size_t i = 0; i < power.size(); ++i) {
        const LightRef& ref = scene.lights()[i];
        if (ref.type != LightType::Triangle) continue;
        const RestMesh& m = scene.meshes()[scene.triangleLights()[ref.index].mesh];
        if (!scene.groups()[m.group].isMoving()) continue;
        if (!movingEmitters) power[i] = 0;
        else if (power[i] > 0) group[i] = m.group;  // a dark one stays with the world's: p = 0
    }
    restPower_ = Distribution1D(power);
    empty_ = restPower_.empty();
    bool anyMoving = false;
    for (int g : group) anyMoving = anyMoving || g >= 0;
    if (!anyMoving) return;

    // One class per moving group with sampled emitters, the world's lights first.
    std::vector<int> classOfGroup(scene.groups().size(), -1);
    classes_.emplace_back();
    classOf_.assign(power.size(), 0);
    for (size_t i = 0; i < power.size(); ++i) {
        int g = group[i];
        if (g >= 0 && classOfGroup[size_t(g)] < 0) {
            classOfGroup[size_t(g)] = int(classes_.size());
            classes_.emplace_back();
            classes_.back().frame = &scene.groups()[size_t(g)].boost();
        }
        classOf_[i] = g >= 0 ? classOfGroup[size_t(g)] : 0;
        classes_[size_t(classOf_[i])].lights.push_back(i);
    }
    withinClass_.assign(power.size(), 0.0);
    for (LightClass& c : classes_) {
        std::vector<double> w;
        for (size_t i : c.lights) w.push_back(power[i]);
        c.byPower = Distribution1D(w);
        for (double x : w) c.power += x;
        for (size_t k = 0; k < c.lights.size(); ++k) withinClass_[c.lights[k]] = c.byPower.probability(k);
        if (!c.frame) continue;
        // The centre of the emitters' rest-frame bounds, and where it is in the world at t = 0:
        // the rest event (τ, ξ) with t = γ (τ + β·ξ) = 0.
        Vec3 lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
        for (size_t i : c.lights) {
            const TriangleLight& tl = scene.triangleLights()[size_t(scene.lights()[i].index)];
            const RestMesh& m = scene.meshes()[size_t(tl.mesh)];
            for (int k = 0; k < 3; ++k) {
                Vec3 v = m.vertex(m.indices[size_t(3 * tl.prim + k)]);
                for (int a = 0; a < 3; ++a) {
                    lo[a] = std::min(lo[a], v[a]);
                    hi[a] = std::max(hi[a], v[a]);
                }
            }
        }
        Vec3 xi = (lo + hi) * 0.5;
        c.centreAtZero = c.frame->toWorld({-dot(c.frame->beta(), xi), xi}).x;
    }
}

void LightSampler::classProbabilities(const LightReceiver& r, std::vector<double>& p) const {
    p.resize(classes_.size());
    double total = 0, beamedTotal = 0;
    for (size_t c = 0; c < classes_.size(); ++c) {
        const LightClass& k = classes_[c];
        double d2 = 1;
        if (k.frame) {
            Vec3 q = apparentPosition(k.centreAtZero, k.frame->beta(), r.event.x, r.event.t);
            Vec3 look = q - r.event.x;
            double len = length(look);
            if (len > 0) {
                look = look / len;
                // D = ν_receiver/ν_emitter = (ν_receiver/ν_world) / (ν_emitter/ν_world).
                double d = r.frame->lookToRest(look).rho / k.frame->lookToRest(look).rho;
                d2 = d * d;
            }
        }
        p[c] = k.power * d2;
        total += k.power;
        beamedTotal += p[c];
    }
    for (size_t c = 0; c < classes_.size(); ++c)
        p[c] = 0.5 * classes_[c].power / total + 0.5 * p[c] / beamedTotal;
}

LightSampler::Choice LightSampler::sample(double u, const LightReceiver& r) const {
    if (classes_.empty()) {
        size_t i = restPower_.sample(u);
        return {i, restPower_.probability(i)};
    }
    thread_local std::vector<double> p;
    classProbabilities(r, p);
    size_t c = 0;
    double below = 0;
    while (c + 1 < p.size() && (p[c] == 0 || u >= below + p[c])) below += p[c++];
    double remapped = std::clamp((u - below) / p[c], 0.0, 0x1.fffffffffffffp-1);
    const LightClass& k = classes_[c];
    size_t j = k.byPower.sample(remapped);
    return {k.lights[j], p[c] * k.byPower.probability(j)};
}

double LightSampler::probability(size_t i, const LightReceiver& r) const {
    if (classes_.empty()) return restPower_.probability(i);
    thread_local std::vector<double> p;
    classProbabilities(r, p);
    return p[size_t(classOf_[i])] * withinClass_[i];
}

double spotAttenuation(const LightDesc& light, const Vec3& w) {
    if (light.kind != LightKind::Spot) return 1.0;
    double cosOuter = std::cos(light.outerConeAngle), cosInner = std::cos(light.innerConeAngle);
    double cd = dot(light.direction, w);
    if (cd <= cosOuter) return 0.0;
    if (cd >= cosInner || cosInner <= cosOuter) return 1.0;
    double t = (cd - cosOuter) / (cosInner - cosOuter);
    return t * t;  // the falloff the glTF extension's reference implementation uses
}

}  // namespace terrell
