// Light sources: KHR punctual lights and the environment (at rest in the world frame) and the
// triangles of emissive meshes (at rest in their group's frame), and the choice among them
// for next-event estimation.
#pragma once
#include <vector>

#include "core/distribution.h"
#include "core/lorentz.h"
#include "core/scene_desc.h"

namespace terrell {

struct TriangleLight {
    int mesh = -1;
    int prim = -1;
    double area = 0;  // rest-frame area
};

enum class LightType { Punctual, Triangle, Environment };

struct LightRef {
    LightType type;
    int index;  // into Scene::punctualLights() or Scene::triangleLights(); unused for the sky
};

class Scene;

// Where next-event estimation happens: the shading point's world event and the frame its body
// is shaded in (the Doppler rule's), which together say how a moving emitter's light arrives.
struct LightReceiver {
    Event event;
    const Boost* frame = nullptr;  // world -> shading frame
};

// Chooses the light for next-event estimation, among the lights the render's visibility
// strategy can sample: outside the exact light cone a moving emitter has no rest frame to be
// sampled in at a known time, so it gets probability 0 and is found by BSDF sampling alone
// (MIS then gives such a hit full weight).
//
// By power: a scene whose sampled lights all rest in the world picks by rest-frame power, the
// same at every shading point, at no cost. A moving emitter delivers its power beamed: at a
// receiver where its photons arrive with ν_receiver/ν_emitter = D, the irradiance is D² times
// what the same emitter at rest would give at the same rest-frame distance (bolometric
// radiance × D⁴, solid angle × D⁻², physics.md 4.3) — up to 19× ahead of a body at β = 0.9 and
// 1/19 behind it, so rest-power picking starves the receivers it beams onto and they sparkle.
// Each moving emitting group is then one class, chosen with probability
// ½ P_c / Σ P + ½ P_c D_c² / Σ P D², D_c taken along the look towards the group's centre as
// the receiver sees it (its retarded position); the world's lights are one class with D = 1.
// The rest-power half keeps every light's probability at least half of what rest power gives
// it, whatever the centre misses on a large or near body. Within a class, by rest power.
class LightSampler {
public:
    LightSampler(const Scene& scene, bool movingEmitters);
    bool empty() const { return empty_; }
    struct Choice {
        size_t light;        // index into Scene::lights()
        double probability;  // of choosing it, at this receiver
    };
    // The light for u in [0, 1).
    Choice sample(double u, const LightReceiver& r) const;
    double probability(size_t lightIndex, const LightReceiver& r) const;

private:
    // The lights of one velocity group (or the world's), picked by rest power among themselves.
    struct LightClass {
        std::vector<size_t> lights;
        Distribution1D byPower;
        double power = 0;
        const Boost* frame = nullptr;  // world -> the emitters' rest frame; null for the world
        Vec3 centreAtZero;             // world position at t = 0 of the group's centre
    };
    // The classes' probabilities at r, into `p` (one per class).
    void classProbabilities(const LightReceiver& r, std::vector<double>& p) const;

    Distribution1D restPower_;         // all lights; the whole story when nothing sampled moves
    std::vector<LightClass> classes_;  // empty when nothing sampled moves
    std::vector<int> classOf_;         // per light
    std::vector<double> withinClass_;  // per light: its probability inside its class
    bool empty_ = true;
};

// Spot falloff of KHR_lights_punctual: smooth between the outer and inner cone.
double spotAttenuation(const LightDesc& light, const Vec3& directionFromLight);

}  // namespace terrell
