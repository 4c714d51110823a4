// Assembles small glTF files inside tests: JSON + one binary buffer, written as .gltf with a data: URI, .gltf with
// an external .bin, or .glb.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/test_env.h"

namespace proxycook::test {

enum class GltfFormat { DataUri, ExternalBin, Glb };

inline constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
                     kFloat = 5126;

inline std::string encodeBase64(const std::string& bytes) {
    static constexpr char kTable[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t v = (uint32_t(uint8_t(bytes[i])) << 16) | (uint32_t(uint8_t(bytes[i + 1])) << 8) |
                           uint32_t(uint8_t(bytes[i + 2]));
        out += {kTable[v >> 18], kTable[(v >> 12) & 63], kTable[(v >> 6) & 63], kTable[v & 63]};
    }
    if (i + 1 == bytes.size()) {
        const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        out += {kTable[v >> 18], kTable[(v >> 12) & 63], '=', '='};
    } else if (i + 2 == bytes.size()) {
        const uint32_t v = (uint32_t(uint8_t(bytes[i])) << 16) | (uint32_t(uint8_t(bytes[i + 1])) << 8);
        out += {kTable[v >> 18], kTable[(v >> 12) & 63], kTable[(v >> 6) & 63], '='};
    }
    return out;
}

template <typename T>
std::string toBytes(const std::vector<T>& values) {
    std::string s(values.size() * sizeof(T), '\0');
    if (!values.empty()) std::memcpy(s.data(), values.data(), s.size());
    return s;
}

struct GltfBuilder {
    nlohmann::json doc = {{"asset", {{"version", "2.0"}}}};
    std::string bin;

    // Appends bytes (4-byte aligned) as a new bufferView; returns its index.
    int addView(const std::string& bytes, int byte_stride = 0) {
        while (bin.size() % 4 != 0)
            bin += '\0';
        nlohmann::json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
        if (byte_stride) view["byteStride"] = byte_stride;
        bin += bytes;
        doc["bufferViews"].push_back(view);
        return int(doc["bufferViews"].size()) - 1;
    }
    int addAccessor(int view, size_t byte_offset, int component_type, const std::string& type, uint64_t count,
                    bool normalized = false) {
        nlohmann::json a = {{"componentType", component_type}, {"type", type}, {"count", count}};
        if (view >= 0) a["bufferView"] = view;
        if (byte_offset) a["byteOffset"] = byte_offset;
        if (normalized) a["normalized"] = true;
        doc["accessors"].push_back(a);
        return int(doc["accessors"].size()) - 1;
    }
    // A tightly packed accessor in its own view.
    template <typename T>
    int addData(const std::vector<T>& values, int component_type, const std::string& type, int components,
                bool normalized = false) {
        const int view = addView(toBytes(values));
        return addAccessor(view, 0, component_type, type, values.size() / size_t(components), normalized);
    }
    int addPositions(const std::vector<float>& xyz) { return addData(xyz, kFloat, "VEC3", 3); }
    int addIndices(const std::vector<uint32_t>& indices) { return addData(indices, kUnsignedInt, "SCALAR", 1); }

    // A mesh with one primitive; returns the mesh index.
    int addMesh(const nlohmann::json& primitive, const std::string& name = "") {
        nlohmann::json mesh = {{"primitives", nlohmann::json::array({primitive})}};
        if (!name.empty()) mesh["name"] = name;
        doc["meshes"].push_back(mesh);
        return int(doc["meshes"].size()) - 1;
    }
    int addNode(const nlohmann::json& node) {
        doc["nodes"].push_back(node);
        return int(doc["nodes"].size()) - 1;
    }

    // Writes `stem`.gltf / .glb (and `stem`.bin for ExternalBin) into dir; returns the glTF's path.
    std::filesystem::path write(const std::filesystem::path& dir, const std::string& stem, GltfFormat format) const {
        nlohmann::json out = doc;
        std::string padded = bin;
        while (padded.size() % 4 != 0)
            padded += '\0';
        if (!bin.empty()) {
            nlohmann::json buffer = {{"byteLength", padded.size()}};
            if (format == GltfFormat::DataUri)
                buffer["uri"] = "data:application/octet-stream;base64," + encodeBase64(padded);
            else if (format == GltfFormat::ExternalBin)
                buffer["uri"] = stem + ".bin";
            out["buffers"] = nlohmann::json::array({buffer});
        }
        if (format == GltfFormat::ExternalBin) writeFile(dir / (stem + ".bin"), padded);
        if (format != GltfFormat::Glb) {
            const auto path = dir / (stem + ".gltf");
            writeFile(path, out.dump());
            return path;
        }
        std::string json_text = out.dump();
        while (json_text.size() % 4 != 0)
            json_text += ' ';
        auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
        std::string glb = "glTF" + u32(2) + u32(0);
        glb += u32(uint32_t(json_text.size())) + u32(0x4E4F534Au) + json_text;
        if (!padded.empty()) glb += u32(uint32_t(padded.size())) + u32(0x004E4942u) + padded;
        const uint32_t total = uint32_t(glb.size());
        std::memcpy(glb.data() + 8, &total, 4);
        const auto path = dir / (stem + ".glb");
        writeFile(path, glb);
        return path;
    }
};

}  // namespace proxycook::test
