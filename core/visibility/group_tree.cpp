#include "core/visibility/group_tree.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <limits>
#include <numeric>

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

void GroupTree::rangeOfPair(const Vec3& o, const Vec3& d, double w, const Region& a,
                            const Region& b, double sLo, double sHi, bool hit[2],
                            double entry[2]) {
#if !defined(__SSE2__)
    // Without SSE2 (not x86-64): the scalar test twice, the same answer.
    const Region* r[2] = {&a, &b};
    for (int k = 0; k < 2; ++k) {
        double x;
        hit[k] = range(o, d, w, r[k]->lo, r[k]->hi, r[k]->betaLo, r[k]->betaHi, sLo, sHi,
                       &entry[k], &x);
    }
#else
    // range() line by line, lane 0 for a and lane 1 for b. _mm_min_pd(s, x) is s < x ? s : x,
    // which is std::min(x, s); _mm_max_pd(s, e) is std::max(e, s): NaNs fall out alike.
    auto pair = [](double forA, double forB) { return _mm_set_pd(forB, forA); };
    const __m128d one = _mm_set1_pd(1.0), zero = _mm_setzero_pd(), W = _mm_set1_pd(w);
    __m128d lo[3], hi[3], bLo[3], bHi[3], invLo[3], invHi[3], O[3];
    for (int c = 0; c < 3; ++c) {
        lo[c] = pair(a.lo[c], b.lo[c]);
        hi[c] = pair(a.hi[c], b.hi[c]);
        bLo[c] = pair(a.betaLo[c], b.betaLo[c]);
        bHi[c] = pair(a.betaHi[c], b.betaHi[c]);
        const __m128d D = _mm_set1_pd(d[c]);
        invLo[c] = _mm_div_pd(one, _mm_add_pd(D, bLo[c]));
        invHi[c] = _mm_div_pd(one, _mm_add_pd(D, bHi[c]));
        O[c] = _mm_set1_pd(o[c]);
    }
    // atMost(inv, b, e, x) of range(), both lanes.
    auto atMost = [&](__m128d inv, __m128d rhs, __m128d& e, __m128d& x) {
        const __m128d s = _mm_mul_pd(rhs, inv), up = _mm_cmpgt_pd(inv, zero);
        x = _mm_or_pd(_mm_and_pd(up, _mm_min_pd(s, x)), _mm_andnot_pd(up, x));
        e = _mm_or_pd(_mm_andnot_pd(up, _mm_max_pd(s, e)), _mm_and_pd(up, e));
    };
    const double inf = std::numeric_limits<double>::infinity();
    __m128d bestEntry = _mm_set1_pd(inf), bestExit = _mm_set1_pd(-inf);
    for (int side = 0; side < 2; ++side) {
        const double e0 = side == 0 ? sLo : std::max(sLo, w);
        const double x0 = side == 0 ? std::min(sHi, w) : sHi;
        if (!(e0 <= x0)) continue;
        __m128d e = _mm_set1_pd(e0), x = _mm_set1_pd(x0);
        for (int c = 0; c < 3; ++c) {
            const __m128d bMin = side == 0 ? bHi[c] : bLo[c], bMax = side == 0 ? bLo[c] : bHi[c];
            const __m128d invMin = side == 0 ? invHi[c] : invLo[c];
            const __m128d invMax = side == 0 ? invLo[c] : invHi[c];
            atMost(invMin, _mm_add_pd(_mm_sub_pd(hi[c], O[c]), _mm_mul_pd(bMin, W)), e, x);
            atMost(_mm_sub_pd(zero, invMax),
                   _mm_sub_pd(_mm_sub_pd(O[c], lo[c]), _mm_mul_pd(bMax, W)), e, x);
        }
        const __m128d ok = _mm_cmple_pd(e, x);
        bestEntry = _mm_or_pd(_mm_and_pd(ok, _mm_min_pd(e, bestEntry)), _mm_andnot_pd(ok, bestEntry));
        bestExit = _mm_or_pd(_mm_and_pd(ok, _mm_max_pd(x, bestExit)), _mm_andnot_pd(ok, bestExit));
    }
    const int met = _mm_movemask_pd(_mm_cmple_pd(bestEntry, bestExit));
    _mm_storeu_pd(entry, bestEntry);
    hit[0] = met & 1;
    hit[1] = (met & 2) != 0;
#endif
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
    Region& r = n.region;
    const double inf = std::numeric_limits<double>::infinity();
    r.lo = r.betaLo = Vec3(inf, inf, inf);
    r.hi = r.betaHi = Vec3(-inf, -inf, -inf);
    Vec3 cLo(inf, inf, inf), cHi(-inf, -inf, -inf);
    for (int i = first; i < first + count; ++i) {
        const Group& g = groups_[order_[i]];
        for (int c = 0; c < 3; ++c) {
            r.lo[c] = std::min(r.lo[c], g.lo[c]);
            r.hi[c] = std::max(r.hi[c], g.hi[c]);
            r.betaLo[c] = std::min(r.betaLo[c], g.beta[c]);
            r.betaHi[c] = std::max(r.betaHi[c], g.beta[c]);
            double centre = 0.5 * (g.lo[c] + g.hi[c]);
            cLo[c] = std::min(cLo[c], centre);
            cHi[c] = std::max(cHi[c], centre);
        }
    }
    n.first = first;
    n.count = count;
    if (count > 1) {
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
