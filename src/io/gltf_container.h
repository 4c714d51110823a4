// io: the one glTF container module. GLB split/join, base64 and data: URIs, URI reference decoding, and the
// confined reader of external files, used by every glTF reader and writer (loadScene and its pre-check, the glTF
// physics writer, the physics read-back of `inspect`). One set of rules, so a URI cannot mean one file to the check
// and another to the reader.
//
// URI rules (buffers and images): a data: URI must be base64 (";base64,"); anything else must be a relative
// reference without a scheme, not absolute, with no query ('?') or fragment ('#') (they name no file and readers
// disagree about them), '+' taken literally (RFC 3986; it is not a space), every '%' followed by two hex digits,
// and no NUL once decoded. The decoded path, resolved against the input's folder with symbolic links followed, must
// lie inside one of the allowed roots (the input's folder first, then --allow-path folders).
//
// Reading: every file goes through readInputFile (common/input_file.h): regular files only (FIFOs and devices are
// refused without blocking), read against a size cap. The confined reader also checks the file it actually opened
// (through /proc/self/fd) against the roots, so a path swapped for a symbolic link between check and open is caught.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/input_file.h"
#include "common/result.h"

namespace proxycook::gltf_container {

// The extensions the physics writer adds (and an earlier cook's removal looks for).
inline constexpr const char* kKhrPhysics = "KHR_physics_rigid_bodies";
inline constexpr const char* kOmiBody = "OMI_physics_body";
inline constexpr const char* kOmiShape = "OMI_physics_shape";
inline constexpr const char* kNodeVisibility = "KHR_node_visibility";
inline constexpr const char* kDraco = "KHR_draco_mesh_compression";
inline constexpr const char* kKhrImplicitShapes = "KHR_implicit_shapes";  // --shape primitives

inline constexpr uint32_t kGlbMagic = 0x46546C67;   // "glTF"
inline constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
inline constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

// A view of a glTF file's parts (into the caller's bytes).
struct GlbParts {
    bool glb = false;
    std::string_view json;                // the JSON text (the whole file for .gltf; GLB: the JSON chunk)
    std::string_view rest;                // GLB: the chunks after the JSON chunk, headers included
    std::optional<std::string_view> bin;  // GLB: the body of the chunk right after JSON when it is BIN
};

// Splits a GLB (magic "glTF", version 2, length, JSON chunk, then whole chunks and nothing after the last one, up
// to the header's length) or passes JSON text through. Errors: InvalidInput "empty" for 0 bytes; InvalidInput
// "bad-glb" for a file named *.glb without the magic, a truncated or inconsistent header or chunk table, or stray
// bytes after the last chunk; Unsupported "bad-glb" for a container version other than 2.
Result<GlbParts> splitGlb(std::string_view bytes, const std::string& file);

// The same, as owned strings (for writers that edit the parts).
struct GltfContainer {
    bool glb = false;
    std::string json;
    std::optional<std::string> bin;
};
Result<GltfContainer> splitGltfContainer(std::string_view bytes, const std::string& file);

// A GLB 2.0 file: the JSON chunk padded with spaces to 4 bytes, then the BIN chunk (when `bin` is given) padded
// with zeros to 4 bytes.
std::string joinGlb(std::string_view json, const std::optional<std::string>& bin);
// A GLB 2.0 file: the JSON chunk padded with spaces to 4 bytes, then `chunks` as they are (whole chunks with their
// headers, e.g. GlbParts::rest of a file being rewritten).
std::string joinGlbChunks(std::string_view json, std::string_view chunks);

// RFC 4648 base64 (also the URL-safe '-' '_'), no whitespace, stopping at the first '='. False at the first byte
// outside the alphabet (its position in *bad_at when given).
bool decodeBase64(std::string_view text, std::string& out, size_t* bad_at = nullptr);
// Bytes `text` decodes to, without decoding it (false as decodeBase64).
bool base64DecodedSize(std::string_view text, uint64_t& size, size_t* bad_at = nullptr);

bool isDataUri(std::string_view uri);
// "data:[<mediatype>];base64,<data>" -> bytes. False (with `why`) when not a data URI, not base64, or malformed.
bool decodeDataUri(std::string_view uri, std::string& bytes, std::string* why = nullptr);
// The payload offset of a base64 data: URI (one past the comma), or npos when it is not one.
size_t dataUriPayload(std::string_view uri);

// RFC 3986 scheme of `uri` ("" when it has none).
std::string uriScheme(std::string_view uri);
// The relative path a glTF URI reference names, by the rules above (not checked against roots). False with `why`.
bool relativeUriToPath(std::string_view uri, std::string& path, std::string& why);
// True when `uri` is a relative reference this module resolves (relativeUriToPath succeeds).
bool isRelativeUri(std::string_view uri);
// relativeUriToPath as a path, for writers rebasing references; false when it is not one.
bool uriToPath(std::string_view uri, std::filesystem::path& path);
// A relative path written as a URI: '/' separators, everything outside RFC 3986 unreserved and "/" escaped.
std::string pathToUri(const std::filesystem::path& path);
// The URI that names, from `to_folder`, the file `uri` names from `from_folder`; `uri` itself when both folders
// are the same place (so unchanged outputs keep their exact strings) or when `uri` is not relative.
std::string rebaseUri(const std::string& uri, const std::filesystem::path& from_folder,
                      const std::filesystem::path& to_folder);

// Folders external files may come from (canonical), the input's folder first.
std::vector<std::filesystem::path> allowedRoots(const std::string& input_path,
                                                const std::vector<std::string>& allowed_dirs);
// True when `path` (made canonical, symbolic links followed) lies in one of `roots` or below.
bool isInsideRoots(const std::filesystem::path& path, const std::vector<std::filesystem::path>& roots);

// One external file read through the confinement.
struct ConfinedFile {
    std::string path;       // base folder / decoded URI, as named in messages and depfiles
    std::string canonical;  // the file actually read
    std::string bytes;
};

// Reads the file `uri` names relative to `base_dir`, only inside `roots`. Errors (InvalidInput "unsafe-uri" for a
// URI that breaks the rules or resolves outside the roots, or whose opened file lies outside them; Io "io" /
// "not-regular-file" and InvalidInput "file-too-large" (readInputFile) for a file missing, not regular or too big):
// `file` and `where` name the referring glTF and object.
Result<ConfinedFile> readConfined(const std::string& uri, const std::filesystem::path& base_dir,
                                  const std::vector<std::filesystem::path>& roots, const std::string& file,
                                  const std::string& where, uint64_t max_bytes = kMaxInputFileBytes);

// The first bytes of `path` (at most `count`), through the same open checks as readInputFile (regular file only,
// non-blocking open), for a header check before the whole file is read. Errors as readInputFile.
Result<std::string> peekInputFile(const std::string& path, size_t count, uint64_t* size = nullptr);

// A cheap header check of a glTF input before it is read whole: a GLB's magic, version and length (which must not
// exceed the file's size) or a JSON text's first non-blank byte '{' (a UTF-8 BOM allowed). Errors as splitGlb,
// InvalidInput "not-gltf" for a text file that cannot be glTF JSON.
Status checkGltfHeader(const std::string& path, const std::string& file);

}  // namespace proxycook::gltf_container
