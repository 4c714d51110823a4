// measureCoverage / MeshInsideTest against closed forms: half-boxes tiling a cube, a cube inside a sphere mesh,
// overlapping bodies, degenerate ray hits through edges and vertices, nested closed parts, open meshes, determinism.
#include "mass/coverage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "mass/mass.h"

namespace proxycook {
namespace {

struct Mesh {
    std::vector<Vec3> vertices;
    std::vector<uint32_t> triangles;
};

// Axis-aligned box, 8 corners, 12 triangles counter-clockwise from outside.
void addBox(Mesh& mesh, Vec3 lo, Vec3 hi) {
    const uint32_t base = static_cast<uint32_t>(mesh.vertices.size());
    for (int i = 0; i < 8; ++i)
        mesh.vertices.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
    const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
        mesh.triangles.insert(mesh.triangles.end(), {base + f[0], base + f[1], base + f[2]});
        mesh.triangles.insert(mesh.triangles.end(), {base + f[0], base + f[2], base + f[3]});
    }
}

CoverageBody boxBody(Vec3 lo, Vec3 hi) {
    return CoverageBody{{{{1, 0, 0}, -hi.x},
                         {{-1, 0, 0}, lo.x},
                         {{0, 1, 0}, -hi.y},
                         {{0, -1, 0}, lo.y},
                         {{0, 0, 1}, -hi.z},
                         {{0, 0, -1}, lo.z}},
                        {}};
}

// UV sphere of radius r about the origin: `rings` latitude bands, `segments` longitude steps, closed with poles.
Mesh uvSphere(double r, int rings, int segments) {
    Mesh mesh;
    mesh.vertices.push_back({0, 0, -r});
    for (int i = 1; i < rings; ++i) {
        const double theta = std::numbers::pi * i / rings;
        for (int j = 0; j < segments; ++j) {
            const double phi = 2 * std::numbers::pi * j / segments;
            mesh.vertices.push_back(
                {r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi), -r * std::cos(theta)});
        }
    }
    mesh.vertices.push_back({0, 0, r});
    const auto ring = [&](int i, int j) {
        return static_cast<uint32_t>(1 + (i - 1) * segments + ((j % segments) + segments) % segments);
    };
    const uint32_t top = static_cast<uint32_t>(mesh.vertices.size() - 1);
    for (int j = 0; j < segments; ++j) {
        mesh.triangles.insert(mesh.triangles.end(), {0, ring(1, j + 1), ring(1, j)});
        for (int i = 1; i + 1 < rings; ++i) {
            mesh.triangles.insert(mesh.triangles.end(), {ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
            mesh.triangles.insert(mesh.triangles.end(), {ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
        }
        mesh.triangles.insert(mesh.triangles.end(), {ring(rings - 1, j), ring(rings - 1, j + 1), top});
    }
    return mesh;
}

TEST(CoverageTest, CubeTiledByTwoHalfBoxesIsFullyCoveredWithoutOverlap) {
    Mesh cube;
    addBox(cube, {0, 0, 0}, {1, 1, 1});
    const std::vector<CoverageBody> bodies{boxBody({0, 0, 0}, {0.5, 1, 1}), boxBody({0.5, 0, 0}, {1, 1, 1})};
    const CoverageResult r = measureCoverage(cube.vertices, cube.triangles, bodies);
    ASSERT_EQ(r.status, CoverageStatus::Measured);
    EXPECT_EQ(r.samples, 40000u);
    EXPECT_EQ(r.attempts, r.samples);  // a box fills its own bounding box: every draw is inside
    EXPECT_EQ(r.covered, r.samples);
    EXPECT_EQ(r.overlapped, 0u);
    EXPECT_EQ(r.covered_fraction, 1.0);
    EXPECT_TRUE(r.uncovered_points.empty());
}

TEST(CoverageTest, OneHalfBoxCoversHalfAndOverlapIsMeasured) {
    Mesh cube;
    addBox(cube, {0, 0, 0}, {1, 1, 1});
    const std::vector<CoverageBody> half{boxBody({0, 0, 0}, {0.5, 1, 1})};
    const CoverageResult r = measureCoverage(cube.vertices, cube.triangles, half);
    ASSERT_EQ(r.status, CoverageStatus::Measured);
    EXPECT_NEAR(r.covered_fraction, 0.5, 3 * r.covered_half_width);
    EXPECT_LT(r.covered_half_width, 0.005);  // the documented precision at the worst case p = 1/2
    EXPECT_EQ(r.uncovered_points.size(), r.samples - r.covered);
    for (const Vec3& p : r.uncovered_points)
        EXPECT_GE(p.x, 0.5);

    const std::vector<CoverageBody> overlapping{boxBody({0, 0, 0}, {0.75, 1, 1}), boxBody({0.25, 0, 0}, {1, 1, 1})};
    const CoverageResult o = measureCoverage(cube.vertices, cube.triangles, overlapping);
    EXPECT_EQ(o.covered, o.samples);
    EXPECT_NEAR(o.overlap_fraction, 0.5, 0.015);
}

TEST(CoverageTest, StagedSamplingStopsWhenBothHalfWidthsAreWithinTheirTargets) {
    Mesh cube;
    addBox(cube, {0, 0, 0}, {1, 1, 1});
    // Covered 0.9 and overlap 0.2: the overlap's ±1% needs about 1.96^2 0.16 / 1e-4 = 6,150 samples, the covered
    // fraction's ±0.5% about 13,800, so the sampler runs past its first 4,000 and stops between them and 40,000.
    const std::vector<CoverageBody> bodies{boxBody({0, 0, 0}, {0.5, 1, 1}), boxBody({0.3, 0, 0}, {0.9, 1, 1})};
    CoverageSettings settings;
    settings.target_half_width = 0.005;
    settings.overlap_target_half_width = 0.01;
    const CoverageResult r = measureCoverage(cube.vertices, cube.triangles, bodies, settings);
    ASSERT_EQ(r.status, CoverageStatus::Measured);
    EXPECT_GT(r.samples, 4000u);
    EXPECT_LT(r.samples, 40000u);
    EXPECT_EQ(r.samples % 1000, 0u);
    EXPECT_LE(r.covered_half_width, 0.005);
    EXPECT_LE(r.overlap_half_width, 0.01);
    EXPECT_NEAR(r.covered_fraction, 0.9, 3 * r.covered_half_width);
    EXPECT_NEAR(r.overlap_fraction, 0.2, 3 * r.overlap_half_width);
    // Stopping where it does is part of the sample: the same settings give the same count.
    EXPECT_EQ(measureCoverage(cube.vertices, cube.triangles, bodies, settings).samples, r.samples);

    // Everything covered: the first stage suffices, and the Wilson half-width is z^2 / (2 (n + z^2)), not 0.
    const std::vector<CoverageBody> whole{boxBody({0, 0, 0}, {1, 1, 1})};
    const CoverageResult all = measureCoverage(cube.vertices, cube.triangles, whole, settings);
    EXPECT_EQ(all.samples, 4000u);
    const double z2 = 1.96 * 1.96;
    EXPECT_NEAR(all.covered_half_width, z2 / (2 * (4000 + z2)), 1e-12);
    EXPECT_NEAR(all.overlap_half_width, z2 / (2 * (4000 + z2)), 1e-12);  // none overlapped: the same width
}

TEST(CoverageTest, SphereMeshByItsInscribedCubeMatchesTheClosedForm) {
    const Mesh sphere = uvSphere(2.0, 48, 96);
    // The mesh is convex: its in-radius is the smallest face-plane distance from the centre, and the cube inscribed
    // in that ball lies inside the mesh. Expected coverage = cube volume / mesh volume (exact mesh volume).
    double inradius = HUGE_VAL;
    for (size_t t = 0; t < sphere.triangles.size(); t += 3) {
        const Vec3 a = sphere.vertices[sphere.triangles[t]], b = sphere.vertices[sphere.triangles[t + 1]],
                   c = sphere.vertices[sphere.triangles[t + 2]];
        const Vec3 n = cross(b - a, c - a);
        inradius = std::min(inradius, dot(n, a) / length(n));
    }
    const double h = inradius / std::sqrt(3.0);
    auto mass = computeMeshMass(sphere.vertices, sphere.triangles, 1.0);
    ASSERT_TRUE(mass) << mass.error().message();
    const double expected = std::pow(2 * h, 3) / mass->volume;
    // About (2/sqrt 3)^3 / (4 pi / 3) = 2 / (sqrt(3) pi) = 0.3676 for a true sphere.
    EXPECT_NEAR(expected, 2 / (std::sqrt(3.0) * std::numbers::pi), 0.01);
    const std::vector<CoverageBody> cube{boxBody({-h, -h, -h}, {h, h, h})};
    const CoverageResult r = measureCoverage(sphere.vertices, sphere.triangles, cube);
    ASSERT_EQ(r.status, CoverageStatus::Measured);
    EXPECT_EQ(r.samples, 40000u);
    // Draws come from the candidate voxels (a union of equal boxes holding the interior, inside the bounding
    // box): the fraction of draws inside estimates mesh volume / their volume, and it beats the bounding box's.
    const MeshInsideTest inside(sphere.vertices, sphere.triangles);
    const std::vector<Aabb> voxels = inside.candidateVoxels();
    ASSERT_FALSE(voxels.empty());
    const Vec3 e = voxels[0].extent();
    const double drawn_volume = static_cast<double>(voxels.size()) * e.x * e.y * e.z;
    EXPECT_LT(drawn_volume, 64.0);
    EXPECT_GE(drawn_volume, mass->volume);
    EXPECT_NEAR(static_cast<double>(r.samples) / static_cast<double>(r.attempts), mass->volume / drawn_volume, 0.01);
    EXPECT_NEAR(r.covered_fraction, expected, 3 * r.covered_half_width);
    EXPECT_EQ(r.overlapped, 0u);
}

TEST(CoverageTest, RayThroughEdgesAndVerticesCountsEachCrossingOnce) {
    // Sample points whose +x ray passes exactly through the box's triangle diagonals, edges and corners.
    Mesh cube;
    addBox(cube, {0, 0, 0}, {1, 1, 1});
    const MeshInsideTest test(cube.vertices, cube.triangles);
    const double values[] = {-0.5, 0, 0.25, 0.5, 0.75, 1, 1.5};
    for (double x : values)
        for (double y : values)
            for (double z : values) {
                const bool strictly_inside = x > 0 && x < 1 && y > 0 && y < 1 && z > 0 && z < 1;
                const bool strictly_outside = x < 0 || x > 1 || y < 0 || y > 1 || z < 0 || z > 1;
                const int w = test.winding({x, y, z});
                EXPECT_TRUE(w == 0 || w == 1) << x << " " << y << " " << z << " winding " << w;
                if (strictly_inside) {
                    EXPECT_EQ(w, 1) << x << " " << y << " " << z;
                }
                if (strictly_outside) {
                    EXPECT_EQ(w, 0) << x << " " << y << " " << z;
                }
            }
}

TEST(CoverageTest, RaysThroughSphereVerticesAndPolesAreExact) {
    // Rays along the sphere's equator plane and through its poles' longitude meet vertices and edges exactly.
    const Mesh sphere = uvSphere(1.0, 8, 8);
    const MeshInsideTest test(sphere.vertices, sphere.triangles);
    for (const Vec3& v : sphere.vertices) {
        EXPECT_EQ(test.winding(v * 0.5), 1) << v.x << " " << v.y << " " << v.z;
        EXPECT_EQ(test.winding(v * 2.0), 0);
        EXPECT_EQ(test.winding({-3, v.y * 0.999, v.z * 0.999}), 0);  // the ray passes through the whole mesh
    }
}

TEST(CoverageTest, NestedClosedPartsCountAsInside) {
    // A closed part inside another (an eyeball in a head): parity would call the inner one outside; the winding
    // number says 2, which is inside.
    Mesh mesh;
    addBox(mesh, {0, 0, 0}, {4, 4, 4});
    addBox(mesh, {1, 1, 1}, {2, 2, 2});
    const MeshInsideTest test(mesh.vertices, mesh.triangles);
    EXPECT_EQ(test.winding({1.5, 1.5, 1.5}), 2);
    EXPECT_EQ(test.winding({3, 3, 3}), 1);
    EXPECT_EQ(test.winding({5, 1.5, 1.5}), 0);
    const std::vector<CoverageBody> outer{boxBody({0, 0, 0}, {4, 4, 4})};
    const CoverageResult r = measureCoverage(mesh.vertices, mesh.triangles, outer);
    EXPECT_EQ(r.covered, r.samples);
    EXPECT_EQ(r.attempts, r.samples);
}

TEST(CoverageTest, OpenMeshCannotBeMeasured) {
    Mesh cube;
    addBox(cube, {0, 0, 0}, {1, 1, 1});
    cube.triangles.resize(cube.triangles.size() - 3);  // drop one triangle: three boundary edges
    const std::vector<CoverageBody> bodies{boxBody({0, 0, 0}, {1, 1, 1})};
    const CoverageResult r = measureCoverage(cube.vertices, cube.triangles, bodies);
    EXPECT_EQ(r.status, CoverageStatus::OpenMesh);
    EXPECT_STREQ(coverageStatusName(r.status), "open-mesh");
    EXPECT_EQ(r.boundary_edges, 3u);
    EXPECT_EQ(r.samples, 0u);
    EXPECT_EQ(r.covered_fraction, 0.0);

    const CoverageResult empty = measureCoverage({}, {}, bodies);
    EXPECT_EQ(empty.status, CoverageStatus::EmptyInterior);
}

TEST(CoverageTest, SameInputGivesTheSameSamplesAndASeedChangesThem) {
    const Mesh sphere = uvSphere(1.0, 16, 32);
    const std::vector<CoverageBody> bodies{boxBody({-0.5, -1, -1}, {0.2, 1, 1}), boxBody({0, -0.3, -1}, {1, 1, 1})};
    CoverageSettings settings;
    settings.samples = 5000;
    const CoverageResult a = measureCoverage(sphere.vertices, sphere.triangles, bodies, settings);
    const CoverageResult b = measureCoverage(sphere.vertices, sphere.triangles, bodies, settings);
    EXPECT_EQ(a.attempts, b.attempts);
    EXPECT_EQ(a.covered, b.covered);
    EXPECT_EQ(a.overlapped, b.overlapped);
    EXPECT_EQ(a.uncovered_points, b.uncovered_points);
    EXPECT_GT(a.overlapped, 0u);
    // The overload taking the caller's topology analysis measures the same.
    const CoverageResult t = measureCoverage(analyzeMeshTopology(sphere.vertices, sphere.triangles), bodies, settings);
    EXPECT_EQ(t.covered, a.covered);
    EXPECT_EQ(t.uncovered_points, a.uncovered_points);
    settings.seed = 7;
    const CoverageResult c = measureCoverage(sphere.vertices, sphere.triangles, bodies, settings);
    EXPECT_NE(a.uncovered_points, c.uncovered_points);
    EXPECT_NEAR(a.covered_fraction, c.covered_fraction, 3 * (a.covered_half_width + c.covered_half_width));
}

TEST(CoverageTest, SplitVerticesAreWeldedBeforeTheClosedCheck) {
    // Box.gltf style: 24 vertices (4 per face), closed only after welding by position.
    Mesh split;
    Mesh cube;
    addBox(cube, {0, 0, 0}, {1, 1, 1});
    for (uint32_t index : cube.triangles) {
        split.triangles.push_back(static_cast<uint32_t>(split.vertices.size()));
        split.vertices.push_back(cube.vertices[index]);
    }
    const std::vector<CoverageBody> bodies{boxBody({0, 0, 0}, {1, 1, 0.25})};
    const CoverageResult r = measureCoverage(split.vertices, split.triangles, bodies);
    ASSERT_EQ(r.status, CoverageStatus::Measured);
    EXPECT_NEAR(r.covered_fraction, 0.25, 3 * r.covered_half_width);
}

}  // namespace
}  // namespace proxycook
