// export: a convex hull as a plain mesh file (OBJ, PLY, OFF, STL) through OpenMesh's writers.
#pragma once

#include <string>

#include "common/result.h"
#include "hull/hull.h"

namespace proxycook {

// The file's bytes for `extension` (".obj", ".ply", ".off", ".stl"; ASCII, 17 significant digits).
// Polygon faces are kept where the format has them; STL gets each face fanned into triangles.
// Error kind Usage for an unknown extension, Processing if the writer fails.
Result<std::string> renderHullMesh(const ConvexHull& hull, const std::string& extension);

}  // namespace proxycook
