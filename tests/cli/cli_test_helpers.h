// Small helpers shared by several test files of test_cli (each had its own copy).
#pragma once

#include <filesystem>
#include <string>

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

// The Khronos validator's error count for a .gltf/.glb, or -1 when it gave no report.
inline int validatorErrors(const std::filesystem::path& file) {
    ProcessResult r = runProcess({"node", (sourceDir() / "tools/validate-gltf.mjs").string(), file.string()});
    const nlohmann::json report = nlohmann::json::parse(r.out, nullptr, false);
    if (report.is_discarded() || !report.contains("numErrors")) return -1;
    return report["numErrors"].get<int>();
}

}  // namespace proxycook::test
