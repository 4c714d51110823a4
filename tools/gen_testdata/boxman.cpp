// boxman: a 9-joint skinned character whose every bone owns one exact solid in its joint's frame, so the expected
// collision bodies are known in closed form (see testdata/README.md for the layout and expected/boxman.json).
#include <cmath>

#include "characters.h"

namespace proxycook::gen {

namespace {

constexpr double kDensity = 1000;  // kg/m³, proxycook's default
const double kHalfSqrt2 = std::sqrt(0.5);

// Joint indices = node indices (the joints are nodes 0..8, in this order).
enum Joint { kHips, kSpine, kChest, kHead, kUpperArmL, kForeArmL, kUpperArmR, kForeArmR, kFingerR, kJointCount };
constexpr int kSwordNode = 9;  // rigid attachment under forearm_r, not a joint
constexpr int kMeshNode = 10;  // the skinned mesh, at the scene root

std::vector<NodeSpec> jointSpecs(Vec3 offset) {
    const double h = kHalfSqrt2;
    // Chest: 120° about (1,1,1) (x->y, y->z, z->x): its local +x points up. Head undoes it (world-aligned again).
    // Upper arms: ±90° about the chest's y, so their +x points to the character's left (+x) / right (-x). Forearms:
    // 90° about z (elbows bent forward). finger_r: 180° about x. Every rotation matrix is exactly 0/±1.
    return {
        {"hips", -1, Vec3{0, 1, 0} + offset, {}},
        {"spine", kHips, {0, 0.125, 0}, {}},
        {"chest", kSpine, {0, 0.28125, 0}, {0.5, 0.5, 0.5, 0.5}},
        {"head", kChest, {0.3125, 0, 0}, {-0.5, -0.5, -0.5, 0.5}},
        {"upperarm_l", kChest, {0.1875, 0, 0.25}, {0, -h, 0, h}},
        {"forearm_l", kUpperArmL, {0.28125, 0, 0}, {0, 0, h, h}},
        {"upperarm_r", kChest, {0.1875, 0, -0.25}, {0, h, 0, h}},
        {"forearm_r", kUpperArmR, {0.28125, 0, 0}, {0, 0, h, h}},
        {"finger_r", kForeArmR, {0.1875, 0, 0}, {1, 0, 0, 0}},
    };
}

// The sword: 90° about the forearm's x, 0.3125 m beyond the forearm joint.
NodeSpec swordSpec() { return {"sword_r", kForeArmR, {0.3125, 0, 0}, {kHalfSqrt2, 0, 0, kHalfSqrt2}}; }

// Local shapes (joint frame, m; every number a multiple of 1/128 so positions are exact in float).
struct BoxSpec {
    int joint;
    Vec3 min, max;
};
const std::vector<BoxSpec>& boneBoxes() {
    static const std::vector<BoxSpec> boxes = {
        {kHips, {-0.15625, -0.03125, -0.09375}, {0.15625, 0.15625, 0.09375}},  // 0.3125 x 0.1875 x 0.1875
        {kSpine, {-0.125, 0, -0.078125}, {0.125, 0.25, 0.078125}},             // 0.25 x 0.25 x 0.15625
        {kChest, {0, -0.09375, -0.21875}, {0.25, 0.09375, 0.21875}},           // 0.25 x 0.1875 x 0.4375
        {kUpperArmL, {0, -0.0625, -0.0625}, {0.28125, 0.0625, 0.0625}},
        {kForeArmL, {0, -0.0546875, -0.0546875}, {0.25, 0.0546875, 0.0546875}},
        {kUpperArmR, {0, -0.0625, -0.0625}, {0.28125, 0.0625, 0.0625}},
        {kForeArmR, {0, -0.0546875, -0.0546875}, {0.25, 0.0546875, 0.0546875}},
    };
    return boxes;
}
// Head: right triangular prism, right angle at (x0, y0), legs a along x and b along y, thickness t along z.
constexpr double kHeadX0 = -0.09375, kHeadY0 = 0, kHeadA = 0.1875, kHeadB = 0.25, kHeadZ0 = -0.078125, kHeadT = 0.15625;
// finger_r's triangle in its own frame; inside forearm_r's box once carried into forearm_r's frame.
const std::vector<Vec3> kFingerTriangle = {{-0.03125, -0.03125, -0.03125}, {0.03125, 0.03125, 0}, {0, 0, 0.03125}};
// The sword's box in the sword node's frame; in forearm_r's frame it becomes x in [0.3125, 0.8125],
// |y| <= 0.015625, |z| <= 0.03125.
const Vec3 kSwordMin{0, -0.03125, -0.015625}, kSwordMax{0.5, 0.03125, 0.015625};

struct SkinnedMesh {
    std::vector<Vec3> positions;  // model space (bind pose)
    std::vector<int> joints;      // one joint per vertex, weight 1
    std::vector<std::uint16_t> indices;
};

void appendPart(SkinnedMesh& mesh, const Mat4& world, int joint, const std::vector<Vec3>& local,
                const std::vector<std::array<int, 3>>& triangles) {
    const auto base = static_cast<std::uint16_t>(mesh.positions.size());
    for (const Vec3& p : local) {
        mesh.positions.push_back(transformPoint(world, p));
        mesh.joints.push_back(joint);
    }
    for (const auto& t : triangles) {
        for (int i : t)
            mesh.indices.push_back(static_cast<std::uint16_t>(base + i));
    }
}

// The head prism as two stacked half-height prisms: 9 points, of which the middle ring lies on the vertical edges.
// That gives the head enough distinct points for the default --min-points 8, and checks that points on hull
// edges never become hull vertices (the hull is still the 6-corner prism).
std::vector<Vec3> stackedPrismCorners() {
    std::vector<Vec3> corners;
    for (double z : {kHeadZ0, kHeadZ0 + kHeadT / 2, kHeadZ0 + kHeadT}) {
        corners.push_back({kHeadX0, kHeadY0, z});
        corners.push_back({kHeadX0 + kHeadA, kHeadY0, z});
        corners.push_back({kHeadX0, kHeadY0 + kHeadB, z});
    }
    return corners;
}

std::vector<std::array<int, 3>> stackedPrismTriangles() {
    std::vector<std::array<int, 3>> triangles{{0, 2, 1}, {6, 7, 8}};  // caps -z, +z
    for (int lo : {0, 3}) {
        const int hi = lo + 3;
        // y = y0 side, x = x0 side, hypotenuse; counter-clockwise seen from outside.
        triangles.push_back({lo + 0, lo + 1, hi + 1});
        triangles.push_back({lo + 0, hi + 1, hi + 0});
        triangles.push_back({lo + 0, hi + 0, hi + 2});
        triangles.push_back({lo + 0, hi + 2, lo + 2});
        triangles.push_back({lo + 1, lo + 2, hi + 2});
        triangles.push_back({lo + 1, hi + 2, hi + 1});
    }
    return triangles;
}

// The glTF document of boxman with its root (hips) and the skinned mesh moved by `offset`.
GltfBuilder buildBoxman(Vec3 offset) {
    const std::vector<NodeSpec> specs = jointSpecs(offset);
    const std::vector<Mat4> world = worldMatrices(specs);

    SkinnedMesh mesh;
    for (const BoxSpec& box : boneBoxes()) {
        appendPart(mesh, world[static_cast<std::size_t>(box.joint)], box.joint, boxCorners(box.min, box.max),
                   boxTriangles());
    }
    appendPart(mesh, world[kHead], kHead, stackedPrismCorners(), stackedPrismTriangles());
    appendPart(mesh, world[kFingerR], kFingerR, kFingerTriangle, {{0, 1, 2}});

    GltfBuilder b = characterBuilder();
    const int count = static_cast<int>(mesh.positions.size());
    std::string positions, joints, weights, indices;
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        for (int axis = 0; axis < 3; ++axis)
            appendValue(positions, exactFloat(mesh.positions[v][axis], "position"));
        appendValue<std::uint8_t>(joints, static_cast<std::uint8_t>(mesh.joints[v]));
        for (int k = 0; k < 3; ++k)
            appendValue<std::uint8_t>(joints, 0);
        appendValue<float>(weights, 1.0f);
        for (int k = 0; k < 3; ++k)
            appendValue<float>(weights, 0.0f);
    }
    for (std::uint16_t i : mesh.indices)
        appendValue(indices, i);
    std::vector<double> min, max;
    pointBounds(mesh.positions, min, max);
    const int position_accessor =
        b.addAccessor(b.addBufferView(positions, kArrayBuffer), 0, kFloat, count, "VEC3", false, min, max);
    const int joints_accessor = b.addAccessor(b.addBufferView(joints, kArrayBuffer), 0, kUnsignedByte, count, "VEC4");
    const int weights_accessor = b.addAccessor(b.addBufferView(weights, kArrayBuffer), 0, kFloat, count, "VEC4");
    const int index_accessor = b.addAccessor(b.addBufferView(indices, kElementArrayBuffer), 0, kUnsignedShort,
                                             static_cast<int>(mesh.indices.size()), "SCALAR");

    // The sword: a plain mesh in the sword node's own frame.
    std::string sword_positions, sword_indices;
    const std::vector<Vec3> sword_corners = boxCorners(kSwordMin, kSwordMax);
    for (const Vec3& p : sword_corners) {
        for (int axis = 0; axis < 3; ++axis)
            appendValue(sword_positions, exactFloat(p[axis], "position"));
    }
    for (const auto& t : boxTriangles()) {
        for (int i : t)
            appendValue(sword_indices, static_cast<std::uint16_t>(i));
    }
    pointBounds(sword_corners, min, max);
    const int sword_position_accessor =
        b.addAccessor(b.addBufferView(sword_positions, kArrayBuffer), 0, kFloat, 8, "VEC3", false, min, max);
    const int sword_index_accessor =
        b.addAccessor(b.addBufferView(sword_indices, kElementArrayBuffer), 0, kUnsignedShort, 36, "SCALAR");

    std::vector<Mat4> inverse_binds;
    for (const Mat4& m : world) {
        Mat4 inverse;
        invertAffine(m, inverse);  // rotations are exact 0/±1 matrices: always invertible, exact
        inverse_binds.push_back(inverse);
    }
    const int ibm_accessor =
        b.addAccessor(b.addBufferView(matrixBytes(inverse_binds), 0), 0, kFloat, kJointCount, "MAT4");

    for (int j = 0; j < kJointCount; ++j) {
        Json node = nodeJson(specs[static_cast<std::size_t>(j)]);
        Json children = Json::array();
        for (int c = 0; c < kJointCount; ++c) {
            if (specs[static_cast<std::size_t>(c)].parent == j) children.push_back(c);
        }
        if (j == kForeArmR) children.push_back(kSwordNode);
        if (!children.empty()) node["children"] = children;
        b.doc["nodes"].push_back(node);
    }
    Json sword = nodeJson(swordSpec());
    sword["mesh"] = 1;
    b.doc["nodes"].push_back(sword);
    b.doc["nodes"].push_back(Json{{"name", "boxman_mesh"}, {"mesh", 0}, {"skin", 0}});
    b.doc["scenes"][0]["nodes"] = Json::array({kHips, kMeshNode});

    Json attributes;
    attributes["POSITION"] = position_accessor;
    attributes["JOINTS_0"] = joints_accessor;
    attributes["WEIGHTS_0"] = weights_accessor;
    b.doc["meshes"].push_back(
        Json{{"name", "boxman_body"},
             {"primitives", Json::array({Json{{"attributes", attributes}, {"indices", index_accessor}}})}});
    b.doc["meshes"].push_back(
        Json{{"name", "sword"},
             {"primitives", Json::array({Json{{"attributes", Json{{"POSITION", sword_position_accessor}}},
                                              {"indices", sword_index_accessor}}})}});
    Json skin_joints = Json::array();
    for (int j = 0; j < kJointCount; ++j)
        skin_joints.push_back(j);
    b.doc["skins"].push_back(Json{
        {"name", "boxman_skin"}, {"inverseBindMatrices", ibm_accessor}, {"skeleton", kHips}, {"joints", skin_joints}});
    return b;
}

std::vector<ExpectedBody> expectedBodies() {
    const std::vector<NodeSpec> specs = jointSpecs({});
    std::vector<ExpectedBody> bodies;
    // Body order = joint order (finger_r merges away); parents index into this list.
    const int body_parent[kJointCount] = {-1, 0, 1, 2, 2, 4, 2, 6, -1};
    for (const BoxSpec& box : boneBoxes()) {
        ExpectedBody body;
        body.name = specs[static_cast<std::size_t>(box.joint)].name;
        body.node = box.joint;
        body.joint = box.joint;
        body.parent = body_parent[box.joint];
        body.points = 8;
        body.solid = "box";
        body.hull_vertices = boxCorners(box.min, box.max);
        body.hull_faces = 6;
        body.moments = boxMoments(box.min, box.max);
        bodies.push_back(body);
    }
    ExpectedBody head;
    head.name = "head";
    head.node = head.joint = kHead;
    head.parent = body_parent[kHead];
    head.points = 9;
    head.solid = "right triangular prism";
    head.hull_vertices = rightPrismCorners(kHeadX0, kHeadY0, kHeadA, kHeadB, kHeadZ0, kHeadT);
    head.hull_faces = 5;
    head.moments = rightPrismMoments(kHeadX0, kHeadY0, kHeadA, kHeadB, kHeadZ0, kHeadT);
    bodies.insert(bodies.begin() + kHead, head);

    // forearm_r: its box, the sword (8 points, carried from the sword node into forearm_r's frame) and finger_r's
    // merged triangle (3 points, strictly inside the box). The hull is the box x in [0, 0.25] joined to the
    // prismatoid from the box's +x face (half-sizes 0.0546875) to the sword's far face at x = 0.8125 (half-sizes
    // 0.015625 in y, 0.03125 in z); the sword's near face and the finger lie strictly inside.
    ExpectedBody& forearm = bodies[kForeArmR];
    const BoxSpec& box = boneBoxes()[6];
    const double sword_far = 0.3125 + kSwordMax.x, sword_hy = -kSwordMin.z, sword_hz = kSwordMax.y;
    forearm.merged_nodes = {kFingerR};
    forearm.points = 8 + 8 + 3;
    forearm.solid = "box + prismatoid (forearm box, sword attachment, merged finger_r inside)";
    forearm.hull_vertices = boxCorners(box.min, box.max);
    for (int k = 0; k < 4; ++k) {
        forearm.hull_vertices.push_back({sword_far, (k & 1) ? sword_hy : -sword_hy, (k & 2) ? sword_hz : -sword_hz});
    }
    forearm.hull_faces = 10;  // 5 box faces, 4 trapezoids, the sword's far face
    forearm.moments = addMoments(boxMoments(box.min, box.max),
                                 prismatoidMoments(box.max.x, sword_far, box.max.y, box.max.z, sword_hy, sword_hz));
    return bodies;
}

std::string expectedText(const std::string& file, const std::vector<std::string>& same_as) {
    Json doc;
    doc["file"] = file;
    doc["sameBodiesAs"] = same_as;
    doc["settings"] = {{"assign", "dominant"}, {"minPoints", 8}, {"minSize", 0}, {"density", kDensity}};
    doc["frame"] = "joint";
    Json bodies = Json::array();
    for (const ExpectedBody& body : expectedBodies())
        bodies.push_back(expectedBodyJson(body, kDensity));
    doc["bodies"] = bodies;
    doc["mergedJoints"] = Json::array(
        {Json{{"name", "finger_r"}, {"node", kFingerR}, {"joint", kFingerR}, {"into", "forearm_r"}, {"points", 3}}});
    doc["rigidAttachments"] = Json::array(
        {Json{{"name", "sword_r"}, {"node", kSwordNode}, {"mesh", 1}, {"joint", "forearm_r"}, {"points", 8}}});
    doc["notes"] =
        "hullVertices are a set (order not significant); inertia is about centerOfMass in joint axes, kg m^2, at "
        "density 1000 kg/m^3. Written from closed forms by tools/gen_testdata (solids.cpp).";
    return doc.dump(1) + "\n";
}

}  // namespace

std::vector<OutputFile> makeBoxman() {
    const GltfBuilder boxman = buildBoxman({});
    const GltfBuilder offset = buildBoxman({10000, 0, -5000});
    return {
        {"boxman.gltf", boxman.gltfText("boxman.bin", true)},
        {"boxman.bin", boxman.bin},
        {"boxman.glb", boxman.glb()},
        {"boxman_offset.glb", offset.glb()},
        {"expected/boxman.json", expectedText("boxman.gltf", {"boxman.glb"})},
        {"expected/boxman_offset.json", expectedText("boxman_offset.glb", {"boxman.gltf", "boxman.glb"})},
    };
}

}  // namespace proxycook::gen
