// A point of spacetime in one frame (physics.md 3): c = 1, so time is in the scene's units of
// length. Boosts (core/lorentz.h) map events between the world and a body's or camera's frame.
#pragma once
#include "core/vecmath.h"

namespace terrell {

struct Event {
    double t = 0;
    Vec3 x;
};

}  // namespace terrell
