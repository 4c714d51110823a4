// Mass in kilograms and inertia in kg·m² on scaled rigs, end to end: the Mixamo corpus character weighs a human's
// mass, a wrapper node that scales the whole generated character scales mass by s³ and inertia by s⁵ (mirrored and
// non-uniform scales included) while the joint-local numbers stay put, `validate` checks masses against the density
// the cook recorded, unphysical densities are refused, and a real engine (Jolt, compiled to WebAssembly) computes the
// same mass, centre and inertia from every collider we write.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/cli_test_helpers.h"
#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

#define REQUIRE_JOLT()                                                                                  \
    do {                                                                                                \
        if (!haveJolt()) GTEST_SKIP() << "node or node_modules/jolt-physics missing (run tools/setup)"; \
    } while (0)

Json cookJson(const fs::path& input, const fs::path& out, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{"cook", input.string(), "-o", out.string(), "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    ProcessResult r = runProxycook(args);
    EXPECT_EQ(r.exit_code, 0) << input << "\n" << r.err;
    return r.exit_code == 0 ? Json::parse(readFile(out)) : Json();
}

double totalMass(const Json& doc) {
    double total = 0;
    for (const Json& body : doc["bodies"])
        total += body["mass"]["mass"].get<double>();
    return total;
}

// testdata/boxman.gltf with its scene roots hung under one new node of the given scale (and its buffer beside it).
fs::path scaledBoxman(const fs::path& dir, const std::string& name, const std::vector<double>& scale) {
    Json g = Json::parse(readFile(testdataDir() / "boxman.gltf"));
    Json wrapper = {{"name", "Armature"}, {"scale", scale}, {"children", g["scenes"][0]["nodes"]}};
    g["nodes"].push_back(wrapper);
    g["scenes"][0]["nodes"] = Json::array({g["nodes"].size() - 1});
    fs::copy_file(testdataDir() / "boxman.bin", dir / "boxman.bin", fs::copy_options::overwrite_existing);
    const fs::path out = dir / (name + ".gltf");
    writeFile(out, g.dump());
    return out;
}

TEST(MetricMass, XbotWeighsAHumanAtTheDefaultDensity) {
    PROXYCOOK_REQUIRE_CORPUS();
    const fs::path dir = makeTempDir("metric-xbot");
    const Json doc = cookJson(corpusDir() / "Xbot" / "Xbot.glb", dir / "xbot.json");
    ASSERT_FALSE(doc.is_null());
    const double total = totalMass(doc);
    EXPECT_GE(total, 50.0);
    EXPECT_LE(total, 150.0);
    for (const Json& body : doc["bodies"]) {
        // Armature scale 0.01 (float32-stored rotations make the stretch differ from 0.01 by ~1e-7).
        EXPECT_NEAR(body["metresPerUnit"].get<double>(), 0.01, 1e-8) << body["name"];
        // volumeM3 = det(stretch) × volumeUnits3 = metresPerUnit³ × volumeUnits3.
        const double v = body["mass"]["volumeUnits3"].get<double>();
        const double m3 = std::pow(body["metresPerUnit"].get<double>(), 3) * v;
        EXPECT_NEAR(body["mass"]["volumeM3"].get<double>(), m3, 1e-12 * m3) << body["name"];
    }
    ProcessResult valid = runProxycook({"validate", (dir / "xbot.json").string()});
    EXPECT_EQ(valid.exit_code, 0) << valid.out << valid.err;
}

// s = 100, mirrored (-0.5, 0.5, 0.5) and non-uniform (2, 1, 1) wrappers against the unscaled character: the hulls and
// centres are the same joint-local numbers, volumeM3 = |det| × volumeUnits3, mass and inertia scale as they must.
TEST(MetricMass, ScaledRigsScaleMassAndInertiaPhysically) {
    const fs::path dir = makeTempDir("metric-scaled");
    const Json plain = cookJson(scaledBoxman(dir, "plain", {1, 1, 1}), dir / "plain.json");
    ASSERT_FALSE(plain.is_null());
    struct Case {
        std::string name;
        std::vector<double> scale;
        double det;
    };
    for (const Case& c : {Case{"big", {100, 100, 100}, 1e6}, Case{"mirrored", {-0.5, 0.5, 0.5}, 0.125},
                          Case{"stretched", {2, 1, 1}, 2}}) {
        const Json doc = cookJson(scaledBoxman(dir, c.name, c.scale), dir / (c.name + ".json"));
        ASSERT_FALSE(doc.is_null()) << c.name;
        ASSERT_EQ(doc["bodies"].size(), plain["bodies"].size()) << c.name;
        for (size_t i = 0; i < doc["bodies"].size(); ++i) {
            const Json& a = doc["bodies"][i];
            const Json& p = plain["bodies"][i];
            const std::string what = c.name + " " + a["name"].get<std::string>();
            EXPECT_EQ(a["shapes"], p["shapes"]) << what;
            EXPECT_EQ(a["mass"]["centerOfMass"], p["mass"]["centerOfMass"]) << what;
            const double v = p["mass"]["volumeUnits3"].get<double>();
            EXPECT_EQ(a["mass"]["volumeUnits3"].get<double>(), v) << what;
            EXPECT_NEAR(a["mass"]["volumeM3"].get<double>(), c.det * v, 1e-12 * c.det * v) << what;
            EXPECT_NEAR(a["mass"]["mass"].get<double>(), 1000 * c.det * v, 1e-9 * c.det * v) << what;
            if (c.name != "stretched") {
                // Uniform |s|: inertia × |s|^5 (mirroring changes no moment).
                const double s5 = std::pow(std::cbrt(c.det), 5);
                for (int k = 0; k < 3; ++k) {
                    const double moment = p["mass"]["inertiaDiagonal"][k].get<double>() * s5;
                    EXPECT_NEAR(a["mass"]["inertiaDiagonal"][k].get<double>(), moment, 1e-9 * moment) << what;
                }
            }
        }
        ProcessResult valid = runProxycook({"validate", (dir / (c.name + ".json")).string()});
        EXPECT_EQ(valid.exit_code, 0) << c.name << "\n" << valid.out << valid.err;
    }
    // A zero scale has no metric frame: refused, never mass 0.
    ProcessResult zero =
        runProxycook({"cook", scaledBoxman(dir, "zero", {0, 1, 1}).string(), "-o", (dir / "zero.json").string()});
    EXPECT_EQ(zero.exit_code, 3) << zero.err;
    EXPECT_NE(zero.err.find("world transform"), std::string::npos) << zero.err;
    EXPECT_FALSE(fs::exists(dir / "zero.json"));
}

// validate derives nothing from the masses themselves: every mass and inertia × 10 is refused (density and
// totalMass files alike), and so is a changed settings.density.
TEST(MetricMass, ValidateChecksMassesAgainstTheRecordedDensity) {
    const fs::path dir = makeTempDir("metric-validate");
    const fs::path input = testdataDir() / "boxman.glb";
    cookJson(input, dir / "density.json");
    cookJson(input, dir / "total.json", {"--total-mass", "80"});
    for (const char* name : {"density", "total"}) {
        OrderedJson doc = OrderedJson::parse(readFile(dir / (std::string(name) + ".json")));
        for (auto& body : doc["bodies"]) {
            auto& m = body["mass"];
            m["mass"] = m["mass"].get<double>() * 10;
            for (auto& row : m["inertia"])
                for (auto& v : row)
                    v = v.get<double>() * 10;
            for (auto& v : m["inertiaDiagonal"])
                v = v.get<double>() * 10;
        }
        const fs::path tampered = dir / (std::string(name) + "-x10.json");
        writeFile(tampered, doc.dump(2));
        ProcessResult r = runProxycook({"validate", tampered.string()});
        EXPECT_EQ(r.exit_code, 4) << name << "\n" << r.out << r.err;
        EXPECT_NE(r.err.find("/bodies/0/mass/mass"), std::string::npos) << name << "\n" << r.err;
    }
    OrderedJson doc = OrderedJson::parse(readFile(dir / "density.json"));
    doc["settings"]["density"] = 985.0;
    writeFile(dir / "other-density.json", doc.dump(2));
    ProcessResult r = runProxycook({"validate", (dir / "other-density.json").string()});
    EXPECT_EQ(r.exit_code, 4) << r.err;
}

// Densities no material has are refused with exit 1, from a config file as from the command line.
TEST(MetricMass, UnphysicalDensitiesAreRefused) {
    const fs::path dir = makeTempDir("metric-density");
    for (const std::string density : {"5e-324", "1e-300", "1e300"}) {
        const fs::path config = dir / "config.json";
        writeFile(config, "{\"density\": " + density + "}");
        ProcessResult r = runProxycook({"cook", (testdataDir() / "boxman.glb").string(), "-o",
                                        (dir / "out.json").string(), "--config", config.string()});
        EXPECT_EQ(r.exit_code, 1) << density << "\n" << r.err;
        EXPECT_NE(r.err.find("density"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "out.json")) << density;
    }
}

// Every skinned corpus character and the scaled generated ones, cooked to .glb with --engine jolt: Jolt accepts every
// hull (as a ConvexHullShape, convex radius 0, hull tolerance 1e-6 m, built in metres from the collider's own world
// transform) and its mass, centre of mass and inertia agree with the file's motion within 1e-5 relative.
TEST(MetricMass, JoltAgreesWithEveryCollider) {
    REQUIRE_JOLT();
    const fs::path dir = makeTempDir("metric-jolt");
    std::vector<fs::path> inputs{scaledBoxman(dir, "big", {100, 100, 100}),
                                 scaledBoxman(dir, "mirrored", {-0.5, 0.5, 0.5}),
                                 scaledBoxman(dir, "stretched", {2, 1, 1})};
    if (!corpusDir().empty()) {
        for (const char* f : {"CesiumMan/glTF-Binary/CesiumMan.glb", "RiggedFigure/glTF-Binary/RiggedFigure.glb",
                              "RiggedSimple/glTF-Binary/RiggedSimple.glb", "Fox/glTF-Binary/Fox.glb", "Xbot/Xbot.glb"})
            inputs.push_back(corpusDir() / f);
    }
    for (const fs::path& input : inputs) {
        const fs::path out = dir / (input.parent_path().filename().string() + "-" + input.stem().string() + ".glb");
        ProcessResult cook = runProxycook({"cook", input.string(), "-o", out.string(), "--engine", "jolt", "-q"});
        ASSERT_EQ(cook.exit_code, 0) << input << "\n" << cook.err;
        ProcessResult jolt = runProcess({"node", (sourceDir() / "tools" / "jolt-check.mjs").string(), out.string()});
        EXPECT_EQ(jolt.exit_code, 0) << input << "\n" << jolt.out.substr(0, 4000) << jolt.err;
        const Json report = Json::parse(jolt.out, nullptr, false);
        ASSERT_FALSE(report.is_discarded()) << jolt.out << jolt.err;
        EXPECT_GT(report["bodies"].get<int>(), 0) << input;
        EXPECT_EQ(report["rejected"], 0) << input;
    }
}

}  // namespace
}  // namespace proxycook::test
