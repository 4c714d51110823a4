// Closed-form geometry and mass properties of the solids the test characters are made of, so the expected collision
// bodies in testdata/expected/ come from formulas, not from running proxycook's own pipeline.
//
// All quantities are in the owning joint's bind frame, metres. Moments are volume integrals (density 1):
// volume = ∫dV, first = ∫r dV, second[i][j] = ∫ r_i r_j dV, all about the joint origin, so solids that make up one
// body simply add.
#pragma once

#include <array>
#include <vector>

#include "common/geometry.h"

namespace proxycook::gen {

struct Moments {
    double volume = 0;
    Vec3 first;
    Mat3 second;  // zero-initialised
};

Moments addMoments(const Moments& a, const Moments& b);

// Axis-aligned box [min, max]: about its centre c, ∫x² dV = V·sx²/12 (so I = m/12·(sy² + sz²), ...), products 0.
Moments boxMoments(Vec3 min, Vec3 max);

// Right triangular prism: the right triangle (x0, y0), (x0 + a, y0), (x0, y0 + b) extruded over z in [z0, z0 + t].
// About the centroid (x0 + a/3, y0 + b/3, z0 + t/2): ∫x² dV = V·a²/18, ∫y² dV = V·b²/18, ∫z² dV = V·t²/12 and
// ∫xy dV = -V·ab/36 (the triangle's area moments a³b/36, ab³/36, -a²b²/72 times t), ∫xz = ∫yz = 0.
Moments rightPrismMoments(double x0, double y0, double a, double b, double z0, double t);

// Prismatoid along x from x = x0 to x = x1 whose cross-section is the centred rectangle |y| <= hy(x), |z| <= hz(x),
// with half-sizes linear from (hy0, hz0) at x0 to (hy1, hz1) at x1 (the convex hull of two centred axis-aligned
// rectangles in parallel planes). Integrated exactly by slices: a slice at x contributes area 4·hy·hz,
// ∫y² = 4/3·hy³·hz, ∫z² = 4/3·hy·hz³; the integrands are polynomials of degree <= 4 in x, integrated term by term.
Moments prismatoidMoments(double x0, double x1, double hy0, double hz0, double hy1, double hz1);

struct MassExpectation {
    double volume = 0;    // m³
    double mass = 0;      // kg
    Vec3 center_of_mass;  // joint frame, m
    Mat3 inertia;         // about center_of_mass, joint axes, kg·m²: ρ·(trace(C)·1 - C), C = ∫(r-c)(r-c)ᵀ dV
};

MassExpectation massFromMoments(const Moments& moments, double density);

// The 8 corners of [min, max], corner k = (k&1 ? max.x : min.x, k&2 ? max.y : min.y, k&4 ? max.z : min.z).
std::vector<Vec3> boxCorners(Vec3 min, Vec3 max);
// 12 triangles over boxCorners' numbering, counter-clockwise seen from outside.
std::vector<std::array<int, 3>> boxTriangles();
// The 6 corners of rightPrismMoments' prism: (x0,y0), (x0+a,y0), (x0,y0+b) at z0, then the same at z0 + t.
std::vector<Vec3> rightPrismCorners(double x0, double y0, double a, double b, double z0, double t);
// 8 triangles over rightPrismCorners' numbering, counter-clockwise seen from outside.
std::vector<std::array<int, 3>> rightPrismTriangles();

}  // namespace proxycook::gen
