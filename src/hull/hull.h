// hull: point set -> convex polyhedron with polygon faces and unit outward planes.
//
// Full hulls are exact in their combinatorics: every orientation decision uses CGAL's exact predicates, so no
// point slips between faces and no fold appears. Coplanar triangles are merged into polygons. CGAL types stay in
// the .cpp files of this stage.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"

namespace proxycook {

struct ConvexHull {
    std::vector<Vec3> vertices;           // distinct, each used by at least three faces
    std::vector<std::vector<int>> faces;  // convex polygons, counter-clockwise seen from outside, >= 3 vertices
    std::vector<Plane> planes;            // one per face: unit outward normal, n·x + d = 0
};

enum class HullMode {
    Full,        // the exact convex hull
    Simplified,  // greedy volume-maximising hull with at most max_vertices vertices (inside the full hull)
    Planes,      // at most max_planes planes, containing every input point (conservative)
};

enum class Engine { None, PhysX, PhysXGpu, Jolt, Bullet, Unity };

// "full", "simplified", "planes": the --hull names.
const char* hullModeName(HullMode mode);

struct HullSettings {
    HullMode mode = HullMode::Full;
    int max_vertices = 32;    // Simplified
    int max_planes = 16;      // Planes
    double tolerance = 0;     // Simplified/Planes: stop when the next step changes the hull by less (relative to size)
    int quantize_planes = 0;  // > 0: snap plane coefficients so |s·p| <= K are integers ("quantum planes")
    Engine engine = Engine::None;
};

// Every failure the hull stage returns, as Error::code = hullStatusCode(status). The stage never returns another
// code (tests/hull/hull_status_test.cpp checks this list against every code in src/hull). Callers branch on
// hullStatusOf(error), never on the text.
//   TooFewPoints  "too-few-points"   Processing: fewer than 4 distinct points.
//   Collinear     "collinear"        Processing: all points on one line, exactly.
//   Coplanar      "coplanar"         Processing: all points on one plane, exactly.
//   Flat          "flat"             Processing: a solid exactly, but thinner than kFlatRelativeThickness times its
//                                    size (hullIsFlat): the sliver a float32 plane becomes after rounding. Not a
//                                    shape any engine can use; cook merges or thickens it like a coplanar set.
//   NonFinite     "non-finite"       Processing: a NaN or infinite coordinate.
//   NumericRange  "numeric-range"    Processing: a coordinate beyond 1e150, or the points span less than 1e-150.
//   TooManyPoints "too-many-points"  Processing: more points than int indices address.
//   BadBudget     "bad-budget"       Usage: max_vertices/max_planes < 4, or a negative/non-finite tolerance.
//   BadQuantize   "bad-quantize"     Usage: quantize_planes outside 0..32768.
//   EngineLimit   "engine-limit"     Processing: no hull of at least 4 vertices meets the engine's limits.
//   InternalCheck "invalid-hull"     Processing: a built hull failed checkHull. A bug, never the input's fault: the
//                                    message starts "internal error: the hull failed its own check".
// The degenerate outcomes (a body with no solid hull, which cook merges into its parent or thickens) are exactly
// TooFewPoints, Collinear, Coplanar and Flat: hullStatusIsDegenerate.
enum class HullStatus {
    TooFewPoints,
    Collinear,
    Coplanar,
    Flat,
    NonFinite,
    NumericRange,
    TooManyPoints,
    BadBudget,
    BadQuantize,
    EngineLimit,
    InternalCheck,
};
inline constexpr HullStatus kAllHullStatuses[] = {
    HullStatus::TooFewPoints, HullStatus::Collinear,    HullStatus::Coplanar,      HullStatus::Flat,
    HullStatus::NonFinite,    HullStatus::NumericRange, HullStatus::TooManyPoints, HullStatus::BadBudget,
    HullStatus::BadQuantize,  HullStatus::EngineLimit,  HullStatus::InternalCheck};
const char* hullStatusCode(HullStatus status);
// The status an Error from this stage carries; empty for an error that did not come from the hull stage.
std::optional<HullStatus> hullStatusOf(const Error& error);
// TooFewPoints, Collinear, Coplanar, Flat: no solid hull exists (or none worth writing); not a failure of the tool.
bool hullStatusIsDegenerate(HullStatus status);

// Flatness, decided once for every builder, checkHull's callers and validate. A float32 coordinate of magnitude
// |x| carries a rounding of up to 2^-24 |x|; a body thinner than 16 such roundings of its own size (2^-20, about
// 9.5e-7, of its bounding-box diagonal) is a plane plus rounding noise, whatever exact arithmetic says about it.
inline constexpr double kFlatRelativeThickness = 0x1p-20;
// The hull's thickness (its smallest width between two parallel supporting planes, taken over the face normals:
// an upper bound within a factor sqrt(3) of the true minimum width, and exact when the width is face-to-vertex)
// divided by its vertices' bounding-box diagonal. O(faces * vertices). 0 for a hull without vertices.
double hullRelativeThickness(const ConvexHull& hull);
// hullRelativeThickness(hull) < kFlatRelativeThickness. A body inside a slab of width w and a ball of diameter D
// has volume below w * pi D^2 / 4, so a volume of at least kFlatRelativeThickness * D^3 proves it is not flat in
// O(faces); only near-slivers pay for the width scan.
bool hullIsFlat(const ConvexHull& hull);
// Volume enclosed by a closed hull with outward faces (signed tetrahedra about the vertices' box centre).
double hullVolume(const ConvexHull& hull);

// How well a hull covers the points it was built from. Distances in model units.
struct HullContainment {
    int points_outside = 0;           // points farther than the tolerance above some plane
    double max_outside_distance = 0;  // largest n·p + d over all points and planes, clamped at 0
};

// Exact full hull. Facets are planar by construction: exactly collinear triangles are flipped away, a facet grows
// only by triangles coplanar with its (well-shaped) seed, exactly or within the input's double rounding, and the
// result is checked against the planes written; when that fails, or when the exact facets include slivers (points
// within 1e-15 of a hull edge), the hull without the vertices within a quarter of the check tolerance of their
// neighbours' hull is returned instead (every vertex an input point, every input point inside within the tolerance).
// Errors (HullStatus): "too-few-points", "collinear", "coplanar", "flat" (hullIsFlat), "non-finite", "numeric-range",
// "too-many-points", "invalid-hull" (a bug).
Result<ConvexHull> buildFullHull(std::span<const Vec3> points);

// The hull that `settings` asks for; warnings (e.g. an engine limit forced a coarser hull) are appended.
Result<ConvexHull> buildHull(std::span<const Vec3> points, const HullSettings& settings,
                             std::vector<Warning>& warnings);

// What buildHull produced, for the proxy's `quality` record. Distances in model units.
struct HullReport {
    HullMode mode_used = HullMode::Full;  // Full may become Simplified when an engine limit forces a budget
    int vertex_budget = 0;                // the max_vertices / max_planes finally used (0 for a full hull)
    int vertex_count = 0;
    int plane_count = 0;
    // The input points against the returned hull (check tolerance). For a full hull the largest distance is
    // evaluated at the exact hull's vertices, where it is attained (up to the rounding of n·p + d at other points).
    HullContainment containment;
    double quantize_max_outside = 0;  // largest extra distance any input point moved outside by snapping
    double check_tolerance = 0;       // the tolerance checkHull and `containment` used
    // The exact full hull when buildHull built one besides the returned hull (budgeted modes check it first),
    // so callers that need its volume need not build it again.
    std::optional<ConvexHull> full_hull;
};

// buildHull that also fills `report`.
Result<ConvexHull> buildHull(std::span<const Vec3> points, const HullSettings& settings, std::vector<Warning>& warnings,
                             HullReport& report);

// The seed talk's greedy hull: the largest tetrahedron, then repeatedly the point farthest above its face (the
// largest volume gain), until `max_vertices` vertices or until that distance is below tolerance * (bounding-box
// diagonal). Every vertex is an input point (copied exactly) and the hull lies inside the full hull; points may
// stick out by up to the last rejected distance. With max_vertices >= the full hull's count and tolerance 0 the
// result is the full hull. Its polygons are those of the full hull of the chosen points (planar by construction).
// Errors: Usage "bad-budget" (max_vertices < 4, tolerance < 0 or not finite), and the full hull's errors.
Result<ConvexHull> buildSimplifiedHull(std::span<const Vec3> points, int max_vertices, double tolerance);

// The seed talk's plane minimisation: at most `max_planes` of the full hull's planes, chosen greedily in the dual
// (about the centroid of the full hull's vertices), so the result contains every input point. N planes give at
// most 2N - 4 vertices. Planes that end up redundant are dropped. When the full hull's own planes need more than
// max_planes to bound a region (a box needs all 6) or their intersection does not survive rounding, the result is
// the smallest of a few well-conditioned bounding polytopes of at most max_planes planes pushed out to the points
// (a simplified hull's face planes, a tetrahedron, triangular prisms, the bounding box). The half-spaces are
// intersected through a checked dual full hull, so the result passes checkHull and is never flat. Errors: Usage
// "bad-budget" (max_planes < 4 or a bad tolerance); the full hull's errors.
Result<ConvexHull> buildPlaneHull(std::span<const Vec3> points, int max_planes, double tolerance);

// "Quantum planes": every plane n·x + d = 0 of `hull` is snapped, in a grid frame about the hull's bounding-box
// centre with unit g = (largest |coordinate - centre|) / k, to integer coefficients with max |n_i| = k, and its
// integer d rounded outward so it still contains every vertex of `hull`. The vertices are recomputed exactly
// (integer arithmetic) as the intersection of the snapped half-spaces, so equal vertices are exactly equal; planes
// that become redundant are dropped. The result contains `hull`. `max_moved_outside` receives the largest extra
// distance any of `points` lies outside because of the snapping (0 up to rounding, since d rounds outward).
// Errors: Usage "bad-quantize" (k < 1 or k > 32768); Processing "invalid-hull" on a degenerate input.
Result<ConvexHull> quantizePlanes(const ConvexHull& hull, int k, std::span<const Vec3> points,
                                  double* max_moved_outside = nullptr);

// Hard limits of a physics engine's convex shape; 0 = no limit.
struct EngineLimits {
    const char* name = "none";
    int max_vertices = 0;
    int max_polygons = 0;
    int max_vertices_per_polygon = 0;
    int max_polygons_per_vertex = 0;
    int max_triangles = 0;  // after fan triangulation: sum over faces of (size - 2) = 2V - 4
};
EngineLimits engineLimits(Engine engine);
// The first limit `hull` breaks, as "N vertices > PhysX GPU limit 64", or empty when it fits.
std::string describeLimitViolation(const ConvexHull& hull, const EngineLimits& limits);

// Points farther than `tolerance` above any plane count as outside. Each plane queries a kd-tree over `points`
// (hull/plane_query.h) and visits only nodes whose box may reach above it, instead of all N·F pairs; the results
// are bit-identical to scanning every pair.
HullContainment measureContainment(const ConvexHull& hull, std::span<const Vec3> points, double tolerance);

// Checks the invariants every written hull keeps: finite, >= 4 vertices, faces planar within `tolerance` and
// counter-clockwise from outside, unit planes, every vertex on or below every plane within `tolerance`, closed
// 2-manifold with V - E + F = 2. Error kind Processing, code "invalid-hull", naming the first broken invariant
// (for convexity the first vertex above the first such plane, in face order; found through hull/plane_query.h).
Status checkHull(const ConvexHull& hull, double tolerance);

}  // namespace proxycook
