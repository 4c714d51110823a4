// buildSimplifiedHull: budgets, containment in the full hull (exact), the full-budget identity, the tolerance stop,
// determinism and the error ladder.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "hull/hull.h"
#include "hull/named_clouds.h"
#include "hull/predicates.h"

namespace proxycook {
namespace {

using Cloud = std::vector<Vec3>;
using test::checkTolerance;
using test::volumeOf;

// The standard clouds are hull/named_clouds.h's; this file's near-coplanar one is a slab of this half-thickness (1e-7
// is flat).
constexpr double kSimplifiedHullSlab = 1e-5;

// Exactly on or below every face of the full hull (three corners of each polygon span its plane).
bool insideExactly(const ConvexHull& full, Vec3 p) {
    for (const auto& f : full.faces)
        if (orient3d(full.vertices[f[0]], full.vertices[f[1]], full.vertices[f[2]], p) > 0) return false;
    return true;
}

TEST(SimplifiedHull, BudgetKeptAndInsideFullHullOnRandomClouds) {
    for (const auto& [name, points] : test::makeNamedClouds(3000, kSimplifiedHullSlab)) {
        SCOPED_TRACE(name);
        const Result<ConvexHull> full = buildFullHull(points);
        ASSERT_TRUE(full.ok()) << full.error().message();
        std::set<std::array<double, 3>> inputs;
        for (const Vec3& p : points)
            inputs.insert({p.x, p.y, p.z});
        double previous_volume = 0;
        for (int n : {4, 5, 8, 16, 32, 64}) {
            SCOPED_TRACE(n);
            const Result<ConvexHull> hull = buildSimplifiedHull(points, n, 0);
            ASSERT_TRUE(hull.ok()) << hull.error().message();
            EXPECT_LE(hull->vertices.size(), static_cast<size_t>(n));
            EXPECT_LE(hull->vertices.size(), full->vertices.size());
            const Status check = checkHull(*hull, checkTolerance(points));
            EXPECT_TRUE(check.ok()) << check.error().message();
            for (const Vec3& v : hull->vertices) {
                EXPECT_TRUE(inputs.count({v.x, v.y, v.z})) << "vertex is not an input point";
                EXPECT_TRUE(insideExactly(*full, v)) << "vertex outside the full hull";
            }
            // Each start's greedy hulls are nested and small budgets keep the best of several starts, so the kept
            // volume never shrinks with the budget (64 vertices dwarf any 32-vertex hull on these clouds).
            const double volume = volumeOf(*hull);
            EXPECT_GE(volume, previous_volume * (1 - 1e-12));
            EXPECT_LE(volume, volumeOf(*full) * (1 + 1e-12));
            previous_volume = volume;
        }
    }
}

TEST(SimplifiedHull, ExactBudgetOnSphere) {
    // Every sphere point is a full-hull vertex, so the budget is met exactly.
    const auto clouds = test::makeNamedClouds(2000, kSimplifiedHullSlab);
    const Cloud& sphere = test::cloudNamed(clouds, "sphere");
    for (int n : {4, 7, 16, 64, 255}) {
        const Result<ConvexHull> hull = buildSimplifiedHull(sphere, n, 0);
        ASSERT_TRUE(hull.ok());
        EXPECT_EQ(hull->vertices.size(), static_cast<size_t>(n));
        // Triangulated sphere hull in general position: 2V - 4 triangles.
        EXPECT_EQ(hull->faces.size(), static_cast<size_t>(2 * n - 4));
    }
}

TEST(SimplifiedHull, FullBudgetGivesTheFullHull) {
    for (const auto& [name, points] : test::makeNamedClouds(2000, kSimplifiedHullSlab)) {
        SCOPED_TRACE(name);
        const Result<ConvexHull> full = buildFullHull(points);
        const Result<ConvexHull> hull = buildSimplifiedHull(points, 1 << 30, 0);
        ASSERT_TRUE(full.ok() && hull.ok());
        EXPECT_EQ(hull->vertices, full->vertices);
        EXPECT_EQ(hull->faces, full->faces);
        EXPECT_EQ(hull->planes, full->planes);
    }
    // A grid cube: many exactly coplanar and collinear points, merged into 6 squares with 8 corners.
    Cloud grid;
    for (int i = 0; i <= 6; ++i)
        for (int j = 0; j <= 6; ++j)
            for (int k = 0; k <= 6; ++k)
                grid.push_back({i * 0.5, j * 0.5, k * 0.5});
    const Result<ConvexHull> hull = buildSimplifiedHull(grid, 1000, 0);
    ASSERT_TRUE(hull.ok());
    EXPECT_EQ(hull->vertices.size(), 8u);
    EXPECT_EQ(hull->faces.size(), 6u);
    for (const auto& f : hull->faces)
        EXPECT_EQ(f.size(), 4u);
}

TEST(SimplifiedHull, ToleranceStopsOnPerturbedCube) {
    // A cube's corners plus points on its faces bulged outward by at most 1e-3.
    std::mt19937 rng(0x1ee7c0de);
    std::uniform_real_distribution<double> uni(-0.95, 0.95), bump(0, 1e-3);
    Cloud points;
    for (int k = 0; k < 8; ++k)
        points.push_back({k & 1 ? 1.0 : -1.0, k & 2 ? 1.0 : -1.0, k & 4 ? 1.0 : -1.0});
    for (int i = 0; i < 600; ++i) {
        const int axis = i % 3;
        const double s = (i / 3) % 2 ? 1.0 : -1.0;
        Vec3 p{uni(rng), uni(rng), uni(rng)};
        p[axis] = s * (1 + bump(rng));
        points.push_back(p);
    }
    // diagonal = 2 sqrt(3) ~ 3.46: tolerance 1e-3 stops at 3.5e-3 > 1e-3.
    const Result<ConvexHull> coarse = buildSimplifiedHull(points, 1000, 1e-3);
    ASSERT_TRUE(coarse.ok());
    EXPECT_EQ(coarse->vertices.size(), 8u);
    EXPECT_EQ(coarse->faces.size(), 6u);
    for (const Vec3& v : coarse->vertices)
        EXPECT_EQ(std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z), 3.0);
    const HullContainment c = measureContainment(*coarse, points, 0);
    EXPECT_GT(c.points_outside, 0);
    EXPECT_LE(c.max_outside_distance, 1e-3);
    // Tolerance below the bulges keeps going.
    const Result<ConvexHull> fine = buildSimplifiedHull(points, 1000, 1e-6);
    ASSERT_TRUE(fine.ok());
    EXPECT_GT(fine->vertices.size(), 8u);
}

TEST(SimplifiedHull, Deterministic) {
    for (const auto& [name, points] : test::makeNamedClouds(5000, kSimplifiedHullSlab)) {
        const Result<ConvexHull> a = buildSimplifiedHull(points, 24, 0);
        const Result<ConvexHull> b = buildSimplifiedHull(points, 24, 0);
        ASSERT_TRUE(a.ok() && b.ok());
        EXPECT_EQ(a->vertices, b->vertices) << name;
        EXPECT_EQ(a->faces, b->faces) << name;
        EXPECT_EQ(a->planes, b->planes) << name;
    }
}

TEST(SimplifiedHull, PointsOutsideAreReportedAndBounded) {
    const auto clouds = test::makeNamedClouds(4000, kSimplifiedHullSlab);
    const Cloud& sphere = test::cloudNamed(clouds, "sphere");
    const Result<ConvexHull> hull = buildSimplifiedHull(sphere, 16, 0);
    ASSERT_TRUE(hull.ok());
    const HullContainment c = measureContainment(*hull, sphere, 1e-12);
    EXPECT_GT(c.points_outside, 0);
    EXPECT_GT(c.max_outside_distance, 0.0);
    // 16 well-spread points on the unit sphere leave every point within ~0.2 of the polytope.
    EXPECT_LT(c.max_outside_distance, 0.35);
}

TEST(SimplifiedHull, ErrorLadder) {
    const Cloud three{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    Result<ConvexHull> r = buildSimplifiedHull(three, 8, 0);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, "too-few-points");
    const Cloud same(10, Vec3{1, 2, 3});
    r = buildSimplifiedHull(same, 8, 0);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, "too-few-points");
    Cloud line, plane;
    for (int i = 0; i < 20; ++i)
        line.push_back({i * 0.1, i * 0.2, i * 0.3});
    for (int i = 0; i < 20; ++i)
        plane.push_back({i * 0.1, (i * i % 7) * 0.2, 5.0});
    r = buildSimplifiedHull(line, 8, 0);
    ASSERT_FALSE(r.ok());
    // (0.1 i, 0.2 i, 0.3 i) rounds off its line but stays exactly coplanar.
    EXPECT_TRUE(r.error().code == "collinear" || r.error().code == "coplanar") << r.error().code;
    r = buildSimplifiedHull(plane, 8, 0);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, "coplanar");
    Cloud nan = test::cloudNamed(test::makeNamedClouds(40, kSimplifiedHullSlab), "cube");
    nan[7].y = std::nan("");
    r = buildSimplifiedHull(nan, 8, 0);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, "non-finite");
    r = buildSimplifiedHull(test::cloudNamed(test::makeNamedClouds(40, kSimplifiedHullSlab), "cube"), 3, 0);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::Usage);
    r = buildSimplifiedHull(test::cloudNamed(test::makeNamedClouds(40, kSimplifiedHullSlab), "cube"), 8, -1);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::Usage);
}

TEST(SimplifiedHull, TetrahedronFromFivePoints) {
    // The four corners of a tetrahedron plus its centroid: budget 4 takes the corners, in canonical order.
    const Cloud points{{0.25, 0.25, 0.25}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const Result<ConvexHull> hull = buildSimplifiedHull(points, 4, 0);
    ASSERT_TRUE(hull.ok());
    ASSERT_EQ(hull->vertices.size(), 4u);
    EXPECT_EQ(hull->vertices[0], (Vec3{0, 0, 0}));
    EXPECT_EQ(hull->vertices[3], (Vec3{1, 0, 0}));
    EXPECT_NEAR(volumeOf(*hull), 1.0 / 6, 1e-15);
}

}  // namespace
}  // namespace proxycook
