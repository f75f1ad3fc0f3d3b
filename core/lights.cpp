#include "core/lights.h"

#include <cmath>

#include "core/scene.h"

namespace terrell {

LightSampler::LightSampler(const Scene& scene, bool movingEmitters) {
    std::vector<double> power = scene.lightPowers();
    if (!movingEmitters)
        for (size_t i = 0; i < power.size(); ++i) {
            const LightRef& ref = scene.lights()[i];
            if (ref.type != LightType::Triangle) continue;
            const RestMesh& m = scene.meshes()[scene.triangleLights()[ref.index].mesh];
            if (scene.groups()[m.group].isMoving()) power[i] = 0;
        }
    distribution_ = Distribution1D(power);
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
