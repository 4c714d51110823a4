#include "gltf_builder/gltf_builder.h"

#include <algorithm>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "io/gltf_container.h"

namespace proxycook::gltf_builder {

std::string encodeBase64(std::string_view bytes) {
    static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
        std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
        if (n > 1) v |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
        if (n > 2) v |= std::uint32_t(std::uint8_t(bytes[i + 2]));
        out.push_back(kAlphabet[(v >> 18) & 63]);
        out.push_back(kAlphabet[(v >> 12) & 63]);
        out.push_back(n > 1 ? kAlphabet[(v >> 6) & 63] : '=');
        out.push_back(n > 2 ? kAlphabet[v & 63] : '=');
    }
    return out;
}

std::string dataUri(std::string_view bytes) { return "data:application/octet-stream;base64," + encodeBase64(bytes); }

int appendBufferView(Json& views, std::string& bin, std::string_view bytes, int target, int stride, int alignment) {
    while (bin.size() % static_cast<std::size_t>(alignment) != 0)
        bin.push_back('\0');
    Json view;
    view["buffer"] = 0;
    view["byteOffset"] = bin.size();
    view["byteLength"] = bytes.size();
    if (stride != 0) view["byteStride"] = stride;
    if (target != 0) view["target"] = target;
    bin.append(bytes);
    views.push_back(view);
    return static_cast<int>(views.size()) - 1;
}

int GltfBuilder::addBufferView(std::string_view bytes, int target, int stride, int alignment) {
    return appendBufferView(doc["bufferViews"], bin, bytes, target, stride, alignment);
}

int GltfBuilder::addAccessor(int view, std::size_t byte_offset, int component_type, std::uint64_t count,
                             const std::string& type, bool normalized, const std::vector<double>& min,
                             const std::vector<double>& max) {
    Json a;
    if (view >= 0) a["bufferView"] = view;
    if (byte_offset != 0) a["byteOffset"] = byte_offset;
    a["componentType"] = component_type;
    if (normalized) a["normalized"] = true;
    a["count"] = count;
    a["type"] = type;
    if (!min.empty()) a["min"] = min;
    if (!max.empty()) a["max"] = max;
    Json& accessors = doc["accessors"];
    accessors.push_back(a);
    return static_cast<int>(accessors.size()) - 1;
}

int GltfBuilder::addMesh(const Json& primitive, const std::string& name) {
    Json mesh = {{"primitives", Json::array({primitive})}};
    if (!name.empty()) mesh["name"] = name;
    Json& meshes = doc["meshes"];
    meshes.push_back(mesh);
    return static_cast<int>(meshes.size()) - 1;
}

int GltfBuilder::addNode(const Json& node) {
    Json& nodes = doc["nodes"];
    nodes.push_back(node);
    return static_cast<int>(nodes.size()) - 1;
}

Json GltfBuilder::document(const std::string& uri) const {
    Json out = Json::object();
    for (const auto& [key, value] : doc.items())
        if (key != "accessors" && key != "bufferViews" && key != "buffers") out[key] = value;
    for (const char* key : {"accessors", "bufferViews"})
        if (doc.contains(key)) out[key] = doc[key];
    if (!bin.empty()) {
        Json buffer;
        buffer["byteLength"] = bin.size();
        if (!uri.empty()) buffer["uri"] = uri;
        out["buffers"] = Json::array({buffer});
    }
    return out;
}

std::string GltfBuilder::gltfText(const std::string& uri, bool pretty) const {
    return pretty ? document(uri).dump(1) + "\n" : document(uri).dump();
}

std::string GltfBuilder::glb() const {
    return gltf_container::joinGlb(gltfText(""), bin.empty() ? std::nullopt : std::optional<std::string>(bin));
}

std::filesystem::path GltfBuilder::write(const std::filesystem::path& dir, const std::string& stem, GltfFormat format,
                                         bool pretty) const {
    const std::filesystem::path path = dir / (stem + (format == GltfFormat::Glb ? ".glb" : ".gltf"));
    std::string bytes;
    switch (format) {
        case GltfFormat::DataUri:
            bytes = gltfText(dataUri(bin), pretty);
            break;
        case GltfFormat::ExternalBin:
            if (!writeFileBytes(dir / (stem + ".bin"), bin))
                throw std::runtime_error("cannot write " + (dir / (stem + ".bin")).string());
            bytes = gltfText(stem + ".bin", pretty);
            break;
        case GltfFormat::Glb:
            bytes = glb();
            break;
    }
    if (!writeFileBytes(path, bytes)) throw std::runtime_error("cannot write " + path.string());
    return path;
}

bool writeFileBytes(const std::filesystem::path& path, std::string_view bytes) {
    std::error_code ec;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    return static_cast<bool>(out);
}

}  // namespace proxycook::gltf_builder
