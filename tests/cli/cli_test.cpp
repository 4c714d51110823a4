// End-to-end tests of the proxycook binary: exit codes, messages, output files, determinism, schema validity.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_test_helpers.h"
#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// Runs ajv (tools/validate-json.mjs) on a proxy file. Returns "" when valid, the validator's output otherwise,
// or "skip" when node tools are missing.
std::string validateProxy(const fs::path& file) {
    if (nodeModulesDir().empty()) return "skip";
    ProcessResult r = runProcess({"node", (sourceDir() / "tools/validate-json.mjs").string(),
                                  (sourceDir() / "schemas/collision-proxy.schema.json").string(), file.string()});
    return r.exit_code == 0 ? std::string() : r.out + r.err;
}

TEST(Cli, VersionAndHelp) {
    ProcessResult version = runProxycook({"--version"});
    EXPECT_EQ(version.exit_code, 0);
    EXPECT_TRUE(contains(version.out, "proxycook 0.")) << version.out;

    ProcessResult help = runProxycook({"--help"});
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_TRUE(contains(help.out, "cook")) << help.out;
    EXPECT_TRUE(contains(help.out, "inspect")) << help.out;
    EXPECT_TRUE(contains(help.out, "Exit codes")) << help.out;

    ProcessResult cook_help = runProxycook({"cook", "--help"});
    EXPECT_EQ(cook_help.exit_code, 0);
    for (const char* option :
         {"--hull", "--max-vertices", "--max-planes", "--tolerance", "--engine", "--assign", "--weight-threshold",
          "--min-points", "--min-size", "--include", "--exclude", "--density", "--total-mass", "--jobs"}) {
        EXPECT_TRUE(contains(cook_help.out, option)) << option;
    }
}

TEST(Cli, UsageErrorsExitOne) {
    const fs::path out = makeTempDir("usage") / "out.json";
    const std::string input = (testdataDir() / "boxman.glb").string();
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {},
             {"cook"},
             {"cook", input},
             {"cook", input, "-o", out.string(), "--hull", "round"},
             {"cook", input, "-o", out.string(), "--no-such-option"},
             {"cook", input, "-o", out.string(), "--max-vertices", "2"},
             {"cook", input, "-o", out.string(), "--density", "-1"},
             {"cook", input, "-o", out.string(), "--density", "1", "--total-mass", "70"},
             {"cook", input, "-o", (out.parent_path() / "out.txt").string()},
             {"cook", input, "-o", out.string(), "--include", "(unclosed"},
             {"frobnicate"}}) {
        ProcessResult r = runProxycook(args);
        std::string joined;
        for (const auto& a : args)
            joined += a + " ";
        EXPECT_EQ(r.exit_code, 1) << joined << "\n" << r.err;
        EXPECT_TRUE(contains(r.err, "proxycook: error:")) << joined << "\n" << r.err;
        EXPECT_FALSE(fs::exists(out)) << joined;
    }
}

TEST(Cli, MissingInputIsIoErrorNamingTheFile) {
    const fs::path dir = makeTempDir("missing");
    const fs::path out = dir / "out.json";
    ProcessResult r = runProxycook({"cook", (dir / "nope.glb").string(), "-o", out.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, "proxycook: error: " + (dir / "nope.glb").string() + ": ")) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, MalformedInputIsInvalidWithNoOutput) {
    const fs::path dir = makeTempDir("malformed");
    const fs::path out = dir / "out.json";
    struct Case {
        std::string name;
        std::string bytes;
    };
    const std::vector<Case> cases{
        {"syntax.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ {\"name\": \"a\" ]}"},
        {"truncated.glb", std::string("glTF\x02\x00\x00\x00\x40\x00\x00\x00", 12)},
        {"cycle.gltf",
         R"({"asset":{"version":"2.0"},"nodes":[{"name":"a","children":[1]},{"name":"b","children":[0]}]})"},
    };
    for (const Case& c : cases) {
        writeFile(dir / c.name, c.bytes);
        ProcessResult r = runProxycook({"cook", (dir / c.name).string(), "-o", out.string()});
        EXPECT_EQ(r.exit_code, 3) << c.name << "\n" << r.err;
        EXPECT_TRUE(contains(r.err, "proxycook: error: " + (dir / c.name).string() + ": ")) << c.name << r.err;
        EXPECT_FALSE(fs::exists(out)) << c.name;
    }
}

TEST(Cli, UnsupportedRequiredExtensionExitsFive) {
    const fs::path dir = makeTempDir("unsupported");
    writeFile(dir / "meshopt.gltf", R"({"asset":{"version":"2.0"},"extensionsUsed":["EXT_meshopt_compression"],)"
                                    R"("extensionsRequired":["EXT_meshopt_compression"],"nodes":[{"name":"a"}]})");
    ProcessResult r = runProxycook({"cook", (dir / "meshopt.gltf").string(), "-o", (dir / "o.json").string()});
    EXPECT_EQ(r.exit_code, 5) << r.err;
    EXPECT_TRUE(contains(r.err, "EXT_meshopt_compression")) << r.err;
    EXPECT_FALSE(fs::exists(dir / "o.json"));
}

TEST(Cli, NoSkinMeansNoBodiesExitFour) {
    PROXYCOOK_REQUIRE_CORPUS();
    const fs::path dir = makeTempDir("noskin");
    ProcessResult r =
        runProxycook({"cook", (corpusDir() / "Box/glTF/Box.gltf").string(), "-o", (dir / "box.json").string()});
    EXPECT_EQ(r.exit_code, 4) << r.err;
    EXPECT_TRUE(contains(r.err, "no body")) << r.err;
    EXPECT_FALSE(fs::exists(dir / "box.json"));
}

TEST(Cli, CookIsDeterministicAcrossRunsJobsAndContainers) {
    const fs::path dir = makeTempDir("determinism");
    std::vector<std::string> outputs;
    const std::vector<std::vector<std::string>> variants{
        {"--jobs", "1"}, {"--jobs", "2"}, {"--jobs", "7"}, {"--jobs", "1"}};
    for (size_t i = 0; i < variants.size(); ++i) {
        const fs::path out = dir / ("run" + std::to_string(i) + ".json");
        std::vector<std::string> args{"cook", (testdataDir() / "boxman.glb").string(), "-o", out.string(), "-q"};
        args.insert(args.end(), variants[i].begin(), variants[i].end());
        ProcessResult r = runProxycook(args);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        outputs.push_back(readFile(out));
    }
    for (size_t i = 1; i < outputs.size(); ++i)
        EXPECT_EQ(outputs[0], outputs[i]) << "variant " << i;

    // The .gltf and .glb of the same character differ only in the source record.
    const fs::path gltf_out = dir / "from_gltf.json";
    ASSERT_EQ(runProxycook({"cook", (testdataDir() / "boxman.gltf").string(), "-o", gltf_out.string(), "-q"}).exit_code,
              0);
    Json a = Json::parse(outputs[0]);
    Json b = Json::parse(readFile(gltf_out));
    a.erase("source");
    b.erase("source");
    EXPECT_EQ(a, b);
}

TEST(Cli, OutputValidatesAgainstTheSchema) {
    const fs::path dir = makeTempDir("schema");
    for (const char* hull : {"full", "simplified", "planes"}) {
        const fs::path out = dir / (std::string(hull) + ".json");
        ProcessResult r =
            runProxycook({"cook", (testdataDir() / "boxman.glb").string(), "-o", out.string(), "--hull", hull, "-q"});
        ASSERT_EQ(r.exit_code, 0) << hull << r.err;
        const std::string verdict = validateProxy(out);
        if (verdict == "skip") GTEST_SKIP() << "node_modules missing (run tools/setup)";
        EXPECT_EQ(verdict, "") << hull;
    }
}

TEST(Cli, SeveralInputsGoToADirectory) {
    const fs::path dir = makeTempDir("batch") / "out";
    ProcessResult r = runProxycook({"cook", (testdataDir() / "boxman.glb").string(),
                                    (testdataDir() / "layouts.gltf").string(), "-o", dir.string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir / "boxman.proxy.json"));
    EXPECT_TRUE(fs::exists(dir / "layouts.proxy.json"));
}

TEST(Cli, InspectListsJointsWithPointCounts) {
    const std::string input = (testdataDir() / "boxman.glb").string();
    ProcessResult text = runProxycook({"inspect", input});
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_TRUE(contains(text.out, "skin 0")) << text.out;
    EXPECT_TRUE(contains(text.out, "[skin 0 joint 0]")) << text.out;

    ProcessResult json = runProxycook({"inspect", input, "--json"});
    ASSERT_EQ(json.exit_code, 0) << json.err;
    const Json doc = Json::parse(json.out);
    ASSERT_EQ(doc["skins"].size(), 1u);
    // Every joint of the skin is a node whose entry lists that (skin, joint) pair.
    const Json& joints = doc["skins"][0]["joints"];
    size_t total_points = 0;
    for (size_t j = 0; j < joints.size(); ++j) {
        const Json& node = doc["nodes"][joints[j].get<size_t>()];
        ASSERT_FALSE(node["joints"].empty());
        EXPECT_EQ(node["joints"][0]["skin"], 0);
        EXPECT_EQ(node["joints"][0]["joint"], j);
        total_points += node["points"].get<size_t>();
    }
    EXPECT_GT(total_points, 0u);
}

TEST(Cli, EveryCorpusSkinnedModelCooksAndValidates) {
    PROXYCOOK_REQUIRE_CORPUS();
    const fs::path dir = makeTempDir("corpus");
    int cooked = 0;
    std::vector<fs::path> inputs;
    for (const auto& entry : fs::recursive_directory_iterator(corpusDir())) {
        const std::string ext = entry.path().extension().string();
        if (ext == ".gltf" || ext == ".glb") inputs.push_back(entry.path());
    }
    std::sort(inputs.begin(), inputs.end());
    for (const fs::path& input : inputs) {
        // Skinned models have a "skins" array; the rest have no bodies to cook.
        ProcessResult info = runProxycook({"inspect", input.string(), "--json"});
        ASSERT_EQ(info.exit_code, 0) << input << info.err;
        if (Json::parse(info.out)["skins"].empty()) continue;
        const fs::path out = dir / (input.parent_path().filename().string() + "-" + input.stem().string() + ".json");
        ProcessResult r = runProxycook({"cook", input.string(), "-o", out.string(), "-q"});
        ASSERT_EQ(r.exit_code, 0) << input << "\n" << r.err;
        const Json doc = Json::parse(readFile(out));
        EXPECT_FALSE(doc["bodies"].empty()) << input;
        for (const Json& body : doc["bodies"]) {
            EXPECT_GT(body["mass"]["volumeM3"].get<double>(), 0) << input << " " << body["name"];
            EXPECT_EQ(body["quality"]["pointsOutside"], 0) << input << " " << body["name"];
        }
        const std::string verdict = validateProxy(out);
        if (verdict != "skip") {
            EXPECT_EQ(verdict, "") << input;
        }
        ++cooked;
    }
    EXPECT_GE(cooked, 15);  // CesiumMan, RiggedFigure, RiggedSimple x5 variants, SimpleSkin x2, Fox x2
}

}  // namespace
}  // namespace proxycook::test
