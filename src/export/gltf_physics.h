// export: the input glTF scene written back with one collider body per proxy body, as glTF physics extensions
// (KHR_physics_rigid_bodies, OMI_physics_body + OMI_physics_shape). Reading them back is gltf_physics_read.h; the
// bind-pose overlap search that feeds the disabled collision pairs is hull/body_overlap.h.
//
// The input is kept whole, except for what an earlier proxycook cook of it added (previous_cook.h): those bodies
// are replaced, so cooking a cooked file gives the same bytes as cooking the original. Its JSON is parsed as an ordered
// tree and only appended to: new accessors, bufferViews, meshes, nodes and (for .gltf output) one new buffer; each
// joint node's `children` gains its collider node; document-level extension objects gain entries; `extensionsUsed`
// gains the names we add (never `extensionsRequired`, which Blender refuses for physics). Every existing index, key
// order, extension and extra passes through unchanged; input Draco meshes keep their compressed bufferViews.
//
// Buffers:
//   .glb output: one BIN chunk = the bytes of buffers[0] (the input's BIN chunk, a data: URI decoded, or the
//     external file read from the input's folder) + zero padding to 4 + our data; buffers[0] loses its uri and
//     gets the new byteLength. Further input buffers keep their URIs (relative ones rewritten so they resolve
//     from the output's folder; data: URIs untouched). An input without buffers gets buffers[0] for our data.
//   .gltf output: our data goes into a new buffer "<output stem>.physics.bin" beside the output. A GLB input's
//     BIN chunk becomes "<output stem>.bin". Relative URIs of buffers and images are rewritten for the output's
//     folder (percent-encoded); data: and absolute URIs are untouched.
// Library code never writes files: the result lists every file to write (path -> bytes); the caller writes each
// one atomically. It reads no file when given the loader's buffers (see writeGltfPhysics).
// JSON is written compact (GLB JSON chunk space-padded; .gltf with one trailing newline) unless indent_gltf.
//
// Per body b (in document order) the writer adds:
//   - mesh "<name>_hull": one TRIANGLES primitive (faces fanned), POSITION float32 with min/max, unsigned
//     short/int indices, no material. Vertices are the hull in the joint's bind frame, rounded to float.
//   - node "<name>_collider", child of the joint node body.node, identity transform. With KHR it carries
//     extensions.KHR_physics_rigid_bodies = { motion: { isKinematic, mass, centerOfMass, inertiaDiagonal,
//     inertiaOrientation }, collider: { geometry: { convexHull: true, mesh | node }, collisionFilter } }.
//     With OMI: extensions.OMI_physics_body = { motion: { type: kinematic|dynamic, mass, centerOfMass,
//     inertiaDiagonal, inertiaOrientation }, collider: { shape } } and a document-level OMI_physics_shape shape
//     { type: "convex", convex: { mesh } }.
//   - with mesh_on_collider_node, the collider node's own `mesh` is the hull (Blender only makes rigid bodies of
//     objects that have a mesh), and with hide_collider_meshes it also gets KHR_node_visibility { visible: false }
//     so viewers that know that extension do not draw it.
//   - with ColliderRef::Node, a helper node "<name>_hull" holding the hull mesh, in no scene, and
//     geometry.node pointing at it (the published 2025 schema's form).
// Motion: isKinematic true (--bodies kinematic: hitboxes that follow the animation) or false (dynamic); mass,
// centerOfMass (joint frame = collider frame), inertiaDiagonal (principal moments) and inertiaOrientation
// (x, y, z, w: principal axes -> joint frame) only when mass and all moments are finite and > 0 (the schema's
// exclusiveMinimum), otherwise left to the engine.
// Readers, as checked: the Blender add-on's 0.6.0 release reads neither geometry.mesh nor geometry.node (revisions
// before it read geometry.node); the published @babylonjs/loaders (9.33.1) has no KHR_physics_rigid_bodies support.
// The default follows the 2026 draft (what the add-on's exporter writes). Mass is kg, inertia kg·m² (a loader for a
// per-unit-mass API divides by mass); centerOfMass is in the collider node's space (joint-local units). The
// document-level KHR_physics_rigid_bodies object is always written (the add-on finds no bodies without it); an
// unnamed joint's nodes are "joint<J>_collider" / "joint<J>_hull" ("skin<S>_joint<J>_…" for skins after the first).
// Collision filters (KHR only, written when some pair is disabled): every body gets a filter with its own
// collision system (the body name, or "<name>#<index>" when names repeat or are empty; "#<index>" for all if that
// still collides) and notCollideWithSystems
// listing the systems of its disabled partners (omitted when it has none).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"
#include "export/proxy.h"

namespace proxycook {

enum class PhysicsFlavor { Khr, Omi, Both };   // --gltf-physics khr|omi|both
enum class ColliderRef { Mesh, Node };         // --collider-ref mesh|node
enum class BodyMotion { Kinematic, Dynamic };  // --bodies kinematic|dynamic

// Draco encoding of one hull (positions float xyz, triangle indices) into the bytes of a Draco mesh, and the
// attribute id of POSITION in it. The writer stays free of Draco: the caller wraps src/io's encodeDracoTriangles.
struct DracoEncodedMesh {
    std::string bytes;
    int position_attribute_id = 0;
    int64_t vertex_count = 0;  // points and indices of the mesh as it decodes (the accessors' counts)
    int64_t index_count = 0;
    std::vector<float> decoded_min, decoded_max;  // POSITION bounds as decoded (3 each): the accessor's min/max
};
using DracoMeshEncoder =
    std::function<Result<DracoEncodedMesh>(std::span<const float> positions, std::span<const uint32_t> indices)>;

struct GltfPhysicsSettings {
    PhysicsFlavor flavor = PhysicsFlavor::Khr;
    ColliderRef collider_ref = ColliderRef::Mesh;
    BodyMotion motion = BodyMotion::Kinematic;
    bool mesh_on_collider_node = true;  // --collider-mesh-on-node / --no-collider-mesh-on-node
    bool hide_collider_meshes = true;   // KHR_node_visibility visible:false on collider nodes carrying the mesh
    // --draco: when set, the hull primitives carry KHR_draco_mesh_compression (the extension is then also listed
    // in extensionsRequired, as the Draco spec asks when there is no uncompressed fallback).
    DracoMeshEncoder draco_encoder;
    // .gltf output: two-space indented JSON instead of compact (nlohmann puts every array element on its own
    // line, so an indented CesiumMan is ~1.7x the size of the compact one).
    bool indent_gltf = false;
    std::string generator;  // appended to asset.generator when non-empty ("<old>; <generator>")
};

struct GltfOutputFile {
    std::filesystem::path path;  // the output path given, or a sibling of it
    std::string bytes;
};

// What was added, for messages and tests.
struct GltfPhysicsSummary {
    int bodies_written = 0;
    int first_new_node = 0;     // collider node of body b is first_new_node + b (helper nodes follow them)
    int first_new_mesh = 0;     // hull mesh of body b is first_new_mesh + b
    int collision_filters = 0;  // filters added
    std::vector<std::string> extensions_added;  // names appended to extensionsUsed
    int previous_bodies_removed = 0;            // bodies of an earlier proxycook cook of this file that were replaced
    std::vector<Warning> warnings;              // "previous-cook-replaced", "physics-kept" (bodies the input keeps)
};

struct GltfPhysicsOutput {
    std::vector<GltfOutputFile> files;  // the main output first
    GltfPhysicsSummary summary;
};

// Writes `document`'s bodies onto the input glTF. `input_path` (.gltf or .glb, as the user named it) locates
// relative URIs and names errors; `input_bytes` is that file's content. `loaded_buffers` (Scene::buffer_bytes:
// buffer index -> the bytes loadScene read for its uri) supplies an external buffers[0] for .glb output, so the
// writer copies exactly what the loader checked; without it that one file is read through io's confined reader
// (gltf_container.h: the input's folder only). `output_path` must end in .gltf or .glb
// (case-insensitive) and decides the container. Bodies need body.node to be a node of the input and shapes[0] a
// hull with faces; disabled_collisions index bodies.
// Errors: InvalidInput (malformed JSON/GLB, a body node out of range, a bad buffer URI), Io (an external
// buffers[0] that cannot be read; a member the writer reads of the wrong type or an index out of range: code
// "bad-member", `where` its JSON pointer), Usage (an output extension other than .gltf/.glb), Processing (a non-finite
// number, a hull without faces, a Draco encoder failure).
Result<GltfPhysicsOutput> writeGltfPhysics(const ProxyDocument& document, const std::filesystem::path& input_path,
                                           std::string_view input_bytes, const std::filesystem::path& output_path,
                                           const GltfPhysicsSettings& settings,
                                           const std::map<size_t, std::string>* loaded_buffers = nullptr);

}  // namespace proxycook
