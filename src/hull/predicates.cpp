// The exact fallback of orient3d: CGAL's Epick Orientation_3 (its own static filter, then interval arithmetic,
// then exact multiprecision). This is the only translation unit of the hull stage that includes a CGAL header.
#include "hull/predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace proxycook {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

Point toPoint(Vec3 p) { return Point(p.x, p.y, p.z); }

int toInt(CGAL::Orientation o) { return o == CGAL::POSITIVE ? 1 : (o == CGAL::NEGATIVE ? -1 : 0); }

}  // namespace

namespace detail {

int orient3dSlow(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
    // CGAL's orientation(p, q, r, s) is the sign of det[q - p, r - p, s - p]: the same convention as ours.
    static const Kernel::Orientation_3 orientation = Kernel().orientation_3_object();
    return toInt(orientation(toPoint(a), toPoint(b), toPoint(c), toPoint(d)));
}

}  // namespace detail

int orient3dExact(Vec3 a, Vec3 b, Vec3 c, Vec3 d) { return detail::orient3dSlow(a, b, c, d); }

int orient2dProjected(Vec3 a, Vec3 b, Vec3 c, int axis) {
    // Dropping a coordinate is exact, so CGAL's exact 2D predicate on the remaining pair is the exact answer.
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const Kernel::Point_2 pa(a[u], a[v]), pb(b[u], b[v]), pc(c[u], c[v]);
    return toInt(CGAL::orientation(pa, pb, pc));
}

}  // namespace proxycook
