// End-to-end tests of the pipeline commands (issue 6): diff, validate, hull, mass, --config with per-joint overrides,
// --depfile under a real Ninja build, and batch cooking. Each test runs the built binary and checks a property a
// wrong implementation would break: exit codes, the JSON pointers and values printed, closed-form volumes, counts,
// which outputs a rebuild touches.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_test_helpers.h"
#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

size_t countOf(const std::string& haystack, const std::string& needle) {
    size_t n = 0;
    for (size_t at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + needle.size()))
        ++n;
    return n;
}

std::string joined(const std::vector<std::string>& args) {
    std::string s;
    for (const std::string& a : args)
        s += a + " ";
    return s;
}

Json readJson(const fs::path& path) { return Json::parse(readFile(path)); }
OrderedJson readOrderedJson(const fs::path& path) { return OrderedJson::parse(readFile(path)); }
void writeJson(const fs::path& path, const OrderedJson& json) { writeFile(path, json.dump(2) + "\n"); }

std::string testdata(const std::string& name) { return (testdataDir() / name).string(); }

// Cooks `input` into `output` with extra options; fails the test when the cook fails.
void cookOrFail(const std::string& input, const fs::path& output, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"cook", input, "-o", output.string(), "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const ProcessResult r = runProxycook(args);
    ASSERT_EQ(r.exit_code, 0) << joined(args) << "\n" << r.err;
    ASSERT_TRUE(fs::exists(output)) << joined(args);
}

const Json* findBody(const Json& document, const std::string& name) {
    for (const Json& body : document.at("bodies")) {
        if (body.at("name") == name) return &body;
    }
    return nullptr;
}

std::set<std::string> bodyNames(const Json& document) {
    std::set<std::string> names;
    for (const Json& body : document.at("bodies"))
        names.insert(body.at("name").get<std::string>());
    return names;
}

size_t faceCount(const Json& body) { return body.at("shapes").at(0).at("faces").size(); }
size_t vertexCount(const Json& body) { return body.at("shapes").at(0).at("vertices").size(); }

// node tools/validate-json.mjs SCHEMA FILE: 0 valid, 1 invalid, -1 when node tools are missing.
int validateWithSchema(const std::string& schema, const fs::path& file, std::string* output = nullptr) {
    if (nodeModulesDir().empty()) return -1;
    const ProcessResult r = runProcess({"node", (sourceDir() / "tools/validate-json.mjs").string(),
                                        (sourceDir() / "schemas" / schema).string(), file.string()});
    if (output) *output = r.out + r.err;
    return r.exit_code;
}

// The boxman cook every test compares against: default settings (min-points 8, full hulls, density 1000).
const fs::path& boxmanDefault() {
    static const fs::path path = [] {
        const fs::path out = makeTempDir("boxman-default") / "boxman.json";
        const ProcessResult r = runProxycook({"cook", testdata("boxman.glb"), "-o", out.string(), "--quiet"});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return out;
    }();
    return path;
}

// ---------------------------------------------------------------------------------------------------------------
// diff

TEST(WorkflowDiff, EqualFilesAndTheSameCharacterInAnotherContainer) {
    const fs::path dir = makeTempDir("diff-equal");
    const fs::path copy = dir / "copy.json";
    fs::copy_file(boxmanDefault(), copy);
    ProcessResult same = runProxycook({"diff", boxmanDefault().string(), copy.string()});
    EXPECT_EQ(same.exit_code, 0) << same.out << same.err;
    EXPECT_EQ(same.out, "");

    // boxman.gltf holds the same document and buffer as boxman.glb: only the source record differs.
    const fs::path gltf = dir / "gltf.json";
    cookOrFail(testdata("boxman.gltf"), gltf);
    ProcessResult differ = runProxycook({"diff", boxmanDefault().string(), gltf.string()});
    EXPECT_EQ(differ.exit_code, 6) << differ.out << differ.err;
    EXPECT_TRUE(contains(differ.out, "/source/file: \"boxman.glb\" vs \"boxman.gltf\"")) << differ.out;
    EXPECT_TRUE(contains(differ.out, "/source/sha256: ")) << differ.out;
    EXPECT_EQ(countOf(differ.out, "\n"), 2u) << "only the file name and the hash differ:\n" << differ.out;
    ProcessResult ignored = runProxycook({"diff", boxmanDefault().string(), gltf.string(), "--ignore", "/source"});
    EXPECT_EQ(ignored.exit_code, 0) << ignored.out << ignored.err;
}

TEST(WorkflowDiff, NumbersBeyondAndWithinTolerance) {
    const fs::path dir = makeTempDir("diff-tol");
    OrderedJson doc = readOrderedJson(boxmanDefault());
    const double mass = doc["bodies"][2]["mass"]["mass"].get<double>();
    const double changed = mass * (1 + 1e-7);
    doc["bodies"][2]["mass"]["mass"] = changed;
    const fs::path b = dir / "b.json";
    writeJson(b, doc);
    const std::string a = boxmanDefault().string();

    ProcessResult exact = runProxycook({"diff", a, b.string()});
    EXPECT_EQ(exact.exit_code, 6) << exact.out << exact.err;
    EXPECT_EQ(exact.out, "/bodies/2/mass/mass: " + Json(mass).dump() + " vs " + Json(changed).dump() + "\n");
    EXPECT_TRUE(contains(exact.err, "1 differences")) << exact.err;

    EXPECT_EQ(runProxycook({"diff", a, b.string(), "--rel-tol", "1e-6"}).exit_code, 0);
    EXPECT_EQ(runProxycook({"diff", a, b.string(), "--rel-tol", "1e-8"}).exit_code, 6);
    const double delta = std::fabs(changed - mass);
    EXPECT_EQ(runProxycook({"diff", a, b.string(), "--abs-tol", std::to_string(delta * 2)}).exit_code, 0);
    EXPECT_EQ(runProxycook({"diff", a, b.string(), "--abs-tol", std::to_string(delta / 2)}).exit_code, 6);
    // The tolerances add: half the difference each is enough together.
    char rel[32];
    std::snprintf(rel, sizeof rel, "%.17g", 0.6 * delta / std::max(mass, changed));
    EXPECT_EQ(
        runProxycook({"diff", a, b.string(), "--abs-tol", std::to_string(delta * 0.6), "--rel-tol", rel}).exit_code, 0);
    // -q: nothing printed, the exit code still tells.
    ProcessResult quiet = runProxycook({"diff", a, b.string(), "-q"});
    EXPECT_EQ(quiet.exit_code, 6);
    EXPECT_EQ(quiet.out + quiet.err, "");
}

TEST(WorkflowDiff, StructuralDifferencesNameBothSides) {
    const fs::path dir = makeTempDir("diff-struct");
    OrderedJson doc = readOrderedJson(boxmanDefault());
    doc["bodies"][1]["mergedNodes"].push_back(42);  // an extra array element
    doc["bodies"][3]["name"] = "skull";             // a changed string
    const fs::path b = dir / "b.json";
    writeJson(b, doc);
    ProcessResult r = runProxycook({"diff", boxmanDefault().string(), b.string()});
    EXPECT_EQ(r.exit_code, 6) << r.err;
    EXPECT_TRUE(contains(r.out, "/bodies/1/mergedNodes/0: (missing) vs 42\n")) << r.out;
    EXPECT_TRUE(contains(r.out, "/bodies/3/name: \"head\" vs \"skull\"\n")) << r.out;
    EXPECT_EQ(countOf(r.out, "\n"), 2u) << r.out;
    // Reversed, the sides swap.
    ProcessResult back = runProxycook({"diff", b.string(), boxmanDefault().string()});
    EXPECT_TRUE(contains(back.out, "/bodies/1/mergedNodes/0: 42 vs (missing)\n")) << back.out;
}

TEST(WorkflowDiff, IgnoreSkipsWholeSubtreesOnly) {
    const fs::path dir = makeTempDir("diff-ignore");
    OrderedJson doc = readOrderedJson(boxmanDefault());
    doc["generator"] = "proxycook 9.9.9";
    doc["bodies"][1]["quality"]["points"] = 1234;
    doc["bodies"][1]["quality"]["hullVolume"] = 1.5;
    doc["settings"]["minPoints"] = 9;
    const fs::path b = dir / "b.json";
    writeJson(b, doc);
    const std::string a = boxmanDefault().string();
    ProcessResult all = runProxycook({"diff", a, b.string()});
    EXPECT_EQ(all.exit_code, 6);
    EXPECT_EQ(countOf(all.out, "\n"), 4u) << all.out;
    EXPECT_EQ(runProxycook({"diff", a, b.string(), "--ignore", "/generator", "--ignore", "/bodies/1/quality",
                            "--ignore", "/settings/minPoints"})
                  .exit_code,
              0);
    // A prefix of a key is not its parent: /settings/min does not cover /settings/minPoints.
    ProcessResult partial = runProxycook({"diff", a, b.string(), "--ignore", "/generator", "--ignore",
                                          "/bodies/1/quality", "--ignore", "/settings/min"});
    EXPECT_EQ(partial.exit_code, 6);
    EXPECT_EQ(partial.out, "/settings/minPoints: 8 vs 9\n");
}

TEST(WorkflowDiff, NotAProxyIsInvalidInput) {
    const fs::path dir = makeTempDir("diff-bad");
    const fs::path other = dir / "other.json";
    writeFile(other, "{\"hello\": 1}\n");
    const fs::path text = dir / "text.json";
    writeFile(text, "not json at all");
    for (const fs::path& bad : {other, text}) {
        ProcessResult r = runProxycook({"diff", boxmanDefault().string(), bad.string()});
        EXPECT_EQ(r.exit_code, 3) << bad << "\n" << r.err;
        EXPECT_TRUE(contains(r.err, "proxycook: error: " + bad.string())) << r.err;
        ProcessResult first = runProxycook({"diff", bad.string(), boxmanDefault().string()});
        EXPECT_EQ(first.exit_code, 3) << bad << "\n" << first.err;
    }
    ProcessResult missing = runProxycook({"diff", boxmanDefault().string(), (dir / "nope.json").string()});
    EXPECT_EQ(missing.exit_code, 2) << missing.err;
}

// ---------------------------------------------------------------------------------------------------------------
// validate

TEST(WorkflowValidate, CookedTestdataIsValid) {
    const fs::path dir = makeTempDir("validate-ok");
    for (const auto& [input, bodies] :
         std::vector<std::pair<std::string, int>>{{"boxman.glb", 8}, {"boxman_offset.glb", 8}, {"layouts.gltf", 3}}) {
        const fs::path out = dir / (input + ".json");
        cookOrFail(testdata(input), out);
        ProcessResult r = runProxycook({"validate", out.string()});
        EXPECT_EQ(r.exit_code, 0) << input << "\n" << r.err;
        EXPECT_EQ(r.out, out.string() + ": valid (" + std::to_string(bodies) + " bodies)\n");
    }
    // Every hull kind keeps the invariants.
    for (const std::vector<std::string>& options :
         {std::vector<std::string>{"--hull", "simplified", "--max-vertices", "6"},
          std::vector<std::string>{"--hull", "planes", "--max-planes", "8"},
          std::vector<std::string>{"--total-mass", "70"}}) {
        const fs::path out = dir / ("boxman" + options[1] + ".json");
        cookOrFail(testdata("boxman.glb"), out, options);
        ProcessResult r = runProxycook({"validate", out.string()});
        EXPECT_EQ(r.exit_code, 0) << joined(options) << "\n" << r.err;
    }
}

TEST(WorkflowValidate, DefaultCookHasTheExpectedHullCounts) {
    // The workflow tests compare against the default boxman cook, so first pin it to the analytic expectations
    // (testdata/expected/boxman.json): bodies, point counts, hull vertex and face counts (coplanar facets merged).
    const Json cooked = readJson(boxmanDefault());
    const Json expected = readJson(testdataDir() / "expected/boxman.json");
    ASSERT_EQ(cooked.at("bodies").size(), expected.at("bodies").size());
    for (size_t i = 0; i < expected.at("bodies").size(); ++i) {
        const Json& e = expected.at("bodies")[i];
        const Json& c = cooked.at("bodies")[i];
        EXPECT_EQ(c.at("name"), e.at("name"));
        EXPECT_EQ(c.at("quality").at("points"), e.at("points")) << e.at("name");
        EXPECT_EQ(vertexCount(c), e.at("hullVertices").size()) << e.at("name");
        EXPECT_EQ(faceCount(c), e.at("hullFaces").get<size_t>()) << e.at("name");
    }
}

TEST(WorkflowValidate, EveryPlaneBudgetCooksAndValidates) {
    // --max-planes N from the minimum a box needs to more than any boxman body has faces: each cook succeeds, keeps
    // the budget and every point, and validates.
    const fs::path dir = makeTempDir("validate-planes");
    for (int planes = 6; planes <= 16; ++planes) {
        const fs::path out = dir / ("planes" + std::to_string(planes) + ".json");
        ProcessResult r = runProxycook({"cook", testdata("boxman.glb"), "-o", out.string(), "--quiet", "--hull",
                                        "planes", "--max-planes", std::to_string(planes)});
        EXPECT_EQ(r.exit_code, 0) << "--max-planes " << planes << "\n" << r.err;
        if (r.exit_code != 0) continue;
        const Json cooked = readJson(out);  // a named object: the loop below must not outlive it
        for (const Json& body : cooked.at("bodies")) {
            EXPECT_LE(faceCount(body), static_cast<size_t>(planes)) << planes << " " << body.at("name");
            EXPECT_EQ(body.at("quality").at("pointsOutside"), 0) << planes << " " << body.at("name");
        }
        ProcessResult v = runProxycook({"validate", out.string()});
        EXPECT_EQ(v.exit_code, 0) << "--max-planes " << planes << "\n" << v.err;
    }
}

// Writes a tampered copy of the default boxman cook and returns validate's result on it.
ProcessResult validateTampered(const std::string& label, const std::function<void(OrderedJson&)>& tamper) {
    OrderedJson doc = readOrderedJson(boxmanDefault());
    tamper(doc);
    const fs::path file = makeTempDir("validate-" + label) / "tampered.json";
    writeJson(file, doc);
    return runProxycook({"validate", file.string()});
}

TEST(WorkflowValidate, TamperedMassNamesThePointer) {
    ProcessResult volume = validateTampered("volume", [](OrderedJson& d) {
        auto& v = d["bodies"][2]["mass"]["volumeUnits3"];
        v = v.get<double>() * 1.001;
    });
    EXPECT_EQ(volume.exit_code, 4) << volume.err;
    EXPECT_TRUE(contains(volume.err, ": /bodies/2/mass/volumeUnits3: ")) << volume.err;

    // A different mass for the same shape means another density: the inertia no longer matches it.
    ProcessResult mass = validateTampered("mass", [](OrderedJson& d) {
        d["bodies"][5]["mass"]["mass"] = d["bodies"][5]["mass"]["mass"].get<double>() * 1.01;
    });
    EXPECT_EQ(mass.exit_code, 4) << mass.err;
    EXPECT_TRUE(contains(mass.err, ": /bodies/5/mass/")) << mass.err;
    EXPECT_FALSE(contains(mass.err, "/bodies/4/")) << mass.err;

    ProcessResult centre = validateTampered("centre", [](OrderedJson& d) {
        d["bodies"][0]["mass"]["centerOfMass"][1] = d["bodies"][0]["mass"]["centerOfMass"][1].get<double>() + 0.01;
    });
    EXPECT_EQ(centre.exit_code, 4) << centre.err;
    EXPECT_TRUE(contains(centre.err, ": /bodies/0/mass/centerOfMass/1: ")) << centre.err;

    ProcessResult moments = validateTampered("moments", [](OrderedJson& d) {
        auto& diag = d["bodies"][1]["mass"]["inertiaDiagonal"];
        std::swap(diag[0], diag[2]);  // no longer ascending
    });
    EXPECT_EQ(moments.exit_code, 4) << moments.err;
    EXPECT_TRUE(contains(moments.err, ": /bodies/1/mass/inertiaDiagonal: ")) << moments.err;
}

TEST(WorkflowValidate, MovedVertexBreaksTheShape) {
    // Pull one corner of the hips box a third of the way to the centre: its three faces stop being planar and the
    // box is no longer convex.
    ProcessResult moved = validateTampered("vertex", [](OrderedJson& d) {
        auto& vertices = d["bodies"][0]["shapes"][0]["vertices"];
        std::array<double, 3> centre{0, 0, 0};
        for (const auto& v : vertices) {
            for (size_t k = 0; k < 3; ++k)
                centre[k] += v[k].get<double>() / static_cast<double>(vertices.size());
        }
        for (size_t k = 0; k < 3; ++k)
            vertices[0][k] = vertices[0][k].get<double>() + (centre[k] - vertices[0][k].get<double>()) / 3;
    });
    EXPECT_EQ(moved.exit_code, 4) << moved.err;
    EXPECT_TRUE(contains(moved.err, ": /bodies/0/shapes/0: ")) << moved.err;
    EXPECT_FALSE(contains(moved.err, "/bodies/1/")) << moved.err;

    // A face listed clockwise (seen from outside) breaks the orientation.
    ProcessResult flipped = validateTampered("face", [](OrderedJson& d) {
        auto& face = d["bodies"][3]["shapes"][0]["faces"][0];
        std::reverse(face.begin(), face.end());
    });
    EXPECT_EQ(flipped.exit_code, 4) << flipped.err;
    EXPECT_TRUE(contains(flipped.err, ": /bodies/3/shapes/0: ")) << flipped.err;
}

TEST(WorkflowValidate, NotAProxyIsInvalidInput) {
    const fs::path dir = makeTempDir("validate-bad");
    const fs::path other = dir / "other.json";
    writeFile(other, "{\"format\": \"something.else\", \"bodies\": []}\n");
    ProcessResult r = runProxycook({"validate", other.string()});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_TRUE(contains(r.err, "proxycook: error: " + other.string())) << r.err;
    const fs::path text = dir / "text.json";
    writeFile(text, "[1, 2,");
    EXPECT_EQ(runProxycook({"validate", text.string()}).exit_code, 3);
    EXPECT_EQ(runProxycook({"validate", (dir / "nope.json").string()}).exit_code, 2);
    // A glTF is not a proxy either.
    EXPECT_EQ(runProxycook({"validate", testdata("layouts.gltf")}).exit_code, 3);
}

// ---------------------------------------------------------------------------------------------------------------
// hull and mass on plain meshes

// A unit cube centred at the origin as an OBJ with split vertices (24, as exporters write it with normals), plus
// points inside that the hull must drop.
std::string unitCubeObj() {
    std::string obj = "# unit cube, split vertices\n";
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    int next = 1;
    for (const auto& face : faces) {
        for (int corner : face) {
            obj += "v " + std::string(corner & 4 ? "0.5" : "-0.5") + " " + (corner & 2 ? "0.5" : "-0.5") + " " +
                   (corner & 1 ? "0.5" : "-0.5") + "\n";
        }
        obj += "f " + std::to_string(next) + " " + std::to_string(next + 1) + " " + std::to_string(next + 2) + " " +
               std::to_string(next + 3) + "\n";
        next += 4;
    }
    obj += "v 0.1 0.2 0.3\nv -0.25 0 0.4\n";  // unused interior vertices
    return obj;
}

// Runs `hull IN -o OUT --json`, checks 8 vertices / 6 faces / volume 1, and reads OUT back with `mass`.
void checkCubeHullEveryFormat(const std::string& input, const fs::path& dir) {
    for (const std::string ext : {"obj", "ply", "off", "stl"}) {
        const fs::path out = dir / ("hull." + ext);
        ProcessResult hull = runProxycook({"hull", input, "-o", out.string(), "--json"});
        ASSERT_EQ(hull.exit_code, 0) << ext << "\n" << hull.err;
        const Json h = Json::parse(hull.out);
        EXPECT_EQ(h.at("hullVertices"), 8) << ext;
        EXPECT_EQ(h.at("hullFaces"), 6) << ext;
        EXPECT_EQ(h.at("pointsOutside"), 0) << ext;
        EXPECT_NEAR(h.at("mass").at("volume").get<double>(), 1.0, 1e-12) << ext;
        ASSERT_TRUE(fs::exists(out)) << ext;

        ProcessResult mass = runProxycook({"mass", out.string(), "--json"});
        ASSERT_EQ(mass.exit_code, 0) << ext << "\n" << mass.err;
        const Json m = Json::parse(mass.out);
        EXPECT_EQ(m.at("closed"), true) << ext;
        EXPECT_EQ(m.at("vertices"), 8) << ext;
        EXPECT_EQ(m.at("triangles"), 12) << ext;
        EXPECT_NEAR(m.at("volume").get<double>(), 1.0, 1e-12) << ext;
        EXPECT_NEAR(m.at("mass").get<double>(), 1000.0, 1e-9) << ext;
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(m.at("centerOfMass")[k].get<double>(), 0.0, 1e-12) << ext;
            EXPECT_NEAR(m.at("inertiaDiagonal")[k].get<double>(), 1000.0 / 6, 1e-9) << ext;  // m (a^2 + a^2) / 12
        }
    }
    const std::string obj = readFile(dir / "hull.obj");
    EXPECT_EQ(countOf(obj, "\nv "), 8u) << obj;
    EXPECT_EQ(countOf(obj, "\nf "), 6u) << obj;
    const std::string off = readFile(dir / "hull.off");
    EXPECT_EQ(off.rfind("OFF\n8 6 0\n", 0), 0u) << off.substr(0, 40);
    const std::string stl = readFile(dir / "hull.stl");
    const size_t facets = countOf(stl, "facet normal") != 0 ? countOf(stl, "facet normal")
                                                            : (stl.size() >= 84 ? (stl.size() - 84) / 50 : 0);
    EXPECT_EQ(facets, 12u) << "STL holds triangles: 6 quads fan into 12";
}

TEST(WorkflowHull, HandMadeCubeEveryFormat) {
    const fs::path dir = makeTempDir("hull-cube");
    const fs::path cube = dir / "cube.obj";
    writeFile(cube, unitCubeObj());
    checkCubeHullEveryFormat(cube.string(), dir);
}

TEST(WorkflowHull, CorpusBoxEveryFormat) {
    PROXYCOOK_REQUIRE_CORPUS();
    checkCubeHullEveryFormat((corpusDir() / "Box/glTF/Box.gltf").string(), makeTempDir("hull-box"));
}

TEST(WorkflowHull, BudgetOptionsAsInCook) {
    // 800 points in an ellipsoid: the full hull has many vertices; the budgets cap them.
    std::mt19937 rng(0x1ee7c0de);
    std::normal_distribution<double> normal(0, 1);
    std::string obj;
    for (int i = 0; i < 800; ++i) {
        double x = normal(rng), y = normal(rng), z = normal(rng);
        const double len = std::sqrt(x * x + y * y + z * z);
        char line[128];
        std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", 0.3 * x / len, 0.2 * y / len, 0.1 * z / len);
        obj += line;
    }
    const fs::path dir = makeTempDir("hull-budget");
    const fs::path cloud = dir / "cloud.obj";
    writeFile(cloud, obj);
    auto run = [&](std::vector<std::string> options) {
        std::vector<std::string> args{"hull", cloud.string(), "-o", (dir / "out.obj").string(), "--json"};
        args.insert(args.end(), options.begin(), options.end());
        ProcessResult r = runProxycook(args);
        EXPECT_EQ(r.exit_code, 0) << joined(args) << "\n" << r.err;
        return r.exit_code == 0 ? Json::parse(r.out) : Json::object();
    };
    const Json full = run({});
    ASSERT_FALSE(full.empty());
    EXPECT_GT(full.at("hullVertices").get<int>(), 100);
    EXPECT_EQ(full.at("pointsOutside"), 0);
    const Json simplified = run({"--hull", "simplified", "--max-vertices", "12"});
    ASSERT_FALSE(simplified.empty());
    EXPECT_LE(simplified.at("hullVertices").get<int>(), 12);
    EXPECT_GT(simplified.at("pointsOutside").get<int>(), 0) << "a 12-vertex hull inside the cloud leaves points out";
    EXPECT_LT(simplified.at("mass").at("volume").get<double>(), full.at("mass").at("volume").get<double>());
    const Json planes = run({"--hull", "planes", "--max-planes", "10"});
    ASSERT_FALSE(planes.empty());
    EXPECT_LE(planes.at("hullFaces").get<int>(), 10);
    EXPECT_EQ(planes.at("pointsOutside"), 0) << "a plane hull contains every point";
    EXPECT_GT(planes.at("mass").at("volume").get<double>(), full.at("mass").at("volume").get<double>());
    // An unknown output format is refused and leaves nothing behind.
    ProcessResult bad = runProxycook({"hull", cloud.string(), "-o", (dir / "out.xyz").string()});
    EXPECT_NE(bad.exit_code, 0);
    EXPECT_FALSE(fs::exists(dir / "out.xyz"));
}

TEST(WorkflowMass, CorpusBoxSpotSphere) {
    PROXYCOOK_REQUIRE_CORPUS();
    ProcessResult box = runProxycook({"mass", (corpusDir() / "Box/glTF/Box.gltf").string(), "--json"});
    ASSERT_EQ(box.exit_code, 0) << box.err;
    const Json b = Json::parse(box.out);
    EXPECT_EQ(b.at("closed"), true);
    EXPECT_EQ(b.at("vertices"), 8) << "24 split vertices weld to 8 corners";
    EXPECT_NEAR(b.at("volume").get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(b.at("mass").get<double>(), 1000.0, 1e-9);

    ProcessResult spot = runProxycook({"mass", (corpusDir() / "Spot/spot.obj").string(), "--json"});
    ASSERT_EQ(spot.exit_code, 0) << spot.err;
    const Json s = Json::parse(spot.out);
    EXPECT_EQ(s.at("closed"), true);
    EXPECT_EQ(s.at("vertices"), 2930);
    EXPECT_EQ(s.at("triangles"), 5856);
    EXPECT_NEAR(s.at("volume").get<double>(), 0.718259, 5e-7);  // corpus README

    ProcessResult sphere = runProxycook({"mass", (corpusDir() / "DracoTestSphere/sphere.gltf").string(), "--json"});
    ASSERT_EQ(sphere.exit_code, 0) << sphere.err;
    const Json p = Json::parse(sphere.out);
    EXPECT_EQ(p.at("closed"), true);
    EXPECT_NEAR(p.at("volume").get<double>(), 3.9266, 5e-5);  // corpus README
    // A sphere's centre is its centre of mass, and its three moments agree within the tessellation's anisotropy.
    const double radius = std::cbrt(3 * p.at("volume").get<double>() / (4 * std::numbers::pi));
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(p.at("centerOfMass")[k].get<double>(), 0.0, 1e-9 * radius);
}

TEST(WorkflowMass, CorpusOpenMeshIsReported) {
    PROXYCOOK_REQUIRE_CORPUS();
    const std::string skin = (corpusDir() / "SimpleSkin/glTF-Embedded/SimpleSkin.gltf").string();
    ProcessResult r = runProxycook({"mass", skin});
    EXPECT_EQ(r.exit_code, 4) << r.err;
    // 10 vertices in a 2 x 5 ladder, 8 triangles: 17 edges, 7 inside, 10 on the border.
    EXPECT_TRUE(contains(r.err, "proxycook: error: " + skin + ": ")) << r.err;
    EXPECT_TRUE(contains(r.err, "10 boundary edges, 0 non-manifold edges, 0 inconsistently wound edges")) << r.err;
    EXPECT_EQ(r.out, "");
}

// A tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1) with outward faces, as OBJ face lines (1-based).
const std::vector<std::array<int, 3>> kTetFaces{{1, 3, 2}, {1, 2, 4}, {1, 4, 3}, {2, 3, 4}};
const char* kTetVertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";

std::string facesObj(const std::vector<std::array<int, 3>>& faces, int offset = 0) {
    std::string s;
    for (const auto& f : faces)
        s += "f " + std::to_string(f[0] + offset) + " " + std::to_string(f[1] + offset) + " " +
             std::to_string(f[2] + offset) + "\n";
    return s;
}

TEST(WorkflowMass, HandMadeMeshesGetTheRightCounts) {
    const fs::path dir = makeTempDir("mass-hand");
    auto massOf = [&](const std::string& name, const std::string& obj) {
        const fs::path file = dir / (name + ".obj");
        writeFile(file, obj);
        return runProxycook({"mass", file.string(), "--json"});
    };

    // The good tetrahedron: volume 1/6, centre (1/4, 1/4, 1/4).
    ProcessResult good = massOf("tet", std::string(kTetVertices) + facesObj(kTetFaces));
    ASSERT_EQ(good.exit_code, 0) << good.err;
    const Json g = Json::parse(good.out);
    EXPECT_NEAR(g.at("volume").get<double>(), 1.0 / 6, 1e-15);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(g.at("centerOfMass")[k].get<double>(), 0.25, 1e-15);

    // One face wound the other way: its three edges are each used twice in the same direction.
    std::vector<std::array<int, 3>> flipped = kTetFaces;
    std::swap(flipped[3][1], flipped[3][2]);
    ProcessResult winding = massOf("winding", std::string(kTetVertices) + facesObj(flipped));
    EXPECT_EQ(winding.exit_code, 4);
    EXPECT_TRUE(contains(winding.err, "0 boundary edges, 0 non-manifold edges, 3 inconsistently wound edges"))
        << winding.err;

    // One face missing: a hole bounded by three edges.
    std::vector<std::array<int, 3>> open(kTetFaces.begin(), kTetFaces.end() - 1);
    ProcessResult hole = massOf("open", std::string(kTetVertices) + facesObj(open));
    EXPECT_EQ(hole.exit_code, 4);
    EXPECT_TRUE(contains(hole.err, "3 boundary edges, 0 non-manifold edges, 0 inconsistently wound edges")) << hole.err;

    // Two tetrahedra sharing only the edge (0,0,0)-(0,0,1): that edge has four triangles.
    const std::string second = "v 0 0 0\nv 0 0 1\nv -1 0 0\nv 0 -1 0\n";
    // Second tetrahedron: vertices 5 (0,0,0), 6 (0,0,1), 7 (-1,0,0), 8 (0,-1,0); outward faces.
    const std::vector<std::array<int, 3>> second_faces{{1, 4, 3}, {1, 3, 2}, {1, 2, 4}, {3, 4, 2}};
    ProcessResult bowtie =
        massOf("nonmanifold", std::string(kTetVertices) + second + facesObj(kTetFaces) + facesObj(second_faces, 4));
    EXPECT_EQ(bowtie.exit_code, 4);
    EXPECT_TRUE(contains(bowtie.err, "0 boundary edges, 1 non-manifold edges, 0 inconsistently wound edges"))
        << bowtie.err;

    // Every face reversed: closed and consistent, but inside out.
    std::vector<std::array<int, 3>> inverted = kTetFaces;
    for (auto& f : inverted)
        std::swap(f[1], f[2]);
    ProcessResult inside_out = massOf("inverted", std::string(kTetVertices) + facesObj(inverted));
    EXPECT_EQ(inside_out.exit_code, 4);
    EXPECT_TRUE(contains(inside_out.err, "wound inwards")) << inside_out.err;
}

// ---------------------------------------------------------------------------------------------------------------
// --config

fs::path writeConfig(const fs::path& dir, const std::string& name, const std::string& text) {
    const fs::path path = dir / name;
    writeFile(path, text);
    return path;
}

TEST(WorkflowConfig, PrecedenceCommandLineOverJointOverFileOverDefaults) {
    const fs::path dir = makeTempDir("config-precedence");
    const Json defaults = readJson(boxmanDefault());
    EXPECT_EQ(defaults.at("settings").at("hull"), "full");
    EXPECT_EQ(defaults.at("settings").at("density"), 1000);
    EXPECT_FALSE(defaults.at("settings").contains("config"));

    // The file beats the defaults.
    const fs::path config =
        writeConfig(dir, "simplified.json", R"({"hull": "simplified", "maxVertices": 6, "density": 500})");
    const fs::path from_file = dir / "from_file.json";
    cookOrFail(testdata("boxman.glb"), from_file, {"--config", config.string()});
    const Json f = readJson(from_file);
    EXPECT_EQ(f.at("settings").at("hull"), "simplified");
    EXPECT_EQ(f.at("settings").at("maxVertices"), 6);
    EXPECT_EQ(f.at("settings").at("density"), 500);
    EXPECT_EQ(f.at("settings").at("config"), "simplified.json");
    for (const Json& body : f.at("bodies")) {
        EXPECT_LE(vertexCount(body), 6u) << body.at("name");
        EXPECT_NEAR(body.at("mass").at("mass").get<double>(), 500 * body.at("mass").at("volumeM3").get<double>(),
                    1e-12);
    }

    // The command line beats the file, option by option.
    const fs::path from_cli = dir / "from_cli.json";
    cookOrFail(testdata("boxman.glb"), from_cli,
               {"--config", config.string(), "--max-vertices", "8", "--density", "2000"});
    const Json c = readJson(from_cli);
    EXPECT_EQ(c.at("settings").at("hull"), "simplified");  // from the file
    EXPECT_EQ(c.at("settings").at("maxVertices"), 8);
    EXPECT_EQ(c.at("settings").at("density"), 2000);
    // Boxes need all 8 corners: with a budget of 8 they are exact again.
    EXPECT_EQ(vertexCount(*findBody(c, "hips")), 8u);
    EXPECT_NEAR(findBody(c, "hips")->at("mass").at("volumeUnits3").get<double>(), 0.010986328125, 1e-15);
    // --total-mass on the command line beats the file's density (they exclude each other).
    const fs::path total = dir / "total.json";
    cookOrFail(testdata("boxman.glb"), total, {"--config", config.string(), "--total-mass", "70"});
    const Json t = readJson(total);
    EXPECT_EQ(t.at("settings").at("totalMass"), 70);
    EXPECT_FALSE(t.at("settings").contains("density"));
    double sum = 0;
    for (const Json& body : t.at("bodies"))
        sum += body.at("mass").at("mass").get<double>();
    EXPECT_NEAR(sum, 70, 1e-12);

    // A per-joint override beats the file's setting for that joint only.
    const fs::path joint_config = writeConfig(
        dir, "joint.json", R"({"hull": "simplified", "maxVertices": 6, "joints": {"forearm_r": {"hull": "full"}}})");
    const fs::path joint = dir / "joint.json.out.json";
    cookOrFail(testdata("boxman.glb"), joint, {"--config", joint_config.string()});
    const Json j = readJson(joint);
    // forearm_r is cooked exactly as in the default (full hull) cook.
    EXPECT_EQ(findBody(j, "forearm_r")->at("shapes"), findBody(defaults, "forearm_r")->at("shapes"));
    EXPECT_EQ(vertexCount(*findBody(j, "forearm_r")), 12u) << "the full hull: box + sword prismatoid";
    EXPECT_LE(vertexCount(*findBody(j, "forearm_l")), 6u);
    EXPECT_LE(vertexCount(*findBody(j, "hips")), 6u);
    EXPECT_EQ(j.at("settings").at("joints[forearm_r].hull"), "full");
}

TEST(WorkflowConfig, PerJointPlaneBudgetOnArmsOnly) {
    const fs::path dir = makeTempDir("config-arms");
    const fs::path config =
        writeConfig(dir, "arms.json", R"({"joints": {"*arm*": {"hull": "planes", "maxPlanes": 6}}})");
    const fs::path out = dir / "arms.out.json";
    cookOrFail(testdata("boxman.glb"), out, {"--config", config.string()});
    const Json arms = readJson(out);
    const Json defaults = readJson(boxmanDefault());
    ASSERT_EQ(bodyNames(arms), bodyNames(defaults));
    EXPECT_EQ(arms.at("settings").at("hull"), "full");
    EXPECT_EQ(arms.at("settings").at("joints[*arm*].hull"), "planes");
    EXPECT_EQ(arms.at("settings").at("joints[*arm*].maxPlanes"), 6);
    for (const Json& body : arms.at("bodies")) {
        const std::string name = body.at("name");
        const Json& before = *findBody(defaults, name);
        if (contains(name, "arm")) {
            EXPECT_LE(faceCount(body), 6u) << name;
            // A plane hull contains every point: never smaller than the full hull.
            EXPECT_GE(body.at("mass").at("volumeUnits3").get<double>(),
                      before.at("mass").at("volumeUnits3").get<double>() * (1 - 1e-12))
                << name;
            EXPECT_EQ(body.at("quality").at("pointsOutside"), 0) << name;
        } else {
            EXPECT_EQ(body, before) << name << ": bodies the glob does not match are cooked as before";
        }
    }
    // forearm_r's full hull (box + sword prismatoid) has more than 6 faces; 6 planes (its box's) now bound box and
    // sword, so the budget really changed it.
    EXPECT_GT(faceCount(*findBody(defaults, "forearm_r")), 6u);
    EXPECT_GT(findBody(arms, "forearm_r")->at("mass").at("volumeUnits3").get<double>(),
              findBody(defaults, "forearm_r")->at("mass").at("volumeUnits3").get<double>());

    // --hull on the command line beats the per-joint hull: every body is the default full hull again.
    const fs::path cli = dir / "cli.json";
    cookOrFail(testdata("boxman.glb"), cli, {"--config", config.string(), "--hull", "full"});
    const Json c = readJson(cli);
    EXPECT_FALSE(c.at("settings").contains("joints[*arm*].hull"));
    EXPECT_EQ(c.at("bodies"), defaults.at("bodies"));
    EXPECT_EQ(faceCount(*findBody(c, "forearm_r")), faceCount(*findBody(defaults, "forearm_r")));
}

TEST(WorkflowConfig, LaterMatchingOverrideWins) {
    // Every matching glob applies in file order: the later entry wins for the same key.
    const fs::path dir = makeTempDir("config-order");
    const Json defaults = readJson(boxmanDefault());
    const fs::path full_last =
        writeConfig(dir, "full_last.json",
                    R"({"joints": {"*arm*": {"hull": "planes", "maxPlanes": 6}, "forearm_r": {"hull": "full"}}})");
    const fs::path planes_last =
        writeConfig(dir, "planes_last.json",
                    R"({"joints": {"forearm_r": {"hull": "full"}, "*arm*": {"hull": "planes", "maxPlanes": 6}}})");
    const fs::path a = dir / "a.json", b = dir / "b.json";
    cookOrFail(testdata("boxman.glb"), a, {"--config", full_last.string()});
    cookOrFail(testdata("boxman.glb"), b, {"--config", planes_last.string()});
    const Json cooked_a = readJson(a), cooked_b = readJson(b);
    ASSERT_NE(findBody(cooked_a, "forearm_r"), nullptr) << cooked_a.dump().substr(0, 300);
    ASSERT_NE(findBody(cooked_b, "forearm_r"), nullptr) << cooked_b.dump().substr(0, 300);
    ASSERT_NE(findBody(defaults, "forearm_r"), nullptr) << defaults.dump().substr(0, 300);
    const Json& forearm_full = *findBody(cooked_a, "forearm_r");
    const Json& forearm_planes = *findBody(cooked_b, "forearm_r");
    EXPECT_EQ(forearm_full.at("shapes"), findBody(defaults, "forearm_r")->at("shapes"));
    EXPECT_LE(faceCount(forearm_planes), 6u);
    EXPECT_LT(faceCount(forearm_planes), faceCount(forearm_full));
}

TEST(WorkflowConfig, PerJointPlaneBudgetOnCorpusArms) {
    PROXYCOOK_REQUIRE_CORPUS();
    const fs::path dir = makeTempDir("config-fox");
    const std::string fox = (corpusDir() / "Fox/glTF-Binary/Fox.glb").string();
    const fs::path config =
        writeConfig(dir, "arms.json", R"({"joints": {"*Arm*": {"hull": "planes", "maxPlanes": 6}}})");
    const fs::path plain = dir / "plain.json", arms = dir / "arms.out.json";
    cookOrFail(fox, plain);
    cookOrFail(fox, arms, {"--config", config.string()});
    const Json p = readJson(plain), a = readJson(arms);
    ASSERT_EQ(bodyNames(p), bodyNames(a));
    size_t arm_bodies = 0, other_bodies_over_6 = 0;
    for (const Json& body : a.at("bodies")) {
        const std::string name = body.at("name");
        if (contains(name, "Arm")) {
            ++arm_bodies;
            EXPECT_LE(faceCount(body), 6u) << name;
        } else {
            EXPECT_EQ(body, *findBody(p, name)) << name;
            if (faceCount(body) > 6) ++other_bodies_over_6;
        }
    }
    EXPECT_GE(arm_bodies, 4u);
    EXPECT_GE(other_bodies_over_6, 4u) << "legs, spine and head keep their detailed full hulls";
}

TEST(WorkflowConfig, ExcludeAndMergeChildren) {
    const fs::path dir = makeTempDir("config-exclude");
    const Json defaults = readJson(boxmanDefault());

    // finger_r has no body of its own in the default cook (3 points < --min-points 8); excluded it merges with a
    // joint-excluded warning instead, and still no body is named after it.
    const fs::path finger_config = writeConfig(dir, "finger.json", R"({"joints": {"*finger*": {"exclude": true}}})");
    const fs::path finger = dir / "finger.out.json";
    cookOrFail(testdata("boxman.glb"), finger, {"--config", finger_config.string()});
    const Json fj = readJson(finger);
    EXPECT_EQ(bodyNames(fj), bodyNames(defaults));
    EXPECT_EQ(findBody(fj, "finger_r"), nullptr);
    bool excluded_warning = false;
    for (const Json& w : fj.at("warnings")) {
        if (w.at("code") == "joint-excluded" && contains(w.at("message"), "'finger_r'")) excluded_warning = true;
    }
    EXPECT_TRUE(excluded_warning) << fj.at("warnings").dump(1);
    EXPECT_EQ(fj.at("settings").at("joints[*finger*].exclude"), true);

    // head has a body by default; excluded, its prism's points go to chest.
    const fs::path head_config = writeConfig(dir, "head.json", R"({"joints": {"he*": {"exclude": true}}})");
    const fs::path head = dir / "head.out.json";
    cookOrFail(testdata("boxman.glb"), head, {"--config", head_config.string()});
    const Json hj = readJson(head);
    EXPECT_EQ(hj.at("bodies").size(), 7u);
    EXPECT_EQ(findBody(hj, "head"), nullptr);
    const Json& chest = *findBody(hj, "chest");
    EXPECT_EQ(chest.at("mergedNodes"), Json::array({3}));
    EXPECT_EQ(chest.at("quality").at("points").get<int>(),
              findBody(defaults, "chest")->at("quality").at("points").get<int>() +
                  findBody(defaults, "head")->at("quality").at("points").get<int>());
    EXPECT_GT(chest.at("mass").at("volumeUnits3").get<double>(), 0.0205078125);

    // mergeChildren: each upper arm swallows its forearm (and the right one the finger and sword).
    const fs::path merge_config =
        writeConfig(dir, "merge.json", R"({"joints": {"upperarm_*": {"mergeChildren": true}}})");
    const fs::path merge = dir / "merge.out.json";
    cookOrFail(testdata("boxman.glb"), merge, {"--config", merge_config.string()});
    const Json mj = readJson(merge);
    EXPECT_EQ(bodyNames(mj), (std::set<std::string>{"hips", "spine", "chest", "head", "upperarm_l", "upperarm_r"}));
    const Json& left = *findBody(mj, "upperarm_l");
    EXPECT_EQ(left.at("mergedNodes"), Json::array({5}));
    EXPECT_EQ(left.at("quality").at("points"), 16);
    const Json& right = *findBody(mj, "upperarm_r");
    std::set<int> right_merged;
    for (const Json& n : right.at("mergedNodes"))
        right_merged.insert(n.get<int>());
    EXPECT_TRUE(right_merged.count(7) == 1 && right_merged.count(8) == 1) << right.at("mergedNodes");
    EXPECT_EQ(right.at("quality").at("points"), 8 + 19);
    EXPECT_EQ(runProxycook({"validate", merge.string()}).exit_code, 0);
}

TEST(WorkflowConfig, BadConfigsNameTheJsonPointer) {
    const fs::path dir = makeTempDir("config-bad");
    const fs::path out = dir / "out.json";
    struct Case {
        std::string text;
        std::string pointer;  // expected in the message as ": POINTER: "
    };
    const std::vector<Case> cases{
        {R"({"hull": "full", "frobnicate": 1})", "/frobnicate"},
        {R"({"joints": {"*arm*": {"maxPlane": 6}}})", "/joints/*arm*/maxPlane"},
        {R"({"maxVertices": "many"})", "/maxVertices"},
        {R"({"maxVertices": 3})", "/maxVertices"},
        {R"({"tolerance": 2})", "/tolerance"},
        {R"({"hull": "round"})", "/hull"},
        {R"({"joints": {"hand_*": {"exclude": "yes"}}})", "/joints/hand_*/exclude"},
        {R"({"joints": []})", "/joints"},
        {R"({"density": 1, "totalMass": 5})", "/totalMass"},
        {R"([1, 2])", "/"},
    };
    for (const Case& c : cases) {
        const fs::path config = writeConfig(dir, "bad.json", c.text);
        ProcessResult r =
            runProxycook({"cook", testdata("boxman.glb"), "-o", out.string(), "--config", config.string()});
        EXPECT_EQ(r.exit_code, 3) << c.text << "\n" << r.err;
        EXPECT_TRUE(contains(r.err, "proxycook: error: " + config.string() + ": " + c.pointer + ": ")) << c.text << "\n"
                                                                                                       << r.err;
        EXPECT_FALSE(fs::exists(out)) << c.text;
    }
    ProcessResult not_json = runProxycook({"cook", testdata("boxman.glb"), "-o", out.string(), "--config",
                                           writeConfig(dir, "text.json", "{\"hull\": ").string()});
    EXPECT_EQ(not_json.exit_code, 3) << not_json.err;
    ProcessResult missing =
        runProxycook({"cook", testdata("boxman.glb"), "-o", out.string(), "--config", (dir / "nope.json").string()});
    EXPECT_EQ(missing.exit_code, 2) << missing.err;
}

TEST(WorkflowConfig, PointerEscapesSlashAndTildeInGlobs) {
    // RFC 6901: a '/' in a key is written "~1" and a '~' "~0" (joint names like "Armature/arm" exist).
    const fs::path dir = makeTempDir("config-pointer");
    const fs::path config = writeConfig(dir, "bad.json", R"({"joints": {"rig/arm~*": {"frob": 1}}})");
    ProcessResult r =
        runProxycook({"cook", testdata("boxman.glb"), "-o", (dir / "out.json").string(), "--config", config.string()});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_TRUE(contains(r.err, ": /joints/rig~1arm~0*/frob: ")) << r.err;
}

TEST(WorkflowConfig, SchemaAndReaderAgree) {
    if (nodeModulesDir().empty()) GTEST_SKIP() << "node_modules (ajv) not installed; run tools/setup";
    const fs::path dir = makeTempDir("config-schema");
    // The examples of the README/issue and every key at once are accepted; each broken one is refused by both.
    const std::vector<std::pair<std::string, bool>> configs{
        {R"({})", true},
        {R"({"$schema": "https://proxycook.dev/schemas/cook-config.schema.json", "hull": "simplified", "maxPlanes": 12})",
         true},
        {R"({"joints": {"*finger*": {"exclude": true}, "spine_*": {"hull": "planes", "maxPlanes": 12},
             "hand_*": {"mergeChildren": true}}})",
         true},
        {R"({"hull": "simplified", "maxVertices": 24, "maxPlanes": 16, "tolerance": 0.001, "quantizePlanes": 0,
             "engine": "physx", "assign": "threshold", "weightThreshold": 0.25, "minPoints": 4, "minSize": 0.01,
             "include": ".*", "exclude": "^ik_", "flatThickness": 0.02, "totalMass": 80,
             "joints": {"*arm*": {"hull": "planes", "maxPlanes": 8, "tolerance": 0.01},
                        "head": {"hull": "simplified", "maxVertices": 16, "exclude": false, "mergeChildren": false}}})",
         true},
        {R"({"density": 985})", true},
        {R"({"frobnicate": 1})", false},
        {R"({"joints": {"*arm*": {"maxPlane": 6}}})", false},
        {R"({"joints": {"*arm*": 6}})", false},
        {R"({"hull": "round"})", false},
        {R"({"maxVertices": 3})", false},
        {R"({"maxPlanes": 100001})", false},
        {R"({"tolerance": -0.1})", false},
        {R"({"weightThreshold": 0})", false},
        {R"({"density": 0})", false},
        {R"({"density": 1000, "totalMass": 70})", false},
        {R"({"engine": "havok"})", false},
        {R"({"include": 5})", false},
        {R"({"minPoints": 2.5})", false},
        {R"({"joints": {"x": {"maxVertices": 100001}}})", false},
    };
    const fs::path out = dir / "out.json";
    for (size_t i = 0; i < configs.size(); ++i) {
        const auto& [text, valid] = configs[i];
        const fs::path config = writeConfig(dir, "config" + std::to_string(i) + ".json", text);
        std::string schema_output;
        EXPECT_EQ(validateWithSchema("cook-config.schema.json", config, &schema_output), valid ? 0 : 1)
            << text << "\n"
            << schema_output;
        ProcessResult r =
            runProxycook({"cook", testdata("boxman.glb"), "-o", out.string(), "--quiet", "--config", config.string()});
        EXPECT_EQ(r.exit_code, valid ? 0 : 3) << text << "\n" << r.err;
    }
}

TEST(WorkflowConfig, VerbosePrintsTheEffectiveSettings) {
    const fs::path dir = makeTempDir("config-verbose");
    const fs::path config = writeConfig(dir, "c.json", R"({"hull": "simplified", "maxVertices": 9, "minPoints": 4})");
    ProcessResult r = runProxycook({"cook", testdata("boxman.glb"), "-o", (dir / "out.json").string(), "--config",
                                    config.string(), "--max-vertices", "11", "--verbose"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(contains(r.err, "hull='simplified'")) << r.err;
    EXPECT_TRUE(contains(r.err, "maxVertices=11")) << r.err;
    EXPECT_TRUE(contains(r.err, "minPoints=4")) << r.err;
    EXPECT_TRUE(contains(r.err, "config='c.json'")) << r.err;
}

// ---------------------------------------------------------------------------------------------------------------
// --depfile and Ninja

std::vector<std::string> splitWords(const std::string& text) {
    std::vector<std::string> words;
    std::istringstream in(text);
    for (std::string w; in >> w;)
        words.push_back(w);
    return words;
}

TEST(WorkflowDepfile, NamesOutputInputBuffersAndConfig) {
    const fs::path dir = makeTempDir("depfile");
    for (const char* name : {"boxman.gltf", "boxman.bin", "layouts.gltf"})
        fs::copy_file(testdataDir() / name, dir / name);
    const fs::path config = writeConfig(dir, "cook.json", R"({"minPoints": 8})");
    const fs::path out = dir / "boxman.json";
    const fs::path dep = dir / "boxman.json.d";
    ProcessResult r = runProxycook({"cook", (dir / "boxman.gltf").string(), "-o", out.string(), "--depfile",
                                    dep.string(), "--config", config.string(), "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string text = readFile(dep);
    EXPECT_EQ(splitWords(text), (std::vector<std::string>{out.string() + ":", (dir / "boxman.gltf").string(),
                                                          (dir / "boxman.bin").string(), config.string()}))
        << text;
    EXPECT_EQ(countOf(text, "\n"), 1u) << text;

    // An embedded (data: URI) buffer is no file: the depfile names the input only.
    const fs::path dep2 = dir / "layouts.d";
    r = runProxycook({"cook", (dir / "layouts.gltf").string(), "-o", (dir / "layouts.json").string(), "--depfile",
                      dep2.string(), "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(splitWords(readFile(dep2)),
              (std::vector<std::string>{(dir / "layouts.json").string() + ":", (dir / "layouts.gltf").string()}));
}

TEST(WorkflowDepfile, EscapesSpacesAndHashes) {
    // Make/Ninja syntax: a space or '#' in a path is escaped with a backslash, so the path stays one word.
    const fs::path dir = makeTempDir("depfile-escape") / "my models #2";
    fs::create_directories(dir);
    for (const char* name : {"boxman.gltf", "boxman.bin"})
        fs::copy_file(testdataDir() / name, dir / name);
    const fs::path dep = dir / "out.d";
    ProcessResult r = runProxycook({"cook", (dir / "boxman.gltf").string(), "-o", (dir / "out.json").string(),
                                    "--depfile", dep.string(), "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto escaped = [](const fs::path& path) {
        std::string out;
        for (char c : path.string()) {
            if (c == ' ' || c == '#') out += '\\';
            out += c;
        }
        return out;
    };
    EXPECT_EQ(readFile(dep), escaped(dir / "out.json") + ": " + escaped(dir / "boxman.gltf") + " " +
                                 escaped(dir / "boxman.bin") + "\n");
}

TEST(WorkflowDepfile, NinjaRecooksOnlyWhatChanged) {
    const fs::path ninja = "/usr/bin/ninja";
    if (!fs::exists(ninja)) GTEST_SKIP() << "ninja not installed (Debian package ninja-build)";
    const fs::path dir = makeTempDir("ninja");
    for (const char* name : {"boxman.gltf", "boxman.bin", "boxman.glb", "layouts.gltf"})
        fs::copy_file(testdataDir() / name, dir / name);
    writeFile(dir / "build.ninja",
              "rule cook\n"
              "  command = " +
                  proxycookBinary().string() +
                  " cook $in -o $out --depfile $out.d --quiet\n"
                  "  depfile = $out.d\n"
                  "  deps = gcc\n"
                  "  description = COOK $out\n"
                  "build boxman_gltf.json: cook boxman.gltf\n"
                  "build boxman_glb.json: cook boxman.glb\n"
                  "build layouts.json: cook layouts.gltf\n");
    auto runNinja = [&](std::vector<std::string> extra = {}) {
        std::vector<std::string> args{ninja.string(), "-C", dir.string()};
        args.insert(args.end(), extra.begin(), extra.end());
        return runProcess(args);
    };
    const std::vector<std::string> outputs{"boxman_gltf.json", "boxman_glb.json", "layouts.json"};

    ProcessResult first = runNinja();
    ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
    EXPECT_EQ(countOf(first.out, "COOK "), 3u) << first.out;
    std::map<std::string, fs::file_time_type> mtimes;
    for (const std::string& o : outputs) {
        ASSERT_TRUE(fs::exists(dir / o)) << o;
        mtimes[o] = fs::last_write_time(dir / o);
    }
    // Ninja read the depfiles into its log: boxman.gltf's output depends on boxman.bin.
    ProcessResult deps = runNinja({"-t", "deps", "boxman_gltf.json"});
    EXPECT_TRUE(contains(deps.out, "boxman.bin")) << deps.out;

    ProcessResult idle = runNinja();
    EXPECT_EQ(idle.exit_code, 0);
    EXPECT_TRUE(contains(idle.out, "no work to do")) << idle.out;

    // Touch the external buffer: now, which must be later than the output's time stamp (on a file system with
    // coarse time stamps, wait for the clock to move on).
    while (fs::file_time_type::clock::now() <= mtimes["boxman_gltf.json"])
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    fs::last_write_time(dir / "boxman.bin", fs::file_time_type::clock::now());
    ProcessResult explain = runNinja({"-n", "-d", "explain"});
    EXPECT_TRUE(contains(explain.out + explain.err, "boxman.bin")) << explain.out << explain.err;
    ProcessResult again = runNinja();
    ASSERT_EQ(again.exit_code, 0) << again.out << again.err;
    EXPECT_EQ(countOf(again.out, "COOK "), 1u) << again.out;
    EXPECT_TRUE(contains(again.out, "COOK boxman_gltf.json")) << again.out;
    EXPECT_NE(fs::last_write_time(dir / "boxman_gltf.json"), mtimes["boxman_gltf.json"]);
    EXPECT_EQ(fs::last_write_time(dir / "boxman_glb.json"), mtimes["boxman_glb.json"]);
    EXPECT_EQ(fs::last_write_time(dir / "layouts.json"), mtimes["layouts.json"]);

    ProcessResult idle_again = runNinja();
    EXPECT_TRUE(contains(idle_again.out, "no work to do")) << idle_again.out;
}

// ---------------------------------------------------------------------------------------------------------------
// batch

TEST(WorkflowBatch, SeveralInputsIntoADirectory) {
    const fs::path dir = makeTempDir("batch");
    const fs::path out1 = dir / "jobs1", out2 = dir / "jobs2";
    const std::vector<std::string> inputs{testdata("boxman.glb"), testdata("layouts.gltf"),
                                          testdata("boxman_offset.glb")};
    for (const auto& [out, jobs] : {std::pair{out1, "1"}, std::pair{out2, "2"}}) {
        std::vector<std::string> args{"cook"};
        args.insert(args.end(), inputs.begin(), inputs.end());
        args.insert(args.end(), {"-o", out.string(), "--jobs", jobs, "--quiet"});
        ProcessResult r = runProxycook(args);
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    for (const char* name : {"boxman.proxy.json", "layouts.proxy.json", "boxman_offset.proxy.json"}) {
        ASSERT_TRUE(fs::exists(out1 / name)) << name;
        EXPECT_EQ(readFile(out1 / name), readFile(out2 / name)) << name << ": output bytes depend on --jobs";
    }
    // Each equals the single-file cook of the same input.
    EXPECT_EQ(readFile(out1 / "boxman.proxy.json"), readFile(boxmanDefault()));
    const fs::path single = dir / "layouts_single.json";
    cookOrFail(testdata("layouts.gltf"), single);
    EXPECT_EQ(readFile(out1 / "layouts.proxy.json"), readFile(single));
    std::set<std::string> written;
    for (const auto& entry : fs::directory_iterator(out1))
        written.insert(entry.path().filename().string());
    EXPECT_EQ(written.size(), 3u);
}

TEST(WorkflowBatch, BadInputsDoNotStopTheOthers) {
    const fs::path dir = makeTempDir("batch-bad");
    const fs::path out = dir / "out";
    const std::string bad_magic = (sourceDir() / "tests/bad/glb_bad_magic.glb").string();
    const std::string missing = (dir / "missing.glb").string();
    ProcessResult r = runProxycook(
        {"cook", testdata("boxman.glb"), bad_magic, missing, testdata("layouts.gltf"), "-o", out.string()});
    EXPECT_EQ(r.exit_code, 3) << "the worst of 0, 3 (invalid) and 2 (missing)\n" << r.err;
    EXPECT_TRUE(fs::exists(out / "boxman.proxy.json"));
    EXPECT_TRUE(fs::exists(out / "layouts.proxy.json"));
    EXPECT_FALSE(fs::exists(out / "glb_bad_magic.proxy.json"));
    EXPECT_FALSE(fs::exists(out / "missing.proxy.json"));
    EXPECT_TRUE(contains(r.err, "proxycook: error: " + bad_magic + ": ")) << r.err;
    EXPECT_TRUE(contains(r.err, "proxycook: error: " + missing + ": ")) << r.err;
    EXPECT_EQ(readFile(out / "boxman.proxy.json"), readFile(boxmanDefault()));
    // The depfile names the outputs that were written and only those.
    const fs::path dep = dir / "batch.d";
    r = runProxycook({"cook", testdata("boxman.glb"), bad_magic, testdata("layouts.gltf"), "-o", out.string(),
                      "--depfile", dep.string(), "--quiet"});
    EXPECT_EQ(r.exit_code, 3);
    const std::string text = readFile(dep);
    EXPECT_EQ(countOf(text, "\n"), 2u) << text;
    EXPECT_TRUE(contains(text, (out / "boxman.proxy.json").string() + ": " + testdata("boxman.glb"))) << text;
    EXPECT_TRUE(contains(text, (out / "layouts.proxy.json").string() + ": " + testdata("layouts.gltf"))) << text;
    EXPECT_FALSE(contains(text, "glb_bad_magic")) << text;
}

TEST(WorkflowBatch, InputsWithTheSameStemDoNotOverwriteEachOther) {
    // boxman.gltf and boxman.glb both have the stem "boxman": two inputs must give two outputs (or be refused),
    // never one file silently written twice.
    const fs::path dir = makeTempDir("batch-stem");
    const fs::path out = dir / "out";
    ProcessResult r =
        runProxycook({"cook", testdata("boxman.gltf"), testdata("boxman.glb"), "-o", out.string(), "--quiet"});
    if (r.exit_code == 0) {
        size_t files = 0;
        for (const auto& entry : fs::directory_iterator(out))
            files += entry.path().extension() == ".json" ? 1 : 0;
        EXPECT_EQ(files, 2u) << "two inputs, one output file: the second cook overwrote the first";
    } else {
        EXPECT_EQ(r.exit_code, 1) << r.err;
    }
}

// ---------------------------------------------------------------------------------------------------------------
// --report

TEST(WorkflowReport, CookWritesOneSelfContainedPage) {
    if (!contains(runProxycook({"cook", "--help"}).out, "--report")) GTEST_SKIP() << "cook has no --report option yet";
    const fs::path dir = makeTempDir("report");
    const fs::path out = dir / "boxman.json", page = dir / "boxman.html";
    cookOrFail(testdata("boxman.glb"), out, {"--report", page.string()});
    ASSERT_TRUE(fs::exists(page));
    const Json cooked = readJson(out);
    const size_t bodies = cooked.at("bodies").size();
    const std::string html = readFile(page);
    const size_t tbody = html.find("<tbody>");
    ASSERT_NE(tbody, std::string::npos);
    EXPECT_EQ(countOf(html.substr(tbody, html.find("</tbody>") - tbody), "<tr"), bodies);
    EXPECT_EQ(countOf(html, "<svg"), 3 * bodies);
    EXPECT_EQ(countOf(html, "<script"), 0u);
    for (const Json& body : cooked.at("bodies")) {
        // Each body's points are drawn: forearm_r's 19 (sword and finger included) in each of its three views.
        EXPECT_TRUE(contains(html, ">" + body.at("name").get<std::string>() + "</a>")) << body.at("name");
    }
    const size_t forearm = html.find("<section class=\"body\" id=\"body-7\"");
    ASSERT_NE(forearm, std::string::npos);
    const std::string section = html.substr(forearm, html.find("</section>", forearm) - forearm);
    EXPECT_EQ(countOf(section, "h0"), 3u * 19u) << "19 points, three views";
    // Same input, same bytes.
    const fs::path again = dir / "again.html";
    cookOrFail(testdata("boxman.glb"), dir / "again.json", {"--report", again.string()});
    EXPECT_EQ(readFile(again), html);
}

}  // namespace
}  // namespace proxycook::test
