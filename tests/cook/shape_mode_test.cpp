// cook/shape_mode: the per-body primitive step (--shape): names, the exact point-to-hull distance behind the
// quality's shapeMaxGap, support points, the metric mass scale, auto's choice and its fallbacks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "cook/shape_mode.h"
#include "hull/hull.h"
#include "mass/shape_mass.h"

namespace proxycook {
namespace {

std::vector<Vec3> cubePoints(double half, Vec3 offset = {}) {
    std::vector<Vec3> points;
    for (int c = 0; c < 8; ++c)
        points.push_back(offset + Vec3{c & 1 ? half : -half, c & 2 ? half : -half, c & 4 ? half : -half});
    return points;
}

TEST(ShapeMode, NamesRoundTrip) {
    for (ShapeMode m : {ShapeMode::Convex, ShapeMode::Sphere, ShapeMode::Box, ShapeMode::Capsule,
                        ShapeMode::TaperedCapsule, ShapeMode::Auto})
        EXPECT_EQ(parseShapeMode(shapeModeName(m)), m);
    EXPECT_FALSE(parseShapeMode("cylinder"));
}

TEST(ShapeMode, DistanceToHullIsEuclidean) {
    auto hull = buildFullHull(cubePoints(1));
    ASSERT_TRUE(hull);
    EXPECT_EQ(distanceToHull(*hull, {0.5, 0.2, -0.3}), 0);
    EXPECT_NEAR(distanceToHull(*hull, {3, 0.5, 0.5}), 2, 1e-12);                   // face region
    EXPECT_NEAR(distanceToHull(*hull, {2, 2, 0}), std::sqrt(2.0), 1e-12);          // edge region
    EXPECT_NEAR(distanceToHull(*hull, {2, 3, 4}), std::sqrt(1.0 + 4 + 9), 1e-12);  // vertex region
}

TEST(ShapeMode, SupportPoints) {
    const SphereShape s{{1, 2, 3}, 2};
    const Vec3 p = primitiveSupport(s, {0, 0, 1});
    EXPECT_NEAR(p.z, 5, 1e-12);
    const TaperedCapsuleShape t{{0, 0, 0}, {}, 1, 0.5, 0.25};
    EXPECT_NEAR(primitiveSupport(t, {0, 1, 0}).y, 1.5, 1e-12);
    EXPECT_NEAR(primitiveSupport(t, {0, -1, 0}).y, -1.25, 1e-12);
    const BoxShape b{{0, 0, 0}, {}, {1, 2, 3}};
    const Vec3 corner = primitiveSupport(b, Vec3{1, 1, 1} / std::sqrt(3.0));
    EXPECT_EQ(corner.x, 1);
    EXPECT_EQ(corner.y, 2);
    EXPECT_EQ(corner.z, 3);
}

// A box body fitted to a cube's corners: the box is the cube (gap 0, volume ratio 1), and the mass through a metric
// frame of 0.01 m per unit is the closed form in metres.
TEST(ShapeMode, BoxOfACubeInMetres) {
    const std::vector<Vec3> points = cubePoints(50, {1000, -200, 30});
    auto hull = buildFullHull(points);
    ASSERT_TRUE(hull);
    MetricFrame metric;
    metric.metres_per_unit = 0.01;
    metric.stretch = Mat3{{{{0.01, 0, 0}, {0, 0.01, 0}, {0, 0, 0.01}}}};
    std::vector<Warning> warnings;
    auto fitted = fitBodyPrimitive(ShapeMode::Box, points, *hull, 1e6, std::nullopt, 1000, metric, 1.5, warnings);
    ASSERT_TRUE(fitted) << (warnings.empty() ? "" : warnings[0].message);
    ASSERT_TRUE(std::holds_alternative<BoxShape>(fitted->shape));
    EXPECT_NEAR(fitted->mass.volume, 1e6, 1e-3);
    EXPECT_NEAR(fitted->mass.volume_m3, 1.0, 1e-9);  // a 1 m cube
    EXPECT_NEAR(fitted->mass.mass, 1000, 1e-6);      // kg at 1000 kg/m³
    const double moment = 1000.0 * (1 + 1) / 12;     // m (a² + b²) / 12 about the centre, kg·m²
    EXPECT_NEAR(fitted->mass.principal_moments.x, moment, 1e-6);
    EXPECT_NEAR(fitted->mass.principal_moments.z, moment, 1e-6);
    EXPECT_LT(fitted->gap, 1e-6);
}

TEST(ShapeMode, AutoFallsBackAboveTheExcessAndUnderNonUniformScale) {
    // A thin plate: every primitive but the box is far larger than the hull; with excess 1.0 nothing passes.
    std::vector<Vec3> points;
    for (int c = 0; c < 8; ++c)
        points.push_back({c & 1 ? 10.0 : -10.0, c & 2 ? 1.0 : -1.0, c & 4 ? 5.0 : -5.0});
    auto hull = buildFullHull(points);
    ASSERT_TRUE(hull);
    const double volume = 20.0 * 2 * 10;
    std::vector<Warning> warnings;
    auto picked = fitBodyPrimitive(ShapeMode::Auto, points, *hull, volume, std::nullopt, 1000, {}, 1.5, warnings);
    ASSERT_TRUE(picked);
    EXPECT_TRUE(std::holds_alternative<BoxShape>(picked->shape));  // the box is exact here
    EXPECT_TRUE(warnings.empty());
    // Excess below the box's rounding growth: none qualifies.
    auto none = fitBodyPrimitive(ShapeMode::Auto, points, *hull, volume * 2, std::nullopt, 1000, {}, 0.4, warnings);
    EXPECT_FALSE(none);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0].code, "shape-fallback");
    MetricFrame stretched;
    stretched.stretch = Mat3{{{{2, 0, 0}, {0, 1, 0}, {0, 0, 1}}}};
    stretched.metres_per_unit = std::cbrt(2.0);
    stretched.uniform = false;
    warnings.clear();
    EXPECT_FALSE(
        fitBodyPrimitive(ShapeMode::Sphere, points, *hull, volume, std::nullopt, 1000, stretched, 1.5, warnings));
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].message.find("non-uniformly"), std::string::npos);
    EXPECT_FALSE(computeShapeMassMetric(SphereShape{{}, 1}, 1000, stretched));
}

// shapeGap is exact: on random bodies (points in a stretched, rotated ball) every primitive's gap is at least the
// largest distance to the hull over 40,000 surface samples (support points, plus points on every box face grid) and
// within 1% (plus rounding) of it. The old estimate (support points in 648 directions) fails the first part for the
// round shapes whenever it misses the peak.
TEST(ShapeMode, GapIsExactAgainstDenseSampling) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g;
    std::vector<Vec3> dirs;
    constexpr int kDirs = 40000;
    const double golden = M_PI * (3 - std::sqrt(5.0));
    for (int i = 0; i < kDirs; ++i) {
        const double y = 1 - 2 * (i + 0.5) / kDirs, r = std::sqrt(1 - y * y);
        dirs.push_back({r * std::cos(golden * i), y, r * std::sin(golden * i)});
    }
    int round_cases = 0;
    for (int trial = 0; trial < 6; ++trial) {
        std::vector<Vec3> points;
        const Vec3 stretch{1 + 2.0 * trial / 5, 1, 0.5 + 0.1 * trial};
        for (int i = 0; i < 60; ++i) {
            Vec3 p{g(rng), g(rng), g(rng)};
            p = p / length(p) * std::cbrt(std::uniform_real_distribution<double>(0.2, 1)(rng));
            points.push_back(Vec3{p.x * stretch.x + p.y * 0.3, p.y * stretch.y, p.z * stretch.z + p.x * 0.2});
        }
        auto hull = buildFullHull(points);
        ASSERT_TRUE(hull);
        for (PrimitiveType type :
             {PrimitiveType::Sphere, PrimitiveType::Box, PrimitiveType::Capsule, PrimitiveType::TaperedCapsule}) {
            auto shape = fitPrimitive(type, points, {});
            ASSERT_TRUE(shape);
            const double gap = shapeGap(*shape, *hull);
            double dense = 0;
            for (Vec3 u : dirs)
                dense = std::max(dense, distanceToHull(*hull, primitiveSupport(*shape, u)));
            if (const auto* b = std::get_if<BoxShape>(&*shape)) {  // the box's faces too, on a 40 x 40 grid each
                const Mat3 r = quatToMatrix(b->rotation);
                for (int axis = 0; axis < 3; ++axis)
                    for (double side : {-1.0, 1.0})
                        for (int i = 0; i <= 40; ++i)
                            for (int j = 0; j <= 40; ++j) {
                                Vec3 l;
                                l[axis] = side * b->half_extents[axis];
                                l[(axis + 1) % 3] = (2.0 * i / 40 - 1) * b->half_extents[(axis + 1) % 3];
                                l[(axis + 2) % 3] = (2.0 * j / 40 - 1) * b->half_extents[(axis + 2) % 3];
                                const Vec3 w{r.rows[0][0] * l.x + r.rows[0][1] * l.y + r.rows[0][2] * l.z,
                                             r.rows[1][0] * l.x + r.rows[1][1] * l.y + r.rows[1][2] * l.z,
                                             r.rows[2][0] * l.x + r.rows[2][1] * l.y + r.rows[2][2] * l.z};
                                dense = std::max(dense, distanceToHull(*hull, b->center + w));
                            }
            } else {
                ++round_cases;
            }
            EXPECT_GE(gap, dense - 1e-12) << trial << " " << primitiveTypeName(type);
            EXPECT_LE(gap, dense * 1.01 + 1e-12) << trial << " " << primitiveTypeName(type);
            EXPECT_GT(gap, 0);
        }
    }
    EXPECT_EQ(round_cases, 18);
}

}  // namespace
}  // namespace proxycook
