// io: plain (non-skinned) triangle meshes for the one-off `hull` and `mass` commands.
//
// OBJ/PLY/OFF/STL go through OpenMesh's readers into a raw soup (no half-edge structure is built, so a
// non-manifold or inconsistently wound file arrives as it is, for the mass stage to diagnose). glTF/GLB go
// through loadScene: every mesh instance, placed by its node's world transform (a skinned mesh's positions are
// taken as stored, as glTF's skinning rules say).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"
#include "io/scene.h"

namespace proxycook {

struct PlainMesh {
    std::string file;
    std::vector<Vec3> vertices;       // as read (OBJ/PLY/OFF: the file's vertices; STL: welded by the reader)
    std::vector<uint32_t> triangles;  // 3 per triangle, polygons fanned from their first vertex
    std::vector<Warning> warnings;
};

// Errors: Io (cannot read), InvalidInput (the reader failed, NaN/Inf, index out of range),
// Unsupported (an extension no reader handles).
Result<PlainMesh> loadPlainMesh(const std::string& path, const LoadOptions& options = {});

}  // namespace proxycook
