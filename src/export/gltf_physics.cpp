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
#include "export/gltf_joints.h"
#include "export/gltf_physics.h"
#include "export/previous_cook.h"
#include "io/gltf_container.h"

namespace proxycook {

namespace {

using Json = nlohmann::ordered_json;
using namespace gltf_detail;
using namespace gltf_container;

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

// --- writer state ------------------------------------------------------------------------------------------------
// Everything the sections below share: the settings, the parsed input, the blob of new binary data, and the index
// bases of what each section appended (later sections refer to them). One writeGltfPhysics call owns one state.

struct ViewSpec {
    size_t offset = 0, length = 0;  // bytes into the blob
    int target = 0;                 // 0: none (Draco)
};

struct BodyData {
    size_t position_view = 0, index_view = 0, draco_view = 0;  // into WriterState::views
    int index_type = kUnsignedInt;
    DracoEncodedMesh draco;
};

struct WriterState {
    WriterState(const ProxyDocument& document_, const std::filesystem::path& input_path_,
                const std::filesystem::path& output_path_, const GltfPhysicsSettings& settings_,
                const std::map<size_t, std::string>* loaded_buffers_)
        : document(document_),
          settings(settings_),
          input_path(input_path_),
          output_path(output_path_),
          loaded_buffers(loaded_buffers_),
          file(input_path_.string()),
          body_count(document_.bodies.size()),
          want_khr(settings_.flavor != PhysicsFlavor::Omi),
          want_omi(settings_.flavor != PhysicsFlavor::Khr),
          draco(static_cast<bool>(settings_.draco_encoder)),
          helper_nodes(want_khr && settings_.collider_ref == ColliderRef::Node),
          hidden(settings_.mesh_on_collider_node && settings_.hide_collider_meshes),
          any_pairs(!document_.disabled_collisions.empty()) {}
    WriterState(const WriterState&) = delete;  // `top` refers to `root`
    WriterState& operator=(const WriterState&) = delete;

    const ProxyDocument& document;
    const GltfPhysicsSettings& settings;
    const std::filesystem::path& input_path;
    const std::filesystem::path& output_path;
    const std::map<size_t, std::string>* loaded_buffers;
    const std::string file;  // the input as the user named it, for errors
    const size_t body_count;
    const bool want_khr, want_omi, draco, helper_nodes, hidden, any_pairs;
    bool out_glb = false;
    bool any_primitive = false;

    // parseInput
    GltfContainer container;
    Json root;
    PreviousCookRemoval previous;
    // The top-level members we change are moved out of `root` and put back at the end: references into an
    // ordered_json object do not survive inserting a key into it (its storage is a vector). New members are
    // appended in first-use order, so the sections must keep taking them in the order they do.
    TopLevel top{root};
    size_t input_node_count = 0;

    // checkBodies: disabled partners per body
    std::vector<std::set<int>> partners;

    // appendBinaryData: the new binary data (each view 4-byte aligned) and where each body's views are
    std::vector<HullMesh> hulls;
    std::vector<ViewSpec> views;
    std::string blob;
    std::vector<BodyData> data;

    // placeBuffers: the buffer holding the blob and the blob's offset in it; the GLB BIN chunk; side files
    size_t our_buffer = 0, our_base = 0;
    std::optional<std::string> out_bin;
    std::vector<GltfOutputFile> side_files;

    // appendViewsAndAccessors, appendMeshes
    size_t first_view = 0;
    std::vector<std::pair<size_t, size_t>> body_accessors;  // POSITION, indices
    size_t first_mesh = 0;

    // appendDocumentExtensions
    int first_filter = 0, filters_added = 0, first_shape = 0;
    std::vector<int> implicit_shape;  // KHR_implicit_shapes index per body, -1 for hull bodies

    // appendNodes
    size_t first_node = 0;

    GltfPhysicsOutput result;
};

// --- input checks ------------------------------------------------------------------------------------------------
// Every member of the input the writer reads, appends to or indexes, checked before any of it is touched, so that
// a malformed input is an Error (where = its JSON pointer) and never an exception from nlohmann's typed access.
// loadScene checks most of this already; re-cooks and the fuzz target call the writer on their own.

Error memberError(const std::string& file, const std::string& pointer, const std::string& what) {
    return makeError(ErrorKind::InvalidInput, file, pointer, what, "bad-member");
}

// An optional member of `parent`: absent is fine, present must be of the given kind.
Status checkKind(const Json& parent, const char* key, Json::value_t kind, const std::string& file,
                 const std::string& pointer) {
    const auto it = parent.find(key);
    if (it == parent.end() || it->type() == kind) return Ok{};
    return memberError(file, pointer + "/" + key,
                       kind == Json::value_t::array ? "is not an array" : "is not an object");
}

Status checkStringArray(const Json& root, const char* key, const std::string& file) {
    if (Status s = checkKind(root, key, Json::value_t::array, file, ""); !s) return s;
    if (!root.contains(key)) return Ok{};
    const Json& names = root[key];
    for (size_t i = 0; i < names.size(); ++i)
        if (!names[i].is_string())
            return memberError(file, "/" + std::string(key) + "/" + std::to_string(i), "is not a string");
    return Ok{};
}

// A document-level extension object we append to, and the arrays in it we append to.
Status checkExtensionObject(const Json& extensions, const char* name, std::initializer_list<const char*> arrays,
                            const std::string& file) {
    const std::string pointer = "/extensions";
    if (Status s = checkKind(extensions, name, Json::value_t::object, file, pointer); !s) return s;
    if (!extensions.contains(name)) return Ok{};
    for (const char* key : arrays)
        if (Status s = checkKind(extensions[name], key, Json::value_t::array, file, pointer + "/" + name); !s) return s;
    return Ok{};
}

Status checkInputMembers(const Json& root, const std::string& file) {
    for (const char* key : {"nodes", "meshes", "buffers", "bufferViews", "accessors", "images"})
        if (Status s = checkKind(root, key, Json::value_t::array, file, ""); !s) return s;
    for (const char* key : {"extensions", "asset"})
        if (Status s = checkKind(root, key, Json::value_t::object, file, ""); !s) return s;
    for (const char* key : {"extensionsUsed", "extensionsRequired"})
        if (Status s = checkStringArray(root, key, file); !s) return s;

    if (root.contains("nodes")) {
        const Json& nodes = root["nodes"];
        for (size_t n = 0; n < nodes.size(); ++n) {
            const std::string pointer = "/nodes/" + std::to_string(n);
            if (!nodes[n].is_object()) return memberError(file, pointer, "is not an object");
            if (Status s = checkKind(nodes[n], "children", Json::value_t::array, file, pointer); !s) return s;
            if (!nodes[n].contains("children")) continue;
            const Json& children = nodes[n]["children"];
            for (size_t c = 0; c < children.size(); ++c)
                if (!children[c].is_number_unsigned() || children[c].get<uint64_t>() >= nodes.size())
                    return memberError(file, pointer + "/children/" + std::to_string(c), "is not the index of a node");
        }
    }
    if (root.contains("buffers")) {
        const Json& buffers = root["buffers"];
        for (size_t i = 0; i < buffers.size(); ++i) {
            const std::string pointer = "/buffers/" + std::to_string(i);
            if (!buffers[i].is_object()) return memberError(file, pointer, "is not an object");
            if (buffers[i].contains("byteLength") && !buffers[i]["byteLength"].is_number_unsigned())
                return memberError(file, pointer + "/byteLength", "is not a non-negative integer");
        }
    }
    if (root.contains("images")) {
        const Json& images = root["images"];
        for (size_t i = 0; i < images.size(); ++i) {
            const std::string pointer = "/images/" + std::to_string(i);
            if (!images[i].is_object()) return memberError(file, pointer, "is not an object");
            if (images[i].contains("uri") && !images[i]["uri"].is_string())
                return memberError(file, pointer + "/uri", "is not a string");
        }
    }
    if (root.contains("extensions")) {
        const Json& extensions = root["extensions"];
        if (Status s = checkExtensionObject(extensions, kKhrPhysics, {"collisionFilters", "physicsJoints"}, file); !s)
            return s;
        if (Status s = checkExtensionObject(extensions, kKhrImplicitShapes, {"shapes"}, file); !s) return s;
        if (Status s = checkExtensionObject(extensions, kOmiShape, {"shapes"}, file); !s) return s;
    }
    if (root.contains("asset") && root["asset"].contains("generator") && !root["asset"]["generator"].is_string())
        return memberError(file, "/asset/generator", "is not a string");
    return Ok{};
}

// --- input -------------------------------------------------------------------------------------------------------
// The container split, the JSON parsed and checked, and an earlier proxycook cook of it taken out.
Status parseInput(WriterState& s, std::string_view input_bytes) {
    const std::string out_ext = lowerExtension(s.output_path);
    if (out_ext != ".glb" && out_ext != ".gltf")
        return makeError(ErrorKind::Usage, s.output_path.string(), {}, "a glTF output must end in .gltf or .glb",
                         "bad-output");
    s.out_glb = out_ext == ".glb";

    auto container = splitGltfContainer(input_bytes, s.file);
    if (!container) return container.error();
    s.container = std::move(*container);
    if (Status nesting = checkJsonNesting(s.container.json, s.file, "JSON"); !nesting) return nesting.error();
    try {
        s.root = Json::parse(s.container.json);
    } catch (const Json::exception& e) {
        // The parser's own message says where; a parse error is reported here, never passed on.
        return makeError(ErrorKind::InvalidInput, s.file, "JSON", std::string("not valid JSON: ") + e.what(),
                         "bad-json");
    }
    if (!s.root.is_object())
        return makeError(ErrorKind::InvalidInput, s.file, "JSON", "the root is not an object", "bad-json");
    if (Status members = checkInputMembers(s.root, s.file); !members) return members;
    // A cooked file cooked again: its earlier bodies go first, so it gets one set (the new one), not two.
    s.previous = removePreviousCook(s.root);
    if (s.previous.buffer0_length && s.container.bin && *s.previous.buffer0_length <= s.container.bin->size())
        s.container.bin->resize(*s.previous.buffer0_length);
    return Ok{};
}

// --- bodies ------------------------------------------------------------------------------------------------------
// What the document must satisfy: joint nodes of the input, one shape per body, disabled pairs naming two bodies.
Status checkBodies(WriterState& s) {
    Json& nodes = s.top.array("nodes");
    s.input_node_count = nodes.size();
    for (size_t b = 0; b < s.body_count; ++b) {
        const ProxyBody& body = s.document.bodies[b];
        const std::string where = "body " + std::to_string(b) + " '" + body.name + "'";
        if (body.node < 0 || static_cast<size_t>(body.node) >= s.input_node_count ||
            !nodes[static_cast<size_t>(body.node)].is_object())
            return makeError(ErrorKind::InvalidInput, s.file, where,
                             "joint node " + std::to_string(body.node) + " is not a node of the input", "bad-index");
        if (body.shapes.empty() && !body.primitive)
            return makeError(ErrorKind::Processing, {}, where, "the body has no shape", "bad-hull");
        if (body.shapes.size() > 1)
            return makeError(ErrorKind::Unsupported, {}, where,
                             "bodies with more than one shape cannot be written to glTF yet", "compound-body");
        s.any_primitive = s.any_primitive || body.primitive.has_value();
    }
    s.partners.assign(s.body_count, {});
    for (const auto& [i, j] : s.document.disabled_collisions) {
        if (i < 0 || j < 0 || static_cast<size_t>(i) >= s.body_count || static_cast<size_t>(j) >= s.body_count ||
            i == j)
            return makeError(ErrorKind::Processing, {}, "disabled collisions",
                             "pair (" + std::to_string(i) + ", " + std::to_string(j) + ") does not name two bodies",
                             "bad-index");
        s.partners[static_cast<size_t>(i)].insert(j);
        s.partners[static_cast<size_t>(j)].insert(i);
    }
    return Ok{};
}

// --- binary data -------------------------------------------------------------------------------------------------
// Per body: float32 positions + uint16/uint32 indices, or one Draco bufferView; the blob ends padded to 4.
Status appendBinaryData(WriterState& s) {
    for (size_t b = 0; b < s.body_count; ++b) {
        const std::string body_where = "body " + std::to_string(b) + " '" + s.document.bodies[b].name + "'";
        Result<HullMesh> mesh = makeError(ErrorKind::Processing, {}, body_where, "no shape", "bad-hull");
        if (s.document.bodies[b].primitive) {
            // A display mesh of the primitive in its own frame (the collider node's); the collider is the shape.
            auto display = primitiveMeshLocal(*s.document.bodies[b].primitive);
            if (!display) return display.error();
            mesh = triangulateHull(*display, body_where);
        } else {
            mesh = triangulateHull(s.document.bodies[b].shapes[0], body_where);
        }
        if (!mesh) return mesh.error();
        s.hulls.push_back(std::move(*mesh));
    }
    auto addView = [&s](const std::string& bytes, int target) {
        padTo4(s.blob);
        s.views.push_back({s.blob.size(), bytes.size(), target});
        s.blob += bytes;
        return s.views.size() - 1;
    };
    s.data.resize(s.body_count);
    for (size_t b = 0; b < s.body_count; ++b) {
        const HullMesh& h = s.hulls[b];
        BodyData& d = s.data[b];
        if (s.draco) {
            auto encoded = s.settings.draco_encoder(h.positions, h.indices);
            if (!encoded)
                return makeError(encoded.error().kind, {},
                                 "body " + std::to_string(b) + " '" + s.document.bodies[b].name + "'",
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
    padTo4(s.blob);
    return Ok{};
}

// --- buffers -----------------------------------------------------------------------------------------------------
// Where the blob goes (see gltf_physics.h, "Buffers"), and every relative buffer and image URI rebased for the
// output's folder.
Status placeBuffers(WriterState& s) {
    const std::string& file = s.file;
    const std::filesystem::path in_folder = s.input_path.parent_path().empty() ? "." : s.input_path.parent_path();
    const std::filesystem::path out_folder = s.output_path.parent_path().empty() ? "." : s.output_path.parent_path();
    const std::string stem = s.output_path.stem().string();
    Json& buffers = s.top.array("buffers");
    // buffers[0] without a uri is the GLB BIN chunk.
    const bool buffer0_is_bin = !buffers.empty() && buffers[0].is_object() && !buffers[0].contains("uri");
    if (buffer0_is_bin && !s.container.bin)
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
    if (s.out_glb) {
        std::string bin;
        if (buffers.empty()) {
            if (!s.blob.empty()) buffers.push_back(Json::object());
        } else if (buffer0_is_bin) {
            bin = *s.container.bin;
        } else {
            const std::string uri = buffers[0]["uri"].get<std::string>();  // a string: checked above
            if (isDataUri(uri)) {
                std::string why;
                if (!decodeDataUri(uri, bin, &why))
                    return makeError(ErrorKind::InvalidInput, file, "buffer 0", "data: URI " + why, "bad-uri");
            } else if (s.loaded_buffers) {
                // The bytes loadScene read and checked for this buffer: never re-read with other URI rules.
                const auto it = s.loaded_buffers->find(0);
                if (it == s.loaded_buffers->end())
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
        // byteLength, when present, is an unsigned integer (checkInputMembers); a new buffers[0] has none.
        if (!buffers.empty() && buffers[0].contains("byteLength")) {
            const auto declared = buffers[0]["byteLength"].get<uint64_t>();
            if (declared > bin.size())
                return makeError(ErrorKind::InvalidInput, file, "buffer 0",
                                 "byteLength " + std::to_string(declared) + " exceeds its " +
                                     std::to_string(bin.size()) + " bytes of data",
                                 "bad-buffer");
        }
        padTo4(bin);
        s.our_buffer = 0;
        s.our_base = bin.size();
        bin += s.blob;
        if (!buffers.empty()) {
            buffers[0]["byteLength"] = bin.size();
            s.out_bin = std::move(bin);
        }
        for (size_t i = 1; i < buffers.size(); ++i)
            if (buffers[i].contains("uri"))
                buffers[i]["uri"] = rebaseUri(buffers[i]["uri"].get<std::string>(), in_folder, out_folder);
    } else {
        for (size_t i = 0; i < buffers.size(); ++i) {
            if (i == 0 && buffer0_is_bin) {
                const std::string name = stem + ".bin";
                s.side_files.push_back({out_folder / name, *s.container.bin});
                buffers[0]["uri"] = pathToUri(name);
                continue;
            }
            if (buffers[i].contains("uri"))
                buffers[i]["uri"] = rebaseUri(buffers[i]["uri"].get<std::string>(), in_folder, out_folder);
        }
        const std::string name = stem + ".physics.bin";
        s.our_buffer = buffers.size();
        s.our_base = 0;
        if (!s.blob.empty()) {
            Json buffer = Json::object();
            buffer["byteLength"] = s.blob.size();
            buffer["uri"] = pathToUri(name);
            buffer["name"] = "proxycook physics";
            buffers.push_back(std::move(buffer));
            s.side_files.push_back({out_folder / name, s.blob});
        }
    }
    // Objects with string uris when present (checkInputMembers).
    if (s.root.contains("images"))
        for (Json& image : s.root["images"])
            if (image.contains("uri")) image["uri"] = rebaseUri(image["uri"].get<std::string>(), in_folder, out_folder);
    return Ok{};
}

// --- bufferViews and accessors -----------------------------------------------------------------------------------
void appendViewsAndAccessors(WriterState& s) {
    Json& buffer_views = s.top.array("bufferViews");
    s.first_view = buffer_views.size();
    for (const ViewSpec& v : s.views) {
        Json view = Json::object();
        view["buffer"] = s.our_buffer;
        view["byteOffset"] = s.our_base + v.offset;
        view["byteLength"] = v.length;
        if (v.target) view["target"] = v.target;
        buffer_views.push_back(std::move(view));
    }
    Json& accessors = s.top.array("accessors");
    for (size_t b = 0; b < s.body_count; ++b) {
        const HullMesh& h = s.hulls[b];
        const BodyData& d = s.data[b];
        Json position = Json::object();
        Json indices = Json::object();
        if (s.draco) {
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
            position["bufferView"] = s.first_view + d.position_view;
            position["componentType"] = kFloat;
            position["count"] = h.positions.size() / 3;
            position["type"] = "VEC3";
            position["min"] = h.min;
            position["max"] = h.max;
            indices["bufferView"] = s.first_view + d.index_view;
            indices["componentType"] = d.index_type;
            indices["count"] = h.indices.size();
            indices["type"] = "SCALAR";
        }
        s.body_accessors.emplace_back(accessors.size(), accessors.size() + 1);
        accessors.push_back(std::move(position));
        accessors.push_back(std::move(indices));
    }
}

// --- meshes ------------------------------------------------------------------------------------------------------
void appendMeshes(WriterState& s) {
    Json& meshes = s.top.array("meshes");
    s.first_mesh = meshes.size();
    for (size_t b = 0; b < s.body_count; ++b) {
        Json primitive = Json::object();
        primitive["attributes"] = Json::object({{"POSITION", s.body_accessors[b].first}});
        primitive["indices"] = s.body_accessors[b].second;
        primitive["mode"] = kTriangles;
        if (s.draco) {
            Json ext = Json::object();
            ext["bufferView"] = s.first_view + s.data[b].draco_view;
            ext["attributes"] = Json::object({{"POSITION", s.data[b].draco.position_attribute_id}});
            primitive["extensions"] = Json::object({{kDraco, std::move(ext)}});
        }
        Json mesh = Json::object();
        mesh["name"] = nodeBaseName(s.document.bodies[b]) + "_hull";
        mesh["primitives"] = Json::array({std::move(primitive)});
        meshes.push_back(std::move(mesh));
    }
}

// --- document-level extensions -----------------------------------------------------------------------------------
// KHR collision filters, OMI shapes and KHR implicit shapes, each appended to what the input has.
void appendDocumentExtensions(WriterState& s) {
    const std::vector<std::string> systems = systemNames(s.document);
    if (s.want_khr) {
        // The root object is always written, even with no filters: the reference Blender add-on finds no bodies in
        // a file without it.
        objectMember(s.top.object("extensions"), kKhrPhysics);
    }
    if (s.want_khr && s.any_pairs) {
        Json& khr = objectMember(s.top.object("extensions"), kKhrPhysics);
        Json& filters = arrayMember(khr, "collisionFilters");
        s.first_filter = static_cast<int>(filters.size());
        for (size_t b = 0; b < s.body_count; ++b) {
            Json filter = Json::object();
            filter["collisionSystems"] = Json::array({systems[b]});
            if (!s.partners[b].empty()) {
                Json not_with = Json::array();
                for (int p : s.partners[b])
                    not_with.push_back(systems[static_cast<size_t>(p)]);
                filter["notCollideWithSystems"] = std::move(not_with);
            }
            filters.push_back(std::move(filter));
            ++s.filters_added;
        }
    }
    if (s.want_omi) {
        Json& omi = objectMember(s.top.object("extensions"), kOmiShape);
        Json& shapes = arrayMember(omi, "shapes");
        s.first_shape = static_cast<int>(shapes.size());
        for (size_t b = 0; b < s.body_count; ++b) {
            Json shape = Json::object();
            shape["type"] = "convex";
            shape["convex"] = Json::object({{"mesh", s.first_mesh + b}});
            if (s.document.bodies[b].primitive) shape = omiShape(*s.document.bodies[b].primitive);
            shapes.push_back(std::move(shape));
        }
    }
    // KHR_implicit_shapes: one root shape per primitive body, in body order.
    s.implicit_shape.assign(s.body_count, -1);
    if (s.want_khr && s.any_primitive) {
        Json& shapes = arrayMember(objectMember(s.top.object("extensions"), kKhrImplicitShapes), "shapes");
        for (size_t b = 0; b < s.body_count; ++b) {
            if (!s.document.bodies[b].primitive) continue;
            s.implicit_shape[b] = static_cast<int>(shapes.size());
            shapes.push_back(khrImplicitShape(*s.document.bodies[b].primitive));
        }
    }
}

// --- nodes -------------------------------------------------------------------------------------------------------
// One collider node per body (the body's motion and collider), then the helper hull nodes, the collider nodes
// linked under their joint nodes, then the ragdoll joints' nodes.
Json colliderNode(const WriterState& s, size_t b) {
    const ProxyBody& body = s.document.bodies[b];
    const size_t mesh_index = s.first_mesh + b;
    Json node = Json::object();
    node["name"] = nodeBaseName(body) + "_collider";
    if (s.settings.mesh_on_collider_node) node["mesh"] = mesh_index;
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
    if (s.want_khr) {
        Json motion = Json::object();
        motion["isKinematic"] = s.settings.motion == BodyMotion::Kinematic;
        addMassFields(motion, mass);
        Json geometry = Json::object();
        if (body.primitive) {
            geometry["shape"] = s.implicit_shape[b];
        } else {
            geometry["convexHull"] = true;
            if (s.helper_nodes)
                geometry["node"] = s.first_node + s.body_count + b;
            else
                geometry["mesh"] = mesh_index;
        }
        Json collider = Json::object();
        collider["geometry"] = std::move(geometry);
        if (s.any_pairs) collider["collisionFilter"] = s.first_filter + static_cast<int>(b);
        Json khr = Json::object();
        khr["motion"] = std::move(motion);
        khr["collider"] = std::move(collider);
        extensions[kKhrPhysics] = std::move(khr);
    }
    if (s.want_omi) {
        Json motion = Json::object();
        motion["type"] = s.settings.motion == BodyMotion::Kinematic ? "kinematic" : "dynamic";
        addMassFields(motion, mass);
        Json omi = Json::object();
        omi["motion"] = std::move(motion);
        omi["collider"] = Json::object({{"shape", s.first_shape + static_cast<int>(b)}});
        extensions[kOmiBody] = std::move(omi);
    }
    if (s.hidden) extensions[kNodeVisibility] = Json::object({{"visible", false}});
    node["extensions"] = std::move(extensions);
    return node;
}

void appendNodes(WriterState& s) {
    Json& nodes = s.top.array("nodes");
    s.first_node = nodes.size();
    for (size_t b = 0; b < s.body_count; ++b)
        nodes.push_back(colliderNode(s, b));
    if (s.helper_nodes) {
        for (size_t b = 0; b < s.body_count; ++b) {
            Json node = Json::object();
            node["name"] = nodeBaseName(s.document.bodies[b]) + "_hull";
            node["mesh"] = s.first_mesh + b;
            nodes.push_back(std::move(node));
        }
    }
    // Joint nodes are objects of the input (checkBodies) whose children, when present, are an array
    // (checkInputMembers).
    for (size_t b = 0; b < s.body_count; ++b) {
        Json& joint = nodes[static_cast<size_t>(s.document.bodies[b].node)];
        arrayMember(joint, "children").push_back(s.first_node + b);
    }
    if (s.want_khr && s.settings.motion == BodyMotion::Dynamic)
        appendRagdollJoints(s.document, nodes, s.first_node, objectMember(s.top.object("extensions"), kKhrPhysics));
}

// --- extension lists ---------------------------------------------------------------------------------------------
// extensionsUsed (and extensionsRequired for Draco) gain what we wrote; the top-level members go back into the
// root; asset.generator gains ours.
void appendExtensionLists(WriterState& s) {
    Json& used = s.top.array("extensionsUsed");
    std::vector<std::string>& added = s.result.summary.extensions_added;
    if (s.want_khr) addUnique(used, kKhrPhysics, &added);
    if (s.want_khr && s.any_primitive) addUnique(used, kKhrImplicitShapes, &added);
    if (s.want_omi) {
        addUnique(used, kOmiBody, &added);
        addUnique(used, kOmiShape, &added);
    }
    if (s.hidden && s.body_count > 0) addUnique(used, kNodeVisibility, &added);
    if (s.draco && s.body_count > 0) {
        addUnique(used, kDraco, &added);
        addUnique(s.top.array("extensionsRequired"), kDraco, nullptr);
    }
    s.top.putBack();

    if (!s.settings.generator.empty()) {
        Json& asset = objectMember(s.root, "asset");
        std::string generator = asset.contains("generator") && asset["generator"].is_string()
                                    ? asset["generator"].get<std::string>() + "; "
                                    : std::string();
        asset["generator"] = generator + s.settings.generator;
    }
}

// --- serialise ---------------------------------------------------------------------------------------------------
// The JSON (compact, or indented for .gltf with indent_gltf), the GLB container or the .gltf text, side files after
// the main output. Invalid UTF-8 in input strings is replaced, never thrown on.
GltfPhysicsOutput serialise(WriterState& s) {
    const int indent = !s.out_glb && s.settings.indent_gltf ? 2 : -1;
    std::string text = s.root.dump(indent, ' ', false, Json::error_handler_t::replace);
    GltfPhysicsOutput& result = s.result;
    if (s.out_glb) {
        result.files.push_back({s.output_path, joinGlb(text, s.out_bin)});
    } else {
        text += "\n";
        result.files.push_back({s.output_path, std::move(text)});
    }
    for (GltfOutputFile& f : s.side_files)
        result.files.push_back(std::move(f));

    result.summary.previous_bodies_removed = s.previous.bodies_removed;
    result.summary.warnings = std::move(s.previous.warnings);
    result.summary.bodies_written = static_cast<int>(s.body_count);
    result.summary.first_new_node = static_cast<int>(s.first_node);
    result.summary.first_new_mesh = static_cast<int>(s.first_mesh);
    result.summary.collision_filters = s.filters_added;
    return std::move(result);
}

Result<GltfPhysicsOutput> writeGltfPhysicsUnguarded(const ProxyDocument& document,
                                                    const std::filesystem::path& input_path,
                                                    std::string_view input_bytes,
                                                    const std::filesystem::path& output_path,
                                                    const GltfPhysicsSettings& settings,
                                                    const std::map<size_t, std::string>* loaded_buffers) {
    WriterState s(document, input_path, output_path, settings, loaded_buffers);
    if (Status st = parseInput(s, input_bytes); !st) return st.error();
    if (Status st = checkBodies(s); !st) return st.error();
    if (Status st = appendBinaryData(s); !st) return st.error();
    if (Status st = placeBuffers(s); !st) return st.error();
    appendViewsAndAccessors(s);
    appendMeshes(s);
    appendDocumentExtensions(s);
    appendNodes(s);
    appendExtensionLists(s);
    return serialise(s);
}

}  // namespace

Result<GltfPhysicsOutput> writeGltfPhysics(const ProxyDocument& document, const std::filesystem::path& input_path,
                                           std::string_view input_bytes, const std::filesystem::path& output_path,
                                           const GltfPhysicsSettings& settings,
                                           const std::map<size_t, std::string>* loaded_buffers) {
    // Every member the writer reads is checked up front (checkInputMembers), so nothing below throws on the input.
    // This guard is the last resort: memory exhaustion, and a nlohmann exception that would be a writer bug.
    try {
        return writeGltfPhysicsUnguarded(document, input_path, input_bytes, output_path, settings, loaded_buffers);
    } catch (const std::bad_alloc&) {
        return makeError(ErrorKind::Processing, output_path.string(), {}, "out of memory", "out-of-memory");
    } catch (const nlohmann::ordered_json::exception& e) {
        return makeError(ErrorKind::Processing, input_path.string(), "JSON",
                         std::string("internal error (unchecked input member): ") + e.what(), "internal");
    }
}

}  // namespace proxycook
