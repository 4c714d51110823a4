// The generated test data (tools/gen_testdata) must not drift: the generator's output, run now into a scratch
// folder, must be byte-identical to the committed testdata/ files, and the committed expectations must agree with
// the committed glTF (inverseBindMatrix * POSITION gives back exactly the expected solid's corners).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path generatorBinary() { return binaryDir() / "proxycook_gen_testdata"; }

// Every file the generator writes, relative to its output folder.
const std::vector<std::string> kGeneratedFiles = {"boxman.gltf",          "boxman.bin",
                                                  "boxman.glb",           "boxman_offset.glb",
                                                  "expected/boxman.json", "expected/boxman_offset.json",
                                                  "layouts.gltf",         "expected/layouts.json"};

#define REQUIRE_GENERATOR()                                                             \
    ASSERT_TRUE(fs::exists(generatorBinary()))                                          \
        << generatorBinary()                                                            \
        << " is missing: build the proxycook_gen_testdata target (cmake --build BUILD " \
           "--target proxycook_gen_testdata)"

std::map<std::string, std::string> readTree(const fs::path& root) {
    std::map<std::string, std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
        if (entry.is_regular_file()) files[fs::relative(entry.path(), root).generic_string()] = readFile(entry.path());
    }
    return files;
}

TEST(TestdataGenerator, OutputIsByteIdenticalToCommittedTestdata) {
    REQUIRE_GENERATOR();
    const fs::path out = makeTempDir("gen-testdata");
    const ProcessResult run = runProcess({generatorBinary().string(), out.string()});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_TRUE(run.err.empty()) << run.err;
    const std::map<std::string, std::string> produced = readTree(out);
    std::set<std::string> names;
    for (const auto& [name, bytes] : produced)
        names.insert(name);
    EXPECT_EQ(names, std::set<std::string>(kGeneratedFiles.begin(), kGeneratedFiles.end()));
    for (const auto& [name, bytes] : produced) {
        const fs::path committed = testdataDir() / name;
        ASSERT_TRUE(fs::exists(committed)) << "testdata/" << name << " is not committed; run tools/gen-testdata";
        EXPECT_TRUE(readFile(committed) == bytes)
            << "testdata/" << name << " differs from what tools/gen_testdata writes now: if the generator change is "
            << "intended, run tools/gen-testdata, review `git diff testdata/` and update testdata/README.md";
        EXPECT_LT(bytes.size(), 100u * 1024u) << name << " should stay small";
    }
}

TEST(TestdataGenerator, BigCharacterIsDeterministicAndWellFormed) {
    REQUIRE_GENERATOR();
    const fs::path out = makeTempDir("gen-big");
    auto make = [&](const std::string& name, const std::string& seed) {
        const ProcessResult run = runProcess({generatorBinary().string(), "--big", (out / name).string(), "--vertices",
                                              "5003", "--joints", "17", "--seed", seed});
        EXPECT_EQ(run.exit_code, 0) << run.err;
        return readFile(out / name);
    };
    const std::string a = make("a.glb", "7"), b = make("b.glb", "7"), c = make("c.glb", "8");
    EXPECT_TRUE(a == b) << "same seed must give the same bytes";
    EXPECT_FALSE(a == c) << "another seed must give another cloud";
    // GLB header: magic "glTF", version 2, total length = file size; then the JSON chunk.
    ASSERT_GE(a.size(), 20u);
    std::uint32_t header[5];
    std::memcpy(header, a.data(), sizeof header);
    EXPECT_EQ(header[0], 0x46546C67u);
    EXPECT_EQ(header[1], 2u);
    EXPECT_EQ(header[2], a.size());
    EXPECT_EQ(header[4], 0x4E4F534Au);
    const json doc = json::parse(a.substr(20, header[3]));
    EXPECT_EQ(doc["skins"][0]["joints"].size(), 17u);
    EXPECT_EQ(doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()]["count"], 5003);

    const ProcessResult bad = runProcess({generatorBinary().string(), "--big", (out / "d.glb").string(), "--joints"});
    EXPECT_EQ(bad.exit_code, 1);
    EXPECT_NE(bad.err.find("usage:"), std::string::npos) << bad.err;
}

json readJson(const std::string& name) { return json::parse(readFile(testdataDir() / name)); }

TEST(TestdataGenerator, ExpectationsAreConsistentClosedForms) {
    for (const std::string name : {"expected/boxman.json", "expected/layouts.json"}) {
        SCOPED_TRACE(name);
        const json doc = readJson(name);
        for (const json& body : doc["bodies"]) {
            SCOPED_TRACE(body["name"].get<std::string>());
            const double volume = body["volume"].get<double>();
            EXPECT_DOUBLE_EQ(body["mass"].get<double>(), 1000 * volume);
            double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
            for (const json& v : body["hullVertices"]) {
                for (int k = 0; k < 3; ++k)
                    lo[k] = std::min(lo[k], v[k].get<double>()), hi[k] = std::max(hi[k], v[k].get<double>());
            }
            const std::string solid = body["solid"];
            const double box_volume = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
            if (solid == "box") {
                EXPECT_EQ(body["hullVertices"].size(), 8u);
                EXPECT_DOUBLE_EQ(volume, box_volume);
                const double m = 1000 * volume;
                for (int k = 0; k < 3; ++k) {
                    const double a = hi[(k + 1) % 3] - lo[(k + 1) % 3], b = hi[(k + 2) % 3] - lo[(k + 2) % 3];
                    EXPECT_NEAR(body["inertia"][k][k].get<double>(), m / 12 * (a * a + b * b), 1e-15);
                    EXPECT_NEAR(body["centerOfMass"][k].get<double>(), (lo[k] + hi[k]) / 2, 1e-15);
                }
            } else if (solid == "right triangular prism") {
                EXPECT_EQ(body["hullVertices"].size(), 6u);
                EXPECT_DOUBLE_EQ(volume, box_volume / 2);
                EXPECT_GT(body["inertia"][0][1].get<double>(), 0) << "legs along +x and +y: I_xy = m·a·b/36 > 0";
            } else {
                EXPECT_GT(volume, 0);
                EXPECT_LT(volume, box_volume);  // a body with a tapering part fills less than its bounding box
            }
            // Inertia: symmetric, positive diagonal, triangle inequality.
            const json& inertia = body["inertia"];
            for (int i = 0; i < 3; ++i) {
                EXPECT_GT(inertia[i][i].get<double>(), 0);
                for (int j = 0; j < 3; ++j)
                    EXPECT_EQ(inertia[i][j], inertia[j][i]);
                EXPECT_LE(inertia[i][i].get<double>(), inertia[(i + 1) % 3][(i + 1) % 3].get<double>() +
                                                           inertia[(i + 2) % 3][(i + 2) % 3].get<double>());
            }
        }
    }
    const json boxman = readJson("expected/boxman.json");
    ASSERT_EQ(boxman["bodies"].size(), 8u);
    const json& forearm = boxman["bodies"][7];
    EXPECT_EQ(forearm["name"], "forearm_r");
    EXPECT_EQ(forearm["mergedNodes"], json::array({8}));
    EXPECT_EQ(forearm["points"], 19);
    // Far from the origin the bodies, in joint frames, are the same numbers.
    EXPECT_EQ(readJson("expected/boxman_offset.json")["bodies"], boxman["bodies"]);
}

// Reads a tightly packed accessor of floats or unsigned bytes from boxman.bin as doubles.
std::vector<double> readAccessor(const json& doc, const std::string& bin, int index) {
    const json& accessor = doc["accessors"][index];
    const json& view = doc["bufferViews"][accessor["bufferView"].get<int>()];
    const std::map<std::string, int> components = {{"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
    const int n = accessor["count"].get<int>() * components.at(accessor["type"].get<std::string>());
    const std::size_t start = view.value("byteOffset", 0) + accessor.value("byteOffset", 0);
    std::vector<double> values;
    for (int i = 0; i < n; ++i) {
        if (accessor["componentType"] == 5126) {
            float f;
            std::memcpy(&f, bin.data() + start + 4 * static_cast<std::size_t>(i), 4);
            values.push_back(f);
        } else {
            values.push_back(static_cast<unsigned char>(bin[start + static_cast<std::size_t>(i)]));
        }
    }
    return values;
}

TEST(TestdataGenerator, BoxmanInverseBindTimesPositionIsExactlyTheExpectedSolid) {
    const json doc = readJson("boxman.gltf");
    const std::string bin = readFile(testdataDir() / "boxman.bin");
    const json expected = readJson("expected/boxman.json");
    const json& attributes = doc["meshes"][0]["primitives"][0]["attributes"];
    const std::vector<double> positions = readAccessor(doc, bin, attributes["POSITION"]);
    const std::vector<double> joints = readAccessor(doc, bin, attributes["JOINTS_0"]);
    const std::vector<double> ibm = readAccessor(doc, bin, doc["skins"][0]["inverseBindMatrices"]);
    std::map<int, std::set<std::vector<double>>> corners;  // joint -> expected hull vertices
    for (const json& body : expected["bodies"]) {
        for (const json& v : body["hullVertices"])
            corners[body["joint"]].insert(v.get<std::vector<double>>());
    }
    std::map<int, int> counts;
    for (std::size_t v = 0; v < positions.size() / 3; ++v) {
        const int j = static_cast<int>(joints[4 * v]);
        ++counts[j];
        if (j == 7 || j == 8) continue;  // forearm_r's hull also has the sword's corners; finger_r merges
        // head: the middle ring of its stacked prism lies on the vertical edges (a point, not a corner).
        const bool head_middle_ring = j == 3 && counts[j] >= 4 && counts[j] <= 6;
        std::vector<double> local(3);
        for (int r = 0; r < 3; ++r) {
            const double* m = &ibm[16 * static_cast<std::size_t>(j)];  // column-major
            local[static_cast<std::size_t>(r)] =
                m[r] * positions[3 * v] + m[4 + r] * positions[3 * v + 1] + m[8 + r] * positions[3 * v + 2] + m[12 + r];
        }
        if (head_middle_ring) {
            // Exactly halfway between two corners of the same vertical edge.
            std::vector<double> below = local, above = local;
            below[2] = -0.078125;
            above[2] = 0.078125;
            EXPECT_EQ(local[2], 0.0) << "vertex " << v;
            EXPECT_TRUE(corners[j].count(below) && corners[j].count(above)) << "vertex " << v << " is not on an edge";
        } else {
            EXPECT_TRUE(corners[j].count(local)) << "vertex " << v << " of joint " << j << " is not exactly a corner";
        }
    }
    EXPECT_EQ(counts, (std::map<int, int>{{0, 8}, {1, 8}, {2, 8}, {3, 9}, {4, 8}, {5, 8}, {6, 8}, {7, 8}, {8, 3}}));
}

TEST(TestdataGenerator, KhronosValidatorFindsNoIssues) {
    const fs::path script = sourceDir() / "tools" / "validate-gltf.mjs";
    if (nodeModulesDir().empty() || !fs::exists(script)) GTEST_SKIP() << "gltf-validator or its script not installed";
    for (const std::string name : {"boxman.gltf", "boxman.glb", "boxman_offset.glb", "layouts.gltf"}) {
        const ProcessResult run = runProcess({"node", script.string(), (testdataDir() / name).string()});
        if (run.exit_code == 127) GTEST_SKIP() << "node not found";
        ASSERT_EQ(run.exit_code, 0) << name << ":\n" << run.out << run.err;
        const json report = json::parse(run.out);
        EXPECT_EQ(report["numErrors"], 0) << name;
        EXPECT_EQ(report["numWarnings"], 0) << name << ": " << run.out;
    }
}

}  // namespace
}  // namespace proxycook::test
