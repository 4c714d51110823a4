// The characters the generator writes, and the pieces they share.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "gltf_builder/gltf_builder.h"
#include "solids.h"

namespace proxycook::gen {

using gltf_builder::appendValue;
using gltf_builder::dataUri;
using gltf_builder::GltfBuilder;
using gltf_builder::Json;
using gltf_builder::kArrayBuffer;
using gltf_builder::kElementArrayBuffer;
using gltf_builder::kFloat;
using gltf_builder::kModeTriangleStrip;
using gltf_builder::kUnsignedByte;
using gltf_builder::kUnsignedInt;
using gltf_builder::kUnsignedShort;

// One file to write: path relative to the output directory, and its bytes.
struct OutputFile {
    std::string path;
    std::string bytes;
};

// testdata/boxman.gltf + boxman.bin, boxman.glb, boxman_offset.glb and expected/boxman*.json.
std::vector<OutputFile> makeBoxman();
// testdata/layouts.gltf (embedded buffer) and expected/layouts.json.
std::vector<OutputFile> makeLayouts();
// The benchmark character as GLB bytes: `joints` joints, `vertices` vertices, clouds from mt19937(seed).
std::string makeBigCharacter(int vertices, int joints, std::uint32_t seed);

// ---- shared helpers (characters_common.cpp) ----

// A builder whose document starts asset (generator proxycook_gen_testdata), scene 0, scenes [{nodes: []}], nodes,
// meshes, skins: the characters fill those in, and this fixes the members' order in the files.
GltfBuilder characterBuilder();

// A joint (or plain node) of a generated skeleton: glTF TRS without scale.
struct NodeSpec {
    std::string name;
    int parent = -1;  // index into the same table, -1 for a scene root
    Vec3 translation;
    Quat rotation;
};

// composeTrs of the spec with every rotation entry within 1e-9 of an integer snapped to it: the generator only
// uses rotations by multiples of 90° about axes and by 120° about (1,1,1), whose matrices are exactly 0/±1, so
// world and inverse bind matrices stay exact in float.
Mat4 exactLocalMatrix(const NodeSpec& spec);
// World matrices of a table ordered parents-first.
std::vector<Mat4> worldMatrices(const std::vector<NodeSpec>& specs);

// The value as a float, failing (std::runtime_error) unless the conversion is exact: the characters promise that
// inverseBindMatrix * POSITION returns the local shape exactly.
float exactFloat(double value, const char* what);

// glTF node JSON for a spec: name, then translation/rotation when not identity.
Json nodeJson(const NodeSpec& spec);

// Column-major float bytes of matrices, each entry converted with exactFloat.
std::string matrixBytes(const std::vector<Mat4>& matrices);

// Component-wise min and max of points (for POSITION accessors).
void pointBounds(const std::vector<Vec3>& points, std::vector<double>& min, std::vector<double>& max);

// One expected collision body, written to expected/*.json.
struct ExpectedBody {
    std::string name;
    int node = -1;
    int joint = -1;
    int parent = -1;                // index into the bodies, -1 = none
    std::vector<int> merged_nodes;  // ascending
    int points = 0;                 // distinct points the body receives (its own + merged + rigid attachments)
    std::string solid;              // what the body is, for people
    std::vector<Vec3> hull_vertices;
    int hull_faces = 0;  // polygon faces of the convex hull (coplanar triangles merged)
    Moments moments;
};

Json vec3Json(Vec3 v);
Json expectedBodyJson(const ExpectedBody& body, double density);

}  // namespace proxycook::gen
