#include "core/lights.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/rest_frame_hit.h"
#include "core/scene.h"

namespace terrell {

LightSampler::LightSampler(const Scene& scene, bool movingEmitters) {
    std::vector<double> power = scene.lightPowers();
    // The class of each light: 0 for the world's, else one per (moving group, material).
    std::vector<int> cls(power.size(), 0);
    std::vector<double> area(power.size(), 0.0);  // TriangleLight::powerPerLuminance
    std::map<std::pair<int, int>, int> classOfGroupMaterial;
    std::vector<int> bodyOfGroup(scene.groups().size(), -1);
    classes_.emplace_back();
    for (size_t i = 0; i < power.size(); ++i) {
        const LightRef& ref = scene.lights()[i];
        if (ref.type != LightType::Triangle) continue;
        const TriangleLight& tl = scene.triangleLights()[size_t(ref.index)];
        const RestMesh& m = scene.meshes()[size_t(tl.mesh)];
        if (!scene.groups()[size_t(m.group)].isMoving()) continue;
        if (!movingEmitters) {
            power[i] = 0;
            continue;
        }
        const Material& mat = scene.materialOf(m);
        area[i] = tl.powerPerLuminance;
        auto [it, added] = classOfGroupMaterial.try_emplace({m.group, m.material}, int(classes_.size()));
        if (added) {
            if (bodyOfGroup[size_t(m.group)] < 0) {
                bodyOfGroup[size_t(m.group)] = int(bodies_.size());
                bodies_.push_back({&scene.groups()[size_t(m.group)].boost(), Vec3()});
            }
            LightClass c;
            c.body = bodyOfGroup[size_t(m.group)];
            c.shifted.resize(kCount);
            for (int k = 0; k < kCount; ++k) {
                double D = std::exp2(k * kStep - kRange);
                c.shifted[size_t(k)] = D * D * D * mat.emittedLuminance(D);  // × area below
            }
            classes_.push_back(std::move(c));
        }
        cls[i] = it->second;
    }
    restPower_ = Distribution1D(power);
    empty_ = restPower_.empty();
    if (bodies_.empty()) {
        classes_.clear();
        return;
    }

    classOf_ = cls;
    withinClass_.assign(power.size(), 0.0);
    for (size_t i = 0; i < power.size(); ++i) classes_[size_t(cls[i])].lights.push_back(i);
    std::vector<Vec3> lo(bodies_.size(), Vec3(1e300, 1e300, 1e300)), hi(bodies_.size(), Vec3(-1e300, -1e300, -1e300));
    for (size_t c = 0; c < classes_.size(); ++c) {
        LightClass& k = classes_[c];
        // The world's lights by power; a moving material's by area (its luminance is one), so
        // that one dark at rest but bright when shifted is still chosen.
        std::vector<double> w;
        double classArea = 0;
        for (size_t i : k.lights) {
            w.push_back(k.body < 0 ? power[i] : area[i]);
            k.power += power[i];
            classArea += area[i];
        }
        k.byPower = Distribution1D(w);
        for (size_t j = 0; j < k.lights.size(); ++j) withinClass_[k.lights[j]] = k.byPower.probability(j);
        for (double& p : k.shifted) p *= classArea;
        if (k.body < 0) continue;
        for (size_t i : k.lights) {
            const TriangleLight& tl = scene.triangleLights()[size_t(scene.lights()[i].index)];
            const RestMesh& m = scene.meshes()[size_t(tl.mesh)];
            for (int v = 0; v < 3; ++v) {
                Vec3 x = m.vertex(m.indices[size_t(3 * tl.prim + v)]);
                for (int a = 0; a < 3; ++a) {
                    lo[size_t(k.body)][a] = std::min(lo[size_t(k.body)][a], x[a]);
                    hi[size_t(k.body)][a] = std::max(hi[size_t(k.body)][a], x[a]);
                }
            }
        }
    }
    // Each body's centre in its rest frame, and where it is in the world at t = 0: the rest
    // event (τ, ξ) with t = γ (τ + β·ξ) = 0.
    for (size_t b = 0; b < bodies_.size(); ++b) {
        Vec3 xi = (lo[b] + hi[b]) * 0.5;
        bodies_[b].centreAtZero = bodies_[b].frame->toWorld({-dot(bodies_[b].frame->beta(), xi), xi}).x;
    }
    // Emitters dark at rest can still be chosen where they arrive shifted into the visible.
    bool anyShifted = false;
    for (const LightClass& k : classes_)
        for (double p : k.shifted) anyShifted = anyShifted || p > 0;
    empty_ = restPower_.empty() && !anyShifted;
}

double LightSampler::powerAt(const LightClass& c, double x) const {
    int k = std::min(kCount - 2, int(x));
    return c.shifted[size_t(k)] + (c.shifted[size_t(k) + 1] - c.shifted[size_t(k)]) * (x - k);
}

void LightSampler::at(const LightReceiver& r, AtReceiver* out) const {
    AtReceiver& here = *out;
    here.size_ = 0;
    if (classes_.empty()) return;
    here.size_ = classes_.size();
    if (here.size_ > AtReceiver::kInline) here.more_.resize(here.size_ - AtReceiver::kInline);
    auto slot = [&](size_t c) -> double& {
        return c < AtReceiver::kInline ? here.inline_[c] : here.more_[c - AtReceiver::kInline];
    };
    // Each body's D as a position on the tables' grid (log₂ D), worked out once for its classes.
    thread_local std::vector<double> D;
    D.assign(bodies_.size(), kRange / kStep);
    for (size_t b = 0; b < bodies_.size(); ++b) {
        const MovingBody& body = bodies_[b];
        Vec3 q = apparentPosition(body.centreAtZero, body.frame->beta(), r.event.x, r.event.t);
        Vec3 look = q - r.event.x;
        double len = length(look);
        // D = ν_receiver/ν_emitter = (ν_receiver/ν_world) / (ν_emitter/ν_world).
        if (len <= 0) continue;
        double d = r.frame->lookToRest(look / len).rho / body.frame->lookToRest(look / len).rho;
        D[b] = std::clamp((std::log2(d) + kRange) / kStep, 0.0, double(kCount - 1));
    }
    double rest = 0, shifted = 0;
    for (size_t c = 0; c < classes_.size(); ++c) {
        const LightClass& k = classes_[c];
        slot(c) = k.body < 0 ? k.power : powerAt(k, D[size_t(k.body)]);
        rest += k.power;
        shifted += slot(c);
    }
    // Either half alone when the other has nothing (a scene whose only moving emitters are
    // dark at rest, or a receiver that sees every emitter shifted out of the visible).
    const double restShare = rest > 0 ? (shifted > 0 ? 0.5 : 1.0) : 0.0;
    for (size_t c = 0; c < classes_.size(); ++c)
        slot(c) = (rest > 0 ? restShare * classes_[c].power / rest : 0.0) +
                  (shifted > 0 ? (1 - restShare) * slot(c) / shifted : 0.0);
}

LightSampler::Choice LightSampler::sample(double u, const AtReceiver& here) const {
    if (classes_.empty()) {
        size_t i = restPower_.sample(u);
        return {i, restPower_.probability(i)};
    }
    size_t c = 0;
    double below = 0;
    while (c + 1 < here.size_ && (here[c] == 0 || u >= below + here[c])) below += here[c++];
    if (here[c] == 0) return {0, 0.0};  // nothing this receiver can see: no light sample
    double remapped = std::clamp((u - below) / here[c], 0.0, 0x1.fffffffffffffp-1);
    const LightClass& k = classes_[c];
    size_t j = k.byPower.sample(remapped);
    return {k.lights[j], here[c] * k.byPower.probability(j)};
}

double LightSampler::probability(size_t i, const AtReceiver& here) const {
    if (classes_.empty()) return restPower_.probability(i);
    return here[size_t(classOf_[i])] * withinClass_[i];
}

double spotFalloff(double cd, double cosOuter, double cosInner) {
    if (cd <= cosOuter) return 0.0;
    if (cd >= cosInner || cosInner <= cosOuter) return 1.0;
    double t = (cd - cosOuter) / (cosInner - cosOuter);
    return t * t;  // the falloff the glTF extension's reference implementation uses
}

PunctualLight::PunctualLight(const LightDesc& desc)
    : desc_(&desc), cosOuter_(std::cos(desc.outerConeAngle)), cosInner_(std::cos(desc.innerConeAngle)) {}

bool PunctualLight::illuminate(const Vec3& x, Incidence* out) const {
    const LightDesc& light = *desc_;
    if (light.kind == LightKind::Directional) {
        *out = {-light.direction, std::numeric_limits<double>::infinity(), 1.0};
        return true;
    }
    Vec3 toLight = light.position - x;
    double d2 = lengthSquared(toLight);
    if (d2 == 0) return false;
    out->distance = std::sqrt(d2);
    out->look = toLight / out->distance;
    double spot = light.kind == LightKind::Spot
                      ? spotFalloff(dot(light.direction, -out->look), cosOuter_, cosInner_)
                      : 1.0;
    if (light.range > 0 && out->distance > light.range) return false;
    if (spot == 0) return false;
    out->falloff = 1 / d2 * spot;
    return true;
}

TriangleLight::Point TriangleLight::sample(const RestMesh& m, const Vec2& u) const {
    uint32_t i0 = m.indices[3 * prim], i1 = m.indices[3 * prim + 1], i2 = m.indices[3 * prim + 2];
    double su = std::sqrt(u.x), b0 = 1 - su, b1 = u.y * su, b2 = 1 - b0 - b1;
    Point p;
    p.position = m.vertex(i0) * b0 + m.vertex(i1) * b1 + m.vertex(i2) * b2;
    p.normal = triangleNormal(m, prim);
    if (!m.uvs.empty())
        p.uv = {m.uvs[2 * i0] * b0 + m.uvs[2 * i1] * b1 + m.uvs[2 * i2] * b2,
                m.uvs[2 * i0 + 1] * b0 + m.uvs[2 * i1 + 1] * b1 + m.uvs[2 * i2 + 1] * b2};
    return p;
}

}  // namespace terrell
