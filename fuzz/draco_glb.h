// The fixed GLB that fuzz_draco wraps around a Draco payload, shared with the seed writer so seeds and target
// agree on the input format: byte 0 chooses variants of the JSON, the remaining bytes are the BIN chunk, all of it
// the bufferView of one KHR_draco_mesh_compression primitive.
//   bits 0-1: indices componentType: 0 UNSIGNED_BYTE, 1 UNSIGNED_SHORT, 2 UNSIGNED_INT, 3 no indices accessor
//   bits 2-3: the Draco attribute id the extension gives POSITION (0 to 3)
//   bit 4:    POSITION accessor declared as normalized SHORT (KHR_mesh_quantization) instead of FLOAT
//   bit 5:    the node is a skinned joint-less mesh under a joint (a rigid attachment), so partitioning runs too
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace proxycook::fuzz {

std::string makeDracoGlb(uint8_t variant, std::string_view payload);

}  // namespace proxycook::fuzz
