// io: Draco (core encoder/decoder only, never Draco's glTF I/O) for small triangle meshes such as collider hulls
// written with KHR_draco_mesh_compression.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"

namespace proxycook {

struct DracoTriangleMesh {
    std::string bytes;              // the Draco bitstream (empty when decoding)
    int position_attribute_id = 0;  // unique id of POSITION in the bitstream (KHR_draco "attributes" value)
    std::vector<float> positions;   // xyz per point, as the bitstream decodes (Draco may reorder points)
    std::vector<uint32_t> indices;  // three per triangle, into positions
    std::vector<float> min, max;    // bounds of positions (3 each), for the glTF accessor
};

// Encodes positions (xyz) and triangle indices with Draco's edgebreaker and decodes the result again, so the
// returned positions/indices/bounds are exactly what a reader gets. `position_bits`: 1..30 quantises POSITION to
// that many bits over the mesh's largest extent (error <= extent / 2^(bits+1) per coordinate), 0 stores the
// float positions losslessly. Errors: Usage (bad bits, index count not a multiple of 3, an index out of range),
// Processing (Draco failed to encode, or the decoded mesh lost points or triangles).
Result<DracoTriangleMesh> encodeDracoTriangles(std::span<const float> positions, std::span<const uint32_t> indices,
                                               int position_bits);

// Decodes a Draco mesh bitstream: positions of the attribute with `position_attribute_id` and the triangles.
// Errors: InvalidInput (not a Draco mesh, no such attribute).
Result<DracoTriangleMesh> decodeDracoTriangles(std::string_view bytes, int position_attribute_id);

}  // namespace proxycook
