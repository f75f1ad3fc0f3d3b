#include "core/camera.h"

#include <cmath>

namespace terrell {

Camera::Camera(const CameraDesc& desc, int width, int height, double time)
    : desc_(desc), width_(width), height_(height), time_(time) {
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

CameraRay Camera::generateRay(double px, double py) const {
    double sx = (2.0 * px / width_ - 1.0) * halfW_;
    double sy = (1.0 - 2.0 * py / height_) * halfH_;
    if (desc_.perspective) {
        Vec3 d = normalize(desc_.forward + desc_.right * sx + desc_.up * sy);
        return {{time_, desc_.position}, d};
    }
    Vec3 o = desc_.position + desc_.right * sx + desc_.up * sy;
    return {{time_, o}, desc_.forward};
}

}  // namespace terrell
