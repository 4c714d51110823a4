// --shape end to end (issue 16): every corpus character cooks with every primitive shape to a proxy file the schema
// and `validate` accept, whose every body is the shape asked for (or the convex hull with a "shape-fallback"
// warning), contains all its points and is no smaller than its full hull; to a .glb the Khronos validator, the
// physics schemas (KHR_implicit_shapes included) and a real engine (Jolt: SphereShape, BoxShape, CapsuleShape agree
// with the file's mass, centre and inertia within 1e-5; TaperedCapsuleShape is only built, Jolt approximates its
// mass by a box) accept, and cooking that .glb again gives the same bytes.
#include <gtest/gtest.h>
#include <algorithm>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli/cli_test_helpers.h"
#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::vector<std::string> kShapes{"sphere", "box", "capsule", "tapered-capsule", "auto"};

std::vector<fs::path> shapeCharacters() {
    std::vector<fs::path> out;
    if (corpusDir().empty()) return out;
    for (const char* f : {"CesiumMan/glTF-Binary/CesiumMan.glb", "RiggedFigure/glTF-Binary/RiggedFigure.glb",
                          "RiggedSimple/glTF-Binary/RiggedSimple.glb", "Fox/glTF-Binary/Fox.glb", "Xbot/Xbot.glb"})
        out.push_back(corpusDir() / f);
    return out;
}

// The proxy file's own checks, per body: the shape type asked for, or convex with a fallback warning naming it.
void checkProxy(const Json& doc, const std::string& shape, const fs::path& input) {
    std::set<std::string> fell_back;
    for (const Json& w : doc["warnings"])
        if (w["code"] == "shape-fallback") fell_back.insert(w["message"].get<std::string>());
    int primitives = 0;
    for (const Json& body : doc["bodies"]) {
        const std::string name = body["name"].get<std::string>();
        ASSERT_EQ(body["shapes"].size(), 1u) << input << " " << name;
        const Json& s = body["shapes"][0];
        const std::string type = s["type"].get<std::string>();
        const Json& q = body["quality"];
        if (type == "convex") {
            bool warned = false;
            for (const std::string& m : fell_back)
                warned = warned || m.find("'" + name + "'") != std::string::npos;
            EXPECT_TRUE(warned) << input << " " << shape << ": body '" << name << "' is convex without a warning";
            EXPECT_FALSE(q.contains("shapeMaxGap"));
            continue;
        }
        ++primitives;
        // A capsule or tapered capsule of zero length is written as a sphere.
        if (shape == "sphere" || shape == "box") {
            EXPECT_EQ(type, shape) << input << " " << name;
        }
        if (shape == "capsule") {
            EXPECT_TRUE(type == "capsule" || type == "sphere") << type;
        }
        if (shape == "tapered-capsule") {
            EXPECT_TRUE(type == "tapered-capsule" || type == "sphere") << type;
        }
        EXPECT_EQ(q["pointsOutside"], 0) << input << " " << name;
        EXPECT_GE(q["shapeVolumeOverHull"].get<double>(), 1 - 1e-9) << input << " " << name;
        EXPECT_GE(q["shapeMaxGap"].get<double>(), 0);
        if (shape == "auto") {
            EXPECT_LE(q["shapeVolumeOverHull"].get<double>(), 1.5) << input << " " << name;
        }
    }
    if (shape != "auto") {
        EXPECT_GT(primitives, 0) << input << " " << shape;
    }
}

// One test per shape, so the five run side by side under ctest -j.
class ShapesOnCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(ShapesOnCorpus, EveryCharacter) {
    PROXYCOOK_REQUIRE_CORPUS();
    const bool node_tools = haveJolt();
    const fs::path dir = makeTempDir("shapes-corpus");
    for (const fs::path& input : thinnedInSanitizerBuild(shapeCharacters(), 3)) {
        const int input_errors = node_tools ? validatorErrors(input) : 0;
        for (const std::string& shape : {GetParam()}) {
            const std::string stem = input.stem().string() + "-" + shape;
            // Proxy JSON: schema, validate (primitive invariants and analytic masses), body checks.
            const fs::path json = dir / (stem + ".json");
            ProcessResult r = runProxycook({"cook", input.string(), "-o", json.string(), "--shape", shape, "-q"});
            ASSERT_EQ(r.exit_code, 0) << input << " " << shape << "\n" << r.err;
            checkProxy(Json::parse(readFile(json)), shape, input);
            ProcessResult valid = runProxycook({"validate", json.string()});
            EXPECT_EQ(valid.exit_code, 0) << json << "\n" << valid.out << valid.err;
            if (node_tools) {
                ProcessResult schema =
                    runProcess({"node", (sourceDir() / "tools/validate-json.mjs").string(),
                                (sourceDir() / "schemas/collision-proxy.schema.json").string(), json.string()});
                EXPECT_EQ(schema.exit_code, 0) << json << "\n" << schema.out << schema.err;
            }
            // glTF with both KHR and OMI physics (--engine jolt so the convex fallbacks are Jolt-ready too).
            const fs::path glb = dir / (stem + ".glb");
            r = runProxycook({"cook", input.string(), "-o", glb.string(), "--shape", shape, "--engine", "jolt",
                              "--gltf-physics", "both", "-q"});
            ASSERT_EQ(r.exit_code, 0) << input << " " << shape << "\n" << r.err;
            const std::string bytes = readFile(glb);
            // Cooking the cooked file again replaces what the first cook added: the same bytes.
            const fs::path again = dir / (stem + "-again.glb");
            r = runProxycook({"cook", glb.string(), "-o", again.string(), "--shape", shape, "--engine", "jolt",
                              "--gltf-physics", "both", "-q"});
            ASSERT_EQ(r.exit_code, 0) << glb << "\n" << r.err;
            EXPECT_TRUE(readFile(again) == bytes) << glb << ": cook(cook(x)) != cook(x)";
            if (!node_tools) continue;
            EXPECT_LE(validatorErrors(glb), std::max(input_errors, 0)) << glb;
            if (const std::optional<ProcessResult> physics = runPhysicsSchemaCheck(glb)) {
                EXPECT_EQ(physics->exit_code, 0) << glb << "\n" << physics->out << physics->err;
            }
            ProcessResult jolt = runProcess({"node", (sourceDir() / "tools/jolt-check.mjs").string(), glb.string()});
            EXPECT_EQ(jolt.exit_code, 0) << glb << "\n" << jolt.out.substr(0, 3000) << jolt.err;
            const Json report = Json::parse(jolt.out, nullptr, false);
            ASSERT_FALSE(report.is_discarded()) << jolt.out << jolt.err;
            EXPECT_EQ(report["rejected"], 0) << glb;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Shapes, ShapesOnCorpus, ::testing::ValuesIn(kShapes),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                             std::string name = param_info.param;
                             std::replace(name.begin(), name.end(), '-', '_');
                             return name;
                         });

// The glTF layout: KHR_implicit_shapes used (never required), every primitive collider at its shape's frame with
// geometry.shape indexing the root shapes, a tapered capsule as a capsule with two radii.
TEST(Shapes, GltfColliderLayout) {
    PROXYCOOK_REQUIRE_CORPUS();
    const fs::path dir = makeTempDir("shapes-gltf");
    const fs::path input = corpusDir() / "CesiumMan/glTF-Binary/CesiumMan.glb";
    const fs::path out = dir / "cm.gltf";
    ProcessResult r = runProxycook(
        {"cook", input.string(), "-o", out.string(), "--shape", "tapered-capsule", "--gltf-physics", "both", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json g = Json::parse(readFile(out));
    const Json used = g["extensionsUsed"];
    EXPECT_NE(std::find(used.begin(), used.end(), "KHR_implicit_shapes"), used.end());
    if (g.contains("extensionsRequired")) {
        const Json required = g["extensionsRequired"];
        EXPECT_EQ(std::find(required.begin(), required.end(), "KHR_implicit_shapes"), required.end());
    }
    const Json& shapes = g["extensions"]["KHR_implicit_shapes"]["shapes"];
    ASSERT_GT(shapes.size(), 0u);
    int tapered = 0;
    size_t next = 0;
    for (const Json& node : g["nodes"]) {
        if (!node.contains("extensions") || !node["extensions"].contains("KHR_physics_rigid_bodies")) continue;
        const Json& geometry = node["extensions"]["KHR_physics_rigid_bodies"]["collider"]["geometry"];
        if (!geometry.contains("shape")) continue;
        EXPECT_EQ(geometry["shape"].get<size_t>(), next++) << "shapes in body order";
        EXPECT_TRUE(node.contains("translation") && node.contains("rotation")) << node["name"];
        const Json& shape = shapes[geometry["shape"].get<size_t>()];
        if (shape["type"] == "capsule") {
            EXPECT_GT(shape["capsule"]["height"].get<double>(), 0);
            if (shape["capsule"]["radiusTop"] != shape["capsule"]["radiusBottom"]) ++tapered;
        }
    }
    EXPECT_EQ(next, shapes.size());
    EXPECT_GT(tapered, 0);
    // OMI: sphere, box or capsule only (no tapered capsule in OMI_physics_shape).
    for (const Json& s : g["extensions"]["OMI_physics_shape"]["shapes"]) {
        EXPECT_TRUE(s["type"] == "convex" || s["type"] == "sphere" || s["type"] == "box" || s["type"] == "capsule")
            << s;
    }
    // A convex cook of the primitive file gives exactly the convex cook of the input.
    const fs::path convex_a = dir / "a.glb", convex_b = dir / "b.glb";
    ASSERT_EQ(runProxycook({"cook", input.string(), "-o", convex_a.string(), "-q"}).exit_code, 0);
    const fs::path primitive_glb = dir / "p.glb";
    ASSERT_EQ(runProxycook({"cook", input.string(), "-o", primitive_glb.string(), "--shape", "box", "-q"}).exit_code,
              0);
    ASSERT_EQ(runProxycook({"cook", primitive_glb.string(), "-o", convex_b.string(), "-q"}).exit_code, 0);
    EXPECT_TRUE(readFile(convex_a) == readFile(convex_b));
}

TEST(Shapes, DeterministicAtAnyJobCount) {
    PROXYCOOK_REQUIRE_CORPUS();
    const fs::path dir = makeTempDir("shapes-jobs");
    const fs::path input = corpusDir() / "CesiumMan/glTF-Binary/CesiumMan.glb";
    std::string first;
    for (const char* jobs : {"1", "2", "5"}) {
        const fs::path out = dir / (std::string("j") + jobs + ".json");
        ASSERT_EQ(runProxycook({"cook", input.string(), "-o", out.string(), "--shape", "auto", "--jobs", jobs, "-q"})
                      .exit_code,
                  0);
        if (first.empty()) {
            first = readFile(out);
        } else {
            EXPECT_TRUE(readFile(out) == first) << jobs;
        }
    }
}

// Per-joint "shape" in the config file; the command line wins over it; settings record it.
TEST(Shapes, ConfigPerJointShape) {
    PROXYCOOK_REQUIRE_CORPUS();
    const fs::path dir = makeTempDir("shapes-config");
    const fs::path input = corpusDir() / "CesiumMan/glTF-Binary/CesiumMan.glb";
    const fs::path config = dir / "config.json";
    writeFile(config, R"({"joints": {"leg*": {"shape": "capsule"}}})");
    const fs::path out = dir / "out.json";
    ProcessResult r = runProxycook({"cook", input.string(), "-o", out.string(), "--config", config.string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json doc = Json::parse(readFile(out));
    EXPECT_EQ(doc["settings"]["joints[leg*].shape"], "capsule");
    EXPECT_FALSE(doc["settings"].contains("shape"));
    int capsules = 0;
    for (const Json& body : doc["bodies"]) {
        const std::string name = body["name"].get<std::string>();
        const std::string type = body["shapes"][0]["type"].get<std::string>();
        if (name.rfind("leg", 0) != 0) {
            EXPECT_EQ(type, "convex") << name;
        } else if (type == "capsule") {
            ++capsules;
        }
    }
    EXPECT_GT(capsules, 0);
    ASSERT_EQ(runProxycook({"validate", out.string()}).exit_code, 0);
    // --shape on the command line beats the per-joint setting.
    r = runProxycook(
        {"cook", input.string(), "-o", out.string(), "--config", config.string(), "--shape", "sphere", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json sphere_doc = Json::parse(readFile(out));  // named: a range-for over a temporary's member dangles
    for (const Json& body : sphere_doc["bodies"]) {
        const std::string type = body["shapes"][0]["type"].get<std::string>();
        EXPECT_TRUE(type == "sphere" || type == "convex") << type;
    }
    // An unknown shape name is refused with the config pointer.
    writeFile(config, R"({"joints": {"leg*": {"shape": "cylinder"}}})");
    r = runProxycook({"cook", input.string(), "-o", out.string(), "--config", config.string(), "-q"});
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find("/joints/leg*/shape"), std::string::npos) << r.err;
}

// validate checks a primitive's own invariants and its analytic mass; diff sees a changed parameter.
TEST(Shapes, ValidateAndDiffKnowPrimitives) {
    PROXYCOOK_REQUIRE_CORPUS();
    const fs::path dir = makeTempDir("shapes-validate");
    const fs::path input = corpusDir() / "CesiumMan/glTF-Binary/CesiumMan.glb";
    const fs::path out = dir / "out.json";
    ASSERT_EQ(runProxycook({"cook", input.string(), "-o", out.string(), "--shape", "capsule", "-q"}).exit_code, 0);
    Json doc = Json::parse(readFile(out));
    size_t b = 0;
    while (b < doc["bodies"].size() && doc["bodies"][b]["shapes"][0]["type"] != "capsule")
        ++b;
    ASSERT_LT(b, doc["bodies"].size());
    auto check = [&](const Json& edited, const std::string& expect_in_output) {
        const fs::path bad = dir / "bad.json";
        writeFile(bad, edited.dump(2));
        ProcessResult v = runProxycook({"validate", bad.string()});
        EXPECT_NE(v.exit_code, 0) << expect_in_output;
        EXPECT_NE((v.out + v.err).find(expect_in_output), std::string::npos) << v.out << v.err;
        return bad;
    };
    Json edited = doc;
    edited["bodies"][b]["shapes"][0]["radius"] = -0.1;
    check(edited, "/bodies/" + std::to_string(b) + "/shapes/0/radius");
    edited = doc;
    edited["bodies"][b]["shapes"][0]["radius"] = doc["bodies"][b]["shapes"][0]["radius"].get<double>() * 1.01;
    const fs::path wider = check(edited, "/bodies/" + std::to_string(b) + "/mass");
    ProcessResult diff = runProxycook({"diff", out.string(), wider.string()});
    EXPECT_EQ(diff.exit_code, 6);
    EXPECT_NE(diff.out.find("/bodies/" + std::to_string(b) + "/shapes/0/radius"), std::string::npos) << diff.out;
    EXPECT_EQ(runProxycook({"diff", out.string(), out.string()}).exit_code, 0);
}

}  // namespace
}  // namespace proxycook::test
