// mass: is a triangle soup a closed, consistently oriented surface? (Needed before its volume means anything.)
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "common/geometry.h"

namespace proxycook {

struct MeshTopology {
    size_t input_vertices = 0;
    size_t welded_vertices = 0;              // distinct positions (welded exactly, as split normals/UVs duplicate them)
    size_t triangles = 0;                    // triangles kept (those with three distinct welded corners)
    size_t degenerate_triangles = 0;         // triangles with a repeated corner after welding (dropped)
    size_t boundary_edges = 0;               // undirected edges used by one triangle: the surface has holes
    size_t non_manifold_edges = 0;           // edges used by three or more triangles
    size_t inconsistent_edges = 0;           // edges used twice in the same direction: neighbours disagree on winding
    std::vector<uint32_t> welded_triangles;  // 3 per kept triangle, indexing welded_positions
    std::vector<Vec3> welded_positions;

    bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0 && inconsistent_edges == 0; }
};

// Welds identical positions (exactly equal doubles; -0 welds with +0, NaN never welds) and classifies every edge.
// Welded vertices are numbered in order of first appearance in `vertices`. O(V + T) expected time (hash welding,
// then a counting sort of the edges by their lower vertex), about 40 bytes of scratch per triangle corner.
// Indices must be < vertices.size() (the loaders check); a trailing partial triangle is ignored.
// `vertices_distinct`: the caller guarantees no two vertices compare equal (a reader that welded them, as the STL
// reader does); the weld is skipped and welded_positions is a copy of `vertices`. Same result either way.
MeshTopology analyzeMeshTopology(std::span<const Vec3> vertices, std::span<const uint32_t> triangles,
                                 bool vertices_distinct = false);
// The same result, taking the caller's arrays: with `vertices_distinct` they become welded_positions and (compacted
// in place) welded_triangles, so a big mesh is not copied. Otherwise as above.
MeshTopology analyzeMeshTopology(std::vector<Vec3>&& vertices, std::vector<uint32_t>&& triangles,
                                 bool vertices_distinct);

}  // namespace proxycook
