#include "core/visibility/group_tree.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace terrell {

namespace {

// a s ≤ b (atMost) or a s ≥ b, intersected into [e, x]; false when that leaves nothing.
bool clip(double a, double b, bool atMost, double& e, double& x) {
    if (!atMost) {
        a = -a;
        b = -b;
    }
    if (a > 0) x = std::min(x, b / a);
    else if (a < 0) e = std::max(e, b / a);
    else if (b < 0) return false;
    return e <= x;
}

}  // namespace

bool GroupTree::range(const Vec3& o, const Vec3& d, double w, const Vec3& lo, const Vec3& hi,
                      const Vec3& betaLo, const Vec3& betaHi, double sLo, double sHi,
                      double* entry, double* exit) {
    // P_c(s) = o_c + s d_c + β_c (s − w) = o_c + s (d_c + β_c) − β_c w. Where s ≤ w the factor
    // s − w is ≤ 0, so the smallest P_c comes with the largest β_c and the largest with the
    // smallest; where s ≥ w the other way round. The ray can be inside where, on every axis,
    // the smallest P_c is ≤ hi_c and the largest ≥ lo_c.
    double bestEntry = std::numeric_limits<double>::infinity();
    double bestExit = -std::numeric_limits<double>::infinity();
    for (int side = 0; side < 2; ++side) {
        double e = side == 0 ? sLo : std::max(sLo, w);
        double x = side == 0 ? std::min(sHi, w) : sHi;
        if (!(e <= x)) continue;
        bool ok = true;
        for (int c = 0; c < 3 && ok; ++c) {
            double bMin = side == 0 ? betaHi[c] : betaLo[c];  // gives the smallest P_c
            double bMax = side == 0 ? betaLo[c] : betaHi[c];  // gives the largest P_c
            ok = clip(d[c] + bMin, hi[c] - o[c] + bMin * w, true, e, x) &&
                 clip(d[c] + bMax, lo[c] - o[c] + bMax * w, false, e, x);
        }
        if (ok) {
            bestEntry = std::min(bestEntry, e);
            bestExit = std::max(bestExit, x);
        }
    }
    if (!(bestEntry <= bestExit)) return false;
    *entry = bestEntry;
    *exit = bestExit;
    return true;
}

GroupTree::GroupTree(std::vector<Group> groups, double referenceTime)
    : groups_(std::move(groups)), reference_(referenceTime) {
    if (groups_.empty()) return;
    order_.resize(groups_.size());
    std::iota(order_.begin(), order_.end(), 0);
    nodes_.reserve(2 * groups_.size());
    build(0, int(groups_.size()));
}

int GroupTree::build(int first, int count) {
    int index = int(nodes_.size());
    nodes_.push_back({});
    Node n;
    const double inf = std::numeric_limits<double>::infinity();
    n.lo = n.betaLo = Vec3(inf, inf, inf);
    n.hi = n.betaHi = Vec3(-inf, -inf, -inf);
    Vec3 cLo(inf, inf, inf), cHi(-inf, -inf, -inf);
    for (int i = first; i < first + count; ++i) {
        const Group& g = groups_[order_[i]];
        for (int c = 0; c < 3; ++c) {
            n.lo[c] = std::min(n.lo[c], g.lo[c]);
            n.hi[c] = std::max(n.hi[c], g.hi[c]);
            n.betaLo[c] = std::min(n.betaLo[c], g.beta[c]);
            n.betaHi[c] = std::max(n.betaHi[c], g.beta[c]);
            double centre = 0.5 * (g.lo[c] + g.hi[c]);
            cLo[c] = std::min(cLo[c], centre);
            cHi[c] = std::max(cHi[c], centre);
        }
    }
    n.first = first;
    n.count = count;
    if (count > 2) {
        // Median split along the widest spread of box centres.
        int axis = 0;
        for (int c = 1; c < 3; ++c)
            if (cHi[c] - cLo[c] > cHi[axis] - cLo[axis]) axis = c;
        int half = count / 2;
        std::nth_element(order_.begin() + first, order_.begin() + first + half,
                         order_.begin() + first + count, [&](int a, int b) {
                             return groups_[a].lo[axis] + groups_[a].hi[axis] <
                                    groups_[b].lo[axis] + groups_[b].hi[axis];
                         });
        n.count = 0;
        n.left = build(first, half);
        n.right = build(first + half, count - half);
    }
    nodes_[index] = n;
    return index;
}

}  // namespace terrell
