// Checks on the raw file that must happen before tinygltf sees it: GLB framing, JSON syntax, required extensions,
// URI safety, and the Draco references that tinygltf's decoder indexes without bounds checks. Internal to io.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/result.h"

namespace proxycook {

struct GlbView {
    bool is_glb = false;
    std::string_view json;  // the JSON text (the whole file for .gltf)
};

// Splits a GLB (magic "glTF", version 2, length, JSON chunk, optional BIN chunk) or passes a .gltf through.
Result<GlbView> splitGlb(const std::string& file, std::string_view bytes);

// Parses the JSON text; syntax errors say so, with nlohmann's line/column.
Result<nlohmann::json> parseGltfJson(const std::string& file, std::string_view text);

// Directories external files may come from (canonical), the input's folder first.
std::vector<std::filesystem::path> resolveAllowedRoots(const std::string& input_path,
                                                       const std::vector<std::string>& allowed_dirs);
// True when `path` (made canonical) lies in one of `roots` or below.
bool isInsideRoots(const std::filesystem::path& path, const std::vector<std::filesystem::path>& roots);

// extensionsRequired (Unsupported), buffer/image URIs (InvalidInput), Draco references (InvalidInput).
Status precheckGltfJson(const std::string& file, const nlohmann::json& root, const std::filesystem::path& base_dir,
                        const std::vector<std::filesystem::path>& roots);

}  // namespace proxycook
