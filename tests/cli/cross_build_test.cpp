// Same input + same options = the same bytes from every build: this build of proxycook (in tools/test, the Debug
// tree: clang, -O1, assertions on, ASan + UBSan) against a reference binary built another way (tools/test passes
// the Release tree's GCC -O3 build as PROXYCOOK_REFERENCE_BINARY). Different compilers and optimisation levels are
// where floating-point evaluation order, contraction or library inlining would show up, so each option set below
// cooks every generated character and every corpus model and compares every output file byte for byte, and the
// exit codes. Without PROXYCOOK_REFERENCE_BINARY the tests skip (a plain `ctest` has only one build).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;

struct OptionSet {
    const char* name;
    std::vector<std::string> options;
};

const std::vector<OptionSet>& optionSets() {
    static const std::vector<OptionSet> sets{
        {"full_json", {"--report", "@REPORT@"}},
        {"simplified_16", {"--hull", "simplified", "--max-vertices", "16"}},
        {"simplified_tolerance", {"--hull", "simplified", "--max-vertices", "64", "--tolerance", "0.01"}},
        {"planes_12", {"--hull", "planes", "--max-planes", "12"}},
        {"planes_quantized", {"--hull", "planes", "--max-planes", "20", "--quantize-planes", "64"}},
        {"threshold_physx_gpu", {"--assign", "threshold", "--weight-threshold", "0.3", "--engine", "physx-gpu"}},
        {"glb_both_draco", {"--output-format", "glb", "--gltf-physics", "both", "--draco", "--bodies", "dynamic"}},
        {"gltf_total_mass", {"--output-format", "gltf", "--total-mass", "80", "--collider-ref", "node"}},
    };
    return sets;
}

// Every .gltf/.glb the cook is judged on: the generated characters and (when present) the whole corpus.
std::vector<std::string> allInputs() {
    std::vector<std::string> inputs;
    for (const fs::path& dir : {testdataDir(), corpusDir()}) {
        if (dir.empty()) continue;
        for (const auto& entry : fs::recursive_directory_iterator(dir)) {
            const fs::path& p = entry.path();
            if (entry.is_regular_file() && (p.extension() == ".gltf" || p.extension() == ".glb"))
                inputs.push_back(p.string());
        }
    }
    std::sort(inputs.begin(), inputs.end());
    return inputs;
}

// Every regular file below `dir`, by relative path, with its bytes.
std::map<std::string, std::string> filesBelow(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(dir))
        if (entry.is_regular_file()) files[fs::relative(entry.path(), dir).string()] = readFile(entry.path());
    return files;
}

// One batch cook of every input into a fresh folder; returns the exit code.
int cookAll(const std::string& binary, const OptionSet& set, const fs::path& out) {
    std::vector<std::string> argv{binary, "cook"};
    const std::vector<std::string> inputs = allInputs();
    argv.insert(argv.end(), inputs.begin(), inputs.end());
    argv.insert(argv.end(), {"-o", (out / "cooked").string() + "/", "-q", "--jobs", "2"});
    for (const std::string& option : set.options)
        argv.push_back(option == "@REPORT@" ? (out / "reports").string() + "/" : option);
    return runProcess(argv).exit_code;
}

class CrossBuild : public ::testing::TestWithParam<OptionSet> {};

TEST_P(CrossBuild, SameBytesAsTheReferenceBuild) {
    const char* reference = std::getenv("PROXYCOOK_REFERENCE_BINARY");
    if (reference == nullptr || *reference == '\0')
        GTEST_SKIP() << "PROXYCOOK_REFERENCE_BINARY not set (tools/test sets it to the Release build's proxycook when "
                        "it runs the Debug tree's suite)";
    ASSERT_TRUE(fs::is_regular_file(reference)) << "PROXYCOOK_REFERENCE_BINARY=" << reference << " is not a file";
    const OptionSet& set = GetParam();
    const fs::path dir = makeTempDir(std::string("cross-build-") + set.name);
    const int reference_exit = cookAll(reference, set, dir / "reference");
    const int this_exit = cookAll(proxycookBinary().string(), set, dir / "this");
    EXPECT_EQ(this_exit, reference_exit);

    const std::map<std::string, std::string> expected = filesBelow(dir / "reference");
    const std::map<std::string, std::string> actual = filesBelow(dir / "this");
    // A batch over the corpus writes dozens of files; an empty folder would make the comparison vacuous.
    EXPECT_GE(expected.size(), 4u);
    for (const auto& [name, bytes] : expected) {
        const auto it = actual.find(name);
        if (it == actual.end()) {
            ADD_FAILURE() << name << ": written by the reference build only";
            continue;
        }
        EXPECT_TRUE(it->second == bytes) << name << ": bytes differ (" << bytes.size() << " vs " << it->second.size()
                                         << " bytes); compare " << (dir / "reference" / name) << " and "
                                         << (dir / "this" / name);
    }
    for (const auto& [name, bytes] : actual)
        if (!expected.count(name)) ADD_FAILURE() << name << ": written by this build only";
}

INSTANTIATE_TEST_SUITE_P(Options, CrossBuild, ::testing::ValuesIn(optionSets()),
                         [](const ::testing::TestParamInfo<OptionSet>& param_info) {
                             return std::string(param_info.param.name);
                         });

}  // namespace
}  // namespace proxycook::test
