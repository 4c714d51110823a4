#include "common/geometry.h"

namespace proxycook {

Mat4 multiply(const Mat4& a, const Mat4& b) {
    Mat4 r;
    for (int row = 0; row < 4; ++row) {
        for (int col = 0; col < 4; ++col) {
            double s = 0;
            for (int k = 0; k < 4; ++k)
                s += a.at(row, k) * b.at(k, col);
            r.at(row, col) = s;
        }
    }
    return r;
}

Vec3 transformPoint(const Mat4& m, Vec3 p) {
    return {m.at(0, 0) * p.x + m.at(0, 1) * p.y + m.at(0, 2) * p.z + m.at(0, 3),
            m.at(1, 0) * p.x + m.at(1, 1) * p.y + m.at(1, 2) * p.z + m.at(1, 3),
            m.at(2, 0) * p.x + m.at(2, 1) * p.y + m.at(2, 2) * p.z + m.at(2, 3)};
}

bool isAffine(const Mat4& m) { return m.at(3, 0) == 0 && m.at(3, 1) == 0 && m.at(3, 2) == 0 && m.at(3, 3) == 1; }

bool isFinite(const Mat4& m) {
    for (double v : m.m) {
        if (!std::isfinite(v)) return false;
    }
    return true;
}

bool invertAffine(const Mat4& m, Mat4& inverse) {
    if (!isFinite(m)) return false;
    // Cofactor inverse of the 3x3 block, then t' = -A^-1 t.
    const double a = m.at(0, 0), b = m.at(0, 1), c = m.at(0, 2);
    const double d = m.at(1, 0), e = m.at(1, 1), f = m.at(1, 2);
    const double g = m.at(2, 0), h = m.at(2, 1), i = m.at(2, 2);
    const double c00 = e * i - f * h, c01 = c * h - b * i, c02 = b * f - c * e;
    const double c10 = f * g - d * i, c11 = a * i - c * g, c12 = c * d - a * f;
    const double c20 = d * h - e * g, c21 = b * g - a * h, c22 = a * e - b * d;
    const double det = a * c00 + b * c10 + c * c20;
    if (!(std::fabs(det) > 0) || !std::isfinite(det)) return false;
    const double s = 1.0 / det;
    Mat4 r;
    r.at(0, 0) = c00 * s, r.at(0, 1) = c01 * s, r.at(0, 2) = c02 * s;
    r.at(1, 0) = c10 * s, r.at(1, 1) = c11 * s, r.at(1, 2) = c12 * s;
    r.at(2, 0) = c20 * s, r.at(2, 1) = c21 * s, r.at(2, 2) = c22 * s;
    const Vec3 t{m.at(0, 3), m.at(1, 3), m.at(2, 3)};
    for (int row = 0; row < 3; ++row) {
        r.at(row, 3) = -(r.at(row, 0) * t.x + r.at(row, 1) * t.y + r.at(row, 2) * t.z);
    }
    r.at(3, 0) = r.at(3, 1) = r.at(3, 2) = 0;
    r.at(3, 3) = 1;
    if (!isFinite(r)) return false;
    inverse = r;
    return true;
}

Mat4 composeTrs(Vec3 t, Quat q, Vec3 s) {
    // Rotation matrix of a unit quaternion (glTF: x y z w), columns scaled by s.
    const double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
    const double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
    const double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
    Mat4 r;
    r.at(0, 0) = (1 - 2 * (yy + zz)) * s.x;
    r.at(1, 0) = (2 * (xy + wz)) * s.x;
    r.at(2, 0) = (2 * (xz - wy)) * s.x;
    r.at(0, 1) = (2 * (xy - wz)) * s.y;
    r.at(1, 1) = (1 - 2 * (xx + zz)) * s.y;
    r.at(2, 1) = (2 * (yz + wx)) * s.y;
    r.at(0, 2) = (2 * (xz + wy)) * s.z;
    r.at(1, 2) = (2 * (yz - wx)) * s.z;
    r.at(2, 2) = (1 - 2 * (xx + yy)) * s.z;
    r.at(0, 3) = t.x;
    r.at(1, 3) = t.y;
    r.at(2, 3) = t.z;
    return r;
}

}  // namespace proxycook
