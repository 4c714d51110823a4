// hull: convex–convex overlap test (separating axis theorem), for disabling collisions between bodies whose hulls
// already overlap in the bind pose.
//
// Both hulls are given in one common frame (e.g. model space after applying each body's bind pose). The test is the
// complete separating axis theorem for convex polyhedra: the face normals of both hulls plus the cross products of
// those edge pairs that form a face of the Minkowski difference (the Gauss-map arc test of D. Gregorius, "The
// separating axis test between convex polyhedra", GDC 2013), so it is exact up to floating-point rounding, and
// O(F_a·V_b + F_b·V_a + E_a·E_b) with a cheap inner loop. Everything is computed in double, relative to the centre
// of the two hulls' joint bounding box, so far-from-origin hulls lose no precision. An AABB test runs first.
//
// Touching counts as overlapping: two hulls are reported as separated only when some axis separates them by more
// than `gap + 1e-9 * size` (size = the larger of the two bounding-box diagonals). Bodies that touch in the bind
// pose would be in contact from the first simulation step, so a collision filter wants them disabled; the 1e-9
// relative slack absorbs rounding so exactly touching faces do not flip between the two answers. A positive `gap`
// also reports pairs closer than `gap` (engines generate contacts within a contact offset/margin).
#pragma once

#include "common/geometry.h"
#include "hull/hull.h"

namespace proxycook {

// Relative slack of hullsOverlap: separations below this times the hull size count as touching.
inline constexpr double kHullOverlapRelativeSlack = 1e-9;

// A hull's axis-aligned bounding box (empty for a hull without vertices).
Aabb hullBounds(const ConvexHull& hull);

// The hull with every vertex mapped by `transform` (an affine matrix, e.g. a bind pose: joint frame -> model space).
// Faces keep their vertex order, except that a transform with negative determinant (a mirror) reverses each face so
// it stays counter-clockwise from outside; planes are recomputed from the transformed faces (Newell normal through
// the face centroid), so a non-uniform scale keeps them exact.
ConvexHull transformHull(const ConvexHull& hull, const Mat4& transform);

// True when the two convex hulls (same frame) overlap or touch, or lie closer than `gap` (model units, >= 0).
// Hulls need faces (polygons, counter-clockwise from outside, as buildHull returns them); the stored planes are
// not used (normals are recomputed from the vertices). A hull with no faces or vertices overlaps nothing.
bool hullsOverlap(const ConvexHull& a, const ConvexHull& b, double gap = 0);

// The largest separation found over the axes the test examines (model units): > 0 separated by at least that
// distance along some axis, <= 0 overlapping, and then -(the smallest penetration depth over all axes). Used by
// hullsOverlap and by tests; +HUGE_VAL when either hull is empty.
double hullSeparation(const ConvexHull& a, const ConvexHull& b);

}  // namespace proxycook
