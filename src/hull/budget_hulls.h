// Internal to the hull stage: the greedy (vertex-budget) hull engine shared by buildSimplifiedHull and
// buildPlaneHull (which runs it on dual points), and the triangle-mesh -> polygon-hull conversion.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"
#include "hull/hull.h"

namespace proxycook::detail {

struct GreedyOptions {
    int max_vertices = 32;     // stop once the hull has this many vertices
    double stop_distance = 0;  // > 0: stop when the best point is less than this far above its face (model units)
    // When set, first grow until this point is strictly inside (exactly, by orient3d), ignoring max_vertices and
    // stop_distance; then continue with the budget. Used by the plane hull so its dual polytope is bounded.
    const Vec3* must_contain = nullptr;
    // Starting tetrahedron: 0 = farthest pair among the extremes along 13 directions (axes, face and body
    // diagonals), then farthest from their line, then from that plane; 1 = the same from the 3 axes only;
    // 2 = start 0 enlarged by corner swaps toward the largest tetrahedron; 3 = Melax's FindSimplex directions.
    int start = 0;
};

// A closed triangulated hull over input point indices: triangles counter-clockwise seen from outside, every
// triangle strictly convex against its neighbours or exactly coplanar with them (never reflex).
struct GreedyHull {
    std::vector<std::array<int, 3>> triangles;
    std::vector<std::array<int, 3>> neighbors;  // neighbors[t][i]: triangle across edge (v[i], v[i+1])
    bool contains_target = false;               // GreedyOptions::must_contain is strictly inside
    int vertex_count = 0;                       // distinct points used by triangles
};

// The greedy hull: largest tetrahedron, then the point farthest above its face until the options stop it.
// Quickhull-style conflict lists: each outside point belongs to one face (the new face it is farthest above when
// its old face is replaced), so a step only re-examines the points of the faces it removes. Ties go to the lowest
// point index. Errors as buildFullHull: "non-finite", "too-few-points", "degenerate".
Result<GreedyHull> growGreedyHull(std::span<const Vec3> points, const GreedyOptions& options);

// A polygon mesh over point indices from a GreedyHull: exactly coplanar neighbours merged (orient3d), vertices
// that lie on fewer than three polygons (inside a merged polygon or on a straight edge) removed.
struct PolygonMesh {
    std::vector<std::vector<int>> polygons;  // point indices, counter-clockwise seen from outside
};
PolygonMesh mergeCoplanar(std::span<const Vec3> points, const GreedyHull& hull);

// ConvexHull from a PolygonMesh in the full hull's canonical form: vertices (the used points, copied exactly)
// sorted by (x, y, z), each polygon from its smallest vertex, polygons sorted, Newell planes.
ConvexHull toConvexHull(std::span<const Vec3> points, const PolygonMesh& mesh);
// planes[f] from faces[f] by Newell's normal relative to the vertices' bounding-box centre (as the full hull).
void setNewellPlanes(ConvexHull& hull);

// Volume enclosed by a GreedyHull's triangles (signed tetrahedra about `center`).
double greedyVolume(std::span<const Vec3> points, const GreedyHull& hull, Vec3 center);

// buildPlaneHull on a full hull of `points` already built (and checked) by the caller: buildHull builds it once
// for the budgeted modes, so neither the plane hull nor the engine-limit retries build it again. `points` are
// still needed for the containment audit.
Result<ConvexHull> buildPlaneHullOfFullHull(std::span<const Vec3> points, const ConvexHull& full, int max_planes,
                                            double tolerance);

// buildFullHull that also hands back points whose convex hull is the input's (the exact hull's vertices, or all
// points on the rebuilt path): plane distance is affine, so the largest distance of any input point above a plane
// is attained at one of them, and measureContainment over them bounds every point at a fraction of the cost.
// `containment`, when given, gets measureContainment(hull, *those points*, hullCheckTolerance(points)), which the
// build computed anyway (callers need not measure it again).
Result<ConvexHull> buildFullHull(std::span<const Vec3> points, std::vector<Vec3>* extreme_points,
                                 HullContainment* containment = nullptr);

// checkHull without its convexity pass (every vertex below every plane). For a hull whose vertices are among
// points that measureContainment finds inside within the same tolerance, the two together are checkHull.
Status checkHullStructure(const ConvexHull& hull, double tolerance);

// Tolerance for checkHull/measureContainment on a hull built from `points`: relative to size, plus rounding of
// the coordinates' magnitude (far-from-origin data).
double hullCheckTolerance(std::span<const Vec3> points);

}  // namespace proxycook::detail
