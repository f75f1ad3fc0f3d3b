// A bounding volume hierarchy over velocity groups, so that a backward ray considers only the
// groups it can meet (core/visibility/light_cone.h), exactly.
//
// A group's world-frame shape lies at time τ in B + β (τ − τ*), B its box at a reference time
// τ*. The backward ray (t₀ − s, o + s d) is at time τ = t₀ − s at o + s d, so it can meet the
// group only where o + s d + β (s − w) ∈ B, w = t₀ − τ*: a box for a single group (linear in s).
// A node holds the box around its groups' boxes and the box around their velocities; per axis
// the reachable interval is bounded by the extreme velocities, on each side of s = w, which
// again makes linear bounds in s. The looser a node's velocity range, the faster its region
// grows away from τ*, so each node has a τ* of its own: when the eye sees its centre, the time
// near which the rays that reach it meet it. Nodes have four children, tested in four SIMD
// lanes at once (docs/physics.md 4.1).
//
// A piece of a world line (physics.md 13) exists only for world times in its window [b, e):
// the ray's look-backs s ∈ [t − e, t − b]. Every region carries the window around what it holds
// and each test first narrows [sLo, sHi] to it, so that a piece the ray passes outside its
// window is culled with its whole subtree, and a piece's entry is where its own window opens.
#pragma once
#include <algorithm>
#include <limits>
#include <vector>

#include "core/vecmath.h"

namespace terrell {

class GroupTree {
public:
    struct Group {
        Vec3 lo, hi;  // world bounds at time 0
        Vec3 beta;
        // The world times in which it exists (physics.md 13); all of them but for a piece.
        double windowBegin = -std::numeric_limits<double>::infinity();
        double windowEnd = std::numeric_limits<double>::infinity();
    };
    GroupTree() = default;
    // `eye` and `eyeTime` only choose the nodes' reference times; every ray is answered exactly.
    GroupTree(std::vector<Group> groups, const Vec3& eye, double eyeTime, int kind = 0);

    // The look-back interval [entry, exit] within [sLo, sHi] in which the ray (origin o at time
    // t, direction d) can be inside the region of lo, hi and velocities in [betaLo, betaHi];
    // false when there is none. With betaLo = betaHi it is exact for one group.
    static bool range(const Vec3& o, const Vec3& d, double w, const Vec3& lo, const Vec3& hi,
                      const Vec3& betaLo, const Vec3& betaHi, double sLo, double sHi,
                      double* entry, double* exit);
    // [sLo, sHi] narrowed to the look-backs of a ray at time t that fall in the window [begin,
    // end] of world time: max(sLo, t − end), min(sHi, t − begin). An unbounded window leaves
    // them as they are, bit for bit.
    static void clipToWindow(double t, double begin, double end, double* sLo, double* sHi) {
        *sLo = std::max(*sLo, t - end);
        *sHi = std::min(*sHi, t - begin);
    }
    // A box at the time `reference`, the box of the velocities of what it holds, and the window
    // of world time around their windows.
    struct Region {
        Vec3 lo, hi, betaLo, betaHi;
        double reference;
        double windowBegin = -std::numeric_limits<double>::infinity();
        double windowEnd = std::numeric_limits<double>::infinity();
    };
    // Four regions, one per SIMD lane (unused lanes repeat lane 0 and are masked off).
    struct Four {
        alignas(32) double lo[3][4], hi[3][4], betaLo[3][4], betaHi[3][4], reference[4];
        alignas(32) double windowBegin[4], windowEnd[4];
        void set(int lane, const Region& r);
    };
    // range() for the four regions at once, for the ray at time t (w = t − reference of each),
    // each lane's [sLo, sHi] first clipped to its window (clipToWindow), with the same arithmetic
    // in the same order, so the same bits: a bit per lane that can be met, and the lanes'
    // entries. `oneVelocity` says that every lane holds one velocity (betaLo = betaHi), which
    // halves the work.
    using FourTest = unsigned (*)(const Vec3& o, const Vec3& d, double t, const Four& f,
                                  bool oneVelocity, double sLo, double sHi, double entry[4]);
    // The ray as traverse() is given it, and the traversal with the four-lane test inlined,
    // calling visitor(visit, group, entry).
    struct Ray {
        const Vec3& o;
        const Vec3& d;
        double t;
        const double* limit;
    };
    using Walk = void (*)(const GroupTree& tree, const Ray& ray,
                          bool (*visitor)(void*, int, double), void* visit);
    // Every implementation this processor runs, the fastest first (AVX2 where the processor has
    // it, else the baseline: SSE2 on x86-64), each a test and the walk built with the same
    // instructions. A tree walks with the `kind`-th, by default the first.
    struct FourTestKind {
        const char* name;
        FourTest test;
        Walk walk;
    };
    static std::vector<FourTestKind> fourTests();

    // Calls visit(group, entry) for the groups the ray can meet within [0, limit) — re-reading
    // `limit`, which visit may lower — nearest entry first where the tree can tell; visit
    // returns true to stop.
    template <class Visit>
    void traverse(const Vec3& o, const Vec3& d, double t, const double& limit, Visit visit) const;

private:
    // The binary tree that the build splits; collapsed into nodes of four children.
    struct Binary {
        Region region;
        int group = -1;  // a leaf: its group; inner: −1
        int count = 1, left = -1, right = -1;
    };
    // Four children: ≥ 0 a node, < 0 the group −1 − child.
    struct Node {
        Four lanes;
        int child[4];
        unsigned valid;    // a bit per child present
        bool oneVelocity;  // every child a group
    };
    struct Build;  // what the build needs and makes, gone once the tree is built
    static int build(Build& b, int first, int count);
    int collapse(const std::vector<Binary>& binary, int b);

    std::vector<Node> nodes_;  // empty for a single group, which is `only_`
    bool single_ = false;
    Region only_;
    Walk walk_ = nullptr;
    template <class Test>
    friend void walkWith(const GroupTree& tree, const Ray& ray, bool (*visitor)(void*, int, double),
                         void* visit);
};

template <class Visit>
void GroupTree::traverse(const Vec3& o, const Vec3& d, double t, const double& limit,
                         Visit visit) const {
    if (single_) {
        double e, x, sLo = 0, sHi = limit;
        clipToWindow(t, only_.windowBegin, only_.windowEnd, &sLo, &sHi);
        if (range(o, d, t - only_.reference, only_.lo, only_.hi, only_.betaLo, only_.betaHi, sLo,
                  sHi, &e, &x) &&
            e < limit)
            visit(0, e);
        return;
    }
    if (nodes_.empty()) return;
    walk_(*this, Ray{o, d, t, &limit},
          [](void* v, int group, double entry) { return (*static_cast<Visit*>(v))(group, entry); },
          &visit);
}

}  // namespace terrell
