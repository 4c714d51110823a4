// Convex–convex overlap (hull_intersect.h) against a brute-force separating axis test that projects both hulls
// on every face normal and every edge-pair cross product (no Gauss-map pruning), on boxes and random hulls.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hull/box_hull.h"
#include "hull/hull.h"
#include "hull/hull_intersect.h"

namespace proxycook {
namespace {

using test::boxHull;

Mat4 rotation(Vec3 axis, double angle, Vec3 t = {}) {
    axis = axis / length(axis);
    const double s = std::sin(angle / 2);
    return composeTrs(t, Quat{axis.x * s, axis.y * s, axis.z * s, std::cos(angle / 2)}, {1, 1, 1});
}

Mat4 translate(Vec3 t) { return composeTrs(t, Quat{}, {1, 1, 1}); }

// Largest gap between the projections of the two vertex sets on `axis` (negative: the intervals overlap).
double gapOn(Vec3 axis, const ConvexHull& a, const ConvexHull& b) {
    const double len = length(axis);
    if (!(len > 1e-12)) return -HUGE_VAL;
    axis = axis / len;
    double amin = HUGE_VAL, amax = -HUGE_VAL, bmin = HUGE_VAL, bmax = -HUGE_VAL;
    for (const Vec3& v : a.vertices)
        amin = std::min(amin, dot(axis, v)), amax = std::max(amax, dot(axis, v));
    for (const Vec3& v : b.vertices)
        bmin = std::min(bmin, dot(axis, v)), bmax = std::max(bmax, dot(axis, v));
    return std::max(bmin - amax, amin - bmax);
}

std::vector<Vec3> edgeDirections(const ConvexHull& h) {
    std::vector<Vec3> out;
    for (const auto& f : h.faces)
        for (size_t i = 0; i < f.size(); ++i)
            out.push_back(h.vertices[static_cast<size_t>(f[(i + 1) % f.size()])] -
                          h.vertices[static_cast<size_t>(f[i])]);
    return out;
}

std::vector<Vec3> faceNormals(const ConvexHull& h) {
    std::vector<Vec3> out;
    for (const auto& f : h.faces) {
        const Vec3 a = h.vertices[static_cast<size_t>(f[0])];
        out.push_back(cross(h.vertices[static_cast<size_t>(f[1])] - a, h.vertices[static_cast<size_t>(f[2])] - a));
    }
    return out;
}

struct BruteForce {
    double face = -HUGE_VAL;  // best gap over face normals only
    double all = -HUGE_VAL;   // best gap over face normals and all edge-pair crosses
};

BruteForce bruteForceGap(const ConvexHull& a, const ConvexHull& b) {
    BruteForce r;
    for (const auto* h : {&a, &b})
        for (const Vec3& n : faceNormals(*h))
            r.face = std::max(r.face, gapOn(n, a, b));
    r.all = r.face;
    for (const Vec3& ea : edgeDirections(a))
        for (const Vec3& eb : edgeDirections(b))
            r.all = std::max(r.all, gapOn(cross(ea, eb), a, b));
    return r;
}

TEST(HullIntersect, CubesOverlappingSeparatedTouching) {
    const ConvexHull a = boxHull({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5});
    auto moved = [&](Vec3 t) { return transformHull(a, translate(t)); };
    EXPECT_TRUE(hullsOverlap(a, moved({0.5, 0, 0})));
    EXPECT_TRUE(hullsOverlap(a, a));
    EXPECT_FALSE(hullsOverlap(a, moved({1.5, 0, 0})));
    EXPECT_FALSE(hullsOverlap(a, moved({1.0 + 1e-6, 0, 0})));
    // Touching counts: face-face, edge-edge, vertex-vertex contact.
    EXPECT_TRUE(hullsOverlap(a, moved({1.0, 0, 0})));
    EXPECT_TRUE(hullsOverlap(a, moved({1.0, 1.0, 0})));
    EXPECT_TRUE(hullsOverlap(a, moved({1.0, 1.0, 1.0})));
    EXPECT_NEAR(hullSeparation(a, moved({1.5, 0, 0})), 0.5, 1e-15);
    EXPECT_NEAR(hullSeparation(a, moved({0.75, 0, 0})), -0.25, 1e-15);  // penetration depth
    // The gap reports near pairs.
    EXPECT_FALSE(hullsOverlap(a, moved({1.2, 0, 0}), 0.1));
    EXPECT_TRUE(hullsOverlap(a, moved({1.2, 0, 0}), 0.25));
    // Empty hulls overlap nothing.
    EXPECT_FALSE(hullsOverlap(a, ConvexHull{}));
}

TEST(HullIntersect, FarFromOriginSameAnswers) {
    const ConvexHull a = boxHull({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5});
    const Vec3 far{1e7, -3e7, 2e7};
    for (double dx : {0.5, 1.0, 1.0 + 1e-6, 1.5}) {
        const ConvexHull b = transformHull(a, translate({dx, 0, 0}));
        const ConvexHull fa = transformHull(a, translate(far));
        const ConvexHull fb = transformHull(a, translate(far + Vec3{dx, 0, 0}));
        EXPECT_EQ(hullsOverlap(a, b), hullsOverlap(fa, fb)) << dx;
    }
}

// Cube A = [-1, 1]^3 and cube B turned so that one of its edges, along u = (1, -1, 0)/sqrt2, is a ridge pointing at
// A's edge x = y = 1 (along z), a gap g away along (1, 1, 0)/sqrt2. For 0 < g < 1 no face normal of either cube
// separates them (A's faces see B's long ridge, B's ridge faces see A's corner), only the cross product of the
// two edges does. The test must find that range and agree with brute force everywhere else.
TEST(HullIntersect, OnlyAnEdgeEdgeAxisSeparates) {
    const ConvexHull a = boxHull({-1, -1, -1}, {1, 1, 1});
    const Vec3 u{1 / std::sqrt(2.0), -1 / std::sqrt(2.0), 0};
    const Vec3 diagonal{1 / std::sqrt(2.0), 1 / std::sqrt(2.0), 0};
    int edge_only = 0;
    for (double sign : {-1.0, 1.0}) {
        const Mat4 turn = multiply(rotation(u, sign * M_PI / 4), rotation({0, 0, 1}, -M_PI / 4));
        for (int step = 0; step <= 200; ++step) {
            const double g = -0.5 + 2.0 * step / 200;
            Mat4 place = turn;
            const Vec3 centre = Vec3{1, 1, 0} + diagonal * (g + std::sqrt(2.0));
            place.at(0, 3) = centre.x;
            place.at(1, 3) = centre.y;
            place.at(2, 3) = centre.z;
            const ConvexHull b = transformHull(a, place);
            const BruteForce brute = bruteForceGap(a, b);
            if (std::fabs(brute.all) < 1e-9) continue;  // touching within rounding: either answer is fine
            EXPECT_EQ(hullsOverlap(a, b), brute.all <= 0) << "g = " << g << " brute " << brute.all;
            EXPECT_EQ(hullsOverlap(b, a), brute.all <= 0) << "g = " << g << " (swapped)";
            // The pruned axis set is a subset of brute force's: its best gap can only be smaller, never larger.
            EXPECT_LE(hullSeparation(a, b), brute.all + 1e-12) << g;
            if (brute.face <= 0 && brute.all > 1e-6) {
                ++edge_only;
                EXPECT_FALSE(hullsOverlap(a, b)) << "g = " << g;
                EXPECT_NEAR(hullSeparation(a, b), g, 1e-12) << "the edge-edge gap is g";
            }
        }
    }
    EXPECT_GT(edge_only, 50);
}

TEST(HullIntersect, RandomHullsMatchBruteForce) {
    std::mt19937 rng(0x1ee7c0de);
    std::uniform_real_distribution<double> unit(-1, 1);
    std::uniform_real_distribution<double> angle(0, 2 * M_PI);
    auto randomHull = [&](int points) {
        std::vector<Vec3> cloud;
        for (int i = 0; i < points; ++i)
            cloud.push_back({unit(rng), 0.5 * unit(rng), 0.3 * unit(rng)});
        auto hull = buildFullHull(cloud);
        EXPECT_TRUE(hull.ok());
        return *hull;
    };
    int overlaps = 0, separated = 0, edge_only = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const ConvexHull a = randomHull(12 + trial % 20);
        const ConvexHull base = randomHull(12 + (trial * 7) % 20);
        const Vec3 axis{unit(rng), unit(rng), unit(rng)};
        const Vec3 offset = Vec3{unit(rng), unit(rng), unit(rng)} * 1.6;
        const ConvexHull b = transformHull(base, rotation(axis, angle(rng), offset));
        const BruteForce brute = bruteForceGap(a, b);
        if (std::fabs(brute.all) < 1e-9) continue;
        const bool expected = brute.all <= 0;
        EXPECT_EQ(hullsOverlap(a, b), expected) << "trial " << trial << " brute gap " << brute.all;
        EXPECT_EQ(hullsOverlap(b, a), expected) << "trial " << trial << " (swapped)";
        if (!expected) {
            EXPECT_LE(hullSeparation(a, b), brute.all + 1e-12) << trial;
        }
        (expected ? overlaps : separated) += 1;
        if (brute.face <= 0 && brute.all > 0) ++edge_only;
    }
    // The sample must exercise both answers and the edge-edge case.
    EXPECT_GT(overlaps, 30);
    EXPECT_GT(separated, 30);
    EXPECT_GT(edge_only, 0);
}

TEST(HullIntersect, TransformHullMirrorsKeepOutwardFaces) {
    const ConvexHull a = boxHull({0, 0, 0}, {1, 2, 3});
    Mat4 mirror;
    mirror.at(0, 0) = -2;  // mirror in x with a scale
    mirror.at(1, 3) = 5;
    const ConvexHull m = transformHull(a, mirror);
    Vec3 centre;
    for (const Vec3& v : m.vertices)
        centre += v;
    centre = centre / 8.0;
    ASSERT_EQ(m.planes.size(), 6u);
    for (size_t f = 0; f < m.faces.size(); ++f) {
        EXPECT_NEAR(length(m.planes[f].normal), 1.0, 1e-15);
        EXPECT_LT(m.planes[f].distance(centre), 0) << "face " << f << " points inward";
        for (int v : m.faces[f])
            EXPECT_NEAR(m.planes[f].distance(m.vertices[static_cast<size_t>(v)]), 0, 1e-15);
    }
    EXPECT_EQ(m.vertices[7], (Vec3{-2, 7, 3}));
    EXPECT_TRUE(hullsOverlap(m, transformHull(m, translate({-1.9, 0, 0}))));
    EXPECT_FALSE(hullsOverlap(m, transformHull(m, translate({-2.1, 0, 0}))));
}

}  // namespace
}  // namespace proxycook
