// Bounds-checked decoding of glTF accessors to double. Internal to io (it sees tinygltf types; the stage header
// scene.h does not).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "common/result.h"
#include "io/gltf_precheck.h"  // DecodeBudget

namespace proxycook {

struct AccessorContext {
    const std::string* file = nullptr;  // for Error::file
    std::string where;                  // "mesh 0 'Body' primitive 1 accessor 7 (POSITION)"
    // Buffer views at this index and above were made by tinygltf's Draco decoder: tightly packed, offset 0 (the
    // stride and offset tinygltf writes there are the Draco attribute's own, not necessarily the accessor's).
    int first_synthetic_view = 1 << 30;
};

// Components per element of an accessor type (SCALAR 1 ... MAT4 16), 0 when unknown.
int componentCountOf(int type);

// Decodes `accessor_index` to count * components doubles (element-major), applying `normalized` (glTF 2.0 §3.11),
// byteStride, the accessor's and view's byteOffset and sparse substitution. Every size is checked against the real
// buffer sizes with overflow-safe 64-bit arithmetic before anything is allocated. Fails with InvalidInput naming
// ctx.where. `expected_type` (TINYGLTF_TYPE_*) is checked when >= 0.
Result<std::vector<double>> decodeAccessor(const tinygltf::Model& model, int accessor_index, int expected_type,
                                           const AccessorContext& ctx, DecodeBudget& budget);

}  // namespace proxycook
