#include "core/world_line.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "util/error.h"

namespace terrell {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

Vec3 hermite(const Vec3& p0, const Vec3& m0, const Vec3& p1, const Vec3& m1, double dt, double u) {
    const double u2 = u * u, u3 = u2 * u;
    return p0 * (2 * u3 - 3 * u2 + 1) + m0 * (dt * (u3 - 2 * u2 + u)) + p1 * (-2 * u3 + 3 * u2) +
           m1 * (dt * (u3 - u2));
}

// The largest distance of the curve on [ua, ub] from its chord, by sampling (the cubic's
// deviation from a chord is smooth: 16 samples bound it well for the tolerances used).
double chordError(const Vec3& p0, const Vec3& m0, const Vec3& p1, const Vec3& m1, double dt, double ua,
                  double ub) {
    const Vec3 a = hermite(p0, m0, p1, m1, dt, ua), b = hermite(p0, m0, p1, m1, dt, ub);
    double worst = 0;
    for (int i = 1; i < 16; ++i) {
        const double f = i / 16.0;
        const Vec3 c = hermite(p0, m0, p1, m1, dt, ua + f * (ub - ua));
        worst = std::max(worst, length(c - (a + (b - a) * f)));
    }
    return worst;
}
}  // namespace

WorldLine WorldLine::linear(const std::vector<double>& times, const std::vector<Vec3>& positions,
                            const std::string& where) {
    if (times.empty() || times.size() != positions.size())
        throw InputError(where + ": " + std::to_string(times.size()) + " keyframe times and " +
                         std::to_string(positions.size()) + " positions");
    WorldLine w;
    w.pieces_.push_back({-kInf, times[0], Vec3(), positions[0]});
    for (size_t k = 0; k + 1 < times.size(); ++k) {
        const double dt = times[k + 1] - times[k];
        if (!(dt > 0))
            throw InputError(where + ": keyframe " + std::to_string(k + 1) +
                             ": times must increase (glTF animation input)");
        const Vec3 beta = (positions[k + 1] - positions[k]) / dt;
        if (!(length(beta) < 1)) {
            char speed[32];
            std::snprintf(speed, sizeof speed, "%.6g", length(beta));
            throw InputError(where + ": keyframe " + std::to_string(k) + " to " + std::to_string(k + 1) + ": |beta| " +
                             speed + " is not below 1 (faster than light; check extras.terrell.timeScale)");
        }
        w.add({times[k], times[k + 1], beta, positions[k] - beta * times[k]});
    }
    w.add({times.back(), kInf, Vec3(), positions.back()});
    return w;
}

WorldLine WorldLine::cubic(const std::vector<double>& times, const std::vector<Vec3>& inTangents,
                           const std::vector<Vec3>& values, const std::vector<Vec3>& outTangents,
                           double tolerance, const std::string& where) {
    if (times.empty() || values.size() != times.size() || inTangents.size() != times.size() ||
        outTangents.size() != times.size())
        throw InputError(where + ": CUBICSPLINE needs an in-tangent, a value and an out-tangent per keyframe");
    std::vector<double> t{times[0]};
    std::vector<Vec3> p{values[0]};
    for (size_t k = 0; k + 1 < times.size(); ++k) {
        const double dt = times[k + 1] - times[k];
        if (!(dt > 0))
            throw InputError(where + ": keyframe " + std::to_string(k + 1) +
                             ": times must increase (glTF animation input)");
        // Halve each span until its chord is within tolerance (depth-first, in time order).
        std::vector<std::pair<double, double>> stack{{0.0, 1.0}};
        while (!stack.empty()) {
            auto [ua, ub] = stack.back();
            stack.pop_back();
            if (ub - ua > 1.0 / 4096 &&
                chordError(values[k], outTangents[k], values[k + 1], inTangents[k + 1], dt, ua, ub) > tolerance) {
                const double mid = 0.5 * (ua + ub);
                stack.push_back({mid, ub});
                stack.push_back({ua, mid});
                continue;
            }
            t.push_back(times[k] + ub * dt);
            p.push_back(hermite(values[k], outTangents[k], values[k + 1], inTangents[k + 1], dt, ub));
        }
    }
    return linear(t, p, where);
}

const WorldLinePiece& WorldLine::at(double t) const {
    auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t,
                               [](double v, const WorldLinePiece& p) { return v < p.end; });
    return it == pieces_.end() ? pieces_.back() : *it;
}

void WorldLine::add(const WorldLinePiece& piece) {
    if (!pieces_.empty()) {
        WorldLinePiece& last = pieces_.back();
        // One uniform motion: keyframes on one straight world line at one speed, to the
        // rounding of their times and positions.
        const double scale = 1 + length(last.pivotAtZero) + length(piece.pivotAtZero);
        if (length(last.beta - piece.beta) <= 1e-12 && length(last.pivotAtZero - piece.pivotAtZero) <= 1e-9 * scale) {
            last.end = piece.end;
            return;
        }
    }
    pieces_.push_back(piece);
}

}  // namespace terrell
