// hull/primitives: point set -> the smallest sphere, box, capsule or tapered capsule found that contains it.
//
// Every fit is CONSERVATIVE: the returned shape contains every input point; measured with
// measurePrimitiveContainment, no point lies farther outside than primitiveContainmentTolerance(points) (a few
// ulps of the coordinates: the fits grow the shape by its own worst excess plus a rounding margin at the end).
// All arithmetic is double, relative to the points' bounding-box centre, so far-from-origin sets stay exact.
// Deterministic: no randomness beyond CGAL's fixed-seed generator, searches in a fixed order, ties kept by the
// earlier candidate. CGAL types stay in primitive_fit.cpp.
//
// Frames: every shape is given in the frame of the points it was fitted to (the joint frame for a body), model
// units. `rotation` maps the shape's local axes into that frame (unit quaternion x y z w, w >= 0, right-handed);
// a collider node at (center, rotation) carries the shape as KHR_implicit_shapes defines it, local Y being the
// capsule axis (the top sphere at +half_height on local Y, the bottom one at -half_height).
#pragma once

#include <optional>
#include <span>
#include <variant>

#include "common/geometry.h"
#include "common/result.h"
#include "hull/hull.h"

namespace proxycook {

// Ball |x - center| <= radius. KHR_implicit_shapes sphere.radius = radius.
struct SphereShape {
    Vec3 center;
    double radius = 0;
    friend bool operator==(const SphereShape&, const SphereShape&) = default;
};

// |local_i| <= half_extents[i] in the local frame. KHR_implicit_shapes box.size = 2 * half_extents.
struct BoxShape {
    Vec3 center;
    Quat rotation;
    Vec3 half_extents;
    friend bool operator==(const BoxShape&, const BoxShape&) = default;
};

// Points within `radius` of the segment from -half_height to +half_height on local Y.
// KHR_implicit_shapes capsule: height = 2 * half_height (the distance between the sphere centres, caps NOT
// included), radiusTop = radiusBottom = radius.
struct CapsuleShape {
    Vec3 center;
    Quat rotation;
    double half_height = 0;
    double radius = 0;
    friend bool operator==(const CapsuleShape&, const CapsuleShape&) = default;
};

// Convex hull of the ball (radius_top) at +half_height on local Y and the ball (radius_bottom) at -half_height:
// two spherical caps joined by a conical frustum (Jolt's TaperedCapsuleShape). KHR_implicit_shapes capsule:
// height = 2 * half_height, radiusTop, radiusBottom.
struct TaperedCapsuleShape {
    Vec3 center;
    Quat rotation;
    double half_height = 0;
    double radius_top = 0;
    double radius_bottom = 0;
    friend bool operator==(const TaperedCapsuleShape&, const TaperedCapsuleShape&) = default;
};

enum class PrimitiveType { Sphere, Box, Capsule, TaperedCapsule };

using Primitive = std::variant<SphereShape, BoxShape, CapsuleShape, TaperedCapsuleShape>;

// "sphere", "box", "capsule", "tapered-capsule" (the --shape names).
const char* primitiveTypeName(PrimitiveType type);
PrimitiveType primitiveType(const Primitive& shape);

struct PrimitiveFitOptions {
    // A direction worth trying as the capsule axis (e.g. the bone direction), in the points' frame; need not be
    // unit. Ignored when absent, zero or not finite. The box ignores it.
    std::optional<Vec3> preferred_axis;
    // The exact full hull of the same points (buildFullHull), when the caller has it already (cook builds it for
    // `auto` and the quality record): the fits then skip building it again. Only its vertices and planes are read;
    // it must be the hull of exactly these points (a wrong hull can only make the fit looser, never
    // non-conservative: the final growth always runs over all points). Not owned; may be null.
    const ConvexHull* full_hull = nullptr;
};

// Errors of every fit (kind Processing): code "too-few-points" (empty input), "non-finite" (a NaN/Inf coordinate).
// Degenerate inputs are not errors; they give documented degenerate shapes, which KHR_implicit_shapes prohibits
// (zero sizes), so a caller writing them must pad or choose another shape:
//   one point (or all equal): radius / half extents / half height 0;
//   collinear: sphere fine; box with two zero half extents; capsule of radius 0 along the line; tapered capsule
//   likewise;
//   coplanar: box with one zero half extent (the plane's normal); the round shapes are fine.

// The minimal enclosing ball of all points (CGAL Min_sphere_of_spheres_d, default traits, in double: exact up to
// rounding), its radius then grown to the largest distance from its centre to any point plus the rounding margin.
Result<SphereShape> fitSphere(std::span<const Vec3> points, const PrimitiveFitOptions& options = {});

// A small oriented box: candidate frames from every face of the exact convex hull (the face's normal plus the
// minimum-area rectangle of the hull projected onto that face), the hull vertices' principal axes and the input
// axes, the best one refined by a local rotation search, then the box of ALL points in that frame. Contains every
// point exactly; the minimum-volume box has a face flush with a hull face in most cases (O'Rourke: at least two
// faces flush with hull edges), and the refinement covers part of the rest.
Result<BoxShape> fitBox(std::span<const Vec3> points, const PrimitiveFitOptions& options = {});

// The smallest-volume enclosing capsule found: for a fixed axis direction the radius starts at the minimal
// enclosing circle of the projection, the segment is the shortest whose end balls cover every point, and a 1-D
// search over larger radii (a shorter segment may pay for a wider one) keeps the least volume; the axis is searched
// over the preferred axis, the principal axes of the hull vertices, then a local search (8 directions, halving
// steps down to 1e-7 rad, stopping early on a flat poll, skipping levels at a cone-shaped minimum, pattern moves
// along a valley it creeps in) around the best start and the runner-up when it is within 25%.
Result<CapsuleShape> fitCapsule(std::span<const Vec3> points, const PrimitiveFitOptions& options = {});

// The smallest-volume enclosing tapered capsule found. For a fixed axis line (the capsule's: through the centre of
// the projection's minimal enclosing circle) both balls are tangent to one side line of the cone; for a given side
// line the shortest pair of balls covering every point is closed-form, and the side line's slope is searched
// (every edge slope of the points' meridian hull, then golden section beside the best). The axis is searched as
// for the capsule (down to 1e-8 rad), from the capsule's best axis and the preferred axis. Never larger than
// fitCapsule's capsule (kept when no taper helps: equal radii). Limitation: the axis line always passes through that
// circle's centre, which is exact for points on a tapered capsule but may miss a smaller shape for other sets.
// half_height 0 means one ball.
Result<TaperedCapsuleShape> fitTaperedCapsule(std::span<const Vec3> points, const PrimitiveFitOptions& options = {});

// fit* by type.
Result<Primitive> fitPrimitive(PrimitiveType type, std::span<const Vec3> points,
                               const PrimitiveFitOptions& options = {});

// Volume in model units^3 (exact closed forms; a tapered capsule whose one ball holds the other is that ball).
double primitiveVolume(const Primitive& shape);

// Euclidean signed distance from `p` (points' frame) to the shape's surface: > 0 outside, < 0 inside (exact for
// the sphere, capsule and tapered capsule everywhere, for the box outside and on its surface, inside the negated
// distance to the nearest face).
double primitiveSignedDistance(const Primitive& shape, Vec3 p);

struct PrimitiveContainment {
    int points_outside = 0;           // points with signed distance above the tolerance
    double max_outside_distance = 0;  // largest signed distance, clamped at 0
};

// The rounding tolerance the fits guarantee: 64 * DBL_EPSILON * (largest |coordinate| + bounding-box diagonal).
double primitiveContainmentTolerance(std::span<const Vec3> points);

PrimitiveContainment measurePrimitiveContainment(const Primitive& shape, std::span<const Vec3> points,
                                                 double tolerance);

// A display mesh of the shape in its OWN frame (origin at `center`, axes its local axes; local Y the capsule axis):
// the full hull of surface points (rings of 8 latitudes × 16 longitudes per ball, the box's 8 corners), so its
// vertices lie on the surface (inscribed: for viewing, never for collision). Errors as buildFullHull (a zero size).
Result<ConvexHull> primitiveMeshLocal(const Primitive& shape);

// ---- bind-pose overlap (cook disables the collision of bodies that already touch) ----------------------------

// Exact Euclidean distance from `p` to the solid convex hull (0 inside). The hull needs faces and planes.
double distanceToHull(const ConvexHull& hull, Vec3 p);
// Signed: that distance outside; inside the largest face-plane distance (<= 0: minus the depth below the nearest
// face, exact for a convex hull). Convex in p.
double signedDistanceToHull(const ConvexHull& hull, Vec3 p);

// A convex polytope CONTAINING the shape, in the points' frame: the box itself (exact); for a round shape the hull
// of each ball's 16 x 32 latitude/longitude directions scaled out by 1/(that direction hull's inradius), so every
// ball lies inside (its vertices 1% of the radius beyond the surface). Errors as buildFullHull (a zero size).
Result<ConvexHull> primitiveBoundingPolytope(const Primitive& shape);

// A primitive mapped into another frame (e.g. a body's bind pose, joint frame -> model space) for overlap tests.
// Round shapes (sphere, capsule, tapered capsule) under a map that is a uniform scale times a rotation or mirror
// (within 1e-9) stay exact: the hull of the balls (a, ra) and (b, rb) (a sphere twice the same ball). Boxes under
// any affine map, and round shapes under a non-uniform one, become `polytope`: the box exactly, a round shape by
// primitiveBoundingPolytope (conservative: contains the mapped shape).
struct PrimitiveCollider {
    bool round = false;
    Vec3 a, b;              // round: the two ball centres (the top one first)
    double ra = 0, rb = 0;  // round: their radii
    ConvexHull polytope;    // otherwise
};

Result<PrimitiveCollider> primitiveCollider(const Primitive& shape, const Mat4& transform);
Aabb colliderBounds(const PrimitiveCollider& collider);

// Distance between two colliders (<= 0 when they overlap; then its magnitude is not a penetration depth):
//   round-round: exact for spheres and capsules (closest points of the two segments, minus the radii); with a taper
//     the least over both shapes' ball families of |centre - centre| - radius - radius, a convex function of the two
//     family parameters, minimised by nested golden-section searches (to ~1e-15 of the parameter range: exact up to
//     rounding);
//   round-polytope: the least over the round shape's balls of the polytope's signed distance to the centre minus
//     the radius (convex in the family parameter; golden section): exact up to rounding for the polytope given;
//   polytope-polytope: hullSeparation (hull_intersect.h: the separating-axis lower bound of the distance, the same
//     test hullsOverlap uses).
double colliderDistance(const PrimitiveCollider& x, const PrimitiveCollider& y);
double colliderHullDistance(const PrimitiveCollider& x, const ConvexHull& hull);

// Overlap as hullsOverlap defines it: the distance above is at most gap + kHullOverlapRelativeSlack × the larger
// bounding-box diagonal (touching counts). A hull without faces overlaps nothing.
bool collidersOverlap(const PrimitiveCollider& x, const PrimitiveCollider& y, double gap = 0);
bool colliderHullOverlap(const PrimitiveCollider& x, const ConvexHull& hull, double gap = 0);

// Rotation matrix (row-major, columns = local axes in the points' frame) of a unit quaternion, and back (the
// nearest unit quaternion with w >= 0 of an orthonormal right-handed matrix). Shared by the mass code and tests.
Mat3 quatToMatrix(Quat q);
Quat matrixToQuat(const Mat3& r);

}  // namespace proxycook
