// Analytic primitive mass properties against closed forms, against each other (capsule closed form = tapered
// capsule integration with equal radii), and against the tetrahedral summation (computeMeshMass /
// computeHullMass) of finely tessellated copies of the same shapes: the difference is bounded by the tessellation
// and shrinks as it refines.
#include "mass/shape_mass.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "hull/hull.h"

namespace proxycook {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 col(const Mat3& r, int c) { return {r.rows[0][c], r.rows[1][c], r.rows[2][c]}; }
Vec3 applyRotation(const Mat3& r, Vec3 v) { return col(r, 0) * v.x + col(r, 1) * v.y + col(r, 2) * v.z; }
Quat axisAngle(Vec3 axis, double angle) {
    const Vec3 a = axis / length(axis) * std::sin(angle / 2);
    return {a.x, a.y, a.z, std::cos(angle / 2)};
}
double maxAbs(const Mat3& a) {
    double m = 0;
    for (const auto& row : a.rows)
        for (double x : row)
            m = std::max(m, std::fabs(x));
    return m;
}
double maxDiff(const Mat3& a, const Mat3& b) {
    double m = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            m = std::max(m, std::fabs(a.rows[i][j] - b.rows[i][j]));
    return m;
}

const Vec3 kFar{1250.5, -730.25, 415.0};
const Quat kRot = axisAngle({0.4, 0.7, -0.6}, 1.1);

// A closed mesh of a solid of revolution about local Y: the profile (y, rho) runs from the bottom pole to the top
// pole; `segments` vertices per ring. Placed at (center, rotation). Oriented outward (checked by the sign of the
// volume it encloses).
struct SampledMesh {
    std::vector<Vec3> vertices;
    std::vector<uint32_t> triangles;
};

SampledMesh revolve(const std::vector<std::array<double, 2>>& profile, int segments, Vec3 center, Quat rotation) {
    const Mat3 r = quatToMatrix(rotation);
    SampledMesh m;
    const int rings = static_cast<int>(profile.size()) - 2;
    m.vertices.push_back(center + applyRotation(r, {0, profile.front()[0], 0}));
    for (int k = 1; k <= rings; ++k)
        for (int j = 0; j < segments; ++j) {
            const double a = 2 * kPi * j / segments;
            m.vertices.push_back(
                center + applyRotation(r, {profile[k][1] * std::cos(a), profile[k][0], profile[k][1] * std::sin(a)}));
        }
    m.vertices.push_back(center + applyRotation(r, {0, profile.back()[0], 0}));
    const uint32_t top = static_cast<uint32_t>(m.vertices.size() - 1);
    auto ring = [&](int k, int j) { return static_cast<uint32_t>(1 + (k - 1) * segments + (j % segments)); };
    for (int j = 0; j < segments; ++j) {
        m.triangles.insert(m.triangles.end(), {0, ring(1, j), ring(1, j + 1)});
        for (int k = 1; k < rings; ++k) {
            m.triangles.insert(m.triangles.end(), {ring(k, j), ring(k + 1, j), ring(k + 1, j + 1)});
            m.triangles.insert(m.triangles.end(), {ring(k, j), ring(k + 1, j + 1), ring(k, j + 1)});
        }
        m.triangles.insert(m.triangles.end(), {top, ring(rings, j + 1), ring(rings, j)});
    }
    // Orientation: flip every triangle if the signed volume is negative.
    double vol = 0;
    for (size_t t = 0; t < m.triangles.size(); t += 3) {
        const Vec3 a = m.vertices[m.triangles[t]] - center, b = m.vertices[m.triangles[t + 1]] - center,
                   c = m.vertices[m.triangles[t + 2]] - center;
        vol += dot(a, cross(b, c));
    }
    if (vol < 0)
        for (size_t t = 0; t < m.triangles.size(); t += 3)
            std::swap(m.triangles[t + 1], m.triangles[t + 2]);
    return m;
}

// Profile of the tapered capsule (bottom ball r1 at -h, top ball r2 at +h), `n` samples per cap arc.
std::vector<std::array<double, 2>> taperedProfile(double h, double r1, double r2, int n) {
    const double s = (r1 - r2) / (2 * h);
    const double phi1 = std::acos(-s), phi2 = std::acos(s);  // polar angles of the tangent circles
    std::vector<std::array<double, 2>> p;
    for (int i = 0; i <= n; ++i) {  // bottom cap: from the pole (angle 0 from -Y) to the tangent circle
        const double a = phi1 * i / n;
        p.push_back({-h - r1 * std::cos(a), r1 * std::sin(a)});
    }
    for (int i = n; i >= 0; --i) {  // top cap: from the tangent circle to the pole
        const double a = phi2 * i / n;
        p.push_back({h + r2 * std::cos(a), r2 * std::sin(a)});
    }
    return p;
}

MassProperties shapeMass(const Primitive& s, double density = 1) {
    Result<MassProperties> m = computeShapeMass(s, density);
    EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().message());
    return m.ok() ? *m : MassProperties{};
}

TEST(ShapeMass, SphereClosedForm) {
    const MassProperties m = shapeMass(SphereShape{kFar, 2.5}, 3);
    const double v = 4.0 / 3 * kPi * 2.5 * 2.5 * 2.5;
    EXPECT_NEAR(m.volume, v, 1e-12 * v);
    EXPECT_NEAR(m.mass, 3 * v, 1e-12 * v);
    EXPECT_EQ(m.center_of_mass, kFar);
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(m.inertia.rows[i][i], 0.4 * 3 * v * 6.25, 1e-12 * v);
        EXPECT_NEAR(m.principal_moments[i], 0.4 * 3 * v * 6.25, 1e-12 * v);
    }
}

TEST(ShapeMass, BoxMatchesHullSummation) {
    const BoxShape b{kFar, kRot, {1.5, 0.75, 3}};
    const Mat3 r = quatToMatrix(kRot);
    std::vector<Vec3> corners;
    for (int i = 0; i < 8; ++i)
        corners.push_back(kFar +
                          applyRotation(r, {(i & 1 ? 1 : -1) * 1.5, (i & 2 ? 1 : -1) * 0.75, (i & 4 ? 1 : -1) * 3.0}));
    Result<ConvexHull> hull = buildFullHull(corners);
    ASSERT_TRUE(hull.ok());
    Result<MassProperties> ref = computeHullMass(*hull, 2);
    ASSERT_TRUE(ref.ok());
    const MassProperties m = shapeMass(b, 2);
    EXPECT_NEAR(m.volume, 8 * 1.5 * 0.75 * 3, 1e-12 * 27);
    EXPECT_NEAR(m.volume, ref->volume, 1e-9 * m.volume);
    EXPECT_LT(length(m.center_of_mass - ref->center_of_mass), 1e-9);
    EXPECT_LT(maxDiff(m.inertia, ref->inertia), 1e-9 * maxAbs(m.inertia));
    // Local frame: the textbook diagonal m/3 (b^2 + c^2) with half extents.
    Result<MassProperties> loc = computeShapeMassLocal(b, 2);
    ASSERT_TRUE(loc.ok());
    const double mass = 2 * 27;
    EXPECT_NEAR(loc->inertia.rows[0][0], mass / 3 * (0.75 * 0.75 + 9), 1e-12 * mass);
    EXPECT_NEAR(loc->inertia.rows[1][1], mass / 3 * (1.5 * 1.5 + 9), 1e-12 * mass);
    EXPECT_NEAR(loc->inertia.rows[2][2], mass / 3 * (1.5 * 1.5 + 0.75 * 0.75), 1e-12 * mass);
}

TEST(ShapeMass, CapsuleClosedFormEqualsTaperedIntegration) {
    for (double h : {0.25, 1.0, 4.0})
        for (double r : {0.5, 1.0, 2.0}) {
            const MassProperties c = shapeMass(CapsuleShape{kFar, kRot, h, r});
            const MassProperties t = shapeMass(TaperedCapsuleShape{kFar, kRot, h, r, r});
            EXPECT_NEAR(c.volume, kPi * r * r * 2 * h + 4.0 / 3 * kPi * r * r * r, 1e-12 * c.volume);
            EXPECT_NEAR(t.volume, c.volume, 1e-12 * c.volume);
            EXPECT_LT(length(t.center_of_mass - c.center_of_mass), 1e-9);
            EXPECT_LT(maxDiff(t.inertia, c.inertia), 1e-12 * maxAbs(c.inertia)) << "h " << h << " r " << r;
        }
}

TEST(ShapeMass, TaperedVolumeAgreesWithTheFitsClosedForm) {
    // primitiveVolume (cap + cap + frustum closed form) against the quadrature, including a cone tip (r = 0).
    for (auto [h, rb, rt] : {std::array<double, 3>{2, 1, 0.5}, {1, 0.2, 1.5}, {3, 1, 0}, {0.5, 0.9, 0.8}}) {
        const TaperedCapsuleShape t{kFar, kRot, h, rt, rb};
        const MassProperties m = shapeMass(t);
        EXPECT_NEAR(m.volume, primitiveVolume(t), 1e-12 * m.volume);
    }
}

// The error of an inscribed tessellation falls as 1/N^2: finer meshes get closer, and the finest is close.
void expectTessellationConverges(const Primitive& shape, double h, double r1, double r2) {
    const MassProperties exact = shapeMass(shape, 1.5);
    const Vec3 center = std::visit([](const auto& s) { return s.center; }, shape);
    double previous = HUGE_VAL;
    for (int n : {16, 64, 256}) {
        const SampledMesh mesh = revolve(taperedProfile(h, r1, r2, n / 2), n, center, kRot);
        Result<MassProperties> ref = computeMeshMass(mesh.vertices, mesh.triangles, 1.5);
        ASSERT_TRUE(ref.ok()) << ref.error().message();
        const double ev = std::fabs(ref->volume - exact.volume) / exact.volume;
        const double ec = length(ref->center_of_mass - exact.center_of_mass) / (2 * h + r1 + r2);
        const double ei = maxDiff(ref->inertia, exact.inertia) / maxAbs(exact.inertia);
        const double err = std::max({ev, ec, ei});
        EXPECT_LT(err, previous / 8) << "n " << n;  // 1/N^2: x16 per step, allow x8
        previous = err;
        if (n == 256) {
            EXPECT_LT(err,
                      5e-4);  // inscribed polygon: area error (2 pi / N)^2 / 6 ~ 1e-4; inertia ~ rho^4: x2, + profile
        }
    }
}

TEST(ShapeMass, TaperedCapsuleMatchesTessellation) {
    // Rotated, far from the origin; both taper directions.
    expectTessellationConverges(TaperedCapsuleShape{kFar, kRot, 1.5, 0.4, 1.0}, 1.5, 1.0, 0.4);
    expectTessellationConverges(TaperedCapsuleShape{kFar, kRot, 0.8, 1.2, 0.3}, 0.8, 0.3, 1.2);
}

TEST(ShapeMass, CapsuleMatchesTessellation) {
    expectTessellationConverges(CapsuleShape{kFar, kRot, 2.0, 0.7}, 2.0, 0.7, 0.7);
}

TEST(ShapeMass, TaperedCentreOfMassLeansToTheBiggerBall) {
    const MassProperties m = *computeShapeMassLocal(TaperedCapsuleShape{{}, {}, 1, 0.5, 1.0}, 1);
    EXPECT_LT(m.center_of_mass.y, 0);  // bottom bigger
    EXPECT_EQ(m.center_of_mass.x, 0);
    EXPECT_EQ(m.center_of_mass.z, 0);
    // One ball holding the other: that ball, centred on it.
    const MassProperties b = *computeShapeMassLocal(TaperedCapsuleShape{{}, {}, 0.5, 0.25, 2.0}, 1);
    EXPECT_NEAR(b.volume, 4.0 / 3 * kPi * 8, 1e-12);
    EXPECT_EQ(b.center_of_mass.y, -0.5);
}

TEST(ShapeMass, PrincipalFrameReproducesInertia) {
    for (const Primitive& s : {Primitive{BoxShape{kFar, kRot, {1, 2, 0.5}}}, Primitive{CapsuleShape{kFar, kRot, 2, 1}},
                               Primitive{TaperedCapsuleShape{kFar, kRot, 1, 0.2, 0.9}}}) {
        const MassProperties m = shapeMass(s);
        EXPECT_LE(m.principal_moments.x, m.principal_moments.y);
        EXPECT_LE(m.principal_moments.y, m.principal_moments.z);
        const Mat3 p = quatToMatrix(m.principal_orientation);
        Mat3 back;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                for (int k = 0; k < 3; ++k)
                    back.rows[i][j] += p.rows[i][k] * m.principal_moments[k] * p.rows[j][k];
        EXPECT_LT(maxDiff(back, m.inertia), 1e-12 * maxAbs(m.inertia));
        EXPECT_GE(m.principal_orientation.w, 0);
    }
}

TEST(ShapeMass, Errors) {
    Result<MassProperties> d = computeShapeMass(SphereShape{{}, 1}, 0);
    ASSERT_FALSE(d.ok());
    EXPECT_EQ(d.error().code, "bad-density");
    EXPECT_EQ(d.error().kind, ErrorKind::Usage);
    Result<MassProperties> n = computeShapeMass(CapsuleShape{{}, {}, 1, -1}, 1);
    ASSERT_FALSE(n.ok());
    EXPECT_EQ(n.error().code, "degenerate-mass");
    Result<MassProperties> z = computeShapeMass(BoxShape{{}, {}, {1, 0, 1}}, 1);
    ASSERT_FALSE(z.ok());
    EXPECT_EQ(z.error().code, "degenerate-mass");
    Result<MassProperties> nan = computeShapeMass(TaperedCapsuleShape{{}, {}, NAN, 1, 1}, 1);
    ASSERT_FALSE(nan.ok());
    EXPECT_EQ(nan.error().code, "degenerate-mass");
}

}  // namespace
}  // namespace proxycook
