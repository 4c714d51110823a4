// GLB container, data: URIs and URI rebasing (see gltf_container.h).
#include "export/gltf_container.h"

#include <cstdint>

namespace proxycook::gltf_detail {

namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;   // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

uint32_t readU32(std::string_view bytes, size_t offset) {
    uint32_t v = 0;
    for (int i = 3; i >= 0; --i)
        v = (v << 8) | static_cast<uint8_t>(bytes[offset + static_cast<size_t>(i)]);
    return v;
}

void appendU32(std::string& out, uint32_t v) {
    for (int i = 0; i < 4; ++i)
        out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

int base64Value(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+' || c == '-') return 62;
    if (c == '/' || c == '_') return 63;
    return -1;
}

int hexValue(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

}  // namespace

Result<GltfContainer> splitGltfContainer(std::string_view bytes, const std::string& file) {
    GltfContainer out;
    if (bytes.size() < 4 || readU32(bytes, 0) != kGlbMagic) {
        out.json = std::string(bytes);
        return out;
    }
    auto bad = [&](const std::string& what) {
        return makeError(ErrorKind::InvalidInput, file, "GLB", what, "bad-glb");
    };
    out.glb = true;
    if (bytes.size() < 20) return bad("file too short for a GLB header and JSON chunk");
    if (readU32(bytes, 4) != 2) return bad("GLB version " + std::to_string(readU32(bytes, 4)) + " is not 2");
    const uint64_t total = readU32(bytes, 8);
    if (total > bytes.size()) return bad("header length " + std::to_string(total) + " exceeds the file size");
    size_t offset = 12;
    bool have_json = false;
    while (offset + 8 <= total) {
        const uint64_t length = readU32(bytes, offset);
        const uint32_t type = readU32(bytes, offset + 4);
        if (offset + 8 + length > total) return bad("chunk at byte " + std::to_string(offset) + " overruns the file");
        std::string_view body = bytes.substr(offset + 8, length);
        if (!have_json) {
            if (type != kChunkJson) return bad("the first chunk is not JSON");
            out.json = std::string(body);
            have_json = true;
        } else if (type == kChunkBin && !out.bin) {
            out.bin = std::string(body);
        }  // other chunk types are ignored, as the GLB spec says
        offset += 8 + length;
    }
    if (!have_json) return bad("no JSON chunk");
    return out;
}

std::string joinGlb(std::string_view json, const std::optional<std::string>& bin) {
    std::string json_chunk(json);
    while (json_chunk.size() % 4 != 0)
        json_chunk.push_back(' ');
    std::string bin_chunk;
    if (bin) {
        bin_chunk = *bin;
        while (bin_chunk.size() % 4 != 0)
            bin_chunk.push_back('\0');
    }
    const size_t total = 12 + 8 + json_chunk.size() + (bin ? 8 + bin_chunk.size() : 0);
    std::string out;
    out.reserve(total);
    appendU32(out, kGlbMagic);
    appendU32(out, 2);
    appendU32(out, static_cast<uint32_t>(total));
    appendU32(out, static_cast<uint32_t>(json_chunk.size()));
    appendU32(out, kChunkJson);
    out += json_chunk;
    if (bin) {
        appendU32(out, static_cast<uint32_t>(bin_chunk.size()));
        appendU32(out, kChunkBin);
        out += bin_chunk;
    }
    return out;
}

bool isDataUri(std::string_view uri) { return uri.size() >= 5 && uri.substr(0, 5) == "data:"; }

bool decodeDataUri(std::string_view uri, std::string& bytes) {
    if (!isDataUri(uri)) return false;
    const size_t comma = uri.find(',');
    if (comma == std::string_view::npos) return false;
    std::string_view header = uri.substr(5, comma - 5);
    std::string_view data = uri.substr(comma + 1);
    bytes.clear();
    const bool base64 = header.size() >= 7 && header.substr(header.size() - 7) == ";base64";
    if (!base64) {
        for (size_t i = 0; i < data.size(); ++i) {
            if (data[i] == '%') {
                if (i + 2 >= data.size()) return false;
                const int hi = hexValue(data[i + 1]), lo = hexValue(data[i + 2]);
                if (hi < 0 || lo < 0) return false;
                bytes.push_back(static_cast<char>(hi * 16 + lo));
                i += 2;
            } else {
                bytes.push_back(data[i]);
            }
        }
        return true;
    }
    uint32_t accumulator = 0;
    int bits = 0;
    for (char c : data) {
        if (c == '=') break;
        const int v = base64Value(c);
        if (v < 0) return false;
        accumulator = (accumulator << 6) | static_cast<uint32_t>(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            bytes.push_back(static_cast<char>((accumulator >> bits) & 0xFF));
        }
    }
    return true;
}

bool isRelativeUri(std::string_view uri) {
    if (uri.empty() || uri[0] == '/' || uri[0] == '\\') return false;
    // A scheme is ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":" before any '/', '?' or '#'.
    for (char c : uri) {
        if (c == ':') return false;
        if (c == '/' || c == '?' || c == '#') break;
    }
    return true;
}

bool uriToPath(std::string_view uri, std::filesystem::path& path) {
    std::string decoded;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '?' || uri[i] == '#') break;
        if (uri[i] == '%') {
            if (i + 2 >= uri.size()) return false;
            const int hi = hexValue(uri[i + 1]), lo = hexValue(uri[i + 2]);
            if (hi < 0 || lo < 0) return false;
            decoded.push_back(static_cast<char>(hi * 16 + lo));
            i += 2;
        } else {
            decoded.push_back(uri[i]);
        }
    }
    path = std::filesystem::path(decoded);
    return true;
}

std::string pathToUri(const std::filesystem::path& path) {
    static constexpr char kHex[] = "0123456789ABCDEF";
    std::string out;
    for (char raw : path.generic_string()) {
        const auto c = static_cast<unsigned char>(raw);
        const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
                          c == '.' || c == '_' || c == '~' || c == '/';
        if (keep) {
            out.push_back(static_cast<char>(c));
        } else {
            out.push_back('%');
            out.push_back(kHex[c >> 4]);
            out.push_back(kHex[c & 15]);
        }
    }
    return out;
}

std::string rebaseUri(const std::string& uri, const std::filesystem::path& from_folder,
                      const std::filesystem::path& to_folder) {
    if (!isRelativeUri(uri)) return uri;
    std::filesystem::path relative;
    if (!uriToPath(uri, relative)) return uri;
    std::error_code ec;
    const std::filesystem::path from = std::filesystem::absolute(from_folder, ec).lexically_normal();
    if (ec) return uri;
    const std::filesystem::path to = std::filesystem::absolute(to_folder, ec).lexically_normal();
    if (ec) return uri;
    if (from == to) return uri;
    const std::filesystem::path target = (from / relative).lexically_normal();
    const std::filesystem::path rebased = target.lexically_relative(to);
    if (rebased.empty()) return uri;
    return pathToUri(rebased);
}

}  // namespace proxycook::gltf_detail
