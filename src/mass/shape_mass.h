// mass/shape_mass: analytic mass properties of the primitive shapes (hull/primitives.h), in the same units and
// frames as computeHullMass gives for a hull: volume in model units^3, centre of mass and inertia (about the centre
// of mass, kg·units^2) in the frame the shape is given in (the points' / joint frame), so a primitive body and a
// hull body of the same points are interchangeable downstream (scaleMass, --total-mass, the metric scale).
//
// Closed forms for the sphere, box and capsule (cylinder + two hemispheres); the tapered capsule (two spherical
// caps joined by a conical frustum) is integrated exactly, piece by piece, as a solid of revolution (derivation
// in shape_mass.cpp). The principal frame is set from the shape's own axes, not by an eigen-solver: the moments
// ascending, equal moments keeping the local axis order (x, y, z), right-handed, quaternion w >= 0.
#pragma once

#include "common/result.h"
#include "hull/primitives.h"
#include "mass/mass.h"

namespace proxycook {

// Errors: Usage "bad-density" (density not positive and finite); Processing "degenerate-mass" (a size not finite,
// a negative size, or zero volume: a degenerate fit from primitives.h must be padded or replaced first).
Result<MassProperties> computeShapeMass(const Primitive& shape, double density);

// Whether a primitive keeps its type in metres under `metric`: its stretch is m·I (m = metres_per_unit) within
// kShapeUniformTolerance relative, entry by entry. Float32 rigs (CesiumMan) carry rotations orthonormal only to
// ~1e-8, so their joints are "non-uniform" at mass.h's 1e-12 snap while any primitive stays one within 1e-7.
inline constexpr double kShapeUniformTolerance = 1e-6;
bool shapeKeepsTypeInMetres(const MetricFrame& metric);

// computeShapeMass for a body whose joint-local units map to metres by `metric` (mass.h): volume and centre in
// joint-local units, volume_m3, mass (density × volume_m3) and inertia (kg·m²) of the shape in metres, taking the
// stretch as metres_per_unit·I: the closed forms at density·m³, inertia × m² (exact for a uniform frame; within
// ~kShapeUniformTolerance of the stretched solid otherwise). Error Processing "non-uniform-metric" when
// !shapeKeepsTypeInMetres: a stretched sphere is an ellipsoid, no longer the primitive (cook keeps the hull).
Result<MassProperties> computeShapeMassMetric(const Primitive& shape, double density, const MetricFrame& metric);

// The same in the shape's own frame: origin at the shape's `center`, axes its local axes (local Y the capsule
// axis). For the symmetric shapes the centre of mass is the origin; a tapered capsule's lies on local Y.
Result<MassProperties> computeShapeMassLocal(const Primitive& shape, double density);

}  // namespace proxycook
