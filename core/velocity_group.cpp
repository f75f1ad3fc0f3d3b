#include "core/velocity_group.h"

#include <algorithm>

namespace terrell {

Vec3 VelocityGroup::restShift(const Vec3& pivot) const {
    if (boost_.isIdentity()) return {};
    double coeff = boost_.gammaMinusOne() / lengthSquared(boost_.beta());
    return boost_.beta() * (coeff * dot(boost_.beta(), pivot));
}

void VelocityGroup::add(int mesh, const Vec3& lo, const Vec3& hi) {
    meshes_.push_back(mesh);
    for (int c = 0; c < 3; ++c) {
        lo_[c] = std::min(lo_[c], lo[c]);
        hi_[c] = std::max(hi_[c], hi[c]);
    }
}

}  // namespace terrell
