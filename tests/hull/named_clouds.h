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

#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/geometry.h"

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

}  // namespace proxycook::test
