// Real-looking float32 point sets for the hull stage's property test (tests/hull/hull_property_test.cpp) and
// fuzz_hull: what a skinned character's bone hands the hull builders.
//
// A shape (tessellated cylinder, capsule, UV sphere, bevelled box with 8 to 512 segments, or a scanned-like noisy
// surface patch), optionally with points exactly on its hull edges and faces (midpoints of two float32 points,
// which double holds exactly) and within a few ulps of them, duplicated and near-duplicated points; rotated, scaled
// by 0.01 to 100 and translated up to 1e4; rounded to float32 (glTF stores float32); then mapped to a joint frame
// in double through an inverse bind matrix (rotation + translation), as skinning does. Deterministic for a seed.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "common/geometry.h"

namespace proxycook::testgen {

struct PointSet {
    std::string name;  // shape and parameters, for failure messages
    std::vector<Vec3> points;
};

// A rotation matrix from a unit quaternion drawn from `rng`.
inline void randomRotation(std::mt19937_64& rng, double r[3][3]) {
    std::normal_distribution<double> g(0, 1);
    double q[4];
    double n = 0;
    do {
        n = 0;
        for (double& c : q)
            c = g(rng), n += c * c;
    } while (n < 1e-6);
    n = std::sqrt(n);
    for (double& c : q)
        c /= n;
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double m[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r[i][j] = m[i][j];
}

inline Vec3 apply(const double r[3][3], Vec3 p) {
    return {r[0][0] * p.x + r[0][1] * p.y + r[0][2] * p.z, r[1][0] * p.x + r[1][1] * p.y + r[1][2] * p.z,
            r[2][0] * p.x + r[2][1] * p.y + r[2][2] * p.z};
}

inline Vec3 toFloat32(Vec3 p) {
    return {double(static_cast<float>(p.x)), double(static_cast<float>(p.y)), double(static_cast<float>(p.z))};
}

// The unit shape (about the origin, size about 1) of kind `kind` with `segments` segments.
inline std::vector<Vec3> unitShape(int kind, int segments, std::mt19937_64& rng, std::string& name) {
    const double pi = 3.14159265358979323846;
    std::uniform_real_distribution<double> uni(-1, 1);
    std::vector<Vec3> out;
    const int s = std::max(3, segments);
    switch (kind) {
        case 0: {  // cylinder: rings of s points at a few heights
            name = "cylinder(" + std::to_string(s) + ")";
            const int rings = 2 + s % 5;
            for (int k = 0; k < rings; ++k)
                for (int i = 0; i < s; ++i) {
                    const double a = 2 * pi * i / s;
                    out.push_back({0.3 * std::cos(a), 0.3 * std::sin(a), -0.5 + double(k) / (rings - 1)});
                }
            break;
        }
        case 1: {  // capsule: a cylinder with hemispherical caps
            name = "capsule(" + std::to_string(s) + ")";
            const int lat = std::max(2, s / 4);
            for (int cap = 0; cap < 2; ++cap)
                for (int k = 0; k <= lat; ++k) {
                    const double t = 0.5 * pi * k / lat;
                    for (int i = 0; i < s; ++i) {
                        const double a = 2 * pi * i / s;
                        const double z = (cap ? 0.4 : -0.4) + (cap ? 1 : -1) * 0.25 * std::sin(t);
                        out.push_back({0.25 * std::cos(t) * std::cos(a), 0.25 * std::cos(t) * std::sin(a), z});
                    }
                }
            break;
        }
        case 2: {  // UV sphere with poles (many triangles meeting at a point, near-degenerate at the poles)
            name = "sphere(" + std::to_string(s) + ")";
            const int lat = std::max(2, s / 2);
            out.push_back({0, 0, 0.5});
            out.push_back({0, 0, -0.5});
            for (int k = 1; k < lat; ++k) {
                const double t = pi * k / lat;
                for (int i = 0; i < s; ++i) {
                    const double a = 2 * pi * i / s;
                    out.push_back(
                        {0.5 * std::sin(t) * std::cos(a), 0.5 * std::sin(t) * std::sin(a), 0.5 * std::cos(t)});
                }
            }
            break;
        }
        case 3: {  // bevelled box: the 8 corners rounded by quarter circles of s/4 steps
            name = "bevelled-box(" + std::to_string(s) + ")";
            const int steps = std::max(1, s / 8);
            const double half[3] = {0.5, 0.3, 0.2}, bevel = 0.05;
            for (int cx = -1; cx <= 1; cx += 2)
                for (int cy = -1; cy <= 1; cy += 2)
                    for (int cz = -1; cz <= 1; cz += 2)
                        for (int i = 0; i <= steps; ++i)
                            for (int j = 0; j <= steps; ++j) {
                                const double a = 0.5 * pi * i / steps, b = 0.5 * pi * j / steps;
                                const Vec3 dir{std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b)};
                                out.push_back({cx * (half[0] - bevel + bevel * dir.x),
                                               cy * (half[1] - bevel + bevel * dir.y),
                                               cz * (half[2] - bevel + bevel * dir.z)});
                            }
            break;
        }
        case 4: {  // plain box corners plus points on its faces: exactly coplanar runs
            name = "box-grid(" + std::to_string(s) + ")";
            const int g = std::max(1, s / 16);
            for (int i = 0; i <= g; ++i)
                for (int j = 0; j <= g; ++j) {
                    const double u = -0.5 + double(i) / g, v = -0.5 + double(j) / g;
                    out.push_back({u, v, -0.5});
                    out.push_back({u, v, 0.5});
                    out.push_back({u, -0.5, v});
                    out.push_back({u, 0.5, v});
                    out.push_back({-0.5, u, v});
                    out.push_back({0.5, u, v});
                }
            break;
        }
        default: {  // scanned-like: a noisy closed blob (sphere plus radial noise) with a thin flat part
            name = "scanned(" + std::to_string(s) + ")";
            std::normal_distribution<double> g(0, 1);
            const int n = 8 * s;
            for (int i = 0; i < n; ++i) {
                Vec3 d{g(rng), g(rng), g(rng)};
                d = d / std::max(1e-12, length(d));
                const double r = 0.5 * (1 + 0.02 * uni(rng));
                out.push_back(d * r * (i % 7 == 0 ? 1.0 : 0.98));
            }
            break;
        }
    }
    return out;
}

// One point set for `seed` (any value). `max_points` caps the shape's size (fuzzing wants small sets).
inline PointSet generatePointSet(uint64_t seed, size_t max_points = 4096) {
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 12345);
    std::uniform_real_distribution<double> uni(0, 1);
    const int kind = static_cast<int>(rng() % 6);
    static constexpr int kSegments[] = {8, 12, 16, 24, 32, 48, 64, 128, 256, 512};
    const int segments = kSegments[rng() % 10];
    PointSet set;
    std::vector<Vec3> shape = unitShape(kind, segments, rng, set.name);
    // Anisotropic stretch (long bones, flat hands), then keep at most max_points.
    const Vec3 stretch{0.2 + 2 * uni(rng), 0.2 + 2 * uni(rng), 0.2 + 2 * uni(rng)};
    for (Vec3& p : shape)
        p = {p.x * stretch.x, p.y * stretch.y, p.z * stretch.z};
    if (shape.size() > max_points) {
        std::shuffle(shape.begin(), shape.end(), rng);
        shape.resize(max_points);
    }

    // World placement: rotation, scale 0.01..100 (log-uniform), translation up to 1e4; then float32.
    double rotation[3][3];
    randomRotation(rng, rotation);
    const double scale = std::pow(10.0, -2 + 4 * uni(rng));
    const double reach = (rng() % 3 == 0) ? 0 : std::pow(10.0, 4 * uni(rng));
    const Vec3 translation{reach * (2 * uni(rng) - 1), reach * (2 * uni(rng) - 1), reach * (2 * uni(rng) - 1)};
    std::vector<Vec3> world;
    world.reserve(shape.size() * 2);
    for (const Vec3& p : shape)
        world.push_back(toFloat32(apply(rotation, p * scale) + translation));

    // Extras, in world float32 coordinates: exact midpoints of two points (exactly on the segment between them,
    // so on a hull edge or face when both ends are on it), points a few ulps off those, duplicates, near-duplicates.
    const int extras = static_cast<int>(rng() % 4);
    const size_t base = world.size();
    if (base >= 2 && (extras & 1)) {
        const size_t count = std::min<size_t>(base, 64);
        for (size_t k = 0; k < count; ++k) {
            const Vec3 a = world[rng() % base], b = world[(k + 1) % base];
            const Vec3 mid{(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2};  // exact: one bit more than float
            world.push_back(mid);
            if (k % 3 == 0) {
                Vec3 off = mid;
                off.x = std::nextafter(off.x, off.x + 1);
                off.y = std::nextafter(std::nextafter(off.y, -HUGE_VAL), -HUGE_VAL);
                world.push_back(off);
            }
        }
        set.name += "+on-edges";
    }
    if (base >= 1 && (extras & 2)) {
        const size_t count = std::min<size_t>(base, 32);
        for (size_t k = 0; k < count; ++k) {
            const Vec3 p = world[rng() % base];
            world.push_back(p);
            world.push_back({double(std::nextafter(float(p.x), HUGE_VALF)), p.y, p.z});
        }
        set.name += "+duplicates";
    }

    // Joint frame: the inverse bind matrix (a rigid transform back toward the origin), applied in double.
    // One set in four keeps the world frame (identity bind), so the exact on-edge points stay exact.
    double bind[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    if (rng() % 4 != 0) randomRotation(rng, bind);
    const Vec3 joint = translation + Vec3{uni(rng) - 0.5, uni(rng) - 0.5, uni(rng) - 0.5} * scale;
    set.points.reserve(world.size());
    for (const Vec3& p : world) {
        // x_joint = R^T (x - t): the inverse of the joint's world transform.
        const Vec3 d = p - joint;
        set.points.push_back({bind[0][0] * d.x + bind[1][0] * d.y + bind[2][0] * d.z,
                              bind[0][1] * d.x + bind[1][1] * d.y + bind[2][1] * d.z,
                              bind[0][2] * d.x + bind[1][2] * d.y + bind[2][2] * d.z});
    }
    set.name += " scale " + std::to_string(scale) + " at " + std::to_string(reach);
    return set;
}

}  // namespace proxycook::testgen
