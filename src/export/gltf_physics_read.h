// export: the physics extensions of a glTF read back (KHR_physics_rigid_bodies, OMI_physics_body/shape, the joints
// --bodies ragdoll writes): for `inspect`, the re-cook of a cooked file and round-trip tests. The writer is
// gltf_physics.h.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"

namespace proxycook {

struct PhysicsBodyReadback {
    int node = -1;          // the node carrying the body
    int parent_node = -1;   // the node listing it as a child, or -1
    std::string name;       // node name
    std::string extension;  // "KHR_physics_rigid_bodies" or "OMI_physics_body"
    bool has_motion = false;
    bool is_kinematic = false;  // KHR isKinematic, or OMI motion.type "kinematic"
    bool has_mass = false;
    double mass = 0;
    Vec3 center_of_mass;
    Vec3 inertia_diagonal;
    Quat inertia_orientation;
    int collision_filter = -1;  // KHR collider.collisionFilter
    int mesh = -1;              // the collider's mesh (geometry.mesh, the mesh of geometry.node, or the OMI shape's)
    bool convex_hull = false;   // KHR geometry.convexHull, or OMI shape type convex/hull
    bool draco_compressed = false;  // the primitive uses KHR_draco_mesh_compression (decoded only with a decoder)
    std::vector<Vec3> vertices;     // POSITION of the mesh's first primitive, in the collider node's frame
    std::vector<uint32_t> triangles;
    // A KHR_implicit_shapes (geometry.shape) or OMI sphere/box/capsule collider: its type and parameters as
    // written, e.g. "capsule height 0.3 radiusTop 0.05 radiusBottom 0.04"; empty for mesh colliders.
    std::string implicit_shape;
};

// A KHR_physics_rigid_bodies joint node (--bodies ragdoll writes one per parent/child body pair).
struct PhysicsJointReadback {
    int node = -1;              // the node carrying the joint
    int parent_node = -1;       // the node listing it as a child (its body's collider node in our files), or -1
    std::string name;           // node name
    int connected_node = -1;    // joint.connectedNode
    int connected_parent = -1;  // the node listing the connected node as a child, or -1
    int joint = -1;             // index into physicsJoints
    // From physicsJoints[joint].limits, radians: the 2D angular limit on axes [1, 2] (cone) and the 1D one on [0].
    bool has_swing = false, has_twist = false;
    double swing = 0, twist_min = 0, twist_max = 0;
    // The 1D angular limits on axis [1] and on [2] (per-axis swing, --swing-limits axes); a missing min/max is -pi/pi.
    bool has_swing1 = false, has_swing2 = false;
    double swing1_min = 0, swing1_max = 0, swing2_min = 0, swing2_max = 0;
};

struct PhysicsReadback {
    std::vector<PhysicsBodyReadback> bodies;   // KHR bodies first (node order), then OMI-only ones
    std::vector<PhysicsJointReadback> joints;  // KHR joint nodes (node order); not in `bodies`
    // KHR collisionFilters: per filter, its systems and its notCollideWithSystems.
    std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> collision_filters;
    std::vector<std::string> extensions_used;
    std::vector<std::string> extensions_required;
};

// Decodes one KHR_draco_mesh_compression bitstream into positions (xyz) and triangle indices; the caller passes
// a wrapper of src/io's decodeDracoTriangles (this stage does not link Draco).
struct DracoDecodedMesh {
    std::vector<float> positions;
    std::vector<uint32_t> indices;
};
using DracoMeshDecoder = std::function<Result<DracoDecodedMesh>(std::string_view bytes, int position_attribute_id)>;

// Parses the physics extensions of a .gltf/.glb file (buffers: GLB BIN chunk, data: URIs, files beside it).
// Draco-compressed collider meshes are decoded with `draco_decoder` when given (else only flagged).
// Errors: Io (unreadable file or buffer), InvalidInput (malformed JSON/GLB, indices out of range, a Draco
// bitstream the decoder rejects).
// The file is read once through io's capped reader and its buffers through the confined reader (the file's folder
// only); the overload below works from bytes a loader already read and checked (Scene::source_bytes and
// Scene::buffer_bytes), reading nothing.
Result<PhysicsReadback> readGltfPhysics(const std::filesystem::path& path, const DracoMeshDecoder& draco_decoder = {});
Result<PhysicsReadback> readGltfPhysics(std::string_view bytes, const std::filesystem::path& path,
                                        const std::map<size_t, std::string>* loaded_buffers,
                                        const DracoMeshDecoder& draco_decoder = {});

}  // namespace proxycook
