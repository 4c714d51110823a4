// The one glTF builder of the tests and the test-data generators (tools/gen_testdata, tools/gen_bad): a JSON
// document plus one binary buffer, written as .gltf with the buffer as a base64 data: URI, .gltf with an external
// .bin, or .glb (framed by io's joinGlb, the framing proxycook itself writes).
//
// Deterministic: JSON members are written in the order they were first set (nlohmann::ordered_json), the buffer is
// built byte by byte in call order, and values are packed in host byte order, which must be little-endian (the
// generators check it). No test framework in it, so the generators (and fuzz targets) can link it as the tests do.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace proxycook::gltf_builder {

using Json = nlohmann::ordered_json;

// glTF component types, bufferView targets and primitive modes.
inline constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
                     kFloat = 5126;
inline constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
inline constexpr int kModeTriangles = 4, kModeTriangleStrip = 5;

// Appends `value`'s bytes (host order: little-endian, see above).
template <typename T>
void appendValue(std::string& out, T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.append(bytes, sizeof(T));
}

// The bytes of a tightly packed array.
template <typename T>
std::string toBytes(const std::vector<T>& values) {
    std::string s(values.size() * sizeof(T), '\0');
    if (!values.empty()) std::memcpy(s.data(), values.data(), s.size());
    return s;
}

// RFC 4648 base64 with '=' padding (the decoder is io's gltf_container::decodeBase64).
std::string encodeBase64(std::string_view bytes);
// "data:application/octet-stream;base64,..." of `bytes`.
std::string dataUri(std::string_view bytes);

// Appends `bytes` to `bin` after zero padding it to `alignment`, and their bufferView (buffer 0; byteStride when
// `stride` is not 0, target when `target` is not 0) to `views`; returns the view's index. For callers that edit a
// finished document (tools/gen_bad); GltfBuilder::addBufferView is the same on its own document.
int appendBufferView(Json& views, std::string& bin, std::string_view bytes, int target = 0, int stride = 0,
                     int alignment = 4);

enum class GltfFormat { DataUri, ExternalBin, Glb };

struct GltfBuilder {
    // The document being built: set any member (asset, scenes, nodes, ...) directly. add* append to "accessors",
    // "bufferViews", "meshes" and "nodes"; "buffers" is written by document() and should not be set here.
    Json doc = {{"asset", {{"version", "2.0"}}}};
    std::string bin;  // the bytes of buffer 0, unpadded at the end

    // Appends bytes (zero padded before to `alignment`) as a new bufferView of buffer 0; returns its index.
    int addBufferView(std::string_view bytes, int target = 0, int stride = 0, int alignment = 4);
    // Adds an accessor (bufferView left out when `view` < 0, byteOffset when 0, min/max when empty); returns its
    // index.
    int addAccessor(int view, std::size_t byte_offset, int component_type, std::uint64_t count, const std::string& type,
                    bool normalized = false, const std::vector<double>& min = {}, const std::vector<double>& max = {});
    Json& accessor(int index) { return doc["accessors"][static_cast<std::size_t>(index)]; }

    // A tightly packed accessor of `components` values per element in its own view.
    template <typename T>
    int addData(const std::vector<T>& values, int component_type, const std::string& type, int components,
                bool normalized = false) {
        const int view = addBufferView(toBytes(values));
        return addAccessor(view, 0, component_type, values.size() / std::size_t(components), type, normalized);
    }
    int addPositions(const std::vector<float>& xyz) { return addData(xyz, kFloat, "VEC3", 3); }
    int addIndices(const std::vector<std::uint32_t>& indices) { return addData(indices, kUnsignedInt, "SCALAR", 1); }
    // A mesh of one primitive (named when `name` is not empty); returns its index.
    int addMesh(const Json& primitive, const std::string& name = "");
    int addNode(const Json& node);

    // The document to write: doc's members in the order first set, except that "accessors", "bufferViews" and
    // "buffers" come last in that order; buffers holds buffer 0 ({byteLength: bin's size, uri when `uri` is not
    // empty}) unless bin is empty, when there is no "buffers".
    Json document(const std::string& uri) const;
    // document(uri) as text: compact, or `pretty` (one-space indent and a final newline).
    std::string gltfText(const std::string& uri, bool pretty = false) const;
    // A GLB: the compact document without a uri, then bin as the BIN chunk (none when bin is empty).
    std::string glb() const;

    // Writes `stem`.gltf (+ `stem`.bin for ExternalBin) or `stem`.glb into `dir`, JSON compact unless `pretty`;
    // returns the glTF's path. Throws std::runtime_error when a file cannot be written.
    std::filesystem::path write(const std::filesystem::path& dir, const std::string& stem, GltfFormat format,
                                bool pretty = false) const;
};

// Writes `bytes` to `path` (creating its folders), replacing any file there; false when that fails.
bool writeFileBytes(const std::filesystem::path& path, std::string_view bytes);

}  // namespace proxycook::gltf_builder
