// loadScene on glTF files assembled in the test: decoding, modes, skins, nodes and every refusal at the boundary.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>

#include "gltf_builder/gltf_builder.h"
#include "io/gltf_container.h"
#include "io/scene.h"
#include "io/sha256.h"
#include "support/test_env.h"

namespace proxycook {
namespace {

using gltf_builder::GltfBuilder;
using gltf_builder::GltfFormat;
using nlohmann::json;
namespace fs = std::filesystem;

constexpr GltfFormat kAllFormats[] = {GltfFormat::DataUri, GltfFormat::ExternalBin, GltfFormat::Glb};

const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

// One node drawing one triangle mesh (non-indexed unless indices are given).
GltfBuilder makeTriangleScene(const std::vector<float>& positions = kTriangle) {
    GltfBuilder b;
    const int pos = b.addPositions(positions);
    b.addMesh({{"attributes", {{"POSITION", pos}}}}, "Tri");
    b.addNode({{"mesh", 0}, {"name", "root"}});
    return b;
}

Result<Scene> loadBuilt(const GltfBuilder& b, const std::string& label, GltfFormat format = GltfFormat::DataUri,
                        const LoadOptions& options = {}) {
    const fs::path dir = test::makeTempDir(label);
    return loadScene(b.write(dir, "scene", format).string(), options);
}

void expectError(const Result<Scene>& r, ErrorKind kind, const std::string& where_part, const std::string& what_part) {
    ASSERT_FALSE(r.ok()) << "expected an error containing '" << what_part << "'";
    EXPECT_EQ(int(r.error().kind), int(kind)) << r.error().message();
    EXPECT_NE(r.error().where.find(where_part), std::string::npos) << r.error().message();
    EXPECT_NE(r.error().what.find(what_part), std::string::npos) << r.error().message();
    EXPECT_FALSE(r.error().file.empty());
}

// Nesting is counted outside strings only: 256 levels of extras load, 257 are refused before tinygltf (which copies
// extras recursively) sees them; brackets inside a string do not count; a node's collider extension marks it.
TEST(LoadScene, JsonNestingLimitAndColliderMarks) {
    auto nested = [](int depth) {
        json value = json::array();
        for (int k = 1; k < depth; ++k)
            value = json::array({value});
        return value;
    };
    GltfBuilder b = makeTriangleScene();
    b.doc["nodes"][0]["name"] = std::string(5000, '[') + "\\\"{";
    b.doc["extras"] = nested(255);  // + the root object = 256 levels
    for (GltfFormat format : kAllFormats) {
        auto ok = loadBuilt(b, "io-nesting-ok", format);
        ASSERT_TRUE(ok.ok()) << ok.error().message();
        EXPECT_FALSE(ok->nodes[0].collision_geometry);
    }
    b.doc["extras"] = nested(256);
    for (GltfFormat format : kAllFormats)
        expectError(loadBuilt(b, "io-nesting-deep", format), ErrorKind::InvalidInput, "JSON",
                    "nested more than 256 levels");

    GltfBuilder c = makeTriangleScene();
    c.addNode({{"name", "hull"}, {"mesh", 0}});
    c.addNode({{"name", "body"},
               {"extensions", {{"KHR_physics_rigid_bodies", {{"collider", {{"geometry", {{"node", 1}}}}}}}}}});
    c.addNode({{"name", "omi"}, {"mesh", 0}, {"extensions", {{"OMI_physics_body", {{"trigger", {{"shape", 0}}}}}}}});
    c.addNode({{"name", "motion only"},
               {"mesh", 0},
               {"extensions", {{"KHR_physics_rigid_bodies", {{"motion", json::object()}}}}}});
    auto marked = loadBuilt(c, "io-collider-marks");
    ASSERT_TRUE(marked.ok()) << marked.error().message();
    std::vector<bool> flags;
    for (const SceneNode& node : marked->nodes)
        flags.push_back(node.collision_geometry);
    EXPECT_EQ(flags, (std::vector<bool>{false, true, true, true, false}));
}

TEST(LoadScene, AllThreeFormatsGiveTheSameSceneAndRecordFiles) {
    GltfBuilder b = makeTriangleScene();
    const fs::path dir = test::makeTempDir("io-formats");
    std::vector<Scene> scenes;
    for (GltfFormat format : kAllFormats) {
        const fs::path path = b.write(dir, "tri" + std::to_string(int(format)), format);
        auto r = loadScene(path.string());
        ASSERT_TRUE(r.ok()) << r.error().message();
        EXPECT_EQ(r->file, path.string());
        EXPECT_EQ(r->sha256, computeSha256Hex(test::readFile(path)));
        ASSERT_GE(r->files_read.size(), 1u);
        EXPECT_EQ(r->files_read[0], path.string());
        if (format == GltfFormat::ExternalBin) {
            ASSERT_EQ(r->files_read.size(), 2u);
            EXPECT_EQ(fs::path(r->files_read[1]).filename(), "tri1.bin");
        } else {
            EXPECT_EQ(r->files_read.size(), 1u);
        }
        scenes.push_back(std::move(r.value()));
    }
    for (const Scene& s : scenes) {
        ASSERT_EQ(s.meshes.size(), 1u);
        ASSERT_EQ(s.meshes[0].primitives.size(), 1u);
        const ScenePrimitive& p = s.meshes[0].primitives[0];
        EXPECT_EQ(p.positions, (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
        EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2}));  // non-indexed: 0..n-1
        EXPECT_EQ(p.influences_per_vertex, 0);
        EXPECT_EQ(s.meshes[0].name, "Tri");
        ASSERT_EQ(s.nodes.size(), 1u);
        EXPECT_EQ(s.nodes[0].mesh, 0);
        EXPECT_EQ(s.nodes[0].name, "root");
    }
}

// Each componentType as POSITION (KHR_mesh_quantization allows all of them), normalized and not, against the
// glTF 2.0 §3.11 formulas computed here independently.
TEST(LoadScene, EveryComponentTypeNormalizedAndNot) {
    struct Case {
        int type;
        std::string bytes;
        std::vector<double> raw;
        double divisor;
        bool is_signed;
    };
    const std::vector<int8_t> i8 = {-128, -127, 0, 1, 64, 127, 5, -5, 100};
    const std::vector<uint8_t> u8 = {0, 1, 128, 255, 7, 200, 3, 4, 254};
    const std::vector<int16_t> i16 = {-32768, -32767, 0, 1, 1000, 32767, -2, 3, 400};
    const std::vector<uint16_t> u16 = {0, 1, 32768, 65535, 9, 60000, 11, 12, 13};
    const std::vector<uint32_t> u32 = {0, 1, 4294967295u, 100000, 5, 6, 7, 8, 9};
    auto raw = [](const auto& v) { return std::vector<double>(v.begin(), v.end()); };
    const std::vector<Case> cases = {
        {gltf_builder::kByte, gltf_builder::toBytes(i8), raw(i8), 127.0, true},
        {gltf_builder::kUnsignedByte, gltf_builder::toBytes(u8), raw(u8), 255.0, false},
        {gltf_builder::kShort, gltf_builder::toBytes(i16), raw(i16), 32767.0, true},
        {gltf_builder::kUnsignedShort, gltf_builder::toBytes(u16), raw(u16), 65535.0, false},
        {gltf_builder::kUnsignedInt, gltf_builder::toBytes(u32), raw(u32), 4294967295.0, false},
    };
    for (const Case& c : cases) {
        for (bool normalized : {false, true}) {
            GltfBuilder b;
            b.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
            b.doc["extensionsUsed"] = {"KHR_mesh_quantization"};
            const int view = b.addBufferView(c.bytes);
            const int pos = b.addAccessor(view, 0, c.type, 3, "VEC3", normalized);
            b.addMesh({{"attributes", {{"POSITION", pos}}}});
            b.addNode({{"mesh", 0}});
            auto r = loadBuilt(b, "io-ctype");
            ASSERT_TRUE(r.ok()) << c.type << " " << r.error().message();
            const auto& p = r->meshes[0].primitives[0].positions;
            ASSERT_EQ(p.size(), 3u);
            for (int i = 0; i < 9; ++i) {
                double expected = c.raw[size_t(i)];
                if (normalized) expected = c.is_signed ? std::max(expected / c.divisor, -1.0) : expected / c.divisor;
                EXPECT_EQ(p[size_t(i / 3)][i % 3], expected) << "type " << c.type << " component " << i;
            }
        }
    }
    // FLOAT, with a value a float represents exactly.
    auto r = loadBuilt(makeTriangleScene({0.5f, -2.25f, 1e-3f, 3, 4, 5, 6, 7, 8}), "io-float");
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r->meshes[0].primitives[0].positions[0].y, -2.25);
    EXPECT_EQ(r->meshes[0].primitives[0].positions[0].z, double(1e-3f));
}

TEST(LoadScene, InterleavedStrideAndByteOffsets) {
    // One view, stride 20: [pad 4 bytes][float3 position][uint8 x4 joints]... with the view starting 8 bytes into
    // the buffer, the position accessor at byteOffset 4 and the joints accessor at byteOffset 16.
    GltfBuilder b;
    b.addBufferView(std::string(8, '\x7f'));  // padding view so the interleaved view's byteOffset is non-zero
    std::string bytes;
    const std::vector<std::array<float, 3>> pos = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
    for (int v = 0; v < 3; ++v) {
        bytes += std::string(4, '\x55');
        bytes += std::string(reinterpret_cast<const char*>(pos[size_t(v)].data()), 12);
        bytes += {char(v), 0, 0, 0};
    }
    const int view = b.addBufferView(bytes, 0, 20);
    const int p = b.addAccessor(view, 4, gltf_builder::kFloat, 3, "VEC3");
    const int j = b.addAccessor(view, 16, gltf_builder::kUnsignedByte, 3, "VEC4");
    const int w = b.addData(std::vector<float>{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, gltf_builder::kFloat, "VEC4", 4);
    b.addMesh({{"attributes", {{"POSITION", p}, {"JOINTS_0", j}, {"WEIGHTS_0", w}}}});
    b.doc["skins"] = {{{"joints", {0, 1, 2}}}};
    b.addNode({{"mesh", 0}, {"skin", 0}, {"children", {1, 2}}});
    b.addNode(json::object());
    b.addNode(json::object());
    for (GltfFormat format : kAllFormats) {
        auto r = loadBuilt(b, "io-interleaved", format);
        ASSERT_TRUE(r.ok()) << r.error().message();
        const ScenePrimitive& prim = r->meshes[0].primitives[0];
        EXPECT_EQ(prim.positions, (std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}}));
        ASSERT_EQ(prim.influences_per_vertex, 4);
        EXPECT_EQ(prim.joints, (std::vector<uint32_t>{0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0}));
    }
}

TEST(LoadScene, SparseAccessorWithAndWithoutBufferView) {
    for (bool with_base : {true, false}) {
        GltfBuilder b;
        const int base_view =
            b.addBufferView(gltf_builder::toBytes(std::vector<float>{1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4}));
        const int idx_view = b.addBufferView(gltf_builder::toBytes(std::vector<uint16_t>{1, 3}));
        const int val_view = b.addBufferView(gltf_builder::toBytes(std::vector<float>{10, 11, 12, 40, 41, 42}));
        const int pos = b.addAccessor(with_base ? base_view : -1, 0, gltf_builder::kFloat, 4, "VEC3");
        b.doc["accessors"][size_t(pos)]["sparse"] = {
            {"count", 2},
            {"indices", {{"bufferView", idx_view}, {"componentType", gltf_builder::kUnsignedShort}}},
            {"values", {{"bufferView", val_view}}}};
        const int idx = b.addIndices({0, 1, 2, 0, 2, 3});
        b.addMesh({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
        b.addNode({{"mesh", 0}});
        auto r = loadBuilt(b, "io-sparse");
        ASSERT_TRUE(r.ok()) << r.error().message();
        const auto& p = r->meshes[0].primitives[0].positions;
        const std::vector<Vec3> expected = with_base
                                               ? std::vector<Vec3>{{1, 1, 1}, {10, 11, 12}, {3, 3, 3}, {40, 41, 42}}
                                               : std::vector<Vec3>{{0, 0, 0}, {10, 11, 12}, {0, 0, 0}, {40, 41, 42}};
        EXPECT_EQ(p, expected) << (with_base ? "with" : "without") << " base bufferView";
    }
}

TEST(LoadScene, StripAndFanBecomeListsKeepingOrientation) {
    const std::vector<float> six = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0, 1, 2, 0};
    struct Case {
        int mode;
        std::vector<uint32_t> order;  // indices accessor, empty = non-indexed
        std::vector<uint32_t> expected;
    };
    const std::vector<Case> cases = {
        // Strip 0 1 2 3 4 5: {0,1,2} {1,3,2} {2,3,4} {3,5,4} (glTF 2.0 §3.7.2.1).
        {5, {}, {0, 1, 2, 1, 3, 2, 2, 3, 4, 3, 5, 4}},
        {5, {5, 4, 3, 2}, {5, 4, 3, 4, 2, 3}},
        // Fan 0 1 2 3 4: {1,2,0} {2,3,0} {3,4,0}.
        {6, {}, {1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5, 0}},
        {6, {3, 0, 1, 2}, {0, 1, 3, 1, 2, 3}},
        {4, {0, 1, 2, 2, 1, 3}, {0, 1, 2, 2, 1, 3}},
        {5, {0, 1}, {}},  // fewer than 3 vertices: no triangle
    };
    for (const Case& c : cases) {
        GltfBuilder b;
        const int pos = b.addPositions(six);
        json prim = {{"attributes", {{"POSITION", pos}}}, {"mode", c.mode}};
        if (!c.order.empty()) prim["indices"] = b.addIndices(c.order);
        b.addMesh(prim);
        b.addNode({{"mesh", 0}});
        auto r = loadBuilt(b, "io-modes");
        ASSERT_TRUE(r.ok()) << r.error().message();
        EXPECT_EQ(r->meshes[0].primitives[0].indices, c.expected) << "mode " << c.mode;
    }
}

TEST(LoadScene, NonTriangleModesAndMissingPositionAreSkippedWithWarnings) {
    GltfBuilder b;
    const int pos = b.addPositions(kTriangle);
    b.doc["meshes"] = {{{"name", "Mixed"},
                        {"primitives",
                         {{{"attributes", {{"POSITION", pos}}}, {"mode", 1}},
                          {{"attributes", {{"NORMAL", pos}}}},
                          {{"attributes", {{"POSITION", pos}}}}}}}};
    b.addNode({{"mesh", 0}});
    auto r = loadBuilt(b, "io-skip");
    ASSERT_TRUE(r.ok()) << r.error().message();
    ASSERT_EQ(r->meshes[0].primitives.size(), 1u);
    EXPECT_EQ(r->meshes[0].primitives[0].index, 2);
    ASSERT_EQ(r->warnings.size(), 2u);
    EXPECT_EQ(r->warnings[0].code, "primitive-skipped");
    EXPECT_NE(r->warnings[0].message.find("mesh 0 'Mixed' primitive 0"), std::string::npos);
    EXPECT_NE(r->warnings[0].message.find("LINES"), std::string::npos);
    EXPECT_EQ(r->warnings[1].code, "primitive-skipped");
    EXPECT_NE(r->warnings[1].message.find("primitive 1"), std::string::npos);
    EXPECT_NE(r->warnings[1].message.find("POSITION"), std::string::npos);
}

// Two JOINTS/WEIGHTS sets: 8 influences per vertex in set order; vertex 1 sums to 0.5 and vertex 2 to 2, so
// exactly two vertices are renormalised and one warning names the count.
GltfBuilder makeSkinnedScene(const std::vector<float>& weights0, const std::vector<uint8_t>& joints0 = {}) {
    GltfBuilder b;
    const int pos = b.addPositions(kTriangle);
    const std::vector<uint8_t> j0 =
        joints0.empty() ? std::vector<uint8_t>{0, 1, 2, 3, 1, 2, 3, 0, 2, 3, 0, 1} : joints0;
    const int ja = b.addData(j0, gltf_builder::kUnsignedByte, "VEC4", 4);
    const int wa = b.addData(weights0, gltf_builder::kFloat, "VEC4", 4);
    const int jb =
        b.addData(std::vector<uint16_t>{3, 3, 3, 3, 0, 0, 0, 0, 1, 1, 1, 1}, gltf_builder::kUnsignedShort, "VEC4", 4);
    const int wb = b.addData(std::vector<uint8_t>{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 255}, gltf_builder::kUnsignedByte,
                             "VEC4", 4, true);
    b.addMesh(
        {{"attributes", {{"POSITION", pos}, {"JOINTS_0", ja}, {"WEIGHTS_0", wa}, {"JOINTS_1", jb}, {"WEIGHTS_1", wb}}}},
        "Body");
    b.doc["skins"] = {{{"name", "Armature"}, {"joints", {1, 2, 3, 4}}}};
    b.addNode({{"mesh", 0}, {"skin", 0}, {"name", "body"}});
    b.addNode({{"name", "hips"}, {"children", {2, 3, 4}}});
    for (int i = 0; i < 3; ++i)
        b.addNode({{"name", "bone" + std::to_string(i)}});
    return b;
}

TEST(LoadScene, MultipleJointWeightSetsAndRenormalisation) {
    auto r = loadBuilt(makeSkinnedScene({1, 0, 0, 0, 0.25f, 0.25f, 0, 0, 0.5f, 0.5f, 0, 0}), "io-skin");
    ASSERT_TRUE(r.ok()) << r.error().message();
    const ScenePrimitive& p = r->meshes[0].primitives[0];
    ASSERT_EQ(p.influences_per_vertex, 8);
    EXPECT_EQ(p.joints,
              (std::vector<uint32_t>{0, 1, 2, 3, 3, 3, 3, 3, 1, 2, 3, 0, 0, 0, 0, 0, 2, 3, 0, 1, 1, 1, 1, 1}));
    // Vertex 0 sums to 1 (kept); vertex 1 sums to 0.5 (doubled); vertex 2 sums to 0.5 + 0.5 + 1 = 2 (halved).
    const std::vector<double> expected = {1, 0, 0, 0, 0,    0,    0, 0, 0.5, 0.5, 0, 0,
                                          0, 0, 0, 0, 0.25, 0.25, 0, 0, 0,   0,   0, 0.5};
    ASSERT_EQ(p.weights.size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i)
        EXPECT_DOUBLE_EQ(p.weights[i], expected[i]) << i;
    ASSERT_EQ(r->warnings.size(), 1u);
    EXPECT_EQ(r->warnings[0].code, "weights-renormalized");
    EXPECT_EQ(r->warnings[0].message,
              "mesh 0 'Body' primitive 0: renormalised the weights of 2 of 3 vertices (sums 0.5 to 2)");
    // Missing inverseBindMatrices: identity for every joint.
    ASSERT_EQ(r->skins.size(), 1u);
    EXPECT_EQ(r->skins[0].joints, (std::vector<int>{1, 2, 3, 4}));
    ASSERT_EQ(r->skins[0].inverse_bind_matrices.size(), 4u);
    for (const Mat4& m : r->skins[0].inverse_bind_matrices)
        EXPECT_EQ(m, Mat4{});
}

TEST(LoadScene, UnpairedJointSetIsRefused) {
    GltfBuilder b = makeSkinnedScene({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});
    b.doc["meshes"][0]["primitives"][0]["attributes"].erase("WEIGHTS_1");
    expectError(loadBuilt(b, "io-unpaired"), ErrorKind::InvalidInput, "mesh 0 'Body' primitive 0", "set 1");
}

TEST(LoadScene, InverseBindMatricesAreDecodedAndChecked) {
    auto withIbm = [](const std::vector<float>& ibm) {
        GltfBuilder b = makeSkinnedScene({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});
        b.doc["skins"][0]["inverseBindMatrices"] = b.addData(ibm, gltf_builder::kFloat, "MAT4", 16);
        return b;
    };
    std::vector<float> four;
    for (int j = 0; j < 4; ++j) {
        const std::vector<float> m = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, float(j), -0.5f, 0, 1};
        four.insert(four.end(), m.begin(), m.end());
    }
    auto r = loadBuilt(withIbm(four), "io-ibm");
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r->skins[0].inverse_bind_matrices[3].at(0, 3), 3.0);
    EXPECT_EQ(r->skins[0].inverse_bind_matrices[3].at(1, 3), -0.5);
    EXPECT_EQ(r->skins[0].inverse_bind_matrices[3].at(2, 2), 2.0);

    std::vector<float> three(four.begin(), four.begin() + 48);
    expectError(loadBuilt(withIbm(three), "io-ibm"), ErrorKind::InvalidInput, "skin 0 'Armature'", "3 matrices for 4");
    std::vector<float> singular = four;
    singular[16 + 5] = 0;  // joint 1: y column zero
    expectError(loadBuilt(withIbm(singular), "io-ibm"), ErrorKind::InvalidInput, "skin 0 'Armature' joint 1 node 2",
                "not invertible");
    std::vector<float> projective = four;
    projective[32 + 3] = 0.5f;  // joint 2: last row (0.5 0 0 1)
    expectError(loadBuilt(withIbm(projective), "io-ibm"), ErrorKind::InvalidInput, "joint 2", "not affine");
    std::vector<float> nan = four;
    nan[7] = std::numeric_limits<float>::quiet_NaN();
    expectError(loadBuilt(withIbm(nan), "io-ibm"), ErrorKind::InvalidInput, "joint 0", "non-finite");
}

TEST(LoadScene, TrsAndMatrixNodesAndWorldTransforms) {
    GltfBuilder b = makeTriangleScene();
    b.doc["nodes"] = json::array();
    // root: translation (1,2,3); child: rotation 90° about z and scale 2; grandchild: matrix translating x by 1.
    const double h = std::sqrt(0.5);
    b.addNode({{"name", "root"}, {"translation", {1, 2, 3}}, {"children", {1}}});
    b.addNode({{"name", "child"}, {"rotation", {0, 0, h, h}}, {"scale", {2, 2, 2}}, {"children", {2}}});
    b.addNode({{"name", "leaf"}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1}}, {"mesh", 0}});
    auto r = loadBuilt(b, "io-nodes");
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r->nodes[0].parent, -1);
    EXPECT_EQ(r->nodes[1].parent, 0);
    EXPECT_EQ(r->nodes[2].parent, 1);
    EXPECT_EQ(r->nodes[0].children, (std::vector<int>{1}));
    EXPECT_EQ(r->nodes[2].local.at(0, 3), 1.0);
    const std::vector<Mat4> world = computeWorldTransforms(*r);
    ASSERT_EQ(world.size(), 3u);
    // Leaf origin: root (1,2,3) + R_z(90°) * 2 * (1,0,0) = (1, 4, 3); leaf x axis maps to world +y, scaled by 2.
    const Vec3 origin = transformPoint(world[2], {0, 0, 0});
    EXPECT_NEAR(origin.x, 1, 1e-12);
    EXPECT_NEAR(origin.y, 4, 1e-12);
    EXPECT_NEAR(origin.z, 3, 1e-12);
    const Vec3 x_tip = transformPoint(world[2], {1, 0, 0});
    EXPECT_NEAR(x_tip.x, 1, 1e-12);
    EXPECT_NEAR(x_tip.y, 6, 1e-12);
}

TEST(LoadScene, DracoPrimitiveDecodesToTheEncodedTriangles) {
    // A 6x6 grid of vertices (50 triangles) encoded losslessly, so decoded positions must match exactly as sets.
    draco::TriangleSoupMeshBuilder builder;
    const int n = 6;
    std::vector<std::array<float, 3>> grid;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
            grid.push_back({float(x) * 0.5f, float(y) * 0.25f, float((x * y) % 3)});
    const int faces = 2 * (n - 1) * (n - 1);
    builder.Start(faces);
    const int att = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
    int f = 0;
    std::vector<std::array<std::array<float, 3>, 3>> triangles;
    for (int y = 0; y + 1 < n; ++y)
        for (int x = 0; x + 1 < n; ++x) {
            const int a = y * n + x, bb = a + 1, c = a + n, d = c + 1;
            for (auto [i, j, k] : {std::array{a, bb, d}, std::array{a, d, c}}) {
                builder.SetAttributeValuesForFace(att, draco::FaceIndex(f++), grid[size_t(i)].data(),
                                                  grid[size_t(j)].data(), grid[size_t(k)].data());
                triangles.push_back({grid[size_t(i)], grid[size_t(j)], grid[size_t(k)]});
            }
        }
    std::unique_ptr<draco::Mesh> mesh = builder.Finalize();
    ASSERT_NE(mesh, nullptr);
    draco::Encoder encoder;
    draco::EncoderBuffer encoded;
    ASSERT_TRUE(encoder.EncodeMeshToBuffer(*mesh, &encoded).ok());
    const int unique_id = int(mesh->attribute(att)->unique_id());

    GltfBuilder b;
    b.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    b.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    const int view = b.addBufferView(std::string(encoded.data(), encoded.size()));
    const int pos = b.addAccessor(-1, 0, gltf_builder::kFloat, mesh->num_points(), "VEC3");
    const int idx = b.addAccessor(-1, 0, gltf_builder::kUnsignedInt, uint64_t(faces) * 3, "SCALAR");
    b.addMesh({{"attributes", {{"POSITION", pos}}},
               {"indices", idx},
               {"extensions",
                {{"KHR_draco_mesh_compression", {{"bufferView", view}, {"attributes", {{"POSITION", unique_id}}}}}}}},
              "Grid");
    b.addNode({{"mesh", 0}});
    for (GltfFormat format : kAllFormats) {
        auto r = loadBuilt(b, "io-draco", format);
        ASSERT_TRUE(r.ok()) << r.error().message();
        // The pre-check decodes the stream too, from the same cached bytes: the .bin is read and listed once.
        EXPECT_EQ(r->files_read.size(), format == GltfFormat::ExternalBin ? 2u : 1u);
        const ScenePrimitive& p = r->meshes[0].primitives[0];
        ASSERT_EQ(p.indices.size(), size_t(faces) * 3);
        // Compare triangles as sorted lists of corner triples, each triangle rotated to start at its smallest corner
        // (Draco may reorder vertices and faces but keeps each face's winding).
        auto canonical = [](std::array<std::array<double, 3>, 3> t) {
            const auto first = std::min_element(t.begin(), t.end()) - t.begin();
            std::rotate(t.begin(), t.begin() + first, t.end());
            return t;
        };
        std::vector<std::array<std::array<double, 3>, 3>> expected, actual;
        for (const auto& t : triangles) {
            std::array<std::array<double, 3>, 3> d;
            for (int c = 0; c < 3; ++c)
                d[size_t(c)] = {t[size_t(c)][0], t[size_t(c)][1], t[size_t(c)][2]};
            expected.push_back(canonical(d));
        }
        for (size_t t = 0; t < p.indices.size(); t += 3) {
            std::array<std::array<double, 3>, 3> d;
            for (int c = 0; c < 3; ++c) {
                const Vec3 v = p.positions[p.indices[t + size_t(c)]];
                d[size_t(c)] = {v.x, v.y, v.z};
            }
            actual.push_back(canonical(d));
        }
        std::sort(expected.begin(), expected.end());
        std::sort(actual.begin(), actual.end());
        EXPECT_EQ(actual, expected);
    }

    // Garbage in the Draco bufferView: tinygltf ignores the failed decode; loadScene must not.
    GltfBuilder broken = b;
    broken.bin.replace(0, std::min<size_t>(encoded.size(), 64), std::string(std::min<size_t>(encoded.size(), 64), 'x'));
    expectError(loadBuilt(broken, "io-draco-bad"), ErrorKind::InvalidInput, "mesh 0 'Grid' primitive 0",
                "could not be decoded");
    // An attribute id the stream does not have (tinygltf would dereference a null attribute).
    GltfBuilder bad_id = b;
    bad_id.doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]["POSITION"] = 99;
    expectError(loadBuilt(bad_id, "io-draco-id"), ErrorKind::InvalidInput, "mesh 0 'Grid' primitive 0",
                "Draco attribute id 99");
    // A Draco extension pointing at a bufferView that does not exist (tinygltf would index out of bounds).
    GltfBuilder bad_view = b;
    bad_view.doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"] = 7;
    expectError(loadBuilt(bad_view, "io-draco-view"), ErrorKind::InvalidInput, "mesh 0 'Grid' primitive 0",
                "bufferView");
}

// One triangle (3 points) whose POSITION is DT_FLOAT32 and, when `extra_type` is not DT_INVALID, a 1-component
// GENERIC attribute of that Draco type holding `extra_values` (one per corner), encoded with `method`.
struct EncodedDracoTriangle {
    std::string bytes;
    int position_id = -1;
    int extra_id = -1;
    uint32_t num_points = 0;
};

EncodedDracoTriangle encodeDracoTriangle(draco::DataType extra_type, const std::array<uint8_t, 3>& extra_values,
                                         draco::MeshEncoderMethod method = draco::MESH_SEQUENTIAL_ENCODING) {
    draco::TriangleSoupMeshBuilder builder;
    builder.Start(1);
    const int pos = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
    const float p0[3] = {0, 0, 0}, p1[3] = {1, 0, 0}, p2[3] = {0, 1, 0};
    builder.SetAttributeValuesForFace(pos, draco::FaceIndex(0), p0, p1, p2);
    int extra = -1;
    if (extra_type != draco::DT_INVALID) {
        extra = builder.AddAttribute(draco::GeometryAttribute::GENERIC, 1, extra_type);
        builder.SetAttributeValuesForFace(extra, draco::FaceIndex(0), &extra_values[0], &extra_values[1],
                                          &extra_values[2]);
    }
    // No deduplication: every corner keeps its own point, so the extra attribute's values stay as given.
    std::unique_ptr<draco::Mesh> mesh = builder.Finalize();
    EncodedDracoTriangle out;
    if (mesh == nullptr) return out;
    draco::Encoder encoder;
    encoder.SetEncodingMethod(method);
    draco::EncoderBuffer encoded;
    if (!encoder.EncodeMeshToBuffer(*mesh, &encoded).ok()) return out;
    out.bytes.assign(encoded.data(), encoded.size());
    out.position_id = int(mesh->attribute(pos)->unique_id());
    if (extra >= 0) out.extra_id = int(mesh->attribute(extra)->unique_id());
    out.num_points = mesh->num_points();
    return out;
}

// A scene drawing the Draco primitive `stream`: POSITION (and _FLAG when `flag_id` >= 0) mapped to the given ids.
GltfBuilder makeDracoScene(const std::string& stream, int position_id, int flag_id, uint32_t num_points,
                           int position_type = gltf_builder::kFloat, const std::string& position_kind = "VEC3",
                           int flag_type = gltf_builder::kUnsignedByte) {
    GltfBuilder b;
    b.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    b.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    const int view = b.addBufferView(stream);
    const int pos = b.addAccessor(-1, 0, position_type, num_points, position_kind);
    const int idx = b.addAccessor(-1, 0, gltf_builder::kUnsignedInt, 3, "SCALAR");
    json attributes = {{"POSITION", pos}};
    json draco_attributes = {{"POSITION", position_id}};
    if (flag_id >= 0) {
        attributes["_FLAG"] = b.addAccessor(-1, 0, flag_type, num_points, "SCALAR");
        draco_attributes["_FLAG"] = flag_id;
    }
    b.addMesh(
        {{"attributes", attributes},
         {"indices", idx},
         {"extensions", {{"KHR_draco_mesh_compression", {{"bufferView", view}, {"attributes", draco_attributes}}}}}},
        "Tri");
    b.addNode({{"mesh", 0}});
    return b;
}

TEST(LoadSceneErrors, DracoAttributeDataMustFitItsAccessor) {
    // The well-formed stream loads: one triangle, and a UNSIGNED_BYTE _FLAG attribute stored as DT_UINT8.
    const EncodedDracoTriangle u8 = encodeDracoTriangle(draco::DT_UINT8, {0, 1, 7});
    ASSERT_FALSE(u8.bytes.empty());
    {
        auto r = loadBuilt(makeDracoScene(u8.bytes, u8.position_id, u8.extra_id, u8.num_points), "io-draco-u8");
        ASSERT_TRUE(r.ok()) << r.error().message();
        ASSERT_EQ(r->meshes[0].primitives[0].indices.size(), 3u);
        EXPECT_EQ(r->meshes[0].primitives[0].positions.size(), 3u);
    }
    // A boolean attribute (the fuzz finding stores bytes other than 0/1 there, which tinygltf would load as bool).
    const EncodedDracoTriangle boolean = encodeDracoTriangle(draco::DT_BOOL, {0, 1, 1});
    ASSERT_FALSE(boolean.bytes.empty());
    expectError(loadBuilt(makeDracoScene(boolean.bytes, boolean.position_id, boolean.extra_id, boolean.num_points),
                          "io-draco-bool"),
                ErrorKind::InvalidInput, "mesh 0 'Tri' primitive 0", "attribute _FLAG is stored as boolean (DT_BOOL)");
    // The same boolean data mapped as POSITION.
    expectError(loadBuilt(makeDracoScene(boolean.bytes, boolean.extra_id, -1, boolean.num_points, gltf_builder::kFloat,
                                         "SCALAR"),
                          "io-draco-bool-pos"),
                ErrorKind::InvalidInput, "mesh 0 'Tri' primitive 0", "attribute POSITION is stored as boolean");
    // A type that differs from the accessor's but converts (as Khronos' Draco samples store JOINTS_0 as DT_FLOAT32
    // behind UNSIGNED_SHORT accessors): DT_UINT8 values 0, 1, 7 behind an UNSIGNED_SHORT accessor load.
    {
        auto r = loadBuilt(makeDracoScene(u8.bytes, u8.position_id, u8.extra_id, u8.num_points, gltf_builder::kFloat,
                                          "VEC3", gltf_builder::kUnsignedShort),
                           "io-draco-u16");
        ASSERT_TRUE(r.ok()) << r.error().message();
        EXPECT_EQ(r->meshes[0].primitives[0].indices.size(), 3u);
    }
    // A value the accessor's type cannot hold (200 behind a BYTE accessor): tinygltf would silently leave the
    // accessor undecoded.
    const EncodedDracoTriangle big = encodeDracoTriangle(draco::DT_UINT8, {1, 200, 2});
    ASSERT_FALSE(big.bytes.empty());
    {
        auto r = loadBuilt(makeDracoScene(big.bytes, big.position_id, big.extra_id, big.num_points,
                                          gltf_builder::kFloat, "VEC3", gltf_builder::kByte),
                           "io-draco-i8");
        expectError(r, ErrorKind::InvalidInput, "mesh 0 'Tri' primitive 0",
                    "attribute _FLAG (DT_UINT8 in the Draco stream) has a value at point ");
        EXPECT_NE(r.error().what.find("componentType 5120 cannot hold"), std::string::npos) << r.error().message();
    }
    // Three Draco components behind a VEC2 accessor.
    expectError(loadBuilt(makeDracoScene(u8.bytes, u8.position_id, -1, u8.num_points, gltf_builder::kFloat, "VEC2"),
                          "io-draco-vec2"),
                ErrorKind::InvalidInput, "mesh 0 'Tri' primitive 0",
                "attribute POSITION has 3 components in the Draco stream, but its accessor 0 is of type VEC2");
}

TEST(LoadSceneErrors, DracoMeshWithoutFacesIsRefused) {
    // An empty mesh (sequential encoding accepts it; Draco's decoder cannot decode one with points but no faces)
    // decodes to an empty face list, which tinygltf's index decoder would read face 0 of.
    draco::Mesh mesh;
    draco::GeometryAttribute position;
    position.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
    const int att = mesh.AddAttribute(position, true, 0);
    ASSERT_EQ(mesh.num_faces(), 0u);
    draco::Encoder encoder;
    encoder.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);
    draco::EncoderBuffer encoded;
    ASSERT_TRUE(encoder.EncodeMeshToBuffer(mesh, &encoded).ok());
    const std::string stream(encoded.data(), encoded.size());
    // The stream really decodes to a mesh with no faces, so the refusal below is the face check's.
    draco::DecoderBuffer in;
    in.Init(stream.data(), stream.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&in);
    ASSERT_TRUE(decoded.ok()) << decoded.status().error_msg_string();
    ASSERT_EQ(decoded.value()->num_faces(), 0u);
    ASSERT_EQ(decoded.value()->num_points(), 0u);

    GltfBuilder b = makeDracoScene(stream, int(mesh.attribute(att)->unique_id()), -1, 3);
    for (GltfFormat format : kAllFormats)
        expectError(loadBuilt(b, "io-draco-nofaces", format), ErrorKind::InvalidInput, "mesh 0 'Tri' primitive 0",
                    "decodes to 0 points and no faces");
    // Without an indices accessor too: a triangle primitive with no faces has nothing to load.
    b.doc["meshes"][0]["primitives"][0].erase("indices");
    expectError(loadBuilt(b, "io-draco-nofaces-noidx"), ErrorKind::InvalidInput, "mesh 0 'Tri' primitive 0",
                "no faces");
}

// ---- refusals -------------------------------------------------------------------------------------------------

TEST(LoadSceneErrors, MissingFileIsIo) {
    auto r = loadScene((test::makeTempDir("io-missing") / "nope.gltf").string());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::Io);
    EXPECT_NE(r.error().file.find("nope.gltf"), std::string::npos);
}

TEST(LoadSceneErrors, TruncatedGlb) {
    const fs::path dir = test::makeTempDir("io-truncated");
    const fs::path path = makeTriangleScene().write(dir, "tri", GltfFormat::Glb);
    const std::string bytes = test::readFile(path);
    for (size_t keep : {size_t(10), size_t(30), bytes.size() - 8, bytes.size() - 1}) {
        const fs::path cut = dir / ("cut" + std::to_string(keep) + ".glb");
        test::writeFile(cut, bytes.substr(0, keep));
        auto r = loadScene(cut.string());
        expectError(r, ErrorKind::InvalidInput, "GLB", "truncated");
        EXPECT_EQ(r.error().file, cut.string());
    }
}

TEST(LoadSceneErrors, BadJsonSaysSyntaxError) {
    const fs::path dir = test::makeTempDir("io-badjson");
    test::writeFile(dir / "bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ }");
    auto r = loadScene((dir / "bad.gltf").string());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::InvalidInput);
    EXPECT_NE(r.error().what.find("JSON syntax error"), std::string::npos) << r.error().message();
    EXPECT_NE(r.error().what.find("line 1"), std::string::npos) << r.error().message();
}

TEST(LoadSceneErrors, IndexOutOfRange) {
    GltfBuilder b;
    const int pos = b.addPositions(kTriangle);
    const int idx = b.addIndices({0, 1, 3});
    b.addMesh({{"attributes", {{"POSITION", pos}}}, {"indices", idx}}, "Body");
    b.addNode({{"mesh", 0}});
    expectError(loadBuilt(b, "io-index"), ErrorKind::InvalidInput, "mesh 0 'Body' primitive 0 accessor 1 (indices)",
                "index 3 at position 2 is not below the vertex count 3");
}

TEST(LoadSceneErrors, JointOutOfRangeForTheSmallestSkinUsingTheMesh) {
    // Joint value 3 is fine for the 4-joint skin but not for a second, 3-joint skin drawing the same mesh.
    GltfBuilder b = makeSkinnedScene({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});
    ASSERT_TRUE(loadBuilt(b, "io-joint").ok());
    b.doc["skins"].push_back({{"name", "Small"}, {"joints", {1, 2, 3}}});
    b.addNode({{"mesh", 0}, {"skin", 1}, {"name", "copy"}});
    expectError(loadBuilt(b, "io-joint"), ErrorKind::InvalidInput, "mesh 0 'Body' primitive 0 accessor 1 (JOINTS_0)",
                "joint 3, not below the 3 joints of skin 1 'Small' (used by node 5 'copy')");
}

TEST(LoadSceneErrors, NegativeAndNonFiniteWeights) {
    expectError(loadBuilt(makeSkinnedScene({1, 0, 0, 0, 1.5f, -0.5f, 0, 0, 1, 0, 0, 0}), "io-neg"),
                ErrorKind::InvalidInput, "(WEIGHTS_0)", "vertex 1 has negative weight -0.5");
    const float inf = std::numeric_limits<float>::infinity();
    expectError(loadBuilt(makeSkinnedScene({1, 0, 0, 0, 1, 0, 0, 0, inf, 0, 0, 0}), "io-inf"), ErrorKind::InvalidInput,
                "(WEIGHTS_0)", "vertex 2 has a non-finite weight");
}

TEST(LoadSceneErrors, NanPositionAndNanTrs) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    expectError(loadBuilt(makeTriangleScene({0, 0, 0, 1, nan, 0, 0, 1, 0}), "io-nan"), ErrorKind::InvalidInput,
                "mesh 0 'Tri' primitive 0 accessor 0 (POSITION)", "vertex 1 has a non-finite coordinate");
    // JSON cannot spell NaN, and a number too large for a double is a JSON error, not an infinity.
    GltfBuilder b = makeTriangleScene();
    b.doc["nodes"][0]["translation"] = {0, 0, 0};
    const fs::path dir = test::makeTempDir("io-nantrs");
    std::string out = test::readFile(b.write(dir, "x", GltfFormat::DataUri));
    out.replace(out.find("\"translation\":[0,0,0]"), 21, "\"translation\":[0,1e999,0]");
    test::writeFile(dir / "inf.gltf", out);
    auto r = loadScene((dir / "inf.gltf").string());
    expectError(r, ErrorKind::InvalidInput, "", "JSON syntax error: number overflow");
}

TEST(LoadSceneErrors, CycleSelfParentAndTwoParents) {
    GltfBuilder b = makeTriangleScene();
    b.doc["nodes"] = json::array();
    b.addNode({{"name", "a"}, {"children", {1}}});
    b.addNode({{"name", "b"}, {"children", {2}}});
    b.addNode({{"name", "c"}, {"children", {1}}, {"mesh", 0}});  // b <- a and b <- c: two parents
    expectError(loadBuilt(b, "io-cycle"), ErrorKind::InvalidInput, "node 1 'b'", "two parents");
    b.doc["nodes"][0]["children"] = json::array();  // now b -> c -> b only
    expectError(loadBuilt(b, "io-cycle"), ErrorKind::InvalidInput, "node ", "cycle");
    b.doc["nodes"] = json::array();
    b.addNode({{"name", "root"}, {"children", {0}}, {"mesh", 0}});
    expectError(loadBuilt(b, "io-self"), ErrorKind::InvalidInput, "node 0 'root'", "itself");
}

TEST(LoadSceneErrors, HugeCountsAreRefusedBeforeAllocating) {
    for (uint64_t count : {uint64_t(1) << 31, uint64_t(1) << 62, uint64_t(0xFFFFFFFFFFFFFFF0ull)}) {
        GltfBuilder b = makeTriangleScene();
        b.doc["accessors"][0]["count"] = count;
        expectError(loadBuilt(b, "io-huge"), ErrorKind::InvalidInput, "accessor 0 (POSITION)", "count");
    }
    // Without a bufferView nothing bounds the count but the decode budget.
    GltfBuilder b = makeTriangleScene();
    b.doc["accessors"][0].erase("bufferView");
    b.doc["accessors"][0]["count"] = uint64_t(1) << 31;
    expectError(loadBuilt(b, "io-huge"), ErrorKind::InvalidInput, "accessor 0 (POSITION)", "decoded data would exceed");
    // An explicit small budget.
    LoadOptions small;
    small.max_decoded_bytes = 64;  // 3 vertices x 3 doubles = 72 bytes
    expectError(loadBuilt(makeTriangleScene(), "io-budget", GltfFormat::DataUri, small), ErrorKind::InvalidInput,
                "(POSITION)", "decoded data would exceed the limit of 64 bytes");
}

TEST(LoadSceneErrors, AccessorPastTheEndOfItsView) {
    GltfBuilder b = makeTriangleScene();
    b.doc["accessors"][0]["byteOffset"] = 4;
    expectError(loadBuilt(b, "io-pastend"), ErrorKind::InvalidInput, "accessor 0 (POSITION)", "needs more than the 36");
    GltfBuilder s = makeTriangleScene();
    s.doc["bufferViews"][0]["byteStride"] = 8;
    expectError(loadBuilt(s, "io-stride"), ErrorKind::InvalidInput, "accessor 0 (POSITION)", "byteStride 8");
}

TEST(LoadSceneErrors, UnsafeUrisAreRefused) {
    const fs::path root = test::makeTempDir("io-uri");
    fs::create_directories(root / "model");
    fs::create_directories(root / "shared");
    GltfBuilder b = makeTriangleScene();
    b.write(root / "shared", "tri", GltfFormat::ExternalBin);  // writes shared/tri.bin
    auto withUri = [&](const std::string& uri) {
        const fs::path path = b.write(root / "model", "m", GltfFormat::ExternalBin);
        json doc = json::parse(test::readFile(path));
        doc["buffers"][0]["uri"] = uri;
        test::writeFile(path, doc.dump());
        return path.string();
    };
    expectError(loadScene(withUri("../shared/tri.bin")), ErrorKind::InvalidInput, "buffer 0",
                "uri '../shared/tri.bin' resolves outside");
    expectError(loadScene(withUri("%2e%2e/shared/tri.bin")), ErrorKind::InvalidInput, "buffer 0", "resolves outside");
    const std::string absolute = (root / "shared" / "tri.bin").string();
    expectError(loadScene(withUri(absolute)), ErrorKind::InvalidInput, "buffer 0", "absolute path");
    expectError(loadScene(withUri("file://" + absolute)), ErrorKind::InvalidInput, "buffer 0", "scheme 'file:'");
    expectError(loadScene(withUri("https://example.com/tri.bin")), ErrorKind::InvalidInput, "buffer 0", "scheme");
    // The same relative escape is fine once the folder is allowed, and the file read is recorded.
    LoadOptions allowed;
    allowed.allowed_dirs = {(root / "shared").string()};
    auto ok = loadScene(withUri("../shared/tri.bin"), allowed);
    ASSERT_TRUE(ok.ok()) << ok.error().message();
    ASSERT_EQ(ok->files_read.size(), 2u);
    EXPECT_EQ(fs::weakly_canonical(ok->files_read[1]), fs::weakly_canonical(root / "shared" / "tri.bin"));
    // Subfolders of the input's folder are fine.
    fs::create_directories(root / "model" / "bin");
    fs::copy_file(root / "shared" / "tri.bin", root / "model" / "bin" / "t.bin");
    ASSERT_TRUE(loadScene(withUri("bin/t.bin")).ok());
    // Image URIs are checked the same way but never read.
    const fs::path path = b.write(root / "model", "img", GltfFormat::DataUri);
    json doc = json::parse(test::readFile(path));
    doc["images"] = {{{"uri", "textures/missing.png"}}};
    test::writeFile(path, doc.dump());
    auto with_image = loadScene(path.string());
    ASSERT_TRUE(with_image.ok()) << with_image.error().message();
    EXPECT_EQ(with_image->files_read.size(), 1u);
    doc["images"] = {{{"uri", "../../etc/passwd"}}};
    test::writeFile(path, doc.dump());
    expectError(loadScene(path.string()), ErrorKind::InvalidInput, "image 0", "resolves outside");
}

TEST(LoadSceneErrors, UnknownRequiredExtensionIsUnsupported) {
    GltfBuilder b = makeTriangleScene();
    b.doc["extensionsUsed"] = {"EXT_meshopt_compression", "KHR_materials_unlit"};
    b.doc["extensionsRequired"] = {"KHR_materials_unlit", "EXT_meshopt_compression"};
    for (GltfFormat format : kAllFormats) {
        auto r = loadBuilt(b, "io-ext", format);
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.error().kind, ErrorKind::Unsupported);
        EXPECT_NE(r.error().what.find("EXT_meshopt_compression"), std::string::npos) << r.error().message();
    }
    b.doc["extensionsRequired"] = {"KHR_materials_unlit", "KHR_texture_transform", "KHR_mesh_quantization"};
    EXPECT_TRUE(loadBuilt(b, "io-ext").ok());
}

TEST(LoadSceneErrors, SkinJointNamingAMissingNode) {
    GltfBuilder b = makeSkinnedScene({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});
    b.doc["skins"][0]["joints"] = {1, 2, 3, 40};
    expectError(loadBuilt(b, "io-skinjoint"), ErrorKind::InvalidInput, "skin 0 'Armature' joint 3", "node 40");
}

// ---- input-size caps -------------------------------------------------------------------------------------------

TEST(LoadSceneLimits, MaxVerticesTotalCountsTrianglePrimitivesBeforeDecoding) {
    GltfBuilder b = makeTriangleScene();  // mesh 0: 3 vertices
    const int pos = b.addPositions({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 0, 0, 0, 2, 0});
    b.addMesh({{"attributes", {{"POSITION", pos}}}}, "Six");                  // mesh 1: 6 vertices
    b.addMesh({{"attributes", {{"POSITION", pos}}}, {"mode", 0}}, "Points");  // skipped: not counted
    LoadOptions cap;
    cap.max_vertices_total = 9;
    auto ok = loadBuilt(b, "io-vcap", GltfFormat::Glb, cap);
    ASSERT_TRUE(ok.ok()) << ok.error().message();
    cap.max_vertices_total = 8;
    expectError(loadBuilt(b, "io-vcap", GltfFormat::Glb, cap), ErrorKind::InvalidInput, "meshes",
                "9 vertices exceed --max-vertices-total 8");
    // Refused before decoding: a 2^40-vertex accessor without a bufferView hits the cap, not the decode budget.
    b.doc["accessors"][0].erase("bufferView");
    b.doc["accessors"][0]["count"] = uint64_t(1) << 40;
    expectError(loadBuilt(b, "io-vcap", GltfFormat::Glb, cap), ErrorKind::InvalidInput, "meshes",
                std::to_string((uint64_t(1) << 40) + 6) + " vertices exceed --max-vertices-total 8");
    // 0 means no cap (then the decode budget refuses it).
    cap.max_vertices_total = 0;
    expectError(loadBuilt(b, "io-vcap", GltfFormat::Glb, cap), ErrorKind::InvalidInput, "accessor 0 (POSITION)",
                "decoded data would exceed");
}

TEST(LoadSceneLimits, DefaultDecodeBudgetIsRelativeToTheInputWithA16MiBFloor) {
    // Accessors without a bufferView are all zeros and cost no file bytes: only the budget bounds them. A ~1 kB
    // file gets the 16 MiB floor: 699,999 VEC3 (16.8 MB of doubles) is refused, 600,000 (14.4 MB) decodes.
    auto zeros = [](uint64_t count) {
        GltfBuilder b = makeTriangleScene();
        b.doc["accessors"][0].erase("bufferView");
        b.doc["accessors"][0]["count"] = count;
        return b;
    };
    auto r = loadBuilt(zeros(699999), "io-floor");
    expectError(r, ErrorKind::InvalidInput, "accessor 0 (POSITION)",
                "decoded data would exceed the limit of 16777216 bytes (count 699999 of VEC3 needs 16799976 bytes");
    EXPECT_NE(r.error().what.find("64 x the"), std::string::npos) << r.error().what;
    auto fits = loadBuilt(zeros(600000), "io-floor");
    ASSERT_TRUE(fits.ok()) << fits.error().message();
    EXPECT_EQ(fits->meshes[0].primitives[0].positions.size(), 600000u);
    // A bigger file gets 64 bytes of doubles per byte read: a 1 MiB external buffer allows 64 MiB.
    GltfBuilder big = zeros(2499999);  // 60 MB of doubles: over the floor, under 64 x (1 MiB + JSON)
    big.addBufferView(std::string(size_t(1) << 20, '\0'));
    auto with_buffer = loadBuilt(big, "io-budget-big", GltfFormat::ExternalBin);
    ASSERT_TRUE(with_buffer.ok()) << with_buffer.error().message();
    big.doc["accessors"][0]["count"] = 2999997;  // 72 MB > 64 x 1.05 MB
    expectError(loadBuilt(big, "io-budget-big", GltfFormat::ExternalBin), ErrorKind::InvalidInput,
                "accessor 0 (POSITION)", "decoded data would exceed the limit of");
}

// ---- JSON types and required fields ------------------------------------------------------------------------------

TEST(LoadSceneErrors, WrongJsonTypesNameTheObject) {
    struct Case {
        const char* label;
        void (*mutate)(json&);
        const char* where;
        const char* what;
    };
    const Case cases[] = {
        {"children-object",
         [](json& d) {
             d["nodes"][0]["children"] = {{"first", 1}};
         },
         "node 0 'root'", "children must be an array of node indices, not an object"},
        {"children-float", [](json& d) { d["nodes"][0]["children"] = {1.5}; }, "node 0 'root'", "children must be"},
        {"count-string", [](json& d) { d["accessors"][0]["count"] = "3"; }, "accessor 0",
         "count must be a non-negative integer, not a string (\"3\")"},
        {"count-negative", [](json& d) { d["accessors"][0]["count"] = -3; }, "accessor 0", "count must be"},
        {"no-component-type", [](json& d) { d["accessors"][0].erase("componentType"); }, "accessor 0",
         "componentType is missing"},
        {"no-type", [](json& d) { d["accessors"][0].erase("type"); }, "accessor 0", "type is missing"},
        {"view-no-buffer", [](json& d) { d["bufferViews"][0].erase("buffer"); }, "bufferView 0", "buffer is missing"},
        {"view-no-length", [](json& d) { d["bufferViews"][0].erase("byteLength"); }, "bufferView 0",
         "byteLength is missing"},
        {"buffer-no-length", [](json& d) { d["buffers"][0].erase("byteLength"); }, "buffer 0", "byteLength is missing"},
        {"nodes-object",
         [](json& d) {
             d["nodes"] = {{"0", d["nodes"][0]}};
         },
         "nodes", "must be an array of objects, not an object"},
        {"node-number", [](json& d) { d["nodes"][0] = 7; }, "node 0", "must be an object, not a number"},
        {"no-primitives", [](json& d) { d["meshes"][0].erase("primitives"); }, "mesh 0 'Tri'", "primitives is missing"},
        {"attributes-array", [](json& d) { d["meshes"][0]["primitives"][0]["attributes"] = {0}; },
         "mesh 0 'Tri' primitive 0", "attributes must be an object"},
        {"skin-joints-object",
         [](json& d) {
             d["skins"] = {{{"joints", {{"a", 0}}}}};
         },
         "skin 0", "joints must be an array of node indices"},
        {"sparse-count-string",
         [](json& d) {
             d["accessors"][0]["sparse"] = {{"count", "1"},
                                            {"indices", {{"bufferView", 0}, {"componentType", 5125}}},
                                            {"values", {{"bufferView", 0}}}};
         },
         "accessor 0 sparse", "count must be a non-negative integer"},
        {"sparse-values-no-view",
         [](json& d) {
             d["accessors"][0]["sparse"] = {
                 {"count", 1}, {"indices", {{"bufferView", 0}, {"componentType", 5125}}}, {"values", json::object()}};
         },
         "accessor 0 sparse values", "bufferView is missing"},
        {"no-asset", [](json& d) { d.erase("asset"); }, "", "the required asset object is missing"},
        {"no-asset-version", [](json& d) { d["asset"].erase("version"); }, "", "asset.version is missing"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.label);
        const fs::path dir = test::makeTempDir(std::string("io-type-") + c.label);
        const fs::path path = makeTriangleScene().write(dir, "scene", GltfFormat::DataUri);
        json doc = json::parse(test::readFile(path));
        c.mutate(doc);
        test::writeFile(path, doc.dump());
        expectError(loadScene(path.string()), ErrorKind::InvalidInput, c.where, c.what);
    }
}

// ---- GLB framing and buffer sources ------------------------------------------------------------------------------

TEST(LoadSceneErrors, GlbMagicEmptyFilesAndBytesAfterTheLastChunk) {
    const fs::path dir = test::makeTempDir("io-glbframe");
    const std::string glb = test::readFile(makeTriangleScene().write(dir, "tri", GltfFormat::Glb));
    for (const char* name : {"empty.glb", "empty.gltf"}) {
        test::writeFile(dir / name, "");
        expectError(loadScene((dir / name).string()), ErrorKind::InvalidInput, "", "the file is empty");
    }
    std::string bad_magic = glb;
    bad_magic[0] = 'G';
    test::writeFile(dir / "magic.GLB", bad_magic);
    expectError(loadScene((dir / "magic.GLB").string()), ErrorKind::InvalidInput, "GLB",
                "the magic is 47 6c 54 46 ('GlTF'), expected 67 6c 54 46 ('glTF')");
    // Appends bytes inside the header's length.
    auto appended = [&](const std::string& extra) {
        std::string out = glb + extra;
        const uint32_t length = uint32_t(out.size());
        std::memcpy(out.data() + 8, &length, 4);
        return out;
    };
    test::writeFile(dir / "stray.glb", appended(std::string(4, '\0')));
    expectError(loadScene((dir / "stray.glb").string()), ErrorKind::InvalidInput, "GLB",
                "4 stray bytes after the last chunk");
    // A further chunk after BIN (unknown type, skipped by readers) is fine when it fits.
    const std::string chunk = std::string("\x04\0\0\0XTRA", 8) + "abcd";
    test::writeFile(dir / "extra.glb", appended(chunk));
    auto extra = loadScene((dir / "extra.glb").string());
    ASSERT_TRUE(extra.ok()) << extra.error().message();
    test::writeFile(dir / "extra_cut.glb", appended(chunk.substr(0, 10)));
    expectError(loadScene((dir / "extra_cut.glb").string()), ErrorKind::InvalidInput, "GLB", "truncated");
}

TEST(LoadSceneErrors, BufferDataShorterThanByteLengthOrMissing) {
    GltfBuilder b = makeTriangleScene();  // one 36-byte buffer
    const fs::path dir = test::makeTempDir("io-bufsrc");
    auto rewrite = [&](GltfFormat format, const std::string& stem, void (*mutate)(json&)) {
        const fs::path path = b.write(dir, stem, format);
        std::string bytes = test::readFile(path);
        if (format == GltfFormat::Glb) {
            // The JSON chunk replaced, the BIN chunk kept.
            auto container = gltf_container::splitGltfContainer(bytes, path.string());
            if (!container.ok()) {
                ADD_FAILURE() << container.error().message();
                return path.string();
            }
            json doc = json::parse(container->json);
            mutate(doc);
            bytes = gltf_container::joinGlb(doc.dump(), container->bin);
        } else {
            json doc = json::parse(bytes);
            mutate(doc);
            bytes = doc.dump();
        }
        test::writeFile(path, bytes);
        return path.string();
    };
    expectError(loadScene(rewrite(GltfFormat::Glb, "longer", [](json& d) { d["buffers"][0]["byteLength"] = 40; })),
                ErrorKind::InvalidInput, "buffer 0", "byteLength 40 is more than the 36 bytes of the GLB BIN chunk");
    expectError(loadScene(rewrite(GltfFormat::ExternalBin, "ext", [](json& d) { d["buffers"][0]["byteLength"] = 40; })),
                ErrorKind::InvalidInput, "buffer 0", "byteLength 40 is more than the 36 bytes of uri 'ext.bin'");
    expectError(loadScene(rewrite(GltfFormat::ExternalBin, "gone", [](json& d) { d["buffers"][0]["uri"] = "no.bin"; })),
                ErrorKind::InvalidInput, "buffer 0", "uri 'no.bin' names no readable file");
    auto too_short =
        loadScene(rewrite(GltfFormat::DataUri, "short", [](json& d) { d["buffers"][0]["byteLength"] = 37; }));
    expectError(too_short, ErrorKind::InvalidInput, "buffer 0", "decodes to 36 bytes, fewer than its byteLength 37");
    // Whole buffers can be inside a data: URI: the message shows only its start.
    auto bad = loadScene(rewrite(GltfFormat::DataUri, "bad64", [](json& d) {
        std::string uri = d["buffers"][0]["uri"];
        uri[uri.size() - 5] = '!';
        d["buffers"][0]["uri"] = uri;
    }));
    expectError(bad, ErrorKind::InvalidInput, "buffer 0", "is not valid base64");
    EXPECT_NE(bad.error().what.find("'data:application/octet-stream;base64,AAA... ("), std::string::npos)
        << bad.error().what;
    EXPECT_LT(bad.error().message().size(), 250u) << bad.error().message();
}

TEST(LoadSceneErrors, IndexValuesArePrintedAsIntegers) {
    GltfBuilder b;
    const int pos = b.addPositions(kTriangle);
    const int idx = b.addData(std::vector<uint16_t>{0, 1, 65535}, gltf_builder::kUnsignedShort, "SCALAR", 1);
    b.addMesh({{"attributes", {{"POSITION", pos}}}, {"indices", idx}}, "Body");
    b.addNode({{"mesh", 0}});
    expectError(loadBuilt(b, "io-index16"), ErrorKind::InvalidInput, "accessor 1 (indices)",
                "index 65535 at position 2 is not below the vertex count 3");
}

}  // namespace
}  // namespace proxycook
