// core/visibility/group_tree: the slab test of a moving group against a brute-force walk along
// the ray, and the tree's bounds against the groups they hold (never losing a group).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>

#include "core/scene.h"
#include "core/scene_desc.h"
#include "core/world_line.h"
#include "core/visibility/group_tree.h"
#include "core/visibility/light_cone.h"
#include "fixtures.h"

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

// The tree, walked with each implementation this processor runs, visits every group a ray meets
// (against all groups tested one by one).
TEST(GroupTree, TraversalFindsEveryGroupTheRayMeets) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<GroupTree::Group> groups;
    for (int i = 0; i < 300; ++i) groups.push_back(randomGroup(rng, 10));
    // Groups without triangles: an inverted box, which no ray meets.
    const double inf = INFINITY;
    for (int i : {17, 140, 299}) groups[i] = {Vec3(inf, inf, inf), Vec3(-inf, -inf, -inf), Vec3()};
    // Every third a piece of a world line with a window of world time, some open on one side.
    for (int i = 0; i < 300; i += 3) {
        const double begin = 6 * u(rng) - 8;
        groups[i].windowBegin = i % 9 == 3 ? -inf : begin;
        groups[i].windowEnd = i % 9 == 6 ? inf : begin + 3 * std::abs(u(rng));
    }
    const auto kinds = GroupTree::fourTests();
    for (int kind = 0; kind < int(kinds.size()); ++kind) {
        // The groups' boxes are at time 0, where one group's range is exact; the eye only sets
        // the nodes' reference times.
        GroupTree tree(groups, Vec3(0.5, -0.2, 0.1), 12, kind);
        int met = 0, lowered = 0, metInWindow = 0;
        for (int trial = 0; trial < 1000; ++trial) {
            Vec3 o(2 * u(rng), 2 * u(rng), 2 * u(rng)), d = normalize(Vec3(u(rng), u(rng), -1.2));
            double t = 3 * u(rng), limit = 100;
            // Every other ray's visits lower the limit, as hits do: a group whose entry is below
            // the final limit was below it all along and must have been visited.
            const bool lowering = trial % 2 == 1;
            std::vector<bool> visited(groups.size());
            tree.traverse(o, d, t, limit, [&](int g, double entry) {
                visited[g] = true;
                if (lowering && u(rng) > 0) limit = std::max(entry, 0.5 * limit);
                return false;
            });
            lowered += limit < 100;
            for (size_t g = 0; g < groups.size(); ++g) {
                // The look-backs of the group's window, by hand: t − s ∈ [begin, end].
                const double sLo = std::max(0.0, t - groups[g].windowEnd);
                const double sHi = std::min(limit, t - groups[g].windowBegin);
                double e, x;
                bool meets = GroupTree::range(o, d, t, groups[g].lo, groups[g].hi, groups[g].beta,
                                              groups[g].beta, sLo, sHi, &e, &x) &&
                             e < limit;
                // Each group's own test is exact (its window included), so a ray whose limit
                // stays where it was visits exactly the groups it meets.
                if (!lowering) {
                    EXPECT_EQ(visited[g], meets) << kinds[kind].name << " trial " << trial << " group " << g;
                }
                if (meets) {
                    ++met;
                    metInWindow += std::isfinite(groups[g].windowBegin) || std::isfinite(groups[g].windowEnd);
                    EXPECT_TRUE(visited[g]) << kinds[kind].name << " trial " << trial << " group " << g;
                }
            }
        }
        EXPECT_GT(met, 1000) << kinds[kind].name;
        EXPECT_GT(lowered, 100) << kinds[kind].name;
        EXPECT_GT(metInWindow, 100) << kinds[kind].name;
    }
}

// A region's range holds the range of every group inside it (box within its box, velocity
// within its velocity box, at the same reference time), against each group's own exact range.
TEST(GroupTree, RegionRangeHoldsEveryGroupInside) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    int held = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        GroupTree::Group outer = randomGroup(rng, 3);
        Vec3 betaLo = outer.beta, betaHi = outer.beta;
        for (int c = 0; c < 3; ++c) {
            betaLo[c] -= 0.4 * std::abs(u(rng));
            betaHi[c] += 0.4 * std::abs(u(rng));
        }
        // Aimed near the box where it stands at look-back w, so that most rays meet a group.
        Vec3 o(2 * u(rng), 2 * u(rng), 2 * u(rng));
        const double w = 8 * u(rng), sHi = trial % 3 == 0 ? INFINITY : 80.0;
        Vec3 d = normalize((outer.lo + outer.hi) * 0.5 - o + Vec3(3 * u(rng), 3 * u(rng), 3 * u(rng)));
        double eR, xR;
        const bool region = GroupTree::range(o, d, w, outer.lo, outer.hi, betaLo, betaHi, 0, sHi,
                                             &eR, &xR);
        for (int k = 0; k < 8; ++k) {
            Vec3 lo, hi, beta;
            for (int c = 0; c < 3; ++c) {
                double a = outer.lo[c] + (outer.hi[c] - outer.lo[c]) * 0.5 * (1 + u(rng));
                double b = outer.lo[c] + (outer.hi[c] - outer.lo[c]) * 0.5 * (1 + u(rng));
                lo[c] = std::min(a, b);
                hi[c] = std::max(a, b);
                beta[c] = betaLo[c] + (betaHi[c] - betaLo[c]) * 0.5 * (1 + u(rng));
            }
            double e, x;
            if (!GroupTree::range(o, d, w, lo, hi, beta, beta, 0, sHi, &e, &x)) continue;
            ++held;
            ASSERT_TRUE(region) << trial;
            EXPECT_LE(eR, e + 1e-12 * (1 + std::abs(e))) << trial;
            EXPECT_GE(xR, x - 1e-12 * (1 + std::abs(x))) << trial;
        }
    }
    EXPECT_GT(held, 1000);
}

// The four-lane tests the traversal uses (each this processor runs) give range()'s answer bit
// for bit, for single groups and for regions with a spread of velocities, each lane with its
// own reference time, including the rays along which a bound does not move (d_c + β_c = 0, the
// case of a division by zero, with zeros of either sign) and empty groups.
TEST(GroupTree, FourTestsAgreeWithRangeBitForBit) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    auto region = [&](bool single) {
        GroupTree::Group g = randomGroup(rng, 4);
        GroupTree::Region r{g.lo, g.hi, g.beta, g.beta, 5 * u(rng)};
        if (!single)
            for (int c = 0; c < 3; ++c) {
                r.betaLo[c] -= 0.3 * std::abs(u(rng));
                r.betaHi[c] += 0.3 * std::abs(u(rng));
            }
        return r;
    };
    const auto kinds = GroupTree::fourTests();
    ASSERT_FALSE(kinds.empty());
    for (const auto& kind : kinds) {
        int met = 0, zeroDenominators = 0;
        for (int trial = 0; trial < 20000; ++trial) {
            GroupTree::Region r[4];
            GroupTree::Four four;
            Vec3 o(2 * u(rng), 2 * u(rng), 2 * u(rng)), d = normalize(Vec3(u(rng), u(rng), -1.5));
            // Rays along a coordinate plane (a direction component of +0 or −0), whose zero
            // denominators meet velocity components of ±0 below.
            if (trial % 11 == 0) d[trial % 2] = trial % 4 < 2 ? 0.0 : -0.0;
            const bool oneVelocity = trial % 2 == 0;  // the test for groups, or for any regions
            for (int k = 0; k < 4; ++k) {
                r[k] = region(oneVelocity || (trial + k) % 3 == 0);
                const int c = trial % 3;
                if ((trial + k) % 7 == 0) {  // one bound standing still along the ray on one axis
                    r[k].betaLo[c] = -d[c];
                    if (oneVelocity) r[k].betaHi[c] = -d[c];
                    ++zeroDenominators;
                }
                if ((trial + k) % 13 == 0) {  // a velocity component of ±0
                    r[k].betaLo[c] = (trial + k) % 2 ? 0.0 : -0.0;
                    if (oneVelocity || (trial + k) % 3 == 0) r[k].betaHi[c] = r[k].betaLo[c];
                }
                if ((trial + k) % 17 == 0) {  // an empty group: an inverted box
                    r[k].lo = Vec3(INFINITY, INFINITY, INFINITY);
                    r[k].hi = -r[k].lo;
                }
                if ((trial + k) % 5 < 3) {  // a window of world time, some open on one side
                    const double begin = 6 * u(rng) - 3;
                    if ((trial + k) % 5 != 1) r[k].windowBegin = begin;
                    if ((trial + k) % 5 != 2) r[k].windowEnd = begin + 4 * std::abs(u(rng));
                }
                four.set(k, r[k]);
            }
            const double t = 5 * u(rng), sHi = trial % 5 == 0 ? INFINITY : 60.0;
            const double sLo = trial % 9 == 0 ? -0.0 : trial % 9 == 1 ? 1.5 : 0.0;
            double entry[4];
            const unsigned hit = kind.test(o, d, t, four, oneVelocity, sLo, sHi, entry);
            for (int k = 0; k < 4; ++k) {
                double e, x, lo = sLo, hi = sHi;
                GroupTree::clipToWindow(t, r[k].windowBegin, r[k].windowEnd, &lo, &hi);
                bool expected = GroupTree::range(o, d, t - r[k].reference, r[k].lo, r[k].hi,
                                                 r[k].betaLo, r[k].betaHi, lo, hi, &e, &x);
                ASSERT_EQ((hit >> k & 1) != 0, expected) << kind.name << " " << trial << " lane " << k;
                if (expected) {
                    ++met;
                    // The same bits, the sign of a zero included.
                    ASSERT_EQ(std::memcmp(&entry[k], &e, sizeof e), 0)
                        << kind.name << " " << trial << " lane " << k << ": " << entry[k] << " vs " << e;
                }
            }
        }
        EXPECT_GT(met, 3000) << kind.name;
        EXPECT_GT(zeroDenominators, 8000) << kind.name;
    }
}

// End to end: a swarm of bodies, each with its own velocity (one at rest), queried through the
// group tree, against each body in a scene of its own (one group, which the tree does not
// cull): the same nearest hit and the same occlusion for rays from anywhere, at any time, in
// any direction, including rays that start among the bodies.
TEST(GroupTree, CulledQueryMatchesEveryBodyAlone) {
    using test::uvSphere;
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<MeshDesc> bodies;
    for (int i = 0; i < 40; ++i) {
        MeshDesc m = uvSphere(Vec3(5 * u(rng), 5 * u(rng), -12 + 4 * u(rng)), 0.8, 16, 8, true);
        Vec3 beta(u(rng), u(rng), u(rng));
        m.velocity = i == 0 ? Vec3() : normalize(beta) * (0.85 * std::abs(u(rng)));
        bodies.push_back(std::move(m));
    }
    auto sceneOf = [](const std::vector<MeshDesc>& meshes) {
        SceneDesc d;
        d.materials.push_back(test::constantMaterial(BsdfKind::Lambert, 0.5));
        d.meshes = meshes;
        return d;
    };
    Scene swarm(sceneOf(bodies));
    ASSERT_EQ(swarm.groups().size(), bodies.size());
    ViewRange view;
    view.camera = Vec3(0, 0, 0);
    view.tMin = view.tMax = 12;  // when the camera sees the bodies where they are at t = 0
    LightConeVisibility tree(swarm, view);
    const VisibilityStrategy& culled = tree;
    std::vector<std::unique_ptr<Scene>> alone;
    std::vector<std::unique_ptr<VisibilityStrategy>> queries;
    for (const MeshDesc& m : bodies) {
        alone.push_back(std::make_unique<Scene>(sceneOf({m})));
        queries.push_back(std::make_unique<LightConeVisibility>(*alone.back(), view));
    }
    int hits = 0, blocked = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        // From the camera's neighbourhood about when it sees the bodies where they are at t = 0,
        // or from among the bodies about then; the times either side of the tree's reference
        // times.
        const bool among = trial % 2 == 1;
        Vec3 o = among ? Vec3(7 * u(rng), 7 * u(rng), -12 + 5 * u(rng))
                       : Vec3(u(rng), u(rng), 2 + u(rng));
        Vec3 d = among ? normalize(Vec3(u(rng), u(rng), u(rng)))
                       : normalize(Vec3(0.6 * u(rng), 0.6 * u(rng), -1));
        const WorldRay ray{{among ? 3 * u(rng) : 12 + 4 * u(rng), o}, d, -1, {}, 0};
        ConeHit h;
        const bool found = culled.intersect(ray, &h);
        double nearest = INFINITY;
        for (const auto& q : queries) {
            ConeHit one;
            if (q->intersect(ray, &one)) nearest = std::min(nearest, one.s);
        }
        ASSERT_EQ(found, nearest < INFINITY) << "trial " << trial;
        if (found) {
            ++hits;
            EXPECT_NEAR(h.s, nearest, 1e-9 * (1 + nearest)) << "trial " << trial;
        }
        const double sMax = 30 * std::abs(u(rng));
        bool any = false;
        for (const auto& q : queries) any |= q->occluded(ray, sMax);
        ASSERT_EQ(culled.occluded(ray, sMax), any) << "trial " << trial;
        blocked += any;
    }
    EXPECT_GT(hits, 500);
    EXPECT_GT(blocked, 300);
}

// End to end, the pieces of a world line: a body whose world line zig-zags through 24 pieces
// (physics.md 13), queried through the tree, against each piece alone with no window, queried
// by hand over its window only (the ray started where it enters the window, and stopped where
// it leaves it): the same nearest hit and the same occlusion.
TEST(GroupTree, PiecesOfAWorldLineMatchEachPieceAloneInItsWindow) {
    using test::uvSphere;
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> times;
    std::vector<Vec3> places;
    Vec3 p(0, 0, -12);
    for (int k = 0; k <= 24; ++k) {
        times.push_back(-30 + 1.5 * k);
        if (k > 0) p += normalize(Vec3(u(rng), u(rng), u(rng))) * (1.5 * 0.85 * std::abs(u(rng)));
        places.push_back(p);
    }
    SceneDesc line;
    line.materials.push_back(test::constantMaterial(BsdfKind::Lambert, 0.5));
    MeshDesc body = uvSphere(Vec3(0, 0, -12), 1.0, 16, 8, true);
    body.worldLine = std::make_shared<const WorldLine>(WorldLine::linear(times, places, "zigzag"));
    line.meshes = {body};
    expandWorldLines(line);
    ASSERT_EQ(line.meshes.size(), 26u);  // at rest before and after, 24 pieces between
    Scene scene(line);
    ViewRange view;
    view.camera = Vec3(0, 0, 0);
    view.tMin = -10, view.tMax = 10;
    LightConeVisibility tree(scene, view);
    const VisibilityStrategy& culled = tree;
    struct Alone {
        std::unique_ptr<Scene> scene;
        std::unique_ptr<VisibilityStrategy> query;
        double begin, end;
    };
    std::vector<Alone> pieces;
    for (MeshDesc m : line.meshes) {
        SceneDesc d;
        d.materials = line.materials;
        const double begin = m.windowBegin, end = m.windowEnd;
        m.windowBegin = -INFINITY;
        m.windowEnd = INFINITY;
        d.meshes = {m};
        auto sc = std::make_unique<Scene>(d);
        auto q = std::make_unique<LightConeVisibility>(*sc, view);
        pieces.push_back({std::move(sc), std::move(q), begin, end});
    }
    // The look-backs [s0, s1] of a piece's window for a ray at time t, and the ray moved on to s0.
    auto within = [](const WorldRay& ray, const Alone& a, double* s0, double* s1, WorldRay* moved) {
        *s0 = std::max(0.0, ray.origin.t - a.end);
        *s1 = ray.origin.t - a.begin;
        *moved = WorldRay{{ray.origin.t - *s0, ray.origin.x + ray.direction * *s0}, ray.direction, -1, {}, 0};
        return *s0 < *s1;
    };
    std::vector<int> piecesSeen(pieces.size());
    int hits = 0, blocked = 0, severalMet = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        // Aimed, give or take the body's size, at where the world line is at a time te, from
        // the camera's neighbourhood or from near the body, at the time light from there
        // arrives: most rays meet a piece, some two or more.
        const bool among = trial % 2 == 1;
        const double te = -33 + 42 * 0.5 * (1 + u(rng));
        const int k = std::clamp(int((te + 30) / 1.5), 0, 23);
        const double f = std::clamp((te - times[k]) / 1.5, 0.0, 1.0);
        const Vec3 at = places[k] + (places[k + 1] - places[k]) * f + Vec3(u(rng), u(rng), u(rng)) * 1.2;
        const Vec3 o = among ? at + normalize(Vec3(u(rng), u(rng), u(rng))) * (3 + 3 * std::abs(u(rng)))
                             : Vec3(u(rng), u(rng), 1 + u(rng));
        const Vec3 d = normalize(at - o);
        const WorldRay ray{{te + length(at - o), o}, d, -1, {}, 0};
        ConeHit h;
        const bool found = culled.intersect(ray, &h);
        double nearest = INFINITY;
        int which = -1, meeting = 0;
        for (size_t k = 0; k < pieces.size(); ++k) {
            double s0, s1;
            WorldRay moved{{0, Vec3()}, d, -1, {}, 0};
            if (!within(ray, pieces[k], &s0, &s1, &moved)) continue;
            ConeHit one;
            if (!pieces[k].query->intersect(moved, &one, s1 - s0)) continue;
            ++meeting;
            if (s0 + one.s < nearest) {
                nearest = s0 + one.s;
                which = int(k);
            }
        }
        ASSERT_EQ(found, nearest < INFINITY) << "trial " << trial;
        severalMet += meeting > 1;
        if (found) {
            ++hits;
            ++piecesSeen[which];
            // The piece alone is queried from another origin, so the hit differs by the
            // rounding of the float vertices' rest-frame test, not of the same ray's.
            EXPECT_NEAR(h.s, nearest, 2e-6 * (1 + nearest)) << "trial " << trial;
        }
        const double sMax = 30 * std::abs(u(rng));
        bool any = false;
        for (const Alone& a : pieces) {
            double s0, s1;
            WorldRay moved{{0, Vec3()}, d, -1, {}, 0};
            if (within(ray, a, &s0, &s1, &moved) && s0 < sMax)
                any |= a.query->occluded(moved, std::min(s1, sMax) - s0);
        }
        ASSERT_EQ(culled.occluded(ray, sMax), any) << "trial " << trial;
        blocked += any;
    }
    EXPECT_GT(hits, 1000);
    EXPECT_GT(blocked, 500);
    EXPECT_GT(severalMet, 100);  // where the nearest piece is the tree's to find
    int seen = 0;
    for (int n : piecesSeen) seen += n > 0;
    EXPECT_GT(seen, 20);  // of the 26 pieces
}
