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
    double volume = 0;           // model units^3 (m^3 for glTF)
    double mass = 0;             // kg: volume * density
    Vec3 center_of_mass;         // same frame as the input surface, model units
    Mat3 inertia;                // about center_of_mass, input axes, kg·units^2; symmetric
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
