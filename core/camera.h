// Pinhole perspective or orthographic camera, at rest in its own frame, which moves through the
// world at the camera's velocity β_c (physics.md 10). Rays are made in the camera's frame — its
// orientation, field of view and image — and carried into the world by the one frame change
// everything else uses (core/lorentz.h): a camera at rest is the world frame, exactly.
#pragma once
#include <cmath>
#include <optional>

#include "core/lorentz.h"
#include "core/scene_desc.h"

namespace terrell {

// A camera ray as the null line of physics.md 4.1: origin event (t, o) and look direction d in
// the world, and ρ = ν_world / ν_camera of the photon arriving along it (1 for a camera at rest).
// A path carries the camera's wavelengths into the world as λ_world = λ_camera / ρ and its
// radiance back by ρ⁻⁵ (FrameChange::radianceFactor).
struct CameraRay {
    Event origin;
    Vec3 direction;
    double rho = 1.0;
    FrameChange toWorld() const { return {direction, rho}; }
};

class Camera {
public:
    Camera() = default;
    // time: the world time t_c of the exposure; the camera is then at desc.positionAt(t_c).
    Camera(const CameraDesc& desc, int width, int height, double time);

    // (px, py) in raster space: [0, width) × [0, height), y down.
    CameraRay generateRay(double px, double py) const;
    const CameraDesc& desc() const { return desc_; }
    double time() const { return time_; }
    // The exposure event in the world, (t_c, x_c(t_c)): where a pinhole's rays start.
    const Event& exposure() const { return exposure_; }
    // World -> the camera's rest frame (the identity at rest).
    const Boost& frame() const { return frame_; }
    bool moving() const { return !frame_.isIdentity(); }
    // How far from exposure().x, and how far in world time from t_c, rays can start: 0 for a
    // pinhole; for an orthographic camera its image plane's half diagonal r, simultaneous in the
    // camera's frame, so up to γ r away and γ |β_c| r earlier or later in the world.
    double apertureRadius() const;
    double apertureTimeSpread() const;

    // Where a look direction of the camera's frame falls on the image of a perspective camera:
    // raster (px, py), or nothing when it is behind the camera or outside the image.
    std::optional<Vec2> rasterOf(const Vec3& cameraLook) const;
    // The solid angle in the camera's frame of one pixel (one unit of raster area) at a look
    // direction of a perspective camera: the film's pixel value of a point source of
    // irradiance E seen there is E / pixelSolidAngle.
    double pixelSolidAngle(const Vec3& cameraLook) const;

private:
    CameraDesc desc_;
    int width_ = 1, height_ = 1;
    double time_ = 0;
    Event exposure_;
    Boost frame_;
    double halfW_ = 1, halfH_ = 1;  // image-plane half extents at distance 1 (or ortho mags)
};

}  // namespace terrell
