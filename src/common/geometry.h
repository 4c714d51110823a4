// Plain geometry value types shared by every stage: double precision throughout.
//
// Conventions (the seed talk's): a plane is n·x + d = 0 with n a unit vector pointing out of the solid, so
// n·x + d > 0 is above (outside), < 0 below (inside). Matrices are glTF's: 4x4 column-major, m[col*4 + row].
#pragma once

#include <array>
#include <cmath>

namespace proxycook {

struct Vec3 {
    double x = 0, y = 0, z = 0;

    double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    friend bool operator==(const Vec3&, const Vec3&) = default;
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
inline Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline Vec3 operator*(double s, Vec3 a) { return a * s; }
inline Vec3 operator/(Vec3 a, double s) { return {a.x / s, a.y / s, a.z / s}; }
inline Vec3& operator+=(Vec3& a, Vec3 b) { return a = a + b; }
inline Vec3& operator-=(Vec3& a, Vec3 b) { return a = a - b; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double length(Vec3 a) { return std::sqrt(dot(a, a)); }
inline bool isFinite(Vec3 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }
// Lexicographic order by x, then y, then z (sorting points to find duplicates; exact, no tolerance).
inline bool lessXyz(Vec3 a, Vec3 b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z < b.z;
}

// Unit outward plane n·x + d = 0.
struct Plane {
    Vec3 normal;
    double d = 0;

    double distance(Vec3 p) const { return dot(normal, p) + d; }  // > 0 above (outside)
    friend bool operator==(const Plane&, const Plane&) = default;
};

// 3x3, stored as rows: rows[r][c] is element (row r, col c). (Mat4 below is glTF's column-major flat array; both
// are read through at(row, col) where the storage does not matter.)
struct Mat3 {
    std::array<std::array<double, 3>, 3> rows{};

    double at(int row, int col) const { return rows[static_cast<size_t>(row)][static_cast<size_t>(col)]; }
    double& at(int row, int col) { return rows[static_cast<size_t>(row)][static_cast<size_t>(col)]; }
    static Mat3 identity() { return Mat3{{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}}; }
    friend bool operator==(const Mat3&, const Mat3&) = default;
};

// m * v (rows of m dotted with v, left to right).
inline Vec3 multiply(const Mat3& m, Vec3 v) {
    return {m.rows[0][0] * v.x + m.rows[0][1] * v.y + m.rows[0][2] * v.z,
            m.rows[1][0] * v.x + m.rows[1][1] * v.y + m.rows[1][2] * v.z,
            m.rows[2][0] * v.x + m.rows[2][1] * v.y + m.rows[2][2] * v.z};
}

// Unit quaternion (x, y, z, w) as glTF writes rotations.
struct Quat {
    double x = 0, y = 0, z = 0, w = 1;
    friend bool operator==(const Quat&, const Quat&) = default;
};

// glTF 4x4 matrix, column-major: element (row r, col c) is m[c * 4 + r].
struct Mat4 {
    std::array<double, 16> m{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

    double at(int row, int col) const { return m[col * 4 + row]; }
    double& at(int row, int col) { return m[col * 4 + row]; }
    friend bool operator==(const Mat4&, const Mat4&) = default;
};

struct Aabb {
    Vec3 min{HUGE_VAL, HUGE_VAL, HUGE_VAL};
    Vec3 max{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};

    bool empty() const { return min.x > max.x; }
    void add(Vec3 p) {
        min = {std::fmin(min.x, p.x), std::fmin(min.y, p.y), std::fmin(min.z, p.z)};
        max = {std::fmax(max.x, p.x), std::fmax(max.y, p.y), std::fmax(max.z, p.z)};
    }
    Vec3 center() const { return (min + max) * 0.5; }
    Vec3 extent() const { return max - min; }
    double diagonal() const { return empty() ? 0.0 : length(max - min); }
};

Mat4 multiply(const Mat4& a, const Mat4& b);  // a * b
Vec3 transformPoint(const Mat4& m, Vec3 p);   // m * [p, 1]
// Inverse of an affine matrix (last row 0 0 0 1). Returns false when the 3x3 part is singular or not finite.
bool invertAffine(const Mat4& m, Mat4& inverse);
bool isAffine(const Mat4& m);  // last row exactly 0 0 0 1
bool isFinite(const Mat4& m);
// glTF node TRS: translation, rotation (unit quaternion x y z w), scale -> T * R * S.
Mat4 composeTrs(Vec3 translation, Quat rotation, Vec3 scale);

}  // namespace proxycook
