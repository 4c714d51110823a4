// The glTF physics writer (see gltf_physics.h for the layout it produces).
//
// The input JSON is parsed into nlohmann::ordered_json (key order kept, integers stay integers, doubles re-print
// in shortest round-trip form) and only appended to, so every existing object keeps its index and content. Binary
// data we add (float32 positions, uint16/uint32 indices, or Draco bytes) is one blob, each bufferView 4-byte
// aligned, placed after the input's buffers[0] bytes (.glb) or in its own buffer file (.gltf).
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "common/json_nesting.h"
#include "export/gltf_container.h"
#include "export/gltf_joints.h"
#include "export/gltf_physics.h"
#include "export/previous_cook.h"

namespace proxycook {

namespace {

using Json = nlohmann::ordered_json;
using namespace gltf_detail;

static_assert(std::endian::native == std::endian::little, "glTF buffers are little-endian; add byte swapping");

constexpr int kFloat = 5126;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;

std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

void padTo4(std::string& blob) {
    while (blob.size() % 4 != 0)
        blob.push_back('\0');
}

template <typename T>
void appendRaw(std::string& blob, const T* data, size_t count) {
    const size_t old = blob.size();
    blob.resize(old + count * sizeof(T));
    if (count) std::memcpy(blob.data() + old, data, count * sizeof(T));
}

Json& objectMember(Json& parent, const char* key) {
    if (!parent.contains(key) || !parent[key].is_object()) parent[key] = Json::object();
    return parent[key];
}

Json& arrayMember(Json& parent, const char* key) {
    if (!parent.contains(key) || !parent[key].is_array()) parent[key] = Json::array();
    return parent[key];
}

void addUnique(Json& array, const std::string& name, std::vector<std::string>* added) {
    for (const Json& e : array)
        if (e.is_string() && e.get<std::string>() == name) return;
    array.push_back(name);
    if (added) added->push_back(name);
}

// Top-level members taken out of the root for editing (see writeGltfPhysics). Members the input had go back to
// their place; new ones are appended in first-use order, and only when not empty (no empty arrays or objects).
class TopLevel {
public:
    explicit TopLevel(Json& root) : root_(root) {}
    Json& array(const std::string& key) { return take(key, Json::array()); }
    Json& object(const std::string& key) { return take(key, Json::object()); }
    void putBack() {
        for (auto& [key, entry] : taken_) {
            if (entry.existed) root_[key] = std::move(entry.value);
        }
        for (const std::string& key : order_) {
            Entry& entry = taken_[key];
            if (!entry.existed && !entry.value.empty()) root_[key] = std::move(entry.value);
        }
    }

private:
    struct Entry {
        Json value;
        bool existed = false;
    };
    Json& take(const std::string& key, Json empty) {
        auto it = taken_.find(key);
        if (it != taken_.end()) return it->second.value;
        Entry entry;
        auto found = root_.find(key);
        if (found != root_.end() && found->type() == empty.type()) {
            entry.value = std::move(*found);
            entry.existed = true;
        } else {
            entry.value = std::move(empty);
            // A member of the wrong type is replaced where it stands.
            entry.existed = found != root_.end();
        }
        order_.push_back(key);
        return taken_.emplace(key, std::move(entry)).first->second.value;
    }
    Json& root_;
    std::map<std::string, Entry> taken_;  // std::map: references to its values stay valid
    std::vector<std::string> order_;
};

bool finite3(Vec3 v) { return isFinite(v); }

Json vec3Json(Vec3 v) { return Json::array({v.x == 0 ? 0.0 : v.x, v.y == 0 ? 0.0 : v.y, v.z == 0 ? 0.0 : v.z}); }

// One hull as render data: float positions and fanned triangles.
struct HullMesh {
    std::vector<float> positions;  // xyz
    std::vector<uint32_t> indices;
    std::array<float, 3> min{}, max{};
};

Result<HullMesh> triangulateHull(const ConvexHull& hull, const std::string& where) {
    HullMesh mesh;
    if (hull.vertices.size() < 4 || hull.faces.size() < 4)
        return makeError(ErrorKind::Processing, {}, where, "the hull has fewer than 4 vertices or faces", "bad-hull");
    for (const Vec3& v : hull.vertices) {
        if (!isFinite(v)) return makeError(ErrorKind::Processing, {}, where, "non-finite hull vertex", "non-finite");
        for (int k = 0; k < 3; ++k)
            mesh.positions.push_back(static_cast<float>(v[k]));
    }
    for (int k = 0; k < 3; ++k) {
        mesh.min[static_cast<size_t>(k)] = HUGE_VALF;
        mesh.max[static_cast<size_t>(k)] = -HUGE_VALF;
    }
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const size_t k = i % 3;
        mesh.min[k] = std::min(mesh.min[k], mesh.positions[i]);
        mesh.max[k] = std::max(mesh.max[k], mesh.positions[i]);
    }
    for (size_t f = 0; f < hull.faces.size(); ++f) {
        const std::vector<int>& face = hull.faces[f];
        for (int index : face)
            if (index < 0 || static_cast<size_t>(index) >= hull.vertices.size())
                return makeError(ErrorKind::Processing, {}, where + " face " + std::to_string(f),
                                 "vertex index " + std::to_string(index) + " out of range", "bad-hull");
        for (size_t i = 2; i < face.size(); ++i) {
            mesh.indices.push_back(static_cast<uint32_t>(face[0]));
            mesh.indices.push_back(static_cast<uint32_t>(face[i - 1]));
            mesh.indices.push_back(static_cast<uint32_t>(face[i]));
        }
    }
    if (mesh.indices.empty())
        return makeError(ErrorKind::Processing, {}, where, "the hull has no triangles", "bad-hull");
    return mesh;
}

// Collision system names: the body name when unique and non-empty, otherwise "<name>#<index>"; if that still
// collides with some other name (a body literally named "a#1"), every system is "#<index>".
std::vector<std::string> systemNames(const ProxyDocument& document) {
    std::map<std::string, int> uses;
    for (const ProxyBody& body : document.bodies)
        ++uses[body.name];
    std::vector<std::string> names;
    std::set<std::string> distinct;
    for (size_t i = 0; i < document.bodies.size(); ++i) {
        const std::string& name = document.bodies[i].name;
        names.push_back(!name.empty() && uses[name] == 1 ? name : name + "#" + std::to_string(i));
        distinct.insert(names.back());
    }
    if (distinct.size() != names.size())
        for (size_t i = 0; i < names.size(); ++i)
            names[i] = "#" + std::to_string(i);
    return names;
}

// The stem of a body's collider and hull names: the joint's name, or for an unnamed joint "joint<J>" from its
// index in the skin ("skin<S>_joint<J>" for skins after the first), so no node is called just "_collider".
std::string nodeBaseName(const ProxyBody& body) {
    if (!body.name.empty()) return body.name;
    return (body.skin > 0 ? "skin" + std::to_string(body.skin) + "_" : std::string()) + "joint" +
           std::to_string(body.joint);
}

// The motion object's mass fields, only when they satisfy the schema (mass and moments > 0, all finite); an engine
// computes them otherwise.
void addMassFields(Json& motion, const MassProperties& mass) {
    const bool mass_ok = std::isfinite(mass.mass) && mass.mass > 0;
    if (!mass_ok) return;
    motion["mass"] = mass.mass;
    if (finite3(mass.center_of_mass)) motion["centerOfMass"] = vec3Json(mass.center_of_mass);
    const Vec3& m = mass.principal_moments;
    const Quat& q = mass.principal_orientation;
    const bool inertia_ok = finite3(m) && m.x > 0 && m.y > 0 && m.z > 0 && std::isfinite(q.x) && std::isfinite(q.y) &&
                            std::isfinite(q.z) && std::isfinite(q.w);
    if (inertia_ok) {
        motion["inertiaDiagonal"] = vec3Json(m);
        motion["inertiaOrientation"] =
            Json::array({q.x == 0 ? 0.0 : q.x, q.y == 0 ? 0.0 : q.y, q.z == 0 ? 0.0 : q.z, q.w == 0 ? 0.0 : q.w});
    }
}

// --shape primitives. The collider node sits at the shape's frame (translation = centre, rotation: local Y the
// capsule axis, as KHR_implicit_shapes requires), so the body's mass, given in the joint frame, is re-expressed in
// that frame: the centre of mass rotated back, the principal orientation composed with the inverse rotation.
Quat quatMultiply(Quat a, Quat b) {
    return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}

struct PrimitiveFrame {
    Vec3 center;
    Quat rotation;
};

PrimitiveFrame primitiveFrame(const Primitive& shape) {
    PrimitiveFrame frame;
    std::visit(
        [&](const auto& p) {
            frame.center = p.center;
            if constexpr (!std::is_same_v<std::decay_t<decltype(p)>, SphereShape>) frame.rotation = p.rotation;
        },
        shape);
    return frame;
}

MassProperties massInShapeFrame(const MassProperties& mass, const PrimitiveFrame& frame) {
    MassProperties local = mass;
    const Quat inverse{-frame.rotation.x, -frame.rotation.y, -frame.rotation.z, frame.rotation.w};
    const Mat4 r = composeTrs({}, inverse, {1, 1, 1});
    local.center_of_mass = transformPoint(r, mass.center_of_mass - frame.center);
    Quat q = quatMultiply(inverse, mass.principal_orientation);
    if (q.w < 0) q = {-q.x, -q.y, -q.z, -q.w};
    local.principal_orientation = q;
    return local;
}

// Sphere {radius} and box {size}, which KHR_implicit_shapes and OMI_physics_shape write alike; false for capsules.
bool sphereOrBoxShape(const Primitive& shape, Json& out) {
    if (const auto* s = std::get_if<SphereShape>(&shape)) {
        out["type"] = "sphere";
        out["sphere"] = Json::object({{"radius", s->radius}});
        return true;
    }
    if (const auto* b = std::get_if<BoxShape>(&shape)) {
        out["type"] = "box";
        out["box"] = Json::object({{"size", vec3Json(b->half_extents * 2.0)}});
        return true;
    }
    return false;
}

// The KHR_implicit_shapes shape object (a tapered capsule is a capsule with radiusTop != radiusBottom).
Json khrImplicitShape(const Primitive& shape) {
    Json out = Json::object();
    if (sphereOrBoxShape(shape, out)) return out;
    if (const auto* c = std::get_if<CapsuleShape>(&shape)) {
        out["type"] = "capsule";
        out["capsule"] =
            Json::object({{"height", 2 * c->half_height}, {"radiusBottom", c->radius}, {"radiusTop", c->radius}});
    } else {
        const auto& t = std::get<TaperedCapsuleShape>(shape);
        out["type"] = "capsule";
        out["capsule"] = Json::object(
            {{"height", 2 * t.half_height}, {"radiusBottom", t.radius_bottom}, {"radiusTop", t.radius_top}});
    }
    return out;
}

// The OMI_physics_shape object: sphere {radius}, box {size}, capsule {radius, height = the FULL height, caps
// included, as Godot's CapsuleShape3D}. OMI has no tapered capsule: it gets the capsule of the larger radius on
// the same segment, which contains it (conservative, looser than the KHR shape).
Json omiShape(const Primitive& shape) {
    Json out = Json::object();
    if (!sphereOrBoxShape(shape, out)) {
        double half_height = 0, radius = 0;
        if (const auto* c = std::get_if<CapsuleShape>(&shape)) {
            half_height = c->half_height, radius = c->radius;
        } else {
            const auto& t = std::get<TaperedCapsuleShape>(shape);
            half_height = t.half_height, radius = std::max(t.radius_top, t.radius_bottom);
        }
        out["type"] = "capsule";
        out["capsule"] = Json::object({{"radius", radius}, {"height", 2 * (half_height + radius)}});
    }
    return out;
}

}  // namespace

namespace {

Result<GltfPhysicsOutput> writeGltfPhysicsUnguarded(const ProxyDocument& document,
                                                    const std::filesystem::path& input_path,
                                                    std::string_view input_bytes,
                                                    const std::filesystem::path& output_path,
                                                    const GltfPhysicsSettings& settings,
                                                    const std::map<size_t, std::string>* loaded_buffers) {
    const std::string file = input_path.string();
    const std::string out_ext = lowerExtension(output_path);
    if (out_ext != ".glb" && out_ext != ".gltf")
        return makeError(ErrorKind::Usage, output_path.string(), {}, "a glTF output must end in .gltf or .glb",
                         "bad-output");
    const bool out_glb = out_ext == ".glb";
    const bool want_khr = settings.flavor != PhysicsFlavor::Omi;
    const bool want_omi = settings.flavor != PhysicsFlavor::Khr;

    auto container = splitGltfContainer(input_bytes, file);
    if (!container) return container.error();
    if (Status nesting = checkJsonNesting(container->json, file, "JSON"); !nesting) return nesting.error();
    Json root;
    try {
        root = Json::parse(container->json);
    } catch (const Json::exception& e) {
        return makeError(ErrorKind::InvalidInput, file, "JSON", std::string("not valid JSON: ") + e.what(), "bad-json");
    }
    if (!root.is_object())
        return makeError(ErrorKind::InvalidInput, file, "JSON", "the root is not an object", "bad-json");
    // A cooked file cooked again: its earlier bodies go first, so it gets one set (the new one), not two.
    PreviousCookRemoval previous = removePreviousCook(root);
    if (previous.buffer0_length && container->bin && *previous.buffer0_length <= container->bin->size())
        container->bin->resize(*previous.buffer0_length);

    // The top-level members we change are moved out into locals and put back at the end: references into an
    // ordered_json object do not survive inserting a key into it (its storage is a vector).
    TopLevel top(root);
    Json& nodes = top.array("nodes");
    const size_t input_node_count = nodes.size();
    const size_t body_count = document.bodies.size();
    for (size_t b = 0; b < body_count; ++b) {
        const ProxyBody& body = document.bodies[b];
        const std::string where = "body " + std::to_string(b) + " '" + body.name + "'";
        if (body.node < 0 || static_cast<size_t>(body.node) >= input_node_count || !nodes[body.node].is_object())
            return makeError(ErrorKind::InvalidInput, file, where,
                             "joint node " + std::to_string(body.node) + " is not a node of the input", "bad-index");
        if (body.shapes.empty() && !body.primitive)
            return makeError(ErrorKind::Processing, {}, where, "the body has no shape", "bad-hull");
        if (body.shapes.size() > 1)
            return makeError(ErrorKind::Unsupported, {}, where,
                             "bodies with more than one shape cannot be written to glTF yet", "compound-body");
    }
    // Disabled partners per body.
    std::vector<std::set<int>> partners(body_count);
    for (const auto& [i, j] : document.disabled_collisions) {
        if (i < 0 || j < 0 || static_cast<size_t>(i) >= body_count || static_cast<size_t>(j) >= body_count || i == j)
            return makeError(ErrorKind::Processing, {}, "disabled collisions",
                             "pair (" + std::to_string(i) + ", " + std::to_string(j) + ") does not name two bodies",
                             "bad-index");
        partners[static_cast<size_t>(i)].insert(j);
        partners[static_cast<size_t>(j)].insert(i);
    }

    // --- binary data -------------------------------------------------------------------------------------------
    std::vector<HullMesh> hulls;
    for (size_t b = 0; b < body_count; ++b) {
        const std::string body_where = "body " + std::to_string(b) + " '" + document.bodies[b].name + "'";
        Result<HullMesh> mesh = makeError(ErrorKind::Processing, {}, body_where, "no shape", "bad-hull");
        if (document.bodies[b].primitive) {
            // A display mesh of the primitive in its own frame (the collider node's); the collider is the shape.
            auto display = primitiveMeshLocal(*document.bodies[b].primitive);
            if (!display) return display.error();
            mesh = triangulateHull(*display, body_where);
        } else {
            mesh = triangulateHull(document.bodies[b].shapes[0], body_where);
        }
        if (!mesh) return mesh.error();
        hulls.push_back(std::move(*mesh));
    }
    struct ViewSpec {
        size_t offset = 0, length = 0;
        int target = 0;  // 0: none (Draco)
    };
    std::vector<ViewSpec> views;
    std::string blob;
    auto addView = [&](const std::string& bytes, int target) {
        padTo4(blob);
        views.push_back({blob.size(), bytes.size(), target});
        blob += bytes;
        return views.size() - 1;
    };
    struct BodyData {
        size_t position_view = 0, index_view = 0, draco_view = 0;
        int index_type = kUnsignedInt;
        DracoEncodedMesh draco;
    };
    std::vector<BodyData> data(body_count);
    const bool draco = static_cast<bool>(settings.draco_encoder);
    for (size_t b = 0; b < body_count; ++b) {
        const HullMesh& h = hulls[b];
        BodyData& d = data[b];
        if (draco) {
            auto encoded = settings.draco_encoder(h.positions, h.indices);
            if (!encoded)
                return makeError(encoded.error().kind, {},
                                 "body " + std::to_string(b) + " '" + document.bodies[b].name + "'",
                                 "Draco encoding failed: " + encoded.error().what, encoded.error().code);
            d.draco = std::move(*encoded);
            d.draco_view = addView(d.draco.bytes, 0);
            continue;
        }
        std::string bytes;
        appendRaw(bytes, h.positions.data(), h.positions.size());
        d.position_view = addView(bytes, kArrayBuffer);
        bytes.clear();
        const size_t vertex_count = h.positions.size() / 3;
        if (vertex_count <= 65535) {
            std::vector<uint16_t> narrow(h.indices.begin(), h.indices.end());
            appendRaw(bytes, narrow.data(), narrow.size());
            d.index_type = kUnsignedShort;
        } else {
            appendRaw(bytes, h.indices.data(), h.indices.size());
        }
        d.index_view = addView(bytes, kElementArrayBuffer);
    }
    padTo4(blob);

    // --- buffers -----------------------------------------------------------------------------------------------
    const std::filesystem::path in_folder = input_path.parent_path().empty() ? "." : input_path.parent_path();
    const std::filesystem::path out_folder = output_path.parent_path().empty() ? "." : output_path.parent_path();
    const std::string stem = output_path.stem().string();
    Json& buffers = top.array("buffers");
    GltfPhysicsOutput result;
    std::optional<std::string> out_bin;  // GLB BIN chunk
    std::vector<GltfOutputFile> side_files;
    size_t our_buffer = 0, our_base = 0;
    // buffers[0] without a uri is the GLB BIN chunk.
    const bool buffer0_is_bin = !buffers.empty() && buffers[0].is_object() && !buffers[0].contains("uri");
    if (buffer0_is_bin && !container->bin)
        return makeError(ErrorKind::InvalidInput, file, "buffer 0", "has no uri but the file has no GLB BIN chunk",
                         "bad-buffer");
    for (size_t i = 0; i < buffers.size(); ++i) {
        if (!buffers[i].is_object())
            return makeError(ErrorKind::InvalidInput, file, "buffer " + std::to_string(i), "is not an object",
                             "bad-buffer");
        if (buffers[i].contains("uri") && !buffers[i]["uri"].is_string())
            return makeError(ErrorKind::InvalidInput, file, "buffer " + std::to_string(i), "uri is not a string",
                             "bad-buffer");
    }
    if (out_glb) {
        std::string bin;
        if (buffers.empty()) {
            if (!blob.empty()) buffers.push_back(Json::object());
        } else if (buffer0_is_bin) {
            bin = *container->bin;
        } else {
            const std::string uri = buffers[0]["uri"].get<std::string>();
            if (isDataUri(uri)) {
                std::string why;
                if (!decodeDataUri(uri, bin, &why))
                    return makeError(ErrorKind::InvalidInput, file, "buffer 0", "data: URI " + why, "bad-uri");
            } else if (loaded_buffers) {
                // The bytes loadScene read and checked for this buffer: never re-read with other URI rules.
                const auto it = loaded_buffers->find(0);
                if (it == loaded_buffers->end())
                    return makeError(ErrorKind::InvalidInput, file, "buffer 0", "its data was not loaded",
                                     "bad-buffer");
                bin = it->second;
            } else {
                auto read = readConfined(uri, in_folder, allowedRoots(file, {}), file, "buffer 0");
                if (!read) return read.error();
                bin = std::move(read->bytes);
            }
            buffers[0].erase("uri");
        }
        if (buffers[0].contains("byteLength") && buffers[0]["byteLength"].is_number_unsigned()) {
            const auto declared = buffers[0]["byteLength"].get<uint64_t>();
            if (declared > bin.size())
                return makeError(ErrorKind::InvalidInput, file, "buffer 0",
                                 "byteLength " + std::to_string(declared) + " exceeds its " +
                                     std::to_string(bin.size()) + " bytes of data",
                                 "bad-buffer");
        }
        padTo4(bin);
        our_buffer = 0;
        our_base = bin.size();
        bin += blob;
        if (!buffers.empty()) {
            buffers[0]["byteLength"] = bin.size();
            out_bin = std::move(bin);
        }
        for (size_t i = 1; i < buffers.size(); ++i)
            if (buffers[i].contains("uri"))
                buffers[i]["uri"] = rebaseUri(buffers[i]["uri"].get<std::string>(), in_folder, out_folder);
    } else {
        for (size_t i = 0; i < buffers.size(); ++i) {
            if (i == 0 && buffer0_is_bin) {
                const std::string name = stem + ".bin";
                side_files.push_back({out_folder / name, *container->bin});
                buffers[0]["uri"] = pathToUri(name);
                continue;
            }
            if (buffers[i].contains("uri"))
                buffers[i]["uri"] = rebaseUri(buffers[i]["uri"].get<std::string>(), in_folder, out_folder);
        }
        const std::string name = stem + ".physics.bin";
        our_buffer = buffers.size();
        our_base = 0;
        if (!blob.empty()) {
            Json buffer = Json::object();
            buffer["byteLength"] = blob.size();
            buffer["uri"] = pathToUri(name);
            buffer["name"] = "proxycook physics";
            buffers.push_back(std::move(buffer));
            side_files.push_back({out_folder / name, blob});
        }
    }
    if (root.contains("images") && root["images"].is_array())
        for (Json& image : root["images"])
            if (image.is_object() && image.contains("uri") && image["uri"].is_string())
                image["uri"] = rebaseUri(image["uri"].get<std::string>(), in_folder, out_folder);

    // --- bufferViews and accessors -----------------------------------------------------------------------------
    Json& buffer_views = top.array("bufferViews");
    const size_t first_view = buffer_views.size();
    for (const ViewSpec& v : views) {
        Json view = Json::object();
        view["buffer"] = our_buffer;
        view["byteOffset"] = our_base + v.offset;
        view["byteLength"] = v.length;
        if (v.target) view["target"] = v.target;
        buffer_views.push_back(std::move(view));
    }
    Json& accessors = top.array("accessors");
    std::vector<std::pair<size_t, size_t>> body_accessors;  // POSITION, indices
    for (size_t b = 0; b < body_count; ++b) {
        const HullMesh& h = hulls[b];
        const BodyData& d = data[b];
        Json position = Json::object();
        Json indices = Json::object();
        if (draco) {
            position["componentType"] = kFloat;
            position["count"] = d.draco.vertex_count;
            position["type"] = "VEC3";
            const bool bounds = d.draco.decoded_min.size() == 3 && d.draco.decoded_max.size() == 3;
            position["min"] = bounds ? Json(d.draco.decoded_min) : Json(h.min);
            position["max"] = bounds ? Json(d.draco.decoded_max) : Json(h.max);
            indices["componentType"] = d.draco.vertex_count <= 65535 ? kUnsignedShort : kUnsignedInt;
            indices["count"] = d.draco.index_count;
            indices["type"] = "SCALAR";
        } else {
            position["bufferView"] = first_view + d.position_view;
            position["componentType"] = kFloat;
            position["count"] = h.positions.size() / 3;
            position["type"] = "VEC3";
            position["min"] = h.min;
            position["max"] = h.max;
            indices["bufferView"] = first_view + d.index_view;
            indices["componentType"] = d.index_type;
            indices["count"] = h.indices.size();
            indices["type"] = "SCALAR";
        }
        body_accessors.emplace_back(accessors.size(), accessors.size() + 1);
        accessors.push_back(std::move(position));
        accessors.push_back(std::move(indices));
    }

    // --- meshes ------------------------------------------------------------------------------------------------
    Json& meshes = top.array("meshes");
    const size_t first_mesh = meshes.size();
    for (size_t b = 0; b < body_count; ++b) {
        Json primitive = Json::object();
        primitive["attributes"] = Json::object({{"POSITION", body_accessors[b].first}});
        primitive["indices"] = body_accessors[b].second;
        primitive["mode"] = kTriangles;
        if (draco) {
            Json ext = Json::object();
            ext["bufferView"] = first_view + data[b].draco_view;
            ext["attributes"] = Json::object({{"POSITION", data[b].draco.position_attribute_id}});
            primitive["extensions"] = Json::object({{kDraco, std::move(ext)}});
        }
        Json mesh = Json::object();
        mesh["name"] = nodeBaseName(document.bodies[b]) + "_hull";
        mesh["primitives"] = Json::array({std::move(primitive)});
        meshes.push_back(std::move(mesh));
    }

    // --- document-level extensions -----------------------------------------------------------------------------
    const std::vector<std::string> systems = systemNames(document);
    const bool any_pairs = !document.disabled_collisions.empty();
    int first_filter = 0;
    int filters_added = 0;
    if (want_khr) {
        // The root object is always written, even with no filters: the reference Blender add-on finds no bodies in
        // a file without it.
        objectMember(top.object("extensions"), kKhrPhysics);
    }
    if (want_khr && any_pairs) {
        Json& khr = objectMember(top.object("extensions"), kKhrPhysics);
        Json& filters = arrayMember(khr, "collisionFilters");
        first_filter = static_cast<int>(filters.size());
        for (size_t b = 0; b < body_count; ++b) {
            Json filter = Json::object();
            filter["collisionSystems"] = Json::array({systems[b]});
            if (!partners[b].empty()) {
                Json not_with = Json::array();
                for (int p : partners[b])
                    not_with.push_back(systems[static_cast<size_t>(p)]);
                filter["notCollideWithSystems"] = std::move(not_with);
            }
            filters.push_back(std::move(filter));
            ++filters_added;
        }
    }
    int first_shape = 0;
    if (want_omi) {
        Json& omi = objectMember(top.object("extensions"), kOmiShape);
        Json& shapes = arrayMember(omi, "shapes");
        first_shape = static_cast<int>(shapes.size());
        for (size_t b = 0; b < body_count; ++b) {
            Json shape = Json::object();
            shape["type"] = "convex";
            shape["convex"] = Json::object({{"mesh", first_mesh + b}});
            if (document.bodies[b].primitive) shape = omiShape(*document.bodies[b].primitive);
            shapes.push_back(std::move(shape));
        }
    }
    // KHR_implicit_shapes: one root shape per primitive body, in body order.
    std::vector<int> implicit_shape(body_count, -1);
    bool any_primitive = false;
    for (size_t b = 0; b < body_count; ++b)
        any_primitive = any_primitive || document.bodies[b].primitive.has_value();
    if (want_khr && any_primitive) {
        Json& shapes = arrayMember(objectMember(top.object("extensions"), kKhrImplicitShapes), "shapes");
        for (size_t b = 0; b < body_count; ++b) {
            if (!document.bodies[b].primitive) continue;
            implicit_shape[b] = static_cast<int>(shapes.size());
            shapes.push_back(khrImplicitShape(*document.bodies[b].primitive));
        }
    }

    // --- nodes -------------------------------------------------------------------------------------------------
    const size_t first_node = nodes.size();
    const bool helper_nodes = want_khr && settings.collider_ref == ColliderRef::Node;
    const bool hidden = settings.mesh_on_collider_node && settings.hide_collider_meshes;
    for (size_t b = 0; b < body_count; ++b) {
        const ProxyBody& body = document.bodies[b];
        const size_t mesh_index = first_mesh + b;
        Json node = Json::object();
        node["name"] = nodeBaseName(body) + "_collider";
        if (settings.mesh_on_collider_node) node["mesh"] = mesh_index;
        // A ragdoll's bodies carry their stabilised masses in the glTF (the proxy JSON keeps both).
        const MassProperties& exact_or_stabilized = body.stabilized_mass ? *body.stabilized_mass : body.mass;
        MassProperties mass = exact_or_stabilized;
        if (body.primitive) {
            const PrimitiveFrame frame = primitiveFrame(*body.primitive);
            node["translation"] = vec3Json(frame.center);
            const Quat& q = frame.rotation;
            node["rotation"] =
                Json::array({q.x == 0 ? 0.0 : q.x, q.y == 0 ? 0.0 : q.y, q.z == 0 ? 0.0 : q.z, q.w == 0 ? 0.0 : q.w});
            mass = massInShapeFrame(exact_or_stabilized, frame);
        }
        Json extensions = Json::object();
        if (want_khr) {
            Json motion = Json::object();
            motion["isKinematic"] = settings.motion == BodyMotion::Kinematic;
            addMassFields(motion, mass);
            Json geometry = Json::object();
            if (body.primitive) {
                geometry["shape"] = implicit_shape[b];
            } else {
                geometry["convexHull"] = true;
                if (helper_nodes)
                    geometry["node"] = first_node + body_count + b;
                else
                    geometry["mesh"] = mesh_index;
            }
            Json collider = Json::object();
            collider["geometry"] = std::move(geometry);
            if (any_pairs) collider["collisionFilter"] = first_filter + static_cast<int>(b);
            Json khr = Json::object();
            khr["motion"] = std::move(motion);
            khr["collider"] = std::move(collider);
            extensions[kKhrPhysics] = std::move(khr);
        }
        if (want_omi) {
            Json motion = Json::object();
            motion["type"] = settings.motion == BodyMotion::Kinematic ? "kinematic" : "dynamic";
            addMassFields(motion, mass);
            Json omi = Json::object();
            omi["motion"] = std::move(motion);
            omi["collider"] = Json::object({{"shape", first_shape + static_cast<int>(b)}});
            extensions[kOmiBody] = std::move(omi);
        }
        if (hidden) extensions[kNodeVisibility] = Json::object({{"visible", false}});
        node["extensions"] = std::move(extensions);
        nodes.push_back(std::move(node));
    }
    if (helper_nodes) {
        for (size_t b = 0; b < body_count; ++b) {
            Json node = Json::object();
            node["name"] = nodeBaseName(document.bodies[b]) + "_hull";
            node["mesh"] = first_mesh + b;
            nodes.push_back(std::move(node));
        }
    }
    for (size_t b = 0; b < body_count; ++b) {
        Json& joint = nodes[static_cast<size_t>(document.bodies[b].node)];
        arrayMember(joint, "children").push_back(first_node + b);
    }
    if (want_khr && settings.motion == BodyMotion::Dynamic)
        appendRagdollJoints(document, nodes, first_node, objectMember(top.object("extensions"), kKhrPhysics));

    // --- extension lists ---------------------------------------------------------------------------------------
    Json& used = top.array("extensionsUsed");
    std::vector<std::string>& added = result.summary.extensions_added;
    if (want_khr) addUnique(used, kKhrPhysics, &added);
    if (want_khr && any_primitive) addUnique(used, kKhrImplicitShapes, &added);
    if (want_omi) {
        addUnique(used, kOmiBody, &added);
        addUnique(used, kOmiShape, &added);
    }
    if (hidden && body_count > 0) addUnique(used, kNodeVisibility, &added);
    if (draco && body_count > 0) {
        addUnique(used, kDraco, &added);
        addUnique(top.array("extensionsRequired"), kDraco, nullptr);
    }
    top.putBack();

    if (!settings.generator.empty()) {
        Json& asset = objectMember(root, "asset");
        std::string generator = asset.contains("generator") && asset["generator"].is_string()
                                    ? asset["generator"].get<std::string>() + "; "
                                    : std::string();
        asset["generator"] = generator + settings.generator;
    }

    // --- serialise ---------------------------------------------------------------------------------------------
    std::string text;
    try {
        const int indent = !out_glb && settings.indent_gltf ? 2 : -1;
        text = root.dump(indent, ' ', false, Json::error_handler_t::replace);
        if (!out_glb) text += "\n";
    } catch (const Json::exception& e) {
        return makeError(ErrorKind::Processing, output_path.string(), {}, std::string("cannot serialise: ") + e.what(),
                         "serialise");
    }
    if (out_glb)
        result.files.push_back({output_path, joinGlb(text, out_bin)});
    else
        result.files.push_back({output_path, std::move(text)});
    for (GltfOutputFile& f : side_files)
        result.files.push_back(std::move(f));

    result.summary.previous_bodies_removed = previous.bodies_removed;
    result.summary.warnings = std::move(previous.warnings);
    result.summary.bodies_written = static_cast<int>(body_count);
    result.summary.first_new_node = static_cast<int>(first_node);
    result.summary.first_new_mesh = static_cast<int>(first_mesh);
    result.summary.collision_filters = filters_added;
    return result;
}

}  // namespace

Result<GltfPhysicsOutput> writeGltfPhysics(const ProxyDocument& document, const std::filesystem::path& input_path,
                                           std::string_view input_bytes, const std::filesystem::path& output_path,
                                           const GltfPhysicsSettings& settings,
                                           const std::map<size_t, std::string>* loaded_buffers) {
    // The input is only checked where we use it; a member of an unexpected type elsewhere (a node that is not an
    // object, a string index) surfaces as nlohmann's type_error, which is reported, never thrown on.
    try {
        return writeGltfPhysicsUnguarded(document, input_path, input_bytes, output_path, settings, loaded_buffers);
    } catch (const nlohmann::ordered_json::exception& e) {
        return makeError(ErrorKind::InvalidInput, input_path.string(), "JSON",
                         std::string("unexpected value type: ") + e.what(), "bad-json");
    }
}

}  // namespace proxycook
