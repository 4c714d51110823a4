// Removal of an earlier cook's physics (see previous_cook.h for what is recognised and why only tails).
#include "export/previous_cook.h"

#include <algorithm>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>

#include "io/gltf_container.h"

namespace proxycook::gltf_detail {

namespace {

using namespace ::proxycook::gltf_container;

using Json = nlohmann::ordered_json;

constexpr std::string_view kOurBufferName = "proxycook physics";

bool endsWith(std::string_view s, std::string_view suffix) {
    return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// `j` is an object and has no key outside `keys`.
bool keysWithin(const Json& j, std::initializer_list<std::string_view> keys) {
    if (!j.is_object()) return false;
    for (auto it = j.begin(); it != j.end(); ++it)
        if (std::find(keys.begin(), keys.end(), std::string_view(it.key())) == keys.end()) return false;
    return true;
}

// The member `key` of `j` as an index, or nullopt (absent, or not a non-negative integer).
std::optional<size_t> indexMember(const Json& j, const char* key) {
    if (!j.is_object()) return std::nullopt;
    const auto it = j.find(key);
    if (it == j.end() || !it->is_number_unsigned()) return std::nullopt;
    return static_cast<size_t>(it->get<uint64_t>());
}

const Json* member(const Json& j, const char* key) {
    if (!j.is_object()) return nullptr;
    const auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
}

const Json* extension(const Json& j, const char* name) {
    const Json* extensions = member(j, "extensions");
    return extensions ? member(*extensions, name) : nullptr;
}

bool hasStringEnding(const Json& j, const char* key, std::string_view suffix) {
    const Json* value = member(j, key);
    return value && value->is_string() && endsWith(value->get<std::string>(), suffix);
}

// A node in the shape our writer gives a collider node.
bool isOurColliderNode(const Json& node) {
    // translation / rotation: a --shape primitive's collider node sits at the shape's frame; children: the ragdoll
    // joint nodes under it (--bodies ragdoll).
    if (!keysWithin(node, {"name", "mesh", "translation", "rotation", "extensions", "children"}) ||
        !hasStringEnding(node, "name", "_collider"))
        return false;
    const Json* extensions = member(node, "extensions");
    if (!extensions || !keysWithin(*extensions, {kKhrPhysics, kOmiBody, kNodeVisibility})) return false;
    const Json* khr = member(*extensions, kKhrPhysics);
    const Json* omi = member(*extensions, kOmiBody);
    if (!khr && !omi) return false;
    if (khr) {
        const Json* collider = member(*khr, "collider");
        const Json* geometry = collider ? member(*collider, "geometry") : nullptr;
        if (!keysWithin(*khr, {"motion", "collider"}) || !collider ||
            !keysWithin(*collider, {"geometry", "collisionFilter"}) || !geometry ||
            !keysWithin(*geometry, {"convexHull", "mesh", "node", "shape"}))
            return false;
        const Json* convex = member(*geometry, "convexHull");
        const bool implicit = keysWithin(*geometry, {"shape"}) && indexMember(*geometry, "shape");
        if (!implicit && (!convex || !convex->is_boolean() || !convex->get<bool>())) return false;
    }
    if (omi) {
        const Json* collider = member(*omi, "collider");
        if (!keysWithin(*omi, {"motion", "collider"}) || !collider || !keysWithin(*collider, {"shape"}) ||
            !indexMember(*collider, "shape"))
            return false;
    }
    return true;
}

std::string stringOf(const Json& j, const char* key);

// An OMI shape of the kind our writer gives a --shape primitive: sphere {radius}, box {size}, capsule {radius,
// height}.
bool isOurOmiPrimitive(const Json& shape) {
    const std::string type = stringOf(shape, "type");
    if (type != "sphere" && type != "box" && type != "capsule") return false;
    const Json* params = member(shape, type.c_str());
    return keysWithin(shape, {"type", type.c_str()}) && params && keysWithin(*params, {"radius", "size", "height"});
}

// A node in the shape of our --collider-ref node helper ("<name>_hull" holding the hull mesh).
bool isOurHelperNode(const Json& node) {
    return keysWithin(node, {"name", "mesh"}) && hasStringEnding(node, "name", "_hull") && indexMember(node, "mesh");
}

// A node in the shape of our ragdoll joint nodes (gltf_joints.h): "<name>_joint" carrying only a KHR joint, or
// "<name>_joint_connected" with a transform only.
bool isOurJointNode(const Json& node) {
    if (hasStringEnding(node, "name", "_joint_connected")) return keysWithin(node, {"name", "translation", "rotation"});
    if (!keysWithin(node, {"name", "translation", "rotation", "extensions"}) ||
        !hasStringEnding(node, "name", "_joint"))
        return false;
    const Json* extensions = member(node, "extensions");
    const Json* khr = extensions ? member(*extensions, kKhrPhysics) : nullptr;
    const Json* joint = khr ? member(*khr, "joint") : nullptr;
    return extensions && keysWithin(*extensions, {kKhrPhysics}) && khr && keysWithin(*khr, {"joint"}) && joint &&
           keysWithin(*joint, {"connectedNode", "joint"}) && indexMember(*joint, "joint");
}

// Whether any "extensions" object anywhere in `j` has the member `name`.
bool usesExtension(const Json& j, const std::string& name) {
    if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it) {
            if (it.key() == "extensions" && it->is_object() && it->contains(name)) return true;
            if (usesExtension(*it, name)) return true;
        }
    } else if (j.is_array()) {
        for (const Json& e : j)
            if (usesExtension(e, name)) return true;
    }
    return false;
}

// The physics bodies among nodes[0, end): "node 3 'name'" for each node with a KHR or OMI body extension.
std::vector<std::string> physicsNodes(const Json& nodes, size_t end) {
    std::vector<std::string> found;
    for (size_t n = 0; n < end && n < nodes.size(); ++n) {
        if (!extension(nodes[n], kKhrPhysics) && !extension(nodes[n], kOmiBody)) continue;
        const Json* name = member(nodes[n], "name");
        found.push_back("node " + std::to_string(n) + " '" +
                        (name && name->is_string() ? name->get<std::string>() : "") + "'");
    }
    return found;
}

std::string listSome(const std::vector<std::string>& items) {
    std::string text;
    for (size_t k = 0; k < items.size() && k < 3; ++k)
        text += (k ? ", " : "") + items[k];
    if (items.size() > 3) text += " and " + std::to_string(items.size() - 3) + " more";
    return text;
}

// `used` (a set of indices into an array of `size` items) is exactly the tail [size - used.size(), size); returns
// the tail's first index.
std::optional<size_t> tailStart(const std::set<size_t>& used, size_t size) {
    if (used.empty() || used.size() > size) return std::nullopt;
    const size_t first = size - used.size();
    if (*used.begin() != first || *used.rbegin() != size - 1) return std::nullopt;
    return first;
}

// Where the "proxycook <version>" our writer appended to asset.generator starts (after the last "; ", or at 0),
// or npos when the generator's last part is not ours.
size_t ourGeneratorPart(const std::string& generator) {
    const size_t separator = generator.rfind("; ");
    const size_t part = separator == std::string::npos ? 0 : separator + 2;
    const std::string_view last = std::string_view(generator).substr(part);
    const bool ours = last == "proxycook" || last.substr(0, 10) == "proxycook ";
    return ours ? part : std::string::npos;
}

const Json& emptyArray() {
    static const Json empty = Json::array();
    return empty;
}

// Array member `key` of `j`, or an empty array.
const Json& arrayOf(const Json& j, const char* key) {
    const Json* value = member(j, key);
    return value && value->is_array() ? *value : emptyArray();
}

// String member `key` of `j`, or "".
std::string stringOf(const Json& j, const char* key) {
    const Json* value = member(j, key);
    return value && value->is_string() ? value->get<std::string>() : std::string();
}

// Why the earlier cook cannot be removed, or empty when it can; fills the plan.
struct Plan {
    size_t first_node = 0, first_mesh = 0, first_accessor = 0, first_view = 0;
    std::optional<size_t> first_filter, first_shape, first_physics_joint;
    std::optional<size_t> first_implicit;  // KHR_implicit_shapes.shapes tail (--shape primitives)
    std::optional<size_t> erase_buffer;    // our own "proxycook physics" buffer, last in the list
    std::optional<uint64_t> cut_buffer0;   // GLB BIN chunk length to keep
    int bodies = 0;
};

std::string planRemoval(const Json& root, Plan& plan) {
    const Json& nodes = arrayOf(root, "nodes");
    const Json& meshes = arrayOf(root, "meshes");
    const Json& accessors = arrayOf(root, "accessors");
    const Json& views = arrayOf(root, "bufferViews");
    const Json& buffers = arrayOf(root, "buffers");
    const size_t node_count = nodes.size();

    // The trailing run of collider and helper nodes; helpers at its front that no collider names are the input's.
    size_t start = node_count;
    while (start > 0 && (isOurColliderNode(nodes[start - 1]) || isOurHelperNode(nodes[start - 1]) ||
                         isOurJointNode(nodes[start - 1])))
        --start;
    std::set<size_t> named_helpers;
    for (size_t n = start; n < node_count; ++n) {
        const Json* khr = extension(nodes[n], kKhrPhysics);
        if (!isOurColliderNode(nodes[n]) || !khr) continue;
        if (auto g = indexMember((*khr)["collider"]["geometry"], "node")) named_helpers.insert(*g);
    }
    while (start < node_count && !isOurColliderNode(nodes[start]) && !named_helpers.count(start))
        ++start;
    plan.first_node = start;
    auto in_run = [&](size_t n) { return n >= start && n < node_count; };

    std::set<size_t> colliders, used_meshes, used_filters, used_shapes, used_implicit, used_joints;
    for (size_t n = start; n < node_count; ++n) {
        if (isOurJointNode(nodes[n])) {
            if (const Json* khr = extension(nodes[n], kKhrPhysics))
                used_joints.insert(*indexMember((*khr)["joint"], "joint"));
            continue;
        }
        if (!isOurColliderNode(nodes[n])) {
            if (!named_helpers.count(n)) return "node " + std::to_string(n) + " is not one of its hull nodes";
            used_meshes.insert(*indexMember(nodes[n], "mesh"));
            continue;
        }
        colliders.insert(n);
        if (auto m = indexMember(nodes[n], "mesh")) used_meshes.insert(*m);
        if (const Json* khr = extension(nodes[n], kKhrPhysics)) {
            const Json& collider = (*khr)["collider"];
            const Json& geometry = collider["geometry"];
            if (auto m = indexMember(geometry, "mesh")) used_meshes.insert(*m);
            if (auto g = indexMember(geometry, "node"); g && !(in_run(*g) && isOurHelperNode(nodes[*g])))
                return "collider node " + std::to_string(n) + " names node " + std::to_string(*g) +
                       " outside its hull nodes";
            if (auto f = indexMember(collider, "collisionFilter")) used_filters.insert(*f);
            if (auto i = indexMember(geometry, "shape")) used_implicit.insert(*i);
        }
        if (const Json* omi = extension(nodes[n], kOmiBody))
            used_shapes.insert(*indexMember((*omi)["collider"], "shape"));
    }
    plan.bodies = static_cast<int>(colliders.size());
    if (colliders.empty()) return "no collider nodes of ours at the end of the node list";

    // Nothing outside the run may reference it, except one `children` entry per collider.
    std::set<size_t> parented;
    for (size_t n = 0; n < start; ++n) {
        const Json* children = member(nodes[n], "children");
        if (!children || !children->is_array()) continue;
        for (const Json& c : *children) {
            if (!c.is_number_unsigned() || !in_run(c.get<size_t>())) continue;
            if (!colliders.count(c.get<size_t>()) || !parented.insert(c.get<size_t>()).second)
                return "node " + std::to_string(n) + " has node " + std::to_string(c.get<size_t>()) + " as a child";
        }
    }
    for (size_t n = start; n < node_count; ++n)
        if (colliders.count(n) && !parented.count(n))
            return "collider node " + std::to_string(n) + " is not a child of a joint";
    for (const Json& scene : arrayOf(root, "scenes"))
        for (const Json& n : arrayOf(scene, "nodes"))
            if (n.is_number_unsigned() && in_run(n.get<size_t>()))
                return "a scene lists node " + std::to_string(n.get<size_t>());
    for (const Json& skin : arrayOf(root, "skins")) {
        if (auto s = indexMember(skin, "skeleton"); s && in_run(*s)) return "a skin's skeleton is one of its nodes";
        for (const Json& j : arrayOf(skin, "joints"))
            if (j.is_number_unsigned() && in_run(j.get<size_t>())) return "a skin has one of its nodes as a joint";
    }
    for (const Json& animation : arrayOf(root, "animations"))
        for (const Json& channel : arrayOf(animation, "channels"))
            if (const Json* target = member(channel, "target");
                target && indexMember(*target, "node") && in_run(*indexMember(*target, "node")))
                return "an animation targets node " + std::to_string(*indexMember(*target, "node"));

    // OMI shapes: a tail of OMI_physics_shape.shapes, convex, naming our meshes.
    const Json* root_omi = extension(root, kOmiShape);
    const Json& shapes = root_omi ? arrayOf(*root_omi, "shapes") : emptyArray();
    if (!used_shapes.empty()) {
        plan.first_shape = tailStart(used_shapes, shapes.size());
        if (!plan.first_shape) return "its OMI shapes are not the last ones";
        for (size_t s : used_shapes) {
            const Json& shape = shapes[s];
            if (isOurOmiPrimitive(shape)) continue;
            const Json* convex = member(shape, "convex");
            if (!keysWithin(shape, {"type", "convex"}) || stringOf(shape, "type") != "convex" || !convex ||
                !keysWithin(*convex, {"mesh"}) || !indexMember(*convex, "mesh"))
                return "OMI shape " + std::to_string(s) + " is not a convex hull shape";
            used_meshes.insert(*indexMember(*convex, "mesh"));
        }
    }
    // KHR_implicit_shapes: a tail of its shapes, of the types our writer gives.
    const Json* root_implicit = extension(root, kKhrImplicitShapes);
    const Json& implicit_shapes = root_implicit ? arrayOf(*root_implicit, "shapes") : emptyArray();
    if (!used_implicit.empty()) {
        plan.first_implicit = tailStart(used_implicit, implicit_shapes.size());
        if (!plan.first_implicit) return "its implicit shapes are not the last ones";
        for (size_t n = 0; n < start; ++n)
            if (const Json* khr = extension(nodes[n], kKhrPhysics))
                for (const char* part : {"collider", "trigger"}) {
                    const Json* p = member(*khr, part);
                    const Json* geometry = p ? member(*p, "geometry") : nullptr;
                    if (geometry && indexMember(*geometry, "shape") &&
                        *indexMember(*geometry, "shape") >= *plan.first_implicit)
                        return "the body on node " + std::to_string(n) + " uses one of its implicit shapes";
                }
    }
    // Collision filters: a tail of KHR_physics_rigid_bodies.collisionFilters.
    const Json* root_khr = extension(root, kKhrPhysics);
    const Json& filters = root_khr ? arrayOf(*root_khr, "collisionFilters") : emptyArray();
    if (!used_filters.empty()) {
        plan.first_filter = tailStart(used_filters, filters.size());
        if (!plan.first_filter) return "its collision filters are not the last ones";
    }
    // Ragdoll joints: a tail of KHR_physics_rigid_bodies.physicsJoints.
    const Json& physics_joints = root_khr ? arrayOf(*root_khr, "physicsJoints") : emptyArray();
    if (!used_joints.empty()) {
        plan.first_physics_joint = tailStart(used_joints, physics_joints.size());
        if (!plan.first_physics_joint) return "its physics joints are not the last ones";
    }
    // Bodies that stay must not use the removed shapes, filters or meshes.
    const auto first_mesh = tailStart(used_meshes, meshes.size());
    if (!first_mesh) return "its hull meshes are not the last meshes";
    plan.first_mesh = *first_mesh;
    for (size_t n = 0; n < start; ++n) {
        if (auto m = indexMember(nodes[n], "mesh"); m && *m >= plan.first_mesh)
            return "node " + std::to_string(n) + " draws one of its hull meshes";
        if (const Json* khr = extension(nodes[n], kKhrPhysics)) {
            for (const char* part : {"collider", "trigger"}) {
                const Json* p = member(*khr, part);
                const Json* geometry = p ? member(*p, "geometry") : nullptr;
                if (geometry && indexMember(*geometry, "mesh") && *indexMember(*geometry, "mesh") >= plan.first_mesh)
                    return "the body on node " + std::to_string(n) + " uses one of its hull meshes";
                if (geometry && indexMember(*geometry, "node") && in_run(*indexMember(*geometry, "node")))
                    return "the body on node " + std::to_string(n) + " uses one of its hull nodes";
                if (p && plan.first_filter && indexMember(*p, "collisionFilter") &&
                    *indexMember(*p, "collisionFilter") >= *plan.first_filter)
                    return "the body on node " + std::to_string(n) + " uses one of its collision filters";
            }
        }
        if (const Json* omi = extension(nodes[n], kOmiBody)) {
            for (const char* part : {"collider", "trigger"}) {
                const Json* p = member(*omi, part);
                if (p && plan.first_shape && indexMember(*p, "shape") && *indexMember(*p, "shape") >= *plan.first_shape)
                    return "the body on node " + std::to_string(n) + " uses one of its OMI shapes";
            }
        }
    }
    if (plan.first_shape)
        for (size_t s = 0; s < *plan.first_shape; ++s)
            if (const Json* kind = member(shapes[s], stringOf(shapes[s], "type").c_str()))
                if (auto m = indexMember(*kind, "mesh"); m && *m >= plan.first_mesh)
                    return "OMI shape " + std::to_string(s) + " uses one of its hull meshes";

    // Hull meshes -> accessors and Draco bufferViews.
    std::set<size_t> used_accessors, used_views;
    for (size_t m = plan.first_mesh; m < meshes.size(); ++m) {
        const Json& mesh = meshes[m];
        const Json& primitives = arrayOf(mesh, "primitives");
        if (!keysWithin(mesh, {"name", "primitives"}) || !hasStringEnding(mesh, "name", "_hull") ||
            primitives.size() != 1)
            return "mesh " + std::to_string(m) + " is not a hull mesh";
        const Json& primitive = primitives[0];
        const Json* attributes = member(primitive, "attributes");
        if (!keysWithin(primitive, {"attributes", "indices", "mode", "extensions"}) || !attributes ||
            !keysWithin(*attributes, {"POSITION"}) || !indexMember(*attributes, "POSITION") ||
            !indexMember(primitive, "indices"))
            return "mesh " + std::to_string(m) + " is not a hull mesh";
        used_accessors.insert(*indexMember(*attributes, "POSITION"));
        used_accessors.insert(*indexMember(primitive, "indices"));
        if (const Json* extensions = member(primitive, "extensions")) {
            const Json* draco = member(*extensions, kDraco);
            if (!keysWithin(*extensions, {kDraco}) || !draco || !indexMember(*draco, "bufferView"))
                return "mesh " + std::to_string(m) + " is not a hull mesh";
            used_views.insert(*indexMember(*draco, "bufferView"));
        }
    }
    auto first_accessor = tailStart(used_accessors, accessors.size());
    if (!first_accessor) return "its accessors are not the last ones";
    plan.first_accessor = *first_accessor;
    for (size_t a = plan.first_accessor; a < accessors.size(); ++a) {
        if (!keysWithin(accessors[a], {"bufferView", "componentType", "count", "type", "min", "max"}))
            return "accessor " + std::to_string(a) + " is not a hull accessor";
        if (auto v = indexMember(accessors[a], "bufferView")) used_views.insert(*v);
    }
    auto accessor_stays = [&](const Json& index) {
        return !index.is_number_unsigned() || index.get<size_t>() < plan.first_accessor;
    };
    for (size_t m = 0; m < plan.first_mesh; ++m)
        for (const Json& primitive : arrayOf(meshes[m], "primitives")) {
            if (const Json* attributes = member(primitive, "attributes"); attributes && attributes->is_object())
                for (const Json& a : *attributes)
                    if (!accessor_stays(a)) return "mesh " + std::to_string(m) + " uses one of its accessors";
            if (const Json* indices = member(primitive, "indices"); indices && !accessor_stays(*indices))
                return "mesh " + std::to_string(m) + " uses one of its accessors";
            for (const Json& target : arrayOf(primitive, "targets"))
                if (target.is_object())
                    for (const Json& a : target)
                        if (!accessor_stays(a)) return "mesh " + std::to_string(m) + " uses one of its accessors";
            if (const Json* draco = extension(primitive, kDraco))
                if (auto v = indexMember(*draco, "bufferView"); v && used_views.count(*v))
                    return "mesh " + std::to_string(m) + " uses one of its bufferViews";
        }
    for (const Json& skin : arrayOf(root, "skins"))
        if (const Json* ibm = member(skin, "inverseBindMatrices"); ibm && !accessor_stays(*ibm))
            return "a skin uses one of its accessors";
    for (const Json& animation : arrayOf(root, "animations"))
        for (const Json& sampler : arrayOf(animation, "samplers"))
            for (const char* key : {"input", "output"})
                if (const Json* a = member(sampler, key); a && !accessor_stays(*a))
                    return "an animation uses one of its accessors";
    for (size_t n = 0; n < start; ++n)
        if (const Json* instancing = extension(nodes[n], "EXT_mesh_gpu_instancing"))
            if (const Json* attributes = member(*instancing, "attributes"); attributes && attributes->is_object())
                for (const Json& a : *attributes)
                    if (!accessor_stays(a)) return "node " + std::to_string(n) + " uses one of its accessors";

    auto first_view = tailStart(used_views, views.size());
    if (!first_view) return "its bufferViews are not the last ones";
    plan.first_view = *first_view;
    std::set<size_t> our_buffers;
    uint64_t our_offset = UINT64_MAX;
    for (size_t v = plan.first_view; v < views.size(); ++v) {
        if (!keysWithin(views[v], {"buffer", "byteOffset", "byteLength", "target"}) || !indexMember(views[v], "buffer"))
            return "bufferView " + std::to_string(v) + " is not a hull bufferView";
        our_buffers.insert(*indexMember(views[v], "buffer"));
        our_offset = std::min<uint64_t>(our_offset, indexMember(views[v], "byteOffset").value_or(0));
    }
    auto view_stays = [&](const Json* index) {
        return !index || !index->is_number_unsigned() || index->get<size_t>() < plan.first_view;
    };
    for (size_t a = 0; a < plan.first_accessor; ++a) {
        if (!view_stays(member(accessors[a], "bufferView"))) return "accessor " + std::to_string(a) + " uses its data";
        if (const Json* sparse = member(accessors[a], "sparse"))
            for (const char* part : {"indices", "values"})
                if (const Json* p = member(*sparse, part); p && !view_stays(member(*p, "bufferView")))
                    return "accessor " + std::to_string(a) + " uses its data";
    }
    for (const Json& image : arrayOf(root, "images"))
        if (!view_stays(member(image, "bufferView"))) return "an image uses its data";

    // Its bytes: our own last buffer is dropped; a tail of the GLB BIN chunk is cut off.
    if (our_buffers.size() == 1) {
        const size_t b = *our_buffers.begin();
        bool shared = false;
        uint64_t kept_end = 0;
        for (size_t v = 0; v < plan.first_view; ++v) {
            if (indexMember(views[v], "buffer") != b) continue;
            shared = true;
            kept_end = std::max<uint64_t>(kept_end, indexMember(views[v], "byteOffset").value_or(0) +
                                                        indexMember(views[v], "byteLength").value_or(0));
        }
        if (b + 1 == buffers.size() && !shared && stringOf(buffers[b], "name") == kOurBufferName &&
            member(buffers[b], "uri"))
            plan.erase_buffer = b;
        else if (b == 0 && !buffers.empty() && buffers[0].is_object() && !member(buffers[0], "uri") &&
                 kept_end <= our_offset)
            plan.cut_buffer0 = our_offset;
        // Otherwise the earlier hulls' bytes stay in the file, referenced by nothing.
    }
    return {};
}

// Removes the elements [first, end) of array member `key` and the member itself when it is left empty (glTF's
// top-level arrays have minItems 1).
void eraseTail(Json& parent, const char* key, size_t first) {
    auto it = parent.find(key);
    if (it == parent.end() || !it->is_array()) return;
    while (it->size() > first)
        it->erase(it->size() - 1);
    if (it->empty()) parent.erase(key);
}

void eraseIfEmpty(Json& parent, const char* key) {
    auto it = parent.find(key);
    if (it != parent.end() && (it->is_object() || it->is_array()) && it->empty()) parent.erase(key);
}

}  // namespace

PreviousCookRemoval removePreviousCook(Json& root) {
    PreviousCookRemoval result;
    if (!root.is_object() || !root.contains("nodes") || !root["nodes"].is_array()) return result;
    const Json* asset = member(root, "asset");
    const Json* generator = asset ? member(*asset, "generator") : nullptr;
    const size_t ours_at =
        generator && generator->is_string() ? ourGeneratorPart(generator->get<std::string>()) : std::string::npos;
    const bool ours = ours_at != std::string::npos;
    const Json& nodes = root["nodes"];
    Plan plan;
    const std::string why = ours ? planRemoval(root, plan) : std::string("it was not written by proxycook");
    if (!why.empty()) {
        const std::vector<std::string> bodies = physicsNodes(nodes, nodes.size());
        if (!bodies.empty())
            result.warnings.push_back({"physics-kept", "the input already has " + std::to_string(bodies.size()) +
                                                           " physics bod" + (bodies.size() == 1 ? "y" : "ies") + " (" +
                                                           listSome(bodies) + "), kept beside the new ones: " + why});
        return result;
    }
    const std::vector<std::string> kept = physicsNodes(nodes, plan.first_node);

    // Joints lose their collider children (and an emptied `children`, which glTF does not allow).
    const size_t node_count = root["nodes"].size();
    for (size_t n = 0; n < plan.first_node; ++n) {
        Json& node = root["nodes"][n];
        if (!node.is_object() || !node.contains("children") || !node["children"].is_array()) continue;
        Json children = Json::array();
        for (const Json& c : node["children"])
            if (!(c.is_number_unsigned() && c.get<size_t>() >= plan.first_node && c.get<size_t>() < node_count))
                children.push_back(c);
        node["children"] = std::move(children);
        eraseIfEmpty(node, "children");
    }
    eraseTail(root, "nodes", plan.first_node);
    eraseTail(root, "meshes", plan.first_mesh);
    eraseTail(root, "accessors", plan.first_accessor);
    eraseTail(root, "bufferViews", plan.first_view);
    if (plan.erase_buffer) eraseTail(root, "buffers", *plan.erase_buffer);
    if (plan.cut_buffer0) {
        root["buffers"][0]["byteLength"] = *plan.cut_buffer0;
        result.buffer0_length = plan.cut_buffer0;
    }
    if (root.contains("extensions") && root["extensions"].is_object()) {
        Json& extensions = root["extensions"];
        if (plan.first_filter && extensions.contains(kKhrPhysics)) {
            eraseTail(extensions[kKhrPhysics], "collisionFilters", *plan.first_filter);
        }
        if (plan.first_physics_joint && extensions.contains(kKhrPhysics))
            eraseTail(extensions[kKhrPhysics], "physicsJoints", *plan.first_physics_joint);
        // Our cooks always write the root KHR object (empty without filters); an empty one goes with our bodies.
        if (extensions.contains(kKhrPhysics)) eraseIfEmpty(extensions, kKhrPhysics);
        if (plan.first_implicit && extensions.contains(kKhrImplicitShapes)) {
            eraseTail(extensions[kKhrImplicitShapes], "shapes", *plan.first_implicit);
            eraseIfEmpty(extensions, kKhrImplicitShapes);
        }
        if (plan.first_shape && extensions.contains(kOmiShape)) {
            eraseTail(extensions[kOmiShape], "shapes", *plan.first_shape);
            eraseIfEmpty(extensions, kOmiShape);
        }
        eraseIfEmpty(root, "extensions");
    }
    // Extension names nothing uses any more leave extensionsUsed / extensionsRequired.
    for (const char* name : {kKhrPhysics, kOmiBody, kOmiShape, kNodeVisibility, kDraco, kKhrImplicitShapes}) {
        if (usesExtension(root, name)) continue;
        for (const char* list : {"extensionsUsed", "extensionsRequired"}) {
            if (!root.contains(list) || !root[list].is_array()) continue;
            Json& names = root[list];
            for (size_t k = names.size(); k-- > 0;)
                if (names[k].is_string() && names[k].get<std::string>() == name) names.erase(k);
            eraseIfEmpty(root, list);
        }
    }
    // asset.generator loses the "; proxycook <version>" the earlier cook appended (or the whole member, when that
    // was all of it); the writer appends the current one again.
    if (ours_at == 0)
        root["asset"].erase("generator");
    else
        root["asset"]["generator"] = root["asset"]["generator"].get<std::string>().substr(0, ours_at - 2);

    result.bodies_removed = plan.bodies;
    result.warnings.push_back({"previous-cook-replaced", "replaced the " + std::to_string(plan.bodies) +
                                                             " physics bodies an earlier proxycook cook wrote"});
    if (!kept.empty())
        result.warnings.push_back({"physics-kept", "the input's other " + std::to_string(kept.size()) + " physics bod" +
                                                       (kept.size() == 1 ? "y" : "ies") + " (" + listSome(kept) +
                                                       ") are kept beside the new ones"});
    return result;
}

}  // namespace proxycook::gltf_detail
