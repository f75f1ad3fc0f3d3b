// One velocity group (physics.md 1): every node sharing one β shares one inertial rest frame.
// Rest coordinates are those of the boost about the world origin event; a body whose pivot is
// p0 sits at its rest position v + ((γ−1)/β²)(β·p0)β, i.e. its pivot event (0, p0) boosted
// (physics.md 2), so one BVH serves every body of the group whatever its pivot.
#pragma once
#include <limits>
#include <vector>

#include "core/lorentz.h"

namespace terrell {

class VelocityGroup {
public:
    explicit VelocityGroup(const Vec3& beta,
                           double windowBegin = -std::numeric_limits<double>::infinity(),
                           double windowEnd = std::numeric_limits<double>::infinity())
        : boost_(beta), begin_(windowBegin), end_(windowEnd) {}

    const Boost& boost() const { return boost_; }
    // The world times [begin, end) at which its bodies move so (a piece of their world lines,
    // physics.md 13); (−∞, ∞) for uniform motion.
    double windowBegin() const { return begin_; }
    double windowEnd() const { return end_; }
    bool windowed() const { return begin_ > -std::numeric_limits<double>::infinity() || end_ < std::numeric_limits<double>::infinity(); }
    bool isMoving() const { return !boost_.isIdentity(); }
    // Where a body authored with pivot p0 sits in this rest frame, relative to its world-matrix
    // placement (physics.md 2).
    Vec3 restShift(const Vec3& pivot) const;

    // World-frame bounds at t = 0 of the group's bodies as authored (rest shapes at their
    // pivots), and the meshes that belong to it.
    void add(int mesh, const Vec3& lo, const Vec3& hi);
    const Vec3& worldMin() const { return lo_; }
    const Vec3& worldMax() const { return hi_; }
    const std::vector<int>& meshes() const { return meshes_; }

private:
    Boost boost_;
    double begin_, end_;
    Vec3 lo_{1e300, 1e300, 1e300}, hi_{-1e300, -1e300, -1e300};
    std::vector<int> meshes_;
};

}  // namespace terrell
