// "Model no more than a scene needs": a velocity group whose every effect on the image stays
// below a tolerance is rendered at rest, so it costs no boost and no BVH query of its own.
//
// A group moving at |β| can change, relative to the same bodies at rest,
//   radiance by at most D⁵ − 1, with D = √((1+|β|)/(1−|β|)) the largest Doppler factor
//     (physics.md 4.2–4.3: L_world = D⁵ L_rest(Dλ); the colour shift, D − 1, is smaller);
//   the apparent place of a body by its displacement between t = 0, where it is authored, and
//     the time the camera sees it, |β| max |t_c − s| over the look-back distances s to its
//     bounds and the camera times of the render, plus its Lorentz contraction (1 − 1/γ) r,
//     seen from the camera as an angle: displacement / distance.
// When both are at most `tolerance` (relative, and radians), its β is set to zero. At the
// default 1e-4 that is under a tenth of a pixel at 640 pixels across a 1-radian field of view,
// and a radiance change far below the noise of any render; `--tolerance 0` models every β.
#pragma once
#include <string>
#include <vector>

#include "core/scene_desc.h"

namespace terrell {

struct ViewRange;

struct MotionAtRest {
    std::vector<Vec3> velocities;   // the β of each group rendered at rest
    std::vector<std::string> nodes; // the nodes they moved
};

// The largest relative radiance change and apparent angular displacement that a body moving
// at β within the sphere (centre, radius) at t = 0 can show to the camera events of `view`.
struct MotionEffect {
    double radiance = 0, angle = 0;
};
MotionEffect motionEffect(const Vec3& beta, const Vec3& centre, double radius, const ViewRange& view);

// Sets to zero the velocity of every group of `desc` whose motionEffect stays within tolerance.
MotionAtRest applyMotionTolerance(SceneDesc& desc, const ViewRange& view, double tolerance);

}  // namespace terrell
