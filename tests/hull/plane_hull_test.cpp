// buildPlaneHull: plane budget, containment of every point, vertex bound 2N - 4, nesting, boxes, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "hull/hull.h"
#include "hull/named_clouds.h"

namespace proxycook {
namespace {

using Cloud = std::vector<Vec3>;
using test::checkTolerance;
using test::sizeOf;
using test::volumeOf;

// The standard clouds are hull/named_clouds.h's; this file's near-coplanar one is a slab of this half-thickness.
constexpr double kPlaneHullSlab = 1e-4;

TEST(PlaneHull, ContainsEveryPointWithinBudget) {
    for (const auto& [name, points] : test::makeNamedClouds(3000, kPlaneHullSlab)) {
        SCOPED_TRACE(name);
        const Result<ConvexHull> full = buildFullHull(points);
        ASSERT_TRUE(full.ok());
        const double full_volume = volumeOf(*full);
        double previous = HUGE_VAL;
        for (int n : {8, 12, 16, 32, 64}) {
            SCOPED_TRACE(n);
            const Result<ConvexHull> hull = buildPlaneHull(points, n, 0);
            ASSERT_TRUE(hull.ok()) << hull.error().message();
            EXPECT_LE(hull->planes.size(), static_cast<size_t>(n));
            EXPECT_LE(hull->vertices.size(), static_cast<size_t>(2 * n - 4));
            const Status check = checkHull(*hull, checkTolerance(points));
            EXPECT_TRUE(check.ok()) << check.error().message();
            const HullContainment c = measureContainment(*hull, points, 1e-9 * sizeOf(points));
            EXPECT_EQ(c.points_outside, 0) << "max outside " << c.max_outside_distance;
            // Every plane is one of the full hull's planes (the offset may be pushed out by rounding only).
            for (const Plane& p : hull->planes) {
                bool found = false;
                for (const Plane& q : full->planes)
                    found |= p.normal == q.normal && std::fabs(p.d - q.d) <= checkTolerance(points);
                EXPECT_TRUE(found);
            }
            // Conservative, and tighter with more planes (the dual hulls are nested).
            const double volume = volumeOf(*hull);
            EXPECT_GE(volume, full_volume * (1 - 1e-9));
            EXPECT_LE(volume, previous * (1 + 1e-9));
            previous = volume;
        }
    }
}

TEST(PlaneHull, FullPlaneBudgetGivesTheFullHull) {
    const auto clouds = test::makeNamedClouds(500, kPlaneHullSlab);
    const Result<ConvexHull> full = buildFullHull(test::cloudNamed(clouds, "cube"));
    ASSERT_TRUE(full.ok());
    const Result<ConvexHull> hull =
        buildPlaneHull(test::cloudNamed(clouds, "cube"), static_cast<int>(full->planes.size()), 0);
    ASSERT_TRUE(hull.ok());
    EXPECT_EQ(hull->vertices, full->vertices);
    EXPECT_EQ(hull->faces, full->faces);
}

TEST(PlaneHull, BoxNeedsSixPlanes) {
    // A box with points inside: 6 planes give the box exactly; 5 hull planes cannot bound it.
    std::mt19937 rng(0x1ee7c0de);
    std::uniform_real_distribution<double> uni(-1, 1);
    Cloud points;
    for (int k = 0; k < 8; ++k)
        points.push_back({k & 1 ? 2.0 : -2.0, k & 2 ? 1.0 : -1.0, k & 4 ? 0.5 : -0.5});
    for (int i = 0; i < 200; ++i)
        points.push_back({2 * uni(rng), uni(rng), 0.5 * uni(rng)});
    const Result<ConvexHull> six = buildPlaneHull(points, 6, 0);
    ASSERT_TRUE(six.ok()) << six.error().message();
    EXPECT_EQ(six->planes.size(), 6u);
    EXPECT_EQ(six->vertices.size(), 8u);
    EXPECT_NEAR(volumeOf(*six), 8.0, 1e-12);
    // Five of the box's own planes leave it unbounded: the result is a bounding polytope of at most 5 other
    // planes (a prism or tetrahedron), still containing every point.
    const Result<ConvexHull> five = buildPlaneHull(points, 5, 0);
    ASSERT_TRUE(five.ok()) << five.error().message();
    EXPECT_LE(five->planes.size(), 5u);
    EXPECT_TRUE(checkHull(*five, 1e-9));
    EXPECT_EQ(measureContainment(*five, points, 1e-9).points_outside, 0);
    EXPECT_GT(volumeOf(*five), 8.0);
}

TEST(PlaneHull, OctahedronFromCubePlanes) {
    // A cuboctahedron-like cloud: the sphere hull's 8 diagonal planes alone bound an octahedron.
    Cloud points;
    for (int k = 0; k < 8; ++k)
        points.push_back({k & 1 ? 1.0 : -1.0, k & 2 ? 1.0 : -1.0, k & 4 ? 1.0 : -1.0});
    for (int a = 0; a < 3; ++a)
        for (double s : {-1.5, 1.5}) {
            Vec3 p;
            p[a] = s;
            points.push_back(p);  // pyramids on the faces: 24 triangles, 14 vertices
        }
    const Result<ConvexHull> full = buildFullHull(points);
    ASSERT_TRUE(full.ok());
    ASSERT_EQ(full->planes.size(), 24u);
    for (int n : {6, 8, 10, 16}) {
        const Result<ConvexHull> hull = buildPlaneHull(points, n, 0);
        ASSERT_TRUE(hull.ok()) << n << ": " << hull.error().message();
        EXPECT_LE(hull->planes.size(), static_cast<size_t>(n));
        EXPECT_EQ(measureContainment(*hull, points, 1e-12).points_outside, 0);
    }
}

TEST(PlaneHull, Deterministic) {
    for (const auto& [name, points] : test::makeNamedClouds(3000, kPlaneHullSlab)) {
        const Result<ConvexHull> a = buildPlaneHull(points, 14, 0);
        const Result<ConvexHull> b = buildPlaneHull(points, 14, 0);
        ASSERT_TRUE(a.ok() && b.ok());
        EXPECT_EQ(a->vertices, b->vertices) << name;
        EXPECT_EQ(a->faces, b->faces) << name;
        EXPECT_EQ(a->planes, b->planes) << name;
    }
}

TEST(PlaneHull, ToleranceUsesFewerPlanes) {
    const auto clouds = test::makeNamedClouds(3000, kPlaneHullSlab);
    const Cloud& sphere = test::cloudNamed(clouds, "sphere");
    const Result<ConvexHull> tight = buildPlaneHull(sphere, 200, 0);
    const Result<ConvexHull> loose = buildPlaneHull(sphere, 200, 0.05);
    ASSERT_TRUE(tight.ok() && loose.ok());
    EXPECT_LT(loose->planes.size(), tight->planes.size());
    EXPECT_EQ(measureContainment(*loose, sphere, 1e-9).points_outside, 0);
}

TEST(PlaneHull, SliverThinnerThanTheRangeIsRefused) {
    // fuzz_hull/plane_hull_sliver_dual_overflow: 8 long, under 1e-300 thick. Its planes' distances from the centre
    // underflow, the dual points overflowed the greedy hull's products, every distance was NaN and the simplex
    // search indexed point -1. The full hull is fine; the plane hull must refuse with a named error.
    const Cloud points{{0x1p+2, 0, 0},
                       {-0x1.0000000003p+2, 0, 0},
                       {0, 0x1.01p-1019, 0},
                       {0, 0x1.01p-1011, 0},
                       {0, 0x0.0000000000008p-1022, 0x1.01p-1019},
                       {0, 0, 0x0.00000000dp-1022},
                       {0, 0, 0}};
    // Under 1e-300 thick on 8 long is flat by hullIsFlat: refused as such by every builder, before any dual.
    const Result<ConvexHull> full = buildFullHull(points);
    ASSERT_FALSE(full);
    EXPECT_EQ(full.error().code, "flat") << full.error().message();
    const Result<ConvexHull> hull = buildPlaneHull(points, 8, 0x1p-4);
    ASSERT_FALSE(hull);
    EXPECT_TRUE(hull.error().code == "flat" || hull.error().code == "numeric-range") << hull.error().message();
}

TEST(PlaneHull, BadBudget) {
    const auto clouds = test::makeNamedClouds(100, kPlaneHullSlab);
    const Result<ConvexHull> r = buildPlaneHull(test::cloudNamed(clouds, "cube"), 3, 0);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::Usage);
}

}  // namespace
}  // namespace proxycook
