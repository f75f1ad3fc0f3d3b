// Light sources: KHR punctual lights and the environment (at rest in the world frame) and the
// triangles of emissive meshes (at rest in their group's frame). One distribution chooses
// among them by estimated power for next-event estimation.
#pragma once
#include <vector>

#include "core/distribution.h"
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

// Chooses the light for next-event estimation by power, among the lights the render's
// visibility strategy can sample: outside the exact light cone a moving emitter has no rest
// frame to be sampled in at a known time, so it gets probability 0 and is found by BSDF
// sampling alone (MIS then gives such a hit full weight).
class LightSampler {
public:
    LightSampler(const Scene& scene, bool movingEmitters);
    bool empty() const { return distribution_.empty(); }
    // Index into Scene::lights() for u in [0, 1).
    size_t sample(double u) const { return distribution_.sample(u); }
    double probability(size_t lightIndex) const { return distribution_.probability(lightIndex); }

private:
    Distribution1D distribution_;
};

// Spot falloff of KHR_lights_punctual: smooth between the outer and inner cone.
double spotAttenuation(const LightDesc& light, const Vec3& directionFromLight);

}  // namespace terrell
