// mass: how much of a closed mesh's interior the convex bodies cover — a deterministic Monte Carlo measurement.
//
// Samples are drawn uniformly in the mesh's bounding box (bind pose, mesh space) from a fixed-seed generator
// (splitmix64; a double in [0, 1) from the top 53 bits, so every platform draws the same points) and kept when they
// lie inside the mesh, until `samples` interior points are found (in CoverageSettings::blocks independent blocks). Each
// interior point is tested against every body (inside when n·p + d <= 0 for all of its planes).
//
// Point in mesh: the winding number along a +x ray, with exact predicates and Simulation of Simplicity. The
// sample p is perturbed symbolically to p + (0, e, e^2); the ray from it crosses the surface only inside triangles,
// never on an edge or vertex, so no hit is counted twice or missed. A triangle counts when the perturbed (y, z)
// lies inside its (y, z) projection (exact 2D orientations; a zero-area projection never counts) and the hit is ahead
// of p (exact orient3d; a sample exactly on the surface counts the hit as ahead); it adds the sign of its normal's x.
// Inside = winding number != 0. Why this and not parity or the generalised winding number: on a closed mesh
// (which is required) the integer winding number is exact, and unlike parity it takes a point inside two overlapping
// closed parts (an eyeball in a head, Mixamo's separate body pieces) as inside; the generalised winding number would
// need a far-field approximation tree to be fast and is only approximate. The predicates are the hull stage's
// (filtered floating point, CGAL exact fallback).
//
// Acceleration: a uniform 2D grid over the (y, z) bounding box (about one triangle per cell, at least 128 x 128); a
// query tests only the triangles listed in its cell whose x extent reaches p.x. Before that, a 32^3 voxel grid
// answers points in voxels that no triangle's bounding box reaches from the winding number of the voxel's centre
// (exact: the segment between them meets no triangle), which is most box draws for a T-posed character. On a
// 1M-triangle mesh this is about a microsecond per query (building the grids and, in the first overload, the topology
// analysis dominate; figures below).
//
// Precision: the result carries the 95% half-width of each fraction, from the Wilson score interval (unlike the
// normal approximation it is not 0 when every sample is covered: about 1.92/n then). With n samples it is at most
// 1.96 sqrt(1/(4n)): ±0.49% at the default 40,000 (p = 1/2), ±0.17% near p = 0.97. With a target half-width the
// sampler stops as soon as both fractions are within their targets (see CoverageSettings).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "common/geometry.h"
#include "mass/mesh_topology.h"

namespace proxycook {

// One convex body: the intersection of the half-spaces n·x + d <= 0 (unit outward planes), in mesh space.
struct CoverageBody {
    std::vector<Plane> planes;
    // Optional: a box containing the body (e.g. its hull vertices' bounds), tested first to skip the planes;
    // empty = not known. It must contain the body, or points in the body outside the box are missed.
    Aabb bounds;
};

struct CoverageSettings {
    size_t samples = 40000;                 // interior samples wanted (>= 1)
    uint64_t seed = 0x9E3779B97F4A7C15ull;  // fixed: the same mesh and bodies give the same numbers
    size_t max_attempts_per_sample = 64;    // box draws per wanted sample before giving up (thin meshes)
    // The samples are drawn in this many independent blocks (each its own stream from `seed`, its share of the
    // samples, results concatenated in block order), so a caller may run blocks on threads with the same result
    // for every thread count. Part of what fixes the numbers: changing it changes the sample.
    size_t blocks = 16;
    bool keep_uncovered_points = true;  // fill CoverageResult::uncovered_points (for the HTML report)
    size_t jobs = 1;                    // threads running the blocks (clamped to [1, blocks]); never changes the result
    // > 0: draw `first_stage` samples first, then as many as the fractions measured so far need for the 95%
    // half-width of the covered fraction <= this (0.005 = ±0.5%) and of the overlap fraction <= the overlap target,
    // plus 10% and rounded up to a multiple of 1,000, at most `samples`, until both are within them; 0: always draw
    // `samples`.
    double target_half_width = 0;
    double overlap_target_half_width = 0;  // the overlap fraction's target; 0: the same as target_half_width
    size_t first_stage = 4000;             // samples of the first stage when a target is set (clamped to samples)
};

enum class CoverageStatus {
    Measured,
    OpenMesh,       // the welded surface has boundary, non-manifold or inconsistently wound edges: no interior
    EmptyInterior,  // closed, but no box draw landed inside (no triangles, zero volume, or too thin to hit)
};

// "measured", "open-mesh", "empty-interior".
const char* coverageStatusName(CoverageStatus status);

struct CoverageResult {
    CoverageStatus status = CoverageStatus::EmptyInterior;
    // Topology of the welded surface (from analyzeMeshTopology): why an open mesh cannot be measured.
    size_t boundary_edges = 0, non_manifold_edges = 0, inconsistent_edges = 0;
    size_t attempts = 0;                 // box draws made
    size_t samples = 0;                  // interior samples measured (may fall short of the wanted count: thin meshes)
    size_t covered = 0;                  // in at least one body
    size_t overlapped = 0;               // in two or more bodies
    double covered_fraction = 0;         // covered / samples (0 when not measured)
    double overlap_fraction = 0;         // overlapped / samples
    double covered_half_width = 0;       // 95% confidence half-width of covered_fraction (Wilson score interval)
    double overlap_half_width = 0;       // the same for overlap_fraction
    std::vector<Vec3> uncovered_points;  // interior samples in no body, in block then draw order (mesh space)
};

// Coverage of the mesh `vertices`/`triangles` (triangle list, counter-clockwise from outside; split vertices are
// welded first) by `bodies`. Never fails: an open mesh gives OpenMesh, a closed one without a hit EmptyInterior, and
// bodies without planes cover everything (an empty intersection of constraints), so callers should pass real hulls.
// Indices must be < vertices.size() and the index count a multiple of 3 (the loader guarantees both).
CoverageResult measureCoverage(std::span<const Vec3> vertices, std::span<const uint32_t> triangles,
                               std::span<const CoverageBody> bodies, const CoverageSettings& settings = {});

// The same from an analysis the caller already has (the cook analyses the surface for its volume anyway): on a 1M
// triangle UV sphere analyzeMeshTopology costs ~1.3-2 s, the grids ~0.6 s and 10k queries ~8 ms (one core, Release).
CoverageResult measureCoverage(const MeshTopology& topology, std::span<const CoverageBody> bodies,
                               const CoverageSettings& settings = {});

// The point-in-mesh test alone, for tests and tools: builds the grid over the (already closed, welded) surface.
class MeshInsideTest {
public:
    MeshInsideTest(std::span<const Vec3> vertices, std::span<const uint32_t> triangles);
    // Winding number of the surface around p (see above); 0 outside a closed surface.
    int winding(Vec3 p) const;
    bool inside(Vec3 p) const { return winding(p) != 0; }
    const Aabb& bounds() const { return input_bounds_; }
    // Boxes (input frame) of the coarse voxels that may hold interior points: every voxel except those no
    // triangle's bounding box reaches whose winding is 0. Their union contains the interior, so drawing from them
    // instead of the whole bounding box rejects fewer draws. Equal volumes; in voxel index order. Empty when the
    // grid was not built (no triangles or a flat box): then draw from bounds().
    std::vector<Aabb> candidateVoxels() const;
    // The same as voxel indices (ascending), with voxelBox(index) giving each box: what the sampler draws from
    // (4 bytes a voxel instead of a 48-byte box for each of up to 32,768).
    std::vector<uint32_t> candidateVoxelIndices() const;
    Aabb voxelBox(uint32_t index) const;

private:
    // The grids work in coordinates cyclically rotated so that their x (the ray direction) is the input's thinnest
    // axis: a ray across a standing character's depth meets a few triangles, one along its arms a hundred. A
    // cyclic rotation keeps orientations, and the winding number is exact in any frame.
    Vec3 rotated(Vec3 p) const { return {p[ray_axis_], p[(ray_axis_ + 1) % 3], p[(ray_axis_ + 2) % 3]}; }
    int ray_axis_ = 0;
    Aabb input_bounds_;
    std::vector<Vec3> vertices_;
    std::vector<uint32_t> triangles_;
    std::vector<double> max_x_;  // per triangle
    // Per triangle: the sign of its normal's x (0: parallel to the rays, never hit) and its (y, z) bounding box, a
    // floating-point reject before the exact orientations (the box is exact: min/max of the vertices' coordinates).
    std::vector<int8_t> facing_;
    std::vector<std::array<double, 4>> box_yz_;  // min y, max y, min z, max z
    Aabb bounds_;
    int cells_y_ = 1, cells_z_ = 1;
    double cell_y_ = 1, cell_z_ = 1;  // cell sizes
    std::vector<uint32_t> cell_offsets_;
    std::vector<uint32_t> cell_triangles_;
    // Coarse 3D voxels over bounds_: a voxel that no triangle's bounding box reaches has one winding number
    // throughout (a segment inside it meets no triangle), computed once at its centre; kTouched otherwise.
    static constexpr int kVoxels = 32;
    static constexpr int kTouched = -1000000;
    std::vector<int> voxel_winding_;
    int voxel(Vec3 p) const;  // index into voxel_winding_, or -1 outside bounds_
    int voxelAxis(double c, int axis) const;
    int rayWinding(Vec3 p) const;
    // The sign of triangle t's normal x when the perturbed line through p along x crosses it (exact), else 0.
    int lineCrosses(uint32_t t, Vec3 p) const;
    // Every triangle the line {(t, y, z)} (rotated frame) crosses, with the same perturbation and exact inside test
    // as rayWinding, as (x of the hit, clamped to the triangle's x range; the sign of its normal's x). Only the
    // side of the hit is exact, and only for points outside the triangle's x range: what the voxel cache needs.
    void lineHits(double y, double z, std::vector<std::pair<double, int>>& hits) const;
    int cellY(double y) const;
    int cellZ(double z) const;
};

}  // namespace proxycook
