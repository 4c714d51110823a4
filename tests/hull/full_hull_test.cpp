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

#include "hull/hull.h"
#include "hull/predicates.h"

namespace proxycook {
namespace {

using Cloud = std::vector<Vec3>;

bool lessXyz(Vec3 a, Vec3 b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z < b.z;
}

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

double sizeOf(const Cloud& points) {
    Aabb box;
    for (const Vec3& p : points)
        box.add(p);
    return box.diagonal();
}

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
    expectError({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, "degenerate");  // 4 coplanar
    Cloud line;
    // Exactly collinear (binary fractions). (0.1 i, 0.2 i, 3 - 0.3 i) would not be: it is only exactly coplanar.
    for (int i = 0; i < 50; ++i)
        line.push_back({i * 0.5, i * 1.0, 3 - i * 0.25});
    expectError(line, "degenerate");
    const Result<ConvexHull> r = buildFullHull(line);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().what.find("collinear"), std::string::npos) << r.error().what;
    // A plane far from the origin, in general position inside it (exactly coplanar: z = 0 for all).
    std::mt19937 rng(0x1ee7c0de);
    Cloud plane = slab(1000, rng, 0);
    expectError(translated(plane, {1e7, -1e7, 0}), "degenerate");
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
    cases.push_back({"slab 1e-9", slab(3000, rng, 1e-9)});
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
            EXPECT_TRUE(r.error().code == "degenerate" || r.error().code == "too-few-points") << r.error().message();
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

}  // namespace
}  // namespace proxycook
