// mass: closed, outward-oriented surface -> volume, centre of mass, inertia, principal frame.
//
// Tetrahedral summation (the seed talk): each triangle (a, b, c) with a reference point r forms a signed
// tetrahedron; volume det/6, centre (r+a+b+c)/4 weighted by volume, covariance by the closed form
// (uu'+vv'+ww')/60 + (uv'+vw'+wu'+vu'+wv'+uw')/120 times det. Inertia = trace(C) I - C about the centre.
// Everything in double, relative to the surface's bounding-box centre, so far-from-origin bodies stay exact.
#pragma once

#include <cstdint>
#include <span>

#include "common/geometry.h"
#include "common/result.h"
#include "hull/hull.h"

namespace proxycook {

struct MassProperties {
    double volume = 0;           // of the surface as given: input units^3 (a body's joint-local units^3)
    double volume_m3 = 0;        // of the surface mapped to metres (computeHullMassMetric); = volume otherwise
    double mass = 0;             // kg: volume_m3 * density
    Vec3 center_of_mass;         // same frame and units as the input surface (joint-local units for a body)
    Mat3 inertia;                // about center_of_mass, kg·m^2 (the mapped surface's); input axes; symmetric
    Vec3 principal_moments;      // eigenvalues of inertia, ascending
    Quat principal_orientation;  // unit, right-handed rotation: principal axes -> input frame
                                 // (column k of its matrix is the axis of principal_moments[k]); w >= 0
};

// Mass of a convex hull (its faces fanned into triangles). Errors (Processing, code "degenerate-mass"): volume
// not positive or not finite. Also InvalidInput (code "bad-index") for a face index out of range and Usage (code
// "bad-density") for a density that is not positive and finite.
Result<MassProperties> computeHullMass(const ConvexHull& hull, double density);

// Mass of a closed triangle mesh, triangles counter-clockwise from outside. The caller checks closedness; this
// only requires a positive finite volume (same errors as above; "bad-index" also for a triangle index count that is
// not a multiple of 3). The sums use compensated (Neumaier) summation, relative to the bounding-box centre of ALL
// `vertices` (unused ones included), so translating the input shifts the centre and nothing else.
Result<MassProperties> computeMeshMass(std::span<const Vec3> vertices, std::span<const uint32_t> triangles,
                                       double density);

// Density bounds every cook accepts, kg/m^3: far below aerogel (~1) and far above osmium (22,590), so a typo, a
// unit slip or a denormal such as 5e-324 (mass 0) is refused rather than cooked.
inline constexpr double kMinDensity = 1e-6;
inline constexpr double kMaxDensity = 1e6;

// The metric frame of a body: L, the linear part of its joint node's world transform at the file's rest pose (the
// nodes' own TRS/matrix, no animation), which is what an engine applies to a collider node hanging under the joint,
// so it maps joint-local units to metres. Polar decomposition L = U·P (U orthogonal, P symmetric positive
// definite). P is the stretch: P·p is a joint-local point in metres along the joint's own (rotated) axes, the axes
// R = ±U (the sign that makes R a proper rotation: -U for a mirrored joint, det L < 0). Mass and inertia are those of
// the hull mapped by P; the inertia tensor has the same components in the U and -U axes, so mirroring needs no
// special case, and a non-uniform or sheared L is exact (the points are mapped, not a scalar applied).
struct MetricFrame {
    Mat3 stretch = Mat3::identity();  // P, symmetric positive definite; exactly m·I when L is uniform (1e-12)
    double metres_per_unit = 1;       // |det L|^(1/3); exactly m when uniform
    bool mirrored = false;            // det L < 0
    bool uniform = true;              // P == metres_per_unit · I
};

// Polar decomposition of `world`'s upper 3x3 (see MetricFrame). A stretch within 1e-12 (relative) of m·I is snapped
// to m·I, and m within 1e-12 of 1 to exactly 1, so unscaled rigs keep exactly their joint-local numbers.
// Error (InvalidInput, code "singular-joint-transform"): L not finite, or |det L| not a positive normal number, or
// a singular value below 1e-12 of the largest (a zero or collapsed world scale: the collider would have no size).
Result<MetricFrame> computeMetricFrame(const Mat4& world);

// Mass of a convex hull in joint-local units whose metric frame has the stretch P: volume and centre of mass of
// `hull` as given (local units), volume_m3, mass (= density × volume_m3), inertia (kg·m², about the centre, joint
// axes) and principal frame of the hull mapped by P (P = identity: exactly computeHullMass). Same errors as
// computeHullMass; also Processing (code "bad-metric-stretch") when P is not symmetric positive definite.
Result<MassProperties> computeHullMassMetric(const ConvexHull& hull, double density, const Mat3& stretch);

// Multiplies mass, inertia and principal_moments by `factor` (used to distribute --total-mass by volume); volume,
// centre and orientation are unchanged. `factor` > 0.
void scaleMass(MassProperties& mass, double factor);

// Principal moments (ascending) and right-handed principal frame of a symmetric inertia tensor.
// Deterministic: a tensor already diagonal within 1e-12 (relative to its largest entry) gives the coordinate axes
// sorted by moment (stable, so equal moments keep x, y, z order; an ascending diagonal gives exactly the identity).
// Otherwise Eigen's symmetric solver; each axis is signed so its largest-magnitude component (lowest index on
// ties) is positive, then the third axis is flipped if needed for det +1. For repeated moments of a non-diagonal
// tensor the basis of that eigenspace is whatever the solver returns: orthonormal, finite and repeatable.
void diagonalizeInertia(const Mat3& inertia, Vec3& principal_moments, Quat& orientation);

}  // namespace proxycook
