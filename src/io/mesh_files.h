// io: plain (non-skinned) triangle meshes for the one-off `hull` and `mass` commands.
//
// OBJ/OFF/PLY/STL are read by our own readers, geometry only (vertex positions and faces; normals, texture
// coordinates, colours and materials are skipped; OBJ's `mtllib` is never opened: no side file is ever read).
// Coordinates are kept as the file stores them: decimal text is parsed to the nearest double, binary float32 and
// float64 values are taken exactly. Polygons are fanned from their first vertex into a raw soup (no half-edge
// structure is built, so a non-manifold or inconsistently wound file arrives as it is, for the mass stage to
// diagnose). The file is read once with mapInputFile (regular files only, under its size cap; one of 16 MiB or more is
// mapped rather than copied, see common/input_file.h for what that means if another process truncates it meanwhile),
// and every count the file declares is checked against what its remaining bytes can hold before anything is
// allocated for it.
// glTF/GLB go through loadScene: every mesh instance, placed by its node's world transform (a skinned mesh's
// positions are taken as stored, as glTF's skinning rules say).
//
// Formats:
//   .obj  `v x y z [w | r g b [a]]` and `f i[/t[/n]] ...` (1-based; negative indices count back from the last
//         vertex defined before the line, as the OBJ spec says; positive ones may refer forward). `\` at the end of a
//         line continues it. Every other statement (vt, vn, g, o, s, usemtl, mtllib, l, p, ...) is ignored.
//   .off  [ST][C][N]OFF header (optional), `V F E`, V vertex lines (first 3 numbers taken), F face lines `k i1..ik`
//         (0-based; trailing colour values ignored); `#` starts a comment. Binary OFF ("OFF BINARY", big-endian
//         int32 counts and indices, float32 coordinates) too. 4OFF and nOFF: Unsupported.
//   .ply  ascii 1.0, binary_little_endian 1.0, binary_big_endian 1.0; element `vertex` with scalar x, y, z of any
//         numeric type, element `face` with a list `vertex_indices` (or `vertex_index`) of integers; other elements
//         and properties are skipped.
//   .stl  binary (80-byte header, count, 50 bytes per triangle; chosen when the size matches the count) or ascii
//         (`solid`, `facet ... vertex x y z` x3 ... `endsolid`). Identical positions are welded by the reader
//         (numbered in order of first appearance), as STL stores every triangle's corners separately.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"
#include "io/scene.h"

namespace proxycook {

struct PlainMesh {
    std::string file;
    std::vector<Vec3> vertices;       // as read (OBJ/PLY/OFF: the file's vertices in order; STL: welded)
    std::vector<uint32_t> triangles;  // 3 per triangle, polygons fanned from their first vertex
    std::vector<Warning> warnings;
    bool vertices_distinct = false;  // no two vertices are equal (STL: the reader welded them)
};

enum class PlainMeshFormat { Obj, Off, Ply, Stl };

// Parses the bytes of an OBJ/OFF/PLY/STL file (no file is opened). `file` names it in errors and warnings.
// Errors, all naming `file` and, in `where`, the line (text formats), the header, or the vertex/face/triangle index:
//   InvalidInput (exit 3): malformed syntax or header; a number that is not a number, not finite (nan, inf) or out
//     of the range of a double (1e999); a count that is negative, not an integer, larger than the remaining bytes
//     can hold, or larger than 2^32 - 1 vertices; a face index that is 0 (OBJ), negative (OFF/PLY), reaches before
//     the first vertex (OBJ relative) or past the last; a file cut short. Codes "parse", "non-finite", "count",
//     "bad-index", "truncated".
//   Unsupported (exit 5, code "unsupported"): a PLY version or property type, or an OFF variant, we do not read.
// Faces with fewer than 3 vertices are skipped with a "faces-skipped" warning naming the first one.
Result<PlainMesh> parsePlainMesh(std::string_view bytes, PlainMeshFormat format, const std::string& file);

// By extension (case-insensitive): .obj .off .ply .stl (.stla .stlb), .gltf .glb. Errors: mapInputFile's (Io exit 2
// for a missing file, a directory, a FIFO or device; InvalidInput "file-too-large"), parsePlainMesh's, loadScene's
// for glTF, Processing "no-mesh" for a glTF placing no triangle mesh, Unsupported for another extension.
Result<PlainMesh> loadPlainMesh(const std::string& path, const LoadOptions& options = {});

}  // namespace proxycook
