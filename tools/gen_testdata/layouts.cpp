// layouts: a 3-joint character whose two primitives exercise glTF storage variety (interleaved attributes, strided
// views, normalized unsigned-byte weights, a second JOINTS/WEIGHTS set, a sparse accessor, indices at a byteOffset,
// a TRIANGLE_STRIP, a base64 data: URI buffer). Each bone owns one box, so a reader that gets any of these wrong
// produces a visibly wrong body.
#include "characters.h"

namespace proxycook::gen {

namespace {

constexpr double kDensity = 1000;
enum Joint { kBase, kMid, kTip, kJointCount };
constexpr int kMeshNode = 3;

std::vector<NodeSpec> jointSpecs() {
    return {
        {"base", -1, {0.5, 0, 0.25}, {}},
        {"mid", kBase, {0, 0.5, 0}, {0, 1, 0, 0}},  // 180° about y
        {"tip", kMid, {0, 0.375, 0}, {}},
    };
}

struct BoxSpec {
    int joint;
    Vec3 min, max;
};
const BoxSpec kBoxes[kJointCount] = {
    {kBase, {-0.125, 0, -0.125}, {0.125, 0.125, 0.125}},
    {kMid, {-0.0625, 0, -0.0625}, {0.0625, 0.375, 0.0625}},
    {kTip, {-0.0625, 0, -0.03125}, {0.125, 0.125, 0.03125}},
};

// Primitive 0 stores mid's four top corners (box corners 2, 3, 6, 7: vertices 10, 11, 14, 15) 1 m too high in the
// base bufferView; its sparse substitution restores them. A reader ignoring sparse gets a 1.375 m tall mid box.
constexpr std::uint8_t kSparseIndices[] = {10, 11, 14, 15};
constexpr double kSparseBias = 1.0;

// A closed box as one 14-index triangle strip over boxCorners' numbering; every strip triangle (with the strip's
// alternating winding applied) is counter-clockwise seen from outside and lies in a box face, two per face.
constexpr std::uint8_t kBoxStrip[] = {0, 1, 4, 5, 7, 1, 3, 0, 2, 4, 6, 7, 2, 3};

// Normalized unsigned-byte weights per vertex of primitive 0: sets 0 and 1 together sum to exactly 255.
struct Influence {
    std::uint8_t joints0[4], weights0[4], joints1[4], weights1[4];
};
constexpr Influence kBaseInfluence = {{kBase, 0, 0, 0}, {204, 0, 0, 0}, {kMid, 0, 0, 0}, {51, 0, 0, 0}};
constexpr Influence kMidInfluence = {{kMid, 0, 0, 0}, {153, 0, 0, 0}, {kBase, kTip, 0, 0}, {51, 51, 0, 0}};

}  // namespace

std::vector<OutputFile> makeLayouts() {
    const std::vector<NodeSpec> specs = jointSpecs();
    const std::vector<Mat4> world = worldMatrices(specs);
    GltfBuilder b = characterBuilder();

    // ---- primitive 0: base + mid boxes, interleaved POSITION | JOINTS_0 | WEIGHTS_0 | JOINTS_1 | WEIGHTS_1.
    constexpr int kStride = 12 + 4 + 4 + 4 + 4;
    std::vector<Vec3> true_positions, stored_positions;
    std::string interleaved;
    for (int bone : {kBase, kMid}) {
        const Influence& influence = bone == kBase ? kBaseInfluence : kMidInfluence;
        for (const Vec3& local : boxCorners(kBoxes[bone].min, kBoxes[bone].max)) {
            const Vec3 p = transformPoint(world[static_cast<std::size_t>(bone)], local);
            const int vertex = static_cast<int>(true_positions.size());
            bool is_sparse = false;
            for (std::uint8_t s : kSparseIndices)
                is_sparse = is_sparse || s == vertex;
            const Vec3 stored = is_sparse ? p + Vec3{0, kSparseBias, 0} : p;
            true_positions.push_back(p);
            stored_positions.push_back(stored);
            for (int axis = 0; axis < 3; ++axis)
                appendValue(interleaved, exactFloat(stored[axis], "position"));
            for (std::uint8_t v : influence.joints0)
                appendValue(interleaved, v);
            for (std::uint8_t v : influence.weights0)
                appendValue(interleaved, v);
            for (std::uint8_t v : influence.joints1)
                appendValue(interleaved, v);
            for (std::uint8_t v : influence.weights1)
                appendValue(interleaved, v);
        }
    }
    const int count0 = static_cast<int>(true_positions.size());
    const int interleaved_view = b.addBufferView(interleaved, kArrayBuffer, kStride);
    std::vector<double> min, max;
    pointBounds(true_positions, min, max);  // min/max describe the values after sparse substitution
    const int position0 = b.addAccessor(interleaved_view, 0, kFloat, count0, "VEC3", false, min, max);
    const int joints0 = b.addAccessor(interleaved_view, 12, kUnsignedByte, count0, "VEC4");
    const int weights0 = b.addAccessor(interleaved_view, 16, kUnsignedByte, count0, "VEC4", true);
    const int joints1 = b.addAccessor(interleaved_view, 20, kUnsignedByte, count0, "VEC4");
    const int weights1 = b.addAccessor(interleaved_view, 24, kUnsignedByte, count0, "VEC4", true);

    std::string sparse_indices(std::begin(kSparseIndices), std::end(kSparseIndices)), sparse_values;
    for (std::uint8_t i : kSparseIndices) {
        for (int axis = 0; axis < 3; ++axis)
            appendValue(sparse_values, exactFloat(true_positions[i][axis], "position"));
    }
    const int sparse_index_view = b.addBufferView(sparse_indices, 0);
    const int sparse_value_view = b.addBufferView(sparse_values, 0);
    b.accessor(position0)["sparse"] = {
        {"count", std::size(kSparseIndices)},
        {"indices", {{"bufferView", sparse_index_view}, {"componentType", kUnsignedByte}}},
        {"values", {{"bufferView", sparse_value_view}}}};

    // Indices: unsigned short, preceded in their view by two 0xFFFF words the accessor skips with byteOffset 4.
    std::string index_bytes;
    appendValue<std::uint16_t>(index_bytes, 0xFFFF);
    appendValue<std::uint16_t>(index_bytes, 0xFFFF);
    int index_count0 = 0;
    for (int box = 0; box < 2; ++box) {
        for (const auto& t : boxTriangles()) {
            for (int i : t)
                appendValue(index_bytes, static_cast<std::uint16_t>(box * 8 + i));
            index_count0 += 3;
        }
    }
    const int indices0 =
        b.addAccessor(b.addBufferView(index_bytes, kElementArrayBuffer), 4, kUnsignedShort, index_count0, "SCALAR");

    // ---- primitive 1: tip box as a TRIANGLE_STRIP; float positions, unsigned-short joints, float weights.
    std::vector<Vec3> tip_positions;
    std::string position_bytes, joint_bytes, weight_bytes;
    for (const Vec3& local : boxCorners(kBoxes[kTip].min, kBoxes[kTip].max)) {
        const Vec3 p = transformPoint(world[kTip], local);
        tip_positions.push_back(p);
        for (int axis = 0; axis < 3; ++axis)
            appendValue(position_bytes, exactFloat(p[axis], "position"));
        for (std::uint16_t j : {std::uint16_t{kTip}, std::uint16_t{kMid}, std::uint16_t{0}, std::uint16_t{0}}) {
            appendValue(joint_bytes, j);
        }
        for (float w : {0.75f, 0.25f, 0.0f, 0.0f})
            appendValue(weight_bytes, w);
    }
    pointBounds(tip_positions, min, max);
    const int position1 =
        b.addAccessor(b.addBufferView(position_bytes, kArrayBuffer), 0, kFloat, 8, "VEC3", false, min, max);
    const int joints1b = b.addAccessor(b.addBufferView(joint_bytes, kArrayBuffer), 0, kUnsignedShort, 8, "VEC4");
    const int weights1b = b.addAccessor(b.addBufferView(weight_bytes, kArrayBuffer), 0, kFloat, 8, "VEC4");
    std::string strip(std::begin(kBoxStrip), std::end(kBoxStrip));
    const int indices1 = b.addAccessor(b.addBufferView(strip, kElementArrayBuffer), 0, kUnsignedByte,
                                       static_cast<int>(strip.size()), "SCALAR");

    std::vector<Mat4> inverse_binds;
    for (const Mat4& m : world) {
        Mat4 inverse;
        invertAffine(m, inverse);
        inverse_binds.push_back(inverse);
    }
    const int ibm = b.addAccessor(b.addBufferView(matrixBytes(inverse_binds), 0), 0, kFloat, kJointCount, "MAT4");

    for (int j = 0; j < kJointCount; ++j) {
        Json node = nodeJson(specs[static_cast<std::size_t>(j)]);
        if (j + 1 < kJointCount) node["children"] = Json::array({j + 1});
        b.doc["nodes"].push_back(node);
    }
    b.doc["nodes"].push_back(Json{{"name", "layouts_mesh"}, {"mesh", 0}, {"skin", 0}});
    b.doc["scenes"][0]["nodes"] = Json::array({kBase, kMeshNode});
    Json p0, p1;
    p0["attributes"] = {{"POSITION", position0},
                        {"JOINTS_0", joints0},
                        {"WEIGHTS_0", weights0},
                        {"JOINTS_1", joints1},
                        {"WEIGHTS_1", weights1}};
    p0["indices"] = indices0;
    p1["attributes"] = {{"POSITION", position1}, {"JOINTS_0", joints1b}, {"WEIGHTS_0", weights1b}};
    p1["indices"] = indices1;
    p1["mode"] = kModeTriangleStrip;
    b.doc["meshes"].push_back(Json{{"name", "layouts_body"}, {"primitives", Json::array({p0, p1})}});
    b.doc["skins"].push_back(
        Json{{"name", "layouts_skin"}, {"inverseBindMatrices", ibm}, {"joints", Json::array({0, 1, 2})}});

    // ---- expectation: one box per joint, no merges (8 points each >= --min-points 8).
    Json doc;
    doc["file"] = "layouts.gltf";
    doc["sameBodiesAs"] = Json::array();
    doc["settings"] = {{"assign", "dominant"}, {"minPoints", 8}, {"minSize", 0}, {"density", kDensity}};
    doc["frame"] = "joint";
    Json bodies = Json::array();
    for (int j = 0; j < kJointCount; ++j) {
        ExpectedBody body;
        body.name = specs[static_cast<std::size_t>(j)].name;
        body.node = body.joint = j;
        body.parent = j - 1;
        body.points = 8;
        body.solid = "box";
        body.hull_vertices = boxCorners(kBoxes[j].min, kBoxes[j].max);
        body.hull_faces = 6;
        body.moments = boxMoments(kBoxes[j].min, kBoxes[j].max);
        bodies.push_back(expectedBodyJson(body, kDensity));
    }
    doc["bodies"] = bodies;
    doc["mergedJoints"] = Json::array();
    doc["rigidAttachments"] = Json::array();
    doc["notes"] =
        "Dominant weights: base vertices 204/255 base + 51/255 mid (set 1); mid vertices 153/255 mid + 51/255 base "
        "+ 51/255 tip; tip vertices 0.75 tip + 0.25 mid. --assign threshold with --weight-threshold 0.5 gives the "
        "same bodies. mid's top corners come from the sparse substitution (ignoring it makes mid 1.375 m tall).";
    return {
        {"layouts.gltf", b.gltfText(dataUri(b.bin), true)},
        {"expected/layouts.json", doc.dump(1) + "\n"},
    };
}

}  // namespace proxycook::gen
