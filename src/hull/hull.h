// hull: point set -> convex polyhedron with polygon faces and unit outward planes.
//
// Full hulls are exact in their combinatorics: every orientation decision uses CGAL's exact predicates, so no
// point slips between faces and no fold appears. Coplanar triangles are merged into polygons. CGAL types stay in
// the .cpp files of this stage.
#pragma once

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

struct HullSettings {
    HullMode mode = HullMode::Full;
    int max_vertices = 32;   // Simplified
    int max_planes = 16;     // Planes
    double tolerance = 0;    // Simplified/Planes: stop when the next step changes the hull by less (relative to size)
    int quantize_planes = 0; // > 0: snap plane coefficients so |s·p| <= K are integers ("quantum planes")
    Engine engine = Engine::None;
};

// How well a hull covers the points it was built from. Distances in model units.
struct HullContainment {
    int points_outside = 0;           // points farther than the tolerance above some plane
    double max_outside_distance = 0;  // largest n·p + d over all points and planes, clamped at 0
};

// Exact full hull. Errors (kind Processing): code "too-few-points" (< 4 distinct points), "degenerate" (all points
// collinear or coplanar, exactly), "non-finite" (a NaN/Inf coordinate).
Result<ConvexHull> buildFullHull(std::span<const Vec3> points);

// The hull that `settings` asks for; warnings (e.g. an engine limit forced a coarser hull) are appended.
Result<ConvexHull> buildHull(std::span<const Vec3> points, const HullSettings& settings,
                             std::vector<Warning>& warnings);

// Points farther than `tolerance` above any plane count as outside.
HullContainment measureContainment(const ConvexHull& hull, std::span<const Vec3> points, double tolerance);

// Checks the invariants every written hull keeps: finite, >= 4 vertices, faces planar within `tolerance` and
// counter-clockwise from outside, unit planes, every vertex on or below every plane within `tolerance`, closed
// 2-manifold with V - E + F = 2. Error kind Processing, code "invalid-hull", naming the first broken invariant.
Status checkHull(const ConvexHull& hull, double tolerance);

}  // namespace proxycook
