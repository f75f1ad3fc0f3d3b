#include "core/lights.h"

#include <cmath>

namespace terrell {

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
