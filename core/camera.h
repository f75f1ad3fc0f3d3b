// Pinhole perspective or orthographic camera, at rest in the world frame (physics.md 1).
#pragma once
#include <cmath>

#include "core/lorentz.h"
#include "core/scene_desc.h"

namespace terrell {

// A camera ray as the null line of physics.md 4.1: origin event (t_c, o), look direction d.
struct CameraRay {
    Event origin;
    Vec3 direction;
};

class Camera {
public:
    Camera() = default;
    Camera(const CameraDesc& desc, int width, int height, double time);

    // (px, py) in raster space: [0, width) × [0, height), y down.
    CameraRay generateRay(double px, double py) const;
    const CameraDesc& desc() const { return desc_; }
    double time() const { return time_; }
    // How far from desc().position rays can start: 0 for a pinhole, the image plane's half
    // diagonal for an orthographic camera.
    double apertureRadius() const {
        return desc_.perspective ? 0.0 : std::sqrt(halfW_ * halfW_ + halfH_ * halfH_);
    }

private:
    CameraDesc desc_;
    int width_ = 1, height_ = 1;
    double time_ = 0;
    double halfW_ = 1, halfH_ = 1;  // image-plane half extents at distance 1 (or ortho mags)
};

}  // namespace terrell
