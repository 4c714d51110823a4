// Issue 11's matrix over real models: every skinned model of the corpus cooks with exit 0 in every hull mode and
// budget (full; simplified 4..256; planes 4..64; quantised planes; each engine preset), `validate` accepts every
// output, and full and plane outputs contain every point of every body. One cook per mode takes all models at
// once (`cook A B C -o DIR`), which keeps the matrix near a minute on two cores. Skips without the corpus.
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

struct MatrixMode {
    std::string name;
    std::vector<std::string> args;
    bool contains_points;  // full and plane hulls must contain every point
};

std::vector<MatrixMode> matrixModes() {
    std::vector<MatrixMode> modes{{"full", {"--hull", "full"}, true}};
    for (int n : {4, 5, 6, 8, 12, 16, 24, 32, 48, 64, 100, 256})
        modes.push_back(
            {"simplified" + std::to_string(n), {"--hull", "simplified", "--max-vertices", std::to_string(n)}, false});
    for (int n : {4, 5, 6, 8, 12, 16, 34, 64})
        modes.push_back({"planes" + std::to_string(n), {"--hull", "planes", "--max-planes", std::to_string(n)}, true});
    modes.push_back({"quantize64", {"--quantize-planes", "64"}, true});
    // An engine limit may coarsen a full hull into a simplified one, which need not contain every point.
    for (const char* engine : {"physx", "physx-gpu", "jolt", "bullet", "unity"})
        modes.push_back({std::string("engine-") + engine, {"--engine", engine}, false});
    return modes;
}

TEST(CorpusMatrix, EverySkinnedModelCooksInEveryModeAndValidates) {
    PROXYCOOK_REQUIRE_CORPUS();
    const std::vector<fs::path> models = thinnedInSanitizerBuild(skinnedCorpusModels(), 3);
    ASSERT_GE(models.size(), 10u) << "the corpus should hold the skinned Khronos samples";
    for (const MatrixMode& mode : matrixModes()) {
        SCOPED_TRACE(mode.name);
        const fs::path dir = makeTempDir("corpus-matrix-" + mode.name);
        // Inputs with equal stems (the same model in several encodings) need their own output folders.
        std::vector<std::vector<fs::path>> batches;
        for (const fs::path& model : models) {
            auto batch = std::find_if(batches.begin(), batches.end(), [&](const std::vector<fs::path>& b) {
                return std::none_of(b.begin(), b.end(), [&](const fs::path& m) { return m.stem() == model.stem(); });
            });
            if (batch == batches.end()) {
                batches.emplace_back();
                batch = batches.end() - 1;
            }
            batch->push_back(model);
        }
        for (size_t b = 0; b < batches.size(); ++b) {
            const fs::path out = dir / std::to_string(b);
            fs::create_directories(out);
            std::vector<std::string> args{"cook"};
            for (const fs::path& m : batches[b])
                args.push_back(m.string());
            args.insert(args.end(), {"-o", out.string(), "-q"});
            args.insert(args.end(), mode.args.begin(), mode.args.end());
            const ProcessResult cook = runProxycook(args);
            ASSERT_EQ(cook.exit_code, 0) << cook.err;
            for (const fs::path& m : batches[b]) {
                const fs::path proxy = out / (m.stem().string() + ".proxy.json");
                ASSERT_TRUE(fs::exists(proxy)) << proxy;
                const ProcessResult validate = runProxycook({"validate", proxy.string()});
                EXPECT_EQ(validate.exit_code, 0) << m << "\n" << validate.out << validate.err;
                if (!mode.contains_points) continue;
                const Json doc = Json::parse(readFile(proxy));
                for (const Json& body : doc["bodies"])
                    EXPECT_EQ(body["quality"]["pointsOutside"].get<int>(), 0) << m << " body " << body["name"];
            }
        }
    }
}

}  // namespace
}  // namespace proxycook::test
