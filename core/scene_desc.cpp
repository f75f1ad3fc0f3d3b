#include "core/scene_desc.h"

namespace terrell {

bool MaterialDesc::isEmissive() const {
    if (hasSpectralEmission) return !emission.isBlack();
    return emissiveStrength > 0 &&
           (emissiveFactor[0] > 0 || emissiveFactor[1] > 0 || emissiveFactor[2] > 0);
}

}  // namespace terrell
