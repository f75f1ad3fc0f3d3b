#include "core/camera.h"

#include <cmath>

namespace terrell {

Camera::Camera(const CameraDesc& desc, int width, int height, double time)
    : desc_(desc), width_(width), height_(height), time_(time),
      exposure_{time, desc.positionAt(time)}, frame_(desc.velocity) {
    double aspect = double(width) / double(height);
    if (desc.perspective) {
        halfH_ = std::tan(0.5 * desc.yfov);
        halfW_ = halfH_ * aspect;
    } else {
        // glTF: xmag/ymag are half extents; the image's aspect wins over a mismatched xmag.
        halfH_ = desc.ymag;
        halfW_ = desc.ymag * aspect;
    }
}

double Camera::apertureRadius() const {
    if (desc_.perspective) return 0.0;
    return frame_.gamma() * std::sqrt(halfW_ * halfW_ + halfH_ * halfH_);
}

double Camera::apertureTimeSpread() const { return apertureRadius() * length(frame_.beta()); }

CameraRay Camera::generateRay(double px, double py) const {
    double sx = (2.0 * px / width_ - 1.0) * halfW_;
    double sy = (1.0 - 2.0 * py / height_) * halfH_;
    if (desc_.perspective) {
        Vec3 d = normalize(desc_.forward + desc_.right * sx + desc_.up * sy);
        if (!moving()) return {exposure_, d};
        // The camera's look, aberrated into the world; ρ = γ(1 − β_c·d) (physics.md 10).
        FrameChange look = frame_.lookToWorld(d);
        return {exposure_, look.direction, look.rho};
    }
    if (!moving()) return {{time_, exposure_.x + desc_.right * sx + desc_.up * sy}, desc_.forward};
    // The image plane is simultaneous in the camera's frame, not in the world's.
    Event offset = frame_.toWorld({0.0, desc_.right * sx + desc_.up * sy});
    FrameChange look = frame_.lookToWorld(desc_.forward);
    return {{time_ + offset.t, exposure_.x + offset.x}, look.direction, look.rho};
}

std::optional<Vec2> Camera::rasterOf(const Vec3& d) const {
    const double z = dot(d, desc_.forward);
    if (!desc_.perspective || !(z > 0)) return std::nullopt;
    const double sx = dot(d, desc_.right) / z, sy = dot(d, desc_.up) / z;
    const Vec2 r{(sx / halfW_ + 1.0) * 0.5 * width_, (1.0 - sy / halfH_) * 0.5 * height_};
    if (!(r.x >= 0 && r.x < width_ && r.y >= 0 && r.y < height_)) return std::nullopt;
    return r;
}

double Camera::pixelSolidAngle(const Vec3& d) const {
    // dΩ = cos³θ dA on the image plane at distance 1; a pixel is (2 halfW / width) × (2 halfH /
    // height) of it.
    const double cosTheta = dot(d, desc_.forward) / length(d);
    return cosTheta * cosTheta * cosTheta * (4.0 * halfW_ * halfH_) / (double(width_) * height_);
}

}  // namespace terrell
