// skin: seam points — the extra points that make neighbouring bodies meet along the weight boundary.
//
// With one owner per vertex (dominant) the triangles that span two bones belong to neither body, so the union of
// the hulls leaves a band of the mesh uncovered. The fix cuts every edge whose endpoints have different owners a, b
// where the linearly interpolated weights of a and b are equal and gives the cut point to both; a triangle whose
// three corners have three different owners also gets the point where all three interpolated weights are equal,
// given to all three. Then the three bodies' points tile every such triangle: a gets (A, m_ab, m_ac, T), b gets
// (B, m_ab, m_bc, T), c gets (C, m_ac, m_bc, T), and their convex hulls cover the triangle for ANY T in the closed
// triangle (the segments T-m_ab, T-m_bc, T-m_ac split it into three pieces, each inside one of those hulls).
//
// Everything here is in mesh space (the primitive's POSITION frame); the caller maps each owner's points with its
// joint's inverse bind matrix as partitionBones does for vertices. Seams are found per primitive through shared
// vertex INDICES: two primitives that only touch geometrically (or split vertices at the same position) give no
// seam between them.
//
// Owners. An owner is a small integer: by default the skin joint index, or, through JointGrouping, the body a
// joint's points end up in (after --min-points/--min-size merging or exclusion), so a seam is cut between BODIES
// and its weights are the sums over each body's joints. Joints grouped to -1 own nothing (no body).
//
// Determinism: no hashing, no threads; output order is fixed by vertex and triangle indices (below).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"
#include "io/scene.h"
#include "skin/bones.h"

namespace proxycook {

// One skinned triangle primitive, viewed (not copied). Same layout as ScenePrimitive.
struct SkinnedMeshView {
    std::span<const Vec3> positions;    // mesh space
    std::span<const uint32_t> indices;  // triangle list, 3 per triangle
    int influences_per_vertex = 0;      // slots per vertex in joints/weights
    std::span<const uint32_t> joints;   // vertex-major, indexes the skin's joints
    std::span<const double> weights;    // vertex-major, finite, >= 0
};

// Which owner each skin joint's influence counts for.
struct JointGrouping {
    int owner_count = 0;              // owners are 0 .. owner_count - 1
    std::vector<int> owner_of_joint;  // one per skin joint: its owner, or -1 (the joint feeds no body)

    // Owner = joint index (no merging).
    static JointGrouping identity(size_t joint_count);
};

// Every vertex's owners, ascending and distinct (CSR): owners of vertex v are owners[offsets[v] .. offsets[v + 1]).
struct VertexOwners {
    std::vector<uint32_t> offsets;  // vertex count + 1
    std::vector<int> owners;

    std::span<const int> of(size_t v) const {
        return std::span<const int>(owners).subspan(offsets[v], offsets[v + 1] - offsets[v]);
    }
};

// The owners partitionBones gives each vertex (bones.h's rules): slots with weight 0 ignored, a joint repeated in
// several slots counts with the sum of its weights; Dominant = the joint with the largest summed weight, ties to
// the lowest joint index; Threshold = every joint with summed weight >= weight_threshold. Each chosen joint is then
// mapped through `grouping` (duplicates removed, -1 dropped). A vertex with no weight (or none reaching the
// threshold) has no owner. Errors: InvalidInput "invalid-skin" when the arrays disagree in size, a weight > 0 names a
// joint outside grouping.owner_of_joint, or a grouping entry is outside [-1, owner_count); Usage "bad-value" for a
// Threshold weight_threshold outside (0, 1].
Result<VertexOwners> assignVertexOwners(const SkinnedMeshView& mesh, const JointGrouping& grouping, AssignMode mode,
                                        double weight_threshold);

struct SeamStats {
    size_t edges = 0;                // distinct undirected edges examined (sorted vertex pairs)
    size_t edge_points = 0;          // (edge, owner pair) cuts made, each giving one point to two owners
    size_t edge_points_clamped = 0;  // cuts whose equal-weight point lay off the edge (see computeSeamPoints)
    size_t triple_points = 0;        // (triangle, owner triple) points, each given to three owners
    size_t triple_substitutes = 0;   // of those, the equal-weight point lay outside the triangle or was singular
};

struct SeamPoints {
    std::vector<std::vector<Vec3>> points;  // per owner (grouping.owner_count entries), mesh space
    SeamStats stats;
};

// Seam points of one primitive, given each vertex's owners (from assignVertexOwners or any other rule).
//
// W_o(v) is the sum of v's slot weights whose joint maps to owner o. Along an edge (u, v), t in [0, 1]:
// W_o(t) = (1 - t) W_o(u) + t W_o(v).
// - Edges: every distinct undirected edge of the triangles (u < v, ascending (u, v); an edge shared by two
//   triangles is cut once; edges with u == v skipped). For every owner a of u that does not own v and every owner b
//   of v that does not own u (a ascending, then b): the point at t* where W_a(t) = W_b(t), i.e. t* = d_u / (d_u -
//   d_v) with d = W_a - W_b, goes to a and to b. Under the Dominant and Threshold rules with the identity grouping
//   d_u >= 0 >= d_v and d_u > d_v, so t* always exists in [0, 1]. Otherwise (grouped weights, custom owners) the
//   point is the one of the edge where |W_a - W_b| is smallest: t* clamped to [0, 1], or t = 1/2 when d is constant
//   along the edge; counted in edge_points_clamped. An endpoint without owners yields no point.
// - Triangles (index order, repeated corners skipped): for every a owned only by corner 0, b only by corner 1, c
//   only by corner 2 among the three corners (each ascending), the barycentric point lambda (sum 1) where W_a = W_b
//   = W_c (a 3x3 solve), given to a, b and c. When lambda has a negative coordinate (the equal-weight point lies
//   outside the triangle) or the system is singular (|det| <= 1e-12 x the product of its row norms), the substitute
//   is the point of the triangle where the three weights are closest to equal — the minimum over the closed triangle
//   of max(|W_a - W_b|, |W_a - W_c|, |W_b - W_c|), which then lies on its boundary: found exactly per edge among
//   the endpoints and the crossings of the six linear pieces (edges 0-1, 1-2, 2-0, lowest value wins, ties to the
//   earlier edge and smaller t). It is always inside the closed triangle, which is what keeps the tiling above true.
// - Rounding: each cut is computed from the edge's lexicographically smaller end (x, then y, then z) and the
//   triangle's corners are taken in that order too, so an edge shared by split vertices, met from either side, or
//   holding a triangle's substitute point yields bit-identical points (the hull welds exact duplicates only). A cut
//   within 1e-6 of the edge's length from an end is moved onto that end, so it welds with the vertex instead of
//   making a near-coincident pair (which adds nothing and which the full hull mishandles). A point exactly at an
//   end (or, for a triangle, a corner) is not given to that end's owner: it has the vertex already, mapped into
//   its frame along its own path (merged bones are carried by IBM_parent * IBM_child^-1), and a second copy would
//   differ from it by rounding. So an owner may get fewer points than the cuts counted in `stats`.
// - Point order per owner: all edge points in edge order, then all triangle points in triangle order.
// The points lie on the mesh surface; the seam point of two owners whose weights are exactly linear in space lies on
// their equal-weight plane (up to rounding, ~1e-16 relative).
// Errors: as assignVertexOwners for mismatched arrays and joints/groupings, InvalidInput "invalid-skin" for a
// triangle index >= the vertex count, an index count not a multiple of 3, or `owners` not sized for this mesh.
Result<SeamPoints> computeSeamPoints(const SkinnedMeshView& mesh, const VertexOwners& owners,
                                     const JointGrouping& grouping);

// AssignMode::Split, after partitionBones' merging and exclusion: appends to each body the seam points between
// FINAL bodies of every skinned, non-collision mesh instance (nodes in index order, then primitives). Per instance,
// a JointGrouping maps each joint of that node's skin to the body whose node or merged_nodes holds it (else -1: an
// excluded joint without ancestor gives no seam), owners are the dominant ones (assignVertexOwners, Dominant), and
// each body's points are mapped into its bind frame: with that skin's inverse bind matrix of the body's node when
// the skin lists it, else carried from the lowest joint of the skin grouped to the body (IBM_body * IBM_first(J)^-1
// * IBM_skin[J], the path its vertices took). Appended after the body's own and merged points; --min-points and
// --min-size were judged on the vertices alone. Errors: computeSeamPoints' (InvalidInput "invalid-skin").
Status addSeamPointsToPartition(const Scene& scene, Partition& partition);

}  // namespace proxycook
