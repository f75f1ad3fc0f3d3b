// A bounding volume hierarchy over velocity groups, so that a backward ray considers only the
// groups it can meet (core/visibility/light_cone.h), exactly.
//
// A group's world-frame shape lies at time τ in B + β (τ − τ*), B its box at a reference time
// τ*. The backward ray (t₀ − s, o + s d) is at time τ = t₀ − s at o + s d, so it can meet the
// group only where o + s d + β (s − w) ∈ B, w = t₀ − τ*: a box for a single group (linear in s).
// A node holds the box around its groups' boxes and the box around their velocities; per axis
// the reachable interval is bounded by the extreme velocities, on each side of s = w, which
// again makes linear bounds in s. The looser a node's velocity range, the faster its region
// grows away from τ*, so τ* is chosen near the times the bodies are seen at.
#pragma once
#include <vector>

#include "core/vecmath.h"

namespace terrell {

class GroupTree {
public:
    struct Group {
        Vec3 lo, hi;  // world bounds at the reference time
        Vec3 beta;
    };
    GroupTree() = default;
    GroupTree(std::vector<Group> groups, double referenceTime);

    // The look-back interval [entry, exit] within [sLo, sHi] in which the ray (origin o at time
    // t, direction d) can be inside the region of lo, hi and velocities in [betaLo, betaHi];
    // false when there is none. With betaLo = betaHi it is exact for one group.
    static bool range(const Vec3& o, const Vec3& d, double w, const Vec3& lo, const Vec3& hi,
                      const Vec3& betaLo, const Vec3& betaHi, double sLo, double sHi,
                      double* entry, double* exit);
    // A box at the reference time and the box of the velocities of what it holds.
    struct Region {
        Vec3 lo, hi, betaLo, betaHi;
    };
    // range() for two regions at once (the two children of a node, one per SSE2 lane), with
    // the same arithmetic in the same order, so the same bits; only entries are returned.
    static void rangeOfPair(const Vec3& o, const Vec3& d, double w, const Region& a,
                            const Region& b, double sLo, double sHi, bool hit[2],
                            double entry[2]);

    // Calls visit(group, entry) for the groups the ray can meet within [0, limit) — re-reading
    // `limit`, which visit may lower — nearest entry first where the tree can tell; visit
    // returns true to stop.
    template <class Visit>
    void traverse(const Vec3& o, const Vec3& d, double t, const double& limit, Visit visit) const;

private:
    struct Node {
        Region region;
        int first, count;  // leaf: the one group order_[first], count = 1; inner: count = 0
        int left = -1, right = -1;
    };
    int build(int first, int count);

    std::vector<Group> groups_;
    std::vector<int> order_;
    std::vector<Node> nodes_;
    double reference_ = 0;
};

template <class Visit>
void GroupTree::traverse(const Vec3& o, const Vec3& d, double t, const double& limit,
                         Visit visit) const {
    if (nodes_.empty()) return;
    const double w = t - reference_;
    struct Entry {
        int node;
        double entry;
    };
    Entry stack[64];
    int top = 0;
    // An inner root is not tested: the test of its children is the same cull, two at once.
    if (nodes_[0].count == 1) {
        const Region& r = nodes_[0].region;
        double e, x;
        if (!range(o, d, w, r.lo, r.hi, r.betaLo, r.betaHi, 0, limit, &e, &x)) return;
        stack[top++] = {0, e};
    } else {
        stack[top++] = {0, 0.0};
    }
    while (top > 0) {
        Entry cur = stack[--top];
        if (cur.entry >= limit) continue;
        const Node& n = nodes_[cur.node];
        // A leaf was admitted by its group's own range (exact for one velocity).
        if (n.count == 1) {
            if (visit(order_[n.first], cur.entry)) return;
            continue;
        }
        bool hit[2];
        double e[2];
        rangeOfPair(o, d, w, nodes_[n.left].region, nodes_[n.right].region, 0, limit, hit, e);
        // The nearer child on top of the stack, so it is visited first.
        if (hit[0] && hit[1]) {
            if (e[0] <= e[1]) {
                stack[top++] = {n.right, e[1]};
                stack[top++] = {n.left, e[0]};
            } else {
                stack[top++] = {n.left, e[0]};
                stack[top++] = {n.right, e[1]};
            }
        } else if (hit[0]) {
            stack[top++] = {n.left, e[0]};
        } else if (hit[1]) {
            stack[top++] = {n.right, e[1]};
        }
    }
}

}  // namespace terrell
