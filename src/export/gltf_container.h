// Private to src/export: GLB container split/join, data: URIs and relative-URI rebasing for the glTF writer and
// reader. Not a stage interface.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "common/result.h"

namespace proxycook::gltf_detail {

// The extensions the writer adds (and an earlier cook's removal looks for).
inline constexpr const char* kKhrPhysics = "KHR_physics_rigid_bodies";
inline constexpr const char* kOmiBody = "OMI_physics_body";
inline constexpr const char* kOmiShape = "OMI_physics_shape";
inline constexpr const char* kNodeVisibility = "KHR_node_visibility";
inline constexpr const char* kDraco = "KHR_draco_mesh_compression";

struct GltfContainer {
    bool glb = false;
    std::string json;                // the JSON text (GLB: the JSON chunk, trailing padding included)
    std::optional<std::string> bin;  // the GLB BIN chunk, when present (its padding included, as the spec allows)
};

// Detects GLB by its magic "glTF"; anything else is taken as JSON text. Errors: InvalidInput for a truncated or
// inconsistent GLB header/chunk table.
Result<GltfContainer> splitGltfContainer(std::string_view bytes, const std::string& file);

// A GLB 2.0 file: the JSON chunk padded with spaces to 4 bytes, then the BIN chunk (when `bin` is given) padded
// with zeros to 4 bytes.
std::string joinGlb(std::string_view json, const std::optional<std::string>& bin);

// "data:[<mediatype>][;base64],<data>" -> bytes. Returns false when `uri` is not a data URI or malformed.
bool decodeDataUri(std::string_view uri, std::string& bytes);
bool isDataUri(std::string_view uri);
// A relative reference (no scheme, not starting with '/', not a network path): resolved against a folder.
bool isRelativeUri(std::string_view uri);
// Percent-decoding (%XX) of a relative URI to a path; false on a malformed escape.
bool uriToPath(std::string_view uri, std::filesystem::path& path);
// A relative path written as a URI: '/' separators, everything outside RFC 3986 unreserved and "/" escaped.
std::string pathToUri(const std::filesystem::path& path);
// The URI that names, from `to_folder`, the file `uri` names from `from_folder`; `uri` itself when both folders
// are the same place (so unchanged outputs keep their exact strings) or when `uri` is not relative.
std::string rebaseUri(const std::string& uri, const std::filesystem::path& from_folder,
                      const std::filesystem::path& to_folder);

}  // namespace proxycook::gltf_detail
