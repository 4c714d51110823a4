// Test fixture: the hull tests' standard point clouds, by name. Seven clouds of n points each (fixed seed):
//   "cube"             uniform in [-1, 1]^3
//   "ball"             uniform in the unit ball
//   "sphere"           on the unit sphere (every point extreme)
//   "gaussian"         anisotropic normal (sigmas 1, 0.5, 2)
//   "near-coplanar"    uniform in [-1, 1]^2 x [-t, t], t = the caller's slab half-thickness
//   "duplicates"       n / 4 uniform points, each four times
//   "far-from-origin"  the ball moved to (1e4, -1e4, 1e4)
// Callers pick a cloud by name (cloudNamed), never by position.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/geometry.h"
#include "hull/hull.h"

namespace proxycook::test {

struct NamedCloud {
    std::string name;
    std::vector<Vec3> points;
};

inline std::vector<NamedCloud> makeNamedClouds(int n, double slab_half_thickness) {
    std::mt19937 rng(0x1ee7c0de);
    std::uniform_real_distribution<double> uni(-1, 1);
    std::normal_distribution<double> gauss(0, 1);
    std::vector<Vec3> cube, ball, sphere, gaussian, flat, dup, far;
    for (int i = 0; i < n; ++i)
        cube.push_back({uni(rng), uni(rng), uni(rng)});
    while (static_cast<int>(ball.size()) < n) {
        const Vec3 p{uni(rng), uni(rng), uni(rng)};
        if (dot(p, p) <= 1) ball.push_back(p);
    }
    for (int i = 0; i < n; ++i) {
        const Vec3 p{gauss(rng), gauss(rng), gauss(rng)};
        sphere.push_back(p / length(p));
        gaussian.push_back({gauss(rng), 0.5 * gauss(rng), 2 * gauss(rng)});
        flat.push_back({uni(rng), uni(rng), slab_half_thickness * uni(rng)});
    }
    for (int i = 0; i < n / 4; ++i) {
        const Vec3 p{uni(rng), uni(rng), uni(rng)};
        for (int k = 0; k < 4; ++k)
            dup.push_back(p);
    }
    for (const Vec3& p : ball)
        far.push_back(p + Vec3{1e4, -1e4, 1e4});
    return {{"cube", cube},          {"ball", ball},      {"sphere", sphere},      {"gaussian", gaussian},
            {"near-coplanar", flat}, {"duplicates", dup}, {"far-from-origin", far}};
}

// The cloud called `name`; throws std::out_of_range (a test error) for a name the fixture does not have.
inline const std::vector<Vec3>& cloudNamed(const std::vector<NamedCloud>& clouds, std::string_view name) {
    for (const NamedCloud& cloud : clouds)
        if (cloud.name == name) return cloud.points;
    throw std::out_of_range("no cloud named " + std::string(name));
}

// Measures the hull tests share.
// The diagonal of the points' bounding box: the size that tolerances scale with.
inline double sizeOf(const std::vector<Vec3>& points) {
    Aabb box;
    for (const Vec3& p : points)
        box.add(p);
    return box.diagonal();
}

// The tolerance a hull of `points` is checked to: 1e-9 of their size plus 1e-14 of the largest coordinate (the
// rounding of coordinates far from the origin).
inline double checkTolerance(const std::vector<Vec3>& points) {
    double m = 0;
    for (const Vec3& p : points)
        m = std::max({m, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    return 1e-9 * sizeOf(points) + 1e-14 * m;
}

// The hull's volume by fans of tetrahedra from its first vertex.
inline double volumeOf(const ConvexHull& hull) {
    const Vec3 o = hull.vertices[0];
    double v = 0;
    for (const auto& f : hull.faces)
        for (size_t k = 1; k + 1 < f.size(); ++k)
            v += dot(hull.vertices[f[0]] - o, cross(hull.vertices[f[k]] - o, hull.vertices[f[k + 1]] - o)) / 6;
    return v;
}

}  // namespace proxycook::test
