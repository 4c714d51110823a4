// Distances and overlap tests between primitives and convex hulls (see primitives.h, "bind-pose overlap").
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hull/golden_section.h"
#include "hull/hull.h"
#include "hull/hull_intersect.h"
#include "hull/primitives.h"

namespace proxycook {

namespace {

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5): its distance.
double distanceToTriangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return length(p - a);
    const Vec3 bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return length(p - b);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return length(p - (a + ab * (d1 / (d1 - d3))));
    const Vec3 cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return length(p - c);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return length(p - (a + ac * (d2 / (d2 - d6))));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
    const double denom = 1 / (va + vb + vc);
    return length(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

// Golden-section minimum of a convex function on [0, 1] (both ends tried too): the least value seen.
template <typename F>
double minimizeConvex(F f, int iterations = 90) {
    detail::GoldenBracket s(0, 1, f);
    double best = std::min({f(0.0), f(1.0), s.v1, s.v2});
    for (int it = 0; it < iterations; ++it) {
        s.step(f);
        best = std::min({best, s.v1, s.v2});
    }
    return best;
}

// Closest points of segments p1q1 and p2q2 (Ericson 5.1.9): their distance. Exact up to rounding.
double segmentDistance(Vec3 p1, Vec3 q1, Vec3 p2, Vec3 q2) {
    const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
    const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
    double s = 0, t = 0;
    if (a <= 0 && e <= 0) return length(r);
    if (a <= 0) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = dot(d1, r);
        if (e <= 0) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = dot(d1, d2), denom = a * e - b * b;
            s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0) {
                t = 0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1) {
                t = 1;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    return length((p1 + d1 * s) - (p2 + d2 * t));
}

Vec3 lerp(Vec3 a, Vec3 b, double s) { return a + (b - a) * s; }

// A hull of unit-sphere directions (16 latitudes x 32 longitudes and the poles) and the distance from the centre
// to its nearest face: scaling those directions by 1/that gives a polytope CONTAINING the unit ball.
struct UnitCover {
    std::vector<Vec3> directions;
    double scale = 1;
};

const UnitCover& unitCover() {
    static const UnitCover cover = [] {
        UnitCover c;
        constexpr int kLatitudes = 16, kLongitudes = 32;
        c.directions.push_back({0, 1, 0});
        c.directions.push_back({0, -1, 0});
        for (int i = 1; i < kLatitudes; ++i) {
            const double polar = M_PI * i / kLatitudes;
            for (int j = 0; j < kLongitudes; ++j) {
                const double azimuth = 2 * M_PI * j / kLongitudes;
                c.directions.push_back(
                    {std::sin(polar) * std::cos(azimuth), std::cos(polar), std::sin(polar) * std::sin(azimuth)});
            }
        }
        double inradius = 1;
        if (auto hull = buildFullHull(c.directions))
            for (const Plane& p : hull->planes)
                inradius = std::min(inradius, -p.d);
        c.scale = (1 + 1e-12) / inradius;  // the margin covers the rounding of the hull's planes
        return c;
    }();
    return cover;
}

Mat3 linearPart(const Mat4& m) {
    Mat3 l;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            l.rows[i][j] = m.at(i, j);
    return l;
}

// The uniform scale s of a linear map that is s times an orthogonal one (columns orthogonal, equal lengths, within
// 1e-9 relative); 0 otherwise.
double similarityScale(const Mat3& l) {
    Vec3 c[3];
    for (int k = 0; k < 3; ++k)
        c[k] = {l.rows[0][k], l.rows[1][k], l.rows[2][k]};
    const double s2 = dot(c[0], c[0]);
    if (!(s2 > 0) || !std::isfinite(s2)) return 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const double expect = i == j ? s2 : 0;
            if (std::fabs(dot(c[i], c[j]) - expect) > 1e-9 * s2) return 0;
        }
    return std::sqrt(s2);
}

}  // namespace

double distanceToHull(const ConvexHull& hull, Vec3 p) {
    bool outside = false;
    for (const Plane& plane : hull.planes)
        if (plane.distance(p) > 0) outside = true;
    if (!outside) return 0;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& face : hull.faces) {
        if (face.size() < 3) continue;
        const Vec3 a = hull.vertices[static_cast<size_t>(face[0])];
        for (size_t k = 1; k + 1 < face.size(); ++k)
            best = std::min(best, distanceToTriangle(p, a, hull.vertices[static_cast<size_t>(face[k])],
                                                     hull.vertices[static_cast<size_t>(face[k + 1])]));
    }
    return best;
}

double signedDistanceToHull(const ConvexHull& hull, Vec3 p) {
    double worst = -std::numeric_limits<double>::infinity();
    for (const Plane& plane : hull.planes)
        worst = std::max(worst, plane.distance(p));
    if (worst <= 0) return worst;
    return distanceToHull(hull, p);
}

Result<ConvexHull> primitiveBoundingPolytope(const Primitive& shape) {
    std::vector<Vec3> points;
    const Mat3 r = std::holds_alternative<SphereShape>(shape)
                       ? Mat3::identity()
                       : quatToMatrix(std::visit(
                             [](const auto& s) {
                                 if constexpr (std::is_same_v<std::decay_t<decltype(s)>, SphereShape>)
                                     return Quat{};
                                 else
                                     return s.rotation;
                             },
                             shape));
    auto ball = [&](Vec3 centre, double radius) {
        for (Vec3 u : unitCover().directions)
            points.push_back(centre + u * (radius * unitCover().scale));
    };
    if (const auto* s = std::get_if<SphereShape>(&shape)) {
        ball(s->center, s->radius);
    } else if (const auto* b = std::get_if<BoxShape>(&shape)) {
        for (int corner = 0; corner < 8; ++corner)
            points.push_back(b->center + multiply(r, {corner & 1 ? b->half_extents.x : -b->half_extents.x,
                                                      corner & 2 ? b->half_extents.y : -b->half_extents.y,
                                                      corner & 4 ? b->half_extents.z : -b->half_extents.z}));
    } else if (const auto* c = std::get_if<CapsuleShape>(&shape)) {
        ball(c->center + multiply(r, {0, c->half_height, 0}), c->radius);
        ball(c->center - multiply(r, {0, c->half_height, 0}), c->radius);
    } else {
        const auto& t = std::get<TaperedCapsuleShape>(shape);
        ball(t.center + multiply(r, {0, t.half_height, 0}), t.radius_top);
        ball(t.center - multiply(r, {0, t.half_height, 0}), t.radius_bottom);
    }
    return buildFullHull(points);
}

Result<PrimitiveCollider> primitiveCollider(const Primitive& shape, const Mat4& transform) {
    PrimitiveCollider c;
    const Mat3 l = linearPart(transform);
    const double scale = similarityScale(l);
    if (!std::holds_alternative<BoxShape>(shape) && scale > 0) {
        c.round = true;
        Vec3 a, b;
        double ra = 0, rb = 0;
        if (const auto* s = std::get_if<SphereShape>(&shape)) {
            a = b = s->center;
            ra = rb = s->radius;
        } else if (const auto* k = std::get_if<CapsuleShape>(&shape)) {
            const Vec3 axis = multiply(quatToMatrix(k->rotation), {0, k->half_height, 0});
            a = k->center + axis, b = k->center - axis;
            ra = rb = k->radius;
        } else {
            const auto& t = std::get<TaperedCapsuleShape>(shape);
            const Vec3 axis = multiply(quatToMatrix(t.rotation), {0, t.half_height, 0});
            a = t.center + axis, b = t.center - axis;
            ra = t.radius_top, rb = t.radius_bottom;
        }
        c.a = transformPoint(transform, a);
        c.b = transformPoint(transform, b);
        c.ra = ra * scale;
        c.rb = rb * scale;
        return c;
    }
    auto polytope = primitiveBoundingPolytope(shape);
    if (!polytope) return polytope.error();
    c.polytope = transformHull(*polytope, transform);
    return c;
}

Aabb colliderBounds(const PrimitiveCollider& c) {
    if (!c.round) return hullBounds(c.polytope);
    Aabb box;
    box.add(c.a - Vec3{c.ra, c.ra, c.ra});
    box.add(c.a + Vec3{c.ra, c.ra, c.ra});
    box.add(c.b - Vec3{c.rb, c.rb, c.rb});
    box.add(c.b + Vec3{c.rb, c.rb, c.rb});
    return box;
}

double colliderDistance(const PrimitiveCollider& x, const PrimitiveCollider& y) {
    if (x.round && y.round) {
        // Each is the union over s in [0, 1] of the balls (lerp(a, b, s), lerp(ra, rb, s)) (the hull of two balls),
        // so the distance is the least of |centre_x(s) - centre_y(t)| - r_x(s) - r_y(t), a convex function of
        // (s, t). Equal radii on both: the closed-form segment distance minus the radii.
        if (x.ra == x.rb && y.ra == y.rb) return segmentDistance(x.a, x.b, y.a, y.b) - x.ra - y.ra;
        return minimizeConvex([&](double s) {
            const Vec3 p = lerp(x.a, x.b, s);
            const double rp = x.ra + (x.rb - x.ra) * s;
            return minimizeConvex(
                [&](double t) { return length(p - lerp(y.a, y.b, t)) - rp - (y.ra + (y.rb - y.ra) * t); }, 70);
        });
    }
    if (x.round) return colliderHullDistance(x, y.polytope);
    if (y.round) return colliderHullDistance(y, x.polytope);
    return hullSeparation(x.polytope, y.polytope);
}

double colliderHullDistance(const PrimitiveCollider& x, const ConvexHull& hull) {
    if (!x.round) return hullSeparation(x.polytope, hull);
    // dist(centre(s), hull) - r(s) is convex in s (a convex set's signed distance composed with an affine map, minus
    // an affine function).
    return minimizeConvex(
        [&](double s) { return signedDistanceToHull(hull, lerp(x.a, x.b, s)) - (x.ra + (x.rb - x.ra) * s); });
}

bool collidersOverlap(const PrimitiveCollider& x, const PrimitiveCollider& y, double gap) {
    Aabb both = colliderBounds(x);
    const Aabb other = colliderBounds(y);
    const double size = std::max(both.diagonal(), other.diagonal());
    return colliderDistance(x, y) <= std::max(gap, 0.0) + kHullOverlapRelativeSlack * size;
}

bool colliderHullOverlap(const PrimitiveCollider& x, const ConvexHull& hull, double gap) {
    if (hull.vertices.empty() || hull.faces.empty()) return false;
    const double size = std::max(colliderBounds(x).diagonal(), hullBounds(hull).diagonal());
    return colliderHullDistance(x, hull) <= std::max(gap, 0.0) + kHullOverlapRelativeSlack * size;
}

}  // namespace proxycook
