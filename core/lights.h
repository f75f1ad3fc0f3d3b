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

// Spot falloff of KHR_lights_punctual: smooth between the outer and inner cone.
double spotAttenuation(const LightDesc& light, const Vec3& directionFromLight);

}  // namespace terrell
