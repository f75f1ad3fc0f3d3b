// A body's world line as uniform pieces (docs/physics.md 13): what a glTF translation channel
// with LINEAR (or CUBICSPLINE, split) interpolation describes once its keyframe times are in
// world time. Each piece is a uniform motion that a velocity group renders, valid for a window
// of world time.
#pragma once
#include <string>
#include <vector>

#include "core/vecmath.h"

namespace terrell {

struct WorldLinePiece {
    double begin, end;  // the window [begin, end) of world time; ±infinity at the ends
    Vec3 beta;          // the velocity in the window
    Vec3 pivotAtZero;   // where the pivot would be at world time 0 moving with beta (§2's p0)
    Vec3 positionAt(double t) const { return pivotAtZero + beta * t; }
};

class WorldLine {
public:
    // Keyframes at world times t_k (strictly increasing) and positions p_k, linear between
    // them and at rest before the first and after the last, as glTF's samplers clamp.
    // Consecutive spans of one uniform motion (the same β and p0) are one piece, so an
    // animation at constant velocity is one moving piece between two at rest.
    // InputError "<where>: keyframe K: ..." when a piece reaches |β| >= 1 or the times do not
    // increase.
    static WorldLine linear(const std::vector<double>& times, const std::vector<Vec3>& positions,
                            const std::string& where);
    // A cubic Hermite spline (glTF CUBICSPLINE: per keyframe an in-tangent, a value and an
    // out-tangent, tangents per unit of world time) split into linear pieces whose chords
    // stay within `tolerance` (world units) of the curve, then as linear().
    static WorldLine cubic(const std::vector<double>& times, const std::vector<Vec3>& inTangents,
                           const std::vector<Vec3>& values, const std::vector<Vec3>& outTangents,
                           double tolerance, const std::string& where);

    const std::vector<WorldLinePiece>& pieces() const { return pieces_; }
    // The piece whose window holds world time t.
    const WorldLinePiece& at(double t) const;
    Vec3 positionAt(double t) const { return at(t).positionAt(t); }

private:
    void add(const WorldLinePiece& piece);  // merged into the last when it continues its motion
    std::vector<WorldLinePiece> pieces_;
};

}  // namespace terrell
