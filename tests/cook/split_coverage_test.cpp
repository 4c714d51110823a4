// --assign split and the document-level coverage quality through cookScene: closed forms (a cylinder skinned
// linearly to two bones, a three-bone corner), coverage and overlap of the cooked bodies, determinism over --jobs,
// the proxy JSON round trip of quality.coverage, and every closed corpus character covered at >= 0.97.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "cook/cook.h"
#include "export/proxy.h"
#include "hull/hull.h"
#include "hull/hull_intersect.h"
#include "io/scene.h"
#include "skin/bones.h"
#include "support/test_env.h"

namespace proxycook {
namespace {

Mat4 translation(double x, double y, double z) {
    Mat4 m;
    m.at(0, 3) = x;
    m.at(1, 3) = y;
    m.at(2, 3) = z;
    return m;
}

int addNode(Scene& scene, const std::string& name, int parent, Mat4 local = {}, int mesh = -1, int skin = -1) {
    SceneNode node;
    node.name = name;
    node.parent = parent;
    node.local = local;
    node.mesh = mesh;
    node.skin = skin;
    scene.nodes.push_back(node);
    const int index = static_cast<int>(scene.nodes.size()) - 1;
    if (parent >= 0) scene.nodes[static_cast<size_t>(parent)].children.push_back(index);
    return index;
}

// A closed prism of `sides`-gon rings at heights z (radius 1) skinned to two joints: ring r has weights
// (1 - w1[r], w1[r]). Joint 0 "lower" at the origin, joint 1 "upper" at (0, 0, joint1_z) (its bind frame is the
// mesh shifted by -joint1_z, so the test sees the frame mapping).
Scene twoBonePrism(const std::vector<double>& z, const std::vector<double>& w1, int sides, double joint1_z) {
    Scene scene;
    scene.file = "prism.gltf";
    ScenePrimitive p;
    p.influences_per_vertex = 4;
    for (size_t r = 0; r < z.size(); ++r)
        for (int j = 0; j < sides; ++j) {
            const double phi = 2 * std::numbers::pi * (j + 0.5) / sides;
            p.positions.push_back({std::cos(phi), std::sin(phi), z[r]});
            p.joints.insert(p.joints.end(), {0, 1, 0, 0});
            p.weights.insert(p.weights.end(), {1 - w1[r], w1[r], 0, 0});
        }
    const auto at = [&](size_t r, int j) {
        return static_cast<uint32_t>(r * static_cast<size_t>(sides) + (j % sides));
    };
    for (size_t r = 0; r + 1 < z.size(); ++r)
        for (int j = 0; j < sides; ++j) {
            p.indices.insert(p.indices.end(), {at(r, j), at(r, j + 1), at(r + 1, j + 1)});
            p.indices.insert(p.indices.end(), {at(r, j), at(r + 1, j + 1), at(r + 1, j)});
        }
    for (int j = 1; j + 1 < sides; ++j) {
        p.indices.insert(p.indices.end(), {at(0, 0), at(0, j + 1), at(0, j)});
        p.indices.insert(p.indices.end(), {at(z.size() - 1, 0), at(z.size() - 1, j), at(z.size() - 1, j + 1)});
    }
    scene.meshes.push_back({"prism", {p}});
    const int lower = addNode(scene, "lower", -1);
    addNode(scene, "upper", lower, translation(0, 0, joint1_z));
    addNode(scene, "skinned", -1, {}, 0, 0);
    SceneSkin skin;
    skin.name = "skin";
    skin.joints = {0, 1};
    skin.inverse_bind_matrices = {Mat4{}, translation(0, 0, -joint1_z)};
    scene.skins.push_back(skin);
    return scene;
}

CookSettings splitSettings() {
    CookSettings settings;
    settings.partition.assign = AssignMode::Split;
    settings.jobs = 2;
    return settings;
}

ConvexHull meshSpaceHull(const ProxyBody& body) { return transformHull(body.shapes.at(0), body.bind_pose); }

double extremeZ(const ConvexHull& hull, bool want_max) {
    double z = want_max ? -HUGE_VAL : HUGE_VAL;
    for (const Vec3& v : hull.vertices)
        z = want_max ? std::max(z, v.z) : std::min(z, v.z);
    return z;
}

// Weights linear in z (w1 = z / 3): the equal-weight plane is z = 1.5, between rings 1.2 and 2.1.
const std::vector<double> kCylinderZ{0, 0.5, 1.2, 2.1, 3};
std::vector<double> linearWeights() {
    std::vector<double> w1;
    for (double h : kCylinderZ)
        w1.push_back(h / 3);
    return w1;
}

TEST(SplitAssignTest, CylinderSkinnedLinearlyToTwoBonesMeetsAtTheEqualWeightPlane) {
    const Scene scene = twoBonePrism(kCylinderZ, linearWeights(), 12, 1.5);
    auto split = cookScene(scene, splitSettings());
    ASSERT_TRUE(split) << split.error().message();
    ASSERT_EQ(split->bodies.size(), 2u);
    const ConvexHull lower = meshSpaceHull(split->bodies[0]), upper = meshSpaceHull(split->bodies[1]);
    EXPECT_NEAR(extremeZ(lower, true), 1.5, 1e-12);
    EXPECT_NEAR(extremeZ(upper, false), 1.5, 1e-12);
    EXPECT_NEAR(extremeZ(lower, false), 0, 1e-12);
    EXPECT_NEAR(extremeZ(upper, true), 3, 1e-12);
    // Touching along the plane, not penetrating.
    EXPECT_LE(std::fabs(hullSeparation(lower, upper)), 1e-12);
    const CoverageQuality& c = split->quality.coverage;
    ASSERT_EQ(c.status, "measured");
    EXPECT_EQ(c.covered_samples, c.samples);
    EXPECT_EQ(c.overlap_samples, 0);
    // Staged: the first 4,000 samples already pin covered within ±0.5% and overlap within ±1% (Wilson, 95%).
    EXPECT_GE(c.samples, 4000);
    EXPECT_LE(c.half_width, 0.005);
    EXPECT_LE(c.overlap_half_width, 0.01);
    EXPECT_GT(c.half_width, 0);  // Wilson: never 0, even when every sample is covered
    EXPECT_EQ(c.seed, "0x9e3779b97f4a7c15");

    // Dominant alone leaves the band 1.2 < z < 2.1 (0.9 of 3, less the prism's polygon factor, which cancels).
    CookSettings dominant = splitSettings();
    dominant.partition.assign = AssignMode::Dominant;
    auto before = cookScene(scene, dominant);
    ASSERT_TRUE(before) << before.error().message();
    const CoverageQuality& b = before->quality.coverage;
    ASSERT_EQ(b.status, "measured");
    EXPECT_NEAR(b.covered, 1 - 0.9 / 3, 3 * b.half_width + 1e-3);
    EXPECT_EQ(b.overlap_samples, 0);
    // Settings name the mode.
    bool found = false;
    for (const auto& [name, value] : split->settings)
        if (name == "assign") found = std::get<std::string>(value) == "split";
    EXPECT_TRUE(found);
}

TEST(SplitAssignTest, MinPointsIsJudgedOnVerticesBeforeSeams) {
    // The upper bone owns 4 vertices (one square ring) and gets 4 + 4 seam points: still merged at --min-points 8.
    const Scene scene = twoBonePrism({0, 1, 2}, {0, 0.25, 1}, 4, 1);
    auto cooked = cookScene(scene, splitSettings());
    ASSERT_TRUE(cooked) << cooked.error().message();
    ASSERT_EQ(cooked->bodies.size(), 1u);
    EXPECT_EQ(cooked->bodies[0].merged_nodes, std::vector<int>{1});
    EXPECT_EQ(cooked->quality.coverage.covered_samples, cooked->quality.coverage.samples);
    // With --min-points 4 it keeps its body, and the two meet at the seam: from z = 1 (0.75 / 0.25) to z = 2
    // (0 / 1), W0 = W1 where 0.75 - 0.75 t = 0.25 + 0.75 t, t = 1/3, z = 4/3.
    CookSettings four = splitSettings();
    four.partition.min_points = 4;
    auto kept = cookScene(scene, four);
    ASSERT_TRUE(kept) << kept.error().message();
    ASSERT_EQ(kept->bodies.size(), 2u);
    EXPECT_NEAR(extremeZ(meshSpaceHull(kept->bodies[0]), true), 4.0 / 3, 1e-12);
    EXPECT_NEAR(extremeZ(meshSpaceHull(kept->bodies[1]), false), 4.0 / 3, 1e-12);
}

TEST(SplitAssignTest, ThreeBoneCornerGetsTheTriplePointInAllThree) {
    // A tetrahedron: corners 0, 1, 2 dominated by joints A, B, C (0.6 / 0.2 / 0.2 in turn), corner 3 by A alone.
    Scene scene;
    scene.file = "corner.gltf";
    ScenePrimitive p;
    p.influences_per_vertex = 4;
    p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    p.joints = {0, 1, 2, 0, 0, 1, 2, 0, 0, 1, 2, 0, 0, 1, 2, 0};
    p.weights = {0.6, 0.2, 0.2, 0, 0.2, 0.6, 0.2, 0, 0.2, 0.2, 0.6, 0, 1, 0, 0, 0};
    p.indices = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
    scene.meshes.push_back({"corner", {p}});
    const int a = addNode(scene, "A", -1);
    addNode(scene, "B", a, translation(1, 0, 0));
    addNode(scene, "C", a, translation(0, 1, 0));
    addNode(scene, "skinned", -1, {}, 0, 0);
    scene.skins.push_back({"skin", {0, 1, 2}, {Mat4{}, translation(-1, 0, 0), translation(0, -1, 0)}});
    PartitionSettings settings;
    settings.assign = AssignMode::Split;
    settings.min_points = 0;
    auto partition = partitionBones(scene, settings);
    ASSERT_TRUE(partition) << partition.error().message();
    ASSERT_EQ(partition->bodies.size(), 3u);
    auto has = [](const BonePoints& body, Vec3 q) {
        return std::any_of(body.points.begin(), body.points.end(),
                           [&](const Vec3& x) { return length(x - q) <= 1e-12; });
    };
    const Vec3 offset[3] = {{0, 0, 0}, {-1, 0, 0}, {0, -1, 0}};  // mesh space -> each bind frame
    // Bottom face (0, 1, 2): equal weights at its centroid; the edges cut at their midpoints.
    const Vec3 centroid{1.0 / 3, 1.0 / 3, 0};
    for (int b = 0; b < 3; ++b)
        EXPECT_TRUE(has(partition->bodies[static_cast<size_t>(b)], centroid + offset[b])) << b;
    EXPECT_TRUE(has(partition->bodies[0], Vec3{0.5, 0, 0}));
    EXPECT_TRUE(has(partition->bodies[1], Vec3{0.5, 0, 0} + offset[1]));
    EXPECT_TRUE(has(partition->bodies[1], Vec3{0.5, 0.5, 0} + offset[1]));
    EXPECT_TRUE(has(partition->bodies[2], Vec3{0.5, 0.5, 0} + offset[2]));
    // Face (1, 2, 3): W_B = W_C forces lambda_1 = lambda_2 = l, W_A = W_B gives lambda_3 = 0.4 l, so l = 1 / 2.4.
    const double l = 1 / 2.4;
    const Vec3 triple{l, l, 0.4 * l};
    for (int b = 0; b < 3; ++b)
        EXPECT_TRUE(has(partition->bodies[static_cast<size_t>(b)], triple + offset[b])) << b;
    // Each body got its own vertex first, then only seam points.
    EXPECT_EQ(partition->bodies[0].points[0], (Vec3{0, 0, 0}));
    EXPECT_EQ(partition->bodies[1].points[0], (Vec3{0, 0, 0}));
}

TEST(SplitAssignTest, WorksWithEveryHullModeAndTheNameFilter) {
    const Scene scene = twoBonePrism(kCylinderZ, linearWeights(), 12, 1.5);
    for (HullMode mode : {HullMode::Full, HullMode::Simplified, HullMode::Planes}) {
        CookSettings split = splitSettings(), dominant = splitSettings();
        split.hull.mode = dominant.hull.mode = mode;
        dominant.partition.assign = AssignMode::Dominant;
        auto a = cookScene(scene, split);
        auto b = cookScene(scene, dominant);
        ASSERT_TRUE(a && b) << static_cast<int>(mode);
        ASSERT_EQ(a->quality.coverage.status, "measured");
        // Seams only add points: each body's hull grows towards the boundary, never shrinks.
        EXPECT_GT(a->quality.coverage.covered, b->quality.coverage.covered + 0.2) << static_cast<int>(mode);
    }
    // An excluded root with no ancestor takes its points with it: its joint feeds no body, so no seam points are
    // cut towards it, and the upper body keeps its own extent (z from 2.1).
    CookSettings excluded = splitSettings();
    excluded.partition.exclude_regex = "^lower$";
    auto upper_only = cookScene(scene, excluded);
    ASSERT_TRUE(upper_only) << upper_only.error().message();
    ASSERT_EQ(upper_only->bodies.size(), 1u);
    EXPECT_NEAR(extremeZ(meshSpaceHull(upper_only->bodies[0]), false), 2.1, 1e-12);
    // Excluding the child merges it into the root: one body, the whole prism, no seam left inside.
    excluded.partition.exclude_regex = "^upper$";
    auto merged = cookScene(scene, excluded);
    ASSERT_TRUE(merged);
    ASSERT_EQ(merged->bodies.size(), 1u);
    EXPECT_EQ(merged->quality.coverage.covered_samples, merged->quality.coverage.samples);
}

TEST(SplitAssignTest, SameOutputAtOneAndTwoJobs) {
    const Scene scene = twoBonePrism(kCylinderZ, linearWeights(), 12, 1.5);
    CookSettings one = splitSettings(), two = splitSettings();
    one.jobs = 1;
    two.jobs = 2;
    auto a = cookScene(scene, one);
    auto b = cookScene(scene, two);
    ASSERT_TRUE(a && b);
    auto ja = renderProxyJson(*a), jb = renderProxyJson(*b);
    ASSERT_TRUE(ja && jb);
    EXPECT_EQ(*ja, *jb);
}

TEST(SplitAssignTest, CoverageQualityRoundTripsThroughTheProxyJson) {
    const Scene scene = twoBonePrism(kCylinderZ, linearWeights(), 12, 1.5);
    CookSettings dominant = splitSettings();
    dominant.partition.assign = AssignMode::Dominant;
    auto cooked = cookScene(scene, dominant);
    ASSERT_TRUE(cooked);
    auto text = renderProxyJson(*cooked);
    ASSERT_TRUE(text) << text.error().message();
    EXPECT_NE(text->find("\"quality\": {"), std::string::npos);
    auto back = parseProxyJson(*text, "x.json");
    ASSERT_TRUE(back) << back.error().message();
    const CoverageQuality &w = cooked->quality.coverage, &r = back->quality.coverage;
    EXPECT_TRUE(back->quality.present);
    EXPECT_EQ(r.status, w.status);
    EXPECT_EQ(r.covered, w.covered);
    EXPECT_EQ(r.overlap, w.overlap);
    EXPECT_EQ(r.half_width, w.half_width);
    EXPECT_EQ(r.samples, w.samples);
    EXPECT_EQ(r.covered_samples, w.covered_samples);
    EXPECT_EQ(r.overlap_samples, w.overlap_samples);
    EXPECT_EQ(r.seed, w.seed);
    EXPECT_LT(w.covered, 0.9);

    // An open mesh (a cap removed) says so, with its boundary.
    Scene open = scene;
    auto& indices = open.meshes[0].primitives[0].indices;
    indices.resize(indices.size() - 3);
    auto open_cooked = cookScene(open, splitSettings());
    ASSERT_TRUE(open_cooked);
    EXPECT_EQ(open_cooked->quality.coverage.status, "open-mesh");
    EXPECT_EQ(open_cooked->quality.coverage.boundary_edges, 3);
    auto open_text = renderProxyJson(*open_cooked);
    ASSERT_TRUE(open_text);
    auto open_back = parseProxyJson(*open_text, "y.json");
    ASSERT_TRUE(open_back) << open_back.error().message();
    EXPECT_EQ(open_back->quality.coverage.status, "open-mesh");
    EXPECT_EQ(open_back->quality.coverage.boundary_edges, 3);

    CookSettings never = splitSettings();
    never.coverage = CoverageMode::Never;
    auto skipped = cookScene(scene, never);
    ASSERT_TRUE(skipped);
    EXPECT_EQ(skipped->quality.coverage.status, "not-measured");
}

TEST(SplitAssignTest, EveryClosedCorpusCharacterIsCoveredAtTheDefaults) {
    PROXYCOOK_REQUIRE_CORPUS();
    const std::vector<std::string> files{"CesiumMan/glTF/CesiumMan.gltf", "Fox/glTF/Fox.gltf",
                                         "RiggedFigure/glTF/RiggedFigure.gltf", "RiggedSimple/glTF/RiggedSimple.gltf",
                                         "Xbot/Xbot.glb"};
    for (const std::string& name : files) {
        const std::filesystem::path path = test::corpusDir() / name;
        if (!std::filesystem::exists(path)) continue;
        auto scene = loadScene(path.string());
        ASSERT_TRUE(scene) << scene.error().message();
        auto split = cookScene(*scene, splitSettings());  // the CLI's defaults: --assign split
        ASSERT_TRUE(split) << name << ": " << split.error().message();
        CookSettings dominant = splitSettings();
        dominant.partition.assign = AssignMode::Dominant;
        auto before = cookScene(*scene, dominant);
        ASSERT_TRUE(before) << name << ": " << before.error().message();
        const CoverageQuality &a = before->quality.coverage, &b = split->quality.coverage;
        std::printf("%-40s %s: covered %.4f -> %.4f (±%.4f), overlap %.4f -> %.4f, bodies %zu -> %zu\n", name.c_str(),
                    b.status.c_str(), a.covered, b.covered, b.half_width, a.overlap, b.overlap, before->bodies.size(),
                    split->bodies.size());
        if (b.status != "measured") continue;  // an open character cannot be measured
        EXPECT_GE(b.covered, 0.97) << name;
    }
}

}  // namespace
}  // namespace proxycook
