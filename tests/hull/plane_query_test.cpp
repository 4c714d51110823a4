// PlaneQuery and the audits built on it (checkHull's convexity test, measureContainment) against brute-force
// scans of every point and plane: results must be bit-identical, on generated bone-like sets, their hulls, and
// adversarial planes (through points, a few ulps off them, huge offsets, thresholds equal to a distance).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "hull/hull.h"
#include "hull/plane_query.h"
#include "point_set_generator.h"
#include "support/test_env.h"

namespace proxycook {
namespace {

// The scans the audits used before PlaneQuery: the references.
HullContainment bruteContainment(const ConvexHull& hull, std::span<const Vec3> points, double tolerance) {
    HullContainment result;
    for (const Vec3& p : points) {
        double worst = 0;
        for (const Plane& plane : hull.planes)
            worst = std::max(worst, plane.distance(p));
        if (worst > tolerance) ++result.points_outside;
        result.max_outside_distance = std::max(result.max_outside_distance, worst);
    }
    return result;
}

std::vector<int> bruteAbove(std::span<const Vec3> points, const Plane& plane, double threshold) {
    std::vector<int> out;
    for (size_t k = 0; k < points.size(); ++k)
        if (plane.distance(points[k]) > threshold) out.push_back(static_cast<int>(k));
    return out;
}

double bruteMax(std::span<const Vec3> points, const Plane& plane, double floor) {
    double best = floor;
    for (const Vec3& p : points)
        best = std::max(best, plane.distance(p));
    return best;
}

uint64_t bits(double x) { return std::bit_cast<uint64_t>(x); }

Vec3 unitVector(std::mt19937_64& rng) {
    std::normal_distribution<double> g(0, 1);
    Vec3 n;
    do {
        n = {g(rng), g(rng), g(rng)};
    } while (length(n) < 1e-3);
    return n / length(n);
}

// Planes that stress the bound: random directions through points of the set (distance 0 up to rounding), pushed
// by a few ulps or a tiny fraction of the set's size, axis-aligned ones (exact products), and far-off ones.
std::vector<Plane> adversarialPlanes(std::span<const Vec3> points, std::mt19937_64& rng, int count) {
    std::vector<Plane> planes;
    std::uniform_real_distribution<double> uni(-1, 1);
    for (int k = 0; k < count; ++k) {
        Vec3 n = unitVector(rng);
        if (k % 7 == 0) n = Vec3{k % 2 ? 1.0 : -1.0, 0, 0};
        const Vec3 p = points[rng() % points.size()];
        double d = -dot(n, p);
        // The tightest support plane: through the point farthest along n.
        if (k % 3 == 0) {
            d = -HUGE_VAL;
            for (const Vec3& q : points)
                d = std::max(d, dot(n, q));
            d = -d;
        }
        switch (k % 5) {
            case 1:
                d = std::nextafter(d, HUGE_VAL);
                break;
            case 2:
                d = std::nextafter(std::nextafter(d, -HUGE_VAL), -HUGE_VAL);
                break;
            case 3:
                d += 1e-12 * std::fabs(d) * uni(rng);
                break;
            case 4:
                if (k % 10 == 9) d += 1e6 * uni(rng);
                break;
            default:
                break;
        }
        planes.push_back({n, d});
    }
    return planes;
}

TEST(PlaneQuery, MatchesBruteForceOnGeneratedSets) {
    for (uint64_t seed = 0; seed < 150; ++seed) {
        const testgen::PointSet set = testgen::generatePointSet(seed, 3000);
        SCOPED_TRACE(set.name + " seed " + std::to_string(seed));
        const PlaneQuery query(set.points);
        ASSERT_EQ(query.size(), set.points.size());
        std::mt19937_64 rng(seed);
        for (const Plane& plane : adversarialPlanes(set.points, rng, 40)) {
            // Thresholds: 0, a distance of the set itself (ties), negative, tiny positive.
            const double own = plane.distance(set.points[rng() % set.points.size()]);
            for (const double threshold : {0.0, own, -1e-9, 1e-15, -HUGE_VAL}) {
                ASSERT_EQ(query.indicesAbove(plane, threshold), bruteAbove(set.points, plane, threshold));
                ASSERT_EQ(bits(query.maxDistance(plane, threshold)), bits(bruteMax(set.points, plane, threshold)));
            }
        }
    }
}

TEST(PlaneQuery, MatchesBruteForceOnDegenerateAndNonFiniteSets) {
    std::mt19937_64 rng(7);
    std::vector<std::vector<Vec3>> sets;
    sets.push_back(std::vector<Vec3>(100, Vec3{1, 2, 3}));  // all duplicates
    sets.push_back({});
    for (int k = 0; k < 50; ++k)
        sets.back().push_back({double(k), 2 * double(k), -double(k)});  // collinear
    sets.push_back({});
    for (int k = 0; k < 300; ++k)
        sets.back().push_back({double(k % 17), double(k % 13), 0.0});  // coplanar grid with duplicates
    std::vector<Vec3> odd;
    for (int k = 0; k < 200; ++k)
        odd.push_back({std::ldexp(double(k), -1070), std::ldexp(double(k), 1000), double(k) - 100});  // subnormal, huge
    odd.push_back({NAN, 0, 0});
    odd.push_back({HUGE_VAL, 1, 1});
    odd.push_back({0, -HUGE_VAL, NAN});
    sets.push_back(odd);
    for (const std::vector<Vec3>& points : sets) {
        const PlaneQuery query(points);
        for (int k = 0; k < 200; ++k) {
            Plane plane{unitVector(rng), 0};
            if (k % 4 == 0) plane.normal = {0, 0, 1};
            const Vec3 p = points[rng() % points.size()];
            plane.d = -dot(plane.normal, p);
            if (!std::isfinite(plane.d)) plane.d = 0;
            for (const double threshold : {0.0, 1e-300, -1.0}) {
                ASSERT_EQ(query.indicesAbove(plane, threshold), bruteAbove(points, plane, threshold));
                ASSERT_EQ(bits(query.maxDistance(plane, threshold)), bits(bruteMax(points, plane, threshold)));
            }
        }
    }
    const PlaneQuery empty(std::span<const Vec3>{});
    EXPECT_TRUE(empty.indicesAbove({{0, 0, 1}, 0}, -HUGE_VAL).empty());
    EXPECT_EQ(empty.maxDistance({{0, 0, 1}, 0}, 0.5), 0.5);
}

// measureContainment on real hulls (the input points, the hull's own vertices) and on hulls made of adversarial
// planes, at tolerances 0, the usual one, negative and NaN.
TEST(PlaneQuery, MeasureContainmentMatchesBruteForce) {
    int hulls = 0;
    std::vector<uint64_t> seeds(120);
    std::iota(seeds.begin(), seeds.end(), uint64_t(0));
    seeds = test::thinnedInSanitizerBuild(seeds, 3);  // all 120 in the Release tree
    for (const uint64_t seed : seeds) {
        const testgen::PointSet set = testgen::generatePointSet(seed, 3000);
        SCOPED_TRACE(set.name + " seed " + std::to_string(seed));
        std::mt19937_64 rng(seed + 1000);
        std::vector<ConvexHull> cases;
        if (Result<ConvexHull> hull = buildFullHull(set.points)) cases.push_back(*hull), ++hulls;
        ConvexHull loose;
        loose.planes = adversarialPlanes(set.points, rng, 60);
        cases.push_back(loose);
        Aabb box;
        for (const Vec3& p : set.points)
            box.add(p);
        for (const ConvexHull& hull : cases) {
            for (const double tolerance : {0.0, 1e-9 * box.diagonal(), 1e-3 * box.diagonal(), -1.0, double(NAN)}) {
                for (std::span<const Vec3> points :
                     {std::span<const Vec3>(set.points), std::span<const Vec3>(hull.vertices)}) {
                    const HullContainment fast = measureContainment(hull, points, tolerance);
                    const HullContainment brute = bruteContainment(hull, points, tolerance);
                    ASSERT_EQ(fast.points_outside, brute.points_outside) << "tolerance " << tolerance;
                    ASSERT_EQ(bits(fast.max_outside_distance), bits(brute.max_outside_distance));
                }
            }
        }
    }
    EXPECT_GT(2 * hulls, static_cast<int>(seeds.size()));  // most generated sets have a full hull
}

// checkHull passes real hulls; with stray vertices (referenced by no face, so no check before convexity looks at
// them) some outside and some inside, it names the same (face, vertex) pair and distance as the scan over every
// pair in (face, vertex) order would.
TEST(PlaneQuery, CheckHullNamesTheFirstOffenderLikeTheFullScan) {
    int checked = 0;
    for (uint64_t seed = 0; seed < 120; ++seed) {
        const testgen::PointSet set = testgen::generatePointSet(seed, 3000);
        Result<ConvexHull> built = buildFullHull(set.points);
        if (!built) continue;
        SCOPED_TRACE(set.name + " seed " + std::to_string(seed));
        Aabb box;
        for (const Vec3& p : built->vertices)
            box.add(p);
        const double tolerance = 1e-9 * box.diagonal();
        {
            const Status status = checkHull(*built, tolerance);
            ASSERT_TRUE(status) << status.error().what;
        }
        std::mt19937_64 rng(seed);
        std::uniform_real_distribution<double> uni(0, 1);
        for (int trial = 0; trial < 3; ++trial) {
            ConvexHull hull = *built;
            const Vec3 c = box.center();
            // Stray vertices: scaled copies of hull vertices about the centre, outside (by 1e-8 to 1e-2 of the
            // diagonal) or inside, prepended so they take the smallest indices and the real ones shift.
            std::vector<Vec3> stray;
            const int count = 1 + static_cast<int>(rng() % 5);
            for (int k = 0; k < count; ++k) {
                const Vec3 w = built->vertices[rng() % built->vertices.size()];
                const double push = (rng() % 3 == 0) ? -0.1 : std::pow(10.0, -8 + 6 * uni(rng));
                stray.push_back(c + (w - c) * (1 + push));
            }
            hull.vertices.insert(hull.vertices.begin(), stray.begin(), stray.end());
            for (std::vector<int>& face : hull.faces)
                for (int& index : face)
                    index += count;
            std::string expected;
            for (size_t g = 0; g < hull.planes.size() && expected.empty(); ++g)
                for (size_t u = 0; u < hull.vertices.size(); ++u) {
                    const double distance = hull.planes[g].distance(hull.vertices[u]);
                    if (distance > tolerance) {
                        char number[32];
                        std::snprintf(number, sizeof number, "%.3g", distance);
                        expected = "vertex " + std::to_string(u) + " is " + number + " above the plane of face " +
                                   std::to_string(g) + " (tolerance ";
                        break;
                    }
                }
            const Status status = checkHull(hull, tolerance);
            ASSERT_FALSE(status);  // a stray vertex is used by no face, if nothing else
            const std::string& what = status.error().what;
            if (expected.empty()) {
                EXPECT_NE(what.find("faces, needs at least 3"), std::string::npos) << what;
                continue;
            }
            ASSERT_EQ(what.substr(0, expected.size()), expected);
            ++checked;
        }
    }
    EXPECT_GT(checked, 60);
}

}  // namespace
}  // namespace proxycook
