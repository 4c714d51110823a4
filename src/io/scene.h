// io: glTF 2.0 (.gltf with external or data: buffers, .glb), KHR_draco_mesh_compression, KHR_mesh_quantization,
// sparse accessors -> Scene, everything decoded to double and validated at the boundary.
//
// This is the only stage that includes tiny_gltf.h or Draco headers. Nothing here is a third-party type.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"
#include "io/animation.h"

namespace proxycook {

struct SceneNode {
    std::string name;           // may be empty
    int parent = -1;            // index into Scene::nodes; -1 for a root
    std::vector<int> children;  // in the file's order
    Mat4 local;                 // from TRS (T*R*S) or matrix; parent-relative
    int mesh = -1;              // index into Scene::meshes, -1 if none
    int skin = -1;              // index into Scene::skins, -1 if none
    // The node carries a physics collider or trigger (KHR_physics_rigid_bodies, OMI_physics_body), or is the node
    // a KHR collider's geometry names: its mesh is collision geometry (e.g. the hulls of an earlier cook), not part
    // of the character's surface.
    bool collision_geometry = false;
};

// One TRIANGLES primitive (strips and fans converted; other modes are skipped with a warning and not listed).
struct ScenePrimitive {
    int index = 0;                  // primitive index within its glTF mesh (kept even when others were skipped)
    std::vector<Vec3> positions;    // POSITION as stored (mesh space, dequantized / un-normalized), finite
    std::vector<uint32_t> indices;  // triangle list, 3 per triangle, each < positions.size()
    // Skinning influences, vertex-major: for vertex v and slot k < influences_per_vertex,
    // joints[v * influences_per_vertex + k] indexes skin.joints and weights[...] is its weight.
    // influences_per_vertex = 4 * (number of JOINTS_n/WEIGHTS_n pairs); 0 when the primitive has none.
    // Weights are finite and >= 0; a vertex whose weights did not sum to 1 was renormalised (all-zero stays zero).
    int influences_per_vertex = 0;
    std::vector<uint32_t> joints;
    std::vector<double> weights;
};

struct SceneMesh {
    std::string name;
    std::vector<ScenePrimitive> primitives;
};

struct SceneSkin {
    std::string name;
    std::vector<int> joints;                  // node indices, each valid
    std::vector<Mat4> inverse_bind_matrices;  // one per joint (identity when the accessor is absent), finite, affine
    int skeleton = -1;                        // node index or -1
};

struct Scene {
    std::string file;                     // the path as given by the user
    std::string sha256;                   // lowercase hex digest of the file's bytes
    std::vector<std::string> files_read;  // the input then every external buffer it loaded, in load order
    std::vector<SceneNode> nodes;         // acyclic, parent/children consistent
    std::vector<SceneMesh> meshes;
    std::vector<SceneSkin> skins;
    std::vector<Warning> warnings;  // e.g. weights-renormalized (one per primitive, with a count)
    // The file's animations (readAnimations, io/animation.h), for the ragdoll joint limits. An animation that
    // readAnimations refuses leaves `animations` empty and its error in `animation_error`: only the stages that use
    // animations (--bodies ragdoll) fail on it, a plain cook does not.
    std::vector<Animation> animations;
    std::optional<Error> animation_error;
    // The bytes loadScene read and checked, for writers that copy the input (the glTF writer): the file itself and
    // each buffer's uri data (external file or decoded data: URI) by buffer index (a GLB's BIN chunk is in
    // source_bytes). Nothing reads the input's files a second time, so what is written is what was checked.
    std::string source_bytes;
    std::map<size_t, std::string> buffer_bytes;
};

struct LoadOptions {
    // Directories that external URIs may resolve into, besides the input file's own folder (and below).
    std::vector<std::string> allowed_dirs;
    // Refuse decoding more than this many bytes of vertex/index data in total, counted as 8 bytes per decoded double
    // (what loading allocates, not the file's packed bytes). 0 = the default: 64 x (input file + external buffer
    // files), at least 16 MiB, so a tiny file cannot make the loader allocate more than ~100 MB.
    uint64_t max_decoded_bytes = 0;
    // Refuse (InvalidInput, before decoding anything) a file whose triangle primitives' POSITION counts sum to more
    // than this (0 = no cap). The CLI's --max-vertices-total.
    uint64_t max_vertices_total = 0;
};

// Loads and validates a glTF/GLB file. Errors: Io (cannot read), InvalidInput (malformed, out of range, NaN/Inf,
// cycles, bad skin, unsafe URI), Unsupported (a required extension we do not handle, named in the message).
Result<Scene> loadScene(const std::string& path, const LoadOptions& options = {});

// World (scene-rest) transform of every node: parent world * local.
std::vector<Mat4> computeWorldTransforms(const Scene& scene);

}  // namespace proxycook
