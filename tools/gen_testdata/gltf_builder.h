// A tiny glTF 2.0 writer for the test-data generator: one binary buffer, bufferViews, accessors, and output as
// .gltf + external .bin, .glb, or .gltf with the buffer embedded as a base64 data: URI. Deterministic: JSON keys are
// written in insertion order (nlohmann::ordered_json) and the buffer is built byte by byte in call order.
#pragma once

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace proxycook::gen {

using Json = nlohmann::ordered_json;

// glTF component types and buffer-view targets.
constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
              kFloat = 5126;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kModeTriangles = 4, kModeTriangleStrip = 5;

class GltfBuilder {
public:
    // Appends bytes to the buffer after zero padding to `alignment`; returns the new bufferView's index.
    // `stride` 0 leaves byteStride out; `target` 0 leaves target out.
    int addBufferView(const std::vector<std::uint8_t>& bytes, int target, int stride = 0, int alignment = 4);

    // Adds an accessor and returns its index. `min`/`max` are written when not empty.
    int addAccessor(int buffer_view, int byte_offset, int component_type, int count, const std::string& type,
                    bool normalized = false, const std::vector<double>& min = {}, const std::vector<double>& max = {});

    // The accessor JSON, for adding "sparse" and similar after addAccessor.
    Json& accessor(int index) { return accessors_[static_cast<std::size_t>(index)]; }

    Json nodes = Json::array();
    Json meshes = Json::array();
    Json skins = Json::array();
    Json scene_nodes = Json::array();

    // The document with buffer 0 pointing at `uri` (empty: no uri, for GLB).
    Json document(const std::string& uri) const;
    const std::vector<std::uint8_t>& buffer() const { return buffer_; }

    std::string toGltfText(const std::string& bin_uri) const;  // JSON text; the .bin is buffer()
    std::string toEmbeddedGltfText() const;                    // buffer as a base64 data: URI
    std::string toGlb() const;

private:
    std::vector<std::uint8_t> buffer_;
    Json buffer_views_ = Json::array();
    Json accessors_ = Json::array();
};

// Little-endian byte packing (the generator only runs on little-endian hosts, checked in main).
template <typename T>
void appendValue(std::vector<std::uint8_t>& out, T value) {
    std::uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.insert(out.end(), bytes, bytes + sizeof(T));
}

// RFC 4648 base64 with '=' padding.
std::string encodeBase64(const std::vector<std::uint8_t>& bytes);

}  // namespace proxycook::gen
