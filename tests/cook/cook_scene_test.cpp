// cookScene on scenes built in memory (no file, no loader): the orchestrator's own logic, with answers known in
// closed form. Two joints, each owning an axis-aligned box of the skinned mesh; variants make one joint's points
// flat, to exercise the merge / thicken / drop branch for bodies without a solid hull.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cook/cook.h"
#include "export/proxy.h"

namespace proxycook {
namespace {

struct BoxSpec {
    Vec3 min, max;
};

// The 8 corners and 12 outward counter-clockwise triangles of a box, appended to `primitive` with every vertex
// weighted 1 to skin joint `joint`.
void addBox(ScenePrimitive& primitive, const BoxSpec& box, uint32_t joint) {
    const auto base = static_cast<uint32_t>(primitive.positions.size());
    for (int i = 0; i < 8; ++i) {
        primitive.positions.push_back(
            {(i & 1) ? box.max.x : box.min.x, (i & 2) ? box.max.y : box.min.y, (i & 4) ? box.max.z : box.min.z});
    }
    static const uint32_t kFaces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                           {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& face : kFaces)
        for (uint32_t corner : face)
            primitive.indices.push_back(base + corner);
    for (int i = 0; i < 8; ++i) {
        for (uint32_t k = 0; k < 4; ++k) {
            primitive.joints.push_back(k == 0 ? joint : 0);
            primitive.weights.push_back(k == 0 ? 1.0 : 0.0);
        }
    }
}

// A flat 3x3 grid of points in the plane z = `z`, spanning [x0, x0 + 1] x [y0, y0 + 1] (area 1), weighted to
// `joint`, as degenerate triangles of the grid (so the primitive stays a triangle list).
void addFlatGrid(ScenePrimitive& primitive, double x0, double y0, double z, uint32_t joint) {
    const auto base = static_cast<uint32_t>(primitive.positions.size());
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i)
            primitive.positions.push_back({x0 + 0.5 * i, y0 + 0.5 * j, z});
    for (uint32_t j = 0; j < 2; ++j) {
        for (uint32_t i = 0; i < 2; ++i) {
            const uint32_t a = base + j * 3 + i;
            primitive.indices.insert(primitive.indices.end(), {a, a + 1, a + 4, a, a + 4, a + 3});
        }
    }
    for (int i = 0; i < 9; ++i) {
        for (uint32_t k = 0; k < 4; ++k) {
            primitive.joints.push_back(k == 0 ? joint : 0);
            primitive.weights.push_back(k == 0 ? 1.0 : 0.0);
        }
    }
}

Mat4 translation(Vec3 t) { return composeTrs(t, Quat{}, {1, 1, 1}); }

// Joint 0 "hips" at the origin, joint 1 "spine" at (0, 2, 0) under it, a skinned mesh node beside them. The
// inverse bind matrices are the joints' inverse world transforms (the usual export).
Scene twoJointScene(bool flat_hips, bool flat_spine) {
    Scene scene;
    scene.file = "in-memory.gltf";
    scene.sha256 = std::string(64, '0');
    scene.nodes.resize(3);
    scene.nodes[0].name = "hips";
    scene.nodes[0].children = {1};
    scene.nodes[1].name = "spine";
    scene.nodes[1].parent = 0;
    scene.nodes[1].local = translation({0, 2, 0});
    scene.nodes[2].name = "body";
    scene.nodes[2].mesh = 0;
    scene.nodes[2].skin = 0;
    SceneSkin skin;
    skin.name = "skin";
    skin.joints = {0, 1};
    skin.inverse_bind_matrices = {Mat4{}, translation({0, -2, 0})};
    scene.skins.push_back(skin);
    ScenePrimitive primitive;
    primitive.influences_per_vertex = 4;
    if (flat_hips)
        addFlatGrid(primitive, -0.5, 0, 0, 0);
    else
        addBox(primitive, {{-0.5, 0, -0.25}, {0.5, 1, 0.25}}, 0);  // 1 x 1 x 0.5
    if (flat_spine)
        addFlatGrid(primitive, -0.5, 2, 0, 1);
    else
        addBox(primitive, {{-0.4, 2, -0.3}, {0.4, 3.5, 0.3}}, 1);  // 0.8 x 1.5 x 0.6
    scene.meshes.push_back({"body", {primitive}});
    return scene;
}

CookSettings plainSettings() {
    CookSettings settings;
    settings.partition.assign = AssignMode::Dominant;
    settings.coverage = CoverageMode::Never;
    settings.jobs = 1;
    return settings;
}

bool hasWarning(const ProxyDocument& document, const std::string& code) {
    return std::any_of(document.warnings.begin(), document.warnings.end(),
                       [&](const Warning& w) { return w.code == code; });
}

// A box's mass properties about its centre: m (b^2 + c^2) / 12 and so on.
void expectBox(const ProxyBody& body, Vec3 size, Vec3 centre, double density) {
    SCOPED_TRACE(body.name);
    const double volume = size.x * size.y * size.z;
    const double mass = density * volume;
    EXPECT_NEAR(body.mass.volume, volume, 1e-12 * volume);
    EXPECT_NEAR(body.mass.volume_m3, volume, 1e-12 * volume);  // unit scale: model units are metres
    EXPECT_NEAR(body.mass.mass, mass, 1e-12 * mass);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(body.mass.center_of_mass[k], centre[k], 1e-12);
    const double ixx = mass * (size.y * size.y + size.z * size.z) / 12;
    const double iyy = mass * (size.x * size.x + size.z * size.z) / 12;
    const double izz = mass * (size.x * size.x + size.y * size.y) / 12;
    const double scale = std::max({ixx, iyy, izz});
    EXPECT_NEAR(body.mass.inertia.rows[0][0], ixx, 1e-12 * scale);
    EXPECT_NEAR(body.mass.inertia.rows[1][1], iyy, 1e-12 * scale);
    EXPECT_NEAR(body.mass.inertia.rows[2][2], izz, 1e-12 * scale);
    EXPECT_NEAR(body.mass.inertia.rows[0][1], 0, 1e-12 * scale);
    EXPECT_NEAR(body.mass.inertia.rows[0][2], 0, 1e-12 * scale);
    EXPECT_NEAR(body.mass.inertia.rows[1][2], 0, 1e-12 * scale);
    ASSERT_EQ(body.shapes.size(), 1u);
    EXPECT_EQ(body.shapes[0].vertices.size(), 8u);
    EXPECT_EQ(body.quality.points_outside, 0);
}

TEST(CookScene, TwoBoxesGiveTwoBodiesWithTheirExactMassInTheirJointFrames) {
    const Result<ProxyDocument> document = cookScene(twoJointScene(false, false), plainSettings());
    ASSERT_TRUE(document) << document.error().message();
    ASSERT_EQ(document->bodies.size(), 2u);
    const ProxyBody& hips = document->bodies[0];
    const ProxyBody& spine = document->bodies[1];
    EXPECT_EQ(hips.name, "hips");
    EXPECT_EQ(hips.node, 0);
    EXPECT_EQ(hips.parent, -1);
    EXPECT_EQ(spine.name, "spine");
    EXPECT_EQ(spine.node, 1);
    EXPECT_EQ(spine.parent, 0);
    expectBox(hips, {1, 1, 0.5}, {0, 0.5, 0}, 1000);
    // The spine's box is at y in [2, 3.5] in the mesh: [0, 1.5] in its joint frame (bind pose at y = 2).
    expectBox(spine, {0.8, 1.5, 0.6}, {0, 0.75, 0}, 1000);
    for (const Vec3& v : spine.shapes[0].vertices)
        EXPECT_TRUE(v.y == 0 || v.y == 1.5) << v.y;
    EXPECT_FALSE(hasWarning(*document, "body-thickened"));
    EXPECT_FALSE(hasWarning(*document, "body-dropped"));
}

TEST(CookScene, TotalMassIsSpreadByVolumeAndDensityScalesMass) {
    CookSettings settings = plainSettings();
    settings.total_mass = 70;
    settings.density = 1;
    const Result<ProxyDocument> shared = cookScene(twoJointScene(false, false), settings);
    ASSERT_TRUE(shared) << shared.error().message();
    ASSERT_EQ(shared->bodies.size(), 2u);
    const double v0 = 0.5, v1 = 0.72;
    EXPECT_NEAR(shared->bodies[0].mass.mass, 70 * v0 / (v0 + v1), 1e-12 * 70);
    EXPECT_NEAR(shared->bodies[1].mass.mass, 70 * v1 / (v0 + v1), 1e-12 * 70);
    settings = plainSettings();
    settings.density = 250;
    const Result<ProxyDocument> light = cookScene(twoJointScene(false, false), settings);
    ASSERT_TRUE(light) << light.error().message();
    expectBox(light->bodies[1], {0.8, 1.5, 0.6}, {0, 0.75, 0}, 250);
}

TEST(CookScene, SameDocumentAtAnyJobCount) {
    CookSettings settings = plainSettings();
    settings.partition.assign = AssignMode::Split;
    settings.coverage = CoverageMode::Always;
    const Result<ProxyDocument> one = cookScene(twoJointScene(false, false), settings);
    ASSERT_TRUE(one) << one.error().message();
    settings.jobs = 4;
    const Result<ProxyDocument> four = cookScene(twoJointScene(false, false), settings);
    ASSERT_TRUE(four) << four.error().message();
    const Result<std::string> a = renderProxyJson(*one), b = renderProxyJson(*four);
    ASSERT_TRUE(a && b);
    EXPECT_TRUE(*a == *b);
    // Two closed boxes, each wholly its joint's body: the interior is covered, nothing overlaps.
    EXPECT_EQ(one->quality.coverage.status, "measured");
    EXPECT_GT(one->quality.coverage.covered, 0.99);
    EXPECT_EQ(one->quality.coverage.overlap_samples, 0);
}

TEST(CookScene, FlatChildMergesIntoItsParentBody) {
    const Result<ProxyDocument> document = cookScene(twoJointScene(false, true), plainSettings());
    ASSERT_TRUE(document) << document.error().message();
    ASSERT_EQ(document->bodies.size(), 1u);
    const ProxyBody& hips = document->bodies[0];
    EXPECT_EQ(hips.node, 0);
    EXPECT_EQ(hips.merged_nodes, std::vector<int>{1});
    // The hull of the box [-0.5, 0.5] x [0, 1] x [-0.25, 0.25] and the grid [-0.5, 0.5] x [2, 3] at z = 0: the box
    // plus a wedge reaching up to the grid; strictly more than the box alone, and it holds both.
    EXPECT_GT(hips.mass.volume, 0.5 * (1 + 1e-9));
    Aabb box;
    for (const Vec3& v : hips.shapes[0].vertices)
        box.add(v);
    EXPECT_EQ(box.max.y, 3);
    EXPECT_EQ(box.min.y, 0);
    EXPECT_EQ(hips.quality.points_outside, 0);
    EXPECT_FALSE(hasWarning(*document, "body-thickened"));
    EXPECT_FALSE(hasWarning(*document, "body-dropped"));
}

TEST(CookScene, FlatRootWithoutAncestorIsThickenedByTheRelativeThickness) {
    CookSettings settings = plainSettings();
    settings.flat_thickness = 0.01;
    const Result<ProxyDocument> document = cookScene(twoJointScene(true, false), settings);
    ASSERT_TRUE(document) << document.error().message();
    ASSERT_EQ(document->bodies.size(), 2u);
    EXPECT_TRUE(hasWarning(*document, "body-thickened"));
    const ProxyBody& hips = document->bodies[0];
    EXPECT_EQ(hips.node, 0);
    // Area 1 (the unit grid) times a thickness of 0.01 x its size (the grid's diagonal, sqrt 2).
    const double expected = 1 * 0.01 * std::sqrt(2.0);
    EXPECT_NEAR(hips.mass.volume, expected, 1e-9 * expected);
    EXPECT_NEAR(hips.mass.center_of_mass.z, 0, 1e-12);
    expectBox(document->bodies[1], {0.8, 1.5, 0.6}, {0, 0.75, 0}, 1000);
    EXPECT_EQ(document->bodies[1].parent, 0);
}

TEST(CookScene, FlatRootWithoutAncestorIsDroppedAtZeroThickness) {
    CookSettings settings = plainSettings();
    settings.flat_thickness = 0;
    const Result<ProxyDocument> document = cookScene(twoJointScene(true, false), settings);
    ASSERT_TRUE(document) << document.error().message();
    ASSERT_EQ(document->bodies.size(), 1u);
    EXPECT_TRUE(hasWarning(*document, "body-dropped"));
    EXPECT_FALSE(hasWarning(*document, "body-thickened"));
    const ProxyBody& spine = document->bodies[0];
    EXPECT_EQ(spine.node, 1);
    EXPECT_EQ(spine.parent, -1);  // its parent body is gone
    expectBox(spine, {0.8, 1.5, 0.6}, {0, 0.75, 0}, 1000);
}

TEST(CookScene, NothingSolidAnywhereIsAnErrorNamingTheFile) {
    CookSettings settings = plainSettings();
    settings.flat_thickness = 0;
    const Result<ProxyDocument> document = cookScene(twoJointScene(true, true), settings);
    ASSERT_FALSE(document);
    EXPECT_EQ(document.error().file, "in-memory.gltf");
    EXPECT_NE(document.error().message().find("no body"), std::string::npos) << document.error().message();
}

TEST(CookScene, RefusesADensityOutsideTheMaterialRange) {
    CookSettings settings = plainSettings();
    settings.density = 1e9;
    const Result<ProxyDocument> document = cookScene(twoJointScene(false, false), settings);
    ASSERT_FALSE(document);
    EXPECT_EQ(document.error().kind, ErrorKind::Usage);
    EXPECT_EQ(document.error().code, "bad-density");
}

}  // namespace
}  // namespace proxycook
