// The valid model every malformed case starts from (built with tools/gltf_builder), and the byte writers (GLB,
// .gltf with a data: URI or an external .bin) of the mutated documents. Everything is built byte by byte, so the
// output is identical on every run.
//
// The base model: two boxes skinned to a two-joint rig. It cooks into two bodies; each case changes one thing.
//   nodes:     0 'root' (children [1]), 1 'arm' (translation 0 1 0), 2 'body' (mesh 0, skin 0)
//   skin 0 'rig': joints [0, 1], inverseBindMatrices accessor 4 (identity; translation 0 -1 0), skeleton 0
//   mesh 0 'body': one TRIANGLES primitive, attributes POSITION 0, JOINTS_0 1, WEIGHTS_0 2, indices 3
//   accessor / bufferView i (one view per accessor, in buffer 0):
//     0 POSITION  VEC3 float          16 vertices: box A (vertices 0-7, joint 0), box B (8-15, joint 1)
//     1 JOINTS_0  VEC4 unsigned byte  16
//     2 WEIGHTS_0 VEC4 float          16
//     3 indices   SCALAR unsigned short 72 (12 triangles per box)
//     4 IBM       MAT4 float          2
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "gltf_builder/gltf_builder.h"

namespace proxycook::genbad {

using gltf_builder::encodeBase64;
using gltf_builder::Json;
using gltf_builder::kFloat;
using gltf_builder::kUnsignedByte;
using gltf_builder::kUnsignedShort;

constexpr int kPositions = 0, kJoints = 1, kWeights = 2, kIndices = 3, kInverseBinds = 4;  // accessor = view index
constexpr int kVertexCount = 16, kIndexCount = 72, kJointCount = 2;

struct Model {
    Json doc;         // glTF JSON; buffers[0] carries byteLength and no uri (the writers add one)
    std::string bin;  // the bytes of buffer 0
};

Model makeBaseModel();

// Byte offset of bufferView `view` in buffer 0 (reads the document, so it follows mutations).
size_t viewOffset(const Model& model, int view);

// Little-endian stores into model.bin, addressed within one of the base views: component `component` of element
// `index` (elements are tightly packed: VEC3/VEC4/MAT4 floats, VEC4 bytes, SCALAR unsigned shorts).
void putFloat(Model& model, int view, int index, int component, float value);
void putU16(Model& model, int view, int index, uint16_t value);
void putU8(Model& model, int view, int index, int component, uint8_t value);

// Appends bytes (padded to 4) as a new bufferView of buffer 0; updates the buffer's byteLength. Returns the view.
int appendView(Model& model, std::string_view bytes);

// Serialised JSON. String values "@RAW:text@" are replaced by text unquoted (for numbers JSON cannot hold, such as
// 1e400); `indent` as nlohmann's dump.
std::string dumpJson(const Json& doc);

// A GLB: 12-byte header, JSON chunk (space padded), BIN chunk (zero padded) when `bin` is not empty.
std::string toGlb(const std::string& json_text, std::string_view bin);
std::string toGlb(const Model& model);  // buffer 0 without uri, byteLength as in the document
// .gltf text with buffer 0 as a base64 data: URI.
std::string toDataUriGltf(const Model& model);
// .gltf text with buffer 0 pointing at `uri` (the caller writes the .bin).
std::string toExternalGltf(const Model& model, const std::string& uri);

// Offsets inside a GLB made by toGlb: where the JSON chunk's bytes start/end and the BIN chunk's header starts.
struct GlbLayout {
    size_t json_begin = 20;
    size_t json_end = 20;  // = BIN chunk header start
    size_t bin_begin = 0;  // first byte of BIN data
    size_t bin_end = 0;    // = total length
};
GlbLayout glbLayout(std::string_view glb);

void storeU32(std::string& bytes, size_t offset, uint32_t value);

}  // namespace proxycook::genbad
