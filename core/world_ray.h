// The backward null ray X(s) = (t − s, x + s d) of physics.md 4.1, in the world (the scene's
// frame): a camera ray, a bounce or a shadow ray.
#pragma once
#include "core/event.h"
#include "core/frame_change.h"

namespace terrell {

// When the ray starts on a surface, that surface's group, its position in that group's BVH
// (offset off the surface), the time that BVH was placed at and the ray's direction there ride
// along: the ray does not re-hit where it starts, and the query does not boost the direction
// into the origin's frame a second time.
struct WorldRay {
    Event origin;
    Vec3 direction;             // unit look direction d, world frame
    int originGroup = -1;
    Vec3 originBvh;             // origin in originGroup's BVH, offset along the normal
    double originPlacement = 0; // placement time of originGroup's BVH for that position
    // d in originGroup's BVH and ρ = ν_BVH/ν_world (VisibilityStrategy::bvhLook), when
    // originGroup >= 0.
    FrameChange directionBvh;
};

}  // namespace terrell
