// partitionBones / mergeBodyIntoParent on hand-built scenes with exact expected points.
#include "skin/bones.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace proxycook {
namespace {

// Affine matrix from its top three rows (row-major).
Mat4 rows(std::array<double, 12> r) {
    Mat4 m;
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 4; ++col)
            m.at(row, col) = r[static_cast<size_t>(row * 4 + col)];
    return m;
}
Mat4 translation(double x, double y, double z) { return rows({1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z}); }

int addNode(Scene& scene, const std::string& name, int parent, Mat4 local = {}, int mesh = -1, int skin = -1) {
    SceneNode node;
    node.name = name;
    node.parent = parent;
    node.local = local;
    node.mesh = mesh;
    node.skin = skin;
    const int index = static_cast<int>(scene.nodes.size());
    scene.nodes.push_back(node);
    if (parent >= 0) scene.nodes[static_cast<size_t>(parent)].children.push_back(index);
    return index;
}

struct Influence {
    Vec3 position;
    std::array<uint32_t, 4> joints;
    std::array<double, 4> weights;
};

ScenePrimitive skinnedPrimitive(const std::vector<Influence>& vertices) {
    ScenePrimitive p;
    p.influences_per_vertex = 4;
    for (const Influence& v : vertices) {
        p.positions.push_back(v.position);
        p.joints.insert(p.joints.end(), v.joints.begin(), v.joints.end());
        p.weights.insert(p.weights.end(), v.weights.begin(), v.weights.end());
    }
    for (uint32_t i = 0; i + 2 < p.positions.size(); ++i)
        p.indices.insert(p.indices.end(), {0, i + 1, i + 2});
    return p;
}

// Node indices of the test rig (all of them, also those no test names, so the tree below reads as a table).
[[maybe_unused]] constexpr int kRoot = 0, kHips = 1, kSpine = 2, kHead = 3, kSocket = 4, kHat = 5, kBody = 6, kFace = 7,
                               kTail = 8, kProp = 9;

// root ── hips ─┬─ spine ── head ── socket ── hat (rigid mesh 1, TRS)
//               └─ tail (joint, no points)
// body (mesh 0, skin 0; its own transform must be ignored), face (mesh 2, skin 1), prop (mesh 1, no joint above).
// skin 0 = [hips, spine, tail], skin 1 = [spine, head]: spine is shared and keeps (skin 0, joint 1).
Scene makeRig() {
    Scene scene;
    addNode(scene, "root", -1, translation(0, 0, 10));
    addNode(scene, "hips", kRoot, translation(0, 1, 0));
    addNode(scene, "spine", kHips, translation(0, 1, 0));
    addNode(scene, "head", kSpine, composeTrs({0, 1, 0}, {0, 0, std::sqrt(0.5), std::sqrt(0.5)}, {1, 1, 1}));
    addNode(scene, "socket", kHead, translation(1, 0, 0));
    addNode(scene, "hat", kSocket, composeTrs({0, 0.5, 0}, {0, std::sqrt(0.5), 0, std::sqrt(0.5)}, {2, 2, 2}),
            /*mesh=*/1);
    addNode(scene, "body", -1, translation(100, 0, 0), /*mesh=*/0, /*skin=*/0);
    addNode(scene, "face", -1, {}, /*mesh=*/2, /*skin=*/1);
    addNode(scene, "tail", kHips, translation(0, -1, 0));
    addNode(scene, "prop", -1, {}, /*mesh=*/1);

    SceneSkin skin0;
    skin0.name = "skin0";
    skin0.joints = {kHips, kSpine, kTail};
    skin0.inverse_bind_matrices = {
        translation(0, -1, 0),                        // hips: p - (0, 1, 0)
        rows({0, -1, 0, 2, 1, 0, 0, 0, 0, 0, 1, 0}),  // spine: (2 - y, x, z)
        Mat4{},                                       // tail
    };
    SceneSkin skin1;
    skin1.name = "skin1";
    skin1.joints = {kSpine, kHead};
    skin1.inverse_bind_matrices = {
        rows({0, -1, 0, 2, 1, 0, 0, 0, 0, 0, 1, 5}),   // spine as bound by skin 1: (2 - y, x, z + 5)
        rows({1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, -3}),  // head: (x, -z, y - 3)
    };
    scene.skins = {skin0, skin1};

    SceneMesh body{"body", {}};
    body.primitives.push_back(skinnedPrimitive({
        {{0, 0.5, 0}, {0, 1, 0, 0}, {1, 0, 0, 0}},           // v0 -> hips
        {{1, 1.5, 0}, {0, 1, 0, 0}, {0.6, 0.4, 0, 0}},       // v1 dominant hips; threshold 0.4: hips and spine
        {{0, 2, 1}, {1, 0, 0, 0}, {0.5, 0.5, 0, 0}},         // v2 tie: lowest joint index (hips) wins
        {{0, 0, 0}, {2, 1, 0, 0}, {0, 0, 0, 0}},             // v3 all zero: dropped
        {{2, 3, 0}, {1, 2, 1, 0}, {0.325, 0.35, 0.325, 0}},  // v4 spine twice sums to 0.65 > tail 0.35
        {{1, 2, 3}, {1, 0, 0, 0}, {1, 0, 0, 0}},             // v5 -> spine
    }));
    SceneMesh hat{"hat", {}};
    ScenePrimitive hat_primitive;
    hat_primitive.positions = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    hat_primitive.indices = {0, 1, 2};
    hat.primitives.push_back(hat_primitive);
    SceneMesh face{"face", {}};
    face.primitives.push_back(skinnedPrimitive({
        {{0, 0, 4}, {1, 0, 0, 0}, {1, 0, 0, 0}},  // w0 -> head
        {{1, 2, 5}, {0, 0, 0, 0}, {1, 0, 0, 0}},  // w1 -> spine through skin 1's matrix
        {{3, 0, 4}, {1, 0, 0, 0}, {1, 0, 0, 0}},  // w2 -> head
        {{7, 7, 7}, {1, 0, 0, 0}, {0, 0, 0, 0}},  // w3 all zero: dropped
    }));
    scene.meshes = {body, hat, face};
    return scene;
}

PartitionSettings noMerging() {
    PartitionSettings settings;
    settings.min_points = 0;
    return settings;
}

void expectPoints(const std::vector<Vec3>& actual, const std::vector<Vec3>& expected, double tol = 1e-14) {
    ASSERT_EQ(actual.size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i) {
        EXPECT_NEAR(actual[i].x, expected[i].x, tol) << "point " << i;
        EXPECT_NEAR(actual[i].y, expected[i].y, tol) << "point " << i;
        EXPECT_NEAR(actual[i].z, expected[i].z, tol) << "point " << i;
    }
}

std::vector<std::string> warningCodes(const Partition& partition) {
    std::vector<std::string> codes;
    for (const Warning& w : partition.warnings)
        codes.push_back(w.code);
    return codes;
}

const Warning* findWarning(const Partition& partition, const std::string& code) {
    for (const Warning& w : partition.warnings) {
        if (w.code == code) return &w;
    }
    return nullptr;
}

// Expected points of the rig, dominant assignment, no merging (each in its joint's bind frame).
const std::vector<Vec3> kHipsDominant = {{0, -0.5, 0}, {1, 0.5, 0}, {0, 1, 1}};
const std::vector<Vec3> kSpineDominant = {{-1, 2, 0}, {0, 1, 3}, {0, 1, 10}};
// Hat through socket * hat (rotation 90° about y, scale 2, then +0.5 y, then +1 x), then the face vertices.
const std::vector<Vec3> kHeadPoints = {{1, 0.5, -2}, {1, 2.5, 0}, {3, 0.5, 0}, {0, -4, -3}, {3, -4, -3}};

TEST(BonesTest, DominantAssignmentExactPoints) {
    const Scene scene = makeRig();
    auto result = partitionBones(scene, noMerging());
    ASSERT_TRUE(result.ok()) << result.error().message();
    const Partition& p = *result;
    ASSERT_EQ(p.bodies.size(), 3u);

    EXPECT_EQ(p.bodies[0].name, "hips");
    EXPECT_EQ(p.bodies[0].node, kHips);
    EXPECT_EQ(p.bodies[0].skin, 0);
    EXPECT_EQ(p.bodies[0].joint, 0);
    EXPECT_EQ(p.bodies[0].parent_body, -1);
    EXPECT_EQ(p.bodies[0].inverse_bind, scene.skins[0].inverse_bind_matrices[0]);
    expectPoints(p.bodies[0].points, kHipsDominant, 0.0);

    // Shared joint: first listing (skin 0, joint 1) and its matrix; skin 1's vertex via skin 1's own matrix.
    EXPECT_EQ(p.bodies[1].name, "spine");
    EXPECT_EQ(p.bodies[1].skin, 0);
    EXPECT_EQ(p.bodies[1].joint, 1);
    EXPECT_EQ(p.bodies[1].parent_body, 0);
    EXPECT_EQ(p.bodies[1].inverse_bind, scene.skins[0].inverse_bind_matrices[1]);
    expectPoints(p.bodies[1].points, kSpineDominant, 0.0);

    EXPECT_EQ(p.bodies[2].name, "head");
    EXPECT_EQ(p.bodies[2].node, kHead);
    EXPECT_EQ(p.bodies[2].skin, 1);
    EXPECT_EQ(p.bodies[2].joint, 1);
    EXPECT_EQ(p.bodies[2].parent_body, 1);
    EXPECT_TRUE(p.bodies[2].merged_nodes.empty());
    expectPoints(p.bodies[2].points, kHeadPoints);

    EXPECT_EQ(warningCodes(p),
              (std::vector<std::string>{"unattached-mesh", "unweighted-vertices", "joint-without-points"}));
    EXPECT_EQ(p.warnings[0].message, "node 9 'prop' mesh 1 'hat' is neither skinned nor under a joint; ignored");
    EXPECT_EQ(p.warnings[1].message,
              "2 skinned vertices with all-zero weights dropped (node 6 'body': 1, node 7 'face': 1)");
    EXPECT_EQ(p.warnings[2].message, "skin 0 joint 2 node 8 'tail': no points; no body");
}

TEST(BonesTest, ThresholdAssignmentGivesMorePoints) {
    const Scene scene = makeRig();
    PartitionSettings settings = noMerging();
    settings.assign = AssignMode::Threshold;
    settings.weight_threshold = 0.4;
    auto result = partitionBones(scene, settings);
    ASSERT_TRUE(result.ok()) << result.error().message();
    ASSERT_EQ(result->bodies.size(), 3u);
    expectPoints(result->bodies[0].points, kHipsDominant, 0.0);
    // v1 (0.4) and v2 (0.5) now also reach spine; v4's tail weight 0.35 stays below the threshold.
    expectPoints(result->bodies[1].points, {{0.5, 1, 0}, {0, 0, 1}, {-1, 2, 0}, {0, 1, 3}, {0, 1, 10}}, 0.0);
    expectPoints(result->bodies[2].points, kHeadPoints);
    EXPECT_EQ(findWarning(*result, "unassigned-vertices"), nullptr);

    settings.weight_threshold = 0.7;  // v1, v2 and v4 reach no joint
    auto strict = partitionBones(scene, settings);
    ASSERT_TRUE(strict.ok());
    expectPoints(strict->bodies[0].points, {{0, -0.5, 0}}, 0.0);
    expectPoints(strict->bodies[1].points, {{0, 1, 3}, {0, 1, 10}}, 0.0);
    const Warning* unassigned = findWarning(*strict, "unassigned-vertices");
    ASSERT_NE(unassigned, nullptr);
    EXPECT_EQ(unassigned->message, "3 skinned vertices with no weight >= 0.7 dropped (node 6 'body': 3)");
}

TEST(BonesTest, SmallBoneMergesIntoParentFrame) {
    const Scene scene = makeRig();
    PartitionSettings settings;
    settings.min_points = 4;  // hips 3 and spine 3 distinct points; head 5
    auto result = partitionBones(scene, settings);
    ASSERT_TRUE(result.ok()) << result.error().message();
    const Partition& p = *result;
    ASSERT_EQ(p.bodies.size(), 2u);
    // Spine -> hips: IBM_hips * IBM_spine^-1 maps (x, y, z) to (y, 1 - x, z). Bottom-up, hips is judged with
    // spine's points included (6 >= 4) and kept.
    EXPECT_EQ(p.bodies[0].name, "hips");
    EXPECT_EQ(p.bodies[0].merged_nodes, (std::vector<int>{kSpine}));
    expectPoints(p.bodies[0].points, {{0, -0.5, 0}, {1, 0.5, 0}, {0, 1, 1}, {2, 2, 0}, {1, 1, 3}, {1, 1, 10}}, 0.0);
    EXPECT_EQ(p.bodies[1].name, "head");
    EXPECT_EQ(p.bodies[1].parent_body, 0);  // re-linked past the merged spine
    expectPoints(p.bodies[1].points, kHeadPoints);
    const Warning* merged = findWarning(p, "bone-merged");
    ASSERT_NE(merged, nullptr);
    EXPECT_EQ(merged->message,
              "skin 0 joint 1 node 2 'spine': 3 distinct points, fewer than --min-points 4; merged into skin 0 joint 0 "
              "node 1 'hips'");
}

TEST(BonesTest, ChainOfSmallBonesCollapses) {
    const Scene scene = makeRig();
    PartitionSettings settings;
    settings.min_points = 9;  // head 5 -> spine (8) -> hips (11)
    auto result = partitionBones(scene, settings);
    ASSERT_TRUE(result.ok()) << result.error().message();
    const Partition& p = *result;
    ASSERT_EQ(p.bodies.size(), 1u);
    EXPECT_EQ(p.bodies[0].name, "hips");
    EXPECT_EQ(p.bodies[0].merged_nodes, (std::vector<int>{kSpine, kHead}));
    // Head -> spine by IBM_spine * IBM_head^-1: (x, y, z) -> (2 - z - 3, x, -y) = (-1 - z, x, -y); then spine ->
    // hips: (y, 1 - x, z).
    expectPoints(p.bodies[0].points, {{0, -0.5, 0},
                                      {1, 0.5, 0},
                                      {0, 1, 1},
                                      {2, 2, 0},
                                      {1, 1, 3},
                                      {1, 1, 10},
                                      {1, 0, -0.5},
                                      {1, 2, -2.5},
                                      {3, 2, -0.5},
                                      {0, -1, 4},
                                      {3, -1, 4}});
    EXPECT_EQ(warningCodes(p), (std::vector<std::string>{"unattached-mesh", "unweighted-vertices", "bone-merged",
                                                         "bone-merged", "joint-without-points"}));
    EXPECT_NE(p.warnings[2].message.find("skin 1 joint 1 node 3 'head': 5 distinct points"), std::string::npos);
    EXPECT_NE(p.warnings[3].message.find("skin 0 joint 1 node 2 'spine': 8 distinct points"), std::string::npos);
}

TEST(BonesTest, MinSizeMergesAndSmallRootStays) {
    const Scene scene = makeRig();
    PartitionSettings settings = noMerging();
    // Diagonals: head sqrt(60.25) = 7.76, spine 10.1, hips sqrt(4.25) = 2.06.
    settings.min_size = 8;
    auto result = partitionBones(scene, settings);
    ASSERT_TRUE(result.ok()) << result.error().message();
    const Partition& p = *result;
    ASSERT_EQ(p.bodies.size(), 2u);
    EXPECT_EQ(p.bodies[0].name, "hips");
    expectPoints(p.bodies[0].points, kHipsDominant, 0.0);
    EXPECT_EQ(p.bodies[1].name, "spine");
    EXPECT_EQ(p.bodies[1].merged_nodes, (std::vector<int>{kHead}));
    expectPoints(p.bodies[1].points,
                 {{-1, 2, 0}, {0, 1, 3}, {0, 1, 10}, {1, 1, -0.5}, {-1, 1, -2.5}, {-1, 3, -0.5}, {2, 0, 4}, {2, 3, 4}});
    const Warning* merged = findWarning(p, "bone-merged");
    ASSERT_NE(merged, nullptr);
    EXPECT_EQ(merged->message,
              "skin 1 joint 1 node 3 'head': size 7.76209 below --min-size 8; merged into skin 0 joint 1 node 2 "
              "'spine'");
    const Warning* root = findWarning(p, "small-root-bone");
    ASSERT_NE(root, nullptr);
    EXPECT_EQ(
        root->message,
        "skin 0 joint 0 node 1 'hips': size 2.06155 below --min-size 8, but no ancestor body to merge into; kept");
}

TEST(BonesTest, ExcludedJointsMergeIntoIncludedAncestor) {
    const Scene scene = makeRig();
    PartitionSettings settings = noMerging();
    settings.exclude_regex = "^head$";
    auto excluded = partitionBones(scene, settings);
    ASSERT_TRUE(excluded.ok()) << excluded.error().message();
    ASSERT_EQ(excluded->bodies.size(), 2u);
    EXPECT_EQ(excluded->bodies[1].name, "spine");
    EXPECT_EQ(excluded->bodies[1].merged_nodes, (std::vector<int>{kHead}));
    EXPECT_EQ(excluded->bodies[1].points.size(), 8u);
    const Warning* w = findWarning(*excluded, "joint-excluded");
    ASSERT_NE(w, nullptr);
    EXPECT_EQ(
        w->message,
        "skin 1 joint 1 node 3 'head': excluded by --include/--exclude; 5 points merged into skin 0 joint 1 node 2 "
        "'spine'");

    // regex_search: "ip" matches inside "hips" only, so spine and head fold into hips; tail is excluded too.
    PartitionSettings include = noMerging();
    include.include_regex = "ip";
    auto included = partitionBones(scene, include);
    ASSERT_TRUE(included.ok()) << included.error().message();
    ASSERT_EQ(included->bodies.size(), 1u);
    EXPECT_EQ(included->bodies[0].name, "hips");
    EXPECT_EQ(included->bodies[0].merged_nodes, (std::vector<int>{kSpine, kHead}));
    EXPECT_EQ(included->bodies[0].points.size(), 11u);
    EXPECT_EQ(warningCodes(*included),
              (std::vector<std::string>{"unattached-mesh", "unweighted-vertices", "joint-excluded", "joint-excluded",
                                        "joint-excluded"}));
    EXPECT_EQ(included->warnings[4].message,
              "skin 0 joint 2 node 8 'tail': excluded by --include/--exclude; it has no "
              "points");

    // Excluding the root joint drops its points: nothing above to take them.
    PartitionSettings drop_root = noMerging();
    drop_root.exclude_regex = "hips";
    auto dropped = partitionBones(scene, drop_root);
    ASSERT_TRUE(dropped.ok());
    ASSERT_EQ(dropped->bodies.size(), 2u);
    EXPECT_EQ(dropped->bodies[0].name, "spine");
    EXPECT_EQ(dropped->bodies[0].parent_body, -1);
    EXPECT_EQ(dropped->bodies[1].parent_body, 0);
}

TEST(BonesTest, InvalidRegexAndSettingsAreUsageErrors) {
    const Scene scene = makeRig();
    PartitionSettings bad_include;
    bad_include.include_regex = "(spine";
    auto include = partitionBones(scene, bad_include);
    ASSERT_FALSE(include.ok());
    EXPECT_EQ(include.error().kind, ErrorKind::Usage);
    EXPECT_EQ(include.error().code, "invalid-regex");
    EXPECT_EQ(include.error().where, "--include");

    PartitionSettings bad_exclude;
    bad_exclude.exclude_regex = "[a-";
    auto exclude = partitionBones(scene, bad_exclude);
    ASSERT_FALSE(exclude.ok());
    EXPECT_EQ(exclude.error().kind, ErrorKind::Usage);
    EXPECT_EQ(exclude.error().where, "--exclude");

    PartitionSettings bad_threshold;
    bad_threshold.assign = AssignMode::Threshold;
    bad_threshold.weight_threshold = 0;
    auto threshold = partitionBones(scene, bad_threshold);
    ASSERT_FALSE(threshold.ok());
    EXPECT_EQ(threshold.error().kind, ErrorKind::Usage);
}

TEST(BonesTest, SingularBindMatrixIsInvalidInput) {
    Scene scene = makeRig();
    scene.skins[1].inverse_bind_matrices[1] = rows({1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0});
    auto result = partitionBones(scene, noMerging());
    ASSERT_FALSE(result.ok());
    EXPECT_EQ(result.error().kind, ErrorKind::InvalidInput);
    EXPECT_EQ(result.error().where, "skin 1 joint 1 node 3 'head'");
}

TEST(BonesTest, OutOfRangeJointWeightIsInvalidInput) {
    Scene scene = makeRig();
    scene.meshes[0].primitives[0].joints[0] = 3;  // skin 0 has 3 joints; weight 1 on it
    auto result = partitionBones(scene, noMerging());
    ASSERT_FALSE(result.ok());
    EXPECT_EQ(result.error().kind, ErrorKind::InvalidInput);
    // A zero weight on an out-of-range joint is ignored (exporters leave garbage in unused slots).
    Scene lenient = makeRig();
    lenient.meshes[0].primitives[0].joints[3] = 99;
    EXPECT_TRUE(partitionBones(lenient, noMerging()).ok());
}

TEST(BonesTest, InstancedMeshContributesPerInstance) {
    Scene scene = makeRig();
    addNode(scene, "body_copy", -1, translation(-50, 0, 0), /*mesh=*/0, /*skin=*/0);
    auto result = partitionBones(scene, noMerging());
    ASSERT_TRUE(result.ok());
    std::vector<Vec3> twice = kHipsDominant;
    twice.insert(twice.end(), kHipsDominant.begin(), kHipsDominant.end());
    expectPoints(result->bodies[0].points, twice, 0.0);
    EXPECT_EQ(findWarning(*result, "unweighted-vertices")->message,
              "3 skinned vertices with all-zero weights dropped (node 6 'body': 1, node 7 'face': 1, node 10 "
              "'body_copy': 1)");
}

// A collider's mesh under a joint (an earlier cook's hull, a hand-made proxy) adds no points; the skinned collider
// case too (a collider on a skinned node is still collision geometry). One warning names them.
TEST(BonesTest, CollisionGeometryAddsNoPoints) {
    Scene scene = makeRig();
    const int collider = addNode(scene, "hips_collider", kHips, {}, /*mesh=*/1);
    scene.nodes[static_cast<size_t>(collider)].collision_geometry = true;
    const int skinned = addNode(scene, "body_collider", -1, {}, /*mesh=*/0, /*skin=*/0);
    scene.nodes[static_cast<size_t>(skinned)].collision_geometry = true;
    auto result = partitionBones(scene, noMerging());
    ASSERT_TRUE(result.ok()) << result.error().message();
    ASSERT_EQ(result->bodies.size(), 3u);
    expectPoints(result->bodies[0].points, kHipsDominant, 0.0);
    expectPoints(result->bodies[1].points, kSpineDominant, 0.0);
    expectPoints(result->bodies[2].points, kHeadPoints);
    const Warning* w = findWarning(*result, "collision-mesh-ignored");
    ASSERT_NE(w, nullptr);
    EXPECT_EQ(w->message,
              "2 nodes with physics collider meshes (node 10 'hips_collider', node 11 'body_collider') ignored: "
              "collision geometry, not the character's surface");
    // Without the flag the same node is a rigid attachment and its points join the hips.
    scene.nodes[static_cast<size_t>(collider)].collision_geometry = false;
    auto attached = partitionBones(scene, noMerging());
    ASSERT_TRUE(attached.ok());
    EXPECT_EQ(attached->bodies[0].points.size(), kHipsDominant.size() + 3);
}

TEST(BonesTest, RigidMeshOnJointItselfAndOrderingBySkinJoint) {
    // Skin lists joints out of node order: bodies follow (skin, joint), parents follow the node graph.
    Scene scene;
    addNode(scene, "a", -1, translation(1, 2, 3), /*mesh=*/0);  // a joint with its own rigid mesh
    addNode(scene, "b", 0, translation(0, 5, 0));
    addNode(scene, "c", 1, translation(0, 5, 0));
    addNode(scene, "c_child", 2, rows({0, 0, 1, 1, 0, 1, 0, 0, -1, 0, 0, 0}), /*mesh=*/0);
    SceneSkin skin;
    skin.joints = {2, 0, 1};
    skin.inverse_bind_matrices = {Mat4{}, Mat4{}, Mat4{}};
    scene.skins = {skin};
    SceneMesh mesh{"m", {}};
    ScenePrimitive primitive;
    primitive.positions = {{1, 2, 3}, {-1, 0, 0.5}};
    mesh.primitives = {primitive};
    scene.meshes = {mesh};

    auto first = partitionBones(scene, noMerging());
    ASSERT_TRUE(first.ok()) << first.error().message();
    const Partition& p = *first;
    // b has no points: bodies are c (joint 0) and a (joint 1).
    ASSERT_EQ(p.bodies.size(), 2u);
    EXPECT_EQ(p.bodies[0].name, "c");
    EXPECT_EQ(p.bodies[0].joint, 0);
    EXPECT_EQ(p.bodies[0].parent_body, 1);  // a, through b which has no body
    EXPECT_EQ(p.bodies[1].name, "a");
    EXPECT_EQ(p.bodies[1].parent_body, -1);
    // a's own mesh sits in a's frame untouched; c_child's local maps (x, y, z) to (z + 1, y, -x).
    expectPoints(p.bodies[1].points, {{1, 2, 3}, {-1, 0, 0.5}}, 0.0);
    expectPoints(p.bodies[0].points, {{4, 2, -1}, {1.5, 0, 1}}, 0.0);
    EXPECT_EQ(warningCodes(p), (std::vector<std::string>{"joint-without-points"}));
    EXPECT_EQ(p.warnings[0].message, "skin 0 joint 2 node 1 'b': no points; no body");

    auto second = partitionBones(scene, noMerging());
    ASSERT_TRUE(second.ok());
    ASSERT_EQ(second->bodies.size(), p.bodies.size());
    for (size_t i = 0; i < p.bodies.size(); ++i) {
        EXPECT_EQ(second->bodies[i].points, p.bodies[i].points);
        EXPECT_EQ(second->bodies[i].node, p.bodies[i].node);
    }
    EXPECT_EQ(second->warnings, p.warnings);
}

TEST(BonesTest, DuplicatePointsCountOnceForMinPoints) {
    Scene scene;
    addNode(scene, "parent", -1);
    addNode(scene, "child", 0, {}, /*mesh=*/0);
    SceneSkin skin;
    skin.joints = {0, 1};
    skin.inverse_bind_matrices = {Mat4{}, translation(0, -1, 0)};
    scene.skins = {skin};
    SceneMesh mesh{"m", {}};
    ScenePrimitive primitive;
    primitive.positions = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}};  // 4 points, 2 distinct
    mesh.primitives = {primitive};
    scene.meshes = {mesh};
    PartitionSettings settings;
    settings.min_points = 3;
    auto result = partitionBones(scene, settings);
    ASSERT_TRUE(result.ok());
    // child (2 distinct < 3) merges into parent: p_parent = I * translation(0, 1, 0) * p; parent then has 4
    // points, 2 distinct, and no ancestor: kept as a small root.
    ASSERT_EQ(result->bodies.size(), 1u);
    expectPoints(result->bodies[0].points, {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {1, 1, 0}}, 0.0);
    EXPECT_EQ(warningCodes(*result), (std::vector<std::string>{"bone-merged", "small-root-bone"}));
}

TEST(BonesTest, MergeBodyIntoParentCarriesPointsAndRelinks) {
    const Scene scene = makeRig();
    auto result = partitionBones(scene, noMerging());
    ASSERT_TRUE(result.ok());
    Partition p = *result;
    const size_t warnings_before = p.warnings.size();
    EXPECT_FALSE(mergeBodyIntoParent(p, 0, "no parent"));  // hips has no ancestor body
    EXPECT_EQ(p.bodies.size(), 3u);
    EXPECT_EQ(p.warnings.size(), warnings_before);

    // Spine into hips: head must re-link to hips and shift down to index 1.
    ASSERT_TRUE(mergeBodyIntoParent(p, 1, "flat hull"));
    ASSERT_EQ(p.bodies.size(), 2u);
    EXPECT_EQ(p.bodies[0].merged_nodes, (std::vector<int>{kSpine}));
    expectPoints(p.bodies[0].points, {{0, -0.5, 0}, {1, 0.5, 0}, {0, 1, 1}, {2, 2, 0}, {1, 1, 3}, {1, 1, 10}}, 0.0);
    EXPECT_EQ(p.bodies[1].name, "head");
    EXPECT_EQ(p.bodies[1].parent_body, 0);
    ASSERT_EQ(p.warnings.size(), warnings_before + 1);
    EXPECT_EQ(p.warnings.back(), (Warning{"bone-merged",
                                          "skin 0 joint 1 node 2 'spine': flat hull; merged into skin 0 joint 0 node 1 "
                                          "'hips'"}));

    // Head into hips: its own node and nothing else joins merged_nodes, ascending.
    ASSERT_TRUE(mergeBodyIntoParent(p, 1, "too small"));
    ASSERT_EQ(p.bodies.size(), 1u);
    EXPECT_EQ(p.bodies[0].merged_nodes, (std::vector<int>{kSpine, kHead}));
    EXPECT_EQ(p.bodies[0].points.size(), 11u);
    // Head -> hips directly: IBM_hips * IBM_head^-1 maps (x, y, z) to (x, z + 2, -y).
    expectPoints({p.bodies[0].points.begin() + 6, p.bodies[0].points.end()},
                 {{1, 0, -0.5}, {1, 2, -2.5}, {3, 2, -0.5}, {0, -1, 4}, {3, -1, 4}});
}

}  // namespace
}  // namespace proxycook
