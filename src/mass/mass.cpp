// Mass properties by tetrahedral summation (the seed talk, "Spatial and Mass Properties").
//
// For each outward triangle (a, b, c) and the reference point r (the vertices' bounding-box centre) let
// u = a - r, v = b - r, w = c - r and det = u · (v × w) (= 6 × signed volume of the tetrahedron (r, a, b, c)).
//   volume        V  = Σ det / 6
//   first moment  F  = Σ det / 6 · (u + v + w) / 4          (∫ x dV, relative to r)
//   covariance    C  = Σ det · [(uuᵀ + vvᵀ + wwᵀ)/60 + (uvᵀ + vwᵀ + wuᵀ + vuᵀ + wvᵀ + uwᵀ)/120]   (∫ x xᵀ dV)
// Centre d = F / V (relative to r); covariance about the centre by the parallel-axis shift C' = C − V d dᵀ;
// inertia = density (trace(C') I − C').
//
// The 10 sums are accumulated with Neumaier (compensated) summation so a mesh of millions of triangles loses no
// more than a few ulps; working relative to r keeps far-from-origin bodies exact.
#include "mass/mass.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace proxycook {
namespace {

// Neumaier's improved Kahan summation: exact to O(ulp) independent of the number of terms.
class CompensatedSum {
public:
    void add(double x) {
        const double t = sum_ + x;
        if (std::fabs(sum_) >= std::fabs(x)) {
            compensation_ += (sum_ - t) + x;
        } else {
            compensation_ += (x - t) + sum_;
        }
        sum_ = t;
    }
    double value() const { return sum_ + compensation_; }

private:
    double sum_ = 0;
    double compensation_ = 0;
};

struct MomentSums {
    CompensatedSum volume;                 // Σ det / 6
    std::array<CompensatedSum, 3> first;   // Σ det / 24 (u + v + w)
    std::array<CompensatedSum, 6> second;  // xx yy zz xy xz yz of ∫ x xᵀ dV
};

void addTetrahedron(MomentSums& sums, Vec3 u, Vec3 v, Vec3 w) {
    const double det = dot(u, cross(v, w));
    sums.volume.add(det / 6.0);
    const Vec3 s = u + v + w;
    for (int i = 0; i < 3; ++i)
        sums.first[static_cast<size_t>(i)].add(det * s[i] / 24.0);
    // (uuᵀ + vvᵀ + wwᵀ)/60 + (uvᵀ + vuᵀ + vwᵀ + wvᵀ + wuᵀ + uwᵀ)/120 is (ssᵀ + uuᵀ + vvᵀ + wwᵀ)/120 with s = u+v+w,
    // which costs fewer products; the identity is exact algebra (ssᵀ = Σ xxᵀ + Σ cross terms).
    constexpr std::array<std::array<int, 2>, 6> kPairs{{{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}}};
    for (size_t k = 0; k < kPairs.size(); ++k) {
        const int i = kPairs[k][0], j = kPairs[k][1];
        const double term = s[i] * s[j] + u[i] * u[j] + v[i] * v[j] + w[i] * w[j];
        sums.second[k].add(det * term / 120.0);
    }
}

Error degenerateMass(const std::string& what) {
    return makeError(ErrorKind::Processing, {}, {}, what, "degenerate-mass");
}

// Column k of `axes` is the axis of moments[k]. Makes the frame deterministic and right-handed, returns it as a
// unit quaternion with w >= 0.
Quat frameToQuaternion(Eigen::Matrix3d axes) {
    // Deterministic signs: each column's largest-|component| (lowest index on ties) is made positive; then the
    // third column is flipped if that left a reflection.
    for (int col = 0; col < 3; ++col) {
        int largest = 0;
        for (int row = 1; row < 3; ++row) {
            if (std::fabs(axes(row, col)) > std::fabs(axes(largest, col))) largest = row;
        }
        if (axes(largest, col) < 0) axes.col(col) = -axes.col(col);
    }
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);

    // Shepperd's method: pick the largest of 4w², 4x², 4y², 4z² to divide by, so no cancellation.
    const Eigen::Matrix3d& m = axes;
    const double trace = m(0, 0) + m(1, 1) + m(2, 2);
    Quat q;
    if (trace >= m(0, 0) && trace >= m(1, 1) && trace >= m(2, 2)) {
        const double s = std::sqrt(1.0 + trace) * 2.0;  // 4w
        q.w = 0.25 * s;
        q.x = (m(2, 1) - m(1, 2)) / s;
        q.y = (m(0, 2) - m(2, 0)) / s;
        q.z = (m(1, 0) - m(0, 1)) / s;
    } else if (m(0, 0) >= m(1, 1) && m(0, 0) >= m(2, 2)) {
        const double s = std::sqrt(1.0 + m(0, 0) - m(1, 1) - m(2, 2)) * 2.0;  // 4x
        q.w = (m(2, 1) - m(1, 2)) / s;
        q.x = 0.25 * s;
        q.y = (m(0, 1) + m(1, 0)) / s;
        q.z = (m(0, 2) + m(2, 0)) / s;
    } else if (m(1, 1) >= m(2, 2)) {
        const double s = std::sqrt(1.0 + m(1, 1) - m(0, 0) - m(2, 2)) * 2.0;  // 4y
        q.w = (m(0, 2) - m(2, 0)) / s;
        q.x = (m(0, 1) + m(1, 0)) / s;
        q.y = 0.25 * s;
        q.z = (m(1, 2) + m(2, 1)) / s;
    } else {
        const double s = std::sqrt(1.0 + m(2, 2) - m(0, 0) - m(1, 1)) * 2.0;  // 4z
        q.w = (m(1, 0) - m(0, 1)) / s;
        q.x = (m(0, 2) + m(2, 0)) / s;
        q.y = (m(1, 2) + m(2, 1)) / s;
        q.z = 0.25 * s;
    }
    const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    q = {q.x / norm, q.y / norm, q.z / norm, q.w / norm};
    // q and -q are the same rotation: w >= 0, and for w == 0 the first non-zero of x, y, z positive.
    bool negate = q.w < 0;
    if (q.w == 0) negate = q.x < 0 || (q.x == 0 && (q.y < 0 || (q.y == 0 && q.z < 0)));
    if (negate) q = {-q.x, -q.y, -q.z, -q.w};
    return q;
}

}  // namespace

Result<MassProperties> computeMeshMass(std::span<const Vec3> vertices, std::span<const uint32_t> triangles,
                                       double density) {
    if (!std::isfinite(density) || !(density > 0)) {
        return makeError(ErrorKind::Usage, {}, {}, "density " + std::to_string(density) + " is not positive",
                         "bad-density");
    }
    if (triangles.size() % 3 != 0) {
        return makeError(ErrorKind::InvalidInput, {}, {},
                         "triangle index count " + std::to_string(triangles.size()) + " is not a multiple of 3",
                         "bad-index");
    }
    Aabb box;
    for (const Vec3& p : vertices) {
        if (!isFinite(p)) return degenerateMass("a vertex coordinate is not finite");
        box.add(p);
    }
    for (uint32_t index : triangles) {
        if (index >= vertices.size()) {
            return makeError(ErrorKind::InvalidInput, {}, {},
                             "triangle index " + std::to_string(index) + " is out of range for " +
                                 std::to_string(vertices.size()) + " vertices",
                             "bad-index");
        }
    }
    if (triangles.empty()) return degenerateMass("the surface has no triangles");
    const Vec3 r = box.center();

    MomentSums sums;
    for (size_t t = 0; t < triangles.size(); t += 3) {
        addTetrahedron(sums, vertices[triangles[t]] - r, vertices[triangles[t + 1]] - r,
                       vertices[triangles[t + 2]] - r);
    }
    const double volume = sums.volume.value();
    if (!std::isfinite(volume) || !(volume > 0)) {
        return degenerateMass("volume " + std::to_string(volume) +
                              " is not positive (open, flat or inward-facing surface)");
    }

    const Vec3 d{sums.first[0].value() / volume, sums.first[1].value() / volume, sums.first[2].value() / volume};
    // Parallel-axis shift of the second moment from r to the centre: C' = C − V d dᵀ.
    const double cxx = sums.second[0].value() - volume * d.x * d.x;
    const double cyy = sums.second[1].value() - volume * d.y * d.y;
    const double czz = sums.second[2].value() - volume * d.z * d.z;
    const double cxy = sums.second[3].value() - volume * d.x * d.y;
    const double cxz = sums.second[4].value() - volume * d.x * d.z;
    const double cyz = sums.second[5].value() - volume * d.y * d.z;

    MassProperties mass;
    mass.volume = volume;
    mass.mass = volume * density;
    mass.center_of_mass = r + d;
    // inertia = density (trace(C') I − C').
    mass.inertia.m = {{{density * (cyy + czz), -density * cxy, -density * cxz},
                       {-density * cxy, density * (cxx + czz), -density * cyz},
                       {-density * cxz, -density * cyz, density * (cxx + cyy)}}};
    for (const auto& row : mass.inertia.m) {
        for (double value : row) {
            if (!std::isfinite(value)) return degenerateMass("the inertia tensor is not finite");
        }
    }
    if (!isFinite(mass.center_of_mass)) return degenerateMass("the centre of mass is not finite");
    diagonalizeInertia(mass.inertia, mass.principal_moments, mass.principal_orientation);
    return mass;
}

Result<MassProperties> computeHullMass(const ConvexHull& hull, double density) {
    // Fan each convex polygon from its first vertex; the fan keeps the face's counter-clockwise winding.
    std::vector<uint32_t> triangles;
    for (size_t f = 0; f < hull.faces.size(); ++f) {
        const std::vector<int>& face = hull.faces[f];
        for (int index : face) {
            if (index < 0 || static_cast<size_t>(index) >= hull.vertices.size()) {
                return makeError(ErrorKind::InvalidInput, {}, "face " + std::to_string(f),
                                 "vertex index " + std::to_string(index) + " is out of range for " +
                                     std::to_string(hull.vertices.size()) + " vertices",
                                 "bad-index");
            }
        }
        for (size_t k = 1; k + 1 < face.size(); ++k) {
            triangles.push_back(static_cast<uint32_t>(face[0]));
            triangles.push_back(static_cast<uint32_t>(face[k]));
            triangles.push_back(static_cast<uint32_t>(face[k + 1]));
        }
    }
    return computeMeshMass(hull.vertices, triangles, density);
}

void scaleMass(MassProperties& mass, double factor) {
    mass.mass *= factor;
    for (auto& row : mass.inertia.m) {
        for (double& value : row)
            value *= factor;
    }
    mass.principal_moments = mass.principal_moments * factor;
}

void diagonalizeInertia(const Mat3& inertia, Vec3& principal_moments, Quat& orientation) {
    const auto& t = inertia.m;
    double scale = 0;
    for (const auto& row : t) {
        for (double value : row)
            scale = std::fmax(scale, std::fabs(value));
    }
    const double off_diagonal = std::fmax(std::fabs(t[0][1]), std::fmax(std::fabs(t[0][2]), std::fabs(t[1][2])));
    const double off_diagonal_lower = std::fmax(std::fabs(t[1][0]), std::fmax(std::fabs(t[2][0]), std::fabs(t[2][1])));

    Eigen::Matrix3d axes;
    if (std::fmax(off_diagonal, off_diagonal_lower) <= 1e-12 * scale) {
        // Already diagonal (within 1e-12 relative): the coordinate axes, sorted by moment with a stable sort so
        // equal moments keep axis order. An ascending diagonal gives exactly the identity.
        std::array<int, 3> order{0, 1, 2};
        std::stable_sort(order.begin(), order.end(), [&t](int a, int b) { return t[a][a] < t[b][b]; });
        axes.setZero();
        for (int k = 0; k < 3; ++k) {
            axes(order[static_cast<size_t>(k)], k) = 1;
            principal_moments[k] = t[order[static_cast<size_t>(k)]][order[static_cast<size_t>(k)]];
        }
    } else {
        Eigen::Matrix3d matrix;
        for (int row = 0; row < 3; ++row) {
            for (int col = 0; col < 3; ++col) {
                // Symmetrise: the solver reads only the lower triangle, so average to use both.
                matrix(row, col) = 0.5 * (t[static_cast<size_t>(row)][static_cast<size_t>(col)] +
                                          t[static_cast<size_t>(col)][static_cast<size_t>(row)]);
            }
        }
        // Iterative (QL) solver, not computeDirect: accurate for nearly repeated eigenvalues. Ascending order.
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(matrix, Eigen::ComputeEigenvectors);
        if (solver.info() != Eigen::Success) {
            principal_moments = {t[0][0], t[1][1], t[2][2]};
            orientation = Quat{};
            return;
        }
        axes = solver.eigenvectors();
        for (int k = 0; k < 3; ++k)
            principal_moments[k] = solver.eigenvalues()(k);
    }
    orientation = frameToQuaternion(axes);
}

}  // namespace proxycook
