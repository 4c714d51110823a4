#include "io/gltf_precheck.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>

#include <draco/compression/decode.h>
#include <draco/compression/point_cloud/point_cloud_decoder.h>
#include <draco/core/varint_decoding.h>
#include <draco/metadata/geometry_metadata.h>
#include <draco/metadata/metadata_decoder.h>

#include "common/json_nesting.h"
#include "io/gltf_container.h"

namespace proxycook {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string describeIndex(const char* kind, size_t index, const json& object) {
    std::string s = std::string(kind) + " " + std::to_string(index);
    if (object.is_object()) {
        auto it = object.find("name");
        if (it != object.end() && it->is_string() && !it->get<std::string>().empty())
            s += " '" + it->get<std::string>() + "'";
    }
    return s;
}

// The first `keep` bytes of UTF-8 `text`, not splitting a multi-byte character.
std::string utf8Prefix(const std::string& text, size_t keep) {
    if (text.size() <= keep) return text;
    while (keep > 0 && (static_cast<unsigned char>(text[keep]) & 0xC0) == 0x80)
        --keep;
    return text.substr(0, keep);
}

// Bytes for a message: printable ASCII kept, anything else as '?'.
std::string printable(std::string_view bytes) {
    std::string out;
    for (char c : bytes)
        out += (c >= 0x20 && c < 0x7f) ? c : '?';
    return out;
}

// A URI for a message: data: URIs hold whole buffers, so only their first characters are shown.
std::string shortUri(const std::string& uri) {
    constexpr size_t kDataUriShown = 40;
    constexpr size_t kUriShown = 300;
    const size_t keep = uri.rfind("data:", 0) == 0 ? kDataUriShown : kUriShown;
    if (uri.size() <= keep) return uri;
    return utf8Prefix(uri, keep) + "... (" + std::to_string(uri.size()) + " characters)";
}

bool isUnsignedInteger(const json& v) {
    return v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0);
}

Status checkUri(const std::string& file, const std::string& where, const std::string& uri, const fs::path& base_dir,
                const std::vector<fs::path>& roots) {
    auto fail = [&](const std::string& what) {
        return makeError(ErrorKind::InvalidInput, file, where, "uri '" + shortUri(uri) + "' " + what, "unsafe-uri");
    };
    if (gltf_container::isDataUri(uri)) return Ok{};
    std::string decoded, why;
    if (!gltf_container::relativeUriToPath(uri, decoded, why)) return fail(why);
    if (!gltf_container::isInsideRoots(base_dir / decoded, roots))
        return fail("resolves outside the input's folder and the allowed directories");
    return Ok{};
}

bool isValidComponentType(const json& v) {
    if (!v.is_number_integer()) return false;
    const int64_t t = v.get<int64_t>();
    return t == 5120 || t == 5121 || t == 5122 || t == 5123 || t == 5125 || t == 5126;
}

// The bytes of buffer `index` as tinygltf will see them: GLB BIN chunk, data: URI or confined external file.
Status bufferBytes(const std::string& file, const json& root, const GlbView& glb, size_t index,
                   const ConfinedFiles& files, std::string_view& out) {
    const json& buffer = root["buffers"][index];
    const std::string where = describeIndex("buffer", index, buffer);
    if (!buffer.contains("uri") || !buffer["uri"].is_string()) {
        if (!glb.glb || !glb.bin)
            return makeError(ErrorKind::InvalidInput, file, where, "has no uri and there is no GLB BIN chunk");
        out = *glb.bin;
        return Ok{};
    }
    const auto it = files.buffers.find(index);
    if (it == files.buffers.end())
        return makeError(ErrorKind::InvalidInput, file, where, "its data was not loaded", "bad-buffer");
    out = it->second;
    return Ok{};
}

// The first point whose `attribute` value Draco cannot convert to OutT (out of range, NaN/Inf to an integer, a
// normalized float outside [0, 1]), as tinygltf's GetAttributeForAllPoints converts it; -1 when all convert.
template <typename OutT>
int64_t firstUnconvertiblePoint(const draco::Mesh& mesh, const draco::PointAttribute& attribute) {
    OutT values[4] = {0, 0, 0, 0};
    for (draco::PointIndex i(0); i < mesh.num_points(); ++i)
        if (!attribute.ConvertValue<OutT>(attribute.mapped_index(i), attribute.num_components(), values))
            return int64_t(i.value());
    return -1;
}

int64_t firstUnconvertiblePoint(int64_t component_type, const draco::Mesh& mesh,
                                const draco::PointAttribute& attribute) {
    switch (component_type) {
        case 5120:
            return firstUnconvertiblePoint<int8_t>(mesh, attribute);
        case 5121:
            return firstUnconvertiblePoint<uint8_t>(mesh, attribute);
        case 5122:
            return firstUnconvertiblePoint<int16_t>(mesh, attribute);
        case 5123:
            return firstUnconvertiblePoint<uint16_t>(mesh, attribute);
        case 5125:
            return firstUnconvertiblePoint<uint32_t>(mesh, attribute);
        default:
            return firstUnconvertiblePoint<float>(mesh, attribute);  // 5126; the only other valid glTF type
    }
}

// "DT_FLOAT32", for messages; unknown values as their number.
std::string describeDracoType(draco::DataType type) {
    switch (type) {
        case draco::DT_INT8:
            return "DT_INT8";
        case draco::DT_UINT8:
            return "DT_UINT8";
        case draco::DT_INT16:
            return "DT_INT16";
        case draco::DT_UINT16:
            return "DT_UINT16";
        case draco::DT_INT32:
            return "DT_INT32";
        case draco::DT_UINT32:
            return "DT_UINT32";
        case draco::DT_INT64:
            return "DT_INT64";
        case draco::DT_UINT64:
            return "DT_UINT64";
        case draco::DT_FLOAT32:
            return "DT_FLOAT32";
        case draco::DT_FLOAT64:
            return "DT_FLOAT64";
        case draco::DT_BOOL:
            return "DT_BOOL";
        default:
            return "Draco data type " + std::to_string(int(type));
    }
}

// Components per element of glTF accessor type `type` (0 for an unknown type).
int componentsOfAccessorType(const std::string& type) {
    if (type == "SCALAR") return 1;
    if (type == "VEC2") return 2;
    if (type == "VEC3") return 3;
    if (type == "VEC4" || type == "MAT2") return 4;
    if (type == "MAT3") return 9;
    if (type == "MAT4") return 16;
    return 0;
}

// tinygltf's Draco decoder (ParseDracoExtension) indexes bufferViews, buffers and accessors from these fields
// without bounds checks and sizes buffers from the accessors' componentType: validate all of them first.
// `budget`: Draco's transient decoding memory, summed over the file's streams.
Status checkDracoPrimitive(const std::string& file, const std::string& where, const json& root, const json& primitive,
                           const json& draco, const GlbView& glb, const fs::path& /*base_dir*/, ConfinedFiles& files,
                           DecodeBudget& budget) {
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
    std::string_view bytes;
    if (auto s = bufferBytes(file, root, glb, view["buffer"].get<size_t>(), files, bytes); !s) return s;
    if (offset > bytes.size() || length > bytes.size() - offset)
        return fail("bufferView " + std::to_string(view_it->get<size_t>()) + " runs past the end of its buffer's " +
                    std::to_string(bytes.size()) + " bytes of data");
    const std::string_view data = bytes.substr(size_t(offset), size_t(length));
    if (Status charged = chargeDracoStream(data, budget); !charged) {
        Error error = charged.error();
        error.file = file;
        error.where = where;
        error.what = "KHR_draco_mesh_compression: the Draco data of bufferView " +
                     std::to_string(view_it->get<size_t>()) + " " + error.what;
        if (error.code == "decode-limit") error.what += "; --max-decoded-bytes raises it";
        return error;
    }
    draco::DecoderBuffer stream;
    stream.Init(data.data(), data.size());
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
        // tinygltf converts every value to the accessor's componentType through Draco's ConvertValue, which loads
        // DT_BOOL data as C++ bool: a byte other than 0/1 is undefined behaviour, so boolean data is refused before
        // anything reads it. Other Draco types may differ from the accessor's (Khronos' own Draco samples store
        // JOINTS_0 as DT_FLOAT32 behind UNSIGNED_SHORT accessors); Draco range-checks those conversions, and a
        // value that does not convert makes tinygltf stop decoding and ignore the failure, leaving the accessor
        // without data, so it is refused here, naming the point.
        const size_t accessor_index = attributes[name].get<size_t>();
        const json& accessor = accessors[accessor_index];
        const int64_t component_type = accessor["componentType"].get<int64_t>();
        const draco::DataType data_type = attribute->data_type();
        if (data_type == draco::DT_BOOL)
            return fail("attribute " + name + " is stored as boolean (DT_BOOL) in the Draco stream, which no glTF " +
                        "accessor can hold");
        if (data_type <= draco::DT_INVALID || data_type > draco::DT_FLOAT64)
            return fail("attribute " + name + " is stored as " + describeDracoType(data_type) +
                        " in the Draco stream, which is not a numeric type");
        const json& type = accessor.value("type", json());
        const int accessor_components = type.is_string() ? componentsOfAccessorType(type.get<std::string>()) : 0;
        if (int(attribute->num_components()) != accessor_components)
            return fail("attribute " + name + " has " + std::to_string(attribute->num_components()) +
                        " components in the Draco stream, but its accessor " + std::to_string(accessor_index) +
                        " is of type " + (type.is_string() ? type.get<std::string>() : std::string("(none)")));
        if (const int64_t point = firstUnconvertiblePoint(component_type, *mesh, *attribute); point >= 0)
            return fail("attribute " + name + " (" + describeDracoType(data_type) + " in the Draco stream) has a " +
                        "value at point " + std::to_string(point) + " that accessor " + std::to_string(accessor_index) +
                        "'s componentType " + std::to_string(component_type) + " cannot hold");
    }
    // tinygltf's index decoder reads face(0) unconditionally (a null reference on an empty face list), and a
    // triangle primitive without faces has nothing to load anyway. The accessors' counts are not compared:
    // tinygltf replaces them with the decoded point and face counts.
    if (mesh->num_faces() == 0)
        return fail("the Draco data of bufferView " + std::to_string(view_it->get<size_t>()) + " decodes to " +
                    std::to_string(mesh->num_points()) + " points and no faces");
    return Ok{};
}

bool isSupportedRequiredExtension(const std::string& name) {
    return name == "KHR_draco_mesh_compression" || name == "KHR_mesh_quantization" || name == "KHR_texture_transform" ||
           name.rfind("KHR_materials_", 0) == 0;
}

// "a string (\"72\")", "an object ({\"first\":1})": the JSON type and a short excerpt of the value.
std::string describeJsonValue(const json& v) {
    const std::string type = v.type_name();
    const char* article = (type == "object" || type == "array") ? "an " : "a ";
    std::string text = v.dump();
    if (text.size() > 40) text = utf8Prefix(text, 40) + "...";
    return article + type + " (" + text + ")";
}

bool isInteger(const json& v) { return v.is_number_integer(); }
bool isString(const json& v) { return v.is_string(); }
bool isObject(const json& v) { return v.is_object(); }
bool isBoolean(const json& v) { return v.is_boolean(); }
bool isNumberArray(const json& v) {
    return v.is_array() && std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_number(); });
}
bool isIntegerArray(const json& v) {
    return v.is_array() && std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_number_integer(); });
}
bool isIndexObject(const json& v) {
    return v.is_object() && std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_number_integer(); });
}
bool isObjectArray(const json& v) {
    return v.is_array() && !v.empty() && std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_object(); });
}

// One property of a glTF object whose JSON type tinygltf would otherwise ignore, coerce or report without naming
// the object. Value ranges (indices below the array sizes, element counts) are checked later, with more context.
struct FieldSpec {
    const char* key;
    bool required;
    bool (*accepts)(const json&);
    const char* expected;  // "a non-negative integer", for the message
};

constexpr FieldSpec kNodeFields[] = {
    {"children", false, isIntegerArray, "an array of node indices"},
    {"mesh", false, isInteger, "a mesh index"},
    {"skin", false, isInteger, "a skin index"},
    {"camera", false, isInteger, "a camera index"},
    {"matrix", false, isNumberArray, "an array of 16 numbers"},
    {"translation", false, isNumberArray, "an array of 3 numbers"},
    {"rotation", false, isNumberArray, "an array of 4 numbers"},
    {"scale", false, isNumberArray, "an array of 3 numbers"},
    {"weights", false, isNumberArray, "an array of numbers"},
    {"name", false, isString, "a string"},
};
constexpr FieldSpec kMeshFields[] = {
    {"primitives", true, isObjectArray, "a non-empty array of primitive objects"},
    {"weights", false, isNumberArray, "an array of numbers"},
    {"name", false, isString, "a string"},
};
constexpr FieldSpec kPrimitiveFields[] = {
    {"attributes", true, isIndexObject, "an object mapping attribute names to accessor indices"},
    {"indices", false, isInteger, "an accessor index"},
    {"mode", false, isInteger, "an integer primitive mode"},
    {"material", false, isInteger, "a material index"},
};
constexpr FieldSpec kAccessorFields[] = {
    {"componentType", true, isInteger, "an integer glTF component type"},
    {"count", true, isUnsignedInteger, "a non-negative integer"},
    {"type", true, isString, "a string such as \"VEC3\""},
    {"bufferView", false, isInteger, "a bufferView index"},
    {"byteOffset", false, isUnsignedInteger, "a non-negative integer"},
    {"normalized", false, isBoolean, "true or false"},
    {"sparse", false, isObject, "an object"},
    {"min", false, isNumberArray, "an array of numbers"},
    {"max", false, isNumberArray, "an array of numbers"},
    {"name", false, isString, "a string"},
};
constexpr FieldSpec kSparseFields[] = {
    {"count", true, isUnsignedInteger, "a non-negative integer"},
    {"indices", true, isObject, "an object"},
    {"values", true, isObject, "an object"},
};
constexpr FieldSpec kSparseIndicesFields[] = {
    {"bufferView", true, isInteger, "a bufferView index"},
    {"byteOffset", false, isUnsignedInteger, "a non-negative integer"},
    {"componentType", true, isInteger, "an integer glTF component type"},
};
constexpr FieldSpec kSparseValuesFields[] = {
    {"bufferView", true, isInteger, "a bufferView index"},
    {"byteOffset", false, isUnsignedInteger, "a non-negative integer"},
};
constexpr FieldSpec kBufferViewFields[] = {
    {"buffer", true, isInteger, "a buffer index"},
    {"byteLength", true, isUnsignedInteger, "a non-negative integer"},
    {"byteOffset", false, isUnsignedInteger, "a non-negative integer"},
    {"byteStride", false, isUnsignedInteger, "a non-negative integer"},
    {"target", false, isInteger, "an integer"},
    {"name", false, isString, "a string"},
};
constexpr FieldSpec kBufferFields[] = {
    {"byteLength", true, isUnsignedInteger, "a non-negative integer"},
    {"uri", false, isString, "a string"},
    {"name", false, isString, "a string"},
};
constexpr FieldSpec kSkinFields[] = {
    {"joints", true, isIntegerArray, "an array of node indices"},
    {"inverseBindMatrices", false, isInteger, "an accessor index"},
    {"skeleton", false, isInteger, "a node index"},
    {"name", false, isString, "a string"},
};

template <size_t N>
Status checkFields(const std::string& file, const std::string& where, const json& object,
                   const FieldSpec (&fields)[N]) {
    for (const FieldSpec& field : fields) {
        const auto it = object.find(field.key);
        if (it == object.end()) {
            if (field.required)
                return makeError(ErrorKind::InvalidInput, file, where,
                                 std::string(field.key) + " is missing (required)", "missing-field");
            continue;
        }
        if (!field.accepts(*it))
            return makeError(ErrorKind::InvalidInput, file, where,
                             std::string(field.key) + " must be " + field.expected + ", not " + describeJsonValue(*it),
                             "bad-json-type");
    }
    return Ok{};
}

// The top-level array `key` (absent is fine): an array of objects whose fields pass `fields`.
template <size_t N>
Status checkObjectArray(const std::string& file, const json& root, const char* key, const char* singular,
                        const FieldSpec (&fields)[N]) {
    const auto it = root.find(key);
    if (it == root.end()) return Ok{};
    if (!it->is_array())
        return makeError(ErrorKind::InvalidInput, file, key,
                         "must be an array of objects, not " + describeJsonValue(*it), "bad-json-type");
    for (size_t i = 0; i < it->size(); ++i) {
        const json& item = (*it)[i];
        const std::string where = describeIndex(singular, i, item);
        if (!item.is_object())
            return makeError(ErrorKind::InvalidInput, file, where, "must be an object, not " + describeJsonValue(item),
                             "bad-json-type");
        if (auto s = checkFields(file, where, item, fields); !s) return s;
    }
    return Ok{};
}

// Every buffer's data must exist and hold at least its byteLength: the GLB BIN chunk (buffer 0 without a uri), a
// data: URI, or an external file (by its size on disk; tinygltf reads it later through the same confinement).
Status checkBufferSources(const std::string& file, const json& root, const GlbView& glb, const fs::path& base_dir,
                          ConfinedFiles& files) {
    const auto buffers = root.find("buffers");
    if (buffers == root.end()) return Ok{};
    for (size_t i = 0; i < buffers->size(); ++i) {
        const json& buffer = (*buffers)[i];
        const std::string where = describeIndex("buffer", i, buffer);
        auto fail = [&](const std::string& what) {
            return makeError(ErrorKind::InvalidInput, file, where, what, "bad-buffer");
        };
        const uint64_t declared = buffer["byteLength"].get<uint64_t>();
        const std::string declared_text = "byteLength " + std::to_string(declared);
        if (!buffer.contains("uri")) {
            if (!glb.glb) return fail("has no uri (only a GLB's buffer 0 may omit it)");
            if (i != 0) return fail("has no uri; only buffer 0 may refer to the GLB BIN chunk");
            if (glb.rest.size() < 8) return fail("has no uri and the GLB has no BIN chunk");
            if (!glb.bin) return fail("has no uri and the chunk after JSON is not BIN");
            const uint64_t bin = glb.bin->size();
            if (bin < declared)
                return fail(declared_text + " is more than the " + std::to_string(bin) + " bytes of the GLB BIN chunk");
            continue;
        }
        const std::string uri = buffer["uri"].get<std::string>();
        if (gltf_container::isDataUri(uri)) {
            const size_t payload = gltf_container::dataUriPayload(uri);
            if (payload == std::string::npos)
                return fail("data: URI '" + shortUri(uri) + "' is not base64 (expected data:...;base64,...)");
            uint64_t decoded = 0;
            size_t bad_at = 0;
            if (!gltf_container::base64DecodedSize(std::string_view(uri).substr(payload), decoded, &bad_at))
                return fail("data: URI '" + shortUri(uri) + "' is not valid base64: character " +
                            std::to_string(payload + bad_at) + " is '" +
                            printable(std::string_view(uri).substr(payload + bad_at, 1)) + "'");
            if (decoded < declared)
                return fail("data: URI '" + shortUri(uri) + "' decodes to " + std::to_string(decoded) +
                            " bytes, fewer than its " + declared_text);
            std::string& bytes = files.buffers[i];
            gltf_container::decodeBase64(std::string_view(uri).substr(payload), bytes);
            continue;
        }
        auto read = files.read(file, where, uri, base_dir);
        if (!read) return read.error();
        const uint64_t size = (*read)->size();
        if (size < declared)
            return fail(declared_text + " is more than the " + std::to_string(size) + " bytes of uri '" +
                        shortUri(uri) + "'");
        files.buffers[i] = **read;
    }
    return Ok{};
}

}  // namespace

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
    if (!glb.glb) return text;
    return gltf_container::joinGlbChunks(text, glb.rest);
}

Result<nlohmann::json> parseGltfJson(const std::string& file, std::string_view text) {
    // tinygltf copies extras and extensions recursively (a stack frame per level): see json_nesting.h.
    if (Status nesting = checkJsonNesting(text, file, "JSON"); !nesting) return nesting.error();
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

Result<const std::string*> ConfinedFiles::read(const std::string& file, const std::string& where,
                                               const std::string& uri, const fs::path& base_dir) {
    auto got = gltf_container::readConfined(uri, base_dir, roots, file, where);
    if (!got) {
        Error e = got.error();
        // A missing or unreadable file is a reference to nothing: say so in the words of the other buffer checks.
        if (e.code == "io" || e.code == "not-regular-file") {
            e.what = "uri '" + shortUri(uri) + "' names no readable file (" + e.what + ")";
            e.code = "bad-buffer";
            e.kind = ErrorKind::InvalidInput;  // a reference to nothing is bad input (exit 3)
        }
        return e;
    }
    auto [it, fresh] = by_canonical.try_emplace(got->canonical, std::move(got->bytes));
    if (fresh) {
        if (files_read) files_read->push_back(got->path);
        bytes_read += it->second.size();
    }
    return &it->second;
}

// Index references the scene builder does not follow but a valid glTF must keep in range (glTF 2.0 §3.x: every
// index refers to an existing element), so an invalid file is refused (exit 3) rather than passed into the output:
// the default scene and scene roots, primitive attributes (NORMAL, TEXCOORD_n, ...), indices, material and morph
// target attributes, and animation samplers and channel targets. Members of the wrong type are left to the
// structure check and the loader.
static Status checkReferences(const std::string& file, const json& root) {
    auto count = [&](const char* key) -> uint64_t {
        const auto it = root.find(key);
        return it != root.end() && it->is_array() ? it->size() : 0;
    };
    auto bad = [&](const std::string& where, const std::string& what) {
        return makeError(ErrorKind::InvalidInput, file, where, what, "index-out-of-range");
    };
    auto check = [&](const json& object, const char* member, const char* target, const std::string& where) -> Status {
        if (!object.is_object()) return Ok{};
        const auto it = object.find(member);
        if (it == object.end() || !it->is_number()) return Ok{};
        const uint64_t n = count(target);
        if (!isUnsignedInteger(*it) || it->get<uint64_t>() >= n)
            return bad(where, std::string(member) + " " + it->dump() + " is not one of the file's " +
                                  std::to_string(n) + " " + target);
        return Ok{};
    };
    if (auto s = check(root, "scene", "scenes", "scene"); !s) return s;
    if (const auto scenes = root.find("scenes"); scenes != root.end() && scenes->is_array())
        for (size_t i = 0; i < scenes->size(); ++i) {
            const json& scene = (*scenes)[i];
            if (!scene.is_object() || !scene.contains("nodes") || !scene["nodes"].is_array()) continue;
            for (const json& n : scene["nodes"])
                if (!isUnsignedInteger(n) || n.get<uint64_t>() >= count("nodes"))
                    return bad(describeIndex("scene", i, scene), "root node " + n.dump() +
                                                                     " is not one of the file's " +
                                                                     std::to_string(count("nodes")) + " nodes");
        }
    if (const auto meshes = root.find("meshes"); meshes != root.end() && meshes->is_array())
        for (size_t m = 0; m < meshes->size(); ++m) {
            const json& mesh = (*meshes)[m];
            if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
            for (size_t p = 0; p < mesh["primitives"].size(); ++p) {
                const json& prim = mesh["primitives"][p];
                const std::string where = describeIndex("mesh", m, mesh) + " primitive " + std::to_string(p);
                if (auto s = check(prim, "material", "materials", where); !s) return s;
                if (auto s = check(prim, "indices", "accessors", where); !s) return s;
                auto attributes = [&](const json& map, const std::string& at) -> Status {
                    if (!map.is_object()) return Ok{};
                    for (const auto& [name, index] : map.items())
                        if (index.is_number() &&
                            (!isUnsignedInteger(index) || index.get<uint64_t>() >= count("accessors")))
                            return bad(at, "attribute " + name + " names accessor " + index.dump() +
                                               ", not one of the file's " + std::to_string(count("accessors")));
                    return Ok{};
                };
                if (prim.is_object() && prim.contains("attributes"))
                    if (auto s = attributes(prim["attributes"], where); !s) return s;
                if (prim.is_object() && prim.contains("targets") && prim["targets"].is_array())
                    for (size_t t = 0; t < prim["targets"].size(); ++t)
                        if (auto s = attributes(prim["targets"][t], where + " morph target " + std::to_string(t)); !s)
                            return s;
            }
        }
    if (const auto animations = root.find("animations"); animations != root.end() && animations->is_array())
        for (size_t a = 0; a < animations->size(); ++a) {
            const json& animation = (*animations)[a];
            if (!animation.is_object()) continue;
            const std::string where = describeIndex("animation", a, animation);
            const uint64_t samplers =
                animation.contains("samplers") && animation["samplers"].is_array() ? animation["samplers"].size() : 0;
            if (animation.contains("samplers") && animation["samplers"].is_array())
                for (size_t k = 0; k < samplers; ++k) {
                    const std::string sw = where + " sampler " + std::to_string(k);
                    if (auto s = check(animation["samplers"][k], "input", "accessors", sw); !s) return s;
                    if (auto s = check(animation["samplers"][k], "output", "accessors", sw); !s) return s;
                }
            if (animation.contains("channels") && animation["channels"].is_array())
                for (size_t c = 0; c < animation["channels"].size(); ++c) {
                    const json& channel = animation["channels"][c];
                    if (!channel.is_object()) continue;
                    const std::string cw = where + " channel " + std::to_string(c);
                    if (const auto it = channel.find("sampler");
                        it != channel.end() && it->is_number() &&
                        (!isUnsignedInteger(*it) || it->get<uint64_t>() >= samplers))
                        return bad(cw, "sampler " + it->dump() + " is not one of the animation's " +
                                           std::to_string(samplers) + " samplers");
                    if (channel.contains("target"))
                        if (auto s = check(channel["target"], "node", "nodes", cw + " target"); !s) return s;
                }
        }
    return Ok{};
}

Status checkGltfStructure(const std::string& file, const json& root) {
    const auto asset = root.find("asset");
    if (asset == root.end())
        return makeError(ErrorKind::InvalidInput, file, "", "the required asset object is missing", "missing-field");
    if (!asset->is_object())
        return makeError(ErrorKind::InvalidInput, file, "", "asset must be an object, not " + describeJsonValue(*asset),
                         "bad-json-type");
    const auto version = asset->find("version");
    if (version == asset->end())
        return makeError(ErrorKind::InvalidInput, file, "", "asset.version is missing (required, e.g. \"2.0\")",
                         "missing-field");
    if (!version->is_string())
        return makeError(ErrorKind::InvalidInput, file, "",
                         "asset.version must be a string, not " + describeJsonValue(*version), "bad-json-type");
    if (auto s = checkObjectArray(file, root, "nodes", "node", kNodeFields); !s) return s;
    if (auto s = checkObjectArray(file, root, "meshes", "mesh", kMeshFields); !s) return s;
    if (auto s = checkObjectArray(file, root, "accessors", "accessor", kAccessorFields); !s) return s;
    if (auto s = checkObjectArray(file, root, "bufferViews", "bufferView", kBufferViewFields); !s) return s;
    if (auto s = checkObjectArray(file, root, "buffers", "buffer", kBufferFields); !s) return s;
    if (auto s = checkObjectArray(file, root, "skins", "skin", kSkinFields); !s) return s;
    if (const auto meshes = root.find("meshes"); meshes != root.end())
        for (size_t m = 0; m < meshes->size(); ++m) {
            const json& primitives = (*meshes)[m]["primitives"];
            for (size_t p = 0; p < primitives.size(); ++p)
                if (auto s =
                        checkFields(file, describeIndex("mesh", m, (*meshes)[m]) + " primitive " + std::to_string(p),
                                    primitives[p], kPrimitiveFields);
                    !s)
                    return s;
        }
    if (const auto accessors = root.find("accessors"); accessors != root.end())
        for (size_t a = 0; a < accessors->size(); ++a) {
            const json& accessor = (*accessors)[a];
            const auto sparse = accessor.find("sparse");
            if (sparse == accessor.end()) continue;
            const std::string where = describeIndex("accessor", a, accessor) + " sparse";
            if (auto s = checkFields(file, where, *sparse, kSparseFields); !s) return s;
            if (auto s = checkFields(file, where + " indices", (*sparse)["indices"], kSparseIndicesFields); !s)
                return s;
            if (auto s = checkFields(file, where + " values", (*sparse)["values"], kSparseValuesFields); !s) return s;
        }
    return Ok{};
}

uint64_t countTriangleVertices(const json& root) {
    const auto meshes = root.find("meshes");
    const auto accessors = root.find("accessors");
    if (meshes == root.end() || !meshes->is_array() || accessors == root.end() || !accessors->is_array()) return 0;
    uint64_t total = 0;
    for (const json& mesh : *meshes) {
        if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
        for (const json& primitive : mesh["primitives"]) {
            if (!primitive.is_object()) continue;
            const json mode = primitive.value("mode", json(4));
            // TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN: the modes loadScene decodes; others are skipped.
            if (!mode.is_number_integer() || mode.get<int64_t>() < 4 || mode.get<int64_t>() > 6) continue;
            const auto attributes = primitive.find("attributes");
            if (attributes == primitive.end() || !attributes->is_object()) continue;
            const auto position = attributes->find("POSITION");
            if (position == attributes->end() || !isUnsignedInteger(*position) ||
                position->get<uint64_t>() >= accessors->size())
                continue;
            const json& accessor = (*accessors)[position->get<size_t>()];
            if (!accessor.is_object() || !accessor.contains("count") || !isUnsignedInteger(accessor["count"])) continue;
            if (__builtin_add_overflow(total, accessor["count"].get<uint64_t>(), &total))
                return std::numeric_limits<uint64_t>::max();
        }
    }
    return total;
}

uint64_t decodeLimitBytes(uint64_t option, uint64_t bytes_read, std::string* origin) {
    // 64 bytes of decoded doubles per byte read (decoding a float VEC3 grows it 2x, u8 indices or JOINTS 8x; Draco
    // streams more), never below 16 MiB. Peak memory is a small multiple of it (decoded doubles plus the Scene's
    // copies), so a 2 kB file stays far below 100 MB. Bytes held in memory are far below 2^58: no overflow.
    constexpr uint64_t kMinimum = uint64_t(16) << 20;
    constexpr uint64_t kPerFileByte = 64;
    if (origin) origin->clear();
    if (option != 0) return option;
    if (origin)
        *origin = "the default limit is " + std::to_string(kPerFileByte) + " x the " + std::to_string(bytes_read) +
                  " bytes of the input and its buffers, at least " + std::to_string(kMinimum >> 20) + " MiB";
    return std::max(kMinimum, kPerFileByte * bytes_read);
}

bool readDracoDeclaredSize(std::string_view data, DracoDeclaredSize& size, std::string& why) {
    size = {};
    draco::DecoderBuffer buffer;
    buffer.Init(data.data(), data.size());
    draco::DracoHeader header;
    if (!draco::PointCloudDecoder::DecodeHeader(&buffer, &header).ok()) {
        why = "no Draco header";
        return false;
    }
    if (header.encoder_type != draco::TRIANGULAR_MESH) {
        why = "the stream is not a triangle mesh (encoder type " + std::to_string(int(header.encoder_type)) + ")";
        return false;
    }
    const uint16_t version = DRACO_BITSTREAM_VERSION(header.version_major, header.version_minor);
    if (header.version_major < 1 || version > DRACO_BITSTREAM_VERSION(2, 2)) {
        why = "unknown Draco bitstream version " + std::to_string(int(header.version_major)) + "." +
              std::to_string(int(header.version_minor)) + " (1.0 to 2.2 are read)";
        return false;
    }
    buffer.set_bitstream_version(version);
    if (version >= DRACO_BITSTREAM_VERSION(1, 3) && (header.flags & METADATA_FLAG_MASK)) {
        draco::GeometryMetadata metadata;  // read only to reach the connectivity header
        draco::MetadataDecoder decoder;
        if (!decoder.DecodeGeometryMetadata(&buffer, &metadata)) {
            why = "its metadata cannot be read";
            return false;
        }
    }
    // Counts are fixed 32-bit before bitstream 2.0 and varints from then on (sequential: before 2.2).
    auto count = [&buffer](bool fixed, uint64_t& out) {
        uint32_t value = 0;
        const bool ok = fixed ? buffer.Decode(&value) : draco::DecodeVarint(&value, &buffer);
        out = value;
        return ok;
    };
    const bool before_2_0 = version < DRACO_BITSTREAM_VERSION(2, 0);
    const bool before_2_2 = version < DRACO_BITSTREAM_VERSION(2, 2);
    bool ok = false;
    if (header.encoder_method == draco::MESH_SEQUENTIAL_ENCODING) {
        ok = count(before_2_2, size.faces) && count(before_2_2, size.points);
    } else if (header.encoder_method == draco::MESH_EDGEBREAKER_ENCODING) {
        uint8_t traversal = 0, attribute_data = 0;
        uint64_t new_vertices = 0, vertices = 0, symbols = 0, split_symbols = 0;
        ok = buffer.Decode(&traversal) && (!before_2_2 || count(before_2_0, new_vertices)) &&
             count(before_2_0, vertices) && count(before_2_0, size.faces) && buffer.Decode(&attribute_data) &&
             count(before_2_0, symbols) && count(before_2_0, split_symbols);
        size.points = vertices + split_symbols;
        size.attribute_data = attribute_data;
    } else {
        why = "unknown Draco mesh encoding method " + std::to_string(int(header.encoder_method));
        return false;
    }
    if (!ok) why = "its connectivity header is cut short";
    return ok;
}

Status chargeDracoStream(std::string_view stream, DecodeBudget& budget) {
    DracoDeclaredSize declared;
    std::string why;
    if (!readDracoDeclaredSize(stream, declared, why))
        return makeError(ErrorKind::InvalidInput, {}, {}, "could not be decoded: " + why, "draco-decode");
    const uint64_t estimate = declared.estimatedBytes();
    if (estimate > budget.limit - std::min(budget.limit, budget.used))
        return makeError(ErrorKind::InvalidInput, {}, {},
                         "declares " + std::to_string(declared.faces) + " faces and " +
                             std::to_string(declared.points) + " points; decoding it would exceed the limit of " +
                             std::to_string(budget.limit) + " bytes (it needs about " + std::to_string(estimate) +
                             ", " + std::to_string(budget.used) + " declared by earlier streams" +
                             (budget.limit_origin.empty() ? std::string() : "; " + budget.limit_origin) + ")",
                         "decode-limit");
    budget.used += estimate;
    return Ok{};
}

Status precheckGltfJson(const std::string& file, const json& root, const GlbView& glb, const fs::path& base_dir,
                        ConfinedFiles& files, uint64_t max_vertices_total, uint64_t max_decoded_bytes,
                        uint64_t input_bytes) {
    if (auto it = root.find("extensionsRequired"); it != root.end()) {
        if (!it->is_array())
            return makeError(ErrorKind::InvalidInput, file, "extensionsRequired",
                             "must be an array of extension names, not " + describeJsonValue(*it), "bad-json-type");
        for (const json& name : *it)
            if (!name.is_string())
                return makeError(ErrorKind::InvalidInput, file, "extensionsRequired",
                                 "holds " + describeJsonValue(name) + ", not an extension name", "bad-json-type");
    }
    if (auto it = root.find("extensionsRequired"); it != root.end() && it->is_array())
        for (const json& name : *it)
            if (name.is_string() && !isSupportedRequiredExtension(name.get<std::string>()))
                return makeError(ErrorKind::Unsupported, file, "extensionsRequired",
                                 "required extension " + name.get<std::string>() + " is not supported",
                                 "unsupported-extension");
    if (auto s = checkGltfStructure(file, root); !s) return s;
    if (auto s = checkReferences(file, root); !s) return s;
    if (max_vertices_total != 0) {
        const uint64_t vertices = countTriangleVertices(root);
        if (vertices > max_vertices_total)
            return makeError(ErrorKind::InvalidInput, file, "meshes",
                             std::to_string(vertices) + " vertices exceed --max-vertices-total " +
                                 std::to_string(max_vertices_total) +
                                 " (the POSITION counts of all triangle primitives, checked before decoding)",
                             "too-many-vertices");
    }
    for (const char* kind : {"buffers", "images"}) {
        auto it = root.find(kind);
        if (it == root.end() || !it->is_array()) continue;
        for (size_t i = 0; i < it->size(); ++i) {
            const json& item = (*it)[i];
            if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
            const std::string singular = std::string(kind) == "buffers" ? "buffer" : "image";
            if (auto s = checkUri(file, describeIndex(singular.c_str(), i, item), item["uri"].get<std::string>(),
                                  base_dir, files.roots);
                !s)
                return s;
        }
    }
    if (auto s = checkBufferSources(file, root, glb, base_dir, files); !s) return s;
    DecodeBudget draco_budget;
    draco_budget.limit =
        decodeLimitBytes(max_decoded_bytes, input_bytes + files.bytes_read, &draco_budget.limit_origin);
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
                                                 glb, base_dir, files, draco_budget);
                    !s)
                    return s;
            }
        }
    }
    return Ok{};
}

}  // namespace proxycook
