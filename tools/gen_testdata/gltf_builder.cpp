#include "gltf_builder.h"

#include <algorithm>

namespace proxycook::gen {

int GltfBuilder::addBufferView(const std::vector<std::uint8_t>& bytes, int target, int stride, int alignment) {
    while (buffer_.size() % static_cast<std::size_t>(alignment) != 0)
        buffer_.push_back(0);
    Json view;
    view["buffer"] = 0;
    view["byteOffset"] = buffer_.size();
    view["byteLength"] = bytes.size();
    if (stride != 0) view["byteStride"] = stride;
    if (target != 0) view["target"] = target;
    buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
    buffer_views_.push_back(view);
    return static_cast<int>(buffer_views_.size()) - 1;
}

int GltfBuilder::addAccessor(int buffer_view, int byte_offset, int component_type, int count, const std::string& type,
                             bool normalized, const std::vector<double>& min, const std::vector<double>& max) {
    Json a;
    if (buffer_view >= 0) a["bufferView"] = buffer_view;
    if (byte_offset != 0) a["byteOffset"] = byte_offset;
    a["componentType"] = component_type;
    if (normalized) a["normalized"] = true;
    a["count"] = count;
    a["type"] = type;
    if (!min.empty()) a["min"] = min;
    if (!max.empty()) a["max"] = max;
    accessors_.push_back(a);
    return static_cast<int>(accessors_.size()) - 1;
}

Json GltfBuilder::document(const std::string& uri) const {
    Json doc;
    doc["asset"] = {{"version", "2.0"}, {"generator", "proxycook_gen_testdata"}};
    doc["scene"] = 0;
    doc["scenes"] = Json::array({Json{{"nodes", scene_nodes}}});
    doc["nodes"] = nodes;
    doc["meshes"] = meshes;
    if (!skins.empty()) doc["skins"] = skins;
    doc["accessors"] = accessors_;
    doc["bufferViews"] = buffer_views_;
    Json buffer;
    buffer["byteLength"] = buffer_.size();
    if (!uri.empty()) buffer["uri"] = uri;
    doc["buffers"] = Json::array({buffer});
    return doc;
}

std::string GltfBuilder::toGltfText(const std::string& bin_uri) const { return document(bin_uri).dump(1) + "\n"; }

std::string GltfBuilder::toEmbeddedGltfText() const {
    return document("data:application/octet-stream;base64," + encodeBase64(buffer_)).dump(1) + "\n";
}

std::string GltfBuilder::toGlb() const {
    // GLB: 12-byte header, JSON chunk padded with spaces, BIN chunk padded with zeros (both to 4 bytes).
    std::string json = document("").dump();
    while (json.size() % 4 != 0)
        json.push_back(' ');
    std::vector<std::uint8_t> bin = buffer_;
    while (bin.size() % 4 != 0)
        bin.push_back(0);
    const std::uint32_t total = static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size());
    std::vector<std::uint8_t> out;
    appendValue<std::uint32_t>(out, 0x46546C67u);  // "glTF"
    appendValue<std::uint32_t>(out, 2);
    appendValue<std::uint32_t>(out, total);
    appendValue<std::uint32_t>(out, static_cast<std::uint32_t>(json.size()));
    appendValue<std::uint32_t>(out, 0x4E4F534Au);  // "JSON"
    out.insert(out.end(), json.begin(), json.end());
    appendValue<std::uint32_t>(out, static_cast<std::uint32_t>(bin.size()));
    appendValue<std::uint32_t>(out, 0x004E4942u);  // "BIN\0"
    out.insert(out.end(), bin.begin(), bin.end());
    return std::string(out.begin(), out.end());
}

std::string encodeBase64(const std::vector<std::uint8_t>& bytes) {
    static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
        std::uint32_t v = static_cast<std::uint32_t>(bytes[i]) << 16;
        if (n > 1) v |= static_cast<std::uint32_t>(bytes[i + 1]) << 8;
        if (n > 2) v |= bytes[i + 2];
        out.push_back(kAlphabet[(v >> 18) & 63]);
        out.push_back(kAlphabet[(v >> 12) & 63]);
        out.push_back(n > 1 ? kAlphabet[(v >> 6) & 63] : '=');
        out.push_back(n > 2 ? kAlphabet[v & 63] : '=');
    }
    return out;
}

}  // namespace proxycook::gen
