// Paths and process helpers shared by the tests.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace proxycook::test {

// ../shared/corpus beside the checkout, or $PROXYCOOK_CORPUS. Empty path when the folder does not exist.
std::filesystem::path corpusDir();
// ../shared/specs beside the checkout (gltf-core-schema/, gltf-physics/schema/), or $PROXYCOOK_SPECS. Empty path
// when the folder does not exist.
std::filesystem::path specsDir();
// The checkout's testdata/ folder.
std::filesystem::path testdataDir();
std::filesystem::path sourceDir();
std::filesystem::path binaryDir();
// The built proxycook executable.
std::filesystem::path proxycookBinary();
// node_modules with gltf-validator and ajv; empty when absent.
std::filesystem::path nodeModulesDir();

// A fresh empty directory under the build tree, unique per call; removed by nobody (the build tree is scratch).
std::filesystem::path makeTempDir(const std::string& label);

struct ProcessResult {
    int exit_code = -1;  // the process's exit status, or 128 + signal number if it was killed
    std::string out;     // stdout
    std::string err;     // stderr
};

// Runs argv[0] with the arguments (no shell), optional stdin text, and collects both streams. The outside judges
// (node <sourceDir>/tools/*.mjs) go through the judge cache when PROXYCOOK_JUDGE_CACHE names a folder, and the
// validators tools/judge-server.mjs serves go to it when PROXYCOOK_JUDGE_SERVER names its socket (test_env.cpp).
ProcessResult runProcess(const std::vector<std::string>& argv, const std::string& stdin_text = {});
// Always spawns argv[0]: neither the judge cache nor the judge server.
ProcessResult spawnProcess(const std::vector<std::string>& argv, const std::string& stdin_text = {});
// Asks the judge server listening on `socket` (tools/judge-server.mjs) to run argv, a served validator
// (node <sourceDir>/tools/validate-{gltf,json,physics}.mjs ARGS...), in the current directory. Nothing when argv is
// not one, the socket cannot be reached, the answer is malformed or refused ("not served"), the judge crashed, or
// argv / the current directory are not UTF-8: the caller then runs the command itself.
std::optional<ProcessResult> askJudgeServer(const std::filesystem::path& socket, const std::vector<std::string>& argv,
                                            const std::string& stdin_text = {});
// Runs the proxycook binary with these arguments.
ProcessResult runProxycook(const std::vector<std::string>& args);
// Runs tools/validate-physics.mjs (the KHR physics and implicit-shape schemas, by ajv) on a .gltf/.glb. Returns
// nothing when the specs folder is absent, after printing once that those checks are skipped; the caller's other
// checks still run.
std::optional<ProcessResult> runPhysicsSchemaCheck(const std::filesystem::path& file);

// True in the ASan + UBSan tree (PROXYCOOK_SANITIZE). The heaviest corpus and property tests run every case in the
// Release tree and a fixed, evenly spread subset here (thinnedInSanitizerBuild), where the same binary code is
// 5-10x slower: the sanitizer pass is for memory errors and UB on real inputs, the Release pass for the whole matrix.
bool sanitizerBuild();
// Every `keep_every`-th element (from the first) in the sanitizer tree; all of `items` otherwise.
template <typename T>
std::vector<T> thinnedInSanitizerBuild(const std::vector<T>& items, size_t keep_every) {
    if (!sanitizerBuild() || keep_every <= 1) return items;
    std::vector<T> kept;
    for (size_t i = 0; i < items.size(); i += keep_every)
        kept.push_back(items[i]);
    return kept;
}

std::string readFile(const std::filesystem::path& path);
void writeFile(const std::filesystem::path& path, const std::string& bytes);

}  // namespace proxycook::test

// Skips the current test with a clear message when the specs folder is absent.
#define PROXYCOOK_REQUIRE_SPECS()                                                                   \
    do {                                                                                            \
        if (::proxycook::test::specsDir().empty())                                                  \
            GTEST_SKIP() << "specs folder not found (set PROXYCOOK_SPECS or the CMake cache entry " \
                            "PROXYCOOK_SPECS_DIR); skipping schema test";                           \
    } while (0)

// Skips the current test with a clear message when the corpus is absent.
#define PROXYCOOK_REQUIRE_CORPUS()                                                                    \
    do {                                                                                              \
        if (::proxycook::test::corpusDir().empty())                                                   \
            GTEST_SKIP() << "corpus folder not found (set PROXYCOOK_CORPUS or the CMake cache entry " \
                            "PROXYCOOK_CORPUS_DIR); skipping corpus test";                            \
    } while (0)
