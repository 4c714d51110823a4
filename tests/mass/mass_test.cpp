// Mass properties against closed forms: boxes, a tetrahedron, prisms, rotated and far-translated bodies.
#include "mass/mass.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace proxycook {
namespace {

// Mat3 helpers for the tests (row-major).
Mat3 mul(const Mat3& a, const Mat3& b) {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
                r.rows[i][j] += a.rows[i][k] * b.rows[k][j];
    return r;
}
Mat3 transpose(const Mat3& a) {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r.rows[i][j] = a.rows[j][i];
    return r;
}
Mat3 diag(Vec3 d) {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        r.rows[i][i] = d[i];
    return r;
}
Mat3 quatToMat(Quat q) {
    const Mat4 m = composeTrs({}, q, {1, 1, 1});
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r.rows[i][j] = m.at(i, j);
    return r;
}
Vec3 apply(const Mat3& a, Vec3 v) {
    return {dot({a.rows[0][0], a.rows[0][1], a.rows[0][2]}, v), dot({a.rows[1][0], a.rows[1][1], a.rows[1][2]}, v),
            dot({a.rows[2][0], a.rows[2][1], a.rows[2][2]}, v)};
}
Vec3 column(const Mat3& a, int c) { return {a.rows[0][c], a.rows[1][c], a.rows[2][c]}; }
double det(const Mat3& a) { return dot(column(a, 0), cross(column(a, 1), column(a, 2))); }

void expectMatNear(const Mat3& a, const Mat3& b, double tol) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            EXPECT_NEAR(a.rows[i][j], b.rows[i][j], tol) << "entry " << i << "," << j;
}
void expectVecNear(Vec3 a, Vec3 b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

// Fills in planes from the (planar, CCW) faces: Newell normal, d from the face centroid.
void fillPlanes(ConvexHull& hull) {
    hull.planes.clear();
    for (const auto& face : hull.faces) {
        Vec3 n, c;
        for (size_t k = 0; k < face.size(); ++k) {
            const Vec3 a = hull.vertices[static_cast<size_t>(face[k])];
            const Vec3 b = hull.vertices[static_cast<size_t>(face[(k + 1) % face.size()])];
            n += cross(a, b);
            c += a;
        }
        n = n / length(n);
        c = c / static_cast<double>(face.size());
        hull.planes.push_back({n, -dot(n, c)});
    }
}

// Box [-a/2, a/2] x [-b/2, b/2] x [-c/2, c/2], rotated by `rotation` then moved to `center`.
ConvexHull makeBox(double a, double b, double c, Vec3 center = {}, Mat3 rotation = Mat3::identity()) {
    ConvexHull hull;
    for (int i = 0; i < 8; ++i) {
        const Vec3 local{(i & 1 ? 0.5 : -0.5) * a, (i & 2 ? 0.5 : -0.5) * b, (i & 4 ? 0.5 : -0.5) * c};
        hull.vertices.push_back(apply(rotation, local) + center);
    }
    // Vertex i has x bit 1, y bit 2, z bit 4. Each quad counter-clockwise seen from outside.
    hull.faces = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    fillPlanes(hull);
    return hull;
}

// The box's quads split along the diagonal the hull fan does not use, so the mesh path is checked independently.
std::vector<uint32_t> boxTriangles() {
    const std::vector<std::vector<uint32_t>> quads = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                                      {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    std::vector<uint32_t> triangles;
    for (const auto& q : quads) {
        triangles.insert(triangles.end(), {q[1], q[2], q[3], q[1], q[3], q[0]});
    }
    return triangles;
}

ConvexHull makeUnitTetrahedron(Vec3 offset = {}) {
    ConvexHull hull;
    hull.vertices = {offset, offset + Vec3{1, 0, 0}, offset + Vec3{0, 1, 0}, offset + Vec3{0, 0, 1}};
    hull.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    fillPlanes(hull);
    return hull;
}

Mat3 rotationFromQuat(double x, double y, double z, double w) {
    const double n = std::sqrt(x * x + y * y + z * z + w * w);
    return quatToMat({x / n, y / n, z / n, w / n});
}

void expectProperFrame(const MassProperties& mass, double tol) {
    const Quat q = mass.principal_orientation;
    EXPECT_NEAR(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, 1e-14);
    EXPECT_GE(q.w, 0.0);
    const Mat3 r = quatToMat(q);
    EXPECT_NEAR(det(r), 1.0, 1e-13);
    expectMatNear(mul(transpose(r), r), Mat3::identity(), 1e-13);
    // R diag(moments) Rᵀ reproduces the tensor.
    expectMatNear(mul(mul(r, diag(mass.principal_moments)), transpose(r)), mass.inertia, tol);
    EXPECT_LE(mass.principal_moments.x, mass.principal_moments.y);
    EXPECT_LE(mass.principal_moments.y, mass.principal_moments.z);
}

TEST(MassTest, UnitCube) {
    const ConvexHull cube = makeBox(1, 1, 1, {0.5, 0.5, 0.5});
    auto mass = computeHullMass(cube, 1.0);
    ASSERT_TRUE(mass.ok()) << mass.error().message();
    EXPECT_NEAR(mass->volume, 1.0, 1e-15);
    EXPECT_NEAR(mass->mass, 1.0, 1e-15);
    expectVecNear(mass->center_of_mass, {0.5, 0.5, 0.5}, 1e-15);
    expectMatNear(mass->inertia, diag({1.0 / 6, 1.0 / 6, 1.0 / 6}), 1e-15);
    expectVecNear(mass->principal_moments, {1.0 / 6, 1.0 / 6, 1.0 / 6}, 1e-15);
    // Repeated moments of an already diagonal tensor: exactly the identity.
    EXPECT_EQ(mass->principal_orientation, (Quat{0, 0, 0, 1}));
}

TEST(MassTest, BoxMatchesClosedFormForHullAndMesh) {
    const double a = 1.5, b = 2.0, c = 3.25, density = 1000;
    const ConvexHull box = makeBox(a, b, c, {-2, 7, 0.25});
    const double m = a * b * c * density;
    const Mat3 expected = diag({m / 12 * (b * b + c * c), m / 12 * (a * a + c * c), m / 12 * (a * a + b * b)});

    auto from_hull = computeHullMass(box, density);
    ASSERT_TRUE(from_hull.ok()) << from_hull.error().message();
    auto from_mesh = computeMeshMass(box.vertices, boxTriangles(), density);
    ASSERT_TRUE(from_mesh.ok()) << from_mesh.error().message();
    for (const MassProperties* mass : {&from_hull.value(), &from_mesh.value()}) {
        EXPECT_NEAR(mass->volume, a * b * c, 1e-13);
        EXPECT_NEAR(mass->mass, m, 1e-10);
        expectVecNear(mass->center_of_mass, {-2, 7, 0.25}, 1e-14);
        expectMatNear(mass->inertia, expected, 1e-9);
        // Moments ascending: z (a²+b²) < y (a²+c²) < x (b²+c²); the frame is a permutation of the axes.
        expectVecNear(mass->principal_moments, {expected.rows[2][2], expected.rows[1][1], expected.rows[0][0]}, 1e-9);
        const Mat3 r = quatToMat(mass->principal_orientation);
        EXPECT_NEAR(std::fabs(column(r, 0).z), 1.0, 1e-14);
        EXPECT_NEAR(std::fabs(column(r, 1).y), 1.0, 1e-14);
        EXPECT_NEAR(std::fabs(column(r, 2).x), 1.0, 1e-14);
        expectProperFrame(*mass, 1e-9);
    }
}

TEST(MassTest, UnitTetrahedron) {
    auto mass = computeHullMass(makeUnitTetrahedron(), 1.0);
    ASSERT_TRUE(mass.ok()) << mass.error().message();
    EXPECT_NEAR(mass->volume, 1.0 / 6, 1e-16);
    expectVecNear(mass->center_of_mass, {0.25, 0.25, 0.25}, 1e-16);
    // About the centroid: ∫x² = 1/60 − V/16 = 1/160, ∫xy = 1/120 − V/16 = −1/480, so Ixx = 2/160, Ixy = +1/480.
    const double d = 1.0 / 80, o = 1.0 / 480;
    expectMatNear(mass->inertia, Mat3{{{{d, o, o}, {o, d, o}, {o, o, d}}}}, 1e-17);
    // Eigenvalues d − o (twice) and d + 2o = 1/60 along (1, 1, 1).
    expectVecNear(mass->principal_moments, {1.0 / 96, 1.0 / 96, 1.0 / 60}, 1e-16);
    const Vec3 axis = column(quatToMat(mass->principal_orientation), 2);
    EXPECT_NEAR(std::fabs(dot(axis, Vec3{1, 1, 1} / std::sqrt(3.0))), 1.0, 1e-14);
    expectProperFrame(*mass, 1e-16);
}

TEST(MassTest, GeneralTetrahedronMatchesTonon) {
    // Tonon (2004), J. Math. Stat. 1(1): inertia of a tetrahedron about its centroid, density 1.
    const std::vector<Vec3> p = {{8.33220, -11.86875, 0.93355},
                                 {0.75523, 5.00000, 16.37072},
                                 {52.61236, 5.00000, -5.38580},
                                 {2.00000, 5.00000, 3.00000}};
    // Orientation so the triangles face outward: (1, 2, 3) must see vertex 0 below.
    std::vector<uint32_t> triangles = {1, 2, 3, 0, 3, 2, 0, 1, 3, 0, 2, 1};
    if (dot(p[1] - p[0], cross(p[2] - p[0], p[3] - p[0])) < 0) triangles = {1, 3, 2, 0, 2, 3, 0, 3, 1, 0, 1, 2};
    auto mass = computeMeshMass(p, triangles, 1.0);
    ASSERT_TRUE(mass.ok()) << mass.error().message();
    const double v = std::fabs(dot(p[1] - p[0], cross(p[2] - p[0], p[3] - p[0]))) / 6;
    EXPECT_NEAR(mass->volume, v, 1e-10 * v);
    const Vec3 centroid = (p[0] + p[1] + p[2] + p[3]) / 4;
    expectVecNear(mass->center_of_mass, centroid, 1e-12);
    // Tonon's closed forms with coordinates about the centroid (μ = 1, |det J| = 6V).
    std::vector<Vec3> q;
    for (const Vec3& x : p)
        q.push_back(x - centroid);
    auto sq = [&](int i) {
        return (q[0][i] * q[0][i] + q[1][i] * q[1][i] + q[2][i] * q[2][i] + q[3][i] * q[3][i] + q[0][i] * q[1][i] +
                q[0][i] * q[2][i] + q[0][i] * q[3][i] + q[1][i] * q[2][i] + q[1][i] * q[3][i] + q[2][i] * q[3][i]);
    };
    auto pr = [&](int i, int j) {
        double s = 0;
        for (int k = 0; k < 4; ++k) {
            for (int l = 0; l < 4; ++l)
                s += (k == l ? 2.0 : 1.0) * q[static_cast<size_t>(k)][i] * q[static_cast<size_t>(l)][j];
        }
        return s / 2;  // 2 Σ x_k y_k + Σ_{k≠l} x_k y_l, halved to match Tonon's a', b', c'
    };
    const double dj = 6 * v;
    const double a = dj * (sq(1) + sq(2)) / 60, b = dj * (sq(0) + sq(2)) / 60, c = dj * (sq(0) + sq(1)) / 60;
    const double a1 = dj * pr(1, 2) / 60, b1 = dj * pr(0, 2) / 60, c1 = dj * pr(0, 1) / 60;
    const Mat3 expected{{{{a, -c1, -b1}, {-c1, b, -a1}, {-b1, -a1, c}}}};
    expectMatNear(mass->inertia, expected, 1e-9 * a);
    // Tonon's published numbers for this example (its inputs are rounded to 5 decimals, hence 1e-7 relative).
    EXPECT_NEAR(mass->inertia.rows[0][0], 43520.33257, 1e-7 * 194711.0);
    EXPECT_NEAR(mass->inertia.rows[1][1], 194711.28938, 1e-7 * 194711.0);
    EXPECT_NEAR(mass->inertia.rows[2][2], 191168.76173, 1e-7 * 194711.0);
    EXPECT_NEAR(mass->inertia.rows[1][2], -4417.66150, 1e-7 * 194711.0);
    EXPECT_NEAR(mass->inertia.rows[0][2], 46343.16662, 1e-7 * 194711.0);
    EXPECT_NEAR(mass->inertia.rows[0][1], -11996.20119, 1e-7 * 194711.0);
    expectProperFrame(*mass, 1e-9);
}

TEST(MassTest, TriangularPrism) {
    const double h = 2.5;
    ConvexHull prism;
    prism.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, h}, {1, 0, h}, {0, 1, h}};
    prism.faces = {{0, 2, 1}, {3, 4, 5}, {0, 1, 4, 3}, {0, 3, 5, 2}, {1, 2, 5, 4}};
    fillPlanes(prism);
    auto mass = computeHullMass(prism, 1.0);
    ASSERT_TRUE(mass.ok()) << mass.error().message();
    EXPECT_NEAR(mass->volume, h / 2, 1e-15);
    expectVecNear(mass->center_of_mass, {1.0 / 3, 1.0 / 3, h / 2}, 1e-15);
    // Right triangle with unit legs about its centroid: ∫x² dA = ∫y² dA = 1/36, ∫xy dA = −1/72; along z the
    // extrusion adds A h³/12.
    const double cxx = h / 36, cxy = -h / 72, czz = 0.5 * h * h * h / 12;
    const Mat3 expected{{{{cxx + czz, -cxy, 0}, {-cxy, cxx + czz, 0}, {0, 0, 2 * cxx}}}};
    expectMatNear(mass->inertia, expected, 1e-14);
    expectProperFrame(*mass, 1e-14);
}

TEST(MassTest, OctagonalPrismWithPolygonFaces) {
    // Regular n-gon (circumradius R) extruded by h: faces with n vertices exercise the fan.
    const int n = 8;
    const double radius = 0.75, h = 0.4;
    ConvexHull prism;
    for (int z = 0; z < 2; ++z) {
        for (int k = 0; k < n; ++k) {
            const double t = 2 * std::numbers::pi * k / n;
            prism.vertices.push_back({radius * std::cos(t), radius * std::sin(t), z * h});
        }
    }
    std::vector<int> bottom, top;
    for (int k = 0; k < n; ++k) {
        bottom.push_back(n - 1 - k);
        top.push_back(n + k);
        prism.faces.push_back({k, (k + 1) % n, n + (k + 1) % n, n + k});
    }
    prism.faces.push_back(bottom);
    prism.faces.push_back(top);
    fillPlanes(prism);
    auto mass = computeHullMass(prism, 2.0);
    ASSERT_TRUE(mass.ok()) << mass.error().message();
    const double s = std::sin(2 * std::numbers::pi / n), c = std::cos(2 * std::numbers::pi / n);
    const double area = 0.5 * n * radius * radius * s;
    // Polar moment of a regular polygon: n R⁴ sin(2π/n) (2 + cos(2π/n)) / 12; half about each in-plane axis.
    const double polar = n * std::pow(radius, 4) * s * (2 + c) / 12;
    const double m = 2.0 * area * h;
    EXPECT_NEAR(mass->volume, area * h, 1e-15);
    expectVecNear(mass->center_of_mass, {0, 0, h / 2}, 1e-15);
    const double in_plane = 2.0 * h * polar / 2 + m * h * h / 12;
    expectMatNear(mass->inertia, diag({in_plane, in_plane, 2.0 * h * polar}), 1e-14);
}

TEST(MassTest, RotatedBoxRotatesInertia) {
    const double a = 1, b = 2, c = 3;
    const Mat3 rotation = rotationFromQuat(0.1, -0.7, 0.3, 0.6);
    const ConvexHull box = makeBox(a, b, c, {5, -3, 2}, rotation);
    auto mass = computeHullMass(box, 1.0);
    ASSERT_TRUE(mass.ok()) << mass.error().message();
    const double m = a * b * c;
    const Vec3 moments{m / 12 * (b * b + c * c), m / 12 * (a * a + c * c), m / 12 * (a * a + b * b)};  // 6.5 5 2.5
    EXPECT_NEAR(mass->volume, m, 1e-13);
    expectVecNear(mass->center_of_mass, {5, -3, 2}, 1e-14);
    expectMatNear(mass->inertia, mul(mul(rotation, diag(moments)), transpose(rotation)), 1e-13);
    expectVecNear(mass->principal_moments, {2.5, 5.0, 6.5}, 1e-13);
    // Principal axis k is the box axis of that moment, carried by the rotation: z, y, x.
    const Mat3 frame = quatToMat(mass->principal_orientation);
    EXPECT_NEAR(std::fabs(dot(column(frame, 0), column(rotation, 2))), 1.0, 1e-13);
    EXPECT_NEAR(std::fabs(dot(column(frame, 1), column(rotation, 1))), 1.0, 1e-13);
    EXPECT_NEAR(std::fabs(dot(column(frame, 2), column(rotation, 0))), 1.0, 1e-13);
    expectProperFrame(*mass, 1e-13);
}

TEST(MassTest, FarTranslationChangesOnlyTheCentre) {
    const ConvexHull near_body = makeUnitTetrahedron();
    auto reference = computeHullMass(near_body, 1.0);
    ASSERT_TRUE(reference.ok());
    for (double offset : {1e4, 1e7}) {
        const Vec3 shift{offset, -offset, 0.5 * offset};
        auto moved = computeHullMass(makeUnitTetrahedron(shift), 1.0);
        ASSERT_TRUE(moved.ok()) << moved.error().message();
        EXPECT_NEAR(moved->volume, reference->volume, 1e-12 * reference->volume) << offset;
        expectMatNear(moved->inertia, reference->inertia, 1e-12 * reference->inertia.rows[0][0]);
        // The centre moves by the shift, to the last bit the coordinates can hold.
        const double ulp = std::nextafter(offset, HUGE_VAL) - offset;
        expectVecNear(moved->center_of_mass, reference->center_of_mass + shift, ulp);
        expectVecNear(moved->principal_moments, reference->principal_moments, 1e-12 * reference->volume);
    }
    // A box far away: moments stay the closed form.
    auto box = computeHullMass(makeBox(1, 2, 3, {1e7, 1e7, -1e7}), 1.0);
    ASSERT_TRUE(box.ok());
    expectMatNear(box->inertia, diag({6.5, 5.0, 2.5}), 1e-12 * 6.5);
    expectVecNear(box->center_of_mass, {1e7, 1e7, -1e7}, 0.0);
}

TEST(MassTest, FinelyTessellatedBoxSumsAccurately) {
    // 6 faces × 2·N² triangles, far from the origin: compensated sums keep the closed form.
    const int n = 80;
    const Vec3 origin{3e5, -2e5, 1e5};
    std::vector<Vec3> vertices;
    std::vector<uint32_t> triangles;
    auto add_face = [&](Vec3 corner, Vec3 du, Vec3 dv) {  // du × dv points outward
        const uint32_t base = static_cast<uint32_t>(vertices.size());
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j)
                vertices.push_back(origin + corner + du * (static_cast<double>(i) / n) +
                                   dv * (static_cast<double>(j) / n));
        for (uint32_t i = 0; i < static_cast<uint32_t>(n); ++i) {
            for (uint32_t j = 0; j < static_cast<uint32_t>(n); ++j) {
                const uint32_t v00 = base + i * (n + 1) + j, v10 = v00 + (n + 1), v01 = v00 + 1, v11 = v10 + 1;
                triangles.insert(triangles.end(), {v00, v10, v11, v00, v11, v01});
            }
        }
    };
    const double a = 2, b = 1, c = 0.5;
    add_face({0, 0, 0}, {0, b, 0}, {a, 0, 0});  // z = 0, normal −z
    add_face({0, 0, c}, {a, 0, 0}, {0, b, 0});  // z = c, normal +z
    add_face({0, 0, 0}, {a, 0, 0}, {0, 0, c});  // y = 0, normal −y
    add_face({0, b, 0}, {0, 0, c}, {a, 0, 0});  // y = b, normal +y
    add_face({0, 0, 0}, {0, 0, c}, {0, b, 0});  // x = 0, normal −x
    add_face({a, 0, 0}, {0, b, 0}, {0, 0, c});  // x = a, normal +x
    auto mass = computeMeshMass(vertices, triangles, 1.0);
    ASSERT_TRUE(mass.ok()) << mass.error().message();
    const double m = a * b * c;
    EXPECT_NEAR(mass->volume, m, 1e-13);
    expectVecNear(mass->center_of_mass, origin + Vec3{a / 2, b / 2, c / 2}, 1e-10);
    expectMatNear(mass->inertia, diag({m / 12 * (b * b + c * c), m / 12 * (a * a + c * c), m / 12 * (a * a + b * b)}),
                  1e-13);
}

// computeMeshMass runs its sums two to a SIMD register and its bounding box without fmin/fmax; the results must be
// bit for bit those of the scalar definition in mass.h: the box by Aabb::add, r its centre, and per triangle ten
// Neumaier sums in triangle order. Written out here term by term, on bumpy spheres (one far from the origin, one
// with coordinates and a box bound exactly zero, where the box takes its careful path).
TEST(MassTest, SumsAreBitForBitTheScalarDefinition) {
    struct Neumaier {
        double sum = 0, compensation = 0;
        void add(double x) {
            const double t = sum + x;
            compensation += std::fabs(sum) >= std::fabs(x) ? (sum - t) + x : (x - t) + sum;
            sum = t;
        }
        double value() const { return sum + compensation; }
    };
    auto bits = [](double v) { return std::bit_cast<uint64_t>(v); };
    std::mt19937_64 random(99);
    std::uniform_real_distribution<double> bump(0.8, 1.2);
    const Vec3 centres[] = {{1234.5, -987.25, 55.125}, {0, 0, 0}};
    for (const Vec3& centre : centres) {
        const int nu = 40, nv = 23;
        std::vector<Vec3> vertices;
        std::vector<uint32_t> triangles;
        vertices.push_back(centre + Vec3{0, 0, 1});  // poles
        vertices.push_back(centre + Vec3{0, 0, -1});
        for (int j = 1; j < nv; ++j)
            for (int i = 0; i < nu; ++i) {
                const double theta = std::numbers::pi * j / nv, phi = 2 * std::numbers::pi * i / nu;
                const double radius = centre == Vec3{} && i % 10 == 0 ? 1.0 : bump(random);
                Vec3 p{radius * std::sin(theta) * std::cos(phi), radius * std::sin(theta) * std::sin(phi),
                       radius * std::cos(theta)};
                if (centre == Vec3{} && i % 10 == 0) p.y = 0;  // exact zeros, and the box's y bounds stay ±1-ish
                vertices.push_back(centre + p);
            }
        auto ring = [&](int j, int i) { return static_cast<uint32_t>(2 + (j - 1) * nu + (i % nu)); };
        for (int i = 0; i < nu; ++i) {
            triangles.insert(triangles.end(), {0, ring(1, i), ring(1, i + 1)});
            triangles.insert(triangles.end(), {1, ring(nv - 1, i + 1), ring(nv - 1, i)});
            for (int j = 1; j + 1 < nv; ++j)
                triangles.insert(triangles.end(), {ring(j, i), ring(j + 1, i), ring(j + 1, i + 1), ring(j, i),
                                                   ring(j + 1, i + 1), ring(j, i + 1)});
        }
        if (centre == Vec3{}) {
            vertices.push_back({0, 0, 0});  // unused, inside: the box's bounds include it
            // Shift x so the smallest is exactly 0: a zero bound, where the box is computed the careful way.
            double low = vertices[0].x;
            for (const Vec3& p : vertices)
                low = std::min(low, p.x);
            for (Vec3& p : vertices)
                p.x -= low;
        }
        const double density = 7.5;
        auto mass = computeMeshMass(vertices, triangles, density);
        ASSERT_TRUE(mass.ok()) << mass.error().message();

        Aabb box;
        for (const Vec3& p : vertices)
            box.add(p);
        const Vec3 r = box.center();
        Neumaier volume, first[3], second[6];
        const int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
        for (size_t t = 0; t < triangles.size(); t += 3) {
            const Vec3 u = vertices[triangles[t]] - r, v = vertices[triangles[t + 1]] - r,
                       w = vertices[triangles[t + 2]] - r;
            const double d = dot(u, cross(v, w));
            volume.add(d / 6.0);
            const Vec3 sum = u + v + w;
            for (int i = 0; i < 3; ++i)
                first[i].add(d * sum[i] / 24.0);
            for (int k = 0; k < 6; ++k) {
                const int i = pairs[k][0], j = pairs[k][1];
                second[k].add(d * (sum[i] * sum[j] + u[i] * u[j] + v[i] * v[j] + w[i] * w[j]) / 120.0);
            }
        }
        const double vol = volume.value();
        const Vec3 d{first[0].value() / vol, first[1].value() / vol, first[2].value() / vol};
        const double cxx = second[0].value() - vol * d.x * d.x, cyy = second[1].value() - vol * d.y * d.y,
                     czz = second[2].value() - vol * d.z * d.z, cxy = second[3].value() - vol * d.x * d.y,
                     cxz = second[4].value() - vol * d.x * d.z, cyz = second[5].value() - vol * d.y * d.z;
        const double want[3][3] = {{density * (cyy + czz), -density * cxy, -density * cxz},
                                   {-density * cxy, density * (cxx + czz), -density * cyz},
                                   {-density * cxz, -density * cyz, density * (cxx + cyy)}};
        EXPECT_EQ(bits(mass->volume), bits(vol));
        for (int a = 0; a < 3; ++a)
            EXPECT_EQ(bits(mass->center_of_mass[a]), bits((r + d)[a])) << "axis " << a;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                EXPECT_EQ(bits(mass->inertia.rows[i][j]), bits(want[i][j])) << "entry " << i << "," << j;
        EXPECT_GT(vol, 3.0);  // a bumpy unit sphere (4.19 smooth): the comparison is on a real body
    }
}

TEST(MassTest, InvertedWindingIsAnError) {
    ConvexHull box = makeBox(1, 2, 3);
    for (auto& face : box.faces)
        std::reverse(face.begin(), face.end());
    auto mass = computeHullMass(box, 1.0);
    ASSERT_FALSE(mass.ok());
    EXPECT_EQ(mass.error().kind, ErrorKind::Processing);
    EXPECT_EQ(mass.error().code, "degenerate-mass");

    std::vector<uint32_t> triangles = boxTriangles();
    for (size_t t = 0; t < triangles.size(); t += 3)
        std::swap(triangles[t + 1], triangles[t + 2]);
    auto mesh = computeMeshMass(makeBox(1, 2, 3).vertices, triangles, 1.0);
    ASSERT_FALSE(mesh.ok());
    EXPECT_EQ(mesh.error().code, "degenerate-mass");
}

TEST(MassTest, DegenerateAndInvalidInputs) {
    // Flat: every vertex on z = 0, faces both ways -> zero volume.
    const std::vector<Vec3> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    auto zero = computeMeshMass(flat, std::vector<uint32_t>{0, 1, 2, 0, 2, 1}, 1.0);
    ASSERT_FALSE(zero.ok());
    EXPECT_EQ(zero.error().code, "degenerate-mass");

    auto empty = computeMeshMass(flat, std::vector<uint32_t>{}, 1.0);
    ASSERT_FALSE(empty.ok());
    EXPECT_EQ(empty.error().code, "degenerate-mass");

    ConvexHull nan_box = makeBox(1, 1, 1);
    nan_box.vertices[3].y = std::nan("");
    auto nan_mass = computeHullMass(nan_box, 1.0);
    ASSERT_FALSE(nan_mass.ok());
    EXPECT_EQ(nan_mass.error().code, "degenerate-mass");

    ConvexHull bad_index = makeBox(1, 1, 1);
    bad_index.faces[2][1] = 8;
    auto out_of_range = computeHullMass(bad_index, 1.0);
    ASSERT_FALSE(out_of_range.ok());
    EXPECT_EQ(out_of_range.error().kind, ErrorKind::InvalidInput);
    EXPECT_EQ(out_of_range.error().code, "bad-index");

    auto bad_count = computeMeshMass(flat, std::vector<uint32_t>{0, 1}, 1.0);
    ASSERT_FALSE(bad_count.ok());
    EXPECT_EQ(bad_count.error().code, "bad-index");

    auto bad_density = computeHullMass(makeBox(1, 1, 1), -1.0);
    ASSERT_FALSE(bad_density.ok());
    EXPECT_EQ(bad_density.error().kind, ErrorKind::Usage);
}

TEST(MassTest, DiagonalTensorGivesAxisPermutation) {
    Vec3 moments;
    Quat q;
    diagonalizeInertia(diag({1, 2, 3}), moments, q);
    EXPECT_EQ(moments, (Vec3{1, 2, 3}));
    EXPECT_EQ(q, (Quat{0, 0, 0, 1}));

    diagonalizeInertia(diag({3, 1, 2}), moments, q);
    EXPECT_EQ(moments, (Vec3{1, 2, 3}));
    const Mat3 r = quatToMat(q);
    // Axis of moment 1 is y, of 2 is z, of 3 is x: a proper rotation (cyclic permutation), no flip needed.
    expectVecNear(column(r, 0), {0, 1, 0}, 1e-15);
    expectVecNear(column(r, 1), {0, 0, 1}, 1e-15);
    expectVecNear(column(r, 2), {1, 0, 0}, 1e-15);

    // An odd permutation needs the third axis flipped to stay right-handed.
    diagonalizeInertia(diag({2, 1, 3}), moments, q);
    EXPECT_EQ(moments, (Vec3{1, 2, 3}));
    const Mat3 odd = quatToMat(q);
    expectVecNear(column(odd, 0), {0, 1, 0}, 1e-15);
    expectVecNear(column(odd, 1), {1, 0, 0}, 1e-15);
    expectVecNear(column(odd, 2), {0, 0, -1}, 1e-15);
}

TEST(MassTest, PrincipalFrameIsRightHandedUnitAndDeterministic) {
    std::mt19937 rng(0x1ee7c0de);
    std::uniform_real_distribution<double> size(0.1, 5.0), component(-1.0, 1.0);
    for (int trial = 0; trial < 200; ++trial) {
        const Mat3 rotation = rotationFromQuat(component(rng), component(rng), component(rng), component(rng));
        // Every tenth body has two equal sides: a repeated moment of a non-diagonal tensor.
        const double a = size(rng), b = trial % 10 == 0 ? a : size(rng), c = size(rng);
        const ConvexHull box =
            makeBox(a, b, c, {component(rng) * 10, component(rng) * 10, component(rng) * 10}, rotation);
        auto mass = computeHullMass(box, 1.0);
        ASSERT_TRUE(mass.ok()) << mass.error().message();
        const double scale = mass->principal_moments.z;
        expectProperFrame(*mass, 1e-12 * scale);
        Vec3 moments_again;
        Quat q_again;
        diagonalizeInertia(mass->inertia, moments_again, q_again);
        EXPECT_EQ(moments_again, mass->principal_moments);
        EXPECT_EQ(q_again, mass->principal_orientation);
        // Triangle inequality of principal moments of a real body.
        EXPECT_LE(mass->principal_moments.z, mass->principal_moments.x + mass->principal_moments.y + 1e-12 * scale);
    }
}

TEST(MassTest, ScaleMassScalesMassAndInertiaOnly) {
    auto mass = computeHullMass(makeBox(1, 2, 3, {1, 1, 1}), 10.0);
    ASSERT_TRUE(mass.ok());
    MassProperties scaled = *mass;
    scaleMass(scaled, 0.5);
    EXPECT_EQ(scaled.volume, mass->volume);
    EXPECT_EQ(scaled.mass, mass->mass * 0.5);
    EXPECT_EQ(scaled.center_of_mass, mass->center_of_mass);
    EXPECT_EQ(scaled.principal_orientation, mass->principal_orientation);
    EXPECT_EQ(scaled.principal_moments, mass->principal_moments * 0.5);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            EXPECT_EQ(scaled.inertia.rows[i][j], mass->inertia.rows[i][j] * 0.5);
}

// --- metric frames: joint-local units -> metres -----------------------------------------------------------------

Mat4 linearToMat4(const Mat3& l) {
    Mat4 m;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            m.at(r, c) = l.rows[r][c];
    m.at(0, 3) = 7;  // translation never matters
    return m;
}

// A Mixamo-style uniform 0.01 under a rotation: stretch exactly 0.01·I, a 2 m × 1 m × 0.5 m box (200 × 100 × 50
// units) weighs density × 1 m³ and has the closed-form inertia m(b² + c²)/12 in metres, while volume and centre stay
// in joint-local units.
TEST(MetricMass, UniformScaleGivesKilogramsAndKgM2) {
    const Mat3 r = rotationFromQuat(0.3, -0.2, 0.5, 0.8);
    Mat3 l = r;
    for (auto& row : l.rows)
        for (double& v : row)
            v *= 0.01;
    auto frame = computeMetricFrame(linearToMat4(l));
    ASSERT_TRUE(frame.ok()) << frame.error().message();
    EXPECT_TRUE(frame->uniform);
    EXPECT_FALSE(frame->mirrored);
    EXPECT_NEAR(frame->metres_per_unit, 0.01, 1e-17);
    EXPECT_EQ(frame->stretch.rows[0][1], 0.0);
    EXPECT_EQ(frame->stretch.rows[0][0], frame->metres_per_unit);

    const ConvexHull box = makeBox(200, 100, 50, {10, 20, 30});
    auto m = computeHullMassMetric(box, 1000, frame->stretch);
    ASSERT_TRUE(m.ok()) << m.error().message();
    EXPECT_NEAR(m->volume, 1e6, 1e-6);
    EXPECT_NEAR(m->volume_m3, 1.0, 1e-12);
    EXPECT_NEAR(m->mass, 1000.0, 1e-9);
    expectVecNear(m->center_of_mass, {10, 20, 30}, 1e-9);
    const double mass = 1000;
    expectVecNear({m->inertia.rows[0][0], m->inertia.rows[1][1], m->inertia.rows[2][2]},
                  {mass * (1 + 0.25) / 12, mass * (4 + 0.25) / 12, mass * (4 + 1) / 12}, 1e-9);
    expectProperFrame(*m, 1e-9);
}

// Non-uniform scale along the joint's axes: the box maps exactly to a box of the scaled sides.
TEST(MetricMass, NonUniformAndShearedScaleAreExact) {
    const Mat3 s = diag({2, 0.5, 3});
    auto frame = computeMetricFrame(linearToMat4(s));
    ASSERT_TRUE(frame.ok());
    EXPECT_FALSE(frame->uniform);
    EXPECT_NEAR(frame->metres_per_unit, std::cbrt(3.0), 1e-15);
    expectMatNear(frame->stretch, s, 1e-14);
    const ConvexHull box = makeBox(1, 2, 1);
    auto m = computeHullMassMetric(box, 10, frame->stretch);
    ASSERT_TRUE(m.ok());
    // Mapped box: 2 × 1 × 3 m.
    EXPECT_NEAR(m->volume_m3, 6, 1e-12);
    EXPECT_NEAR(m->volume, 2, 1e-12);
    EXPECT_NEAR(m->mass, 60, 1e-10);
    expectVecNear({m->inertia.rows[0][0], m->inertia.rows[1][1], m->inertia.rows[2][2]},
                  {60 * (1 + 9) / 12.0, 60 * (4 + 9) / 12.0, 60 * (4 + 1) / 12.0}, 1e-9);

    // A sheared L = Q·P (Q a rotation): the stretch comes back as P, and the mass as the P-mapped hull's, which has
    // volume det(P) × the local volume whatever the shear.
    const Mat3 p{{{{1.5, 0.4, 0.1}, {0.4, 0.8, -0.2}, {0.1, -0.2, 1.1}}}};
    const Mat3 q = rotationFromQuat(-0.1, 0.7, 0.2, 0.6);
    auto sheared = computeMetricFrame(linearToMat4(mul(q, p)));
    ASSERT_TRUE(sheared.ok());
    expectMatNear(sheared->stretch, p, 1e-13);
    auto ms = computeHullMassMetric(makeUnitTetrahedron(), 1000, sheared->stretch);
    ASSERT_TRUE(ms.ok());
    EXPECT_NEAR(ms->volume_m3, det(p) / 6, 1e-13);
    EXPECT_NEAR(ms->mass, 1000 * det(p) / 6, 1e-10);
    // The tetrahedron's vertices mapped by P, computed as a plain hull, give the same tensor.
    ConvexHull mapped = makeUnitTetrahedron();
    for (Vec3& v : mapped.vertices)
        v = apply(p, v);
    fillPlanes(mapped);
    auto direct = computeHullMass(mapped, 1000);
    ASSERT_TRUE(direct.ok());
    expectMatNear(ms->inertia, direct->inertia, 1e-10);
    expectVecNear(ms->center_of_mass, {0.25, 0.25, 0.25}, 1e-15);  // joint-local
}

// A mirrored joint (negative scale) has the stretch of its mirror image: positive mass, the same inertia.
TEST(MetricMass, MirroredScaleIsHandled) {
    auto plain = computeMetricFrame(linearToMat4(diag({0.01, 0.01, 0.01})));
    auto mirrored = computeMetricFrame(linearToMat4(diag({-0.01, 0.01, 0.01})));
    ASSERT_TRUE(plain.ok() && mirrored.ok());
    EXPECT_TRUE(mirrored->mirrored);
    EXPECT_TRUE(mirrored->uniform);
    EXPECT_EQ(mirrored->stretch, plain->stretch);
    auto m = computeHullMassMetric(makeBox(100, 50, 20, {3, 0, 0}), 1000, mirrored->stretch);
    ASSERT_TRUE(m.ok());
    EXPECT_NEAR(m->mass, 1000 * 1.0 * 0.5 * 0.2, 1e-9);  // 1 m × 0.5 m × 0.2 m
}

// Zero or collapsed scale and non-finite transforms are refused with their own code, never cooked to mass 0.
TEST(MetricMass, SingularTransformsAreRefused) {
    for (const Mat3& l :
         {diag({0, 1, 1}), diag({1e-200, 1e-200, 1e-200}), diag({1, 1, 1e-14}), diag({std::nan(""), 1, 1})}) {
        auto frame = computeMetricFrame(linearToMat4(l));
        ASSERT_FALSE(frame.ok());
        EXPECT_EQ(frame.error().code, "singular-joint-transform");
    }
    // The identity is exact: unscaled rigs keep exactly their numbers.
    auto identity = computeMetricFrame(Mat4{});
    ASSERT_TRUE(identity.ok());
    EXPECT_EQ(identity->stretch, Mat3::identity());
    EXPECT_EQ(identity->metres_per_unit, 1.0);
    auto a = computeHullMass(makeUnitTetrahedron({1, 2, 3}), 1000);
    auto b = computeHullMassMetric(makeUnitTetrahedron({1, 2, 3}), 1000, identity->stretch);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->mass, b->mass);
    EXPECT_EQ(a->inertia, b->inertia);
}

}  // namespace
}  // namespace proxycook
