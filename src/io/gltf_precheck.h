// Checks on the raw file that must happen before tinygltf sees it: GLB framing, JSON syntax, required extensions,
// URI safety, and the Draco references that tinygltf's decoder indexes without bounds checks. Internal to io.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/result.h"
#include "io/gltf_container.h"

namespace proxycook {

// The parts of the file (gltf_container.h): JSON text, the chunks after it, the BIN chunk.
using GlbView = gltf_container::GlbParts;

// tinygltf 2.7 refuses a skin without inverseBindMatrices, which glTF 2.0 makes optional (identity): give such
// skins an explicit -1, which it reads as "absent". True when the JSON was changed.
bool patchJsonForTinygltf(nlohmann::json& root);
// The file bytes to hand tinygltf after patching: the dumped JSON, or a GLB rebuilt around it.
std::string rebuildInput(const GlbView& glb, const nlohmann::json& root);

// Parses the JSON text; syntax errors say so, with nlohmann's line/column.
Result<nlohmann::json> parseGltfJson(const std::string& file, std::string_view text);

// External files and data: URIs of the buffers, read through gltf_container's confined reader, each distinct
// file once (recorded once in *files_read), and kept: the loader hands these bytes to tinygltf and to the Scene, so
// nothing reads the files a second time.
struct ConfinedFiles {
    std::vector<std::filesystem::path> roots;  // gltf_container::allowedRoots
    std::vector<std::string>* files_read = nullptr;
    uint64_t bytes_read = 0;                          // total size of the distinct files read
    std::map<std::string, std::string> by_canonical;  // canonical path -> bytes
    std::map<size_t, std::string> buffers;            // buffer index -> its uri's bytes (external file or data: URI)

    // The bytes of the file `uri` names from `base_dir` (cached). Errors: InvalidInput "unsafe-uri" (outside the
    // roots, or a URI breaking gltf_container's rules), "bad-buffer" (missing, not a regular file), "file-too-large".
    Result<const std::string*> read(const std::string& file, const std::string& where, const std::string& uri,
                                    const std::filesystem::path& base_dir);
};

// asset.version, and the JSON types of every field of nodes, meshes (and their primitives), accessors, bufferViews,
// buffers and skins that loading relies on (required fields present), naming the object by index: tinygltf silently
// ignores some wrong types (a `children` object) and reports others without saying which object. Index ranges are
// not checked here (the scene builder and accessor decoder do, with more context).
Status checkGltfStructure(const std::string& file, const nlohmann::json& root);

// Sum of the POSITION accessor counts of the TRIANGLES/STRIP/FAN primitives (the ones loadScene decodes), saturating
// at UINT64_MAX; primitives whose POSITION is not a valid accessor reference count 0.
uint64_t countTriangleVertices(const nlohmann::json& root);

// A running total of decoded bytes checked before every allocation: 8 per decoded double for accessors, Draco's
// own allocations (DracoDeclaredSize::estimatedBytes) for Draco streams.
struct DecodeBudget {
    uint64_t limit = 0;        // bytes
    uint64_t used = 0;         // bytes
    std::string limit_origin;  // how the limit was chosen, for the refusal message ("the default: ..."), may be empty
};

// The loader's decode limit in bytes (LoadOptions::max_decoded_bytes): `option` when non-zero, else 64 x
// `bytes_read` (the input and its external buffers), at least 16 MiB. `origin`, when given, gets how the default
// was chosen ("" for an explicit option), for refusal messages.
uint64_t decodeLimitBytes(uint64_t option, uint64_t bytes_read, std::string* origin);

// The sizes a Draco mesh stream declares in its connectivity header, read without decoding it (the layouts of
// bitstreams 1.0 to 2.2, as Draco 1.5's decoders read them). Draco allocates from these before it reads the data
// they describe (the edgebreaker decoder reserves per face and sizes its corner tables from them), so they are
// charged against the decode limit first. Returns false with `why` when the header cannot be read.
struct DracoDeclaredSize {
    uint64_t faces = 0;
    uint64_t points = 0;          // sequential: num_points; edgebreaker: encoded vertices + split symbols
    uint64_t attribute_data = 0;  // edgebreaker: attribute connectivities, each one more corner table
    // About what Draco allocates to decode it: per face 3 corner-to-vertex and 3 opposite-corner int32s plus two
    // per-face reservations (32 bytes), 24 more per attribute connectivity, and 3 float32s per point. At most
    // 2^32 x 6152 + 2^33 x 12 < 2^46: no overflow.
    uint64_t estimatedBytes() const { return faces * (32 + 24 * attribute_data) + 12 * points; }
};
bool readDracoDeclaredSize(std::string_view stream, DracoDeclaredSize& size, std::string& why);

// Reads the stream's declared size and charges it to `budget` before anything decodes the stream. Errors
// (InvalidInput, no file or place: the caller adds them): "draco-decode" when the header cannot be read,
// "decode-limit" when the declared size does not fit what is left of the budget.
Status chargeDracoStream(std::string_view stream, DecodeBudget& budget);

// In order: extensionsRequired (Unsupported), checkGltfStructure, the vertex cap (`max_vertices_total`, 0 = none;
// InvalidInput), buffer/image URIs (InvalidInput), every buffer's data present with at least its byteLength (GLB BIN
// chunk, data: URI, external file; each is read here, into files.buffers), Draco references and streams (InvalidInput:
// every KHR_draco_mesh_compression stream is decoded once here, because tinygltf's decoder dereferences a missing
// attribute id, overruns a 4-value array for attributes of more than 4 components, loads DT_BOOL data as C++ bool
// and reads face 0 of a mesh without faces; every mapped attribute must also be numeric, have as many components as
// its accessor's type and every value must convert to the accessor's componentType). Before a stream is decoded,
// the sizes it declares (readDracoDeclaredSize), summed over the file's streams, must stay within the decode limit
// (decodeLimitBytes(max_decoded_bytes, input_bytes + the external files read)): a 300-byte stream declaring 2^30
// faces is refused before Draco allocates gigabytes for it.
Status precheckGltfJson(const std::string& file, const nlohmann::json& root, const GlbView& glb,
                        const std::filesystem::path& base_dir, ConfinedFiles& files, uint64_t max_vertices_total = 0,
                        uint64_t max_decoded_bytes = 0, uint64_t input_bytes = 0);

}  // namespace proxycook
