// buildHull (dispatch, quantum planes, engine limits, audit) and quantizePlanes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "hull/hull.h"
#include "hull/named_clouds.h"

namespace proxycook {
namespace {

using Cloud = std::vector<Vec3>;
using test::checkTolerance;
using test::volumeOf;

// The standard clouds are hull/named_clouds.h's; this file's near-coplanar one is a slab of this half-thickness.
constexpr double kBuildHullSlab = 1e-3;

int triangleCount(const ConvexHull& hull) {
    int t = 0;
    for (const auto& f : hull.faces)
        t += static_cast<int>(f.size()) - 2;
    return t;
}

TEST(QuantizePlanes, StillContainsEveryPoint) {
    for (const auto& [name, points] : test::makeNamedClouds(2000, kBuildHullSlab)) {
        SCOPED_TRACE(name);
        const Result<ConvexHull> full = buildFullHull(points);
        ASSERT_TRUE(full.ok());
        for (int k : {2, 8, 64, 1024}) {
            SCOPED_TRACE(k);
            double moved = -1;
            const Result<ConvexHull> q = quantizePlanes(*full, k, points, &moved);
            ASSERT_TRUE(q.ok()) << q.error().message();
            const double tol = checkTolerance(points);
            const Status check = checkHull(*q, tol);
            EXPECT_TRUE(check.ok()) << check.error().message();
            EXPECT_EQ(measureContainment(*q, points, tol).points_outside, 0);
            EXPECT_GE(moved, 0.0);
            EXPECT_LE(moved, tol);
            EXPECT_LE(q->planes.size(), full->planes.size());
            EXPECT_GE(volumeOf(*q), volumeOf(*full) * (1 - 1e-12));
            // Distinct exact vertices stay distinct doubles.
            std::set<std::array<double, 3>> unique;
            for (const Vec3& v : q->vertices)
                unique.insert({v.x, v.y, v.z});
            EXPECT_EQ(unique.size(), q->vertices.size());
        }
    }
}

TEST(QuantizePlanes, CoarseGridMergesVerticesAndKeepsNormalsIntegral) {
    const Cloud sphere = test::cloudNamed(test::makeNamedClouds(3000, kBuildHullSlab), "sphere");
    const Result<ConvexHull> full = buildFullHull(sphere);
    ASSERT_TRUE(full.ok());
    const Result<ConvexHull> q = quantizePlanes(*full, 3, sphere);
    ASSERT_TRUE(q.ok());
    // With |n_i| <= 3 there are at most 7^3 - 1 = 342 directions, and snapped planes collapse: far fewer faces.
    EXPECT_LT(q->planes.size(), full->planes.size() / 4);
    for (const Plane& p : q->planes) {
        const double m = std::max({std::fabs(p.normal.x), std::fabs(p.normal.y), std::fabs(p.normal.z)});
        for (int i = 0; i < 3; ++i) {
            const double scaled = p.normal[i] / m * 3;  // an integer over the largest component (itself 1..3)
            bool integral = false;
            for (int top = 1; top <= 3; ++top)
                integral |= std::fabs(scaled * top / 3 - std::round(scaled * top / 3)) < 1e-9;
            EXPECT_TRUE(integral) << p.normal[i];
        }
    }
}

TEST(QuantizePlanes, AxisAlignedBoxIsExact) {
    Cloud box;
    for (int k = 0; k < 8; ++k)
        box.push_back({k & 1 ? 3.0 : -1.0, k & 2 ? 2.0 : -2.0, k & 4 ? 1.0 : 0.0});
    const Result<ConvexHull> full = buildFullHull(box);
    ASSERT_TRUE(full.ok());
    const Result<ConvexHull> q = quantizePlanes(*full, 16, box);
    ASSERT_TRUE(q.ok());
    EXPECT_EQ(q->vertices.size(), 8u);
    EXPECT_EQ(q->faces.size(), 6u);
    std::set<std::array<double, 3>> a, b;
    for (const Vec3& v : full->vertices)
        a.insert({v.x, v.y, v.z});
    for (const Vec3& v : q->vertices)
        b.insert({v.x, v.y, v.z});
    EXPECT_EQ(a, b);
}

TEST(QuantizePlanes, BadK) {
    const Cloud cube = test::cloudNamed(test::makeNamedClouds(100, kBuildHullSlab), "cube");
    const Result<ConvexHull> full = buildFullHull(cube);
    ASSERT_TRUE(full.ok());
    EXPECT_EQ(quantizePlanes(*full, 0, cube).error().kind, ErrorKind::Usage);
    EXPECT_EQ(quantizePlanes(*full, 1 << 16, cube).error().kind, ErrorKind::Usage);
}

TEST(EngineLimits, KnownValues) {
    EXPECT_EQ(engineLimits(Engine::PhysXGpu).max_vertices, 64);
    EXPECT_EQ(engineLimits(Engine::PhysXGpu).max_polygons, 64);
    EXPECT_EQ(engineLimits(Engine::PhysXGpu).max_vertices_per_polygon, 32);
    EXPECT_EQ(engineLimits(Engine::PhysX).max_vertices, 255);
    EXPECT_EQ(engineLimits(Engine::Jolt).max_vertices, 256);
    EXPECT_EQ(engineLimits(Engine::Unity).max_triangles, 255);
    EXPECT_EQ(engineLimits(Engine::Bullet).max_vertices, 0);
}

TEST(BuildHull, EngineLimitForcesCoarserHullWithWarning) {
    const Cloud sphere = test::cloudNamed(test::makeNamedClouds(3000, kBuildHullSlab), "sphere");
    struct Case {
        Engine engine;
        HullMode mode;
    };
    for (const Case c : {Case{Engine::PhysXGpu, HullMode::Full}, Case{Engine::PhysX, HullMode::Full},
                         Case{Engine::Unity, HullMode::Full}, Case{Engine::Jolt, HullMode::Full},
                         Case{Engine::PhysXGpu, HullMode::Simplified}, Case{Engine::PhysXGpu, HullMode::Planes}}) {
        SCOPED_TRACE(engineLimits(c.engine).name);
        HullSettings settings;
        settings.mode = c.mode;
        settings.engine = c.engine;
        settings.max_vertices = 100;
        settings.max_planes = 60;
        std::vector<Warning> warnings;
        HullReport report;
        const Result<ConvexHull> hull = buildHull(sphere, settings, warnings, report);
        ASSERT_TRUE(hull.ok()) << hull.error().message();
        const EngineLimits limits = engineLimits(c.engine);
        EXPECT_EQ(describeLimitViolation(*hull, limits), "");
        if (limits.max_vertices) {
            EXPECT_LE(static_cast<int>(hull->vertices.size()), limits.max_vertices);
        }
        if (limits.max_polygons) {
            EXPECT_LE(static_cast<int>(hull->faces.size()), limits.max_polygons);
        }
        if (limits.max_triangles) {
            EXPECT_LE(triangleCount(*hull), limits.max_triangles);
        }
        ASSERT_EQ(warnings.size(), 1u);
        EXPECT_EQ(warnings[0].code, "engine-limit");
        EXPECT_NE(warnings[0].message.find(limits.name), std::string::npos) << warnings[0].message;
        EXPECT_EQ(report.vertex_count, static_cast<int>(hull->vertices.size()));
        if (c.mode == HullMode::Planes) {
            EXPECT_EQ(report.containment.points_outside, 0);
        }
    }
}

TEST(BuildHull, NoWarningWhenWithinLimits) {
    const Cloud cube = test::cloudNamed(test::makeNamedClouds(2000, kBuildHullSlab), "cube");
    HullSettings settings;
    settings.mode = HullMode::Simplified;
    settings.max_vertices = 32;
    settings.engine = Engine::PhysXGpu;
    std::vector<Warning> warnings;
    HullReport report;
    const Result<ConvexHull> hull = buildHull(cube, settings, warnings, report);
    ASSERT_TRUE(hull.ok());
    EXPECT_TRUE(warnings.empty());
    EXPECT_EQ(report.vertex_count, 32);
    EXPECT_EQ(report.mode_used, HullMode::Simplified);
    EXPECT_GT(report.containment.points_outside, 0);  // a vertex-budget hull leaves corners of the cloud out
}

TEST(BuildHull, ModesAndQuantizeAgree) {
    for (const auto& [name, points] : test::makeNamedClouds(1500, kBuildHullSlab)) {
        SCOPED_TRACE(name);
        for (HullMode mode : {HullMode::Full, HullMode::Simplified, HullMode::Planes}) {
            HullSettings settings;
            settings.mode = mode;
            settings.max_vertices = 20;
            settings.max_planes = 20;
            settings.quantize_planes = 32;
            std::vector<Warning> warnings;
            HullReport report;
            const Result<ConvexHull> hull = buildHull(points, settings, warnings, report);
            ASSERT_TRUE(hull.ok()) << hull.error().message();
            EXPECT_LE(report.quantize_max_outside, report.check_tolerance);
            if (mode != HullMode::Simplified) {
                EXPECT_EQ(report.containment.points_outside, 0);
            }
            if (mode == HullMode::Planes) {
                EXPECT_LE(report.plane_count, 20);
            }
        }
    }
}

TEST(BuildHull, BadSettingsAreUsageErrors) {
    const Cloud cube = test::cloudNamed(test::makeNamedClouds(100, kBuildHullSlab), "cube");
    std::vector<Warning> warnings;
    HullSettings s;
    s.mode = HullMode::Simplified;
    s.max_vertices = 2;
    EXPECT_EQ(buildHull(cube, s, warnings).error().kind, ErrorKind::Usage);
    s = {};
    s.mode = HullMode::Planes;
    s.max_planes = 3;
    EXPECT_EQ(buildHull(cube, s, warnings).error().kind, ErrorKind::Usage);
    s = {};
    s.tolerance = -0.5;
    EXPECT_EQ(buildHull(cube, s, warnings).error().kind, ErrorKind::Usage);
    s = {};
    s.quantize_planes = 100000;
    EXPECT_EQ(buildHull(cube, s, warnings).error().kind, ErrorKind::Usage);
}

TEST(BuildHull, DegenerateInputIsProcessingError) {
    Cloud flat;
    for (int i = 0; i < 30; ++i)
        flat.push_back({i * 0.1, (i * i % 11) * 0.1, 2.0});
    std::vector<Warning> warnings;
    HullSettings s;
    s.mode = HullMode::Simplified;
    const Result<ConvexHull> r = buildHull(flat, s, warnings);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::Processing);
    EXPECT_EQ(r.error().code, "coplanar");
}

}  // namespace
}  // namespace proxycook
