#include "io/gltf_precheck.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>

#include <draco/compression/decode.h>

namespace proxycook {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

uint32_t readU32(std::string_view bytes, size_t offset) {
    uint32_t v = 0;
    std::memcpy(&v, bytes.data() + offset, 4);  // GLB is little-endian, as is every platform we build for
    return v;
}

std::string describeIndex(const char* kind, size_t index, const json& object) {
    std::string s = std::string(kind) + " " + std::to_string(index);
    if (object.is_object()) {
        auto it = object.find("name");
        if (it != object.end() && it->is_string() && !it->get<std::string>().empty())
            s += " '" + it->get<std::string>() + "'";
    }
    return s;
}

// Percent-decoding as tinygltf does before opening a file, so "%2e%2e/" cannot slip past the check.
std::string percentDecode(const std::string& s) {
    auto hex = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return -1;
    };
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
            out += char(hex(s[i + 1]) * 16 + hex(s[i + 2]));
            i += 2;
        } else if (s[i] == '+') {
            out += ' ';  // tinygltf's urldecode treats '+' as a space too
        } else {
            out += s[i];
        }
    }
    return out;
}

// RFC 3986 scheme: ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":". Returns it, or empty when there is none.
std::string uriScheme(const std::string& uri) {
    for (size_t i = 0; i < uri.size(); ++i) {
        const char c = uri[i];
        const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
        if (c == ':') return i > 0 ? uri.substr(0, i) : std::string();
        if (!(alpha || (i > 0 && ((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.')))) break;
    }
    return {};
}

bool isUnsignedInteger(const json& v) {
    return v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0);
}

Status checkUri(const std::string& file, const std::string& where, const std::string& uri, const fs::path& base_dir,
                const std::vector<fs::path>& roots) {
    auto fail = [&](const std::string& what) {
        return makeError(ErrorKind::InvalidInput, file, where, "uri '" + uri + "' " + what, "unsafe-uri");
    };
    const std::string scheme = uriScheme(uri);
    if (scheme == "data") return Ok{};
    if (!scheme.empty())
        return fail("uses the scheme '" + scheme + ":'; only data: URIs and relative paths are allowed");
    const std::string decoded = percentDecode(uri);
    if (decoded.empty()) return Ok{};
    if (decoded[0] == '/' || decoded[0] == '\\' || fs::path(decoded).is_absolute())
        return fail("is an absolute path; only paths relative to the input's folder are allowed");
    if (decoded.find('\0') != std::string::npos) return fail("contains a NUL character");
    if (!isInsideRoots(base_dir / decoded, roots))
        return fail("resolves outside the input's folder and the allowed directories");
    return Ok{};
}

bool isValidComponentType(const json& v) {
    if (!v.is_number_integer()) return false;
    const int64_t t = v.get<int64_t>();
    return t == 5120 || t == 5121 || t == 5122 || t == 5123 || t == 5125 || t == 5126;
}

// RFC 4648 base64 (the payload of a data: URI), whitespace-free; false on a bad character.
bool decodeBase64(std::string_view text, std::vector<unsigned char>& out) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+' || c == '-') return 62;
        if (c == '/' || c == '_') return 63;
        return -1;
    };
    out.clear();
    uint32_t acc = 0;
    int bits = 0;
    for (char c : text) {
        if (c == '=') break;
        const int v = value(c);
        if (v < 0) return false;
        acc = (acc << 6) | uint32_t(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(uint8_t(acc >> bits));
        }
    }
    return true;
}

// The bytes of buffer `index` as tinygltf will see them: GLB BIN chunk, data: URI or confined external file.
Status bufferBytes(const std::string& file, const json& root, const GlbView& glb, size_t index,
                   const fs::path& base_dir, ConfinedFiles& files, std::vector<unsigned char>& out) {
    const json& buffer = root["buffers"][index];
    const std::string where = describeIndex("buffer", index, buffer);
    if (!buffer.contains("uri") || !buffer["uri"].is_string()) {
        if (!glb.is_glb || glb.rest.size() < 8)
            return makeError(ErrorKind::InvalidInput, file, where, "has no uri and there is no GLB BIN chunk");
        uint32_t length = 0;
        std::memcpy(&length, glb.rest.data(), 4);
        out.assign(glb.rest.begin() + 8, glb.rest.begin() + 8 + std::min<size_t>(length, glb.rest.size() - 8));
        return Ok{};
    }
    const std::string uri = buffer["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) {
        const size_t comma = uri.find(',');
        if (comma == std::string::npos || uri.rfind(";base64", comma) == std::string::npos ||
            !decodeBase64(std::string_view(uri).substr(comma + 1), out))
            return makeError(ErrorKind::InvalidInput, file, where, "data: URI is not valid base64");
        return Ok{};
    }
    std::string err;
    if (!files.read((base_dir / percentDecode(uri)).string(), out, err))
        return makeError(ErrorKind::InvalidInput, file, where, "cannot read uri '" + uri + "': " + err);
    return Ok{};
}

// tinygltf's Draco decoder (ParseDracoExtension) indexes bufferViews, buffers and accessors from these fields
// without bounds checks and sizes buffers from the accessors' componentType: validate all of them first.
Status checkDracoPrimitive(const std::string& file, const std::string& where, const json& root, const json& primitive,
                           const json& draco, const GlbView& glb, const fs::path& base_dir, ConfinedFiles& files) {
    auto fail = [&](const std::string& what) {
        return makeError(ErrorKind::InvalidInput, file, where, "KHR_draco_mesh_compression: " + what);
    };
    const json empty = json::array();
    const json& views = root.contains("bufferViews") ? root["bufferViews"] : empty;
    const json& buffers = root.contains("buffers") ? root["buffers"] : empty;
    const json& accessors = root.contains("accessors") ? root["accessors"] : empty;
    if (!views.is_array() || !buffers.is_array() || !accessors.is_array())
        return fail("bufferViews, buffers and accessors must be arrays");
    if (!draco.is_object()) return fail("the extension is not an object");
    auto view_it = draco.find("bufferView");
    if (view_it == draco.end() || !isUnsignedInteger(*view_it) || view_it->get<uint64_t>() >= views.size())
        return fail("bufferView is missing or not one of the file's " + std::to_string(views.size()));
    const json& view = views[view_it->get<size_t>()];
    if (!view.is_object() || !view.contains("buffer") || !isUnsignedInteger(view["buffer"]) ||
        view["buffer"].get<uint64_t>() >= buffers.size())
        return fail("bufferView " + std::to_string(view_it->get<size_t>()) + " names no valid buffer");
    const json& buffer = buffers[view["buffer"].get<size_t>()];
    const uint64_t offset =
        view.contains("byteOffset") && isUnsignedInteger(view["byteOffset"]) ? view["byteOffset"].get<uint64_t>() : 0;
    const uint64_t length =
        view.contains("byteLength") && isUnsignedInteger(view["byteLength"]) ? view["byteLength"].get<uint64_t>() : 0;
    const uint64_t buffer_length =
        buffer.is_object() && buffer.contains("byteLength") && isUnsignedInteger(buffer["byteLength"])
            ? buffer["byteLength"].get<uint64_t>()
            : 0;
    if (offset > buffer_length || length > buffer_length - offset)
        return fail("bufferView " + std::to_string(view_it->get<size_t>()) + " (byteOffset " + std::to_string(offset) +
                    ", byteLength " + std::to_string(length) + ") runs past the end of its buffer (" +
                    std::to_string(buffer_length) + " bytes)");
    auto accessorOk = [&](const json& index) {
        return isUnsignedInteger(index) && index.get<uint64_t>() < accessors.size() &&
               accessors[index.get<size_t>()].is_object() &&
               isValidComponentType(accessors[index.get<size_t>()].value("componentType", json()));
    };
    if (primitive.contains("indices") && !accessorOk(primitive["indices"]))
        return fail("indices accessor is not a valid accessor with a glTF component type");
    auto attrs_it = draco.find("attributes");
    if (attrs_it == draco.end() || !attrs_it->is_object()) return fail("attributes is missing");
    const json& attributes = primitive.contains("attributes") ? primitive["attributes"] : json::object();
    for (const auto& [name, id] : attrs_it->items()) {
        if (!id.is_number_integer()) return fail("attribute " + name + " has a non-integer Draco id");
        if (!attributes.is_object() || !attributes.contains(name) || !accessorOk(attributes[name]))
            return fail("attribute " + name + " has no valid accessor in the primitive's attributes");
    }

    // Decode the stream once: it must decode, and name every attribute id the extension lists.
    std::vector<unsigned char> bytes;
    if (auto s = bufferBytes(file, root, glb, view["buffer"].get<size_t>(), base_dir, files, bytes); !s) return s;
    if (offset > bytes.size() || length > bytes.size() - offset)
        return fail("bufferView " + std::to_string(view_it->get<size_t>()) + " runs past the end of its buffer's " +
                    std::to_string(bytes.size()) + " bytes of data");
    draco::DecoderBuffer stream;
    stream.Init(reinterpret_cast<const char*>(bytes.data() + offset), size_t(length));
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&stream);
    if (!decoded.ok())
        return fail("the Draco data of bufferView " + std::to_string(view_it->get<size_t>()) +
                    " could not be decoded: " + decoded.status().error_msg_string());
    const std::unique_ptr<draco::Mesh>& mesh = decoded.value();
    for (const auto& [name, id] : attrs_it->items()) {
        const int64_t unique_id = id.get<int64_t>();
        const draco::PointAttribute* attribute = unique_id < 0 || unique_id > int64_t(UINT32_MAX)
                                                     ? nullptr
                                                     : mesh->GetAttributeByUniqueId(uint32_t(unique_id));
        if (attribute == nullptr)
            return fail("attribute " + name + " names Draco attribute id " + std::to_string(unique_id) +
                        ", which the stream does not have");
        if (attribute->num_components() < 1 || attribute->num_components() > 4)
            return fail("attribute " + name + " has " + std::to_string(attribute->num_components()) +
                        " components in the Draco stream (1 to 4 are supported)");
    }
    return Ok{};
}

bool isSupportedRequiredExtension(const std::string& name) {
    return name == "KHR_draco_mesh_compression" || name == "KHR_mesh_quantization" || name == "KHR_texture_transform" ||
           name.rfind("KHR_materials_", 0) == 0;
}

}  // namespace

Result<GlbView> splitGlb(const std::string& file, std::string_view bytes) {
    GlbView out;
    if (bytes.size() < 4 || bytes.substr(0, 4) != "glTF") {
        out.json = bytes;
        return out;
    }
    auto fail = [&](const std::string& what) { return makeError(ErrorKind::InvalidInput, file, "GLB", what); };
    out.is_glb = true;
    if (bytes.size() < 20)
        return fail("truncated: " + std::to_string(bytes.size()) +
                    " bytes, the header and the JSON chunk header need 20");
    const uint32_t version = readU32(bytes, 4);
    if (version != 2)
        return makeError(ErrorKind::Unsupported, file, "GLB",
                         "container version " + std::to_string(version) + " (only glTF 2.0 GLB, version 2)");
    const uint64_t length = readU32(bytes, 8);
    if (length > bytes.size())
        return fail("truncated: the header says " + std::to_string(length) + " bytes, the file has " +
                    std::to_string(bytes.size()));
    if (length < 20) return fail("the header's length " + std::to_string(length) + " is below the minimum 20");
    const uint64_t json_length = readU32(bytes, 12);
    if (readU32(bytes, 16) != 0x4E4F534Au) return fail("the first chunk is not of type JSON");
    if (20 + json_length > length)
        return fail("truncated: the JSON chunk of " + std::to_string(json_length) + " bytes runs past the end (" +
                    std::to_string(length) + " bytes)");
    const uint64_t rest = length - 20 - json_length;
    if (rest >= 8) {
        const uint64_t bin_length = readU32(bytes, size_t(20 + json_length));
        if (bin_length > rest - 8)
            return fail("truncated: the chunk after JSON declares " + std::to_string(bin_length) + " bytes, only " +
                        std::to_string(rest - 8) + " follow");
    } else if (rest != 0) {
        return fail("truncated: " + std::to_string(rest) + " stray bytes after the JSON chunk");
    }
    out.json = bytes.substr(20, size_t(json_length));
    out.rest = bytes.substr(size_t(20 + json_length), size_t(rest));
    return out;
}

bool patchJsonForTinygltf(json& root) {
    bool changed = false;
    if (auto skins = root.find("skins"); skins != root.end() && skins->is_array())
        for (json& skin : *skins)
            if (skin.is_object() && !skin.contains("inverseBindMatrices")) {
                skin["inverseBindMatrices"] = -1;
                changed = true;
            }
    return changed;
}

std::string rebuildInput(const GlbView& glb, const json& root) {
    std::string text = root.dump();
    if (!glb.is_glb) return text;
    while (text.size() % 4 != 0)
        text += ' ';  // GLB chunks are 4-byte aligned, JSON padded with spaces
    auto u32 = [](uint32_t v) {
        std::string s(4, '\0');
        std::memcpy(s.data(), &v, 4);
        return s;
    };
    const uint64_t total = 20 + text.size() + glb.rest.size();
    return "glTF" + u32(2) + u32(uint32_t(total)) + u32(uint32_t(text.size())) + u32(0x4E4F534Au) + text +
           std::string(glb.rest);
}

Result<nlohmann::json> parseGltfJson(const std::string& file, std::string_view text) {
    try {
        json root = json::parse(text.begin(), text.end());
        if (!root.is_object()) return makeError(ErrorKind::InvalidInput, file, "", "the glTF JSON is not an object");
        return root;
    } catch (const json::exception& e) {
        std::string what = e.what();
        if (auto close = what.find("] "); what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
            what = what.substr(close + 2);
        return makeError(ErrorKind::InvalidInput, file, "", "JSON syntax error: " + what, "json-syntax");
    }
}

std::vector<fs::path> resolveAllowedRoots(const std::string& input_path, const std::vector<std::string>& allowed_dirs) {
    std::vector<fs::path> roots;
    std::error_code ec;
    fs::path parent = fs::path(input_path).parent_path();
    if (parent.empty()) parent = ".";
    roots.push_back(fs::weakly_canonical(fs::absolute(parent, ec), ec));
    for (const std::string& dir : allowed_dirs) {
        const fs::path p = fs::weakly_canonical(fs::absolute(dir, ec), ec);
        if (!ec && !p.empty()) roots.push_back(p);
    }
    return roots;
}

bool isInsideRoots(const fs::path& path, const std::vector<fs::path>& roots) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(fs::absolute(path, ec), ec);
    if (ec) return false;
    for (const fs::path& root : roots) {
        auto r = root.begin(), p = canonical.begin();
        for (; r != root.end() && p != canonical.end(); ++r, ++p)
            if (*r != *p) break;
        // A trailing empty component (root written with a final '/') matches anything.
        if (r == root.end() || (std::next(r) == root.end() && r->empty())) return true;
    }
    return false;
}

bool ConfinedFiles::allows(const std::string& path) const {
    std::error_code ec;
    return isInsideRoots(path, roots) && fs::is_regular_file(path, ec);
}

bool ConfinedFiles::read(const std::string& path, std::vector<unsigned char>& out, std::string& err) {
    if (!allows(path)) {
        err = "refusing to read " + path + " (not a file inside the allowed folders)";
        return false;
    }
    std::error_code ec;
    const std::string key = fs::weakly_canonical(fs::absolute(path, ec), ec).string();
    if (auto it = cache.find(key); it != cache.end()) {
        out = it->second;
        return true;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        err = "cannot open " + path;
        return false;
    }
    out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) {
        err = "read error on " + path;
        return false;
    }
    cache[key] = out;
    if (files_read) files_read->push_back(path);
    bytes_read += out.size();
    return true;
}

Status precheckGltfJson(const std::string& file, const json& root, const GlbView& glb, const fs::path& base_dir,
                        ConfinedFiles& files) {
    const std::vector<fs::path>& roots = files.roots;
    if (auto it = root.find("extensionsRequired"); it != root.end() && it->is_array())
        for (const json& name : *it)
            if (name.is_string() && !isSupportedRequiredExtension(name.get<std::string>()))
                return makeError(ErrorKind::Unsupported, file, "extensionsRequired",
                                 "required extension " + name.get<std::string>() + " is not supported",
                                 "unsupported-extension");
    for (const char* kind : {"buffers", "images"}) {
        auto it = root.find(kind);
        if (it == root.end() || !it->is_array()) continue;
        for (size_t i = 0; i < it->size(); ++i) {
            const json& item = (*it)[i];
            if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
            const std::string singular = std::string(kind) == "buffers" ? "buffer" : "image";
            if (auto s = checkUri(file, describeIndex(singular.c_str(), i, item), item["uri"].get<std::string>(),
                                  base_dir, roots);
                !s)
                return s;
        }
    }
    if (auto meshes = root.find("meshes"); meshes != root.end() && meshes->is_array()) {
        for (size_t m = 0; m < meshes->size(); ++m) {
            const json& mesh = (*meshes)[m];
            if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
            const json& primitives = mesh["primitives"];
            for (size_t p = 0; p < primitives.size(); ++p) {
                const json& primitive = primitives[p];
                if (!primitive.is_object() || !primitive.contains("extensions")) continue;
                const json& extensions = primitive["extensions"];
                if (!extensions.is_object() || !extensions.contains("KHR_draco_mesh_compression")) continue;
                const std::string where = describeIndex("mesh", m, mesh) + " primitive " + std::to_string(p);
                if (auto s = checkDracoPrimitive(file, where, root, primitive, extensions["KHR_draco_mesh_compression"],
                                                 glb, base_dir, files);
                    !s)
                    return s;
            }
        }
    }
    return Ok{};
}

}  // namespace proxycook
