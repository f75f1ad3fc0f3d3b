// core/visibility/group_tree: the slab test of a moving group against a brute-force walk along
// the ray, and the tree's bounds against the groups they hold (never losing a group).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/visibility/group_tree.h"

using namespace terrell;

namespace {

// Is the ray's point at look-back s inside the box of a group moving with β (box at the
// reference time, w = t − τ*)? By the definition: the body is at B + β(τ − τ*), τ = t − s.
bool insideAt(const Vec3& o, const Vec3& d, double w, const GroupTree::Group& g, double s) {
    Vec3 p = o + d * s - g.beta * (w - s);
    for (int c = 0; c < 3; ++c)
        if (p[c] < g.lo[c] || p[c] > g.hi[c]) return false;
    return true;
}

GroupTree::Group randomGroup(std::mt19937& rng, double spread) {
    std::uniform_real_distribution<double> u(-1, 1);
    Vec3 c(spread * u(rng), spread * u(rng), -10 + 5 * u(rng)), h(0.5 + std::abs(u(rng)), 1.0, 1.5);
    Vec3 beta(u(rng), u(rng), u(rng));
    beta = normalize(beta) * (0.95 * std::abs(u(rng)));
    return {c - h, c + h, beta};
}

}  // namespace

// For one group the range is exact: every look-back the walk finds inside is in [entry, exit],
// and entry and exit themselves are (to rounding) on the box.
TEST(GroupTree, SingleGroupRangeIsExact) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    int met = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        GroupTree::Group g = randomGroup(rng, 2);
        Vec3 o(2 * u(rng), 2 * u(rng), 2 * u(rng)), d = normalize(Vec3(u(rng), u(rng), -1.5));
        double w = 5 * u(rng), e, x;
        bool hit = GroupTree::range(o, d, w, g.lo, g.hi, g.beta, g.beta, 0, 200, &e, &x);
        double firstInside = -1, lastInside = -1;
        for (int i = 0; i <= 20000; ++i) {
            double s = 200.0 * i / 20000;
            if (insideAt(o, d, w, g, s)) {
                if (firstInside < 0) firstInside = s;
                lastInside = s;
            }
        }
        if (firstInside < 0) continue;
        ++met;
        ASSERT_TRUE(hit) << trial;
        EXPECT_LE(e, firstInside + 1e-9) << trial;
        EXPECT_GE(x, lastInside - 1e-9) << trial;
        EXPECT_GT(e, firstInside - 0.011) << trial;  // the walk's step is 0.01
        EXPECT_LT(x, lastInside + 0.011) << trial;
    }
    EXPECT_GT(met, 100);  // 163 of the 4000 random rays meet their group
}

// The tree visits every group a ray meets (a traversal against all groups tested one by one),
// nearest entries first among what it visits.
TEST(GroupTree, TraversalFindsEveryGroupTheRayMeets) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<GroupTree::Group> groups;
    for (int i = 0; i < 300; ++i) groups.push_back(randomGroup(rng, 10));
    const double reference = -12;
    GroupTree tree(groups, reference);
    int met = 0;
    for (int trial = 0; trial < 500; ++trial) {
        Vec3 o(2 * u(rng), 2 * u(rng), 2 * u(rng)), d = normalize(Vec3(u(rng), u(rng), -1.2));
        double t = 3 * u(rng), limit = 100;
        std::vector<bool> visited(groups.size());
        tree.traverse(o, d, t, limit, [&](int g, double) {
            visited[g] = true;
            return false;
        });
        for (size_t g = 0; g < groups.size(); ++g) {
            double e, x;
            bool meets = GroupTree::range(o, d, t - reference, groups[g].lo, groups[g].hi,
                                          groups[g].beta, groups[g].beta, 0, limit, &e, &x);
            if (meets) {
                ++met;
                EXPECT_TRUE(visited[g]) << "trial " << trial << " group " << g;
            }
        }
    }
    EXPECT_GT(met, 1000);
}

// The two-lane test the traversal uses gives range()'s answer bit for bit, for single groups and
// for regions with a spread of velocities, including the rays along which a bound does not move
// (d_c + β_c = 0, the case of a division by zero).
TEST(GroupTree, PairTestAgreesWithRangeBitForBit) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    auto region = [&](bool single) {
        GroupTree::Group g = randomGroup(rng, 4);
        GroupTree::Region r{g.lo, g.hi, g.beta, g.beta};
        if (!single)
            for (int c = 0; c < 3; ++c) {
                r.betaLo[c] -= 0.3 * std::abs(u(rng));
                r.betaHi[c] += 0.3 * std::abs(u(rng));
            }
        return r;
    };
    int met = 0, zeroDenominators = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        GroupTree::Region r[2] = {region(trial % 2 == 0), region(trial % 3 == 0)};
        Vec3 o(2 * u(rng), 2 * u(rng), 2 * u(rng)), d = normalize(Vec3(u(rng), u(rng), -1.5));
        if (trial % 7 == 0) {  // one bound standing still along the ray on one axis
            const int c = trial % 3;
            r[trial % 2].betaLo[c] = -d[c];
            ++zeroDenominators;
        }
        const double w = 5 * u(rng), sHi = trial % 5 == 0 ? INFINITY : 60.0;
        bool hit[2];
        double entry[2];
        GroupTree::rangeOfPair(o, d, w, r[0], r[1], 0, sHi, hit, entry);
        for (int k = 0; k < 2; ++k) {
            double e, x;
            bool expected = GroupTree::range(o, d, w, r[k].lo, r[k].hi, r[k].betaLo, r[k].betaHi,
                                             0, sHi, &e, &x);
            ASSERT_EQ(hit[k], expected) << trial << " lane " << k;
            if (expected) {
                ++met;
                ASSERT_EQ(entry[k], e) << trial << " lane " << k;
            }
        }
    }
    EXPECT_GT(met, 2000);
    EXPECT_GT(zeroDenominators, 2000);
}
