// Small helpers shared by several test files of test_cli (each had its own copy).
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/test_env.h"

namespace proxycook::test {

inline bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

// node and the npm judges (tools/setup) are there.
inline bool haveNodeTools() { return !nodeModulesDir().empty() && runProcess({"node", "--version"}).exit_code == 0; }

// ... and jolt-physics among them.
inline bool haveJolt() {
    return haveNodeTools() && std::filesystem::exists(nodeModulesDir() / "jolt-physics" / "package.json");
}

// Every .gltf/.glb under the corpus whose JSON names a skin, in path order (a byte search: the JSON chunk of a .glb
// and a .gltf both hold the key; a false positive would only add a model, which must then cook too). Not through
// `proxycook inspect`: that is a process per corpus file, about 13 s in the sanitizer tree for each test that lists
// them.
inline std::vector<std::filesystem::path> skinnedCorpusModels() {
    std::vector<std::filesystem::path> models;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(corpusDir())) {
        const std::filesystem::path& p = entry.path();
        if (p.extension() != ".gltf" && p.extension() != ".glb") continue;
        if (readFile(p).find("\"skins\"") != std::string::npos) models.push_back(p);
    }
    std::sort(models.begin(), models.end());
    return models;
}

// The Khronos validator's error count for a .gltf/.glb, or -1 when it gave no report.
inline int validatorErrors(const std::filesystem::path& file) {
    ProcessResult r = runProcess({"node", (sourceDir() / "tools/validate-gltf.mjs").string(), file.string()});
    const nlohmann::json report = nlohmann::json::parse(r.out, nullptr, false);
    if (report.is_discarded() || !report.contains("numErrors")) return -1;
    return report["numErrors"].get<int>();
}

}  // namespace proxycook::test
