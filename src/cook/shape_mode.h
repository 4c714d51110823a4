// cook/shape_mode: which collision shape a body gets (--shape, per-joint "shape"), and the primitive fit of one
// body (cook_shapes.cpp), so cook.cpp only calls in.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "hull/hull.h"
#include "hull/primitives.h"
#include "mass/mass.h"

namespace proxycook {

// Convex = today's --hull family (the default, output unchanged). Auto = per body the primitive with the least
// volume, when within --auto-max-excess times the full hull's volume, else the convex hull.
enum class ShapeMode { Convex, Sphere, Box, Capsule, TaperedCapsule, Auto };

// "convex", "sphere", "box", "capsule", "tapered-capsule", "auto".
const char* shapeModeName(ShapeMode mode);
// The inverse; nullopt for an unknown name.
std::optional<ShapeMode> parseShapeMode(const std::string& name);

struct BodyPrimitive {
    Primitive shape;
    MassProperties mass;  // kg, kg·m² through the body's metric frame (same convention as computeHullMassMetric)
    double gap = 0;       // largest distance from the shape's surface to the full hull, model units (see below)
};

// Fits the primitive `mode` asks for (not Convex) to one body's points. `full_hull` is the exact full hull of the
// same points; `preferred_axis` the bone direction in the joint frame (or nullopt). Returns:
//  - a BodyPrimitive, or
//  - nullopt with a warning appended (code "shape-fallback") when the body keeps its convex hull: Auto found no
//    primitive within `auto_max_excess` × the hull's volume, or the metric frame is not uniform within 1e-6
//    (shapeKeepsTypeInMetres; a non-uniform stretch maps a sphere to an ellipsoid, which no KHR_implicit_shapes
//    primitive is), or the fit failed.
// A capsule or tapered capsule whose balls coincide (height 0) is written as the sphere it is.
// Mass: the closed forms of mass/shape_mass.h at density × metres_per_unit³, inertia × metres_per_unit² (exact for
// a uniform frame). `gap`: the largest Euclidean distance from a point of the shape's surface to the full hull,
// EXACT (up to rounding) for every type: the distance to a convex set is convex, so it peaks at an extreme point of
// the shape; for a box that is a corner (its exact distance to the hull over the triangulated faces), for a sphere,
// capsule or tapered capsule a point of one of its (one or two) balls B(c, r), where the peak is r plus the hull's
// signed distance to c (the distance outside, minus the depth below the nearest face inside).
std::optional<BodyPrimitive> fitBodyPrimitive(ShapeMode mode, const std::vector<Vec3>& points,
                                              const ConvexHull& full_hull, double full_hull_volume,
                                              std::optional<Vec3> preferred_axis, double density,
                                              const MetricFrame& metric, double auto_max_excess,
                                              std::vector<Warning>& warnings);

// BodyPrimitive::gap of `shape` around `hull` (the full hull, inside the shape): exact, as fitBodyPrimitive says.
double shapeGap(const Primitive& shape, const ConvexHull& hull);

// distanceToHull (exact Euclidean distance to the solid hull) is in hull/primitives.h.

// The support point of `shape` in unit direction `u` (points' frame): the surface point farthest along u.
Vec3 primitiveSupport(const Primitive& shape, Vec3 u);

}  // namespace proxycook
