// Analytic mass properties of the primitives. See shape_mass.h.
#include "mass/shape_mass.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

namespace proxycook {
namespace {

constexpr double kPi = std::numbers::pi;

// Local-frame result: volume, centre of mass (local), diagonal inertia per unit density about that centre.
struct LocalMass {
    double volume = 0;
    Vec3 com;
    Vec3 inertia;  // diagonal (local axes), per unit density
};

LocalMass sphereMass(double r) {
    const double v = 4.0 / 3.0 * kPi * r * r * r;
    const double i = 0.4 * v * r * r;
    return {v, {}, {i, i, i}};
}

LocalMass boxMass(Vec3 h) {
    const double v = 8 * h.x * h.y * h.z;
    return {v, {}, {v / 3 * (h.y * h.y + h.z * h.z), v / 3 * (h.x * h.x + h.z * h.z), v / 3 * (h.x * h.x + h.y * h.y)}};
}

// Capsule along local Y: a cylinder of radius r and length H = 2h, and two hemispheres (together one ball).
//   cylinder: V_c = pi r^2 H, I_yy = V_c r^2 / 2, I_xx = V_c (H^2 / 12 + r^2 / 4);
//   each hemisphere: V_h = 2/3 pi r^3, I_yy = 2/5 V_h r^2; about the axis through its flat face's centre
//   I_face = 2/5 V_h r^2, its centre of mass 3r/8 beyond the face, so about the capsule centre (the face at
//   distance h) I_xx = I_face - V_h (3r/8)^2 + V_h (h + 3r/8)^2 = V_h (2/5 r^2 + h^2 + 3 h r / 4).
LocalMass capsuleMass(double h, double r) {
    const double vc = kPi * r * r * 2 * h, vh = 2.0 / 3.0 * kPi * r * r * r;
    const double iyy = vc * r * r / 2 + 2 * 0.4 * vh * r * r;
    const double ixx = vc * (4 * h * h / 12 + r * r / 4) + 2 * vh * (0.4 * r * r + h * h + 0.75 * h * r);
    return {vc + 2 * vh, {}, {ixx, iyy, ixx}};
}

// Tapered capsule: the convex hull of the ball B1 (centre y1 = -h, radius r1 = radius_bottom) and the ball B2
// (y2 = +h, r2 = radius_top).
//
// Derivation. If |r1 - r2| >= 2h one ball holds the other and the hull is that ball. Otherwise the side is a cone
// tangent to both balls; in a meridian plane its outward unit normal is (radial cos a, axial sin a) with
// sin a = s = (r1 - r2) / (2h) (the side leans toward the smaller ball), so it touches ball i on the circle at
// height y_i + r_i s, of radius r_i c with c = sqrt(1 - s^2). The solid is then, along y, three pieces whose
// squared section radius rho^2(y) is a polynomial of degree 2:
//   bottom cap   y in [y1 - r1, y1 + r1 s]:        rho^2 = r1^2 - (y - y1)^2
//   frustum      y in [y1 + r1 s, y2 + r2 s]:      rho   = r1 c + (r2 c - r1 c) (y - ya) / (yb - ya) (linear)
//   top cap      y in [y2 + r2 s, y2 + r2]:        rho^2 = r2^2 - (y - y2)^2
// (the frustum's length is 2h c^2 > 0). Slicing into disks of radius rho at height y (mass per unit density):
//   V    = int pi rho^2 dy
//   M_y  = int pi rho^2 y dy                      -> centre of mass (0, M_y / V, 0)
//   I_yy = int pi rho^4 / 2 dy                    (a disk's polar moment)
//   I_xx = int (pi rho^4 / 4 + pi rho^2 y^2) dy   (a disk's diameter moment, shifted to the origin), = I_zz
// then I_xx about the centre of mass = I_xx - V (M_y / V)^2. Every integrand is a polynomial of degree <= 4 in y,
// so 4-point Gauss-Legendre quadrature on each piece (exact up to degree 7) gives the integrals exactly, up to
// rounding; a capsule (r1 = r2, s = 0) comes out as capsuleMass.
LocalMass taperedMass(double h, double r1, double r2) {
    if (std::fabs(r1 - r2) >= 2 * h) {
        LocalMass m = sphereMass(std::max(r1, r2));
        m.com = {0, r1 >= r2 ? -h : h, 0};
        return m;
    }
    const double y1 = -h, y2 = h;
    const double s = (r1 - r2) / (2 * h), c = std::sqrt(1 - s * s);
    const double ya = y1 + r1 * s, yb = y2 + r2 * s;
    struct Piece {
        double a, b;
        int kind;  // 0 bottom cap, 1 frustum, 2 top cap
    };
    const std::array<Piece, 3> pieces{Piece{y1 - r1, ya, 0}, Piece{ya, yb, 1}, Piece{yb, y2 + r2, 2}};
    auto rho2 = [&](int kind, double y) {
        if (kind == 0) return std::max(r1 * r1 - (y - y1) * (y - y1), 0.0);
        if (kind == 2) return std::max(r2 * r2 - (y - y2) * (y - y2), 0.0);
        const double rho = r1 * c + (r2 * c - r1 * c) * (y - ya) / (yb - ya);
        return rho * rho;
    };
    // 4-point Gauss-Legendre nodes and weights on [-1, 1].
    const double n0 = std::sqrt(3.0 / 7 - 2.0 / 7 * std::sqrt(6.0 / 5)),
                 n1 = std::sqrt(3.0 / 7 + 2.0 / 7 * std::sqrt(6.0 / 5));
    const double w0 = (18 + std::sqrt(30.0)) / 36, w1 = (18 - std::sqrt(30.0)) / 36;
    const std::array<double, 4> nodes{-n1, -n0, n0, n1}, weights{w1, w0, w0, w1};
    double v = 0, my = 0, iyy = 0, ixx = 0;
    for (const Piece& p : pieces) {
        const double half = 0.5 * (p.b - p.a), mid = 0.5 * (p.a + p.b);
        if (half <= 0) continue;
        for (int k = 0; k < 4; ++k) {
            const double y = mid + half * nodes[k], w = weights[k] * half;
            const double q = rho2(p.kind, y);
            v += w * kPi * q;
            my += w * kPi * q * y;
            iyy += w * kPi * q * q / 2;
            ixx += w * (kPi * q * q / 4 + kPi * q * y * y);
        }
    }
    const double yc = my / v;
    ixx -= v * yc * yc;
    return {v, {0, yc, 0}, {ixx, iyy, ixx}};
}

Vec3 column(const Mat3& r, int c) { return {r.rows[0][c], r.rows[1][c], r.rows[2][c]}; }

bool finiteNonNegative(double x) { return std::isfinite(x) && x >= 0; }

Result<MassProperties> finish(const LocalMass& lm, double density, Vec3 center, Quat rotation, bool local) {
    if (!(std::isfinite(lm.volume) && lm.volume > 0))
        return makeError(ErrorKind::Processing, "", "", "primitive volume is not positive and finite",
                         "degenerate-mass");
    const Mat3 r = local ? Mat3::identity() : quatToMatrix(rotation);
    MassProperties m;
    m.volume = lm.volume;
    m.mass = lm.volume * density;
    const Vec3 com_local = lm.com;
    m.center_of_mass =
        local ? com_local
              : center + column(r, 0) * com_local.x + column(r, 1) * com_local.y + column(r, 2) * com_local.z;
    const Vec3 d = lm.inertia * density;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double sum = 0;
            for (int k = 0; k < 3; ++k)
                sum += r.rows[i][k] * d[k] * r.rows[j][k];
            m.inertia.rows[i][j] = sum;
        }
    for (int i = 0; i < 3; ++i)  // exactly symmetric
        for (int j = i + 1; j < 3; ++j)
            m.inertia.rows[j][i] = m.inertia.rows[i][j];
    // Principal frame from the local axes: moments ascending, ties keep x, y, z order; right-handed.
    std::array<int, 3> order{0, 1, 2};
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return d[a] < d[b]; });
    const Vec3 a0 = column(r, order[0]), a1 = column(r, order[1]);
    const Vec3 a2 = cross(a0, a1);
    Mat3 axes;
    for (int i = 0; i < 3; ++i) {
        axes.rows[i][0] = a0[i];
        axes.rows[i][1] = a1[i];
        axes.rows[i][2] = a2[i];
    }
    m.principal_moments = {d[order[0]], d[order[1]], d[order[2]]};
    m.principal_orientation = matrixToQuat(axes);
    return m;
}

Result<LocalMass> localMass(const Primitive& shape) {
    auto bad = [] {
        return makeError(ErrorKind::Processing, "", "", "primitive size is negative or not finite", "degenerate-mass");
    };
    switch (shape.index()) {
        case 0: {
            const auto& s = std::get<SphereShape>(shape);
            if (!finiteNonNegative(s.radius)) return bad();
            return sphereMass(s.radius);
        }
        case 1: {
            const auto& b = std::get<BoxShape>(shape);
            if (!finiteNonNegative(b.half_extents.x) || !finiteNonNegative(b.half_extents.y) ||
                !finiteNonNegative(b.half_extents.z))
                return bad();
            return boxMass(b.half_extents);
        }
        case 2: {
            const auto& c = std::get<CapsuleShape>(shape);
            if (!finiteNonNegative(c.half_height) || !finiteNonNegative(c.radius)) return bad();
            return capsuleMass(c.half_height, c.radius);
        }
        default: {
            const auto& t = std::get<TaperedCapsuleShape>(shape);
            if (!finiteNonNegative(t.half_height) || !finiteNonNegative(t.radius_top) ||
                !finiteNonNegative(t.radius_bottom))
                return bad();
            return taperedMass(t.half_height, t.radius_bottom, t.radius_top);
        }
    }
}

Status checkDensity(double density) {
    if (!(std::isfinite(density) && density > 0))
        return makeError(ErrorKind::Usage, "", "", "density must be positive and finite", "bad-density");
    return Ok{};
}

Vec3 shapeCenter(const Primitive& s) {
    return std::visit([](const auto& x) { return x.center; }, s);
}
Quat shapeRotation(const Primitive& s) {
    return std::visit(
        [](const auto& x) -> Quat {
            if constexpr (requires { x.rotation; })
                return x.rotation;
            else
                return Quat{};
        },
        s);
}

}  // namespace

Result<MassProperties> computeShapeMass(const Primitive& shape, double density) {
    if (Status d = checkDensity(density); !d) return d.error();
    Result<LocalMass> lm = localMass(shape);
    if (!lm) return lm.error();
    return finish(*lm, density, shapeCenter(shape), shapeRotation(shape), false);
}

Result<MassProperties> computeShapeMassLocal(const Primitive& shape, double density) {
    if (Status d = checkDensity(density); !d) return d.error();
    Result<LocalMass> lm = localMass(shape);
    if (!lm) return lm.error();
    return finish(*lm, density, {}, {}, true);
}

bool shapeKeepsTypeInMetres(const MetricFrame& metric) {
    const double m = metric.metres_per_unit;
    if (!(m > 0 && std::isfinite(m))) return false;
    for (size_t r = 0; r < 3; ++r)
        for (size_t c = 0; c < 3; ++c)
            if (!(std::fabs(metric.stretch.rows[r][c] - (r == c ? m : 0.0)) <= kShapeUniformTolerance * m))
                return false;
    return true;
}

Result<MassProperties> computeShapeMassMetric(const Primitive& shape, double density, const MetricFrame& metric) {
    if (!shapeKeepsTypeInMetres(metric))
        return makeError(ErrorKind::Processing, {}, {},
                         "the metric frame stretches non-uniformly: the primitive would not keep its type in metres",
                         "non-uniform-metric");
    const double m = metric.metres_per_unit;
    auto mass = computeShapeMass(shape, density * m * m * m);
    if (!mass) return mass.error();
    mass->volume_m3 = mass->volume * m * m * m;
    for (auto& row : mass->inertia.rows)
        for (double& v : row)
            v *= m * m;
    mass->principal_moments = mass->principal_moments * (m * m);
    return mass;
}

}  // namespace proxycook
