// Seam points through the hull stage (buildFullHull): bodies meet exactly on the weight boundary and do not
// intersect; and the corpus measurement of coverage with and without seam points (printed for the issue-17 note).
// These live with the cook tests because they need skin, hull and mass together (test_cook links them all).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "hull/hull.h"
#include "hull/hull_intersect.h"
#include "io/scene.h"
#include "mass/coverage.h"
#include "mass/mass.h"
#include "skin/bones.h"
#include "skin/seams.h"
#include "support/test_env.h"

namespace proxycook {
namespace {

struct Skinned {
    std::vector<Vec3> positions;
    std::vector<uint32_t> indices;
    std::vector<uint32_t> joints;
    std::vector<double> weights;

    void add(Vec3 p, double w0, double w1) {
        positions.push_back(p);
        joints.insert(joints.end(), {0, 1, 0, 0});
        weights.insert(weights.end(), {w0, w1, 0, 0});
    }
    SkinnedMeshView view() const { return {positions, indices, 4, joints, weights}; }
};

// A prism of square (or n-gon) rings at the given z with closed caps; ring r's vertices get weights (w0[r], 1 - w0[r]).
Skinned stackedPrism(const std::vector<double>& z, const std::vector<double>& w0, int sides) {
    Skinned mesh;
    for (size_t r = 0; r < z.size(); ++r)
        for (int j = 0; j < sides; ++j) {
            const double phi = 2 * std::numbers::pi * (j + 0.5) / sides;
            mesh.add({std::cos(phi), std::sin(phi), z[r]}, w0[r], 1 - w0[r]);
        }
    const auto at = [&](size_t r, int j) {
        return static_cast<uint32_t>(r * static_cast<size_t>(sides) + (j % sides));
    };
    for (size_t r = 0; r + 1 < z.size(); ++r)
        for (int j = 0; j < sides; ++j) {
            mesh.indices.insert(mesh.indices.end(), {at(r, j), at(r, j + 1), at(r + 1, j + 1)});
            mesh.indices.insert(mesh.indices.end(), {at(r, j), at(r + 1, j + 1), at(r + 1, j)});
        }
    for (int j = 1; j + 1 < sides; ++j) {
        mesh.indices.insert(mesh.indices.end(), {at(0, 0), at(0, j + 1), at(0, j)});
        mesh.indices.insert(mesh.indices.end(), {at(z.size() - 1, 0), at(z.size() - 1, j), at(z.size() - 1, j + 1)});
    }
    return mesh;
}

// Per bone: its dominant vertices plus (optionally) its seam points, all in mesh space (identity bind frames).
std::vector<std::vector<Vec3>> bonePoints(const Skinned& mesh, bool with_seams) {
    const JointGrouping grouping = JointGrouping::identity(2);
    auto owners = assignVertexOwners(mesh.view(), grouping, AssignMode::Dominant, 0.5);
    EXPECT_TRUE(owners);
    std::vector<std::vector<Vec3>> points(2);
    for (size_t v = 0; v < mesh.positions.size(); ++v)
        for (int o : owners->of(v))
            points[static_cast<size_t>(o)].push_back(mesh.positions[v]);
    if (with_seams) {
        auto seams = computeSeamPoints(mesh.view(), *owners, grouping);
        EXPECT_TRUE(seams);
        for (size_t o = 0; o < 2; ++o)
            points[o].insert(points[o].end(), seams->points[o].begin(), seams->points[o].end());
    }
    return points;
}

double minZ(const ConvexHull& hull) {
    double z = HUGE_VAL;
    for (const Vec3& v : hull.vertices)
        z = std::min(z, v.z);
    return z;
}
double maxZ(const ConvexHull& hull) {
    double z = -HUGE_VAL;
    for (const Vec3& v : hull.vertices)
        z = std::max(z, v.z);
    return z;
}

std::vector<CoverageBody> asBodies(const std::vector<ConvexHull>& hulls) {
    std::vector<CoverageBody> bodies;
    for (const ConvexHull& h : hulls)
        bodies.push_back({h.planes, {}});
    return bodies;
}

TEST(SeamHullsTest, TwoBoxesWithASharedSeamGiveHullsThatTouchAndDoNotIntersect) {
    // Two stacked boxes, rings at z = 0, 1, 2; the middle ring is 0.6 / 0.4, so the equal-weight point on every
    // edge from z = 1 to z = 2 is t = 0.2 / 1.2: the seam plane z = 7/6.
    const Skinned mesh = stackedPrism({0, 1, 2}, {1, 0.6, 0}, 4);
    const auto plain = bonePoints(mesh, false);
    EXPECT_FALSE(buildFullHull(plain[1]));  // bone 1 has only its four coplanar top corners: no body today

    const auto points = bonePoints(mesh, true);
    auto a = buildFullHull(points[0]);
    auto b = buildFullHull(points[1]);
    ASSERT_TRUE(a) << a.error().message();
    ASSERT_TRUE(b) << b.error().message();
    EXPECT_NEAR(maxZ(*a), 7.0 / 6, 1e-15);
    EXPECT_NEAR(minZ(*b), 7.0 / 6, 1e-15);
    // Touching (shared face) but no penetration.
    const double separation = hullSeparation(*a, *b);
    EXPECT_LE(std::fabs(separation), 1e-12) << separation;
    auto mass_a = computeHullMass(*a, 1), mass_b = computeHullMass(*b, 1);
    ASSERT_TRUE(mass_a && mass_b);
    auto mesh_mass = computeMeshMass(mesh.positions, mesh.indices, 1);
    ASSERT_TRUE(mesh_mass);
    EXPECT_NEAR(mass_a->volume + mass_b->volume, mesh_mass->volume, 1e-12);

    // The union covers the whole mesh and nothing is covered twice.
    const CoverageResult r = measureCoverage(mesh.positions, mesh.indices, asBodies({*a, *b}));
    ASSERT_EQ(r.status, CoverageStatus::Measured);
    EXPECT_EQ(r.covered, r.samples);
    EXPECT_EQ(r.overlapped, 0u);
}

TEST(SeamHullsTest, CylinderHullsMeetAtTheEqualWeightPlane) {
    // Weights linear in z (w1 = z / 3): the equal-weight plane is z = 1.5; rings at uneven heights.
    const std::vector<double> z{0, 0.5, 1.2, 2.1, 3};
    std::vector<double> w0;
    for (double h : z)
        w0.push_back(1 - h / 3);
    // 6 sides: with 5, 8 or 16 the hull stage wrongly calls bone 0's points flat (see the disabled test below).
    const Skinned mesh = stackedPrism(z, w0, 6);
    const auto points = bonePoints(mesh, true);
    auto a = buildFullHull(points[0]);
    auto b = buildFullHull(points[1]);
    ASSERT_TRUE(a) << a.error().message();
    ASSERT_TRUE(b) << b.error().message();
    EXPECT_NEAR(maxZ(*a), 1.5, 1e-14);
    EXPECT_NEAR(minZ(*b), 1.5, 1e-14);
    EXPECT_LE(std::fabs(hullSeparation(*a, *b)), 1e-12);

    const auto plain = bonePoints(mesh, false);
    auto pa = buildFullHull(plain[0]);
    auto pb = buildFullHull(plain[1]);
    ASSERT_TRUE(pa && pb);
    const CoverageResult before = measureCoverage(mesh.positions, mesh.indices, asBodies({*pa, *pb}));
    const CoverageResult after = measureCoverage(mesh.positions, mesh.indices, asBodies({*a, *b}));
    // Without seams the band 1.2 < z < 2.1 (0.9 of 3) is uncovered.
    EXPECT_NEAR(before.covered_fraction, 1 - 0.9 / 3, 3 * before.covered_half_width + 1e-3);
    EXPECT_EQ(after.covered, after.samples);
    EXPECT_EQ(after.overlapped, 0u);
}

// A 16-gon prism plus one point on each top edge (points seam cuts produce, up to rounding): the tolerant
// extraction once merged it to fewer than four polygons and the hull was refused as flat; the exact facets decide.
TEST(SeamHullsTest, FullHullOfAPrismWithPointsOnItsTopEdges) {
    const int sides = 16;
    std::vector<Vec3> points;
    for (double z : {0.0, 0.5})
        for (int j = 0; j < sides; ++j) {
            const double phi = 2 * std::numbers::pi * (j + 0.5) / sides;
            points.push_back({std::cos(phi), std::sin(phi), z});
        }
    for (int j = 0; j < sides; ++j) {
        Vec3 p =
            points[static_cast<size_t>(sides + j)] * 0.5 + points[static_cast<size_t>(sides + (j + 1) % sides)] * 0.5;
        p.z = 0.5;
        points.push_back(p);
    }
    auto hull = buildFullHull(points);
    ASSERT_TRUE(hull) << hull.error().message();
    EXPECT_EQ(hull->faces.size(), static_cast<size_t>(sides + 2));
}

// ---- corpus measurement (printed; asserts only that seams never lose coverage) ----

struct Measured {
    CoverageResult coverage;
    double hull_volume = 0;
    int bodies = 0;
    double seam_ms = 0;      // gathering the points (and computing seams)
    double coverage_ms = 0;  // measureCoverage alone
};

// Bodies of `partition` (optionally with seam points of every skinned primitive, cut between final bodies),
// their full hulls mapped to mesh space, and the coverage of `surface` by them.
// Points snapped to a grid of `quantum` (model units): what a hull stage that welds near-coincident points and
// flattens near-coplanar ones would see. Used only to estimate what coverage a robust hull would give.
std::vector<Vec3> snapped(const std::vector<Vec3>& points, double quantum) {
    std::vector<Vec3> result;
    for (const Vec3& p : points)
        result.push_back({std::round(p.x / quantum) * quantum, std::round(p.y / quantum) * quantum,
                          std::round(p.z / quantum) * quantum});
    return result;
}

Measured measure(const Scene& scene, const Partition& partition, bool with_seams, const std::vector<Vec3>& surface,
                 const std::vector<uint32_t>& triangles, bool snap_retry = false,
                 const PartitionSettings& settings = {}) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::vector<Vec3>> points;
    for (const BonePoints& body : partition.bodies)
        points.push_back(body.points);
    if (with_seams) {
        for (size_t n = 0; n < scene.nodes.size(); ++n) {
            const SceneNode& node = scene.nodes[n];
            if (node.mesh < 0 || node.skin < 0 || node.collision_geometry) continue;
            const SceneSkin& skin = scene.skins[static_cast<size_t>(node.skin)];
            JointGrouping grouping;
            grouping.owner_count = static_cast<int>(partition.bodies.size());
            grouping.owner_of_joint.assign(skin.joints.size(), -1);
            for (size_t j = 0; j < skin.joints.size(); ++j)
                for (size_t b = 0; b < partition.bodies.size(); ++b) {
                    const BonePoints& body = partition.bodies[b];
                    if (body.node == skin.joints[j] || std::find(body.merged_nodes.begin(), body.merged_nodes.end(),
                                                                 skin.joints[j]) != body.merged_nodes.end())
                        grouping.owner_of_joint[j] = static_cast<int>(b);
                }
            for (const ScenePrimitive& primitive : scene.meshes[static_cast<size_t>(node.mesh)].primitives) {
                const SkinnedMeshView view{primitive.positions, primitive.indices, primitive.influences_per_vertex,
                                           primitive.joints, primitive.weights};
                auto owners = assignVertexOwners(view, grouping, settings.assign, settings.weight_threshold);
                EXPECT_TRUE(owners);
                if (!owners) continue;
                auto seams = computeSeamPoints(view, *owners, grouping);
                EXPECT_TRUE(seams);
                if (!seams) continue;
                for (size_t b = 0; b < partition.bodies.size(); ++b)
                    for (const Vec3& p : seams->points[b])
                        points[b].push_back(transformPoint(partition.bodies[b].inverse_bind, p));
            }
        }
    }
    Measured result;
    result.seam_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::vector<CoverageBody> bodies;
    for (size_t b = 0; b < partition.bodies.size(); ++b) {
        auto hull = buildFullHull(points[b]);
        if (!hull && snap_retry) {
            Aabb box;
            for (const Vec3& p : points[b])
                box.add(p);
            for (int bits : {24, 20, 16, 12}) {
                hull = buildFullHull(snapped(points[b], box.diagonal() * std::ldexp(1.0, -bits)));
                if (hull) {
                    std::printf("  body %zu '%s': hull after snapping to diagonal / 2^%d\n", b,
                                partition.bodies[b].name.c_str(), bits);
                    break;
                }
            }
        }
        if (!hull) {
            // Closest distinct pair relative to the diagonal: near-coincident points are what the hull trips on.
            Aabb box;
            for (const Vec3& p : points[b])
                box.add(p);
            double closest = HUGE_VAL;
            size_t pair_i = 0, pair_j = 0;
            for (size_t i = 0; i < points[b].size(); ++i)
                for (size_t j = i + 1; j < points[b].size(); ++j) {
                    const double d = length(points[b][i] - points[b][j]);
                    if (d > 0 && d < closest) {
                        closest = d;
                        pair_i = i;
                        pair_j = j;
                    }
                }
            std::printf("  body %zu '%s' (%zu points%s, closest distinct pair %.2g x diagonal): no hull: %s\n", b,
                        partition.bodies[b].name.c_str(), points[b].size(), with_seams ? ", with seams" : "",
                        closest / box.diagonal(), hull.error().message().c_str());
            std::printf("    closest pair: points %zu and %zu (the body's own points are the first %zu)\n", pair_i,
                        pair_j, partition.bodies[b].points.size());
            continue;
        }
        Mat4 bind;
        if (!invertAffine(partition.bodies[b].inverse_bind, bind)) continue;
        const ConvexHull mesh_hull = transformHull(*hull, bind);
        auto mass = computeHullMass(mesh_hull, 1);
        if (mass) result.hull_volume += mass->volume;
        bodies.push_back({mesh_hull.planes, hullBounds(mesh_hull)});
        ++result.bodies;
    }
    const auto coverage_start = std::chrono::steady_clock::now();
    result.coverage = measureCoverage(surface, triangles, bodies);
    result.coverage_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - coverage_start).count();
    return result;
}

TEST(SeamHullsTest, CorpusCoverageWithAndWithoutSeamPoints) {
    PROXYCOOK_REQUIRE_CORPUS();
    const std::vector<std::string> files{"CesiumMan/glTF/CesiumMan.gltf", "Fox/glTF/Fox.gltf",
                                         "RiggedFigure/glTF/RiggedFigure.gltf", "RiggedSimple/glTF/RiggedSimple.gltf",
                                         "Xbot/Xbot.glb"};
    for (const std::string& name : files) {
        const std::filesystem::path path = test::corpusDir() / name;
        if (!std::filesystem::exists(path)) continue;
        auto scene = loadScene(path.string());
        ASSERT_TRUE(scene) << scene.error().message();
        auto partition = partitionBones(*scene, PartitionSettings{});
        ASSERT_TRUE(partition) << partition.error().message();
        // The character's surface: every skinned primitive, in mesh space.
        std::vector<Vec3> surface;
        std::vector<uint32_t> triangles;
        for (const SceneNode& node : scene->nodes) {
            if (node.mesh < 0 || node.skin < 0 || node.collision_geometry) continue;
            for (const ScenePrimitive& primitive : scene->meshes[static_cast<size_t>(node.mesh)].primitives) {
                const uint32_t base = static_cast<uint32_t>(surface.size());
                surface.insert(surface.end(), primitive.positions.begin(), primitive.positions.end());
                for (uint32_t i : primitive.indices)
                    triangles.push_back(base + i);
            }
        }
        auto mesh_mass = computeMeshMass(surface, triangles, 1);
        const double mesh_volume = mesh_mass ? mesh_mass->volume : 0;
        const auto t0 = std::chrono::steady_clock::now();
        const Measured before = measure(*scene, *partition, false, surface, triangles);
        const auto t1 = std::chrono::steady_clock::now();
        const Measured after = measure(*scene, *partition, true, surface, triangles);
        const auto t2 = std::chrono::steady_clock::now();
        const Measured retried = measure(*scene, *partition, true, surface, triangles, true);
        const Measured retried_plain = measure(*scene, *partition, false, surface, triangles, true);
        std::printf("%-40s with failed hulls retried on snapped points: covered %.4f, with seams %.4f (overlap %.4f)\n",
                    name.c_str(), retried_plain.coverage.covered_fraction, retried.coverage.covered_fraction,
                    retried.coverage.overlap_fraction);
        std::printf(
            "%-40s %s bodies %d  covered %.4f -> %.4f (±%.4f)  overlap %.4f -> %.4f  hull/mesh volume %.3f -> "
            "%.3f  ms %.0f -> %.0f\n",
            name.c_str(), coverageStatusName(after.coverage.status), after.bodies, before.coverage.covered_fraction,
            after.coverage.covered_fraction, after.coverage.covered_half_width, before.coverage.overlap_fraction,
            after.coverage.overlap_fraction, mesh_volume > 0 ? before.hull_volume / mesh_volume : 0,
            mesh_volume > 0 ? after.hull_volume / mesh_volume : 0,
            std::chrono::duration<double, std::milli>(t1 - t0).count(),
            std::chrono::duration<double, std::milli>(t2 - t1).count());
        PartitionSettings threshold;
        threshold.assign = AssignMode::Threshold;
        auto threshold_partition = partitionBones(*scene, threshold);
        ASSERT_TRUE(threshold_partition);
        const Measured t_before = measure(*scene, *threshold_partition, false, surface, triangles, false, threshold);
        const Measured t_after = measure(*scene, *threshold_partition, true, surface, triangles, false, threshold);
        std::printf(
            "%-40s coverage %.0f ms (%zu triangles, %zu draws); seams %.1f ms; threshold 0.5: covered %.4f -> %.4f, "
            "overlap %.4f -> %.4f\n",
            name.c_str(), after.coverage_ms, triangles.size() / 3, after.coverage.attempts, after.seam_ms,
            t_before.coverage.covered_fraction, t_after.coverage.covered_fraction, t_before.coverage.overlap_fraction,
            t_after.coverage.overlap_fraction);
        if (after.coverage.status != CoverageStatus::Measured) continue;
        EXPECT_GE(after.coverage.covered_fraction,
                  before.coverage.covered_fraction - 3 * after.coverage.covered_half_width)
            << name;
    }
}

}  // namespace
}  // namespace proxycook
