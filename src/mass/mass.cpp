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
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// The ten sums of one mesh: volume Σ det/6, first moment Σ det s/24, second moment Σ det term/120 (xx yy zz xy xz
// yz), s = u + v + w and term = s_i s_j + u_i u_j + v_i v_j + w_i w_j ((ssᵀ + uuᵀ + vvᵀ + wwᵀ)/120 is the closed
// form (uuᵀ+vvᵀ+wwᵀ)/60 + (uvᵀ+vwᵀ+wuᵀ+vuᵀ+wvᵀ+uwᵀ)/120, since ssᵀ = Σ xxᵀ + Σ cross terms: exact algebra, fewer
// products). Each sum is a CompensatedSum; with SSE2 two sums run in the two lanes of one register, each lane doing
// exactly the scalar operations (Neumaier's branch becomes a select), so the results are bit for bit those of the
// scalar loop below it (mass_test.cpp checks it against a scalar definition). No FMA: the project builds with
// -ffp-contract=off, and the intrinsics are separate multiplies and adds.
#if defined(__SSE2__)
class MomentSums {
public:
    void add(Vec3 u, Vec3 v, Vec3 w) {
        const double det = dot(u, cross(v, w));
        const Vec3 s = u + v + w;
        const __m128d d = _mm_set1_pd(det);
        // Lanes: (volume, first x), (first y, first z), (xx, yy), (zz, xy), (xz, yz).
        addLanes(0, _mm_div_pd(_mm_set_pd(det * s.x, det), _mm_set_pd(24.0, 6.0)));
        addLanes(1, _mm_div_pd(_mm_mul_pd(d, _mm_set_pd(s.z, s.y)), _mm_set1_pd(24.0)));
        const __m128d c120 = _mm_set1_pd(120.0);
        addLanes(2, _mm_div_pd(_mm_mul_pd(d, term(u, v, w, s, 0, 0, 1, 1)), c120));
        addLanes(3, _mm_div_pd(_mm_mul_pd(d, term(u, v, w, s, 2, 2, 0, 1)), c120));
        addLanes(4, _mm_div_pd(_mm_mul_pd(d, term(u, v, w, s, 0, 2, 1, 2)), c120));
    }
    double volume() const { return lane(0, 0); }
    double first(int i) const { return i == 0 ? lane(0, 1) : lane(1, i - 1); }
    double second(int k) const { return lane(2 + k / 2, k % 2); }

private:
    // (s_i s_j + u_i u_j + v_i v_j + w_i w_j) for the pairs (i0, j0) and (i1, j1), left to right as the scalar sum.
    static __m128d term(Vec3 u, Vec3 v, Vec3 w, Vec3 s, int i0, int j0, int i1, int j1) {
        auto product = [&](Vec3 a) { return _mm_mul_pd(_mm_set_pd(a[i1], a[i0]), _mm_set_pd(a[j1], a[j0])); };
        return _mm_add_pd(_mm_add_pd(_mm_add_pd(product(s), product(u)), product(v)), product(w));
    }
    void addLanes(int k, __m128d x) {
        const __m128d sum = sum_[k];
        const __m128d t = _mm_add_pd(sum, x);
        const __m128d sign = _mm_set1_pd(-0.0);
        const __m128d big = _mm_cmpge_pd(_mm_andnot_pd(sign, sum), _mm_andnot_pd(sign, x));  // |sum| >= |x|
        const __m128d when_big = _mm_add_pd(_mm_sub_pd(sum, t), x);
        const __m128d when_small = _mm_add_pd(_mm_sub_pd(x, t), sum);
        compensation_[k] =
            _mm_add_pd(compensation_[k], _mm_or_pd(_mm_and_pd(big, when_big), _mm_andnot_pd(big, when_small)));
        sum_[k] = t;
    }
    double lane(int k, int which) const {
        alignas(16) double sum[2], compensation[2];
        _mm_store_pd(sum, sum_[k]);
        _mm_store_pd(compensation, compensation_[k]);
        return sum[which] + compensation[which];
    }

    __m128d sum_[5] = {_mm_setzero_pd(), _mm_setzero_pd(), _mm_setzero_pd(), _mm_setzero_pd(), _mm_setzero_pd()};
    __m128d compensation_[5] = {_mm_setzero_pd(), _mm_setzero_pd(), _mm_setzero_pd(), _mm_setzero_pd(),
                                _mm_setzero_pd()};
};
#else
class MomentSums {
public:
    void add(Vec3 u, Vec3 v, Vec3 w) {
        const double det = dot(u, cross(v, w));
        volume_.add(det / 6.0);
        const Vec3 s = u + v + w;
        for (int i = 0; i < 3; ++i)
            first_[static_cast<size_t>(i)].add(det * s[i] / 24.0);
        constexpr std::array<std::array<int, 2>, 6> kPairs{{{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}}};
        for (size_t k = 0; k < kPairs.size(); ++k) {
            const int i = kPairs[k][0], j = kPairs[k][1];
            const double term = s[i] * s[j] + u[i] * u[j] + v[i] * v[j] + w[i] * w[j];
            second_[k].add(det * term / 120.0);
        }
    }
    double volume() const { return volume_.value(); }
    double first(int i) const { return first_[static_cast<size_t>(i)].value(); }
    double second(int k) const { return second_[static_cast<size_t>(k)].value(); }

private:
    CompensatedSum volume_;
    std::array<CompensatedSum, 3> first_;
    std::array<CompensatedSum, 6> second_;
};
#endif

// The bounding box of `vertices` (all finite), exactly as Aabb::add gives it. Plain comparisons instead of
// std::fmin/fmax (a libm call each): they pick the same values, but may differ from fmin/fmax on the sign of a zero,
// so a box with a zero bound is recomputed with Aabb::add.
Aabb boundsOf(std::span<const Vec3> vertices) {
    Aabb box;
    for (const Vec3& p : vertices) {
        box.min = {p.x < box.min.x ? p.x : box.min.x, p.y < box.min.y ? p.y : box.min.y,
                   p.z < box.min.z ? p.z : box.min.z};
        box.max = {p.x > box.max.x ? p.x : box.max.x, p.y > box.max.y ? p.y : box.max.y,
                   p.z > box.max.z ? p.z : box.max.z};
    }
    const bool zero_bound =
        box.min.x == 0 || box.min.y == 0 || box.min.z == 0 || box.max.x == 0 || box.max.y == 0 || box.max.z == 0;
    if (zero_bound) {
        box = Aabb{};
        for (const Vec3& p : vertices)
            box.add(p);
    }
    return box;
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
    for (const Vec3& p : vertices) {
        if (!isFinite(p)) return degenerateMass("a vertex coordinate is not finite");
    }
    const Aabb box = boundsOf(vertices);
    // The largest index first (a loop without an exit, which vectorizes); the first bad one only when there is one.
    uint32_t largest = 0;
    for (uint32_t index : triangles)
        largest = std::max(largest, index);
    if (!triangles.empty() && largest >= vertices.size()) {
        for (uint32_t index : triangles) {
            if (index >= vertices.size()) {
                return makeError(ErrorKind::InvalidInput, {}, {},
                                 "triangle index " + std::to_string(index) + " is out of range for " +
                                     std::to_string(vertices.size()) + " vertices",
                                 "bad-index");
            }
        }
    }
    if (triangles.empty()) return degenerateMass("the surface has no triangles");
    const Vec3 r = box.center();

    MomentSums sums;
    // The corners of the triangle kAhead ahead are fetched early: a mesh whose triangles do not follow its vertex
    // order (a shuffled STL) would otherwise wait on memory for nearly every corner. Only a hint.
    constexpr size_t kAhead = 3 * 16;
    for (size_t t = 0; t < triangles.size(); t += 3) {
        if (t + kAhead + 2 < triangles.size()) {
            __builtin_prefetch(&vertices[triangles[t + kAhead]]);
            __builtin_prefetch(&vertices[triangles[t + kAhead + 1]]);
            __builtin_prefetch(&vertices[triangles[t + kAhead + 2]]);
        }
        sums.add(vertices[triangles[t]] - r, vertices[triangles[t + 1]] - r, vertices[triangles[t + 2]] - r);
    }
    const double volume = sums.volume();
    if (!std::isfinite(volume) || !(volume > 0)) {
        return degenerateMass("volume " + std::to_string(volume) +
                              " is not positive (open, flat or inward-facing surface)");
    }

    const Vec3 d{sums.first(0) / volume, sums.first(1) / volume, sums.first(2) / volume};
    // Parallel-axis shift of the second moment from r to the centre: C' = C − V d dᵀ.
    const double cxx = sums.second(0) - volume * d.x * d.x;
    const double cyy = sums.second(1) - volume * d.y * d.y;
    const double czz = sums.second(2) - volume * d.z * d.z;
    const double cxy = sums.second(3) - volume * d.x * d.y;
    const double cxz = sums.second(4) - volume * d.x * d.z;
    const double cyz = sums.second(5) - volume * d.y * d.z;

    MassProperties mass;
    mass.volume = volume;
    mass.volume_m3 = volume;
    mass.mass = volume * density;
    mass.center_of_mass = r + d;
    // inertia = density (trace(C') I − C').
    mass.inertia.rows = {{{density * (cyy + czz), -density * cxy, -density * cxz},
                          {-density * cxy, density * (cxx + czz), -density * cyz},
                          {-density * cxz, -density * cyz, density * (cxx + cyy)}}};
    for (const auto& row : mass.inertia.rows) {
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

Result<MetricFrame> computeMetricFrame(const Mat4& world) {
    auto singular = [](const std::string& why) {
        return makeError(ErrorKind::InvalidInput, {}, {},
                         "the joint's world transform at the rest pose " + why +
                             ": a collider under it would have no size in metres (zero or collapsed scale)",
                         "singular-joint-transform");
    };
    Eigen::Matrix3d l;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            l(r, c) = world.at(r, c);
            if (!std::isfinite(l(r, c))) return singular("is not finite");
        }
    }
    const double det = l.determinant();
    if (!std::isnormal(det)) return singular("has determinant " + std::to_string(det));
    // L = W Σ Vᵀ  =>  U = W Vᵀ (orthogonal), P = V Σ Vᵀ. U and P are unique for a non-singular L even where Σ
    // repeats (uniform scale), and the SVD is deterministic for the same input.
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(l, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d sigma = svd.singularValues();  // descending
    if (!(sigma(2) > 1e-12 * sigma(0)))
        return singular("is nearly singular (singular values down to " + std::to_string(sigma(2) / sigma(0)) +
                        " of the largest)");
    const Eigen::Matrix3d v = svd.matrixV();
    Eigen::Matrix3d p = v * sigma.asDiagonal() * v.transpose();
    p = (0.5 * (p + p.transpose())).eval();  // eval: p.transpose() aliases p
    MetricFrame frame;
    frame.mirrored = det < 0;
    double m = std::cbrt(std::fabs(det));
    const double mean = p.trace() / 3;
    double off = 0;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            off = std::fmax(off, std::fabs(p(r, c) - (r == c ? mean : 0.0)));
    frame.uniform = off <= 1e-12 * mean;
    if (frame.uniform) {
        m = std::fabs(mean - 1) <= 1e-12 ? 1.0 : mean;
        p = m * Eigen::Matrix3d::Identity();
    }
    frame.metres_per_unit = m;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            frame.stretch.rows[static_cast<size_t>(r)][static_cast<size_t>(c)] = p(r, c);
    return frame;
}

Result<MassProperties> computeHullMassMetric(const ConvexHull& hull, double density, const Mat3& stretch) {
    auto local = computeHullMass(hull, density);
    if (!local || stretch == Mat3::identity()) return local;
    const auto& s = stretch.rows;
    // Positive definite (leading minors), so P keeps the faces' outward winding and the mapped volume positive.
    const double m1 = s[0][0], m2 = s[0][0] * s[1][1] - s[0][1] * s[1][0];
    const double m3 = s[0][0] * (s[1][1] * s[2][2] - s[1][2] * s[2][1]) -
                      s[0][1] * (s[1][0] * s[2][2] - s[1][2] * s[2][0]) +
                      s[0][2] * (s[1][0] * s[2][1] - s[1][1] * s[2][0]);
    if (!(m1 > 0 && m2 > 0 && m3 > 0) || s[0][1] != s[1][0] || s[0][2] != s[2][0] || s[1][2] != s[2][1]) {
        return makeError(ErrorKind::Processing, {}, {}, "the metric stretch is not symmetric positive definite",
                         "bad-metric-stretch");
    }
    ConvexHull mapped;
    mapped.faces = hull.faces;
    mapped.vertices.reserve(hull.vertices.size());
    for (const Vec3& v : hull.vertices) {
        mapped.vertices.push_back({s[0][0] * v.x + s[0][1] * v.y + s[0][2] * v.z,
                                   s[1][0] * v.x + s[1][1] * v.y + s[1][2] * v.z,
                                   s[2][0] * v.x + s[2][1] * v.y + s[2][2] * v.z});
    }
    auto metric = computeHullMass(mapped, density);
    if (!metric) return metric;
    MassProperties out = *metric;
    out.volume = local->volume;
    out.center_of_mass = local->center_of_mass;
    return out;
}

void scaleMass(MassProperties& mass, double factor) {
    mass.mass *= factor;
    for (auto& row : mass.inertia.rows) {
        for (double& value : row)
            value *= factor;
    }
    mass.principal_moments = mass.principal_moments * factor;
}

void diagonalizeInertia(const Mat3& inertia, Vec3& principal_moments, Quat& orientation) {
    const auto& t = inertia.rows;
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
