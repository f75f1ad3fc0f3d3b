#include "core/visibility/group_tree.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "core/lorentz.h"

// The lane helpers below pass four-double vectors by value. They are always inlined, so the
// note GCC gives on the ABI of such a call from code built without AVX concerns no call.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace terrell {

namespace {

// The constraint a s ≤ b, given inv = 1/a, narrows [e, x]: an upper bound on s where a > 0, a
// lower one where a < 0. At a = ±0 the product b·inv is ±∞ (or NaN for b = 0, which std::min
// and std::max ignore), so the constraint holds or empties the interval as 0 ≤ b says.
inline void atMost(double inv, double b, double& e, double& x) {
    const double s = b * inv;
    if (inv > 0) x = std::min(x, s);
    else e = std::max(e, s);
}

}  // namespace

bool GroupTree::range(const Vec3& o, const Vec3& d, double w, const Vec3& lo, const Vec3& hi,
                      const Vec3& betaLo, const Vec3& betaHi, double sLo, double sHi,
                      double* entry, double* exit) {
    // P_c(s) = o_c + s d_c + β_c (s − w) = o_c + s (d_c + β_c) − β_c w. Where s ≤ w the factor
    // s − w is ≤ 0, so the smallest P_c comes with the largest β_c and the largest with the
    // smallest; where s ≥ w the other way round. The ray can be inside where, on every axis,
    // the smallest P_c is ≤ hi_c and the largest ≥ lo_c. Both sides divide by d_c + β_c at the
    // two extreme velocities: six reciprocals serve them.
    Vec3 invLo, invHi;
    for (int c = 0; c < 3; ++c) {
        invLo[c] = 1 / (d[c] + betaLo[c]);
        invHi[c] = 1 / (d[c] + betaHi[c]);
    }
    double bestEntry = std::numeric_limits<double>::infinity();
    double bestExit = -std::numeric_limits<double>::infinity();
    for (int side = 0; side < 2; ++side) {
        double e = side == 0 ? sLo : std::max(sLo, w);
        double x = side == 0 ? std::min(sHi, w) : sHi;
        if (!(e <= x)) continue;
        for (int c = 0; c < 3; ++c) {
            // smallest P_c ≤ hi_c, largest P_c ≥ lo_c (the latter as −a s ≤ −b).
            const double bMin = side == 0 ? betaHi[c] : betaLo[c];
            const double bMax = side == 0 ? betaLo[c] : betaHi[c];
            const double invMin = side == 0 ? invHi[c] : invLo[c];
            const double invMax = side == 0 ? invLo[c] : invHi[c];
            atMost(invMin, hi[c] - o[c] + bMin * w, e, x);
            atMost(-invMax, o[c] - lo[c] - bMax * w, e, x);
        }
        if (e <= x) {
            bestEntry = std::min(bestEntry, e);
            bestExit = std::max(bestExit, x);
        }
    }
    if (!(bestEntry <= bestExit)) return false;
    *entry = bestEntry;
    *exit = bestExit;
    return true;
}

namespace {

// range() on N lanes at once, written with GCC's vector extensions so that each lane does
// range()'s own operations in range()'s order (no fused multiply-add: this file is compiled
// with -ffp-contract=off, and neither target below has FMA), which makes the answer the same
// bits. `a < b ? a : b` is std::min(b, a) and `a < b ? b : a` is std::max(a, b), NaNs
// included; a side that range() skips as empty (e > x from the start) stays empty, since
// atMost only raises e and lowers x.
template <int N>
struct Lanes {
    typedef double V __attribute__((vector_size(8 * N)));
    typedef long long M __attribute__((vector_size(8 * N)));
};

template <class V>
__attribute__((always_inline)) inline void load(V& v, const double* p) {
    __builtin_memcpy(&v, p, sizeof v);
}

// x in every lane, −0 included: x − (+0) is x exactly, where +0 + x would turn −0 into +0 and
// with it the sign of an infinite reciprocal.
template <class V>
__attribute__((always_inline)) inline V splat(double x) {
    return x - V{};
}

// atMost() of range() on every lane.
template <class V, class M>
__attribute__((always_inline)) inline void atMostLanes(const V& inv, const V& rhs, V& e, V& x) {
    const V s = rhs * inv;
    const M up = inv > V{};
    x = up ? (s < x ? s : x) : x;
    e = up ? e : (e < s ? s : e);
}

// The lanes' entries, stored, and a bit per lane that is met.
template <int N, class V, class M>
__attribute__((always_inline)) inline unsigned lanesMet(const V& e, const M& met, double* entry) {
    unsigned bits = 0;
#pragma GCC unroll 4
    for (int k = 0; k < N; ++k) {
        entry[k] = e[k];
        if (met[k]) bits |= 1u << k;
    }
    return bits;
}

// The ray in every lane, once per traversal rather than once per node.
template <int N>
struct RayLanes {
    using V = typename Lanes<N>::V;
    V o[3], d[3], t;
    __attribute__((always_inline)) RayLanes(const Vec3& origin, const Vec3& direction,
                                            double time) {
        for (int c = 0; c < 3; ++c) {
            o[c] = splat<V>(origin[c]);
            d[c] = splat<V>(direction[c]);
        }
        t = splat<V>(time);
    }
};

// GroupTree::clipToWindow() on every lane: `a < b ? b : a` is std::max(a, b), `b < a ? b : a`
// std::min(a, b).
template <class V>
__attribute__((always_inline)) inline void clipLanes(const V& t, const GroupTree::Four& f,
                                                     int lane0, V& sLo, V& sHi) {
    V begin, end;
    load(begin, f.windowBegin + lane0);
    load(end, f.windowEnd + lane0);
    const V first = t - end, last = t - begin;
    sLo = sLo < first ? first : sLo;
    sHi = last < sHi ? last : sHi;
}

template <int N>
__attribute__((always_inline)) inline unsigned rangeOfLanes(const RayLanes<N>& ray,
                                                            const GroupTree::Four& f,
                                                            int lane0, double sLo, double sHi,
                                                            double* entry) {
    using V = typename Lanes<N>::V;
    using M = typename Lanes<N>::M;
    const V one = splat<V>(1.0);
    V SLO = splat<V>(sLo), SHI = splat<V>(sHi);
    clipLanes(ray.t, f, lane0, SLO, SHI);
    V W, lo[3], hi[3], bLo[3], bHi[3], invLo[3], invHi[3];
    load(W, f.reference + lane0);
    W = ray.t - W;
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) {
        load(lo[c], f.lo[c] + lane0);
        load(hi[c], f.hi[c] + lane0);
        load(bLo[c], f.betaLo[c] + lane0);
        load(bHi[c], f.betaHi[c] + lane0);
        invLo[c] = one / (ray.d[c] + bLo[c]);
        invHi[c] = one / (ray.d[c] + bHi[c]);
    }
    const double inf = __builtin_inf();
    V bestEntry = splat<V>(inf), bestExit = splat<V>(-inf);
#pragma GCC unroll 2
    for (int side = 0; side < 2; ++side) {
        V e = side == 0 ? SLO : (SLO < W ? W : SLO);
        V x = side == 0 ? (W < SHI ? W : SHI) : SHI;
#pragma GCC unroll 3
        for (int c = 0; c < 3; ++c) {
            const V bMin = side == 0 ? bHi[c] : bLo[c], bMax = side == 0 ? bLo[c] : bHi[c];
            const V invMin = side == 0 ? invHi[c] : invLo[c];
            const V invMax = side == 0 ? invLo[c] : invHi[c];
            atMostLanes<V, M>(invMin, (hi[c] - ray.o[c]) + bMin * W, e, x);
            atMostLanes<V, M>(-invMax, (ray.o[c] - lo[c]) - bMax * W, e, x);
        }
        const M ok = e <= x;
        bestEntry = ok ? (e < bestEntry ? e : bestEntry) : bestEntry;
        bestExit = ok ? (bestExit < x ? x : bestExit) : bestExit;
    }
    return lanesMet<N>(bestEntry, bestEntry <= bestExit, entry);
}

// rangeOfLanes() where every lane holds one velocity (betaLo = betaHi: the children of a node
// are groups). The two sides of s = w then impose the same bounds, and the union of their two
// intervals is the one interval over [sLo, sHi] that this computes with half the work: bit for
// bit range()'s entry, since the bounds are the same products and min and max are exact.
template <int N>
__attribute__((always_inline)) inline unsigned rangeOfLanesOneVelocity(
    const RayLanes<N>& ray, const GroupTree::Four& f, int lane0, double sLo, double sHi,
    double* entry) {
    using V = typename Lanes<N>::V;
    using M = typename Lanes<N>::M;
    const V one = splat<V>(1.0);
    V W, e = splat<V>(sLo), x = splat<V>(sHi);
    clipLanes(ray.t, f, lane0, e, x);
    load(W, f.reference + lane0);
    W = ray.t - W;
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) {
        V lo, hi, beta;
        load(lo, f.lo[c] + lane0);
        load(hi, f.hi[c] + lane0);
        load(beta, f.betaLo[c] + lane0);
        const V inv = one / (ray.d[c] + beta);
        const V bw = beta * W;
        atMostLanes<V, M>(inv, (hi - ray.o[c]) + bw, e, x);
        atMostLanes<V, M>(-inv, (ray.o[c] - lo) - bw, e, x);
    }
    return lanesMet<N>(e, e <= x, entry);
}

}  // namespace

// The traversal, with the four-lane test inlined (one copy per instruction set below). The
// test is made for the ray once, so that the ray is broadcast to the lanes once per walk, not
// once per node.
template <class Test>
__attribute__((always_inline)) inline void walkWith(const GroupTree& tree,
                                                    const GroupTree::Ray& ray,
                                                    bool (*visitor)(void*, int, double),
                                                    void* visit) {
    const Test test(ray.o, ray.d, ray.t);
    struct Entry {
        int child;  // as Node::child
        double entry;
    };
    // 3 per level of four-way nodes, and the root: the median split keeps the binary tree
    // balanced and each node of four takes two of its levels, so 2³¹ groups need 49.
    Entry stack[64];
    int top = 0;
    // The root's own region is not tested: the test of its children is the same cull, at once.
    stack[top++] = {0, 0.0};
    while (top > 0) {
        const Entry cur = stack[--top];
        const double limit = *ray.limit;  // visit may have lowered it
        if (cur.entry >= limit) continue;
        // A group was admitted by its own range (exact for one velocity).
        if (cur.child < 0) {
            if (visitor(visit, -1 - cur.child, cur.entry)) return;
            continue;
        }
        const GroupTree::Node& n = tree.nodes_[cur.child];
        double e[4];
        unsigned hit = test(n.lanes, n.oneVelocity, 0, limit, e) & n.valid;
        // Pushed farthest first, so that the nearest is on top and visited first.
        Entry met[4];
        int count = 0;
        for (; hit; hit &= hit - 1) {
            const int k = __builtin_ctz(hit);
            Entry x{n.child[k], e[k]};
            int j = count++;
            for (; j > 0 && met[j - 1].entry < x.entry; --j) met[j] = met[j - 1];
            met[j] = x;
        }
        for (int j = 0; j < count; ++j) stack[top++] = met[j];
    }
}

namespace {

// The baseline: two lanes at a time (SSE2 on x86-64).
struct BaselineTest {
    RayLanes<2> ray;
    __attribute__((always_inline)) BaselineTest(const Vec3& o, const Vec3& d, double t)
        : ray(o, d, t) {}
    __attribute__((always_inline)) unsigned operator()(const GroupTree::Four& f, bool oneVelocity,
                                                       double sLo, double sHi,
                                                       double entry[4]) const {
        if (oneVelocity)
            return rangeOfLanesOneVelocity<2>(ray, f, 0, sLo, sHi, entry) |
                   rangeOfLanesOneVelocity<2>(ray, f, 2, sLo, sHi, entry + 2) << 2;
        return rangeOfLanes<2>(ray, f, 0, sLo, sHi, entry) |
               rangeOfLanes<2>(ray, f, 2, sLo, sHi, entry + 2) << 2;
    }
};

unsigned fourBaseline(const Vec3& o, const Vec3& d, double t, const GroupTree::Four& f,
                      bool oneVelocity, double sLo, double sHi, double entry[4]) {
    return BaselineTest(o, d, t)(f, oneVelocity, sLo, sHi, entry);
}

void walkBaseline(const GroupTree& tree, const GroupTree::Ray& ray,
                  bool (*visitor)(void*, int, double), void* visit) {
    walkWith<BaselineTest>(tree, ray, visitor, visit);
}

#if defined(__x86_64__)
// All four lanes in one AVX2 register, where the processor has it (fourTests() asks). Its
// members carry no target of their own: always inlined, they take the instructions of the
// function built for AVX2 that they are inlined into (GCC refuses to inline a function built
// for AVX2 into one that is not, such as walkWith before it is inlined in turn).
struct Avx2Test {
    RayLanes<4> ray;
    __attribute__((always_inline)) Avx2Test(const Vec3& o, const Vec3& d, double t)
        : ray(o, d, t) {}
    __attribute__((always_inline)) unsigned operator()(
        const GroupTree::Four& f, bool oneVelocity, double sLo, double sHi,
        double entry[4]) const {
        return oneVelocity ? rangeOfLanesOneVelocity<4>(ray, f, 0, sLo, sHi, entry)
                           : rangeOfLanes<4>(ray, f, 0, sLo, sHi, entry);
    }
};

__attribute__((target("avx2"))) unsigned fourAvx2(const Vec3& o, const Vec3& d, double t,
                                                  const GroupTree::Four& f, bool oneVelocity,
                                                  double sLo, double sHi, double entry[4]) {
    return Avx2Test(o, d, t)(f, oneVelocity, sLo, sHi, entry);
}

__attribute__((target("avx2"))) void walkAvx2(const GroupTree& tree, const GroupTree::Ray& ray,
                                              bool (*visitor)(void*, int, double), void* visit) {
    walkWith<Avx2Test>(tree, ray, visitor, visit);
}
#endif

}  // namespace

void GroupTree::Four::set(int lane, const Region& r) {
    for (int c = 0; c < 3; ++c) {
        lo[c][lane] = r.lo[c];
        hi[c][lane] = r.hi[c];
        betaLo[c][lane] = r.betaLo[c];
        betaHi[c][lane] = r.betaHi[c];
    }
    reference[lane] = r.reference;
    windowBegin[lane] = r.windowBegin;
    windowEnd[lane] = r.windowEnd;
}

std::vector<GroupTree::FourTestKind> GroupTree::fourTests() {
    std::vector<FourTestKind> kinds;
#if defined(__x86_64__)
    if (__builtin_cpu_supports("avx2")) kinds.push_back({"avx2", fourAvx2, walkAvx2});
#endif
    kinds.push_back({"baseline", fourBaseline, walkBaseline});
    return kinds;
}

struct GroupTree::Build {
    const std::vector<Group>& groups;
    const Vec3& eye;
    double eyeTime;
    std::vector<int> order;  // of the groups, split in place
    std::vector<Binary> binary;
};

GroupTree::GroupTree(std::vector<Group> groups, const Vec3& eye, double eyeTime, int kind)
    : walk_(fourTests().at(kind).walk) {
    if (groups.empty()) return;
    Build b{groups, eye, eyeTime, std::vector<int>(groups.size()), {}};
    std::iota(b.order.begin(), b.order.end(), 0);
    b.binary.reserve(2 * groups.size());
    build(b, 0, int(groups.size()));
    single_ = groups.size() == 1;
    if (single_) {
        only_ = b.binary[0].region;  // tested alone, by range()
    } else {
        nodes_.reserve(groups.size());
        collapse(b.binary, 0);
    }
}

int GroupTree::collapse(const std::vector<Binary>& binary, int b) {
    // The children of four: b's two, opened further (the larger first) while there is room.
    int kids[4] = {binary[b].left, binary[b].right};
    int count = 2;
    while (count < 4) {
        int open = -1;
        for (int k = 0; k < count; ++k)
            if (binary[kids[k]].group < 0 &&
                (open < 0 || binary[kids[k]].count > binary[kids[open]].count))
                open = k;
        if (open < 0) break;
        const Binary& n = binary[kids[open]];
        kids[open] = n.left;
        kids[count++] = n.right;
    }
    const int index = int(nodes_.size());
    nodes_.push_back({});
    Node node{};
    node.valid = (1u << count) - 1;
    for (int k = 0; k < 4; ++k) node.lanes.set(k, binary[kids[k < count ? k : 0]].region);
    node.oneVelocity = true;
    for (int k = 0; k < count; ++k) {
        const Binary& n = binary[kids[k]];
        node.child[k] = n.group >= 0 ? -1 - n.group : collapse(binary, kids[k]);
        node.oneVelocity &= n.group >= 0;
    }
    nodes_[index] = node;
    return index;
}

int GroupTree::build(Build& b, int first, int count) {
    int index = int(b.binary.size());
    b.binary.push_back({});
    Binary n;
    Region& r = n.region;
    const double inf = std::numeric_limits<double>::infinity();
    // The reference: when the eye sees the centre of the groups' boxes moving at their mean
    // velocity (its retarded position). Empty groups (no triangles: an inverted box) do not
    // count.
    Vec3 centre, meanBeta;
    int solid = 0;
    for (int i = first; i < first + count; ++i) {
        const Group& g = b.groups[b.order[i]];
        if (!(g.lo.x <= g.hi.x)) continue;
        centre += (g.lo + g.hi) * 0.5;
        meanBeta += g.beta;
        ++solid;
    }
    double tau = 0;
    if (solid > 0) {
        centre = centre / double(solid);
        meanBeta = meanBeta / double(solid);
        tau = b.eyeTime - length(apparentPosition(centre, meanBeta, b.eye, b.eyeTime) - b.eye);
    }
    // The pieces of a world line (physics.md 13) extrapolated far outside their windows are far
    // from where they are ever seen, so the reference is kept in the window of what the node
    // holds, and each piece is placed, for the split, where it is at the nearest time of its own
    // window. Groups without a window keep τ (clamp to ±∞ is the identity).
    r.windowBegin = inf;
    r.windowEnd = -inf;
    for (int i = first; i < first + count; ++i) {
        r.windowBegin = std::min(r.windowBegin, b.groups[b.order[i]].windowBegin);
        r.windowEnd = std::max(r.windowEnd, b.groups[b.order[i]].windowEnd);
    }
    tau = std::clamp(tau, r.windowBegin, r.windowEnd);
    auto nearestTime = [&](const Group& g) { return std::clamp(tau, g.windowBegin, g.windowEnd); };
    r.reference = tau;
    r.lo = r.betaLo = Vec3(inf, inf, inf);
    r.hi = r.betaHi = Vec3(-inf, -inf, -inf);
    Vec3 cLo(inf, inf, inf), cHi(-inf, -inf, -inf);
    for (int i = first; i < first + count; ++i) {
        const Group& g = b.groups[b.order[i]];
        for (int c = 0; c < 3; ++c) {
            r.lo[c] = std::min(r.lo[c], g.lo[c] + g.beta[c] * tau);
            r.hi[c] = std::max(r.hi[c], g.hi[c] + g.beta[c] * tau);
            r.betaLo[c] = std::min(r.betaLo[c], g.beta[c]);
            r.betaHi[c] = std::max(r.betaHi[c], g.beta[c]);
            double centre = 0.5 * (g.lo[c] + g.hi[c]) + g.beta[c] * nearestTime(g);
            cLo[c] = std::min(cLo[c], centre);
            cHi[c] = std::max(cHi[c], centre);
        }
    }
    n.count = count;
    if (count == 1) n.group = b.order[first];
    if (count > 1) {
        // Median split along the widest spread of box centres at the reference time. An empty
        // group's box is not a number (LightConeVisibility pads ±∞); it sorts as 0, so that
        // the order stays a strict weak one, which nth_element needs.
        int axis = 0;
        for (int c = 1; c < 3; ++c)
            if (cHi[c] - cLo[c] > cHi[axis] - cLo[axis]) axis = c;
        auto key = [&](int i) {
            const Group& g = b.groups[i];
            const double k = g.lo[axis] + g.hi[axis] + 2 * g.beta[axis] * nearestTime(g);
            return k == k ? k : 0.0;
        };
        int half = count / 2;
        std::nth_element(b.order.begin() + first, b.order.begin() + first + half,
                         b.order.begin() + first + count,
                         [&](int i, int j) { return key(i) < key(j); });
        n.left = build(b, first, half);
        n.right = build(b, first + half, count - half);
    }
    b.binary[index] = n;
    return index;
}

}  // namespace terrell
