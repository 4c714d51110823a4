// glTF physics writer and reader: a small generated skinned glTF gets two or three cube bodies; the outputs must
// pass the Khronos validator and the physics schemas, keep the input's objects, and read back to the same bodies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "export/gltf_physics.h"
#include "export/gltf_physics_read.h"
#include "gltf_builder/gltf_builder.h"
#include "io/gltf_container.h"
#include "mass/mass.h"
#include "support/test_env.h"

namespace proxycook {
namespace {

namespace fs = std::filesystem;
using gltf_builder::GltfBuilder;
using gltf_builder::GltfFormat;
using nlohmann::json;

// Axis-aligned box hull, faces counter-clockwise from outside.
ConvexHull boxHull(Vec3 lo, Vec3 hi) {
    ConvexHull h;
    for (int i = 0; i < 8; ++i)
        h.vertices.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
    h.faces = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    h.planes = {{{-1, 0, 0}, lo.x}, {{1, 0, 0}, -hi.x}, {{0, -1, 0}, lo.y},
                {{0, 1, 0}, -hi.y}, {{0, 0, -1}, lo.z}, {{0, 0, 1}, -hi.z}};
    return h;
}

Mat4 translation(Vec3 t) {
    Mat4 m;
    m.at(0, 3) = t.x;
    m.at(1, 3) = t.y;
    m.at(2, 3) = t.z;
    return m;
}

// Skinned box: joints "hip" (node 0, at the origin) and "spine" (node 1, child of hip at y = 1), skinned mesh node
// 2, an animation on the spine, a material, extras and an unknown extension that must survive.
GltfBuilder makeSkinnedModel() {
    GltfBuilder b;
    std::vector<float> positions;
    for (int i = 0; i < 8; ++i) {
        positions.push_back((i & 1) ? 0.5f : -0.5f);
        positions.push_back((i & 2) ? 1.5f : -0.5f);
        positions.push_back((i & 4) ? 0.5f : -0.5f);
    }
    const int pos = b.addPositions(positions);
    b.doc["accessors"][pos]["min"] = {-0.5, -0.5, -0.5};
    b.doc["accessors"][pos]["max"] = {0.5, 1.5, 0.5};
    std::vector<uint8_t> joints;
    std::vector<float> weights;
    for (int i = 0; i < 8; ++i) {
        joints.insert(joints.end(), {static_cast<uint8_t>((i & 2) ? 1 : 0), 0, 0, 0});
        weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
    }
    const int jnt = b.addData(joints, gltf_builder::kUnsignedByte, "VEC4", 4);
    const int wgt = b.addData(weights, gltf_builder::kFloat, "VEC4", 4);
    const int idx = b.addIndices(
        {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5});
    std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0,  0, 1,
                              1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1};
    const int ibm_acc = b.addData(ibm, gltf_builder::kFloat, "MAT4", 16);
    const int times = b.addData(std::vector<float>{0, 1}, gltf_builder::kFloat, "SCALAR", 1);
    b.doc["accessors"][times]["min"] = json::array({0.0});
    b.doc["accessors"][times]["max"] = json::array({1.0});
    const int moves = b.addData(std::vector<float>{0, 1, 0, 0, 1.25f, 0}, gltf_builder::kFloat, "VEC3", 3);
    b.addMesh(
        {{"attributes", {{"POSITION", pos}, {"JOINTS_0", jnt}, {"WEIGHTS_0", wgt}}}, {"indices", idx}, {"material", 0}},
        "body_mesh");
    json hip = {{"name", "hip"}, {"children", json::array({1})}, {"extras", {{"note", "keep me"}}}};
    hip["extensions"]["EXT_proxycook_test_unknown"] = {{"answer", 42}};
    b.addNode(hip);
    b.addNode({{"name", "spine"}, {"translation", {0.0, 1.0, 0.0}}});
    b.addNode({{"name", "skinned"}, {"mesh", 0}, {"skin", 0}});
    json skin = {{"joints", {0, 1}}, {"inverseBindMatrices", ibm_acc}, {"skeleton", 0}};
    b.doc["skins"] = json::array({skin});
    json sampler = {{"input", times}, {"output", moves}, {"interpolation", "LINEAR"}};
    json target = {{"node", 1}, {"path", "translation"}};
    json channel = {{"sampler", 0}, {"target", target}};
    json animation = {{"name", "bend"}, {"samplers", json::array({sampler})}, {"channels", json::array({channel})}};
    b.doc["animations"] = json::array({animation});
    json material = {{"name", "skin"}};
    material["pbrMetallicRoughness"]["baseColorFactor"] = {0.8, 0.6, 0.5, 1.0};
    b.doc["materials"] = json::array({material});
    json scene = {{"nodes", {0, 2}}};
    b.doc["scenes"] = json::array({scene});
    b.doc["scene"] = 0;
    b.doc["extensionsUsed"] = json::array({"EXT_proxycook_test_unknown"});
    return b;
}

// Bodies: hip cube [-0.5,0.5]^3, spine cube in its own frame (model y 0.5..1.5: touches hip), and optionally a
// third body ("arm") on the hip joint overlapping the hip cube but far from the spine.
ProxyDocument makeCubesDocument(bool with_arm = false) {
    ProxyDocument doc;
    doc.generator = "proxycook test";
    auto add = [&](const char* name, int node, int parent, Mat4 bind, ConvexHull hull) {
        ProxyBody body;
        body.name = name;
        body.node = node;
        body.skin = 0;
        body.joint = node;
        body.parent = parent;
        body.bind_pose = bind;
        auto mass = computeHullMass(hull, 1000);
        EXPECT_TRUE(mass.ok());
        body.mass = *mass;
        body.shapes.push_back(std::move(hull));
        doc.bodies.push_back(std::move(body));
    };
    add("hip", 0, -1, Mat4{}, boxHull({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}));
    add("spine", 1, 0, translation({0, 1, 0}), boxHull({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}));
    if (with_arm) add("arm", 0, 0, Mat4{}, boxHull({0.25, -0.25, -0.25}, {1.25, 0.25, 0.25}));
    doc.disabled_collisions = {{0, 1}};
    return doc;
}

json parseGltfJson(const std::string& bytes) {
    auto container = gltf_container::splitGltfContainer(bytes, "output");
    EXPECT_TRUE(container.ok());
    return json::parse(container->json);
}

void writeAll(const GltfPhysicsOutput& out) {
    for (const GltfOutputFile& f : out.files) {
        fs::create_directories(f.path.parent_path());
        test::writeFile(f.path, f.bytes);
    }
}

// Runs a node tool and returns its JSON report (numErrors == 0 expected); skips without node_modules.
json runTool(const char* tool, const fs::path& file, bool expect_clean = true) {
    auto r = test::runProcess({"node", (test::sourceDir() / "tools" / tool).string(), file.string()});
    if (expect_clean) {
        EXPECT_EQ(r.exit_code, 0) << tool << " " << file << "\n" << r.out << r.err;
    } else {
        EXPECT_LE(r.exit_code, 1) << tool << " " << file << "\n" << r.err;
    }
    try {
        return json::parse(r.out);
    } catch (...) {
        ADD_FAILURE() << "not JSON from " << tool << ": " << r.out << r.err;
        return json::object();
    }
}

#define REQUIRE_NODE_TOOLS()                                                                     \
    do {                                                                                         \
        if (test::nodeModulesDir().empty()) GTEST_SKIP() << "node_modules absent (tools/setup)"; \
    } while (0)

// The validator's error codes of a file, sorted (with repeats).
std::multiset<std::string> errorCodes(const json& report) {
    std::multiset<std::string> codes;
    if (report.contains("errors"))
        for (const json& e : report["errors"])
            codes.insert(e.value("code", std::string()));
    return codes;
}

// The KHR physics and implicit-shape schemas accept the file (skipped, with a note, when the specs are absent).
void expectPhysicsSchemasAccept(const fs::path& file, bool expect_checked) {
    const std::optional<test::ProcessResult> r = test::runPhysicsSchemaCheck(file);
    if (!r) return;
    EXPECT_EQ(r->exit_code, 0) << file << "\n" << r->out << r->err;
    const json physics = json::parse(r->out, nullptr, false);
    ASSERT_FALSE(physics.is_discarded()) << "not JSON from validate-physics: " << r->out << r->err;
    EXPECT_EQ(physics.value("numErrors", -1), 0) << physics.dump(1);
    if (expect_checked) {
        EXPECT_GT(physics.value("numChecked", 0), 0);
    }
}

// 0 validator errors, or for an input that already has some (the corpus Fox), exactly the input's errors.
void expectValid(const fs::path& file, const json* input_report = nullptr) {
    const bool input_clean = !input_report || input_report->value("numErrors", -1) == 0;
    json gltf = runTool("validate-gltf.mjs", file, input_clean);
    if (input_clean)
        EXPECT_EQ(gltf.value("numErrors", -1), 0) << gltf.dump(1);
    else
        EXPECT_EQ(errorCodes(gltf), errorCodes(*input_report));
    expectPhysicsSchemasAccept(file, /*expect_checked=*/true);
}

// The input's nodes, meshes, skins, animations, materials, accessors and bufferViews survive; joints gain exactly
// their collider children.
void expectInputKept(const json& in, const json& out, const ProxyDocument& doc, int first_new_node) {
    for (const char* key : {"meshes", "skins", "animations", "materials", "scenes"}) {
        ASSERT_TRUE(out.contains(key)) << key;
        for (size_t i = 0; i < in[key].size(); ++i)
            EXPECT_EQ(out[key][i], in[key][i]) << key << " " << i;
    }
    for (const char* key : {"accessors", "bufferViews"})
        for (size_t i = 0; i < in[key].size(); ++i) {
            EXPECT_EQ(out[key][i], in[key][i]) << key << " " << i;
        }
    EXPECT_EQ(out["scene"], in["scene"]);
    for (size_t n = 0; n < in["nodes"].size(); ++n) {
        json expected = in["nodes"][n];
        for (size_t b = 0; b < doc.bodies.size(); ++b)
            if (doc.bodies[b].node == static_cast<int>(n)) expected["children"].push_back(first_new_node + b);
        EXPECT_EQ(out["nodes"][n], expected) << "node " << n;
    }
    for (const json& name : in["extensionsUsed"])
        EXPECT_NE(std::find(out["extensionsUsed"].begin(), out["extensionsUsed"].end(), name),
                  out["extensionsUsed"].end());
    EXPECT_FALSE(out.contains("extensionsRequired"));
}

void expectReadBack(const fs::path& file, const ProxyDocument& doc, bool kinematic = true,
                    const DracoMeshDecoder& decoder = {}) {
    auto back = readGltfPhysics(file, decoder);
    ASSERT_TRUE(back.ok()) << back.error().message();
    ASSERT_EQ(back->bodies.size(), doc.bodies.size());
    for (size_t b = 0; b < doc.bodies.size(); ++b) {
        const PhysicsBodyReadback& r = back->bodies[b];
        const ProxyBody& body = doc.bodies[b];
        EXPECT_EQ(r.name, body.name + "_collider");
        EXPECT_EQ(r.parent_node, body.node);
        EXPECT_TRUE(r.has_mass);
        EXPECT_EQ(r.mass, body.mass.mass);  // JSON doubles round-trip exactly
        EXPECT_EQ(r.center_of_mass, body.mass.center_of_mass);
        EXPECT_EQ(r.inertia_diagonal, body.mass.principal_moments);
        EXPECT_EQ(r.inertia_orientation, body.mass.principal_orientation);
        EXPECT_EQ(r.is_kinematic, kinematic);
        EXPECT_TRUE(r.convex_hull);
        const ConvexHull& hull = body.shapes[0];
        ASSERT_EQ(r.vertices.size(), hull.vertices.size());
        for (size_t v = 0; v < hull.vertices.size(); ++v)
            for (int k = 0; k < 3; ++k)
                EXPECT_EQ(r.vertices[v][k], static_cast<double>(static_cast<float>(hull.vertices[v][k])));
        size_t triangles = 0;
        for (const auto& face : hull.faces)
            triangles += face.size() - 2;
        EXPECT_EQ(r.triangles.size(), 3 * triangles);
    }
}

struct Fixture {
    fs::path dir;
    fs::path in_glb, in_gltf;
    json in_json;
    std::string glb_bytes, gltf_bytes;
};

Fixture makeFixture(const std::string& label) {
    Fixture f;
    f.dir = test::makeTempDir(label);
    fs::create_directories(f.dir / "in");
    GltfBuilder model = makeSkinnedModel();
    f.in_glb = model.write(f.dir / "in", "boxman", GltfFormat::Glb);
    f.in_gltf = model.write(f.dir / "in", "boxman", GltfFormat::ExternalBin);
    f.glb_bytes = test::readFile(f.in_glb);
    f.gltf_bytes = test::readFile(f.in_gltf);
    f.in_json = json::parse(f.gltf_bytes);
    return f;
}

TEST(GltfPhysics, InputIsValidToBeginWith) {
    REQUIRE_NODE_TOOLS();
    Fixture f = makeFixture("gltf-input");
    json report = runTool("validate-gltf.mjs", f.in_glb);
    EXPECT_EQ(report.value("numErrors", -1), 0) << report.dump(1);
}

TEST(GltfPhysics, GlbToGlbKeepsInputAndValidates) {
    REQUIRE_NODE_TOOLS();
    Fixture f = makeFixture("gltf-glb-glb");
    ProxyDocument doc = makeCubesDocument();
    const fs::path out_path = f.dir / "out" / "hero.glb";
    auto out = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, out_path, {});
    ASSERT_TRUE(out.ok()) << out.error().message();
    ASSERT_EQ(out->files.size(), 1u);  // everything in one GLB
    EXPECT_EQ(out->files[0].path, out_path);
    EXPECT_EQ(out->files[0].bytes.size() % 4, 0u);
    writeAll(*out);
    expectValid(out_path);
    json o = parseGltfJson(out->files[0].bytes);
    expectInputKept(f.in_json, o, doc, out->summary.first_new_node);
    EXPECT_FALSE(o["buffers"][0].contains("uri"));
    ASSERT_EQ(o["buffers"].size(), 1u);
    EXPECT_EQ(out->summary.first_new_node, 3);
    EXPECT_EQ(out->summary.first_new_mesh, 1);
    // Collider nodes: identity transform, mesh on the node, hidden, geometry.mesh.
    for (int b = 0; b < 2; ++b) {
        const json& node = o["nodes"][3 + b];
        EXPECT_FALSE(node.contains("translation") || node.contains("rotation") || node.contains("matrix"));
        EXPECT_EQ(node["mesh"], 1 + b);
        EXPECT_EQ(node["extensions"]["KHR_node_visibility"]["visible"], false);
        const json& khr = node["extensions"]["KHR_physics_rigid_bodies"];
        EXPECT_EQ(khr["collider"]["geometry"], json({{"convexHull", true}, {"mesh", 1 + b}}));
        EXPECT_EQ(khr["motion"]["isKinematic"], true);
        EXPECT_EQ(khr["collider"]["collisionFilter"], b);
        const json& mesh = o["meshes"][1 + b];
        ASSERT_EQ(mesh["primitives"].size(), 1u);
        EXPECT_EQ(mesh["primitives"][0]["mode"], 4);
        EXPECT_EQ(mesh["primitives"][0]["attributes"].size(), 1u);
        EXPECT_FALSE(mesh["primitives"][0].contains("material"));
    }
    // Collision filters: own system each, disabled partner listed.
    const json& filters = o["extensions"]["KHR_physics_rigid_bodies"]["collisionFilters"];
    ASSERT_EQ(filters.size(), 2u);
    EXPECT_EQ(filters[0], json({{"collisionSystems", {"hip"}}, {"notCollideWithSystems", {"spine"}}}));
    EXPECT_EQ(filters[1], json({{"collisionSystems", {"spine"}}, {"notCollideWithSystems", {"hip"}}}));
    std::set<std::string> used(o["extensionsUsed"].begin(), o["extensionsUsed"].end());
    EXPECT_EQ(used,
              (std::set<std::string>{"EXT_proxycook_test_unknown", "KHR_physics_rigid_bodies", "KHR_node_visibility"}));
    expectReadBack(out_path, doc);
    // The original BIN bytes are the start of the new BIN chunk.
    auto in_c = gltf_container::splitGltfContainer(f.glb_bytes, "in");
    auto out_c = gltf_container::splitGltfContainer(out->files[0].bytes, "out");
    ASSERT_TRUE(in_c->bin && out_c->bin);
    EXPECT_EQ(out_c->bin->substr(0, in_c->bin->size()), *in_c->bin);
}

TEST(GltfPhysics, GltfToGltfRewritesUrisAndWritesPhysicsBin) {
    REQUIRE_NODE_TOOLS();
    Fixture f = makeFixture("gltf-gltf-gltf");
    ProxyDocument doc = makeCubesDocument();
    const fs::path out_path = f.dir / "out" / "deep" / "hero.gltf";
    auto out = writeGltfPhysics(doc, f.in_gltf, f.gltf_bytes, out_path, {});
    ASSERT_TRUE(out.ok()) << out.error().message();
    ASSERT_EQ(out->files.size(), 2u);
    EXPECT_EQ(out->files[1].path, f.dir / "out" / "deep" / "hero.physics.bin");
    writeAll(*out);
    expectValid(out_path);
    json o = json::parse(out->files[0].bytes);
    EXPECT_EQ(o["buffers"][0]["uri"], "../../in/boxman.bin");
    EXPECT_EQ(o["buffers"][1]["uri"], "hero.physics.bin");
    json in_json = f.in_json;
    in_json["buffers"][0]["uri"] = "../../in/boxman.bin";
    expectInputKept(in_json, o, doc, out->summary.first_new_node);
    expectReadBack(out_path, doc);
}

TEST(GltfPhysics, GltfToGlbEmbedsBufferZero) {
    REQUIRE_NODE_TOOLS();
    Fixture f = makeFixture("gltf-gltf-glb");
    ProxyDocument doc = makeCubesDocument();
    const fs::path out_path = f.dir / "hero.glb";
    auto out = writeGltfPhysics(doc, f.in_gltf, f.gltf_bytes, out_path, {});
    ASSERT_TRUE(out.ok()) << out.error().message();
    ASSERT_EQ(out->files.size(), 1u);
    writeAll(*out);
    expectValid(out_path);
    json o = parseGltfJson(out->files[0].bytes);
    EXPECT_FALSE(o["buffers"][0].contains("uri"));
    expectReadBack(out_path, doc);
}

TEST(GltfPhysics, GlbToGltfWritesBinChunkBeside) {
    REQUIRE_NODE_TOOLS();
    Fixture f = makeFixture("gltf-glb-gltf");
    ProxyDocument doc = makeCubesDocument();
    const fs::path out_path = f.dir / "hero.gltf";
    auto out = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, out_path, {});
    ASSERT_TRUE(out.ok()) << out.error().message();
    ASSERT_EQ(out->files.size(), 3u);
    EXPECT_EQ(out->files[1].path, f.dir / "hero.bin");
    writeAll(*out);
    expectValid(out_path);
    expectReadBack(out_path, doc);
}

TEST(GltfPhysics, NodeReferenceOmiBothAndDynamic) {
    REQUIRE_NODE_TOOLS();
    Fixture f = makeFixture("gltf-node-omi");
    ProxyDocument doc = makeCubesDocument(true);
    GltfPhysicsSettings settings;
    settings.collider_ref = ColliderRef::Node;
    settings.flavor = PhysicsFlavor::Both;
    settings.motion = BodyMotion::Dynamic;
    const fs::path out_path = f.dir / "hero.glb";
    auto out = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, out_path, settings);
    ASSERT_TRUE(out.ok()) << out.error().message();
    writeAll(*out);
    expectValid(out_path);
    json o = parseGltfJson(out->files[0].bytes);
    // Helper nodes follow the collider nodes and are in no scene.
    ASSERT_EQ(o["nodes"].size(), 3u + 3u + 3u);
    for (int b = 0; b < 3; ++b) {
        const json& khr = o["nodes"][3 + b]["extensions"]["KHR_physics_rigid_bodies"];
        EXPECT_EQ(khr["collider"]["geometry"]["node"], 6 + b);
        EXPECT_EQ(o["nodes"][6 + b]["mesh"], 1 + b);
        EXPECT_EQ(khr["motion"]["isKinematic"], false);
        const json& omi = o["nodes"][3 + b]["extensions"]["OMI_physics_body"];
        EXPECT_EQ(omi["motion"]["type"], "dynamic");
        EXPECT_EQ(omi["motion"]["mass"], doc.bodies[b].mass.mass);
        EXPECT_EQ(omi["collider"]["shape"], b);
        EXPECT_EQ(o["extensions"]["OMI_physics_shape"]["shapes"][b],
                  json({{"type", "convex"}, {"convex", {{"mesh", 1 + b}}}}));
    }
    EXPECT_EQ(o["nodes"][0]["children"], json({1, 3, 5}));  // hip: spine, hip collider, arm collider
    for (const json& scene : o["scenes"])
        for (const json& n : scene["nodes"])
            EXPECT_LT(n.get<int>(), 6);
    expectReadBack(out_path, doc, false);
}

TEST(GltfPhysics, OmiOnlyReadsBack) {
    REQUIRE_NODE_TOOLS();
    Fixture f = makeFixture("gltf-omi");
    ProxyDocument doc = makeCubesDocument();
    GltfPhysicsSettings settings;
    settings.flavor = PhysicsFlavor::Omi;
    const fs::path out_path = f.dir / "hero.gltf";
    auto out = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, out_path, settings);
    ASSERT_TRUE(out.ok()) << out.error().message();
    writeAll(*out);
    expectValid(out_path);
    json o = json::parse(out->files[0].bytes);
    EXPECT_FALSE(o["nodes"][3]["extensions"].contains("KHR_physics_rigid_bodies"));
    EXPECT_FALSE(o.contains("extensions") && o["extensions"].contains("KHR_physics_rigid_bodies"));
    auto back = readGltfPhysics(out_path);
    ASSERT_TRUE(back.ok());
    ASSERT_EQ(back->bodies.size(), 2u);
    EXPECT_EQ(back->bodies[1].extension, "OMI_physics_body");
    EXPECT_TRUE(back->bodies[1].is_kinematic);
    EXPECT_EQ(back->bodies[1].mass, doc.bodies[1].mass.mass);
    EXPECT_EQ(back->bodies[1].vertices.size(), 8u);
}

TEST(GltfPhysics, NoMeshOnColliderNodeAndNoPairs) {
    REQUIRE_NODE_TOOLS();
    Fixture f = makeFixture("gltf-nomesh");
    ProxyDocument doc = makeCubesDocument();
    doc.disabled_collisions.clear();
    GltfPhysicsSettings settings;
    settings.mesh_on_collider_node = false;
    const fs::path out_path = f.dir / "hero.glb";
    auto out = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, out_path, settings);
    ASSERT_TRUE(out.ok()) << out.error().message();
    writeAll(*out);
    expectValid(out_path);
    json o = parseGltfJson(out->files[0].bytes);
    EXPECT_FALSE(o["nodes"][3].contains("mesh"));
    EXPECT_FALSE(o["nodes"][3]["extensions"].contains("KHR_node_visibility"));
    EXPECT_FALSE(o["nodes"][3]["extensions"]["KHR_physics_rigid_bodies"]["collider"].contains("collisionFilter"));
    // No filters, but the document-level object is still there (empty): the reference Blender add-on finds no
    // bodies in a file without it.
    ASSERT_TRUE(o.contains("extensions"));
    EXPECT_EQ(o["extensions"]["KHR_physics_rigid_bodies"], json::object());
    std::set<std::string> used(o["extensionsUsed"].begin(), o["extensionsUsed"].end());
    EXPECT_EQ(used, (std::set<std::string>{"EXT_proxycook_test_unknown", "KHR_physics_rigid_bodies"}));
    expectReadBack(out_path, doc);
}

// An unnamed joint's collider and hull are named from its joint index, never just "_collider" / "_hull".
TEST(GltfPhysics, UnnamedJointsAreNamedFromTheirIndex) {
    Fixture f = makeFixture("gltf-unnamed");
    ProxyDocument doc = makeCubesDocument();
    doc.bodies[1].name.clear();
    GltfPhysicsSettings settings;
    settings.collider_ref = ColliderRef::Node;
    auto out = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, f.dir / "hero.glb", settings);
    ASSERT_TRUE(out.ok()) << out.error().message();
    json o = parseGltfJson(out->files[0].bytes);
    const std::string stem = "joint" + std::to_string(doc.bodies[1].joint);
    const int collider = out->summary.first_new_node + 1;
    EXPECT_EQ(o["nodes"][collider]["name"], stem + "_collider");
    EXPECT_EQ(o["meshes"][out->summary.first_new_mesh + 1]["name"], stem + "_hull");
    const int helper = o["nodes"][collider]["extensions"]["KHR_physics_rigid_bodies"]["collider"]["geometry"]["node"];
    EXPECT_EQ(o["nodes"][helper]["name"], stem + "_hull");
    for (const auto& node : o["nodes"])
        EXPECT_NE(node.value("name", "x").front(), '_') << node.dump();
}

// Ragdoll joints: a per-axis joint gets 1D angular limits on [0], [1] and [2] (no cone), a cone joint [0] and
// [1, 2]; both read back (readGltfPhysics) with the values written, and the file passes the physics validator.
TEST(GltfPhysics, PerAxisAndConeJointLimitsWriteAndReadBack) {
    Fixture f = makeFixture("gltf-joint-axes");
    ProxyDocument doc = makeCubesDocument(true);
    for (int child : {1, 2}) {
        ProxyJoint joint;
        joint.name = doc.bodies[size_t(child)].name;
        joint.child = child;
        joint.parent = 0;
        joint.pivot_in_child = {0, 0, 0};
        joint.pivot_in_parent = child == 1 ? Vec3{0, 1, 0} : Vec3{0, 0, 0};
        joint.source = "animation";
        joint.swing = 1.25;
        joint.twist_min = -0.25;
        joint.twist_max = 0.5;
        joint.swing_axes = child == 1;
        joint.swing1_min = -0.125, joint.swing1_max = 0.375;
        joint.swing2_min = -0.0625, joint.swing2_max = 2.25;
        doc.joints.push_back(joint);
    }
    const fs::path out_path = f.dir / "hero.glb";
    GltfPhysicsSettings settings;
    settings.motion = BodyMotion::Dynamic;  // joints come with dynamic bodies (--bodies ragdoll)
    auto out = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, out_path, settings);
    ASSERT_TRUE(out.ok()) << out.error().message();
    writeAll(*out);
    const json o = parseGltfJson(out->files[0].bytes);
    const json& physics_joints = o["extensions"]["KHR_physics_rigid_bodies"]["physicsJoints"];
    ASSERT_EQ(physics_joints.size(), 2u);
    std::vector<json> axes[2];
    for (size_t j = 0; j < 2; ++j)
        for (const json& limit : physics_joints[j]["limits"])
            if (limit.contains("angularAxes")) axes[j].push_back(limit["angularAxes"]);
    EXPECT_EQ(axes[0], (std::vector<json>{json::array({0}), json::array({1}), json::array({2})}));
    EXPECT_EQ(axes[1], (std::vector<json>{json::array({0}), json::array({1, 2})}));
    auto back = readGltfPhysics(out_path);
    ASSERT_TRUE(back.ok()) << back.error().message();
    ASSERT_EQ(back->joints.size(), 2u);
    const PhysicsJointReadback& a = back->joints[0];
    const PhysicsJointReadback& c = back->joints[1];
    EXPECT_TRUE(a.has_twist && a.has_swing1 && a.has_swing2 && !a.has_swing);
    EXPECT_EQ(a.swing1_min, -0.125);
    EXPECT_EQ(a.swing1_max, 0.375);
    EXPECT_EQ(a.swing2_min, -0.0625);
    EXPECT_EQ(a.swing2_max, 2.25);
    EXPECT_EQ(a.twist_min, -0.25);
    EXPECT_TRUE(c.has_twist && c.has_swing && !c.has_swing1 && !c.has_swing2);
    EXPECT_EQ(c.swing, 1.25);
    if (test::nodeModulesDir().empty()) return;
    // The specs folder the rest of the suite uses (skipped with a note when absent), not the script's own default.
    if (const std::optional<test::ProcessResult> r = test::runPhysicsSchemaCheck(out_path)) {
        EXPECT_EQ(r->exit_code, 0) << r->out << r->err;
        const json report = json::parse(r->out, nullptr, false);
        EXPECT_EQ(report.value("numErrors", -1), 0) << r->out << r->err;
    }
}

// The Draco plumbing with a stand-in codec (this test binary does not link Draco; tests/io covers the real codec):
// primitives carry KHR_draco_mesh_compression with a bufferView and the POSITION id, accessors have no bufferView
// but the decoded counts and bounds, the extension is used and required, and the reader hands the bytes back.
TEST(GltfPhysics, DracoPlumbing) {
    REQUIRE_NODE_TOOLS();
    Fixture f = makeFixture("gltf-draco");
    ProxyDocument doc = makeCubesDocument();
    GltfPhysicsSettings settings;
    settings.draco_encoder = [](std::span<const float> positions,
                                std::span<const uint32_t> indices) -> Result<DracoEncodedMesh> {
        DracoEncodedMesh m;
        m.bytes.assign(reinterpret_cast<const char*>(positions.data()), positions.size_bytes());
        m.bytes.append(reinterpret_cast<const char*>(indices.data()), indices.size_bytes());
        m.position_attribute_id = 7;
        m.vertex_count = static_cast<int64_t>(positions.size() / 3);
        m.index_count = static_cast<int64_t>(indices.size());
        m.decoded_min = {-0.5f, -0.5f, -0.5f};
        m.decoded_max = {0.5f, 0.5f, 0.5f};
        return m;
    };
    const fs::path out_path = f.dir / "hero.glb";
    auto out = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, out_path, settings);
    ASSERT_TRUE(out.ok()) << out.error().message();
    writeAll(*out);
    expectPhysicsSchemasAccept(out_path, /*expect_checked=*/false);
    json o = parseGltfJson(out->files[0].bytes);
    EXPECT_EQ(o["extensionsRequired"], json::array({"KHR_draco_mesh_compression"}));
    const json& primitive = o["meshes"][1]["primitives"][0];
    const json& draco = primitive["extensions"]["KHR_draco_mesh_compression"];
    EXPECT_EQ(draco["attributes"], json({{"POSITION", 7}}));
    const json& position = o["accessors"][primitive["attributes"]["POSITION"].get<int>()];
    EXPECT_FALSE(position.contains("bufferView"));
    EXPECT_EQ(position["count"], 8);
    EXPECT_EQ(position["min"], json({-0.5, -0.5, -0.5}));
    EXPECT_EQ(o["accessors"][primitive["indices"].get<int>()]["count"], 36);
    const json& view = o["bufferViews"][draco["bufferView"].get<int>()];
    EXPECT_EQ(view["byteLength"], 8 * 12 + 36 * 4);
    EXPECT_FALSE(view.contains("target"));
    auto flagged = readGltfPhysics(out_path);
    ASSERT_TRUE(flagged.ok());
    EXPECT_TRUE(flagged->bodies[0].draco_compressed);
    EXPECT_TRUE(flagged->bodies[0].vertices.empty());
    auto decoder = [](std::string_view bytes, int id) -> Result<DracoDecodedMesh> {
        EXPECT_EQ(id, 7);
        DracoDecodedMesh m;
        m.positions.resize(24);
        m.indices.resize(36);
        EXPECT_EQ(bytes.size(), 24 * 4 + 36 * 4u);
        std::memcpy(m.positions.data(), bytes.data(), 96);
        std::memcpy(m.indices.data(), bytes.data() + 96, 144);
        return m;
    };
    expectReadBack(out_path, doc, true, decoder);
}

TEST(GltfPhysics, PhysicsValidatorRejectsBadObjects) {
    REQUIRE_NODE_TOOLS();
    PROXYCOOK_REQUIRE_SPECS();
    // The checker must be able to fail: geometry with both mesh and node, a filter index out of range, and the
    // physics extension in extensionsRequired.
    fs::path dir = test::makeTempDir("gltf-bad");
    json bad = {{"asset", {{"version", "2.0"}}},
                {"extensionsUsed", {"KHR_physics_rigid_bodies"}},
                {"extensionsRequired", {"KHR_physics_rigid_bodies"}},
                {"nodes",
                 {{{"extensions",
                    {{"KHR_physics_rigid_bodies",
                      {{"collider", {{"geometry", {{"mesh", 0}, {"node", 0}}}, {"collisionFilter", 3}}},
                       {"motion", {{"mass", 0}}}}}}}}}}};
    test::writeFile(dir / "bad.gltf", bad.dump());
    const std::optional<test::ProcessResult> r = test::runPhysicsSchemaCheck(dir / "bad.gltf");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->exit_code, 1) << r->out << r->err;
    json report = json::parse(r->out);
    EXPECT_GE(report.value("numErrors", 0), 4) << report.dump(1);  // oneOf, mass, filter index, required
}

TEST(GltfPhysics, Errors) {
    Fixture f = makeFixture("gltf-errors");
    ProxyDocument doc = makeCubesDocument();
    auto bad_ext = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, f.dir / "x.json", {});
    ASSERT_FALSE(bad_ext.ok());
    EXPECT_EQ(bad_ext.error().kind, ErrorKind::Usage);
    ProxyDocument bad_node = doc;
    bad_node.bodies[1].node = 17;
    auto r1 = writeGltfPhysics(bad_node, f.in_glb, f.glb_bytes, f.dir / "x.glb", {});
    ASSERT_FALSE(r1.ok());
    EXPECT_EQ(r1.error().kind, ErrorKind::InvalidInput);
    EXPECT_NE(r1.error().message().find("body 1 'spine'"), std::string::npos) << r1.error().message();
    auto r2 = writeGltfPhysics(doc, f.in_glb, "{ not json", f.dir / "x.glb", {});
    ASSERT_FALSE(r2.ok());
    EXPECT_EQ(r2.error().kind, ErrorKind::InvalidInput);
    auto r3 = writeGltfPhysics(doc, f.in_glb, f.glb_bytes.substr(0, 30), f.dir / "x.glb", {});
    ASSERT_FALSE(r3.ok());
    EXPECT_EQ(r3.error().kind, ErrorKind::InvalidInput);
    ProxyDocument bad_pair = doc;
    bad_pair.disabled_collisions = {{0, 5}};
    EXPECT_FALSE(writeGltfPhysics(bad_pair, f.in_glb, f.glb_bytes, f.dir / "x.glb", {}).ok());
    ProxyDocument nan_mass = doc;
    nan_mass.bodies[0].mass.mass = std::nan("");
    auto r4 = writeGltfPhysics(nan_mass, f.in_glb, f.glb_bytes, f.dir / "x.glb", {});
    ASSERT_TRUE(r4.ok());  // mass fields left out: the engine computes them
    json o = parseGltfJson(r4->files[0].bytes);
    EXPECT_FALSE(o["nodes"][3]["extensions"]["KHR_physics_rigid_bodies"]["motion"].contains("mass"));
    json broken = f.in_json;
    broken["buffers"][0]["uri"] = 5;
    auto r6 = writeGltfPhysics(doc, f.in_gltf, broken.dump(), f.dir / "x.gltf", {});
    ASSERT_FALSE(r6.ok());
    EXPECT_EQ(r6.error().kind, ErrorKind::InvalidInput);
    EXPECT_EQ(r6.error().where, "buffer 0");
    // An external buffers[0] that is missing, when a .gltf input must be embedded into a .glb.
    fs::remove(f.dir / "in" / "boxman.bin");
    auto r5 = writeGltfPhysics(doc, f.in_gltf, f.gltf_bytes, f.dir / "x.glb", {});
    ASSERT_FALSE(r5.ok());
    EXPECT_EQ(r5.error().kind, ErrorKind::Io);
}

// Malformed members the writer reads, appends to or indexes: each is refused with a value naming the member by its
// JSON pointer, for .gltf and .glb output and every physics flavour, and nothing throws.
TEST(GltfPhysics, MalformedInputMembersAreErrorsNamingTheMember) {
    Fixture f = makeFixture("gltf-bad-members");
    const ProxyDocument doc = makeCubesDocument();
    struct Case {
        const char* pointer;
        std::function<void(json&)> breakIt;
    };
    const std::vector<Case> cases = {
        {"/nodes", [](json& j) { j["nodes"] = "not an array"; }},
        {"/nodes/2", [](json& j) { j["nodes"][2] = 7; }},
        {"/nodes/0/children", [](json& j) { j["nodes"][0]["children"] = 1; }},
        {"/nodes/0/children/0", [](json& j) { j["nodes"][0]["children"] = json::array({"spine"}); }},
        {"/nodes/0/children/1",
         [](json& j) {
             j["nodes"][0]["children"] = json::array({1, 99});
         }},
        {"/nodes/1/children/0", [](json& j) { j["nodes"][1]["children"] = json::array({-1}); }},
        {"/meshes", [](json& j) { j["meshes"] = json::object(); }},
        {"/buffers", [](json& j) { j["buffers"] = 3; }},
        {"/buffers/0", [](json& j) { j["buffers"][0] = "boxman.bin"; }},
        {"/buffers/0/byteLength", [](json& j) { j["buffers"][0]["byteLength"] = "1234"; }},
        {"/buffers/0/byteLength", [](json& j) { j["buffers"][0]["byteLength"] = -4; }},
        {"/bufferViews", [](json& j) { j["bufferViews"] = json::object(); }},
        {"/accessors", [](json& j) { j["accessors"] = nullptr; }},
        {"/images", [](json& j) { j["images"] = "a.png"; }},
        {"/images/0/uri",
         [](json& j) {
             j["images"] = json::array({{{"uri", 5}}});
         }},
        {"/extensions", [](json& j) { j["extensions"] = json::array(); }},
        {"/extensions/KHR_physics_rigid_bodies", [](json& j) { j["extensions"]["KHR_physics_rigid_bodies"] = 1; }},
        {"/extensions/KHR_physics_rigid_bodies/collisionFilters",
         [](json& j) { j["extensions"]["KHR_physics_rigid_bodies"]["collisionFilters"] = json::object(); }},
        {"/extensions/KHR_physics_rigid_bodies/physicsJoints",
         [](json& j) { j["extensions"]["KHR_physics_rigid_bodies"]["physicsJoints"] = "x"; }},
        {"/extensions/KHR_implicit_shapes/shapes",
         [](json& j) { j["extensions"]["KHR_implicit_shapes"]["shapes"] = 2; }},
        {"/extensions/OMI_physics_shape", [](json& j) { j["extensions"]["OMI_physics_shape"] = json::array(); }},
        {"/extensions/OMI_physics_shape/shapes", [](json& j) { j["extensions"]["OMI_physics_shape"]["shapes"] = 0; }},
        {"/extensionsUsed", [](json& j) { j["extensionsUsed"] = "KHR_physics_rigid_bodies"; }},
        {"/extensionsUsed/1", [](json& j) { j["extensionsUsed"].push_back(3); }},
        {"/extensionsRequired", [](json& j) { j["extensionsRequired"] = json::object(); }},
        {"/asset", [](json& j) { j["asset"] = "2.0"; }},
        {"/asset/generator", [](json& j) { j["asset"]["generator"] = 12; }},
    };
    for (const Case& c : cases) {
        json broken = f.in_json;
        c.breakIt(broken);
        const std::string bytes = broken.dump();
        for (const char* out : {"x.gltf", "x.glb"}) {
            for (PhysicsFlavor flavor : {PhysicsFlavor::Khr, PhysicsFlavor::Omi, PhysicsFlavor::Both}) {
                GltfPhysicsSettings settings;
                settings.flavor = flavor;
                settings.motion = BodyMotion::Dynamic;
                SCOPED_TRACE(std::string(c.pointer) + " -> " + out + " flavour " + std::to_string(int(flavor)));
                std::optional<Result<GltfPhysicsOutput>> r;
                EXPECT_NO_THROW(r.emplace(writeGltfPhysics(doc, f.in_gltf, bytes, f.dir / out, settings)));
                ASSERT_TRUE(r.has_value());
                ASSERT_FALSE(r->ok());
                EXPECT_EQ(r->error().kind, ErrorKind::InvalidInput);
                EXPECT_EQ(r->error().code, "bad-member") << r->error().message();
                EXPECT_EQ(r->error().where, c.pointer) << r->error().message();
                EXPECT_EQ(r->error().file, f.in_gltf.string());
            }
        }
    }
    // The unbroken input goes through with the same settings, so the refusals above are the members' doing.
    for (const char* out : {"x.gltf", "x.glb"}) {
        GltfPhysicsSettings settings;
        settings.flavor = PhysicsFlavor::Both;
        settings.motion = BodyMotion::Dynamic;
        auto r = writeGltfPhysics(doc, f.in_gltf, f.in_json.dump(), f.dir / out, settings);
        EXPECT_TRUE(r.ok()) << r.error().message();
    }
}

// No bodies on an input without buffers: nothing to store, so no buffer is added (a buffer of byteLength 0 would be
// invalid glTF), for .glb as for .gltf.
TEST(GltfPhysics, NoBodiesOnAnInputWithoutBuffersAddsNoBuffer) {
    const fs::path dir = test::makeTempDir("gltf-no-bodies");
    const std::string input = R"({"asset":{"version":"2.0"},"nodes":[{"name":"root"}]})";
    for (const char* out : {"x.glb", "x.gltf"}) {
        SCOPED_TRACE(out);
        auto r = writeGltfPhysics(ProxyDocument{}, dir / "in.gltf", input, dir / out, {});
        ASSERT_TRUE(r.ok()) << r.error().message();
        ASSERT_EQ(r->files.size(), 1u);
        const json o = parseGltfJson(r->files[0].bytes);
        EXPECT_FALSE(o.contains("buffers")) << o.dump();
        EXPECT_EQ(o["nodes"].size(), 1u);
        EXPECT_EQ(r->summary.bodies_written, 0);
    }
}

TEST(GltfPhysics, CollisionSystemNamesStayDistinct) {
    Fixture f = makeFixture("gltf-names");
    ProxyDocument doc = makeCubesDocument(true);
    doc.bodies[0].name = "a";
    doc.bodies[1].name = "a";
    doc.bodies[2].name = "";
    doc.disabled_collisions = {{0, 1}, {1, 2}};
    auto out = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, f.dir / "n.glb", {});
    ASSERT_TRUE(out.ok());
    json filters = parseGltfJson(out->files[0].bytes)["extensions"]["KHR_physics_rigid_bodies"]["collisionFilters"];
    EXPECT_EQ(filters[0], json({{"collisionSystems", {"a#0"}}, {"notCollideWithSystems", {"a#1"}}}));
    EXPECT_EQ(filters[1], json({{"collisionSystems", {"a#1"}}, {"notCollideWithSystems", {"a#0", "#2"}}}));
    EXPECT_EQ(filters[2], json({{"collisionSystems", {"#2"}}, {"notCollideWithSystems", {"a#1"}}}));
    doc.bodies[2].name = "a#1";  // collides with the renamed body 1: all fall back to "#<index>"
    out = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, f.dir / "n.glb", {});
    ASSERT_TRUE(out.ok());
    filters = parseGltfJson(out->files[0].bytes)["extensions"]["KHR_physics_rigid_bodies"]["collisionFilters"];
    EXPECT_EQ(filters[1], json({{"collisionSystems", {"#1"}}, {"notCollideWithSystems", {"#0", "#2"}}}));
}

TEST(GltfPhysics, DeterministicBytes) {
    Fixture f = makeFixture("gltf-determinism");
    ProxyDocument doc = makeCubesDocument(true);
    auto a = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, f.dir / "a.glb", {});
    auto b = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, f.dir / "a.glb", {});
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->files[0].bytes, b->files[0].bytes);
}

// --- cooking a cooked file -----------------------------------------------------------------------------------

struct RecookVariant {
    const char* name;
    GltfPhysicsSettings settings;
};

std::vector<RecookVariant> recookVariants() {
    std::vector<RecookVariant> variants(4);
    variants[0].name = "khr";
    variants[1].name = "both_node_dynamic";
    variants[1].settings.flavor = PhysicsFlavor::Both;
    variants[1].settings.collider_ref = ColliderRef::Node;
    variants[1].settings.motion = BodyMotion::Dynamic;
    variants[2].name = "omi";
    variants[2].settings.flavor = PhysicsFlavor::Omi;
    variants[3].name = "khr_no_mesh_on_node";
    variants[3].settings.mesh_on_collider_node = false;
    for (RecookVariant& v : variants)
        v.settings.generator = "proxycook 9.9.9";
    return variants;
}

Result<GltfPhysicsOutput> writeFromFile(const ProxyDocument& doc, const fs::path& input, const fs::path& output,
                                        const GltfPhysicsSettings& settings) {
    return writeGltfPhysics(doc, input, test::readFile(input), output, settings);
}

// Every file of `a` equals the same file of `b` (same paths, same bytes).
void expectSameFiles(const GltfPhysicsOutput& a, const GltfPhysicsOutput& b, const std::string& label) {
    ASSERT_EQ(a.files.size(), b.files.size()) << label;
    for (size_t k = 0; k < a.files.size(); ++k) {
        EXPECT_EQ(a.files[k].path, b.files[k].path) << label;
        EXPECT_TRUE(a.files[k].bytes == b.files[k].bytes) << label << ": " << a.files[k].path << " differs";
    }
}

// Writing onto an earlier output replaces its bodies: the bytes are those of writing onto the original, for every
// pair of settings (first cook with one, re-cook with another) and for .glb -> .glb, .gltf -> .glb, .gltf -> .gltf.
TEST(GltfPhysicsRecook, SameBytesAsCookingTheOriginal) {
    Fixture f = makeFixture("gltf-recook");
    const ProxyDocument doc = makeCubesDocument(true);
    const std::vector<RecookVariant> variants = recookVariants();
    struct Route {
        const char* name;
        fs::path input;
        const char* ext;
    };
    const std::vector<Route> routes = {
        {"glb_glb", f.in_glb, ".glb"}, {"gltf_glb", f.in_gltf, ".glb"}, {"gltf_gltf", f.in_gltf, ".gltf"}};
    for (const Route& route : routes)
        for (const RecookVariant& first : variants)
            for (const RecookVariant& second : variants) {
                const std::string label = std::string(route.name) + " " + first.name + " -> " + second.name;
                const fs::path base = f.dir / route.name / (std::string(first.name) + "_" + second.name);
                const fs::path cooked = base / "first" / (std::string("hero") + route.ext);
                auto once = writeFromFile(doc, route.input, cooked, first.settings);
                ASSERT_TRUE(once.ok()) << label << ": " << once.error().message();
                writeAll(*once);
                const fs::path out = base / "second" / (std::string("hero") + route.ext);
                auto again = writeFromFile(doc, cooked, out, second.settings);
                ASSERT_TRUE(again.ok()) << label << ": " << again.error().message();
                auto direct = writeFromFile(doc, route.input, out, second.settings);
                ASSERT_TRUE(direct.ok()) << label;
                expectSameFiles(*again, *direct, label);
                EXPECT_EQ(again->summary.previous_bodies_removed, 3) << label;
                ASSERT_EQ(again->summary.warnings.size(), 1u) << label;
                EXPECT_EQ(again->summary.warnings[0].code, "previous-cook-replaced");
                EXPECT_EQ(again->summary.warnings[0].message,
                          "replaced the 3 physics bodies an earlier proxycook cook wrote");
                EXPECT_EQ(direct->summary.previous_bodies_removed, 0);
                EXPECT_TRUE(direct->summary.warnings.empty());
            }
}

// A hand-made body stays (and is named in a warning) while the earlier cook's bodies are replaced.
TEST(GltfPhysicsRecook, HandMadeBodyIsKept) {
    Fixture f = makeFixture("gltf-recook-hand");
    const ProxyDocument doc = makeCubesDocument();
    json hand = f.in_json;
    hand["nodes"][0]["extensions"]["KHR_physics_rigid_bodies"] = {
        {"collider", {{"geometry", {{"mesh", 0}, {"convexHull", true}}}}}};
    hand["extensionsUsed"].push_back("KHR_physics_rigid_bodies");
    const fs::path input = f.dir / "in" / "hand.gltf";
    test::writeFile(input, hand.dump());
    GltfPhysicsSettings settings = recookVariants()[0].settings;
    auto once = writeFromFile(doc, input, f.dir / "first" / "hero.glb", settings);
    ASSERT_TRUE(once.ok()) << once.error().message();
    writeAll(*once);
    EXPECT_EQ(once->summary.warnings.size(), 1u);  // the hand-made body, kept
    auto again = writeFromFile(doc, f.dir / "first" / "hero.glb", f.dir / "second" / "hero.glb", settings);
    auto direct = writeFromFile(doc, input, f.dir / "second" / "hero.glb", settings);
    ASSERT_TRUE(again.ok() && direct.ok());
    expectSameFiles(*again, *direct, "hand-made body");
    ASSERT_EQ(again->summary.warnings.size(), 2u);
    EXPECT_EQ(again->summary.warnings[1].code, "physics-kept");
    EXPECT_EQ(again->summary.warnings[1].message,
              "the input's other 1 physics body (node 0 'hip') are kept beside the new ones");
    EXPECT_EQ(direct->summary.warnings[0].message,
              "the input already has 1 physics body (node 0 'hip'), kept beside the new ones: it was not written by "
              "proxycook");
}

// What the writer cannot prove is only its own earlier output stays in place, and the new bodies are added.
TEST(GltfPhysicsRecook, AnythingElseIsKept) {
    Fixture f = makeFixture("gltf-recook-kept");
    const ProxyDocument doc = makeCubesDocument();
    GltfPhysicsSettings settings = recookVariants()[0].settings;
    auto once = writeGltfPhysics(doc, f.in_glb, f.glb_bytes, f.dir / "first.glb", settings);
    ASSERT_TRUE(once.ok());
    const json cooked = parseGltfJson(once->files[0].bytes);
    auto container = gltf_container::splitGltfContainer(once->files[0].bytes, "first");
    ASSERT_TRUE(container.ok());
    struct Edit {
        const char* reason;
        std::function<void(json&)> apply;
        std::string generator = "proxycook 9.9.9";
    };
    const std::vector<Edit> edits = {
        {"no collider nodes of ours at the end of the node list",
         [](json& j) {
             j["nodes"].push_back({{"name", "added later"}});
         }},
        {"an animation targets node 4", [](json& j) { j["animations"][0]["channels"][0]["target"]["node"] = 4; }},
        {"node 1 draws one of its hull meshes", [](json& j) { j["nodes"][1]["mesh"] = 2; }},
        {"it was not written by proxycook", [](json&) {}, "somebody else"},
        {"collider node 3 is not a child of a joint", [](json& j) { j["nodes"][0]["children"] = {1}; }},
    };
    for (const Edit& edit : edits) {
        json edited = cooked;
        edit.apply(edited);
        edited["asset"]["generator"] = edit.generator;
        const std::string bytes = gltf_container::joinGlb(edited.dump(), container->bin);
        auto again = writeGltfPhysics(doc, f.dir / "edited.glb", bytes, f.dir / "second.glb", settings);
        ASSERT_TRUE(again.ok()) << edit.reason << ": " << again.error().message();
        EXPECT_EQ(again->summary.previous_bodies_removed, 0) << edit.reason;
        ASSERT_EQ(again->summary.warnings.size(), 1u) << edit.reason;
        EXPECT_EQ(again->summary.warnings[0].code, "physics-kept");
        EXPECT_NE(again->summary.warnings[0].message.find(edit.reason), std::string::npos)
            << again->summary.warnings[0].message;
        const json out = parseGltfJson(again->files[0].bytes);
        EXPECT_EQ(out["nodes"].size(), edited["nodes"].size() + 2) << edit.reason;  // everything kept, 2 added
    }
}

TEST(GltfContainer, UriRebasing) {
    using gltf_container::rebaseUri;
    EXPECT_EQ(rebaseUri("a b.bin", "/x/in", "/x/in"), "a b.bin");  // same folder: untouched
    EXPECT_EQ(rebaseUri("a%20b.bin", "/x/in", "/x/out"), "../in/a%20b.bin");
    EXPECT_EQ(rebaseUri("tex/skin.png", "/x", "/x/out"), "../tex/skin.png");
    EXPECT_EQ(rebaseUri("data:application/octet-stream;base64,AAAA", "/x", "/y"),
              "data:application/octet-stream;base64,AAAA");
    EXPECT_EQ(rebaseUri("https://example.com/a.bin", "/x", "/y"), "https://example.com/a.bin");
    std::string bytes;
    EXPECT_TRUE(gltf_container::decodeDataUri("data:application/octet-stream;base64,AAECAw==", bytes));
    EXPECT_EQ(bytes, std::string("\x00\x01\x02\x03", 4));
}

}  // namespace
}  // namespace proxycook

namespace proxycook {
namespace {

// Real files: the generated testdata and corpus models (skipped when absent) get a small cube body on every joint
// of skin 0; .glb and .gltf outputs in another folder must validate, keep the input's objects (texture URIs
// rewritten) and read back.
void cookRealFile(const fs::path& input, const std::string& label) {
    SCOPED_TRACE(input.string());
    const std::string bytes = test::readFile(input);
    const json in = parseGltfJson(bytes);
    ASSERT_TRUE(in.contains("skins"));
    ProxyDocument doc;
    for (const json& joint : in["skins"][0]["joints"]) {
        ProxyBody body;
        body.node = joint.get<int>();
        body.name = in["nodes"][body.node].value("name", std::string());
        body.shapes.push_back(boxHull({-0.01, -0.01, -0.01}, {0.01, 0.02, 0.01}));
        auto mass = computeHullMass(body.shapes[0], 1000);
        ASSERT_TRUE(mass.ok());
        body.mass = *mass;
        doc.bodies.push_back(std::move(body));
    }
    for (size_t b = 1; b < doc.bodies.size(); ++b)
        doc.disabled_collisions.emplace_back(0, static_cast<int>(b));
    const fs::path dir = test::makeTempDir(label);
    const json input_report = runTool("validate-gltf.mjs", input, false);
    for (const char* ext : {".glb", ".gltf"}) {
        const fs::path out_path = dir / "out" / (input.stem().string() + "_physics" + ext);
        auto out = writeGltfPhysics(doc, input, bytes, out_path, {});
        ASSERT_TRUE(out.ok()) << out.error().message();
        writeAll(*out);
        expectValid(out_path, &input_report);
        const json o = parseGltfJson(out->files[0].bytes);
        for (const char* key : {"meshes", "skins", "animations", "materials", "textures", "samplers"}) {
            if (!in.contains(key)) continue;
            for (size_t i = 0; i < in[key].size(); ++i)
                EXPECT_EQ(o[key][i], in[key][i]) << key << " " << i;
        }
        for (size_t i = 0; in.contains("accessors") && i < in["accessors"].size(); ++i)
            EXPECT_EQ(o["accessors"][i], in["accessors"][i]);
        for (size_t i = 0; in.contains("bufferViews") && i < in["bufferViews"].size(); ++i)
            EXPECT_EQ(o["bufferViews"][i], in["bufferViews"][i]);
        auto back = readGltfPhysics(out_path);
        ASSERT_TRUE(back.ok()) << back.error().message();
        ASSERT_EQ(back->bodies.size(), doc.bodies.size());
        for (size_t b = 0; b < doc.bodies.size(); ++b) {
            EXPECT_EQ(back->bodies[b].parent_node, doc.bodies[b].node);
            EXPECT_EQ(back->bodies[b].mass, doc.bodies[b].mass.mass);
            EXPECT_EQ(back->bodies[b].vertices.size(), 8u);
        }
        ::testing::Test::RecordProperty(label + ext + "_input_bytes", std::to_string(bytes.size()));
        ::testing::Test::RecordProperty(label + ext + "_output_bytes", std::to_string(out->files[0].bytes.size()));
    }
}

TEST(GltfPhysicsRealFiles, GeneratedTestdata) {
    REQUIRE_NODE_TOOLS();
    int found = 0;
    for (const char* name : {"boxman.glb", "layouts.gltf"}) {
        const fs::path path = test::testdataDir() / name;
        if (!fs::exists(path)) continue;
        ++found;
        cookRealFile(path, std::string("gltf-testdata-") + name);
    }
    if (!found) GTEST_SKIP() << "testdata not generated yet";
}

TEST(GltfPhysicsRealFiles, Corpus) {
    REQUIRE_NODE_TOOLS();
    PROXYCOOK_REQUIRE_CORPUS();
    // External buffer + image (URIs rewritten), a Draco input (stays compressed), an embedded data: URI.
    for (const char* name : {"CesiumMan/glTF/CesiumMan.gltf", "RiggedFigure/glTF-Draco/RiggedFigure.gltf",
                             "SimpleSkin/glTF-Embedded/SimpleSkin.gltf"}) {
        const fs::path path = test::corpusDir() / name;
        if (!fs::exists(path)) continue;
        std::string label = std::string("gltf-corpus-") + name;
        std::replace(label.begin(), label.end(), '/', '-');
        cookRealFile(path, label);
    }
}

}  // namespace
}  // namespace proxycook
