// Primitive fits: points sampled on known shapes (rotated, far from the origin, rounded to float32) give back that
// shape; every point of random sets is contained; the sphere is the minimal ball (brute force over support sets);
// the fits repeat byte for byte; degenerate inputs give their documented results.
#include "hull/primitives.h"

#include "hull/hull.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

namespace proxycook {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 col(const Mat3& r, int c) { return {r.rows[0][c], r.rows[1][c], r.rows[2][c]}; }
Vec3 apply(const Mat3& r, Vec3 v) { return col(r, 0) * v.x + col(r, 1) * v.y + col(r, 2) * v.z; }
Vec3 unit(Vec3 v) { return v / length(v); }

Quat axisAngle(Vec3 axis, double angle) {
    const Vec3 a = unit(axis) * std::sin(angle / 2);
    return {a.x, a.y, a.z, std::cos(angle / 2)};
}

// A known placement: shape-local -> points' frame, far from the origin.
struct Placement {
    Vec3 center{120.25, -85.5, 240.75};
    Quat rotation = axisAngle({0.3, -0.8, 0.5}, 0.9);
};

// Local samples -> placed, rounded to float32 (as a glTF file stores them).
std::vector<Vec3> place(const std::vector<Vec3>& local, const Placement& pl) {
    const Mat3 r = quatToMatrix(pl.rotation);
    std::vector<Vec3> out;
    for (Vec3 q : local) {
        const Vec3 p = pl.center + apply(r, q);
        out.push_back({static_cast<double>(static_cast<float>(p.x)), static_cast<double>(static_cast<float>(p.y)),
                       static_cast<double>(static_cast<float>(p.z))});
    }
    return out;
}

// Fibonacci directions (unit), plus the two poles.
std::vector<Vec3> directions(int n) {
    std::vector<Vec3> d{{0, 1, 0}, {0, -1, 0}};
    const double golden = kPi * (3 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double y = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - y * y), a = golden * i;
        d.push_back({r * std::cos(a), y, r * std::sin(a)});
    }
    return d;
}

std::vector<Vec3> sampleSphere(double r) {
    std::vector<Vec3> p;
    for (Vec3 d : directions(400))
        p.push_back(d * r);
    return p;
}

std::vector<Vec3> sampleBox(Vec3 h) {
    std::vector<Vec3> p;
    const int n = 8;
    for (int axis = 0; axis < 3; ++axis)
        for (double side : {-1.0, 1.0})
            for (int i = 0; i <= n; ++i)
                for (int j = 0; j <= n; ++j) {
                    Vec3 q;
                    q[axis] = side * h[axis];
                    q[(axis + 1) % 3] = h[(axis + 1) % 3] * (2.0 * i / n - 1);
                    q[(axis + 2) % 3] = h[(axis + 2) % 3] * (2.0 * j / n - 1);
                    p.push_back(q);
                }
    return p;
}

// Surface of the hull of the ball (rb) at y = -h and the ball (rt) at y = +h; rb == rt is a capsule.
std::vector<Vec3> sampleTapered(double h, double rb, double rt) {
    const double s = (rb - rt) / (2 * h), c = std::sqrt(1 - s * s);
    std::vector<Vec3> p;
    const int rings = 12, around = 24;
    auto ring = [&](double y, double rho) {
        for (int k = 0; k < around; ++k) {
            const double a = 2 * kPi * k / around;
            p.push_back({rho * std::cos(a), y, rho * std::sin(a)});
        }
    };
    // Frustum band between the tangent circles (both included).
    const double y0 = -h + rb * s, y1 = h + rt * s;
    for (int i = 0; i <= rings; ++i) {
        const double f = static_cast<double>(i) / rings;
        ring(y0 + (y1 - y0) * f, rb * c + (rt * c - rb * c) * f);
    }
    // Caps: from the tangent circle to the pole, at polar angles below the tangent latitude.
    const double phi_top = std::acos(s), phi_bottom = std::acos(-s);  // polar angle of the tangent circle
    for (int i = 1; i < rings; ++i) {
        const double ft = phi_top * i / rings, fb = phi_bottom * i / rings;
        ring(h + rt * std::cos(ft), rt * std::sin(ft));
        ring(-h - rb * std::cos(fb), rb * std::sin(fb));
    }
    p.push_back({0, h + rt, 0});
    p.push_back({0, -h - rb, 0});
    return p;
}

void expectContained(const Primitive& shape, const std::vector<Vec3>& pts) {
    const double tol = primitiveContainmentTolerance(pts);
    const PrimitiveContainment c = measurePrimitiveContainment(shape, pts, tol);
    EXPECT_EQ(c.points_outside, 0) << primitiveTypeName(primitiveType(shape)) << " max outside "
                                   << c.max_outside_distance << " tol " << tol;
}

double absDot(Vec3 a, Vec3 b) { return std::fabs(dot(unit(a), unit(b))); }

TEST(PrimitiveFit, SphereRecoversKnownSphere) {
    const Placement pl;
    const double r = 20;
    const auto pts = place(sampleSphere(r), pl);
    Result<SphereShape> s = fitSphere(pts);
    ASSERT_TRUE(s.ok()) << s.error().message();
    const double tol = 1e-6 * 2 * r;
    EXPECT_NEAR(s->radius, r, tol);
    EXPECT_LT(length(s->center - pl.center), tol);
    expectContained(*s, pts);
}

TEST(PrimitiveFit, BoxRecoversKnownBox) {
    const Placement pl;
    const Vec3 h{25, 12, 7};
    const auto pts = place(sampleBox(h), pl);
    Result<BoxShape> b = fitBox(pts);
    ASSERT_TRUE(b.ok()) << b.error().message();
    const double tol = 1e-6 * 2 * length(h);
    EXPECT_LT(length(b->center - pl.center), tol);
    // Match each fitted axis to the true axis of the same half extent (the extents are distinct).
    const Mat3 rf = quatToMatrix(b->rotation), rt = quatToMatrix(pl.rotation);
    for (int k = 0; k < 3; ++k) {
        int best = 0;
        for (int j = 1; j < 3; ++j)
            if (std::fabs(h[j] - b->half_extents[k]) < std::fabs(h[best] - b->half_extents[k])) best = j;
        EXPECT_NEAR(b->half_extents[k], h[best], tol) << "axis " << k;
        EXPECT_GT(absDot(col(rf, k), col(rt, best)), 1 - 1e-9) << "axis " << k;
    }
    EXPECT_NEAR(primitiveVolume(*b), 8 * h.x * h.y * h.z, 1e-5 * 8 * h.x * h.y * h.z);  // 3 extents at ~1e-6 each
    expectContained(*b, pts);
}

TEST(PrimitiveFit, CapsuleRecoversKnownCapsule) {
    const Placement pl;
    const double h = 18, r = 6;
    const auto pts = place(sampleTapered(h, r, r), pl);
    Result<CapsuleShape> c = fitCapsule(pts);
    ASSERT_TRUE(c.ok()) << c.error().message();
    const double tol = 1e-6 * 2 * (h + r);
    EXPECT_NEAR(c->radius, r, tol);
    EXPECT_NEAR(c->half_height, h, tol);
    EXPECT_LT(length(c->center - pl.center), tol);
    const Vec3 y_fit = col(quatToMatrix(c->rotation), 1), y_true = col(quatToMatrix(pl.rotation), 1);
    EXPECT_GT(absDot(y_fit, y_true), 1 - 1e-10);
    expectContained(*c, pts);
}

TEST(PrimitiveFit, CapsuleWithPreferredAxisAgrees) {
    const Placement pl;
    const auto pts = place(sampleTapered(10, 4, 4), pl);
    PrimitiveFitOptions o;
    o.preferred_axis = col(quatToMatrix(pl.rotation), 1) * 3.0;
    Result<CapsuleShape> c = fitCapsule(pts, o);
    ASSERT_TRUE(c.ok());
    EXPECT_NEAR(c->radius, 4, 1e-6 * 28);
    EXPECT_NEAR(c->half_height, 10, 1e-6 * 28);
}

TEST(PrimitiveFit, TaperedCapsuleRecoversKnownTaperedCapsule) {
    const Placement pl;
    const double h = 15, rb = 8, rt = 4;
    const auto pts = place(sampleTapered(h, rb, rt), pl);
    Result<TaperedCapsuleShape> c = fitTaperedCapsule(pts);
    ASSERT_TRUE(c.ok()) << c.error().message();
    const double tol = 1e-6 * (2 * h + rb + rt);
    const Vec3 y_fit = col(quatToMatrix(c->rotation), 1), y_true = col(quatToMatrix(pl.rotation), 1);
    EXPECT_GT(absDot(y_fit, y_true), 1 - 1e-10);
    const bool flipped = dot(y_fit, y_true) < 0;
    EXPECT_NEAR(flipped ? c->radius_top : c->radius_bottom, rb, tol);
    EXPECT_NEAR(flipped ? c->radius_bottom : c->radius_top, rt, tol);
    EXPECT_NEAR(c->half_height, h, tol);
    EXPECT_LT(length(c->center - pl.center), tol);
    expectContained(*c, pts);
}

TEST(PrimitiveFit, TaperedCapsuleNeverLargerThanCapsule) {
    std::mt19937 rng(7);
    std::normal_distribution<double> g(0, 1);
    for (int trial = 0; trial < 4; ++trial) {
        std::vector<Vec3> pts;
        for (int i = 0; i < 150; ++i) {
            const double y = g(rng) * 5;
            const double w = 1 + 0.15 * (y + 10);  // wider towards +y: a taper helps
            pts.push_back({1000 + g(rng) * w, -500 + y, 30 + g(rng) * w * 0.7});
        }
        Result<CapsuleShape> c = fitCapsule(pts);
        Result<TaperedCapsuleShape> t = fitTaperedCapsule(pts);
        ASSERT_TRUE(c.ok() && t.ok());
        EXPECT_LE(primitiveVolume(*t), primitiveVolume(*c) * (1 + 1e-12)) << "trial " << trial;
        expectContained(*t, pts);
    }
}

// Random clouds of several kinds, far from the origin: every fit contains every point.
TEST(PrimitiveFit, RandomSetsAreContained) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> u(-1, 1);
    std::normal_distribution<double> g(0, 1);
    for (int trial = 0; trial < 12; ++trial) {
        const Vec3 offset{u(rng) * 3000, u(rng) * 3000, u(rng) * 3000};
        const Vec3 scale{0.1 + std::fabs(u(rng)) * 40, 0.1 + std::fabs(u(rng)) * 40, 0.1 + std::fabs(u(rng)) * 40};
        const Vec3 axis{u(rng), u(rng), u(rng) + 0.01};
        const double angle = u(rng) * kPi;
        const Mat3 r = quatToMatrix(axisAngle(axis, angle));
        std::vector<Vec3> pts;
        const int n = 20 + trial * 25;
        for (int i = 0; i < n; ++i) {
            const Vec3 q = trial % 2 ? Vec3{g(rng), g(rng), g(rng)} : Vec3{u(rng), u(rng), u(rng)};
            const Vec3 p = offset + apply(r, {q.x * scale.x, q.y * scale.y, q.z * scale.z});
            pts.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
        }
        for (PrimitiveType type :
             {PrimitiveType::Sphere, PrimitiveType::Box, PrimitiveType::Capsule, PrimitiveType::TaperedCapsule}) {
            Result<Primitive> s = fitPrimitive(type, pts);
            ASSERT_TRUE(s.ok()) << s.error().message();
            EXPECT_EQ(primitiveType(*s), type);
            expectContained(*s, pts);
            EXPECT_GT(primitiveVolume(*s), 0);
        }
    }
}

// A hull handed in by the caller (cook has it already) gives the same shapes as the fit's own hull.
TEST(PrimitiveFit, GivenFullHullGivesTheSameShapes) {
    std::mt19937 rng(3);
    std::normal_distribution<double> g(0, 1);
    std::vector<Vec3> pts;
    for (int i = 0; i < 200; ++i)
        pts.push_back({300 + g(rng) * 4, -20 + g(rng) * 1.5, 80 + g(rng)});
    Result<ConvexHull> hull = buildFullHull(pts);
    ASSERT_TRUE(hull.ok());
    PrimitiveFitOptions with;
    with.full_hull = &*hull;
    for (PrimitiveType type :
         {PrimitiveType::Sphere, PrimitiveType::Box, PrimitiveType::Capsule, PrimitiveType::TaperedCapsule}) {
        Result<Primitive> a = fitPrimitive(type, pts), b = fitPrimitive(type, pts, with);
        ASSERT_TRUE(a.ok() && b.ok());
        EXPECT_NEAR(primitiveVolume(*b), primitiveVolume(*a), 1e-6 * primitiveVolume(*a)) << primitiveTypeName(type);
        expectContained(*b, pts);
    }
}

// A nearly flat disk far up one axis (like RiggedSimple's Bone.001, float32): the minimal ball is never larger than
// half the bounding-box diagonal, and the brute-force-free check that it is the disk's own ball.
TEST(PrimitiveFit, NearlyFlatSetSphere) {
    std::vector<Vec3> pts;
    for (int i = 0; i < 32; ++i) {
        const double a = 2 * kPi * i / 32;
        for (double z : {4.56807, 4.56859})
            pts.push_back({static_cast<float>(0.45 * std::cos(a)), static_cast<float>(0.45 * std::sin(a)),
                           static_cast<float>(z + 1e-5 * std::sin(3 * a))});
    }
    Aabb box;
    for (Vec3 p : pts)
        box.add(p);
    Result<SphereShape> s = fitSphere(pts);
    ASSERT_TRUE(s.ok());
    EXPECT_LE(s->radius, 0.5 * box.diagonal());
    EXPECT_NEAR(s->radius, std::hypot(0.45, 0.5 * (4.56859 - 4.56807)), 1e-5);
    expectContained(*s, pts);
}

// The box against independent references: never larger than the axis-aligned box, and within 1% of (in practice
// at or below) the best of 3000 random rotations.
TEST(PrimitiveFit, BoxBeatsAxisAlignedAndRandomRotations) {
    std::mt19937 rng(21);
    std::normal_distribution<double> g(0, 1);
    for (int trial = 0; trial < 5; ++trial) {
        std::vector<Vec3> pts;
        const Vec3 scale{1.0 + trial, 0.5 + 0.3 * trial, 0.25};
        const double angle = 0.3 + trial;
        const Mat3 r = quatToMatrix(axisAngle({1, 2, 3}, angle));
        for (int i = 0; i < 120; ++i)
            pts.push_back(Vec3{-40, 15, 60} + apply(r, {g(rng) * scale.x, g(rng) * scale.y, g(rng) * scale.z}));
        Result<BoxShape> b = fitBox(pts);
        ASSERT_TRUE(b.ok());
        const double v = primitiveVolume(*b);
        Aabb box;
        for (Vec3 p : pts)
            box.add(p);
        EXPECT_LE(v, box.extent().x * box.extent().y * box.extent().z * (1 + 1e-12));
        double best = HUGE_VAL;
        for (int k = 0; k < 3000; ++k) {
            Quat q{g(rng), g(rng), g(rng), g(rng)};
            const double l = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
            const Mat3 m = quatToMatrix({q.x / l, q.y / l, q.z / l, q.w / l});
            double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
            for (Vec3 p : pts)
                for (int c = 0; c < 3; ++c) {
                    const double d = dot(col(m, c), p);
                    lo[c] = std::min(lo[c], d);
                    hi[c] = std::max(hi[c], d);
                }
            best = std::min(best, (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]));
        }
        EXPECT_LE(v, best * 1.01) << "trial " << trial;
        expectContained(*b, pts);
    }
}

// The box search tries the hull faces in the order of a lower bound and stops early, and builds each face's
// projection from the hull's outline edges: it must still find a box at least as small as the best face-flush box
// found the slow way (every face; its normal, then the minimum-area rectangle over every edge of the 2-D hull of
// ALL vertices projected), on sets with far more than 48 hull faces (where the shortcut applies), including a
// rounded one where many faces give nearly the same box.
TEST(PrimitiveFit, BoxFaceSearchMatchesEveryFaceBruteForce) {
    std::mt19937 rng(5);
    std::normal_distribution<double> g(0, 1);
    for (int trial = 0; trial < 4; ++trial) {
        std::vector<Vec3> pts;
        const Mat3 r = quatToMatrix(axisAngle({1, -2, 0.5}, 0.4 + trial));
        for (int i = 0; i < 400; ++i) {
            Vec3 d{g(rng), g(rng), g(rng)};
            if (trial % 2 == 0) d = unit(d);  // on an ellipsoid: every point a hull vertex
            pts.push_back(Vec3{3, -7, 11} + apply(r, {d.x * (1 + trial), d.y * 0.6, d.z * 0.3}));
        }
        auto hull = buildFullHull(pts);
        ASSERT_TRUE(hull.ok());
        ASSERT_GT(hull->faces.size(), 48u);
        double best = HUGE_VAL;
        for (const Plane& f : hull->planes) {
            const Vec3 n = f.normal;
            const Vec3 a = unit(std::fabs(n.x) < 0.9 ? cross(n, {1, 0, 0}) : cross(n, {0, 1, 0})), b = cross(n, a);
            std::vector<std::array<double, 2>> q;
            double nlo = HUGE_VAL, nhi = -HUGE_VAL;
            for (Vec3 v : hull->vertices) {
                q.push_back({dot(v, a), dot(v, b)});
                nlo = std::min(nlo, dot(v, n)), nhi = std::max(nhi, dot(v, n));
            }
            std::sort(q.begin(), q.end());
            std::vector<std::array<double, 2>> h;
            auto turn = [](auto& o, auto& x, auto& y) {
                return (x[0] - o[0]) * (y[1] - o[1]) - (x[1] - o[1]) * (y[0] - o[0]);
            };
            for (int pass = 0; pass < 2; ++pass) {
                const size_t start = h.size();
                for (size_t i = 0; i < q.size(); ++i) {
                    const auto& p = pass == 0 ? q[i] : q[q.size() - 1 - i];
                    while (h.size() >= start + 2 && turn(h[h.size() - 2], h.back(), p) <= 0)
                        h.pop_back();
                    h.push_back(p);
                }
                h.pop_back();
            }
            for (size_t i = 0; i < h.size(); ++i) {
                const auto& e0 = h[i];
                const auto& e1 = h[(i + 1) % h.size()];
                const double l = std::hypot(e1[0] - e0[0], e1[1] - e0[1]);
                if (l == 0) continue;
                const double dx = (e1[0] - e0[0]) / l, dy = (e1[1] - e0[1]) / l;
                double u0 = HUGE_VAL, u1 = -HUGE_VAL, v0 = HUGE_VAL, v1 = -HUGE_VAL;
                for (const auto& p : h) {
                    const double u = p[0] * dx + p[1] * dy, v = -p[0] * dy + p[1] * dx;
                    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
                }
                best = std::min(best, (u1 - u0) * (v1 - v0) * (nhi - nlo));
            }
        }
        PrimitiveFitOptions options;
        options.full_hull = &*hull;
        Result<BoxShape> box = fitBox(pts, options);
        ASSERT_TRUE(box.ok());
        EXPECT_LE(primitiveVolume(*box), best * (1 + 1e-9)) << "trial " << trial;
        expectContained(*box, pts);
    }
}

// ---- the minimal ball, brute force ---------------------------------------------------------------------------

bool circumBall(const std::vector<Vec3>& s, Vec3& c, double& r) {
    const Vec3 a = s[0];
    if (s.size() == 1) {
        c = a;
    } else if (s.size() == 2) {
        c = (a + s[1]) * 0.5;
    } else if (s.size() == 3) {
        const Vec3 u = s[1] - a, v = s[2] - a, w = cross(u, v);
        const double ww = dot(w, w);
        if (ww < 1e-20) return false;
        c = a + (cross(v, w) * dot(u, u) + cross(w, u) * dot(v, v)) / (2 * ww);
    } else {
        const Vec3 u = s[1] - a, v = s[2] - a, w = s[3] - a;
        const double det = dot(u, cross(v, w));
        if (std::fabs(det) < 1e-20) return false;
        c = a + (cross(v, w) * dot(u, u) + cross(w, u) * dot(v, v) + cross(u, v) * dot(w, w)) / (2 * det);
    }
    r = 0;
    for (Vec3 p : s)
        r = std::max(r, length(p - c));
    return true;
}

TEST(PrimitiveFit, SphereIsTheMinimalBall) {
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 20; ++trial) {
        std::vector<Vec3> pts;
        const Vec3 offset{500, -250, 125};
        for (int i = 0; i < 9; ++i)
            pts.push_back(offset + Vec3{u(rng) * 3, u(rng) * 2, u(rng)});
        // Smallest ball through a support set of 1-4 points that contains every point.
        double best = HUGE_VAL;
        const int n = static_cast<int>(pts.size());
        for (int mask = 1; mask < (1 << n); ++mask) {
            if (__builtin_popcount(mask) > 4) continue;
            std::vector<Vec3> s;
            for (int i = 0; i < n; ++i)
                if (mask >> i & 1) s.push_back(pts[i]);
            Vec3 c;
            double r;
            if (!circumBall(s, c, r) || r >= best) continue;
            bool all = true;
            for (Vec3 p : pts)
                all = all && length(p - c) <= r * (1 + 1e-12);
            if (all) best = r;
        }
        Result<SphereShape> s = fitSphere(pts);
        ASSERT_TRUE(s.ok());
        EXPECT_LE(s->radius, best * (1 + 1e-12)) << "trial " << trial;
        EXPECT_GE(s->radius, best * (1 - 1e-12)) << "trial " << trial;  // contains all: cannot be smaller
        expectContained(*s, pts);
    }
}

// ---- determinism ---------------------------------------------------------------------------------------------

template <typename T>
bool sameBytes(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}

TEST(PrimitiveFit, Deterministic) {
    std::mt19937 rng(5);
    std::normal_distribution<double> g(0, 1);
    std::vector<Vec3> pts;
    for (int i = 0; i < 300; ++i)
        pts.push_back({40 + g(rng) * 3, g(rng), 7 + g(rng) * 0.5});
    const std::vector<Vec3> copy = pts;
    auto a1 = fitSphere(pts), a2 = fitSphere(copy);
    auto b1 = fitBox(pts), b2 = fitBox(copy);
    auto c1 = fitCapsule(pts), c2 = fitCapsule(copy);
    auto t1 = fitTaperedCapsule(pts), t2 = fitTaperedCapsule(copy);
    ASSERT_TRUE(a1.ok() && a2.ok() && b1.ok() && b2.ok() && c1.ok() && c2.ok() && t1.ok() && t2.ok());
    EXPECT_TRUE(sameBytes(*a1, *a2));
    EXPECT_TRUE(sameBytes(*b1, *b2));
    EXPECT_TRUE(sameBytes(*c1, *c2));
    EXPECT_TRUE(sameBytes(*t1, *t2));
}

// The capsule's circle starts from the support of the previous axis evaluation (state kept per thread): a fit must
// not depend on the fits run before it on the same thread (cook fits bodies in any order over any thread count).
TEST(PrimitiveFit, IndependentOfEarlierFitsOnTheThread) {
    // `a`: rings of 24 points on exact circles about the y axis, so supports tie to rounding and the one found
    // depends on where the circle search starts; `b`: the same points in reverse order, so the supports an earlier
    // fit of `b` leaves behind name other points of `a`. (Seen failing when a fit did not reset that state.)
    const std::vector<Vec3> a = sampleTapered(10, 4, 4);
    const std::vector<Vec3> b(a.rbegin(), a.rend());
    auto c1 = fitCapsule(a);
    auto t1 = fitTaperedCapsule(a);
    ASSERT_TRUE(fitCapsule(b).ok() && fitTaperedCapsule(b).ok());
    auto c2 = fitCapsule(a);
    auto t2 = fitTaperedCapsule(a);
    ASSERT_TRUE(c1.ok() && c2.ok() && t1.ok() && t2.ok());
    EXPECT_TRUE(sameBytes(*c1, *c2));
    EXPECT_TRUE(sameBytes(*t1, *t2));
}

// ---- degenerate inputs ----------------------------------------------------------------------------------------

TEST(PrimitiveFit, ErrorsForEmptyAndNonFinite) {
    std::vector<Vec3> none;
    for (PrimitiveType type :
         {PrimitiveType::Sphere, PrimitiveType::Box, PrimitiveType::Capsule, PrimitiveType::TaperedCapsule}) {
        Result<Primitive> e = fitPrimitive(type, none);
        ASSERT_FALSE(e.ok());
        EXPECT_EQ(e.error().code, "too-few-points");
        EXPECT_EQ(e.error().kind, ErrorKind::Processing);
        std::vector<Vec3> bad{{0, 0, 0}, {1, NAN, 0}};
        Result<Primitive> f = fitPrimitive(type, bad);
        ASSERT_FALSE(f.ok());
        EXPECT_EQ(f.error().code, "non-finite");
    }
}

TEST(PrimitiveFit, OnePoint) {
    const std::vector<Vec3> pts{{3, -4, 1000}, {3, -4, 1000}};
    const double tol = primitiveContainmentTolerance(pts) + 1e-12;
    Result<SphereShape> s = fitSphere(pts);
    ASSERT_TRUE(s.ok());
    EXPECT_LE(s->radius, tol);
    EXPECT_LT(length(s->center - pts[0]), tol);
    Result<BoxShape> b = fitBox(pts);
    ASSERT_TRUE(b.ok());
    EXPECT_LE(std::max({b->half_extents.x, b->half_extents.y, b->half_extents.z}), tol);
    Result<CapsuleShape> c = fitCapsule(pts);
    ASSERT_TRUE(c.ok());
    EXPECT_LE(c->radius, tol);
    EXPECT_LE(c->half_height, tol);
    Result<TaperedCapsuleShape> t = fitTaperedCapsule(pts);
    ASSERT_TRUE(t.ok());
    EXPECT_LE(std::max(t->radius_top, t->radius_bottom), tol);
    for (const Primitive& p : {Primitive{*s}, Primitive{*b}, Primitive{*c}, Primitive{*t}})
        expectContained(p, pts);
}

TEST(PrimitiveFit, CollinearPoints) {
    // Two points, then five on the same line: radius 0 (to rounding) along the line.
    const Vec3 a{10, 20, 30}, d = unit({1, 2, -2});
    for (int n : {2, 5}) {
        std::vector<Vec3> pts;
        for (int i = 0; i < n; ++i)
            pts.push_back(a + d * (8.0 * i / (n - 1)));
        const double tol = 1e-9;
        Result<SphereShape> s = fitSphere(pts);
        ASSERT_TRUE(s.ok());
        EXPECT_NEAR(s->radius, 4, tol);
        EXPECT_LT(length(s->center - (a + d * 4)), tol);
        Result<CapsuleShape> c = fitCapsule(pts);
        ASSERT_TRUE(c.ok());
        EXPECT_LE(c->radius, tol);
        EXPECT_NEAR(c->half_height, 4, tol);
        EXPECT_GT(absDot(col(quatToMatrix(c->rotation), 1), d), 1 - 1e-12);
        Result<BoxShape> b = fitBox(pts);
        ASSERT_TRUE(b.ok());
        std::vector<double> h{b->half_extents.x, b->half_extents.y, b->half_extents.z};
        std::sort(h.begin(), h.end());
        EXPECT_LE(h[1], tol);
        EXPECT_NEAR(h[2], 4, tol);
        Result<TaperedCapsuleShape> t = fitTaperedCapsule(pts);
        ASSERT_TRUE(t.ok());
        EXPECT_LE(primitiveVolume(*t), 1e-6);
        for (const Primitive& p : {Primitive{*s}, Primitive{*b}, Primitive{*c}, Primitive{*t}})
            expectContained(p, pts);
    }
}

TEST(PrimitiveFit, CoplanarPoints) {
    // A 6 x 2 rectangle grid in a tilted plane: the box is that rectangle with zero thickness.
    const Placement pl;
    std::vector<Vec3> local;
    for (int i = 0; i <= 6; ++i)
        for (int j = 0; j <= 4; ++j)
            local.push_back({3.0 * (i / 3.0 - 1), 0, 1.0 * (j / 2.0 - 1)});
    const Mat3 r = quatToMatrix(pl.rotation);
    std::vector<Vec3> pts;
    for (Vec3 q : local)
        pts.push_back(pl.center + apply(r, q));
    Result<BoxShape> b = fitBox(pts);
    ASSERT_TRUE(b.ok());
    std::vector<double> h{b->half_extents.x, b->half_extents.y, b->half_extents.z};
    std::sort(h.begin(), h.end());
    EXPECT_LE(h[0], 1e-9);
    EXPECT_NEAR(h[1], 1, 1e-8);  // 1e-9 of the size: the rotation search stops at 1e-10 rad steps
    EXPECT_NEAR(h[2], 3, 1e-8);
    Result<SphereShape> s = fitSphere(pts);
    ASSERT_TRUE(s.ok());
    EXPECT_NEAR(s->radius, std::sqrt(10.0), 1e-9);
    for (PrimitiveType type :
         {PrimitiveType::Sphere, PrimitiveType::Box, PrimitiveType::Capsule, PrimitiveType::TaperedCapsule}) {
        Result<Primitive> p = fitPrimitive(type, pts);
        ASSERT_TRUE(p.ok());
        expectContained(*p, pts);
    }
}

// ---- signed distance and volume -----------------------------------------------------------------------------

TEST(PrimitiveFit, SignedDistanceAndVolumeClosedForms) {
    const Placement pl;
    const Mat3 r = quatToMatrix(pl.rotation);
    const Vec3 y = col(r, 1), x = col(r, 0);
    const CapsuleShape c{pl.center, pl.rotation, 3, 2};
    EXPECT_NEAR(primitiveSignedDistance(c, pl.center + y * 6), 1, 1e-12);
    EXPECT_NEAR(primitiveSignedDistance(c, pl.center + x * 5 + y * 2), 3, 1e-12);
    EXPECT_NEAR(primitiveSignedDistance(c, pl.center), -2, 1e-12);
    EXPECT_NEAR(primitiveVolume(c), kPi * 4 * 6 + 4.0 / 3 * kPi * 8, 1e-12);
    // Equal radii: the tapered capsule is the capsule.
    const TaperedCapsuleShape t{pl.center, pl.rotation, 3, 2, 2};
    EXPECT_NEAR(primitiveVolume(t), primitiveVolume(c), 1e-12);
    EXPECT_NEAR(primitiveSignedDistance(t, pl.center + x * 5 + y * 2), 3, 1e-12);
    // One ball holding the other: the big ball.
    const TaperedCapsuleShape ball{pl.center, pl.rotation, 1, 0.5, 5};
    EXPECT_NEAR(primitiveVolume(ball), 4.0 / 3 * kPi * 125, 1e-9);
    EXPECT_NEAR(primitiveSignedDistance(ball, pl.center - y * 7), 1, 1e-12);
    // A cone-like taper: the tip ball of radius 0 at the top, 1 unit above the tip is 1 outside.
    const TaperedCapsuleShape cone{pl.center, pl.rotation, 2, 0, 1};
    EXPECT_NEAR(primitiveSignedDistance(cone, pl.center + y * 3), 1, 1e-12);
    const BoxShape b{pl.center, pl.rotation, {1, 2, 3}};
    EXPECT_NEAR(primitiveSignedDistance(b, pl.center + x * 4), 3, 1e-12);
    EXPECT_NEAR(primitiveSignedDistance(b, pl.center), -1, 1e-12);
    EXPECT_NEAR(primitiveVolume(b), 48, 1e-12);
}

TEST(PrimitiveFit, QuaternionRoundTrip) {
    for (const Quat q :
         {Quat{}, axisAngle({1, 0, 0}, 3.1), axisAngle({0.2, 0.9, -0.3}, 2.0), axisAngle({0, 0, 1}, kPi)}) {
        const Quat back = matrixToQuat(quatToMatrix(q));
        const double s = q.w < 0 ? -1 : 1;
        EXPECT_NEAR(back.x, s * q.x, 1e-14);
        EXPECT_NEAR(back.y, s * q.y, 1e-14);
        EXPECT_NEAR(back.z, s * q.z, 1e-14);
        EXPECT_NEAR(back.w, s * q.w, 1e-14);
        EXPECT_GE(back.w, 0);
    }
}

}  // namespace
}  // namespace proxycook
