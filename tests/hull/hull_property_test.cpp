// Property test over generated real-looking float32 point sets (point_set_generator.h): every builder at every
// budget the issue names (full; simplified 4..256; planes 4..64; quantised planes; every engine preset) returns a
// hull that passes checkHull, or one of the documented degenerate outcomes (hullStatusIsDegenerate). Full and
// plane hulls contain every input point within the check tolerance. A set the full hull calls degenerate is
// degenerate for every builder. PROXYCOOK_HULL_PROPERTY_SETS=N runs N sets instead of the CI count.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "hull/budget_hulls.h"
#include "hull/hull.h"
#include "point_set_generator.h"
#include "support/test_env.h"

namespace proxycook {
namespace {

struct Mode {
    std::string name;
    HullSettings settings;
};

std::vector<Mode> allModes() {
    std::vector<Mode> modes;
    HullSettings full;
    modes.push_back({"full", full});
    for (int n : {4, 5, 6, 8, 12, 16, 24, 32, 48, 64, 100, 256}) {
        HullSettings s;
        s.mode = HullMode::Simplified;
        s.max_vertices = n;
        modes.push_back({"simplified " + std::to_string(n), s});
    }
    for (int n : {4, 5, 6, 8, 12, 16, 34, 64}) {
        HullSettings s;
        s.mode = HullMode::Planes;
        s.max_planes = n;
        modes.push_back({"planes " + std::to_string(n), s});
    }
    HullSettings q;
    q.quantize_planes = 64;
    modes.push_back({"quantize 64", q});
    for (Engine e : {Engine::PhysX, Engine::PhysXGpu, Engine::Jolt, Engine::Bullet, Engine::Unity}) {
        HullSettings s;
        s.engine = e;
        modes.push_back({std::string("engine ") + engineLimits(e).name, s});
    }
    return modes;
}

int setCount() {
    if (const char* env = std::getenv("PROXYCOOK_HULL_PROPERTY_SETS")) return std::max(1, std::atoi(env));
    return proxycook::test::sanitizerBuild() ? 15 : 60;  // the ASan tree: a quarter, the same generator
}

// Checks one set against every mode; returns the number of failures (each reported through ADD_FAILURE).
int checkSet(const testgen::PointSet& set, const std::vector<Mode>& modes) {
    int failures = 0;
    const Result<ConvexHull> full = buildFullHull(set.points);
    std::optional<HullStatus> full_status;
    if (!full) {
        full_status = hullStatusOf(full.error());
        if (!full_status || !hullStatusIsDegenerate(*full_status)) {
            ADD_FAILURE() << set.name << ": full hull failed: " << full.error().code << ": " << full.error().what;
            return 1;
        }
    }
    for (const Mode& mode : modes) {
        std::vector<Warning> warnings;
        HullReport report;
        const Result<ConvexHull> hull = buildHull(set.points, mode.settings, warnings, report);
        if (!hull) {
            const std::optional<HullStatus> status = hullStatusOf(hull.error());
            if (!status || !hullStatusIsDegenerate(*status) || !full_status) {
                ADD_FAILURE() << set.name << " (" << set.points.size() << " points), " << mode.name << ": "
                              << hull.error().code << ": " << hull.error().what;
                ++failures;
            }
            continue;
        }
        if (full_status) {
            ADD_FAILURE() << set.name << ", " << mode.name << ": built a hull of a set the full hull calls "
                          << hullStatusCode(*full_status);
            ++failures;
            continue;
        }
        if (Status check = checkHull(*hull, report.check_tolerance); !check) {
            ADD_FAILURE() << set.name << ", " << mode.name << ": " << check.error().what;
            ++failures;
        }
        if (hullIsFlat(*hull)) {
            ADD_FAILURE() << set.name << ", " << mode.name << ": wrote a flat hull";
            ++failures;
        }
        const bool contains = mode.settings.mode != HullMode::Simplified && report.mode_used != HullMode::Simplified;
        if (contains && report.containment.points_outside != 0) {
            ADD_FAILURE() << set.name << ", " << mode.name << ": " << report.containment.points_outside
                          << " points outside by up to " << report.containment.max_outside_distance;
            ++failures;
        }
    }
    return failures;
}

TEST(HullProperty, EveryBuilderEveryBudgetOnGeneratedFloat32Sets) {
    const std::vector<Mode> modes = allModes();
    const int sets = setCount();
    int failures = 0;
    for (int seed = 0; seed < sets && failures < 20; ++seed)
        failures += checkSet(testgen::generatePointSet(static_cast<uint64_t>(seed), 800), modes);
    EXPECT_EQ(failures, 0);
}

// Generated sets (generator seed, point budget) that broke earlier builds, found by the fuzz_hull campaign and by
// sweeps of the generator: points within ~1e-17 of a hull edge next to near-duplicates 1e-9 apart (sliver
// triangles whose planes no floating point places, so neither extraction passed the check), and plane hulls whose
// planes, refitted to near-concurrent vertices, left a point a tolerance outside. Every mode on each.
TEST(HullProperty, SetsThatBrokeEarlierBuilds) {
    const std::vector<Mode> modes = allModes();
    const std::pair<uint64_t, size_t> sets[] = {
        {17960355313969070080ull, 20}, {216172786006122496ull, 8},     {15946908937858379940ull, 68},
        {2580310599507836693ull, 267}, {16960344748500156577ull, 215}, {7502753386120976946ull, 162},
        {6736657318961249505ull, 296}, {5356182812953922600ull, 128},  {17323284150919105613ull, 239},
        {14770808020364814959ull, 71}, {3322692807273565090ull, 47},   {17554627681127506712ull, 236},
        {8951048819007299511ull, 30},
    };
    int failures = 0;
    for (const auto& [seed, budget] : sets)
        failures += checkSet(testgen::generatePointSet(seed, budget), modes);
    EXPECT_EQ(failures, 0);
}

// The shapes the issue named, each on its own so a regression names its case: a box's 8 corners at 4 and 5
// planes (its own planes need all 6), and a set with points exactly on hull edges (zero-area triangles).
TEST(HullProperty, BoxAtFourAndFivePlanesIsBounded) {
    std::vector<Vec3> box;
    for (int i = 0; i < 8; ++i)
        box.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
    for (int n : {4, 5}) {
        Result<ConvexHull> hull = buildPlaneHull(box, n, 0);
        ASSERT_TRUE(hull) << n << ": " << hull.error().what;
        EXPECT_LE(static_cast<int>(hull->planes.size()), n);
        EXPECT_TRUE(checkHull(*hull, 1e-9));
        EXPECT_EQ(measureContainment(*hull, box, 1e-9).points_outside, 0);
    }
}

TEST(HullProperty, PointsExactlyOnHullEdgesNeverMergeAcrossAZeroAreaTriangle) {
    // Midpoints of a tetrahedron's and a prism's edges are exactly on the hull's edges: the incremental hull adds
    // none of them, but the lattice-free coordinates make its facets meet at slivers.
    for (uint64_t seed = 0; seed < 40; ++seed) {
        std::vector<Vec3> points = testgen::generatePointSet(seed, 300).points;
        const size_t base = points.size();
        for (size_t k = 0; k + 1 < base && k < 100; ++k)
            points.push_back((points[k] + points[k + 1]) * 0.5);
        for (int mode = 0; mode < 3; ++mode) {
            HullSettings s;
            s.mode = mode == 0 ? HullMode::Full : mode == 1 ? HullMode::Simplified : HullMode::Planes;
            s.max_vertices = 24;
            s.max_planes = 34;
            std::vector<Warning> w;
            Result<ConvexHull> hull = buildHull(points, s, w);
            if (!hull) {
                const auto status = hullStatusOf(hull.error());
                EXPECT_TRUE(status && hullStatusIsDegenerate(*status)) << seed << " " << hull.error().what;
            }
        }
    }
}

TEST(HullProperty, CoplanarToRoundingIsFlatInEveryMode) {
    // RiggedSimple's Bone.001: 64 points coplanar to 7e-16 of their size, which exact arithmetic sees as a solid.
    std::vector<Vec3> points;
    for (int i = 0; i < 64; ++i) {
        const double a = 6.283185307179586 * i / 64;
        const Vec3 p{std::cos(a), std::sin(a), 0};
        // Rotate out of the axis plane so rounding leaves each point a few ulps off the common plane.
        points.push_back({0.8 * p.x + 0.6 * p.z, p.y, -0.6 * p.x + 0.8 * p.z + 1e-16 * (i % 3)});
    }
    for (HullMode m : {HullMode::Full, HullMode::Simplified, HullMode::Planes}) {
        HullSettings s;
        s.mode = m;
        std::vector<Warning> w;
        Result<ConvexHull> hull = buildHull(points, s, w);
        ASSERT_FALSE(hull) << hullModeName(m) << " wrote a hull of volume " << hullVolume(*hull);
        const auto status = hullStatusOf(hull.error());
        ASSERT_TRUE(status) << hull.error().code;
        EXPECT_TRUE(*status == HullStatus::Flat || *status == HullStatus::Coplanar) << hull.error().code;
    }
}

}  // namespace
}  // namespace proxycook
