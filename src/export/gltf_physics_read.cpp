// Reads glTF physics extensions back (KHR_physics_rigid_bodies, OMI_physics_body/shape): bodies, their motion
// values and the collider hull's vertices (readGltfPhysics in gltf_physics.h). Only nlohmann; Draco-compressed
// collider meshes are reported as such, without vertices.
#include <cstdio>
#include <cstring>
#include <map>

#include <nlohmann/json.hpp>

#include "common/json_nesting.h"
#include "export/gltf_physics_read.h"
#include "io/gltf_container.h"

namespace proxycook {

namespace {

using Json = nlohmann::ordered_json;
using namespace gltf_container;

struct Reader {
    std::string file;
    std::filesystem::path folder;
    Json root;
    std::optional<std::string> bin;
    std::map<size_t, std::string> buffers;                  // loaded buffers by index
    const std::map<size_t, std::string>* loaded = nullptr;  // the loader's buffer bytes, when given
    DracoMeshDecoder draco_decoder;

    Error bad(const std::string& where, const std::string& what) const {
        return makeError(ErrorKind::InvalidInput, file, where, what, "bad-gltf");
    }

    const Json* array(const char* key) const {
        auto it = root.find(key);
        return it != root.end() && it->is_array() ? &*it : nullptr;
    }

    const Json* element(const char* key, int64_t index) const {
        const Json* a = array(key);
        if (!a || index < 0 || static_cast<size_t>(index) >= a->size() || !(*a)[static_cast<size_t>(index)].is_object())
            return nullptr;
        return &(*a)[static_cast<size_t>(index)];
    }

    Result<const std::string*> buffer(size_t index) {
        if (auto it = buffers.find(index); it != buffers.end()) return &it->second;
        const Json* b = element("buffers", static_cast<int64_t>(index));
        const std::string where = "buffer " + std::to_string(index);
        if (!b) return bad(where, "missing");
        std::string bytes;
        if (!b->contains("uri")) {
            if (index != 0 || !bin) return bad(where, "no uri and no GLB BIN chunk");
            bytes = *bin;
        } else {
            const std::string uri = (*b)["uri"].is_string() ? (*b)["uri"].get<std::string>() : std::string();
            std::string why;
            if (isDataUri(uri)) {
                if (!decodeDataUri(uri, bytes, &why)) return bad(where, "data: URI " + why);
            } else if (loaded) {
                // The bytes the loader read and checked for this buffer.
                const auto it = loaded->find(index);
                if (it == loaded->end()) return bad(where, "its data was not loaded");
                bytes = it->second;
            } else {
                auto read = readConfined(uri, folder, allowedRoots(file, {}), file, where);
                if (!read) return read.error();
                bytes = std::move(read->bytes);
            }
        }
        return &(buffers[index] = std::move(bytes));
    }

    // Decodes accessor `index` (float VEC3 or unsigned integer SCALAR, with bufferView) into doubles.
    Result<std::vector<double>> accessor(int64_t index, int components) {
        const std::string where = "accessor " + std::to_string(index);
        const Json* a = element("accessors", index);
        if (!a) return bad(where, "missing");
        if (!a->contains("bufferView"))
            return bad(where, "has no bufferView (sparse or compressed accessors are not read)");
        const int64_t count = a->value("count", int64_t{-1});
        const int type = a->value("componentType", 0);
        const std::string shape = a->value("type", std::string());
        if (count < 0 || (components == 3) != (shape == "VEC3") || (components == 1) != (shape == "SCALAR"))
            return bad(where, "unexpected type or count");
        const size_t size = type == 5126 || type == 5125 ? 4 : type == 5123 ? 2 : type == 5121 ? 1 : 0;
        if (!size || (components == 3 && type != 5126) || (components == 1 && type == 5126))
            return bad(where, "unexpected componentType " + std::to_string(type));
        const Json* view = element("bufferViews", (*a)["bufferView"].get<int64_t>());
        if (!view) return bad(where, "bufferView out of range");
        auto data = buffer(view->value("buffer", size_t{0}));
        if (!data) return data.error();
        const size_t stride = view->value("byteStride", size_t{0}) ? view->value("byteStride", size_t{0})
                                                                   : size * static_cast<size_t>(components);
        const size_t start = view->value("byteOffset", size_t{0}) + a->value("byteOffset", size_t{0});
        const size_t view_end = view->value("byteOffset", size_t{0}) + view->value("byteLength", size_t{0});
        if (count > 0 &&
            (start + stride * static_cast<size_t>(count - 1) + size * static_cast<size_t>(components) > view_end ||
             view_end > (*data)->size()))
            return bad(where, "data out of range of its bufferView or buffer");
        std::vector<double> out;
        out.reserve(static_cast<size_t>(count * components));
        const char* base = (*data)->data();
        for (int64_t i = 0; i < count; ++i) {
            for (int c = 0; c < components; ++c) {
                const char* p = base + start + static_cast<size_t>(i) * stride + static_cast<size_t>(c) * size;
                if (type == 5126) {
                    float f;
                    std::memcpy(&f, p, 4);
                    out.push_back(f);
                } else if (type == 5125) {
                    uint32_t u;
                    std::memcpy(&u, p, 4);
                    out.push_back(u);
                } else if (type == 5123) {
                    uint16_t u;
                    std::memcpy(&u, p, 2);
                    out.push_back(u);
                } else {
                    out.push_back(static_cast<uint8_t>(*p));
                }
            }
        }
        return out;
    }

    // The first primitive of mesh `index` into `body`.
    Status readMesh(int64_t index, PhysicsBodyReadback& body) {
        const Json* mesh = element("meshes", index);
        const std::string where = "mesh " + std::to_string(index);
        if (!mesh) return bad(where, "missing");
        body.mesh = static_cast<int>(index);
        if (!mesh->contains("primitives") || !(*mesh)["primitives"].is_array() || (*mesh)["primitives"].empty())
            return bad(where, "has no primitives");
        const Json& primitive = (*mesh)["primitives"][0];
        if (primitive.contains("extensions") && primitive["extensions"].contains("KHR_draco_mesh_compression")) {
            body.draco_compressed = true;
            if (!draco_decoder) return Ok{};
            const Json& ext = primitive["extensions"]["KHR_draco_mesh_compression"];
            const Json* view = element("bufferViews", ext.value("bufferView", int64_t{-1}));
            if (!view || !ext.contains("attributes") || !ext["attributes"].contains("POSITION"))
                return bad(where, "KHR_draco_mesh_compression without bufferView or POSITION");
            auto data = buffer(view->value("buffer", size_t{0}));
            if (!data) return data.error();
            const size_t offset = view->value("byteOffset", size_t{0});
            const size_t length = view->value("byteLength", size_t{0});
            if (offset + length > (*data)->size()) return bad(where, "Draco bufferView out of range");
            auto decoded = draco_decoder(std::string_view(**data).substr(offset, length),
                                         ext["attributes"]["POSITION"].get<int>());
            if (!decoded) return bad(where, "Draco: " + decoded.error().what);
            for (size_t i = 0; i + 2 < decoded->positions.size(); i += 3)
                body.vertices.push_back({decoded->positions[i], decoded->positions[i + 1], decoded->positions[i + 2]});
            body.triangles = decoded->indices;
            return Ok{};
        }
        if (!primitive.contains("attributes") || !primitive["attributes"].contains("POSITION"))
            return bad(where, "primitive 0 has no POSITION");
        auto positions = accessor(primitive["attributes"]["POSITION"].get<int64_t>(), 3);
        if (!positions) return positions.error();
        for (size_t i = 0; i + 2 < positions->size(); i += 3)
            body.vertices.push_back({(*positions)[i], (*positions)[i + 1], (*positions)[i + 2]});
        if (primitive.contains("indices")) {
            auto indices = accessor(primitive["indices"].get<int64_t>(), 1);
            if (!indices) return indices.error();
            for (double v : *indices) {
                if (v >= static_cast<double>(body.vertices.size())) return bad(where, "index out of range");
                body.triangles.push_back(static_cast<uint32_t>(v));
            }
        } else {
            for (size_t i = 0; i < body.vertices.size(); ++i)
                body.triangles.push_back(static_cast<uint32_t>(i));
        }
        return Ok{};
    }
};

void readMotion(const Json& motion, PhysicsBodyReadback& body) {
    body.has_motion = true;
    if (motion.contains("mass") && motion["mass"].is_number()) {
        body.has_mass = true;
        body.mass = motion["mass"].get<double>();
    }
    auto vec = [&](const char* key, Vec3& out) {
        if (motion.contains(key) && motion[key].is_array() && motion[key].size() == 3)
            for (int k = 0; k < 3; ++k)
                if (motion[key][static_cast<size_t>(k)].is_number())
                    out[k] = motion[key][static_cast<size_t>(k)].get<double>();
    };
    vec("centerOfMass", body.center_of_mass);
    vec("inertiaDiagonal", body.inertia_diagonal);
    if (motion.contains("inertiaOrientation") && motion["inertiaOrientation"].is_array() &&
        motion["inertiaOrientation"].size() == 4) {
        const Json& q = motion["inertiaOrientation"];
        if (q[0].is_number() && q[1].is_number() && q[2].is_number() && q[3].is_number())
            body.inertia_orientation = {q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>()};
    }
}

std::vector<std::string> stringList(const Json& object, const char* key) {
    std::vector<std::string> out;
    if (object.contains(key) && object[key].is_array())
        for (const Json& s : object[key])
            if (s.is_string()) out.push_back(s.get<std::string>());
    return out;
}

// "type key value ..." of root.extensions[extension].shapes[index] (numbers and number arrays of its parameter
// object, in file order), or "missing shape N" when there is none.
std::string describeImplicitShape(const Json& root, const char* extension, size_t index) {
    const Json* shapes = nullptr;
    if (root.contains("extensions") && root["extensions"].is_object() && root["extensions"].contains(extension) &&
        root["extensions"][extension].is_object() && root["extensions"][extension].contains("shapes"))
        shapes = &root["extensions"][extension]["shapes"];
    if (!shapes || !shapes->is_array() || index >= shapes->size() || !(*shapes)[index].is_object())
        return "missing shape " + std::to_string(index);
    const Json& shape = (*shapes)[index];
    const std::string type = shape.value("type", std::string());
    std::string text = type;
    if (shape.contains(type) && shape[type].is_object())
        for (auto it = shape[type].begin(); it != shape[type].end(); ++it) {
            text += " " + it.key();
            auto put = [&](const Json& v) {
                if (!v.is_number()) return;
                char buffer[32];
                std::snprintf(buffer, sizeof buffer, "%.6g", v.get<double>());
                text += std::string(" ") + buffer;
            };
            if (it->is_array())
                for (const Json& v : *it)
                    put(v);
            else
                put(*it);
        }
    return text;
}

}  // namespace

Result<PhysicsReadback> readGltfPhysics(const std::filesystem::path& path, const DracoMeshDecoder& draco_decoder) {
    const std::string file = path.string();
    if (Status header = checkGltfHeader(file, file); !header) return header.error();
    auto bytes = readInputFile(file, InputFileOptions{}, file);
    if (!bytes) return bytes.error();
    return readGltfPhysics(*bytes, path, nullptr, draco_decoder);
}

namespace {

// One KHR joint node and the limits of its physicsJoints entry (see PhysicsJointReadback).
PhysicsJointReadback readJoint(const Json& joint, const Json& node, int index, const std::vector<int>& parent,
                               const Json* root_ext) {
    PhysicsJointReadback out;
    out.node = index;
    out.parent_node = parent[static_cast<size_t>(index)];
    out.name = node.value("name", std::string());
    out.connected_node = joint.value("connectedNode", -1);
    if (out.connected_node >= 0 && static_cast<size_t>(out.connected_node) < parent.size())
        out.connected_parent = parent[static_cast<size_t>(out.connected_node)];
    out.joint = joint.value("joint", -1);
    if (!root_ext || !root_ext->contains("KHR_physics_rigid_bodies")) return out;
    const Json& khr = (*root_ext)["KHR_physics_rigid_bodies"];
    if (!khr.contains("physicsJoints") || !khr["physicsJoints"].is_array() || out.joint < 0 ||
        static_cast<size_t>(out.joint) >= khr["physicsJoints"].size())
        return out;
    const Json& description = khr["physicsJoints"][static_cast<size_t>(out.joint)];
    if (!description.contains("limits") || !description["limits"].is_array()) return out;
    for (const Json& limit : description["limits"]) {
        if (!limit.is_object() || !limit.contains("angularAxes") || !limit["angularAxes"].is_array()) continue;
        const Json& axes = limit["angularAxes"];
        if (axes == Json::array({0})) {
            out.has_twist = true;
            out.twist_min = limit.value("min", -3.141592653589793);
            out.twist_max = limit.value("max", 3.141592653589793);
        } else if (axes == Json::array({1, 2})) {
            out.has_swing = true;
            out.swing = limit.value("max", 3.141592653589793);
        } else if (axes == Json::array({1})) {
            out.has_swing1 = true;
            out.swing1_min = limit.value("min", -3.141592653589793);
            out.swing1_max = limit.value("max", 3.141592653589793);
        } else if (axes == Json::array({2})) {
            out.has_swing2 = true;
            out.swing2_min = limit.value("min", -3.141592653589793);
            out.swing2_max = limit.value("max", 3.141592653589793);
        }
    }
    return out;
}

}  // namespace

Result<PhysicsReadback> readGltfPhysics(std::string_view bytes, const std::filesystem::path& path,
                                        const std::map<size_t, std::string>* loaded_buffers,
                                        const DracoMeshDecoder& draco_decoder) {
    Reader reader;
    reader.draco_decoder = draco_decoder;
    reader.file = path.string();
    reader.folder = path.parent_path().empty() ? "." : path.parent_path();
    reader.loaded = loaded_buffers;
    auto container = splitGltfContainer(bytes, reader.file);
    if (!container) return container.error();
    reader.bin = container->bin;
    if (Status nesting = checkJsonNesting(container->json, reader.file, "JSON"); !nesting) return nesting.error();
    try {
        reader.root = Json::parse(container->json);
    } catch (const Json::exception& e) {
        return makeError(ErrorKind::InvalidInput, reader.file, "JSON", std::string("not valid JSON: ") + e.what(),
                         "bad-json");
    }
    if (!reader.root.is_object()) return reader.bad("JSON", "the root is not an object");
    try {
        PhysicsReadback out;
        out.extensions_used = stringList(reader.root, "extensionsUsed");
        out.extensions_required = stringList(reader.root, "extensionsRequired");
        const Json* nodes = reader.array("nodes");
        std::vector<int> parent(nodes ? nodes->size() : 0, -1);
        for (size_t i = 0; nodes && i < nodes->size(); ++i) {
            const Json& node = (*nodes)[i];
            if (node.is_object() && node.contains("children") && node["children"].is_array())
                for (const Json& c : node["children"])
                    if (c.is_number_unsigned() && c.get<size_t>() < parent.size())
                        parent[c.get<size_t>()] = static_cast<int>(i);
        }
        const Json* root_ext = reader.root.contains("extensions") && reader.root["extensions"].is_object()
                                   ? &reader.root["extensions"]
                                   : nullptr;
        if (root_ext && root_ext->contains("KHR_physics_rigid_bodies")) {
            const Json& khr = (*root_ext)["KHR_physics_rigid_bodies"];
            if (khr.contains("collisionFilters") && khr["collisionFilters"].is_array())
                for (const Json& f : khr["collisionFilters"])
                    out.collision_filters.emplace_back(stringList(f, "collisionSystems"),
                                                       stringList(f, "notCollideWithSystems"));
        }
        const Json* omi_shapes = nullptr;
        if (root_ext && root_ext->contains("OMI_physics_shape") && (*root_ext)["OMI_physics_shape"].contains("shapes"))
            omi_shapes = &(*root_ext)["OMI_physics_shape"]["shapes"];

        for (const char* extension : {"KHR_physics_rigid_bodies", "OMI_physics_body"}) {
            const bool khr = std::string(extension) == "KHR_physics_rigid_bodies";
            for (size_t i = 0; nodes && i < nodes->size(); ++i) {
                const Json& node = (*nodes)[i];
                if (!node.is_object() || !node.contains("extensions") || !node["extensions"].contains(extension))
                    continue;
                // A node with both extensions is listed once, from KHR.
                if (!khr && node["extensions"].contains("KHR_physics_rigid_bodies")) continue;
                const Json& ext = node["extensions"][extension];
                if (khr && ext.is_object() && ext.contains("joint") && !ext.contains("motion") &&
                    !ext.contains("collider")) {
                    out.joints.push_back(readJoint(ext["joint"], node, static_cast<int>(i), parent, root_ext));
                    continue;
                }
                PhysicsBodyReadback body;
                body.node = static_cast<int>(i);
                body.parent_node = parent[i];
                body.name = node.value("name", std::string());
                body.extension = extension;
                if (ext.contains("motion") && ext["motion"].is_object()) {
                    readMotion(ext["motion"], body);
                    body.is_kinematic = khr ? ext["motion"].value("isKinematic", false)
                                            : ext["motion"].value("type", std::string()) == "kinematic";
                }
                if (ext.contains("collider") && ext["collider"].is_object()) {
                    const Json& collider = ext["collider"];
                    const std::string where = "node " + std::to_string(i) + " " + extension + ".collider";
                    int64_t mesh = -1;
                    if (khr) {
                        body.collision_filter = collider.value("collisionFilter", -1);
                        if (collider.contains("geometry") && collider["geometry"].is_object()) {
                            const Json& geometry = collider["geometry"];
                            body.convex_hull = geometry.value("convexHull", false);
                            if (geometry.contains("shape") && geometry["shape"].is_number_unsigned())
                                body.implicit_shape = describeImplicitShape(reader.root, "KHR_implicit_shapes",
                                                                            geometry["shape"].get<size_t>());
                            if (geometry.contains("mesh")) {
                                mesh = geometry["mesh"].get<int64_t>();
                            } else if (geometry.contains("node")) {
                                const Json* target = reader.element("nodes", geometry["node"].get<int64_t>());
                                if (!target) return reader.bad(where, "geometry.node out of range");
                                mesh = target->value("mesh", int64_t{-1});
                            }
                        }
                    } else if (collider.contains("shape") && omi_shapes && omi_shapes->is_array()) {
                        const int64_t s = collider["shape"].get<int64_t>();
                        if (s < 0 || static_cast<size_t>(s) >= omi_shapes->size())
                            return reader.bad(where, "shape out of range");
                        const Json& shape = (*omi_shapes)[static_cast<size_t>(s)];
                        const std::string type = shape.value("type", std::string());
                        body.convex_hull = type == "convex" || type == "hull";
                        if (type == "sphere" || type == "box" || type == "capsule")
                            body.implicit_shape =
                                describeImplicitShape(reader.root, "OMI_physics_shape", static_cast<size_t>(s));
                        if (shape.contains(type) && shape[type].is_object() && shape[type].contains("mesh"))
                            mesh = shape[type]["mesh"].get<int64_t>();
                        else if (shape.contains("mesh"))
                            mesh = shape["mesh"].get<int64_t>();
                    }
                    if (mesh >= 0) {
                        Status st = reader.readMesh(mesh, body);
                        if (!st) return st.error();
                    }
                }
                out.bodies.push_back(std::move(body));
            }
        }
        return out;
    } catch (const Json::exception& e) {
        return reader.bad("JSON", std::string("unexpected value type: ") + e.what());
    }
}

}  // namespace proxycook
