// End to end: every generated character and every skinned corpus model cooks to .glb and .gltf; the Khronos
// validator finds no error that the input did not already have, every physics object validates against the
// extension schemas, and reading the output back gives the bodies and masses of the proxy JSON.
#include <gtest/gtest.h>

#include <algorithm>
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

void cookAndCheck(const fs::path& input, const fs::path& dir, const std::vector<std::string>& extra) {
    const fs::path proxy = dir / "proxy.json";
    ProcessResult p = runProxycook({"cook", input.string(), "-o", proxy.string(), "-q"});
    ASSERT_EQ(p.exit_code, 0) << input << p.err;
    const Json expected = Json::parse(readFile(proxy));
    const int input_errors = validatorErrors(input);
    for (const char* ext : {".glb", ".gltf"}) {
        const fs::path out = dir / (input.stem().string() + ext);
        std::vector<std::string> args{"cook", input.string(), "-o", out.string(), "-q"};
        args.insert(args.end(), extra.begin(), extra.end());
        ProcessResult r = runProxycook(args);
        ASSERT_EQ(r.exit_code, 0) << input << " -> " << ext << "\n" << r.err;
        EXPECT_LE(validatorErrors(out), std::max(input_errors, 0)) << out << " (input had " << input_errors << ")";
        if (const std::optional<ProcessResult> physics = runPhysicsSchemaCheck(out)) {
            EXPECT_EQ(physics->exit_code, 0) << out << "\n" << physics->out << physics->err;
        }
        // Read back with our own reader: one body per proxy body, same masses (written as doubles in JSON).
        ProcessResult inspect =
            runProxycook({"inspect", out.string(), "--json", "--allow-path", input.parent_path().string()});
        ASSERT_EQ(inspect.exit_code, 0) << out << inspect.err;
        const Json bodies = Json::parse(inspect.out)["physicsBodies"];
        ASSERT_EQ(bodies.size(), expected["bodies"].size()) << out;
        for (size_t i = 0; i < bodies.size(); ++i) {
            // An unnamed joint's collider is named from its joint index (these corpus models use one skin).
            const Json& body = expected["bodies"][i];
            const std::string stem = body["name"].get<std::string>().empty()
                                         ? "joint" + std::to_string(body["joint"].get<int>())
                                         : body["name"].get<std::string>();
            EXPECT_EQ(bodies[i]["name"], stem + "_collider");
            EXPECT_EQ(bodies[i]["parentNode"], expected["bodies"][i]["node"]);
            EXPECT_EQ(bodies[i]["mass"].get<double>(), expected["bodies"][i]["mass"]["mass"].get<double>());
            EXPECT_TRUE(bodies[i]["convexHull"].get<bool>());
        }
    }
}

// The generated characters of testdata/ the glTF tests cook.
const char* const kGeneratedCharacters[] = {"boxman.glb", "boxman.gltf", "layouts.gltf", "boxman_offset.glb"};

TEST(GltfOutput, GeneratedCharactersCookToValidGltf) {
    if (nodeModulesDir().empty()) GTEST_SKIP() << "node_modules missing (run tools/setup)";
    for (const char* name : kGeneratedCharacters) {
        const fs::path dir = makeTempDir("gltf-out");
        cookAndCheck(testdataDir() / name, dir, {});
        cookAndCheck(testdataDir() / name, makeTempDir("gltf-out-draco"), {"--draco", "--gltf-physics", "both"});
    }
}

// In two halves (every other model), so they run side by side under ctest -j.
class GltfOutputCorpus : public ::testing::TestWithParam<int> {};

TEST_P(GltfOutputCorpus, EverySkinnedModelCooksToValidGltf) {
    PROXYCOOK_REQUIRE_CORPUS();
    if (nodeModulesDir().empty()) GTEST_SKIP() << "node_modules missing (run tools/setup)";
    const std::vector<fs::path> all = skinnedCorpusModels();
    EXPECT_GE(all.size(), 15u);
    // Every model in the Release tree; every third one in the sanitizer tree (support/test_env.h).
    const std::vector<fs::path> models = thinnedInSanitizerBuild(all, 3);
    for (size_t i = static_cast<size_t>(GetParam()); i < models.size(); i += 2)
        cookAndCheck(models[i], makeTempDir("gltf-corpus"), {});
}
INSTANTIATE_TEST_SUITE_P(GltfOutput, GltfOutputCorpus, ::testing::Values(0, 1),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                             return "half" + std::to_string(param_info.param);
                         });

// Cooking a cooked .glb gives the bytes of the first cook: the earlier bodies are replaced, their hull meshes are
// not taken for the character's surface. The proxy JSON of the cooked file has the original's bodies.
void expectRecookIdentical(const fs::path& input, const std::vector<std::string>& options) {
    const fs::path dir = makeTempDir("gltf-recook");
    auto cook = [&](const fs::path& from, const fs::path& to) {
        // The cooked file refers to the input's images (and .gltf buffers) in the input's folder.
        std::vector<std::string> args{"cook",      from.string(),  "-o",
                                      to.string(), "--allow-path", input.parent_path().string()};
        args.insert(args.end(), options.begin(), options.end());
        return runProxycook(args);
    };
    ProcessResult first = cook(input, dir / "first.glb");
    ASSERT_EQ(first.exit_code, 0) << input << first.err;
    ProcessResult second = cook(dir / "first.glb", dir / "second.glb");
    ASSERT_EQ(second.exit_code, 0) << input << second.err;
    EXPECT_TRUE(readFile(dir / "first.glb") == readFile(dir / "second.glb")) << input << " re-cooked differs";
    EXPECT_NE(second.err.find("physics bodies an earlier proxycook cook wrote"), std::string::npos) << second.err;
    EXPECT_NE(second.err.find("ignored: collision geometry"), std::string::npos) << second.err;
    ASSERT_EQ(cook(input, dir / "original.json").exit_code, 0);
    ASSERT_EQ(cook(dir / "first.glb", dir / "cooked.json").exit_code, 0);
    EXPECT_EQ(Json::parse(readFile(dir / "original.json"))["bodies"],
              Json::parse(readFile(dir / "cooked.json"))["bodies"])
        << input;
}

TEST(GltfOutput, RecookingACookedFileReplacesItsBodies) {
    for (const char* name : kGeneratedCharacters) {
        expectRecookIdentical(testdataDir() / name, {});
        expectRecookIdentical(testdataDir() / name, {"--gltf-physics", "both", "--collider-ref", "node", "--draco"});
    }
}

TEST(GltfOutput, RecookingCorpusModelsReplacesTheirBodies) {
    PROXYCOOK_REQUIRE_CORPUS();
    const std::vector<fs::path> models = skinnedCorpusModels();
    EXPECT_GE(models.size(), 15u);
    for (const fs::path& input : thinnedInSanitizerBuild(models, 3))
        expectRecookIdentical(input, {});
}

}  // namespace
}  // namespace proxycook::test
