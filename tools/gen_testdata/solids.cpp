#include "solids.h"

namespace proxycook::gen {

namespace {

// A polynomial in s on [0, 1], coefficients by ascending power.
using Poly = std::vector<double>;

Poly multiplyPoly(const Poly& a, const Poly& b) {
    Poly r(a.size() + b.size() - 1, 0.0);
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (std::size_t j = 0; j < b.size(); ++j)
            r[i + j] += a[i] * b[j];
    }
    return r;
}

double integrateUnit(const Poly& p) {  // ∫_0^1 p(s) ds, exact term by term
    double sum = 0;
    for (std::size_t k = 0; k < p.size(); ++k)
        sum += p[k] / static_cast<double>(k + 1);
    return sum;
}

// Moments of a solid given its centroid, volume and central second moments ∫(r-c)_i (r-c)_j dV.
Moments momentsFromCentral(double volume, Vec3 c, const Mat3& central) {
    Moments m;
    m.volume = volume;
    m.first = c * volume;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            m.second.rows[i][j] = central.rows[i][j] + volume * c[i] * c[j];
    }
    return m;
}

}  // namespace

Moments addMoments(const Moments& a, const Moments& b) {
    Moments r;
    r.volume = a.volume + b.volume;
    r.first = a.first + b.first;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            r.second.rows[i][j] = a.second.rows[i][j] + b.second.rows[i][j];
    }
    return r;
}

Moments boxMoments(Vec3 min, Vec3 max) {
    const Vec3 s = max - min;
    const double volume = s.x * s.y * s.z;
    Mat3 central;
    for (int i = 0; i < 3; ++i)
        central.rows[i][i] = volume * s[i] * s[i] / 12.0;
    return momentsFromCentral(volume, (min + max) * 0.5, central);
}

Moments rightPrismMoments(double x0, double y0, double a, double b, double z0, double t) {
    const double volume = a * b * t / 2.0;
    Mat3 central;
    central.rows[0][0] = volume * a * a / 18.0;
    central.rows[1][1] = volume * b * b / 18.0;
    central.rows[2][2] = volume * t * t / 12.0;
    central.rows[0][1] = central.rows[1][0] = -volume * a * b / 36.0;
    return momentsFromCentral(volume, {x0 + a / 3.0, y0 + b / 3.0, z0 + t / 2.0}, central);
}

Moments prismatoidMoments(double x0, double x1, double hy0, double hz0, double hy1, double hz1) {
    // x = x0 + L·s, dx = L·ds; hy(s) = hy0 + (hy1 - hy0)·s, hz likewise.
    const double length = x1 - x0;
    const Poly x{x0, length}, hy{hy0, hy1 - hy0}, hz{hz0, hz1 - hz0};
    const Poly area = multiplyPoly(Poly{4.0}, multiplyPoly(hy, hz));
    const Poly hy3 = multiplyPoly(hy, multiplyPoly(hy, hy)), hz3 = multiplyPoly(hz, multiplyPoly(hz, hz));
    Moments m;
    m.volume = length * integrateUnit(area);
    m.first = {length * integrateUnit(multiplyPoly(x, area)), 0.0, 0.0};
    m.second.rows[0][0] = length * integrateUnit(multiplyPoly(multiplyPoly(x, x), area));
    m.second.rows[1][1] = length * integrateUnit(multiplyPoly(Poly{4.0 / 3.0}, multiplyPoly(hy3, hz)));
    m.second.rows[2][2] = length * integrateUnit(multiplyPoly(Poly{4.0 / 3.0}, multiplyPoly(hy, hz3)));
    return m;  // the cross-section is symmetric in y and in z: ∫y, ∫z and every product integral vanish
}

MassExpectation massFromMoments(const Moments& moments, double density) {
    MassExpectation e;
    e.volume = moments.volume;
    e.mass = density * moments.volume;
    const Vec3 c = moments.first / moments.volume;
    e.center_of_mass = c;
    Mat3 central;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            central.rows[i][j] = moments.second.rows[i][j] - moments.volume * c[i] * c[j];
    }
    const double trace = central.rows[0][0] + central.rows[1][1] + central.rows[2][2];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            const double value = density * ((i == j ? trace : 0.0) - central.rows[i][j]);
            e.inertia.rows[i][j] = value == 0.0 ? 0.0 : value;  // no -0 in the expectation files
        }
    }
    return e;
}

std::vector<Vec3> boxCorners(Vec3 min, Vec3 max) {
    std::vector<Vec3> corners;
    for (int k = 0; k < 8; ++k) {
        corners.push_back({(k & 1) ? max.x : min.x, (k & 2) ? max.y : min.y, (k & 4) ? max.z : min.z});
    }
    return corners;
}

std::vector<std::array<int, 3>> boxTriangles() {
    // Quads -x, +x, -y, +y, -z, +z, each counter-clockwise seen from outside, split along their first diagonal.
    static constexpr int kQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                         {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    std::vector<std::array<int, 3>> triangles;
    for (const auto& q : kQuads) {
        triangles.push_back({q[0], q[1], q[2]});
        triangles.push_back({q[0], q[2], q[3]});
    }
    return triangles;
}

std::vector<Vec3> rightPrismCorners(double x0, double y0, double a, double b, double z0, double t) {
    return {{x0, y0, z0},     {x0 + a, y0, z0},     {x0, y0 + b, z0},
            {x0, y0, z0 + t}, {x0 + a, y0, z0 + t}, {x0, y0 + b, z0 + t}};
}

std::vector<std::array<int, 3>> rightPrismTriangles() {
    // Caps -z (0 2 1) and +z (3 4 5); quads y = y0 (0 1 4 3), x = x0 (0 3 5 2), hypotenuse (1 2 5 4).
    return {{0, 2, 1}, {3, 4, 5}, {0, 1, 4}, {0, 4, 3}, {0, 3, 5}, {0, 5, 2}, {1, 2, 5}, {1, 5, 4}};
}

}  // namespace proxycook::gen
