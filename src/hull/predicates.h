// Exact geometric predicates for the hull stage (internal header: not part of hull.h's public surface).
//
// orient3d is exact for every pair of finite doubles: a floating-point evaluation with Shewchuk's static error
// bound answers almost every call inline; only when the bound cannot decide the sign (the four points are within
// rounding of coplanar, or the products under/overflow) does it fall back to CGAL's exact predicate, which lives
// in predicates.cpp so no other file pulls in CGAL headers.
#pragma once

#include <cmath>

#include "common/geometry.h"

namespace proxycook {

// Exact sign of det[b - a, c - a, d - a] = dot(cross(b - a, c - a), d - a), as -1, 0 or +1.
//
// Sign convention: the plane through a, b, c has the normal cross(b - a, c - a), which points OUT of a solid whose
// face a, b, c is counter-clockwise seen from outside (the right-hand rule, as ConvexHull faces are wound). So
//   orient3d(a, b, c, d) > 0  <=>  d is strictly above (outside) the face a, b, c,
//   orient3d(a, b, c, d) = 0  <=>  a, b, c, d are exactly coplanar (also when a, b, c are collinear),
//   orient3d(a, b, c, d) < 0  <=>  d is strictly below (inside).
// This is CGAL's orientation(a, b, c, d) and the opposite of Shewchuk's orient3d(a, b, c, d) argument order.
// Inputs must be finite (NaN/Inf give an unspecified sign).
int orient3d(Vec3 a, Vec3 b, Vec3 c, Vec3 d);

// The same sign, always from CGAL's exact arithmetic (no inline filter). For tests and cross-checks.
int orient3dExact(Vec3 a, Vec3 b, Vec3 c, Vec3 d);

// Exact sign of the 2D orientation of the projections of a, b, c onto the coordinate plane that drops `axis`
// (0 = x, 1 = y, 2 = z): with (u, v) the remaining coordinates in cyclic order (axis 0 -> (y, z), 1 -> (z, x),
// 2 -> (x, y)), the sign of (b - a) x (c - a) along `axis`. > 0 counter-clockwise, 0 collinear.
int orient2dProjected(Vec3 a, Vec3 b, Vec3 c, int axis);

namespace detail {

// Shewchuk's o3derrboundA ("Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric Predicates",
// 1997) with epsilon = 2^-53: if |det| > bound * permanent, the floating-point sign is the exact sign.
inline constexpr double kOrient3dErrBound = (7.0 + 56.0 * 0x1p-53) * 0x1p-53;
// Below this permanent the products may be subnormal and the relative bound no longer holds; go exact.
inline constexpr double kOrient3dMinPermanent = 0x1p-900;

// The bound also assumes the six products of the cross product carry only relative rounding. One that underflowed
// (x * y below 2^-1022 with x, y != 0) carries an ABSOLUTE error of up to 2^-1075, which the third factor can scale
// far above the bound: with differences of 2^-500 and 2^400 in one set, the permanent passes the guard above and
// the sign is still wrong. So the filter is trusted only when each product is 0 because a factor is, or normal.
inline bool productIsExactOrNormal(double x, double y, double xy) {
    return x == 0 || y == 0 || std::fabs(xy) >= 0x1p-1022;
}
inline bool crossProductsFilterable(double ux, double uy, double uz, double vx, double vy, double vz) {
    return productIsExactOrNormal(uy, vz, uy * vz) && productIsExactOrNormal(uz, vy, uz * vy) &&
           productIsExactOrNormal(uz, vx, uz * vx) && productIsExactOrNormal(ux, vz, ux * vz) &&
           productIsExactOrNormal(ux, vy, ux * vy) && productIsExactOrNormal(uy, vx, uy * vx);
}

int orient3dSlow(Vec3 a, Vec3 b, Vec3 c, Vec3 d);

}  // namespace detail

inline int orient3d(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
    const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    const double wx = d.x - a.x, wy = d.y - a.y, wz = d.z - a.z;
    // det = w · (u × v)
    const double uyvz = uy * vz, uzvy = uz * vy;
    const double uzvx = uz * vx, uxvz = ux * vz;
    const double uxvy = ux * vy, uyvx = uy * vx;
    const double det = wx * (uyvz - uzvy) + wy * (uzvx - uxvz) + wz * (uxvy - uyvx);
    const double permanent = (std::fabs(uyvz) + std::fabs(uzvy)) * std::fabs(wx) +
                             (std::fabs(uzvx) + std::fabs(uxvz)) * std::fabs(wy) +
                             (std::fabs(uxvy) + std::fabs(uyvx)) * std::fabs(wz);
    const double bound = detail::kOrient3dErrBound * permanent;
    // Written so that NaN (overflowed products) falls through to the exact path.
    if (permanent >= detail::kOrient3dMinPermanent && permanent < HUGE_VAL &&
        detail::crossProductsFilterable(ux, uy, uz, vx, vy, vz)) {
        if (det > bound) return 1;
        if (-det > bound) return -1;
    }
    return detail::orient3dSlow(a, b, c, d);
}

}  // namespace proxycook
