// buildFullHull, measureContainment, checkHull and the exact predicate: the degeneracy ladder with exact counts,
// invariants on random clouds (checked with the exact predicate, not just tolerances), agreement with CGAL's
// convex_hull_3 on vertex counts, translation invariance and determinism.
//
// CGAL appears only here (the test's reference) and in src/hull/predicates.cpp. Its interval arithmetic protects
// itself against constant folding (IA_opacify), so the test does not depend on -frounding-math.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "hull/budget_hulls.h"
#include "hull/hull.h"
#include "hull/named_clouds.h"
#include "hull/predicates.h"

namespace proxycook {
namespace {

using Cloud = std::vector<Vec3>;
using test::sizeOf;

// ---------------------------------------------------------------------------------------------------------------
// Clouds (seeded)

Cloud uniformCube(int n, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    Cloud c(static_cast<size_t>(n));
    for (Vec3& p : c)
        p = {u(rng), u(rng), u(rng)};
    return c;
}

Cloud uniformBall(int n, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    Cloud c;
    while (static_cast<int>(c.size()) < n) {
        const Vec3 p{u(rng), u(rng), u(rng)};
        if (dot(p, p) <= 1) c.push_back(p);
    }
    return c;
}

Cloud onSphere(int n, std::mt19937& rng) {
    std::normal_distribution<double> g(0, 1);
    Cloud c;
    while (static_cast<int>(c.size()) < n) {
        const Vec3 p{g(rng), g(rng), g(rng)};
        if (length(p) > 1e-3) c.push_back(p / length(p));
    }
    return c;
}

Cloud gaussian(int n, std::mt19937& rng) {
    std::normal_distribution<double> g(0, 1);
    Cloud c(static_cast<size_t>(n));
    for (Vec3& p : c)
        p = {g(rng), 0.5 * g(rng), 2 * g(rng)};
    return c;
}

Cloud slab(int n, std::mt19937& rng, double thickness) {
    std::uniform_real_distribution<double> u(-1, 1);
    Cloud c(static_cast<size_t>(n));
    for (Vec3& p : c)
        p = {u(rng), u(rng), 0.5 * thickness * u(rng)};
    return c;
}

Cloud withDuplicates(int n, std::mt19937& rng) {
    Cloud base = uniformBall(n / 10, rng);
    Cloud c;
    std::uniform_int_distribution<size_t> pick(0, base.size() - 1);
    for (int i = 0; i < n; ++i)
        c.push_back(base[pick(rng)]);
    return c;
}

Cloud translated(const Cloud& c, Vec3 offset) {
    Cloud t = c;
    for (Vec3& p : t)
        p += offset;
    return t;
}

Cloud cubeCorners(double s = 1) {
    Cloud c;
    for (int i = 0; i < 8; ++i)
        c.push_back({(i & 1) ? s : -s, (i & 2) ? s : -s, (i & 4) ? s : -s});
    return c;
}

// ---------------------------------------------------------------------------------------------------------------
// Checks

int cgalVertexCount(const Cloud& points) {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    std::vector<K::Point_3> pts;
    pts.reserve(points.size());
    for (const Vec3& p : points)
        pts.emplace_back(p.x, p.y, p.z);
    CGAL::Surface_mesh<K::Point_3> mesh;
    CGAL::convex_hull_3(pts.begin(), pts.end(), mesh);
    return static_cast<int>(mesh.number_of_vertices());
}

// Every invariant of an exact hull of `points`. Returns the hull for further checks.
ConvexHull expectExactHull(const Cloud& points) {
    const Result<ConvexHull> result = buildFullHull(points);
    EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message());
    if (!result.ok()) return {};
    const ConvexHull& hull = *result;
    // 1e-9 of the body's size, plus a few ulps of the largest coordinate: a plane n·x + d = 0 far from the origin
    // cannot place points better than the rounding of n·x (at 1e7 one ulp is 1.9e-9).
    double max_abs = 0;
    for (const Vec3& p : points)
        max_abs = std::max({max_abs, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    const double tol = 1e-9 * sizeOf(points) + 1e-15 * max_abs;

    const Status status = checkHull(hull, tol);
    EXPECT_TRUE(status.ok()) << (status.ok() ? "" : status.error().message());

    // Euler V - E + F = 2 (checkHull checks it too; spelled out because it is the headline invariant).
    size_t edge_uses = 0;
    for (const auto& f : hull.faces)
        edge_uses += f.size();
    EXPECT_EQ(edge_uses % 2, 0u);
    EXPECT_EQ(static_cast<long long>(hull.vertices.size()) - static_cast<long long>(edge_uses / 2) +
                  static_cast<long long>(hull.faces.size()),
              2);

    // Every input point inside within 1e-9 of the body's size.
    const HullContainment containment = measureContainment(hull, points, tol);
    EXPECT_EQ(containment.points_outside, 0) << "max distance " << containment.max_outside_distance;
    EXPECT_LE(containment.max_outside_distance, tol);

    // Unit outward planes: the vertex centroid is strictly below each.
    Vec3 centroid;
    for (const Vec3& v : hull.vertices)
        centroid += v;
    centroid = centroid / static_cast<double>(hull.vertices.size());
    for (size_t f = 0; f < hull.planes.size(); ++f) {
        EXPECT_NEAR(length(hull.planes[f].normal), 1.0, 1e-12) << "plane " << f;
        EXPECT_LT(hull.planes[f].distance(centroid), 0) << "plane " << f;
    }

    // Every vertex is an input point, and vertices are distinct and sorted (canonical output).
    Cloud sorted = points;
    std::sort(sorted.begin(), sorted.end(), lessXyz);
    for (size_t v = 0; v < hull.vertices.size(); ++v) {
        EXPECT_TRUE(std::binary_search(sorted.begin(), sorted.end(), hull.vertices[v], lessXyz)) << "vertex " << v;
        if (v > 0) {
            EXPECT_TRUE(lessXyz(hull.vertices[v - 1], hull.vertices[v])) << "vertex " << v;
        }
    }

    // Exact: every polygon is exactly planar and strictly convex (no collinear corner), no input point is strictly
    // above any face, and neighbouring faces are not coplanar (the merge is complete).
    for (size_t f = 0; f < hull.faces.size(); ++f) {
        const auto& face = hull.faces[f];
        const Vec3 a = hull.vertices[face[0]], b = hull.vertices[face[1]], c = hull.vertices[face[2]];
        const size_t m = face.size();
        for (size_t k = 3; k < m; ++k) {
            EXPECT_EQ(orient3d(a, b, c, hull.vertices[face[k]]), 0) << "face " << f << " not planar";
        }
        // Strict convexity in the face's plane: with an off-plane vertex X, every corner turns the same way.
        int off = -1;
        for (size_t v = 0; v < hull.vertices.size() && off < 0; ++v) {
            if (orient3d(a, b, c, hull.vertices[v]) != 0) off = static_cast<int>(v);
        }
        EXPECT_GE(off, 0);
        if (off < 0) return hull;
        for (size_t k = 0; k < m; ++k) {
            const Vec3 p = hull.vertices[face[k]], q = hull.vertices[face[(k + 1) % m]],
                       r = hull.vertices[face[(k + 2) % m]];
            EXPECT_EQ(orient3d(p, q, r, hull.vertices[off]), -1) << "face " << f << " corner " << k;
        }
        int above = 0;
        for (const Vec3& p : points)
            above += orient3d(a, b, c, p) > 0;
        EXPECT_EQ(above, 0) << "face " << f;
    }
    std::vector<std::pair<std::pair<int, int>, int>> directed;
    for (size_t f = 0; f < hull.faces.size(); ++f) {
        const auto& face = hull.faces[f];
        for (size_t k = 0; k < face.size(); ++k)
            directed.push_back({{face[k], face[(k + 1) % face.size()]}, int(f)});
    }
    std::sort(directed.begin(), directed.end());
    for (const auto& [edge, f] : directed) {
        const auto it = std::lower_bound(directed.begin(), directed.end(),
                                         std::make_pair(std::make_pair(edge.second, edge.first), -1));
        const bool paired = it != directed.end() && it->first == std::make_pair(edge.second, edge.first);
        EXPECT_TRUE(paired) << "edge " << edge.first << "-" << edge.second << " has no opposite";
        if (!paired) continue;
        const auto& face = hull.faces[f];
        const auto& other = hull.faces[it->second];
        int far = -1;
        for (const int v : other) {
            if (v != edge.first && v != edge.second) far = v;
        }
        EXPECT_NE(orient3d(hull.vertices[face[0]], hull.vertices[face[1]], hull.vertices[face[2]], hull.vertices[far]),
                  0)
            << "faces " << f << " and " << it->second << " are coplanar";
    }
    return hull;
}

void expectError(const Cloud& points, const std::string& code) {
    const Result<ConvexHull> result = buildFullHull(points);
    ASSERT_FALSE(result.ok()) << "expected error " << code;
    EXPECT_EQ(result.error().kind, ErrorKind::Processing);
    EXPECT_EQ(result.error().code, code) << result.error().message();
    EXPECT_FALSE(result.error().what.empty());
}

TEST(Orient3d, FilterDistrustsUnderflowedProducts) {
    // u x v = (0, -2^-40, 2^-1080): the last product underflows to 0 in double. With w = (0, 2^-800, 2^600),
    // det = -2^-840 + 2^-480 > 0, yet the floating determinant is -2^-840 and the permanent (2^-840) passes the
    // subnormal guard: the unguarded filter answered -1.
    const Vec3 a{0, 0, 0}, b{0x1p-540, 0, 0}, c{0, 0x1p-540, 0x1p500}, d{0, 0x1p-800, 0x1p600};
    EXPECT_EQ(orient3dExact(a, b, c, d), 1);
    EXPECT_EQ(orient3d(a, b, c, d), 1);
    EXPECT_EQ(orient3d(a, c, b, d), -1);
}

// ---------------------------------------------------------------------------------------------------------------
// The predicate

TEST(Orient3d, SignConventionAndExactness) {
    const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};  // counter-clockwise seen from +z: normal +z
    EXPECT_EQ(orient3d(a, b, c, {0, 0, 1}), 1);
    EXPECT_EQ(orient3d(a, b, c, {0.3, 0.3, -1e-300}), -1);
    EXPECT_EQ(orient3d(a, b, c, {5, 7, 0}), 0);
    EXPECT_EQ(orient3d(a, c, b, {0, 0, 1}), -1);
    // Near-degenerate: points on the plane x + y + z = 1 far from the origin, nudged by one ulp.
    const double big = 1e7;
    const Vec3 p{big, 0, 1 - big}, q{0, big, 1 - big}, r{0, 0, 1};
    const Vec3 on{1, 0, 0};
    EXPECT_EQ(orient3d(p, q, r, on), orient3dExact(p, q, r, on));
    std::mt19937 rng(0x1ee7c0de);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 20000; ++i) {
        // Random points on a line-plane configuration with tiny perturbations: filter and exact must agree.
        const Vec3 x{u(rng), u(rng), u(rng)}, y{u(rng), u(rng), u(rng)}, z{u(rng), u(rng), u(rng)};
        const double s = u(rng), t = u(rng);
        Vec3 w = x + (y - x) * s + (z - x) * t;
        w.z = std::nextafter(w.z, (i & 1) ? 2.0 : -2.0);
        const Vec3 far = w + Vec3{1e4, 1e4, 1e4};
        EXPECT_EQ(orient3d(x, y, z, w), orient3dExact(x, y, z, w));
        EXPECT_EQ(orient3d(x + Vec3{1e4, 1e4, 1e4}, y + Vec3{1e4, 1e4, 1e4}, z + Vec3{1e4, 1e4, 1e4}, far),
                  orient3dExact(x + Vec3{1e4, 1e4, 1e4}, y + Vec3{1e4, 1e4, 1e4}, z + Vec3{1e4, 1e4, 1e4}, far));
    }
}

// ---------------------------------------------------------------------------------------------------------------
// The degeneracy ladder

TEST(FullHull, TooFewPoints) {
    expectError({}, "too-few-points");
    expectError({{1, 2, 3}}, "too-few-points");
    expectError({{0, 0, 0}, {1, 0, 0}}, "too-few-points");
    expectError({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, "too-few-points");
    expectError({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, "too-few-points");  // duplicates only
    expectError({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}}, "too-few-points");
    const Result<ConvexHull> r = buildFullHull(Cloud{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().what.find("3 distinct"), std::string::npos) << r.error().what;
}

TEST(FullHull, Degenerate) {
    expectError({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, "coplanar");  // 4 coplanar
    Cloud line;
    // Exactly collinear (binary fractions). (0.1 i, 0.2 i, 3 - 0.3 i) would not be: it is only exactly coplanar.
    for (int i = 0; i < 50; ++i)
        line.push_back({i * 0.5, i * 1.0, 3 - i * 0.25});
    expectError(line, "collinear");
    const Result<ConvexHull> r = buildFullHull(line);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().what.find("collinear"), std::string::npos) << r.error().what;
    // A plane far from the origin, in general position inside it (exactly coplanar: z = 0 for all).
    std::mt19937 rng(0x1ee7c0de);
    Cloud plane = slab(1000, rng, 0);
    expectError(translated(plane, {1e7, -1e7, 0}), "coplanar");
    const Result<ConvexHull> rp = buildFullHull(plane);
    ASSERT_FALSE(rp.ok());
    EXPECT_NE(rp.error().what.find("coplanar"), std::string::npos) << rp.error().what;
}

TEST(FullHull, NonFinite) {
    Cloud c = cubeCorners();
    c.push_back({0, std::nan(""), 0});
    expectError(c, "non-finite");
    c.back() = {HUGE_VAL, 0, 0};
    expectError(c, "non-finite");
}

TEST(FullHull, Tetrahedron) {
    const Cloud t{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const ConvexHull hull = expectExactHull(t);
    EXPECT_EQ(hull.vertices.size(), 4u);
    EXPECT_EQ(hull.faces.size(), 4u);
    // Canonical output: vertices sorted by (x, y, z).
    EXPECT_EQ(hull.vertices[0], (Vec3{0, 0, 0}));
    EXPECT_EQ(hull.vertices[3], (Vec3{1, 0, 0}));
    // The slanted face x + y + z = 1 has normal (1,1,1)/sqrt(3).
    bool found = false;
    for (const Plane& p : hull.planes) {
        if (p.normal.x > 0.5 && p.normal.y > 0.5 && p.normal.z > 0.5) {
            found = true;
            EXPECT_NEAR(p.normal.x, 1 / std::sqrt(3.0), 1e-15);
            EXPECT_NEAR(p.d, -1 / std::sqrt(3.0), 1e-15);
        }
    }
    EXPECT_TRUE(found);
}

void expectBox(const ConvexHull& hull, double s) {
    ASSERT_EQ(hull.vertices.size(), 8u);
    ASSERT_EQ(hull.faces.size(), 6u);
    for (size_t f = 0; f < 6; ++f) {
        EXPECT_EQ(hull.faces[f].size(), 4u);
        const Plane& p = hull.planes[f];
        const double ax = std::fabs(p.normal.x) + std::fabs(p.normal.y) + std::fabs(p.normal.z);
        EXPECT_DOUBLE_EQ(ax, 1.0) << "plane " << f << " is axis aligned";
        EXPECT_DOUBLE_EQ(p.d, -s);
    }
    for (const Vec3& v : hull.vertices) {
        EXPECT_EQ(std::fabs(v.x), s);
        EXPECT_EQ(std::fabs(v.y), s);
        EXPECT_EQ(std::fabs(v.z), s);
    }
}

TEST(FullHull, Cube) { expectBox(expectExactHull(cubeCorners(2)), 2); }

TEST(FullHull, CubeWithPointsOnFacesEdgesAndInside) {
    Cloud c = cubeCorners(1);
    std::mt19937 rng(0x1ee7c0de);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 600; ++i) {
        const int axis = i % 3;
        Vec3 p{u(rng), u(rng), u(rng)};
        if (i % 4 == 0) {
            p[axis] = (i & 8) ? 1 : -1;  // on a face
        } else if (i % 4 == 1) {
            p[axis] = (i & 8) ? 1 : -1;  // on an edge
            p[(axis + 1) % 3] = (i & 16) ? 1 : -1;
        } else if (i % 4 == 2) {
            p = {(i & 8) ? 1.0 : -1.0, (i & 16) ? 1.0 : -1.0, (i & 32) ? 1.0 : -1.0};  // a corner again
        }
        c.push_back(p);
    }
    // Corners last too, so a corner is not always the first copy seen.
    std::shuffle(c.begin(), c.end(), rng);
    expectBox(expectExactHull(c), 1);
}

TEST(FullHull, Octahedron) {
    const Cloud o{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0, 0, 0}};
    const ConvexHull hull = expectExactHull(o);
    EXPECT_EQ(hull.vertices.size(), 6u);
    EXPECT_EQ(hull.faces.size(), 8u);
    for (const auto& f : hull.faces)
        EXPECT_EQ(f.size(), 3u);
    for (const Plane& p : hull.planes)
        EXPECT_NEAR(p.d, -1 / std::sqrt(3.0), 1e-15);
}

TEST(FullHull, RegularGrid) {
    Cloud grid;
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j)
            for (int k = 0; k < 10; ++k)
                grid.push_back({0.1 * i, 0.1 * j, 0.1 * k});
    const ConvexHull hull = expectExactHull(grid);
    EXPECT_EQ(hull.vertices.size(), 8u);
    EXPECT_EQ(hull.faces.size(), 6u);
    for (const auto& f : hull.faces)
        EXPECT_EQ(f.size(), 4u);
    // And far from the origin, where the grid coordinates are no longer "nice".
    const ConvexHull far = expectExactHull(translated(grid, {1e6 + 0.3, -2e6, 7e5}));
    EXPECT_EQ(far.vertices.size(), 8u);
    EXPECT_EQ(far.faces.size(), 6u);
}

TEST(FullHull, PointsOnAnEdgeAreNotVertices) {
    // A triangular prism whose long edges carry many points: only the 6 corners are vertices.
    Cloud c{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 3}, {1, 0, 3}, {0, 1, 3}};
    for (int i = 1; i < 30; ++i) {
        const double t = 3.0 * i / 30;
        c.push_back({0, 0, t});
        c.push_back({1, 0, t});
        c.push_back({0, 1, t});
        c.push_back({0.5, 0.5, t});  // on the slanted face
    }
    const ConvexHull hull = expectExactHull(c);
    EXPECT_EQ(hull.vertices.size(), 6u);
    EXPECT_EQ(hull.faces.size(), 5u);
}

// ---------------------------------------------------------------------------------------------------------------
// Random clouds: invariants and CGAL agreement

struct CloudCase {
    const char* name;
    Cloud points;
};

std::vector<CloudCase> randomClouds() {
    std::mt19937 rng(0x1ee7c0de);
    std::vector<CloudCase> cases;
    cases.push_back({"cube", uniformCube(5000, rng)});
    cases.push_back({"ball", uniformBall(5000, rng)});
    cases.push_back({"sphere", onSphere(1500, rng)});
    cases.push_back({"gaussian", gaussian(5000, rng)});
    cases.push_back({"slab 1e-5", slab(3000, rng, 1e-5)});
    cases.push_back({"duplicates", withDuplicates(5000, rng)});
    cases.push_back({"small", uniformBall(12, rng)});
    return cases;
}

TEST(FullHull, RandomCloudsInvariantsAndCgalVertexCount) {
    for (const CloudCase& c : randomClouds()) {
        SCOPED_TRACE(c.name);
        const ConvexHull hull = expectExactHull(c.points);
        EXPECT_EQ(static_cast<int>(hull.vertices.size()), cgalVertexCount(c.points));
    }
}

TEST(FullHull, SmallLatticeCloudsFullOfCoplanarity) {
    // Integer points in a 5x5x5 box: many exactly coplanar and collinear subsets, points on edges and faces.
    std::mt19937 rng(0x1ee7c0de);
    std::uniform_int_distribution<int> coord(0, 4);
    int built = 0;
    for (int trial = 0; trial < 150; ++trial) {
        SCOPED_TRACE(trial);
        Cloud c(static_cast<size_t>(5 + trial % 40));
        for (Vec3& p : c)
            p = {0.5 * coord(rng), 0.5 * coord(rng), 0.5 * coord(rng)};
        const Result<ConvexHull> r = buildFullHull(c);
        if (!r.ok()) {
            EXPECT_TRUE(r.error().code == "collinear" || r.error().code == "coplanar" || r.error().code == "flat" ||
                        r.error().code == "too-few-points")
                << r.error().message();
            continue;
        }
        ++built;
        const ConvexHull hull = expectExactHull(c);
        EXPECT_EQ(static_cast<int>(hull.vertices.size()), cgalVertexCount(c));
    }
    EXPECT_GT(built, 140);
}

TEST(FullHull, CylinderRingsAllPointsAreVertices) {
    // A limb-like cloud: 9 rings of random angles. Every point is extreme; the ring planes make big coplanar caps.
    // (Was quadratic before the cone search started from the last hit; kept as a regression for speed and counts.)
    std::mt19937 rng(0x1ee7c0de);
    std::uniform_real_distribution<double> u(-1, 1);
    Cloud c;
    for (int i = 0; i < 3000; ++i) {
        const double a = u(rng) * 3.14159265;
        c.push_back({std::cos(a), std::sin(a), std::round(u(rng) * 4) / 4});
    }
    const ConvexHull hull = expectExactHull(c);
    EXPECT_EQ(static_cast<int>(hull.vertices.size()), cgalVertexCount(c));
    EXPECT_EQ(hull.vertices.size(), c.size());
}

// The full hull measures its containment by a search over the exact hull's vertex graph from each face (not every
// vertex against every plane): on sets whose every point is a hull vertex that must be, bit for bit, what the scan
// of every point against every plane gives, including the largest positive distance (written to the report).
TEST(FullHull, ContainmentByGraphSearchEqualsTheFullScan) {
    std::mt19937_64 rng(0x5ea4c4);
    std::normal_distribution<double> normal(0, 1);
    std::uniform_real_distribution<double> uniform(-1, 1);
    int compared = 0, with_positive_distance = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const size_t n = trial % 3 == 0 ? 40 : (trial % 3 == 1 ? 700 : 6000);
        const Vec3 radii{1 + uniform(rng) * 0.5, 1 + uniform(rng) * 0.5, 1 + uniform(rng) * 0.5};
        const Vec3 offset{uniform(rng) * 1000, uniform(rng) * 1000, uniform(rng) * 1000};
        std::vector<Vec3> points;
        for (size_t i = 0; i < n; ++i) {
            Vec3 d{normal(rng), normal(rng), normal(rng)};
            d = d * (1 / length(d));
            Vec3 p = offset + Vec3{d.x * radii.x, d.y * radii.y, d.z * radii.z};
            if (trial % 2) p = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
            points.push_back(p);
        }
        HullContainment walked;
        auto hull = detail::buildFullHull(points, nullptr, &walked);
        ASSERT_TRUE(hull.ok()) << trial << ": " << hull.error().message();
        if (hull->vertices.size() != n) continue;  // a point rounded inside: the scan would see more than vertices
        const HullContainment scanned = measureContainment(*hull, points, detail::hullCheckTolerance(points));
        EXPECT_EQ(walked.points_outside, scanned.points_outside) << trial;
        EXPECT_EQ(walked.max_outside_distance, scanned.max_outside_distance) << trial;
        ++compared;
        if (scanned.max_outside_distance > 0) ++with_positive_distance;
    }
    EXPECT_GE(compared, 40);                // most sets keep every point
    EXPECT_GE(with_positive_distance, 20);  // and rounding puts some vertex above some plane: the maximum is tested
}

TEST(FullHull, TranslationKeepsCombinatoricsAndPlanes) {
    std::mt19937 rng(0x1ee7c0de);
    // Coordinates that are exact multiples of 2^-20, so translation by 1e4 or 1e7 is exact and the translated
    // point sets are congruent: the exact hull must have the same combinatorics.
    Cloud base = uniformBall(3000, rng);
    for (Vec3& p : base)
        p = {std::ldexp(std::round(std::ldexp(p.x, 20)), -20), std::ldexp(std::round(std::ldexp(p.y, 20)), -20),
             std::ldexp(std::round(std::ldexp(p.z, 20)), -20)};
    const ConvexHull reference = expectExactHull(base);
    for (const double offset : {1e4, 1e7}) {
        SCOPED_TRACE(offset);
        const Vec3 shift{offset, -offset, 0.5 * offset};
        const ConvexHull moved = expectExactHull(translated(base, shift));
        ASSERT_EQ(moved.vertices.size(), reference.vertices.size());
        ASSERT_EQ(moved.faces, reference.faces);  // canonical order survives an exact translation
        for (size_t v = 0; v < moved.vertices.size(); ++v) {
            EXPECT_EQ(moved.vertices[v], reference.vertices[v] + shift);
        }
        for (size_t f = 0; f < moved.planes.size(); ++f) {
            const Plane& a = reference.planes[f];
            const Plane& b = moved.planes[f];
            EXPECT_NEAR(dot(a.normal, b.normal), 1.0, 1e-9) << "plane " << f;
            // d shifts by -n·shift; compare within the rounding of |shift|.
            EXPECT_NEAR(b.d, a.d - dot(a.normal, shift), 1e-9 * offset) << "plane " << f;
        }
    }
}

TEST(FullHull, DeterministicAndIndependentOfInputOrder) {
    std::mt19937 rng(0x1ee7c0de);
    Cloud c = uniformBall(4000, rng);
    const ConvexHull first = *buildFullHull(c);
    const ConvexHull again = *buildFullHull(c);
    EXPECT_EQ(first.vertices, again.vertices);
    EXPECT_EQ(first.faces, again.faces);
    EXPECT_EQ(first.planes, again.planes);
    std::shuffle(c.begin(), c.end(), rng);
    const ConvexHull shuffled = *buildFullHull(c);
    EXPECT_EQ(first.vertices, shuffled.vertices);
    EXPECT_EQ(first.faces, shuffled.faces);
    EXPECT_EQ(first.planes, shuffled.planes);
}

TEST(FullHull, LargeCubeCloudMatchesCgal) {
    std::mt19937 rng(0x1ee7c0de);
    const Cloud c = uniformCube(200000, rng);
    const Result<ConvexHull> hull = buildFullHull(c);
    ASSERT_TRUE(hull.ok());
    EXPECT_TRUE(checkHull(*hull, 1e-9).ok());
    EXPECT_EQ(static_cast<int>(hull->vertices.size()), cgalVertexCount(c));
    EXPECT_EQ(measureContainment(*hull, c, 1e-12).points_outside, 0);
}

// ---------------------------------------------------------------------------------------------------------------
// measureContainment and checkHull on hand-made hulls

TEST(Containment, CountsAndMaxDistance) {
    const ConvexHull cube = *buildFullHull(cubeCorners(1));
    const Cloud probes{{0, 0, 0}, {1, 1, 1}, {1.5, 0, 0}, {0, 0, -3}, {1 + 1e-12, 0, 0}};
    const HullContainment c = measureContainment(cube, probes, 1e-9);
    EXPECT_EQ(c.points_outside, 2);
    EXPECT_DOUBLE_EQ(c.max_outside_distance, 2.0);
    const HullContainment inside = measureContainment(cube, Cloud{{0, 0, 0}, {0.5, -0.5, 0.9}}, 0);
    EXPECT_EQ(inside.points_outside, 0);
    EXPECT_EQ(inside.max_outside_distance, 0.0);  // clamped at 0
}

TEST(CheckHull, NamesTheBrokenInvariant) {
    const ConvexHull good = *buildFullHull(cubeCorners(1));
    ASSERT_TRUE(checkHull(good, 1e-12).ok());
    const auto expectBroken = [](const ConvexHull& h, const std::string& needle) {
        const Status s = checkHull(h, 1e-9);
        ASSERT_FALSE(s.ok()) << "expected: " << needle;
        EXPECT_EQ(s.error().code, "invalid-hull");
        EXPECT_EQ(s.error().kind, ErrorKind::Processing);
        EXPECT_NE(s.error().what.find(needle), std::string::npos) << s.error().what;
    };
    ConvexHull h = good;
    h.vertices[3].x += 1e-6;  // lifts one vertex off its faces
    expectBroken(h, "off its own plane");
    h = good;
    h.planes[2].d -= 2e-6;  // the plane sinks: its face's vertices are above it
    expectBroken(h, "2e-06 off its own plane (tolerance 1e-09)");
    h = good;
    h.planes[1].normal = h.planes[1].normal * 1.01;
    expectBroken(h, "normal has length");
    h = good;
    std::reverse(h.faces[0].begin(), h.faces[0].end());
    expectBroken(h, "not counter-clockwise");
    h = good;
    h.faces.pop_back();
    h.planes.pop_back();
    expectBroken(h, "no opposite edge");
    h = good;
    h.vertices[0].y = std::nan("");
    expectBroken(h, "not finite");
    h = good;
    h.vertices.resize(3);
    expectBroken(h, "needs at least 4");
    // Convexity: a (here unused) vertex far above the top face.
    h = good;
    h.vertices.push_back({0, 0, 5});
    expectBroken(h, "above the plane of face");
}

// ---------------------------------------------------------------------------------------------------------------
// Fuzz regressions (fuzz/regressions/fuzz_hull, fuzz_gltf_load), the decoded point sets inline. Each case pins its
// outcome: `kHull` (a hull that passes checkHull at the audit tolerance and contains every point) or the error
// code it is refused with (and then the budgeted modes refuse it with the same code). A change of outcome either
// way is a behaviour change to look at, not a pass.

constexpr const char* kHull = "hull";

void expectOutcome(const Cloud& points, const std::string& name, const std::string& expected) {
    SCOPED_TRACE(name);
    std::vector<Warning> warnings;
    HullReport report;
    const Result<ConvexHull> full = buildFullHull(points);
    const Result<ConvexHull> audited = buildHull(points, HullSettings{}, warnings, report);
    ASSERT_EQ(bool(full), bool(audited));
    EXPECT_EQ(full ? std::string(kHull) : full.error().code, expected);
    if (full) {
        EXPECT_GE(full->vertices.size(), 4u);
        EXPECT_GE(full->faces.size(), 4u);
        const Status check = checkHull(*full, report.check_tolerance);
        EXPECT_TRUE(check) << (check ? std::string() : check.error().message());
        EXPECT_EQ(measureContainment(*full, points, report.check_tolerance).points_outside, 0);
        for (const Plane& plane : full->planes)
            EXPECT_TRUE(std::isfinite(plane.d) && isFinite(plane.normal));
    } else {
        const std::string code = full.error().code;
        EXPECT_TRUE(code == "collinear" || code == "coplanar" || code == "flat" || code == "too-few-points" ||
                    code == "numeric-range")
            << code;
    }
    for (const HullMode mode : {HullMode::Simplified, HullMode::Planes}) {
        HullSettings settings;
        settings.mode = mode;
        settings.max_vertices = 8;
        settings.max_planes = 8;
        const Result<ConvexHull> budgeted = buildHull(points, settings, warnings, report);
        if (!full) {
            ASSERT_FALSE(budgeted);
            EXPECT_EQ(budgeted.error().code, full.error().code);
        } else if (budgeted) {
            const Status check = checkHull(*budgeted, report.check_tolerance);
            EXPECT_TRUE(check) << (check ? std::string() : check.error().message());
        }
    }
}

TEST(FullHullFuzz, SpanIndexOverflowExtract) {
    // a far vertex lookup that failed indexed points with -1.
    const Cloud points{{0x1.9p-539, 0x0.00000000b0b0bp-1022, 0x1.b0b0b0b0b0b0bp-847},
                       {0x1.b00000000005ep-847, 0x0p+0, 0x0p+0},
                       {0x0p+0, 0x1.000b43fp+993, 0x0.000080000003fp-1022},
                       {0x1.4p-1012, 0x0p+0, 0x0p+0}};
    expectOutcome(points, "span_index_overflow_extract", "numeric-range");
}

TEST(FullHullFuzz, UnderflowedProductFilterSign) {
    // coordinates from 2^-1074 to 2^406: a face normal's product underflowed, the filter then gave a wrong sign, the
    // horizon was not one cycle and a face index of -1 was followed (UBSan pointer overflow).
    const Cloud points{{0x1.02d0000000c08p-415, 0x1.c08080c080c0cp-959, 0x1.40c2e0c0c0c0cp-831},
                       {0x1.40c0c0c04040cp-959, 0x1.c0c0c00003fp-959, -0x1.408000401p-191},
                       {0x0p+0, 0x1.09a0000000048p-399, 0x0p+0},
                       {0x0.00000000c0c59p-1022, 0x1.9595940595959p+406, 0x1.959595959a6a6p+406},
                       {-0x1.6a6a6a2a75959p-405, 0x1.95159590cce04p+406, 0x1.c0c04040c0c0cp-831},
                       {0x1.40c040c0c0c08p-959, 0x1.c080c0c0c040cp-895, 0x1.c0c0c0c04040cp-287},
                       {0x1.c04040c040c0cp-831, 0x1.0003f00b40408p-831, 0x0.401p-1022},
                       {0x0.000000027009ap-1022, 0x0.0000048p-1022, 0x0p+0},
                       {0x0.8000401p-1022, 0x0.0000000000027p-1022, 0x1.a0000000048p-1014},
                       {0x0p+0, 0x0.000000c0c5959p-1022, 0x1.9594059595959p+406},
                       {0x1.9595959a6a6a6p+406, -0x1.6a6a2a7595959p-405, 0x1.159590cce040cp+406},
                       {0x1.c04040c0c0c04p-831, 0x1.c040c0c0c0808p-959, 0x1.80c0c0c040c2ep-831},
                       {0x1.c0c0c04040c0cp-831, 0x1.4040c040c0c0cp-831, 0x0.03f00b40408p-1022},
                       {0x1.1p-959, 0x0.0000027009ap-1022, 0x0.00048p-1022},
                       {0x0p+0, 0x0.c0c5959595959p-1022, 0x1.9595959595959p+6},
                       {0x1p+401, 0x1.9a6a6a6a6a6a6p-970, -0x1.7595959595159p-405},
                       {0x1.cce040c0c0c04p+401, 0x1.c0c0c00003fp-959, -0x1.408000401p-191},
                       {0x0p+0, 0x1.09a0000000048p-399, 0x0p+0},
                       {0x0.00000000c0c59p-1022, 0x1.9595940595959p+406, 0x1.959595959a6a6p+406},
                       {-0x1.6a6a6a6a75959p-405, 0x1.00c0c59595959p+401, 0x1.0595959595959p+405},
                       {0x1.9p+406, 0x0.359a6a6a6a6a6p-1022, -0x1.6a75959595951p-405},
                       {0x1.90cce040c0c0cp+406, 0x1.40c0c0c00003fp-959, 0x1.40408000401p-1012},
                       {0x0p+0, 0x1.7009ap-1021, 0x1p+129},
                       {0x0.0000000000c0cp-1022, 0x1.9595959405959p+406, 0x1.95959595959a6p+406},
                       {-0x1.6a6a6a6a6a759p-405, 0x1.959515959080cp+406, 0x0.0000000000c0cp-1022}};
    expectOutcome(points, "underflowed_product_filter_sign", kHull);
}

TEST(FullHullFuzz, SubnormalPointsNanPlane) {
    // subnormal coordinates: products underflow, planes were NaN.
    const Cloud points{{0x0p+0, 0x0.000007ff8p-1022, 0x0.000003ffp-1022},
                       {0x0p+0, 0x0p+0, 0x0p+0},
                       {0x0.000003ffp-1022, 0x0p+0, 0x0p+0},
                       {0x0p+0, 0x0.000003ffp-1022, 0x0p+0},
                       {0x0p+0, 0x0p+0, 0x0.000001e0808p-1022}};
    expectOutcome(points, "subnormal_points_nan_plane", "numeric-range");
}

TEST(FullHullFuzz, HugeCoordinateEmptyHull) {
    // huge coordinates: full hull flat, the budgeted modes used to succeed.
    const Cloud points{{0x1p+2, 0x0p+0, 0x0p+0},  {-0x1p+2, 0x0p+0, 0x0p+0}, {0x0p+0, 0x1p+2, 0x0p+0},
                       {0x0p+0, -0x1p+2, 0x0p+0}, {0x0p+0, 0x0p+0, 0x1p+2},  {0x0p+0, 0x1p+593, -0x1p+2}};
    expectOutcome(points, "huge_coordinate_empty_hull", "numeric-range");
}

TEST(FullHullFuzz, Float32SubnormalThreeFaces) {
    // float32 subnormals: a three-face 'hull'.
    const Cloud points{{0x1.005ap-67, 0x0p+0, 0x0p+0},        {0x1.04p-127, 0x0p+0, 0x0p+0},
                       {0x1.f8p-144, 0x1.68081p-126, 0x0p+0}, {0x1.fe083cp-126, 0x0p+0, 0x0p+0},
                       {0x1.04p-143, 0x0p+0, 0x0p+0},         {0x1.bcp-134, 0x0p+0, 0x0p+0},
                       {0x0p+0, 0x0p+0, 0x1.76p+0},           {0x1.0028p-55, 0x0p+0, 0x0p+0}};
    expectOutcome(points, "float32_subnormal_three_faces", "flat");
}

TEST(FullHullFuzz, LatticeFarOffset062912b5) {
    // a lattice of steps 2^-24 near (12345, -67890.5, 1e7).
    const Cloud points{{0x1.81c7ffffc8p+13, -0x1.09327ffff9p+16, 0x1.312cfffffffp+23},
                       {0x1.81c7ffffcp+13, -0x1.0932800008p+16, 0x1.312cfffffffp+23},
                       {0x1.81c8p+13, -0x1.0932800001p+16, 0x1.312cfffffff4p+23},
                       {0x1.81c7ffffcp+13, -0x1.0932800002p+16, 0x1.312cfffffff4p+23},
                       {0x1.81c7ffffc8p+13, -0x1.0932800007p+16, 0x1.312cfffffffp+23},
                       {0x1.81c8000008p+13, -0x1.09327ffff9p+16, 0x1.312d0000000cp+23},
                       {0x1.81c8p+13, -0x1.09328p+16, 0x1.312d00000006p+23},
                       {0x1.81c800002p+13, -0x1.09328p+16, 0x1.312d00000008p+23},
                       {0x1.81c800002p+13, -0x1.09327ffffcp+16, 0x1.312cfffffff8p+23},
                       {0x1.81c800002p+13, -0x1.09327ffffcp+16, 0x1.312dp+23},
                       {0x1.81c800002p+13, -0x1.09327ffffcp+16, 0x1.312dp+23},
                       {0x1.81c800002p+13, -0x1.09327ffffcp+16, 0x1.312d00000008p+23}};
    expectOutcome(points, "lattice_far_offset_062912b5", kHull);
}

TEST(FullHullFuzz, LatticeFarOffset85ea4379) {
    // a lattice of steps 2^-26 near (12345, -67890.5, 1e7): merged faces that are not coplanar.
    const Cloud points{{0x1.81c7fffff8p+13, -0x1.09327fffffp+16, 0x1.312cfffffffep+23},
                       {0x1.81c8p+13, -0x1.09327fffffp+16, 0x1.312cfffffffep+23},
                       {0x1.81c8000008p+13, -0x1.09327fffffp+16, 0x1.312cfffffffep+23},
                       {0x1.81c8000008p+13, -0x1.09327fffffp+16, 0x1.312dp+23},
                       {0x1.81c7fffff8p+13, -0x1.09327fffffp+16, 0x1.312dp+23},
                       {0x1.81c8p+13, -0x1.09327fffffp+16, 0x1.312dp+23},
                       {0x1.81c8000008p+13, -0x1.0932800001p+16, 0x1.312cfffffffep+23},
                       {0x1.81c8000008p+13, -0x1.09328p+16, 0x1.312dp+23},
                       {0x1.81c8000008p+13, -0x1.0932800002p+16, 0x1.312d00000002p+23},
                       {0x1.81c8000008p+13, -0x1.09327fffffp+16, 0x1.312cfffffffep+23},
                       {0x1.81c8000008p+13, -0x1.09327fffffp+16, 0x1.312dp+23},
                       {0x1.81c8000008p+13, -0x1.09327fffffp+16, 0x1.312dp+23},
                       {0x1.81c8000008p+13, -0x1.09327fffffp+16, 0x1.312d00000002p+23},
                       {0x1.81c8000008p+13, -0x1.09328p+16, 0x1.312cfffffffep+23},
                       {0x1.81c8000008p+13, -0x1.09328p+16, 0x1.312dp+23},
                       {0x1.81c8000008p+13, -0x1.09328p+16, 0x1.312d00000002p+23},
                       {0x1.81c7fffff8p+13, -0x1.0932800001p+16, 0x1.312d00000002p+23},
                       {0x1.81c8p+13, -0x1.09328p+16, 0x1.312d00000002p+23},
                       {0x1.81c7fffffp+13, -0x1.09327fffffp+16, 0x1.312d00000002p+23},
                       {0x1.81c8000008p+13, -0x1.0932800001p+16, 0x1.312d00000002p+23},
                       {0x1.81c8000008p+13, -0x1.09328p+16, 0x1.312d00000002p+23},
                       {0x1.81c8000008p+13, -0x1.09328p+16, 0x1.312d00000002p+23},
                       {0x1.81c8000008p+13, -0x1.09327fffffp+16, 0x1.312cfffffffcp+23}};
    expectOutcome(points, "lattice_far_offset_85ea4379", kHull);
}

TEST(FullHullFuzz, HeapOverflowSetNewellPlanes) {
    // a tolerant merge whose facet was not a disc left a stale vertex number.
    const Cloud points{{0x1.e84800033605dp+19, -0x1.24a9f609d437bp-11, -0x1.86a00017f659ap+17},
                       {0x1.e847ffffc7445p+19, 0x1.bd2b6a6f67a18p-11, -0x1.869fffeeb698ap+17},
                       {0x1.e847fff837a7dp+19, 0x1.473392ef1fb26p-12, -0x1.86a000004c962p+17},
                       {0x1.e8480001e1732p+19, -0x1.e4e5384f4a3ffp-11, -0x1.869ffff610b12p+17},
                       {0x1.e8480004b3d8fp+19, 0x1.b16efe806d7d8p-14, -0x1.86a0001a9de7dp+17},
                       {0x1.e847fffa76a95p+19, 0x1.3e8bc37c02082p-12, -0x1.869fffe9fecbep+17},
                       {0x1.e8480006f94d9p+19, 0x1.7a0347bdc5915p-17, -0x1.869fffeecfabap+17},
                       {0x1.e847fffe8d375p+19, -0x1.006ba960eee6fp-10, -0x1.86a0000394403p+17},
                       {0x1.e84800067a9dep+19, -0x1.28fa1d02f6c83p-12, -0x1.86a00011c69d6p+17},
                       {0x1.e8480004cb3efp+19, 0x1.dda7e86123d2bp-14, -0x1.869fffe5b12a3p+17},
                       {0x1.e847fffd81bc6p+19, -0x1.53dc4b164fde6p-14, -0x1.86a0001f19b28p+17},
                       {0x1.e847fffd1fe89p+19, 0x1.546a119d39ccdp-12, -0x1.869fffe3384cbp+17},
                       {0x1.e847fffa0b071p+19, 0x1.9612113e8fcfcp-12, -0x1.86a0001292ac5p+17},
                       {0x1.e84800007c9d2p+19, 0x1.5a998b7f344a6p-12, -0x1.86a0001edd627p+17},
                       {0x1.e847fff7dfd01p+19, 0x1.b5fadb828ca9fp-16, -0x1.86a000041212cp+17},
                       {0x1.e8480000d4acep+19, 0x1.b8222b575932bp-11, -0x1.86a000117e199p+17},
                       {0x1.e847fff9718c7p+19, 0x1.b369dac1ef027p-13, -0x1.86a000126e124p+17},
                       {0x1.e84800075d791p+19, 0x1.00246851c696cp-13, -0x1.86a0000dc6e11p+17},
                       {0x1.e847fffa554a8p+19, -0x1.0ca7e616e3ecfp-12, -0x1.869fffe9e061ap+17},
                       {0x1.e848000313ebap+19, 0x1.ce6683f74e79bp-11, -0x1.869ffff6acb26p+17},
                       {0x1.e8480000e5e8dp+19, -0x1.161a56feabbadp-13, -0x1.869fffdfb87e2p+17},
                       {0x1.e847fffd59155p+19, 0x1.28b886d214f6fp-11, -0x1.86a00018d8694p+17},
                       {0x1.e847fffe3a11cp+19, -0x1.c8238cdf66826p-11, -0x1.869ffff17c1bbp+17},
                       {0x1.e847fffc78dadp+19, 0x1.e10cc1237498p-13, -0x1.869fffe365bdfp+17},
                       {0x1.e847fffd0bb42p+19, -0x1.597e7d58a6e22p-11, -0x1.869fffea5eeb8p+17},
                       {0x1.e847fff994785p+19, -0x1.f826a0e0d34a6p-12, -0x1.86a0000ce2eddp+17},
                       {0x1.e8480002ff9bdp+19, -0x1.15db050461948p-11, -0x1.869fffe6ef113p+17},
                       {0x1.e847fff90e67dp+19, -0x1.1621a4d779aa4p-11, -0x1.869fffffa75a3p+17},
                       {0x1.e848000022eb7p+19, 0x1.7e7d7d120bd19p-12, -0x1.86a0001e815c5p+17},
                       {0x1.e847fffa58a55p+19, 0x1.b033d400bd30cp-12, -0x1.869fffec82628p+17},
                       {0x1.e847fffa177b3p+19, -0x1.dedb4f6adb8cfp-13, -0x1.86a000156e068p+17},
                       {0x1.e847fffc946f9p+19, -0x1.aa30418f840d2p-11, -0x1.869ffff2b18a9p+17},
                       {0x1.e847fff8a54p+19, 0x1.7bd6fdb29c82cp-12, -0x1.86a0000836227p+17},
                       {0x1.e848000174bcep+19, -0x1.01eeb1ced381fp-10, -0x1.869fffff72a08p+17},
                       {0x1.e847fff9968ebp+19, 0x1.4593902ee53ccp-11, -0x1.869ffffea0b63p+17},
                       {0x1.e84800080c9c2p+19, 0x1.8361c8bbd32acp-13, -0x1.86a00000aceap+17},
                       {0x1.e840156e06841p+19, 0x1.47fffc946f9bfp-279, 0x1.30418f840d2c1p+171},
                       {0x1.9ffff2b18a941p-889, 0x1.47fff8a54003fp-279, 0x1.d6fdb29c82cc1p-132},
                       {0x1.a000083622741p-889, 0x1.48000174bcebfp-279, 0x1.eeb1ced381fc1p+258},
                       {0x1.9fffff72a0841p-889, 0x1.47fff9968eb3fp-279, 0x1.93902ee53ccc1p+70},
                       {0x1.9ffffea0b6341p-889, 0x1.4800080c9c23fp-279, 0x1.61c8bbd32acc1p-380},
                       {0x1.a00000acea041p-889, 0x1.47ffff0900dbfp-279, 0x1.7fe736638c8c1p-102},
                       {0x1.a0001deb03341p-889, 0x1.47fffe3e90dbfp-279, 0x1.feb62f1f9b6c1p-470},
                       {0x1.9fffe05574941p-889, 0x1.480003d73a63fp-279, 0x1.745133c3e24c1p+786},
                       {0x1.a00006f919e41p-889, 0x1.48000823d8cbfp-279, 0x1.57a9ec18a64c1p-552},
                       {0x1.9fffffda71741p-889, 0x1.47fff952ababfp-279, 0x1.8123dadfd58c1p-333},
                       {0x1.9fffee455ff41p-889, 0x1.480000a281a3fp-279, 0x1.3fddebcda05c1p+106},
                       {0x1.9fffe86357341p-889, 0x1.480007d38e7bfp-279, 0x1.69743a6c839c1p-203},
                       {0x1.9fffff18f3341p-889, 0x1.47fff82c4fc3fp-279, 0x1.1060360014cc1p-248},
                       {0x1.9ffffae6d1e41p-889, 0x1.47fff90f6e5bfp-279, 0x1.4e9ee83ff0ac1p-235},
                       {0x1.a0000f1ed9241p-889, 0x1.4800035132b3ep-279, -0x1.99fedfeec48c1p+760},
                       {0x1.9fffe20adc841p-889, 0x1.480002e4180bfp-279, 0x1.1955976e7a1c1p+135},
                       {0x1.9fffed690e141p-889, 0x1.47ffffb0904bfp-279, 0x1.6d820105bcac1p+77},
                       {0x1.9fffe6b0fb541p-889, 0x1.47fff99b108bfp-279, 0x1.fe0c00cd9c1c1p-638},
                       {0x1.9fffebbd7e441p-889, 0x1.47fff8bb1d83fp-279, 0x1.148c410c5dbc1p-45},
                       {0x1.9ffffbfa96041p-889, 0x1.48000294e4ca9p-279, -0x1.869ffff8a15c5p+17},
                       {0x1.e848000058638p+19, 0x1.56fcb9d0ed764p-12, -0x1.86a0001eef44p+17},
                       {0x1.e847fffa9ab21p+19, -0x1.954c90a825481p-12, -0x1.86a00015277f1p+17},
                       {0x1.e8480001b2d11p+19, -0x1.5a120f1000005p-11, -0x1.869fffe85746cp-447},
                       {0x1.e8480002abdb1p+19, -0x1.817c29096b261p-11, -0x1.869fffec8787bp+17}};
    expectOutcome(points, "heap_overflow_set_newell_planes", "numeric-range");
}

TEST(FullHullFuzz, TolerantMergeMustKeepEveryPointInside) {
    // Found while fixing the above (float32 input, coordinates 1e-39..6e19): the tolerant merge plus the
    // two-polygon vertex drop gave a valid-looking hull with 9 points outside by 3.7e19.
    const Cloud points{
        {0x1.11601p-111, 0x1.b7b7b6p-102, -0x1.b7b7b6p+56}, {0x1.c0c0cp+65, 0x1.c0c0cp+65, 0x1.09fc18p-119},
        {0x1.dcc0cp-119, 0x1.c0c0cp+65, 0x1.c0c0cp+65},     {0x1.cp+65, 0x1.2c0cp-130, 0x1.c0c0cp+65},
        {0x1.c02828p+65, 0x1.282828p-87, 0x1.282828p-87},   {0x1.282828p-87, 0x1.282828p-87, 0x1.282828p-87},
        {0x1.282828p-87, 0x1.282828p-87, 0x1.282828p-87},   {0x1.282828p-87, 0x1.282828p-87, 0x1.282828p-87},
        {0x1.282828p-87, 0x1.282828p-87, 0x1.282828p-87},   {0x1.282828p-87, 0x1.282828p-87, 0x1.282828p-87},
        {0x1.282828p-87, 0x1.282828p-87, 0x1.282828p-87},   {0x1.282828p-87, 0x1.282828p-87, 0x1.282828p-87},
        {0x1.28p-87, 0x1.2c0cp-130, 0x1.c0c0cp+65},         {0x1.c0c0cp+65, 0x1.c1fc08p+65, 0x1.18092p-119},
        {0x1.180818p-103, 0x1.c0e0cp+65, 0x1.c0c0cp+65},    {0x1.c0c0cp+65, 0x1.180818p-103, 0x1.181818p-111}};
    expectOutcome(points, "crash-a70ade61", kHull);
}

TEST(FullHullFuzz, BoxWithFarSpikeIsFlatAtItsScale) {
    // fuzz_gltf_load/gltf_body_sliver_hull_hole: a box plus one point 4.4e16 along x. The old merge tolerance
    // (16 eps * the largest coordinate, ~156 here) flattened faces of the 0.19-wide box and left a hole. The set is
    // 0.16 thick and 4.4e16 long, a relative thickness of 4e-18, below double precision: refused as flat.
    const Cloud points{{43980052794169584, 0, -0.078125},
                       {0.09375, 0, -0.078125},
                       {-0.09375, 0.25, -0.078125},
                       {-0.09375, 0, 0},
                       {0.09375, 0, 0},
                       {-0.09375, 0.25, 0},
                       {-0.09375, 0, 0.078125},
                       {0.09375, 0, 0.078125},
                       {-0.09375, 0.25, 0.078125}};
    expectOutcome(points, "gltf_body_sliver_hull_hole", "flat");
}

TEST(FullHullFuzz, RefusesCoordinatesOutOfRange) {
    const Cloud huge{{0, 0, 0}, {1e200, 0, 0}, {0, 1e200, 0}, {0, 0, 1e200}};
    const Result<ConvexHull> a = buildFullHull(huge);
    ASSERT_FALSE(a);
    EXPECT_EQ(a.error().code, "numeric-range");
    const Cloud tiny{{0, 0, 0}, {1e-300, 0, 0}, {0, 1e-300, 0}, {0, 0, 1e-300}};
    const Result<ConvexHull> b = buildFullHull(tiny);
    ASSERT_FALSE(b);
    EXPECT_EQ(b.error().code, "numeric-range");
    HullSettings settings;
    settings.mode = HullMode::Simplified;
    std::vector<Warning> warnings;
    const Result<ConvexHull> c = buildHull(tiny, settings, warnings);
    ASSERT_FALSE(c);
    EXPECT_EQ(c.error().code, "numeric-range");
    // Large but in range stays exact: a cube of side 1e100 far from nothing.
    const Cloud big{{0, 0, 0},         {1e100, 0, 0},     {0, 1e100, 0},     {0, 0, 1e100},
                    {1e100, 1e100, 0}, {1e100, 0, 1e100}, {0, 1e100, 1e100}, {1e100, 1e100, 1e100}};
    const Result<ConvexHull> d = buildFullHull(big);
    ASSERT_TRUE(d) << d.error().message();
    EXPECT_EQ(d->vertices.size(), 8u);
    EXPECT_EQ(d->faces.size(), 6u);
}

}  // namespace
}  // namespace proxycook
