// hull/primitives: the bind-pose overlap geometry of primitives (colliders, distances, the containing polytope),
// against closed forms and brute-force sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hull/hull.h"
#include "hull/primitives.h"

namespace proxycook {
namespace {

Mat4 similarity(double scale, Vec3 offset, double angle) {  // scale x rotation about z by `angle`, then offset
    Mat4 m;
    const double c = std::cos(angle), s = std::sin(angle);
    m.at(0, 0) = scale * c, m.at(0, 1) = -scale * s;
    m.at(1, 0) = scale * s, m.at(1, 1) = scale * c;
    m.at(2, 2) = scale;
    m.at(0, 3) = offset.x, m.at(1, 3) = offset.y, m.at(2, 3) = offset.z;
    return m;
}

Quat rotationAboutAxis(Vec3 axis, double angle) {
    const Vec3 u = axis / length(axis);
    const double s = std::sin(angle / 2);
    Quat q{u.x * s, u.y * s, u.z * s, std::cos(angle / 2)};
    return q;
}

// The least over a grid of both ball families of |c - c'| - r - r': an upper bound of the true distance, within
// the grid step times the families' Lipschitz constants.
double bruteRoundDistance(const PrimitiveCollider& x, const PrimitiveCollider& y, int steps) {
    double best = HUGE_VAL;
    for (int i = 0; i <= steps; ++i) {
        const double s = static_cast<double>(i) / steps;
        const Vec3 p = x.a + (x.b - x.a) * s;
        const double rp = x.ra + (x.rb - x.ra) * s;
        for (int j = 0; j <= steps; ++j) {
            const double t = static_cast<double>(j) / steps;
            best = std::min(best, length(p - (y.a + (y.b - y.a) * t)) - rp - (y.ra + (y.rb - y.ra) * t));
        }
    }
    return best;
}

TEST(PrimitiveOverlap, CapsulesByClosedForm) {
    const CapsuleShape a{{0, 0, 0}, {}, 1.0, 0.5};
    auto ca = primitiveCollider(a, Mat4{});
    ASSERT_TRUE(ca.ok());
    EXPECT_TRUE(ca->round);
    // Parallel capsules 1.2 apart: 0.2 between the surfaces.
    auto far = primitiveCollider(CapsuleShape{{1.2, 0, 0}, {}, 1.0, 0.5}, Mat4{});
    EXPECT_NEAR(colliderDistance(*ca, *far), 0.2, 1e-12);
    EXPECT_FALSE(collidersOverlap(*ca, *far));
    EXPECT_FALSE(collidersOverlap(*ca, *far, 0.19));
    EXPECT_TRUE(collidersOverlap(*ca, *far, 0.21));
    // A capsule across the first one's top end cap: segments 1.3 apart along y (tip at 1.5), radii 0.5 + 0.25.
    const CapsuleShape across{{0, 2.3, 0}, rotationAboutAxis({0, 0, 1}, M_PI / 2), 2.0, 0.25};
    auto cx = primitiveCollider(across, Mat4{});
    EXPECT_NEAR(colliderDistance(*ca, *cx), 1.3 - 0.75, 1e-12);
    // The same pair under a similarity (scale 2, rotated, moved far away): the distance scales by 2.
    const Mat4 m = similarity(2, {1e3, -5e2, 7}, 0.7);
    auto ma = primitiveCollider(a, m), mx = primitiveCollider(across, m);
    ASSERT_TRUE(ma->round && mx->round);
    EXPECT_NEAR(colliderDistance(*ma, *mx), 2 * (1.3 - 0.75), 1e-9);
    // Sphere against capsule: the sphere's centre 1 from the segment's side.
    auto sphere = primitiveCollider(SphereShape{{1, 0.3, 0}, 0.4}, Mat4{});
    EXPECT_NEAR(colliderDistance(*ca, *sphere), 1 - 0.9, 1e-12);
}

TEST(PrimitiveOverlap, TaperedDistanceMatchesDenseSampling) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1), r(0.05, 0.6);
    for (int trial = 0; trial < 40; ++trial) {
        const TaperedCapsuleShape a{{u(rng), u(rng), u(rng)},
                                    rotationAboutAxis({u(rng), u(rng), u(rng) + 2}, 3 * u(rng)),
                                    0.2 + 0.5 * (u(rng) + 1),
                                    r(rng),
                                    r(rng)};
        const TaperedCapsuleShape b{{u(rng) + 1.5, u(rng), u(rng)},
                                    rotationAboutAxis({u(rng) + 2, u(rng), u(rng)}, 3 * u(rng)),
                                    0.2 + 0.5 * (u(rng) + 1),
                                    r(rng),
                                    r(rng)};
        auto ca = primitiveCollider(a, Mat4{}), cb = primitiveCollider(b, Mat4{});
        ASSERT_TRUE(ca.ok() && cb.ok());
        const double d = colliderDistance(*ca, *cb);
        constexpr int kSteps = 600;
        const double brute = bruteRoundDistance(*ca, *cb, kSteps);
        // The grid's value is above the true least by at most (centre speed + radius speed) x half a step, twice.
        const double lipschitz =
            length(ca->b - ca->a) + std::fabs(ca->rb - ca->ra) + length(cb->b - cb->a) + std::fabs(cb->rb - cb->ra);
        EXPECT_LE(d, brute + 1e-12) << trial;
        EXPECT_GE(d, brute - lipschitz / kSteps) << trial;
    }
}

TEST(PrimitiveOverlap, RoundAgainstHullMatchesDenseSampling) {
    std::vector<Vec3> cube;
    for (int c = 0; c < 8; ++c)
        cube.push_back({c & 1 ? 1.0 : -1.0, c & 2 ? 1.0 : -1.0, c & 4 ? 1.0 : -1.0});
    auto hull = buildFullHull(cube);
    ASSERT_TRUE(hull.ok());
    // A tapered capsule tilted beside the cube's +x face and +x+y edge.
    const TaperedCapsuleShape t{{2.2, 1.4, 0.3}, rotationAboutAxis({1, 0, 1}, 0.6), 0.8, 0.3, 0.15};
    auto c = primitiveCollider(t, Mat4{});
    ASSERT_TRUE(c.ok());
    const double d = colliderHullDistance(*c, *hull);
    double brute = HUGE_VAL;
    constexpr int kSteps = 20000;
    for (int i = 0; i <= kSteps; ++i) {
        const double s = static_cast<double>(i) / kSteps;
        brute = std::min(brute, distanceToHull(*hull, c->a + (c->b - c->a) * s) - (c->ra + (c->rb - c->ra) * s));
    }
    ASSERT_GT(brute, 0);  // the case is a separated one
    EXPECT_LE(d, brute + 1e-12);
    EXPECT_GE(d, brute - 2 * (length(c->b - c->a) + std::fabs(c->rb - c->ra)) / kSteps);
    EXPECT_FALSE(colliderHullOverlap(*c, *hull));
    EXPECT_TRUE(colliderHullOverlap(*c, *hull, brute + 1e-6));
    // Moved into the cube: overlapping (negative distance).
    auto inside = primitiveCollider(TaperedCapsuleShape{{0.9, 0, 0}, {}, 0.8, 0.3, 0.15}, Mat4{});
    EXPECT_LT(colliderHullDistance(*inside, *hull), 0);
    EXPECT_TRUE(colliderHullOverlap(*inside, *hull));
}

TEST(PrimitiveOverlap, BoundingPolytopeContainsTheShapeTightly) {
    const TaperedCapsuleShape t{{0.3, -0.2, 5}, rotationAboutAxis({1, 2, 3}, 0.9), 0.7, 0.4, 0.25};
    auto poly = primitiveBoundingPolytope(t);
    ASSERT_TRUE(poly.ok());
    // Dense surface points of the shape (its support points) lie inside, and the polytope is at most 1.2% of a radius
    // beyond it.
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g;
    const Mat3 r = quatToMatrix(t.rotation);
    const Vec3 axis{r.rows[0][1], r.rows[1][1], r.rows[2][1]};
    const Vec3 top = t.center + axis * t.half_height, bottom = t.center - axis * t.half_height;
    double worst_out = -HUGE_VAL;
    for (int i = 0; i < 20000; ++i) {
        Vec3 d{g(rng), g(rng), g(rng)};
        d = d / length(d);
        const Vec3 s = dot(top, d) + t.radius_top >= dot(bottom, d) + t.radius_bottom ? top + d * t.radius_top
                                                                                      : bottom + d * t.radius_bottom;
        for (const Plane& p : poly->planes)
            worst_out = std::max(worst_out, p.distance(s) > 0 ? p.distance(s) : -HUGE_VAL);
    }
    EXPECT_EQ(worst_out, -HUGE_VAL);  // no surface sample above any face
    for (Vec3 v : poly->vertices)
        EXPECT_LE(primitiveSignedDistance(t, v), 0.012 * t.radius_top);
    // Under a non-uniform map a round shape becomes that polytope, mapped; a box is exact under any map.
    Mat4 stretch;
    stretch.at(0, 0) = 3;
    auto c = primitiveCollider(t, stretch);
    ASSERT_TRUE(c.ok());
    EXPECT_FALSE(c->round);
    EXPECT_EQ(c->polytope.vertices.size(), poly->vertices.size());
    auto box = primitiveCollider(BoxShape{{0, 0, 0}, {}, {1, 2, 3}}, stretch);
    ASSERT_TRUE(box.ok());
    EXPECT_FALSE(box->round);
    EXPECT_NEAR(hullVolume(box->polytope), 3 * 48, 1e-9);
}

}  // namespace
}  // namespace proxycook
