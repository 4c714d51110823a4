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
// not positive or not finite.
Result<MassProperties> computeHullMass(const ConvexHull& hull, double density);

// Mass of a closed triangle mesh, triangles counter-clockwise from outside. The caller checks closedness; this
// only requires a positive finite volume (same error as above).
Result<MassProperties> computeMeshMass(std::span<const Vec3> vertices, std::span<const uint32_t> triangles,
                                       double density);

// Multiplies mass and inertia by `factor` (used to distribute --total-mass by volume).
void scaleMass(MassProperties& mass, double factor);

// Principal moments (ascending) and right-handed principal frame of a symmetric inertia tensor.
void diagonalizeInertia(const Mat3& inertia, Vec3& principal_moments, Quat& orientation);

}  // namespace proxycook
