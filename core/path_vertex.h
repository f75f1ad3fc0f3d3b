// One vertex of a camera path, built in place at every bounce (what pbrt-v4 calls a
// SurfaceInteraction): the visibility strategy writes where the ray met the surface (the world
// event, the BVH's frame, the rest geometry), then the Doppler rule the frame it is shaded in
// (physics.md 4.4 step 1). The integrator keeps one and rewrites it, so a bounce costs no
// record copied from another; a frame change that is the identity writes what it copies.
#pragma once
#include "core/rest_frame_hit.h"
#include "core/shading_point.h"

namespace terrell {

struct PathVertex {
    RestFrameHit hit;
    ShadingPoint shading;
};

}  // namespace terrell
