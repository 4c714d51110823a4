// Primitive fits: sphere (CGAL minimal ball), box (hull-face frames + local rotation search), capsule and tapered
// capsule (axis search over a closed-form per-axis fit). See primitives.h for the guarantees.
//
// Only the convex hull's vertices matter to a convex shape containing the points, so every search runs over them
// (the exact full hull's vertices, or all points when the set is flat or collinear); the final shape is then grown
// to contain ALL points, which is what makes every fit conservative whatever the searches found.
#include <CGAL/Min_sphere_of_spheres_d.h>
#include <CGAL/Min_sphere_of_spheres_d_traits_2.h>
#include <CGAL/Min_sphere_of_spheres_d_traits_3.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "hull/golden_section.h"
#include "hull/hull.h"
#include "hull/primitives.h"

namespace proxycook {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Traits3 = CGAL::Min_sphere_of_spheres_d_traits_3<K, double>;
using MinBall3 = CGAL::Min_sphere_of_spheres_d<Traits3>;
using Traits2 = CGAL::Min_sphere_of_spheres_d_traits_2<K, double>;
using MinBall2 = CGAL::Min_sphere_of_spheres_d<Traits2>;

constexpr double kPi = std::numbers::pi;
// The local searches: a move counts only when it gains this much volume (relative), so rounding noise cannot keep
// a search creeping at one step size; and each search stops after this many evaluations whatever happens (both
// bound the time; the cap is far above what the tests' shapes need, ~300-600).
constexpr double kMinGain = 1e-14;
constexpr int kMaxEvaluations = 4000;

Vec3 normalized(Vec3 v) {
    const double l = length(v);
    return l > 0 ? v / l : Vec3{};
}

Vec3 column(const Mat3& r, int c) { return {r.rows[0][c], r.rows[1][c], r.rows[2][c]}; }
Mat3 fromColumns(Vec3 a, Vec3 b, Vec3 c) {
    Mat3 r;
    for (int i = 0; i < 3; ++i) {
        r.rows[i][0] = a[i];
        r.rows[i][1] = b[i];
        r.rows[i][2] = c[i];
    }
    return r;
}

// Two unit vectors completing `u` (unit) to a right-handed frame (e1, u, e2): e1 x u = e2 ... chosen from the
// coordinate axis least aligned with u (lowest index on ties), so the frame is a deterministic function of u.
void completeFrame(Vec3 u, Vec3& e1, Vec3& e2) {
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (std::fabs(u[i]) < std::fabs(u[k])) k = i;
    Vec3 a;
    a[k] = 1;
    e1 = normalized(cross(u, a));
    e2 = cross(e1, u);  // (e1, u, e2) right-handed: e1 x u = e2
}

// Eigenvectors of a symmetric 3x3 (cyclic Jacobi, deterministic), as columns sorted by descending eigenvalue
// (stable). Right-handed.
Mat3 principalAxes(Mat3 a) {
    Mat3 v = Mat3::identity();
    for (int sweep = 0; sweep < 64; ++sweep) {
        double off = 0, scale = 0;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                (i == j ? scale : off) += a.rows[i][j] * a.rows[i][j];
        if (off <= 1e-30 * scale || off == 0) break;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                if (a.rows[p][q] == 0) continue;
                const double theta = (a.rows[q][q] - a.rows[p][p]) / (2 * a.rows[p][q]);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
                const double c = 1 / std::sqrt(t * t + 1), s = t * c;
                for (int k = 0; k < 3; ++k) {  // a = a * J
                    const double akp = a.rows[k][p], akq = a.rows[k][q];
                    a.rows[k][p] = c * akp - s * akq;
                    a.rows[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; ++k) {  // a = J^T * a
                    const double apk = a.rows[p][k], aqk = a.rows[q][k];
                    a.rows[p][k] = c * apk - s * aqk;
                    a.rows[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 3; ++k) {
                    const double vkp = v.rows[k][p], vkq = v.rows[k][q];
                    v.rows[k][p] = c * vkp - s * vkq;
                    v.rows[k][q] = s * vkp + c * vkq;
                }
            }
    }
    std::array<int, 3> order{0, 1, 2};
    std::stable_sort(order.begin(), order.end(), [&](int i, int j) { return a.rows[i][i] > a.rows[j][j]; });
    Vec3 c0 = column(v, order[0]), c1 = column(v, order[1]);
    Vec3 c2 = cross(c0, c1);
    return fromColumns(c0, c1, c2);
}

Mat3 covariance(std::span<const Vec3> pts) {
    Vec3 mean;
    for (Vec3 p : pts)
        mean += p;
    mean = mean / static_cast<double>(pts.size());
    Mat3 c;
    for (Vec3 p : pts) {
        const Vec3 d = p - mean;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                c.rows[i][j] += d[i] * d[j];
    }
    return c;
}

// Rotation of `r` by angle `a` about its own local axis k (right-multiplied), re-orthonormalised.
// (c, s) = (cos a, sin a), computed once by a caller that rotates by the same angle about several axes.
Mat3 rotateLocal(const Mat3& r, int k, double c, double s) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const Vec3 ci = column(r, i), cj = column(r, j);
    Vec3 cols[3] = {column(r, 0), column(r, 1), column(r, 2)};
    cols[i] = ci * c + cj * s;
    cols[j] = cj * c - ci * s;
    const Vec3 x = normalized(cols[0]);
    const Vec3 y = normalized(cols[1] - x * dot(x, cols[1]));
    return fromColumns(x, y, cross(x, y));
}

// ---- the prepared point set ---------------------------------------------------------------------------------

struct PreparedCloud {
    Vec3 origin;                   // bounding-box centre of the input
    std::vector<Vec3> local;       // every input point minus origin
    std::vector<Vec3> candidates;  // hull vertices (local), or all local points when the hull is degenerate
    std::vector<Plane> faces;      // hull planes (local); empty when degenerate
    std::vector<Vec3> face_area;   // per face: its vector area (Newell, model units^2, along the outward normal)
    std::vector<Vec3> face_point;  // per face: its first vertex (local)
    std::vector<std::vector<int>> face_vertices;  // per face: indices into candidates (hull order)
    double size = 0;                              // bounding-box diagonal
    double margin = 0;                            // rounding margin the final growth adds
};

Result<PreparedCloud> prepare(std::span<const Vec3> points, const PrimitiveFitOptions& options) {
    if (points.empty())
        return makeError(ErrorKind::Processing, "", "", "no points to fit a primitive to", "too-few-points");
    Aabb box;
    for (Vec3 p : points) {
        if (!isFinite(p))
            return makeError(ErrorKind::Processing, "", "", "a point coordinate is not finite", "non-finite");
        box.add(p);
    }
    PreparedCloud out;
    out.origin = box.center();
    out.size = box.diagonal();
    out.local.reserve(points.size());
    double max_abs = 0;
    for (Vec3 p : points) {
        out.local.push_back(p - out.origin);
        max_abs = std::max(
            {max_abs, std::fabs(out.local.back().x), std::fabs(out.local.back().y), std::fabs(out.local.back().z)});
    }
    out.margin = 8 * DBL_EPSILON * (max_abs + out.size);
    // The hull of the points as given (the one cook builds and may hand in), its vertices then shifted: hulling
    // the shifted copy instead can differ for nearly flat sets (seen on RiggedSimple's Bone.001: 4 vertices
    // instead of 32, which made the sphere 1.8x too large).
    const ConvexHull* hull = options.full_hull && !options.full_hull->vertices.empty() ? options.full_hull : nullptr;
    Result<ConvexHull> built = ConvexHull{};
    if (!hull) {
        built = buildFullHull(points);
        if (built.ok()) hull = &*built;
    }
    if (hull) {
        for (Vec3 v : hull->vertices)
            out.candidates.push_back(v - out.origin);
        out.faces = hull->planes;  // only the unit normals are used
        out.face_area.reserve(hull->faces.size());
        out.face_point.reserve(hull->faces.size());
        for (const auto& face : hull->faces) {
            Vec3 area;
            const Vec3 a = face.empty() ? Vec3{} : out.candidates[static_cast<size_t>(face[0])];
            for (size_t k = 1; k + 1 < face.size(); ++k)
                area += cross(out.candidates[static_cast<size_t>(face[k])] - a,
                              out.candidates[static_cast<size_t>(face[k + 1])] - a) *
                        0.5;
            out.face_vertices.push_back(face);
            out.face_area.push_back(area);
            out.face_point.push_back(a);
        }
    } else {
        out.candidates = out.local;
    }
    return out;
}

// ---- signed distances (local frames) ------------------------------------------------------------------------

double boxDistanceLocal(Vec3 q, Vec3 h) {
    const Vec3 d{std::fabs(q.x) - h.x, std::fabs(q.y) - h.y, std::fabs(q.z) - h.z};
    const Vec3 outside{std::max(d.x, 0.0), std::max(d.y, 0.0), std::max(d.z, 0.0)};
    return length(outside) + std::min(std::max({d.x, d.y, d.z}), 0.0);
}

// Hull of the disk (0, r1) and the disk (len, r2) on the axis of the meridian half-plane, point (t, rho).
double roundConeDistance(double t, double rho, double len, double r1, double r2) {
    if (len <= 0) return std::hypot(t, rho) - std::max(r1, r2);
    const double s = (r1 - r2) / len;
    if (s >= 1) return std::hypot(t, rho) - r1;  // the bottom ball holds the top one
    if (s <= -1) return std::hypot(t - len, rho) - r2;
    const double c = std::sqrt(1 - s * s);
    const double k = -s * rho + c * t;  // coordinate along the tangent line
    if (k < 0) return std::hypot(t, rho) - r1;
    if (k > c * len) return std::hypot(t - len, rho) - r2;
    return c * rho + s * t - r1;
}

// The shape's frame: points' frame -> local coordinates q = R^T (p - centre).
Vec3 toLocal(Vec3 center, Quat rotation, Vec3 p) {
    const Mat3 r = quatToMatrix(rotation);
    const Vec3 d = p - center;
    return {dot(column(r, 0), d), dot(column(r, 1), d), dot(column(r, 2), d)};
}

// ---- 2-D minimal enclosing circle ---------------------------------------------------------------------------

struct Circle {  // the centre; meridian measures the radius over every point
    double x = 0, y = 0;
};

// The minimal enclosing circle of 2-D points in double (the iterative form of Welzl's algorithm, de Berg et al.'s
// MiniDisc: correct for any order, expected linear for a random one), not CGAL's Min_sphere_of_spheres_d: for the
// 8-400 points of an axis evaluation CGAL's general (ball) algorithm cost 20-25% of a capsule fit. The axis search
// evaluates hundreds of nearby axes whose circles have nearly the same support, so the points of the previous
// call's support are visited first (`warm`, reset by every fit so a fit never depends on another): the first
// circle then holds nearly every point and the loops rarely restart. A point counts as inside within 1e-12 of r^2
// (rounding; meridian measures the radius over every point), and the centre is recomputed from the
// support sorted by index, so it is a function of the support set, not of the visiting order. Nearly collinear
// triples (only reached through rounding) take the widest pair's circle. Failure cases: none (an empty set gives
// the circle 0 at the origin).
struct CircleWarmStart {
    std::array<int, 3> support{};
    int count = 0;
};
thread_local CircleWarmStart t_circle_warm;

void resetCircleWarmStart() { t_circle_warm = {}; }

struct Disk {
    double x = 0, y = 0, r2 = 0;
};

Disk diskOf(const std::array<double, 2>& a, const std::array<double, 2>& b) {
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    return {a[0] + 0.5 * dx, a[1] + 0.5 * dy, 0.25 * (dx * dx + dy * dy)};
}

Disk diskOf(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
    const double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
    const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    const double d = 2 * (bx * cy - by * cx);
    const double bc2 = (cx - bx) * (cx - bx) + (cy - by) * (cy - by);
    if (!(std::fabs(d) > 1e-12 * std::sqrt(std::max({b2, c2, bc2})) * std::sqrt(std::min({b2, c2, bc2})))) {
        // Collinear to rounding: the circle on the widest pair (the others lie between, to rounding).
        if (b2 >= c2 && b2 >= bc2) return diskOf(a, b);
        if (c2 >= bc2) return diskOf(a, c);
        return diskOf(b, c);
    }
    const double ux = (cy * b2 - by * c2) / d, uy = (bx * c2 - cx * b2) / d;
    return {a[0] + ux, a[1] + uy, ux * ux + uy * uy};
}

// The tapered fit's circle: CGAL's Min_sphere_of_spheres_d, as before this double Welzl existed. The tapered
// capsule's axis search is chaotic: with the double Welzl (the same circles to rounding) one corpus body's tapered
// capsule came out 4.3% larger, another 0.03%, 12 up to 2.3e-5 larger and 15 at most 8e-7 smaller. So it keeps
// CGAL's exact bits and with them every tapered volume it found before. The capsule fit uses minCircle below (on
// the corpus its volumes moved by rounding: at most 1.3e-15 relative larger, 5e-9 smaller). Set for the duration
// of one tapered fit (CircleMode).
thread_local bool t_cgal_circle = false;

struct CircleMode {
    bool saved;
    explicit CircleMode(bool cgal) : saved(t_cgal_circle) { t_cgal_circle = cgal; }
    ~CircleMode() { t_cgal_circle = saved; }
    CircleMode(const CircleMode&) = delete;
    CircleMode& operator=(const CircleMode&) = delete;
};

Circle minCircleCgal(const std::vector<std::array<double, 2>>& pts) {
    thread_local std::vector<Traits2::Sphere> spheres;  // scratch, reused: the axis search calls this ~500 times
    spheres.clear();
    for (const auto& p : pts)
        spheres.emplace_back(K::Point_2(p[0], p[1]), 0.0);
    thread_local MinBall2 ball;  // reused (set = clear + insert: the state of a new one), not reallocated per call
    ball.set(spheres.begin(), spheres.end());
    Circle c;
    auto it = ball.center_cartesian_begin();
    c.x = *it++;
    c.y = *it;
    return c;
}

Circle minCircle(const std::vector<std::array<double, 2>>& pts) {
    if (t_cgal_circle) return minCircleCgal(pts);
    const int n = static_cast<int>(pts.size());
    if (n == 0) return {};
    thread_local std::vector<int> order;
    order.clear();
    CircleWarmStart& warm = t_circle_warm;
    // The warm support (distinct indices below n), then every other index in order.
    int lead = 0;
    std::array<int, 3> warm_ids{-1, -1, -1};
    for (int k = 0; k < warm.count; ++k)
        if (const int s = warm.support[static_cast<size_t>(k)]; s < n) warm_ids[static_cast<size_t>(lead++)] = s;
    order.insert(order.end(), warm_ids.begin(), warm_ids.begin() + lead);
    for (int i = 0; i < n; ++i)
        if (i != warm_ids[0] && i != warm_ids[1] && i != warm_ids[2]) order.push_back(i);
    auto outside = [&](const Disk& d, int i) {
        const double dx = pts[static_cast<size_t>(i)][0] - d.x, dy = pts[static_cast<size_t>(i)][1] - d.y;
        return dx * dx + dy * dy > d.r2 * (1 + 1e-12);
    };
    auto at = [&](int i) -> const std::array<double, 2>& { return pts[static_cast<size_t>(i)]; };
    std::array<int, 3> support{order[0], 0, 0};
    int count = 1;
    Disk disk{at(order[0])[0], at(order[0])[1], 0};
    for (int i = 1; i < n; ++i) {
        const int pi = order[static_cast<size_t>(i)];
        if (!outside(disk, pi)) continue;
        disk = {at(pi)[0], at(pi)[1], 0};
        support = {pi, 0, 0};
        count = 1;
        for (int j = 0; j < i; ++j) {
            const int pj = order[static_cast<size_t>(j)];
            if (!outside(disk, pj)) continue;
            disk = diskOf(at(pi), at(pj));
            support = {pi, pj, 0};
            count = 2;
            for (int k = 0; k < j; ++k) {
                const int pk = order[static_cast<size_t>(k)];
                if (!outside(disk, pk)) continue;
                disk = diskOf(at(pi), at(pj), at(pk));
                support = {pi, pj, pk};
                count = 3;
            }
        }
    }
    for (int a = 1; a < count; ++a)  // sort the (at most 3) support indices
        for (int b = a; b > 0 && support[static_cast<size_t>(b)] < support[static_cast<size_t>(b - 1)]; --b)
            std::swap(support[static_cast<size_t>(b)], support[static_cast<size_t>(b - 1)]);
    if (count == 2) disk = diskOf(at(support[0]), at(support[1]));
    if (count == 3) disk = diskOf(at(support[0]), at(support[1]), at(support[2]));
    warm.support = support;
    warm.count = count;
    Circle c;
    c.x = disk.x;
    c.y = disk.y;
    return c;
}
// ---- capsule for a fixed axis -------------------------------------------------------------------------------

struct AxisFit {
    double volume = HUGE_VAL;
    Vec3 axis, e1, e2;      // right-handed (e1, axis, e2)
    double cx = 0, cy = 0;  // the axis line's offset along e1, e2
    double lo = 0, hi = 0;  // the segment (capsule) or the two centres (tapered) along the axis
    double r_lo = 0, r_hi = 0;
};

double capsuleVolume(double len, double r) { return kPi * r * r * len + 4.0 / 3.0 * kPi * r * r * r; }

// Volume of the hull of the ball (0, r1) and the ball (len, r2); see shape_mass.cpp for the derivation.
double taperedVolume(double len, double r1, double r2) {
    if (len <= 0 || std::fabs(r1 - r2) >= len) {
        const double r = std::max(r1, r2);
        return 4.0 / 3.0 * kPi * r * r * r;
    }
    const double s = (r1 - r2) / len, c2 = 1 - s * s;
    const double h1 = r1 * (1 + s), h2 = r2 * (1 - s);  // cap heights
    const double cap1 = kPi * h1 * h1 * (3 * r1 - h1) / 3, cap2 = kPi * h2 * h2 * (3 * r2 - h2) / 3;
    const double a = r1 * std::sqrt(c2), b = r2 * std::sqrt(c2), l = len * c2;
    return cap1 + cap2 + kPi * l * (a * a + a * b + b * b) / 3;
}

// The meridian coordinates (t along the axis, rho from the line) of the candidates for an axis; the line passes
// through the centre of the projection's minimal enclosing circle.
struct Meridian {
    std::vector<double> t, rho;
    double r0 = 0;
};

// Fills `out` (its storage reused across calls: the axis search makes hundreds).
void meridian(std::span<const Vec3> pts, AxisFit& f, Meridian& out) {
    completeFrame(f.axis, f.e1, f.e2);
    thread_local std::vector<std::array<double, 2>> proj;
    thread_local std::vector<double> t, rho;
    thread_local std::vector<int> order, chain;
    proj.resize(pts.size());
    t.resize(pts.size());
    rho.resize(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
        proj[i] = {dot(pts[i], f.e1), dot(pts[i], f.e2)};
        t[i] = dot(pts[i], f.axis);
    }
    const Circle c = minCircle(proj);
    f.cx = c.x;
    f.cy = c.y;
    // The radius is the largest distance from the centre (sqrt is monotone and correctly rounded, so this is the
    // square root of the largest squared distance, bit for bit).
    double r0 = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
        const double dx = proj[i][0] - c.x, dy = proj[i][1] - c.y;
        rho[i] = std::sqrt(dx * dx + dy * dy);
        r0 = std::max(r0, rho[i]);
    }
    // Only the upper convex hull of the (t, rho) points matters: the shape's meridian section is convex and
    // symmetric about the axis, so containing those vertices contains every (t, +-rho). Monotone chain over t.
    // The order is a strict total order (t, then rho descending, then index), so the sorted result is unique; it
    // is sorted by insertion from the previous call's order, which is nearly sorted for the next (nearby) axis of
    // the search (identity when the point count changed).
    auto before = [&](int a, int b) {
        if (t[a] != t[b]) return t[a] < t[b];
        if (rho[a] != rho[b]) return rho[a] > rho[b];
        return a < b;
    };
    if (order.size() != pts.size()) {
        order.resize(pts.size());
        for (size_t i = 0; i < order.size(); ++i)
            order[i] = static_cast<int>(i);
    }
    for (size_t i = 1; i < order.size(); ++i) {
        const int v = order[i];
        size_t j = i;
        for (; j > 0 && before(v, order[j - 1]); --j)
            order[j] = order[j - 1];
        order[j] = v;
    }
    chain.clear();
    for (int i : order) {
        if (!chain.empty() && t[chain.back()] == t[i]) continue;  // same t, smaller rho
        while (chain.size() >= 2) {
            const int a = chain[chain.size() - 2], b = chain.back();
            const double turn = (t[b] - t[a]) * (rho[i] - rho[a]) - (rho[b] - rho[a]) * (t[i] - t[a]);
            if (turn < 0) break;  // b stays a strict right turn (upper chain)
            chain.pop_back();
        }
        chain.push_back(i);
    }
    out.r0 = r0;
    out.t.clear();
    out.rho.clear();
    for (int i : chain) {
        out.t.push_back(t[i]);
        out.rho.push_back(rho[i]);
    }
}

// The shortest segment [lo, hi] on the line whose radius-r balls cover every point (r >= every rho).
// The chain's t increase strictly and 0 <= h <= r, so t_i + h_i >= t_i: once t_i reaches the least end found, no
// later point can lower it (and likewise from the top for the other end). The same minimum and maximum as
// visiting every point, from the ends' points only.
void segmentFor(const Meridian& m, double r, double& lo, double& hi) {
    double a = HUGE_VAL, b = -HUGE_VAL;
    const size_t n = m.t.size();
    for (size_t i = 0; i < n && m.t[i] < a; ++i)
        a = std::min(a, m.t[i] + std::sqrt(std::max(r * r - m.rho[i] * m.rho[i], 0.0)));
    for (size_t i = n; i > 0 && m.t[i - 1] > b; --i)
        b = std::max(b, m.t[i - 1] - std::sqrt(std::max(r * r - m.rho[i - 1] * m.rho[i - 1], 0.0)));
    if (a > b) a = b = 0.5 * (a + b);  // one ball suffices: any point of [b, a]; the middle
    lo = a;
    hi = b;
}

// Golden-section search for a minimum of f on [a, b] (one new evaluation per step, down to width `tol`), keeping
// the best value seen in (best_x, best_v) when it beats them (ties keep the earlier).
template <typename F>
void goldenSection(double a, double b, double tol, F f, double& best_x, double& best_v) {
    detail::GoldenBracket s(a, b, f);
    for (int it = 0; it < 80 && s.b - s.a > tol; ++it)
        s.step(f);
    if (s.v1 < best_v) best_v = s.v1, best_x = s.x1;
    if (s.v2 < best_v) best_v = s.v2, best_x = s.x2;
}

// `fine`: the 1-D searches down to 1e-12 relative (the final evaluation) instead of 1e-6 (inside the axis search).
// The capsule on the line of `f` (its frame set by meridian, whose result is `m`): fills its volume, segment and
// radius. `beat` (the tapered fit's taper on the same line): when lower bounds prove the capsule larger than it,
// the search stops and returns true (f is then not filled): the caller keeps the taper, as it would have after the
// full search. Otherwise false, with the same evaluations and bits as without `beat`.
bool capsuleRadius(const Meridian& m, bool fine, AxisFit& f, double beat = -HUGE_VAL) {
    double tmin = HUGE_VAL, tmax = -HUGE_VAL;
    for (double t : m.t)
        tmin = std::min(tmin, t), tmax = std::max(tmax, t);
    auto eval = [&](double r, double& lo, double& hi) {
        segmentFor(m, r, lo, hi);
        return capsuleVolume(hi - lo, r);
    };
    // The radius: r0 (the least possible), then larger radii when a shorter segment pays for them. At r_max the
    // middle ball alone covers everything, so the search interval holds every useful radius.
    const double r0 = m.r0;
    const double r_max = std::hypot(r0, 0.5 * (tmax - tmin));
    // Lower bounds of eval(r). Each end ball reaches at most r beyond its point, so the segment is at least
    // T - 2r long (T = tmax - tmin) and g(r) = pi r^2 max(T - 2r, 0) + 4/3 pi r^3 <= eval(r); g increases with r
    // (its derivative 2 pi r (T - r) > 0 below T/2, and the cube above). Sharper on a bracket [a, b]: the lowest
    // end ball reaches at most h_0(r) = sqrt(r^2 - rho_0^2) beyond the lowest chain point, likewise at the top,
    // and h grows with r, so eval(r) >= pi a^2 max(T - h_0(b) - h_n(b), 0) + 4/3 pi a^3 there.
    const double span_t = tmax - tmin;
    auto g = [&](double r) { return kPi * r * r * std::max(span_t - 2 * r, 0.0) + 4.0 / 3.0 * kPi * r * r * r; };
    auto bracket_bound = [&](double a, double b) {
        auto h = [&](size_t i) { return std::sqrt(std::max(b * b - m.rho[i] * m.rho[i], 0.0)); };
        const double len = std::max(span_t - h(0) - h(m.t.size() - 1), 0.0);
        return std::max(g(a), kPi * a * a * len + 4.0 / 3.0 * kPi * a * a * a);
    };
    const bool has_beat = beat > -HUGE_VAL;
    auto above_beat = [&](double bound) { return has_beat && bound * (1 - 1e-9) > beat; };  // 1e-9: rounding
    if (above_beat(g(r0))) return true;
    double best_r = r0, lo = 0, hi = 0;
    double best_v = eval(r0, lo, hi);
    // Once g(r) passes the best volume (by more than rounding: 1e-9 relative) no larger radius can win and the
    // samples stop: the same result as evaluating them. It fires when the extreme points lie near the axis (the
    // caps already touch them).
    auto beaten = [&](double r) { return g(r) > best_v * (1 + 1e-9); };
    constexpr int kSamples = 8;
    int best_k = 0;
    for (int k = 1; k <= kSamples; ++k) {
        const double r = r0 + (r_max - r0) * k / kSamples;
        if (beaten(r)) break;
        double l2 = 0, h2 = 0;
        const double v = eval(r, l2, h2);
        if (v < best_v) best_v = v, best_r = r, best_k = k;
    }
    // Golden section in the bracket around the best sample, skipped when the best sample is r0 and a radius just
    // above it is no better (the common case: then r0 is a local minimum).
    const double d = (r_max - r0) / kSamples;
    bool refine = r_max > r0;
    if (refine && best_k == 0) {
        double l2 = 0, h2 = 0;
        refine = !beaten(r0 + d / 64) && eval(r0 + d / 64, l2, h2) < best_v;
    }
    if (refine) {
        auto volume_at = [&](double r) {
            double l2 = 0, h2 = 0;
            return eval(r, l2, h2);
        };
        // goldenSection's steps, checking before each whether every value so far and the bound on the rest of the
        // bracket already exceed `beat`.
        detail::GoldenBracket s(r0 + d * std::max(best_k - 1, 0), r0 + d * std::min(best_k + 1, kSamples), volume_at);
        const double tol = (fine ? 1e-12 : 1e-6) * r_max;
        for (int it = 0; it < 80 && s.b - s.a > tol; ++it) {
            if (has_beat && best_v > beat && s.v1 > beat && s.v2 > beat && above_beat(bracket_bound(s.a, s.b)))
                return true;
            s.step(volume_at);
        }
        if (s.v1 < best_v) best_v = s.v1, best_r = s.x1;
        if (s.v2 < best_v) best_v = s.v2, best_r = s.x2;
    }
    eval(best_r, lo, hi);
    f.volume = best_v;
    f.lo = lo;
    f.hi = hi;
    f.r_lo = f.r_hi = best_r;
    return false;
}

AxisFit capsuleForAxis(std::span<const Vec3> pts, Vec3 axis, bool fine = true) {
    AxisFit f;
    f.axis = normalized(axis);
    thread_local Meridian m;
    meridian(pts, f, m);
    capsuleRadius(m, fine, f);
    return f;
}

// Tapered capsule on the fixed line of the capsule for `axis`. In the meridian half-plane (t along the axis, rho
// from it) the shape is the hull of two disks centred on the axis, both tangent to one line rho = alpha + beta t
// (the cone's side) and its mirror; the hull of two such inscribed disks is the union of every inscribed disk
// between them. So for a fixed side line, point i is covered iff the interval of centres c whose inscribed disk
// holds it, [lo_i, hi_i] (roots of (t_i - c)^2 + rho_i^2 = (alpha + beta c)^2 / (1 + beta^2)), meets [c1, c2]:
// the shortest choice is c1 = min hi_i, c2 = max lo_i, exactly as for the capsule (beta = 0). The best side
// line supports the points (a lower alpha shrinks every disk), so only its slope beta is searched: every edge
// slope of the meridian upper hull, then a golden-section search on the slope intervals beside the best one.
// The capsule (which may use a radius above the least, i.e. a side line that does not support) is kept when it
// is smaller.
AxisFit taperedForAxis(std::span<const Vec3> pts, Vec3 axis, bool fine = true) {
    thread_local Meridian m;
    AxisFit frame;
    frame.axis = normalized(axis);
    meridian(pts, frame, m);
    const size_t n = m.t.size();
    // The side line's offset alpha = max(rho_i - beta t_i) over the chain. Its edge slopes decrease strictly along
    // it (an upper hull without collinear vertices), so the maximum is at the vertex where they pass beta: found
    // by bisection (log n instead of n per slope; the slope scan below tries every edge slope). The same alphas
    // as the full scan on the corpus, bit for bit.
    thread_local std::vector<double> edge;
    edge.resize(n > 0 ? n - 1 : 0);
    for (size_t i = 0; i + 1 < n; ++i)
        edge[i] = (m.rho[i + 1] - m.rho[i]) / (m.t[i + 1] - m.t[i]);
    auto alpha_at = [&](double beta) {
        // The first edge whose slope is at most beta: the vertex it starts from is the support (the edges before
        // it rise faster than beta, those after slower); two vertices either side are taken too.
        size_t lo = 0, hi = edge.size();
        while (lo < hi) {
            const size_t mid = (lo + hi) / 2;
            if (edge[mid] > beta)
                lo = mid + 1;
            else
                hi = mid;
        }
        double alpha = -HUGE_VAL;
        for (size_t i = lo > 2 ? lo - 2 : 0, end = std::min(n, lo + 3); i < end; ++i)
            alpha = std::max(alpha, m.rho[i] - beta * m.t[i]);
        return alpha;
    };
    // Point i's disk-centre interval is [b - root, b + root] (b as below).
    auto root_at = [&](size_t i, double b, double q, double alpha) {
        const double c = q * (m.t[i] * m.t[i] + m.rho[i] * m.rho[i]) - alpha * alpha;
        return std::sqrt(std::max(b * b - c, 0.0));
    };
    // A lower bound of eval(beta) from the two extreme points alone: c1 = min(b_i + root_i) lies in
    // [b_0, b_0 + root_0] and c2 in [b_n - root_n, b_n] (b grows with i), the radius is linear in the centre, and
    // the hull of two balls grows with their distance and radii. 0 (no bound) when the two intervals may meet.
    auto lower_bound = [&](double beta) {
        const double alpha = alpha_at(beta), q = 1 + beta * beta, inv = 1 / std::sqrt(q);
        const double b0 = m.t[0] * q + alpha * beta, bn = m.t[n - 1] * q + alpha * beta;
        const double c1_hi = b0 + root_at(0, b0, q, alpha), c2_lo = bn - root_at(n - 1, bn, q, alpha);
        if (!(c2_lo > c1_hi)) return 0.0;
        auto radius = [&](double c) { return std::max(alpha + beta * c, 0.0) * inv; };
        return taperedVolume(c2_lo - c1_hi, std::min(radius(b0), radius(c1_hi)), std::min(radius(c2_lo), radius(bn)));
    };
    auto eval = [&](double beta, AxisFit* out) {
        const double alpha = alpha_at(beta);
        const double q = 1 + beta * beta, inv = 1 / std::sqrt(q);
        // As in segmentFor: b grows with t (q > 0) and root >= 0, so each end is found from its side's points only.
        double c1 = HUGE_VAL, c2 = -HUGE_VAL;
        auto root_at_i = [&](size_t i, double b) { return root_at(i, b, q, alpha); };
        for (size_t i = 0; i < n; ++i) {
            const double b = m.t[i] * q + alpha * beta;
            if (!(b < c1)) break;
            c1 = std::min(c1, b + root_at_i(i, b));
        }
        for (size_t i = n; i > 0; --i) {
            const double b = m.t[i - 1] * q + alpha * beta;
            if (!(b > c2)) break;
            c2 = std::max(c2, b - root_at_i(i - 1, b));
        }
        auto radius = [&](double c) { return std::max(alpha + beta * c, 0.0) * inv; };
        if (c1 > c2) {  // one inscribed disk holds everything: the smaller end of [c2, c1]
            const double c = beta > 0 ? c2 : (beta < 0 ? c1 : 0.5 * (c1 + c2));
            c1 = c2 = c;
        }
        const double r1 = radius(c1), r2 = radius(c2);
        const double v = taperedVolume(c2 - c1, r1, r2);
        if (out) {
            out->volume = v;
            out->lo = c1;
            out->hi = c2;
            out->r_lo = r1;
            out->r_hi = r2;
        }
        return v;
    };
    thread_local std::vector<double> slopes;
    slopes.assign(1, 0.0);
    for (size_t i = 0; i + 1 < n; ++i)
        if (m.t[i + 1] > m.t[i]) slopes.push_back((m.rho[i + 1] - m.rho[i]) / (m.t[i + 1] - m.t[i]));
    std::sort(slopes.begin(), slopes.end());
    slopes.erase(std::unique(slopes.begin(), slopes.end()), slopes.end());
    size_t best_k = 0;
    double best_beta = slopes[0], best_v = eval(slopes[0], nullptr);
    for (size_t k = 1; k < slopes.size(); ++k) {
        // Skipped when even its lower bound loses (by more than rounding): it could not have become the best.
        if (lower_bound(slopes[k]) > best_v * (1 + 1e-9)) continue;
        const double v = eval(slopes[k], nullptr);
        if (v < best_v) best_v = v, best_beta = slopes[k], best_k = k;
    }
    const double lo_end = slopes.front() - 1, hi_end = slopes.back() + 1;
    const double a0 = best_k > 0 ? slopes[best_k - 1] : lo_end, b0 = slopes[best_k];
    const double b1 = best_k + 1 < slopes.size() ? slopes[best_k + 1] : hi_end;
    auto volume_at = [&](double beta) { return eval(beta, nullptr); };
    const double tol = fine ? 1e-12 : 1e-6;
    goldenSection(a0, b0, tol, volume_at, best_beta, best_v);
    goldenSection(b0, b1, tol, volume_at, best_beta, best_v);
    AxisFit t = frame;
    eval(best_beta, &t);
    // The capsule on the same line (a radius above the least may beat every side line that supports the points),
    // its radius search stopped once bounds show it cannot beat the taper (the result is then the taper, as after
    // the whole search: every result bit for bit).
    AxisFit cap = frame;
    if (capsuleRadius(m, fine, cap, t.volume)) return t;
    return t.volume < cap.volume ? t : cap;
}

// Axis search: every start, then a compass search on the sphere of directions around the best two: 8 directions
// at the current step, the first that gains kMinGain taken, the step halved when none does, down to `stop` rad.
// Three rules cut evaluations that cannot change the result much:
//  - a flat poll stops the search: when no direction gains and none loses more than kFlatPoll (relative), the
//    minimum is reached to about that precision (for a locally quadratic function the remaining gain is at most
//    about the largest poll difference; for a cone-shaped minimum the differences grow with the step, so this
//    never fires early there);
//  - a cone: when two failed polls in a row (at s and s/2, the same axis) show every direction's rise halved with
//    the step to 1% (a sharp minimum at the axis, e.g. a symmetric body's principal axis), the step jumps to that
//    1% (or less: the deviation measured) of itself instead of halving through levels that would fail alike;
//  - creeping along a valley: after kCreepMoves moves at the same step (a narrow, curved valley the compass can
//    only zigzag along, seen on CesiumMan's thighs: 4,000 evaluations, the cap, at 1e-6 rad) a pattern move goes
//    on along the displacement of those moves, doubling while it gains. It only adds moves that gain.
// On the corpus the three give the same volumes to 1e-6 or smaller ones (bench_primitives --compare).
// `early`, when given, receives the result of the same search stopped once its step falls to kEarlyStop: the
// state it passes through then (a prefix of this search, so never smaller than the result; every later move only
// gains). The capsule stops there (below it the corpus capsules gain less than 1e-6 relative; 14% of the
// evaluations); the tapered capsule starts from the full-precision capsule, whose small differences its own search
// amplifies (a rounding-level change of the start moved one corpus body 4%).
constexpr double kFlatPoll = 1e-9;
constexpr int kCreepMoves = 8;
constexpr double kEarlyStop = 1e-7;
constexpr double kConeTolerance = 0.01;

template <typename FitAxis>
AxisFit searchAxis(const std::vector<Vec3>& starts, FitAxis fit, AxisFit* early = nullptr, double stop = 1e-8) {
    std::vector<AxisFit> fits;
    for (Vec3 s : starts)
        fits.push_back(fit(s));
    std::vector<int> order(fits.size());
    for (size_t i = 0; i < order.size(); ++i)
        order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return fits[a].volume < fits[b].volume; });
    AxisFit best = fits[order[0]];
    AxisFit best_early = best;
    for (size_t k = 0; k < std::min<size_t>(2, order.size()); ++k) {
        // The runner-up start only when it is within 25% of the best (else it rarely overtakes; halves the time).
        if (k == 1 && fits[order[1]].volume > 1.25 * fits[order[0]].volume) break;
        AxisFit cur = fits[order[k]];
        std::optional<AxisFit> cur_early;
        int evaluations = 0, moves_at_step = 0;
        Vec3 anchor = cur.axis;                         // where the moves at this step began
        std::array<double, 8> change{}, last_change{};  // each direction's relative volume change, this poll and last
        bool have_last = false;                         // last_change: a failed poll at twice this step, same axis
        for (double step = 0.1; step > stop && evaluations < kMaxEvaluations;) {
            if (step <= kEarlyStop && !cur_early) cur_early = cur;
            bool improved = false;
            double largest = -HUGE_VAL;  // the poll's largest relative volume change
            for (int j = 0; j < 8 && !improved; ++j) {
                const double a = kPi * j / 4;
                const Vec3 u = normalized(cur.axis + (cur.e1 * std::cos(a) + cur.e2 * std::sin(a)) * step);
                AxisFit f = fit(u);
                ++evaluations;
                change[static_cast<size_t>(j)] = (f.volume - cur.volume) / cur.volume;
                largest = std::max(largest, change[static_cast<size_t>(j)]);
                if (f.volume < cur.volume * (1 - kMinGain)) cur = f, improved = true;
            }
            if (!improved) {
                if (largest <= kFlatPoll) break;
                // A cone: every direction's rise halved with the step (to kConeTolerance), so the minimum is at the
                // axis to about that fraction of the step; the levels in between would fail the same way.
                double deviation = have_last ? 0 : HUGE_VAL;
                for (size_t j = 0; j < 8 && have_last; ++j)
                    deviation = change[j] > 0 && last_change[j] > 0
                                    ? std::max(deviation, std::fabs(2 * change[j] / last_change[j] - 1))
                                    : HUGE_VAL;
                if (deviation <= kConeTolerance) {
                    step *= std::max(deviation, 1e-6);
                    have_last = false;
                } else {
                    step *= 0.5;
                    last_change = change;
                    have_last = true;
                }
                moves_at_step = 0;
                anchor = cur.axis;
                continue;
            }
            have_last = false;
            if (++moves_at_step < kCreepMoves) continue;
            Vec3 d = cur.axis - anchor;
            for (int m = 0; m < 30 && evaluations < kMaxEvaluations; ++m, d = d * 2) {
                AxisFit f = fit(normalized(cur.axis + d));
                ++evaluations;
                if (!(f.volume < cur.volume * (1 - kMinGain))) break;
                cur = f;
            }
            moves_at_step = 0;
            anchor = cur.axis;
        }
        if (!cur_early) cur_early = cur;  // it ended before reaching that step
        if (cur.volume < best.volume) best = cur;
        if (cur_early->volume < best_early.volume) best_early = *cur_early;
    }
    if (early) *early = best_early;
    return best;
}

std::vector<Vec3> axisStarts(const PreparedCloud& p, const PrimitiveFitOptions& options) {
    std::vector<Vec3> starts;
    if (options.preferred_axis && isFinite(*options.preferred_axis) && length(*options.preferred_axis) > 0)
        starts.push_back(normalized(*options.preferred_axis));
    const Mat3 axes = principalAxes(covariance(p.candidates));
    for (int k = 0; k < 3; ++k)
        starts.push_back(column(axes, k));
    return starts;
}

// Shape frame with local Y = `axis`: columns (e1, axis, e2).
Quat frameQuat(const AxisFit& f) { return matrixToQuat(fromColumns(f.e1, f.axis, f.e2)); }

Vec3 lineCentre(const AxisFit& f, double t) { return f.e1 * f.cx + f.e2 * f.cy + f.axis * t; }

// The largest signed distance of any local point outside `shape` (0 when all are inside): what the fits grow by.
double excess(std::span<const Vec3> local, const Primitive& shape) {
    double worst = 0;
    for (Vec3 q : local)
        worst = std::max(worst, primitiveSignedDistance(shape, q));
    return worst;
}

// ---- box ----------------------------------------------------------------------------------------------------

double boxVolumeFor(std::span<const Vec3> pts, const Mat3& r, double eps) {
    const Vec3 a0 = column(r, 0), a1 = column(r, 1), a2 = column(r, 2);
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (Vec3 p : pts) {
        const double d[3] = {dot(p, a0), dot(p, a1), dot(p, a2)};
        for (int k = 0; k < 3; ++k)
            lo[k] = std::min(lo[k], d[k]), hi[k] = std::max(hi[k], d[k]);
    }
    // Every extent padded by eps (1e-9 of the size): a flat set's zero thickness is rounding noise, so without
    // the pad that noise, not the rectangle's area, would rank its frames; for a solid set the pad changes the
    // ranking by 1e-9 relative at most.
    return (hi[0] - lo[0] + eps) * (hi[1] - lo[1] + eps) * (hi[2] - lo[2] + eps);
}

// 2-D convex hull (Andrew's monotone chain), counter-clockwise, no collinear points, in place of `p`.
void hull2dInPlace(std::vector<std::array<double, 2>>& p) {
    std::sort(p.begin(), p.end());
    p.erase(std::unique(p.begin(), p.end()), p.end());
    if (p.size() < 3) return;
    auto turn = [](const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
    thread_local std::vector<std::array<double, 2>> h;
    h.resize(2 * p.size());
    size_t k = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && turn(h[k - 2], h[k - 1], p[i]) <= 0)
            --k;
        h[k++] = p[i];
    }
    for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && turn(h[k - 2], h[k - 1], p[i - 1]) <= 0)
            --k;
        h[k++] = p[i - 1];
    }
    p.assign(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(k - 1));
}

// The frame whose third axis is `n` and whose first is the edge direction of the minimum-area rectangle of the
// candidates projected onto the plane orthogonal to n. Rotating calipers: for each edge of the projection's hull
// (counter-clockwise, strictly convex) the extreme vertices along the edge and its inward normal only move forward
// as the edge does, so all edges cost O(h) together (the areas are the same as scanning every vertex per edge).
// `proj` is scratch space, reused across calls.
Mat3 bestFrameForNormal(std::span<const Vec3> pts, Vec3 n, std::vector<std::array<double, 2>>& proj) {
    Vec3 e1, e2;
    completeFrame(n, e1, e2);
    proj.resize(pts.size());
    for (size_t i = 0; i < pts.size(); ++i)
        proj[i] = {dot(pts[i], e1), dot(pts[i], e2)};
    hull2dInPlace(proj);
    const std::vector<std::array<double, 2>>& h = proj;
    const size_t m = h.size();
    double best_area = HUGE_VAL;
    double best_cos = 1, best_sin = 0;
    size_t iu1 = 0, iv1 = 0, iu0 = 0;  // caliper vertices: max along the edge, max across it, min along it
    bool started = false;
    for (size_t i = 0; i < m; ++i) {
        const auto& a = h[i];
        const auto& b = h[(i + 1) % m];
        double dx = b[0] - a[0], dy = b[1] - a[1];
        const double l = std::hypot(dx, dy);
        if (l == 0) continue;
        dx /= l, dy /= l;
        auto u = [&](size_t k) { return h[k % m][0] * dx + h[k % m][1] * dy; };
        auto v = [&](size_t k) { return -h[k % m][0] * dy + h[k % m][1] * dx; };
        if (!started) {  // the first edge: a full scan
            started = true;
            for (size_t k = 0; k < m; ++k) {
                if (u(k) > u(iu1)) iu1 = k;
                if (v(k) > v(iv1)) iv1 = k;
                if (u(k) < u(iu0)) iu0 = k;
            }
        } else {
            for (size_t s = 0; s < m && u(iu1 + 1) >= u(iu1); ++s)
                iu1 = (iu1 + 1) % m;
            for (size_t s = 0; s < m && v(iv1 + 1) >= v(iv1); ++s)
                iv1 = (iv1 + 1) % m;
            for (size_t s = 0; s < m && u(iu0 + 1) <= u(iu0); ++s)
                iu0 = (iu0 + 1) % m;
        }
        const double v0 = std::min(v(i), v(i + 1));  // the edge supports the polygon: the least v
        const double area = (u(iu1) - u(iu0)) * (v(iv1) - v0);
        if (area < best_area) best_area = area, best_cos = dx, best_sin = dy;
    }
    const Vec3 x = normalized(e1 * best_cos + e2 * best_sin);
    const Vec3 y = cross(n, x);
    return fromColumns(x, y, n);
}

// The hull's edges as (face, face) pairs, and the vertex pair of each (local candidate indices).
struct HullEdges {
    std::vector<std::array<int, 2>> faces, vertices;
};

HullEdges hullEdges(const PreparedCloud& p) {
    std::vector<std::array<int, 3>> half;  // (low vertex, high vertex, face)
    for (size_t f = 0; f < p.face_vertices.size(); ++f) {
        const auto& fv = p.face_vertices[f];
        for (size_t k = 0; k < fv.size(); ++k) {
            const int a = fv[k], b = fv[(k + 1) % fv.size()];
            half.push_back({std::min(a, b), std::max(a, b), static_cast<int>(f)});
        }
    }
    std::sort(half.begin(), half.end());
    HullEdges e;
    for (size_t i = 0; i + 1 < half.size(); ++i)
        if (half[i][0] == half[i + 1][0] && half[i][1] == half[i + 1][1]) {
            e.faces.push_back({half[i][2], half[i + 1][2]});
            e.vertices.push_back({half[i][0], half[i][1]});
            ++i;
        }
    return e;
}

// The outline vertices of the hull seen along `n`: both ends of every edge between a face facing n (n . n_f > 0)
// and one that does not, and every vertex of a face within 1e-9 of parallel to n (so rounding in that sign cannot
// lose an outline vertex). The faces facing n cover the projection, so the boundary of their union projects onto
// the projection's boundary: these vertices have the same 2-D hull as all of them, found from O(edges) work
// instead of sorting every vertex. `mark` is scratch (one flag per candidate).
void outlineVertices(const PreparedCloud& p, const HullEdges& edges, Vec3 n, std::vector<char>& front,
                     std::vector<char>& mark, std::vector<Vec3>& out) {
    const size_t nf = p.faces.size();
    front.resize(nf);
    mark.assign(p.candidates.size(), 0);
    out.clear();
    auto take = [&](int v) {
        if (!mark[static_cast<size_t>(v)])
            mark[static_cast<size_t>(v)] = 1, out.push_back(p.candidates[static_cast<size_t>(v)]);
    };
    for (size_t f = 0; f < nf; ++f) {
        const double d = dot(n, p.faces[f].normal);
        front[f] = d > 0;
        if (std::fabs(d) <= 1e-9)
            for (int v : p.face_vertices[f])
                take(v);
    }
    for (size_t e = 0; e < edges.faces.size(); ++e)
        if (front[static_cast<size_t>(edges.faces[e][0])] != front[static_cast<size_t>(edges.faces[e][1])]) {
            take(edges.vertices[e][0]);
            take(edges.vertices[e][1]);
        }
}

}  // namespace

// ---- public -------------------------------------------------------------------------------------------------

Mat3 quatToMatrix(Quat q) {
    const double x = q.x, y = q.y, z = q.z, w = q.w;
    Mat3 r;
    r.rows[0] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)};
    r.rows[1] = {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)};
    r.rows[2] = {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)};
    return r;
}

Quat matrixToQuat(const Mat3& r) {
    // Shepperd: pivot on the largest of w, x, y, z for accuracy.
    const double tr = r.rows[0][0] + r.rows[1][1] + r.rows[2][2];
    Quat q;
    if (tr >= r.rows[0][0] && tr >= r.rows[1][1] && tr >= r.rows[2][2]) {
        const double s = 2 * std::sqrt(std::max(1 + tr, 0.0));
        q = {(r.rows[2][1] - r.rows[1][2]) / s, (r.rows[0][2] - r.rows[2][0]) / s, (r.rows[1][0] - r.rows[0][1]) / s,
             s / 4};
    } else if (r.rows[0][0] >= r.rows[1][1] && r.rows[0][0] >= r.rows[2][2]) {
        const double s = 2 * std::sqrt(std::max(1 + r.rows[0][0] - r.rows[1][1] - r.rows[2][2], 0.0));
        q = {s / 4, (r.rows[0][1] + r.rows[1][0]) / s, (r.rows[0][2] + r.rows[2][0]) / s,
             (r.rows[2][1] - r.rows[1][2]) / s};
    } else if (r.rows[1][1] >= r.rows[2][2]) {
        const double s = 2 * std::sqrt(std::max(1 - r.rows[0][0] + r.rows[1][1] - r.rows[2][2], 0.0));
        q = {(r.rows[0][1] + r.rows[1][0]) / s, s / 4, (r.rows[1][2] + r.rows[2][1]) / s,
             (r.rows[0][2] - r.rows[2][0]) / s};
    } else {
        const double s = 2 * std::sqrt(std::max(1 - r.rows[0][0] - r.rows[1][1] + r.rows[2][2], 0.0));
        q = {(r.rows[0][2] + r.rows[2][0]) / s, (r.rows[1][2] + r.rows[2][1]) / s, s / 4,
             (r.rows[1][0] - r.rows[0][1]) / s};
    }
    const double l = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    q = {q.x / l, q.y / l, q.z / l, q.w / l};
    if (q.w < 0) q = {-q.x, -q.y, -q.z, -q.w};
    return q;
}

const char* primitiveTypeName(PrimitiveType type) {
    switch (type) {
        case PrimitiveType::Sphere:
            return "sphere";
        case PrimitiveType::Box:
            return "box";
        case PrimitiveType::Capsule:
            return "capsule";
        case PrimitiveType::TaperedCapsule:
            return "tapered-capsule";
    }
    return "sphere";
}

PrimitiveType primitiveType(const Primitive& shape) { return static_cast<PrimitiveType>(shape.index()); }

double primitiveVolume(const Primitive& shape) {
    struct V {
        double operator()(const SphereShape& s) const { return 4.0 / 3.0 * kPi * s.radius * s.radius * s.radius; }
        double operator()(const BoxShape& b) const {
            return 8 * b.half_extents.x * b.half_extents.y * b.half_extents.z;
        }
        double operator()(const CapsuleShape& c) const { return capsuleVolume(2 * c.half_height, c.radius); }
        double operator()(const TaperedCapsuleShape& c) const {
            return taperedVolume(2 * c.half_height, c.radius_bottom, c.radius_top);
        }
    };
    return std::visit(V{}, shape);
}

double primitiveSignedDistance(const Primitive& shape, Vec3 p) {
    struct D {
        Vec3 p;
        double operator()(const SphereShape& s) const { return length(p - s.center) - s.radius; }
        double operator()(const BoxShape& b) const {
            return boxDistanceLocal(toLocal(b.center, b.rotation, p), b.half_extents);
        }
        double operator()(const CapsuleShape& c) const {
            const Vec3 q = toLocal(c.center, c.rotation, p);
            const double y = std::clamp(q.y, -c.half_height, c.half_height);
            return std::hypot(q.x, q.y - y, q.z) - c.radius;
        }
        double operator()(const TaperedCapsuleShape& c) const {
            const Vec3 q = toLocal(c.center, c.rotation, p);
            return roundConeDistance(q.y + c.half_height, std::hypot(q.x, q.z), 2 * c.half_height, c.radius_bottom,
                                     c.radius_top);
        }
    };
    return std::visit(D{p}, shape);
}

double primitiveContainmentTolerance(std::span<const Vec3> points) {
    Aabb box;
    double max_abs = 0;
    for (Vec3 p : points) {
        box.add(p);
        max_abs = std::max({max_abs, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    }
    return 64 * DBL_EPSILON * (max_abs + box.diagonal());
}

PrimitiveContainment measurePrimitiveContainment(const Primitive& shape, std::span<const Vec3> points,
                                                 double tolerance) {
    PrimitiveContainment c;
    for (Vec3 p : points) {
        const double d = primitiveSignedDistance(shape, p);
        if (d > tolerance) ++c.points_outside;
        c.max_outside_distance = std::max(c.max_outside_distance, d);
    }
    return c;
}

Result<SphereShape> fitSphere(std::span<const Vec3> points, const PrimitiveFitOptions& options) {
    Result<PreparedCloud> prep = prepare(points, options);
    if (!prep) return prep.error();
    const PreparedCloud& p = *prep;
    std::vector<Traits3::Sphere> spheres;
    // All points, not only the hull's vertices: the ball is cheap (expected linear time) and then stays the
    // minimal one even when the hull of a nearly flat set is a sliver missing extreme points (buildFullHull did
    // that on RiggedSimple's Bone.001 shifted by its bounding-box centre: 4 vertices for a 32-gon).
    spheres.reserve(p.local.size());
    for (Vec3 q : p.local)
        spheres.emplace_back(K::Point_3(q.x, q.y, q.z), 0.0);
    MinBall3 ball(spheres.begin(), spheres.end());
    SphereShape local;
    auto it = ball.center_cartesian_begin();
    local.center.x = *it++;
    local.center.y = *it++;
    local.center.z = *it;
    local.radius = 0;
    for (Vec3 q : p.local)
        local.radius = std::max(local.radius, length(q - local.center));
    local.radius += p.margin;
    return SphereShape{p.origin + local.center, local.radius};
}

Result<BoxShape> fitBox(std::span<const Vec3> points, const PrimitiveFitOptions& options) {
    (void)options;
    Result<PreparedCloud> prep = prepare(points, options);
    if (!prep) return prep.error();
    const PreparedCloud& p = *prep;
    const std::span<const Vec3> pts = p.candidates;
    const double eps = 1e-9 * p.size;
    std::vector<Mat3> frames{Mat3::identity(), principalAxes(covariance(pts))};
    std::vector<std::array<double, 2>> scratch;
    if (p.faces.empty()) frames.push_back(bestFrameForNormal(pts, column(frames[1], 2), scratch));  // flat: its normal
    Mat3 best = frames[0];
    double best_v = boxVolumeFor(pts, best, eps);
    for (size_t i = 1; i < frames.size(); ++i) {
        const double v = boxVolumeFor(pts, frames[i], eps);
        if (v < best_v) best_v = v, best = frames[i];
    }
    // The hull-face frames, each costing a 2-D hull of the projection, in the order of a lower bound on their box
    // volume, stopping once that bound passes the best box: the same box as trying every face in face order (the
    // earliest face wins ties, as before). The bound: the extent along the normal from the face's own plane to the
    // least of a few extreme vertices, times the projection's area by Cauchy's formula (half the sum of |a_f . n|
    // over the faces' vector areas a_f) with the faces summed in direction bins first (triangle inequality: never
    // above the area). Each box's rectangle holds the projection and its depth the extent, so the bound is below
    // its volume; the 1e-9 slack covers rounding.
    if (!p.faces.empty() && p.faces.size() <= 48) {  // few faces: every one, in face order (the bound costs more)
        for (const Plane& f : p.faces) {
            const Mat3 r = bestFrameForNormal(pts, f.normal, scratch);
            const double v = boxVolumeFor(pts, r, eps);
            if (v < best_v) best_v = v, best = r;
        }
    } else if (!p.faces.empty()) {
        constexpr int kBins = 64;
        const double golden = kPi * (3 - std::sqrt(5.0));
        std::array<Vec3, kBins> bin_dir;
        for (int i = 0; i < kBins; ++i) {
            const double y = 1 - 2 * (i + 0.5) / kBins, r = std::sqrt(std::max(0.0, 1 - y * y));
            bin_dir[static_cast<size_t>(i)] = {r * std::cos(golden * i), y, r * std::sin(golden * i)};
        }
        std::array<Vec3, kBins> bin_area{};
        for (size_t f = 0; f < p.faces.size(); ++f) {
            size_t best_bin = 0;
            double best_dot = -HUGE_VAL;
            for (size_t b = 0; b < kBins; ++b)
                if (const double d = dot(p.faces[f].normal, bin_dir[b]); d > best_dot) best_dot = d, best_bin = b;
            bin_area[best_bin] += p.face_area[f];
        }
        std::vector<Vec3> extremes;  // the vertices extreme along +- every bin direction
        for (const Vec3& d : bin_dir) {
            size_t lo = 0, hi = 0;
            for (size_t k = 1; k < pts.size(); ++k) {
                if (dot(pts[k], d) < dot(pts[lo], d)) lo = k;
                if (dot(pts[k], d) > dot(pts[hi], d)) hi = k;
            }
            extremes.push_back(pts[lo]);
            extremes.push_back(pts[hi]);
        }
        std::vector<std::pair<double, size_t>> order;
        order.reserve(p.faces.size());
        for (size_t f = 0; f < p.faces.size(); ++f) {
            const Vec3 n = p.faces[f].normal;
            double area = 0;
            for (const Vec3& a : bin_area)
                area += std::fabs(dot(a, n));
            const double top = dot(n, p.face_point[f]);
            double bottom = top;
            for (const Vec3& e : extremes)
                bottom = std::min(bottom, dot(n, e));
            order.emplace_back(0.5 * area * (top - bottom), f);
        }
        std::sort(order.begin(), order.end());
        const HullEdges edges = hullEdges(p);
        std::vector<char> front, mark;
        std::vector<Vec3> outline;
        size_t best_face = SIZE_MAX;  // frames before the faces win ties over every face
        for (const auto& [bound, f] : order) {
            if (bound * (1 - 1e-9) > best_v) break;
            outlineVertices(p, edges, p.faces[f].normal, front, mark, outline);
            const Mat3 r = bestFrameForNormal(outline, p.faces[f].normal, scratch);
            const double v = boxVolumeFor(pts, r, eps);
            if (v < best_v || (v == best_v && best_face != SIZE_MAX && f < best_face))
                best_v = v, best = r, best_face = f;
        }
    }
    // Local refinement: rotations about each of the box's own axes, halving the angle when nothing improves.
    // Each trial rotates `best` by at most `step`, which moves every projection p . a by at most |p| step, so only
    // the vertices within 2 R step (R = the largest |p|, plus a rounding margin) of one of the box's six faces in
    // `best` can be extreme in a trial: the trials run over those alone (the same extremes, so the same volumes as
    // over every vertex), re-selected whenever `best` or the step changes. Skipped when the box already has the
    // hull's own volume (to 1e-13): no rotation can be smaller.
    double radius = 0;
    for (Vec3 q : pts)
        radius = std::max(radius, length(q));
    double hull_volume = 0;  // divergence theorem over the faces
    for (size_t f = 0; f < p.face_area.size(); ++f)
        hull_volume += dot(p.face_area[f], p.face_point[f]) / 3;
    const double unpadded = boxVolumeFor(pts, best, 0);
    const bool exact = !p.face_area.empty() && unpadded <= hull_volume * (1 + 1e-13);
    std::vector<Vec3> active;
    auto select = [&](double step) {
        const double band = 2.02 * radius * step + 1e-12 * (radius + p.size);
        const Vec3 a[3] = {column(best, 0), column(best, 1), column(best, 2)};
        double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
        for (Vec3 q : pts)
            for (int k = 0; k < 3; ++k)
                lo[k] = std::min(lo[k], dot(q, a[k])), hi[k] = std::max(hi[k], dot(q, a[k]));
        active.clear();
        for (Vec3 q : pts)
            for (int k = 0; k < 3; ++k) {
                const double d = dot(q, a[k]);
                if (d <= lo[k] + band || d >= hi[k] - band) {
                    active.push_back(q);
                    break;
                }
            }
    };
    int evaluations = 0;
    for (double step = 0.05; !exact && step > 1e-10 && evaluations < kMaxEvaluations;) {
        select(step);
        bool improved = false;
        const double cosine[2] = {std::cos(step), std::cos(-step)}, sine[2] = {std::sin(step), std::sin(-step)};
        for (int k = 0; k < 3 && !improved; ++k)
            for (int sign = 0; sign < 2; ++sign) {
                const Mat3 r = rotateLocal(best, k, cosine[sign], sine[sign]);
                const double v = boxVolumeFor(active, r, eps);
                ++evaluations;
                if (v < best_v * (1 - kMinGain)) {
                    best_v = v, best = r, improved = true;
                    break;
                }
            }
        if (!improved) step *= 0.5;
    }
    // The box of ALL points in that frame.
    const Vec3 a[3] = {column(best, 0), column(best, 1), column(best, 2)};
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (Vec3 q : p.local)
        for (int k = 0; k < 3; ++k)
            lo[k] = std::min(lo[k], dot(q, a[k])), hi[k] = std::max(hi[k], dot(q, a[k]));
    BoxShape box;
    box.rotation = matrixToQuat(best);
    Vec3 centre_local =
        a[0] * (0.5 * (lo[0] + hi[0])) + a[1] * (0.5 * (lo[1] + hi[1])) + a[2] * (0.5 * (lo[2] + hi[2]));
    box.half_extents = {0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1]), 0.5 * (hi[2] - lo[2])};
    box.center = centre_local;
    // The quaternion rounds the frame: measure the real excess in the written frame and grow by it.
    const double grow = excess(p.local, Primitive{box}) + p.margin;
    box.half_extents = box.half_extents + Vec3{grow, grow, grow};
    box.center = p.origin + centre_local;
    return box;
}

namespace {

template <typename FitAxis>
AxisFit fitRound(const PreparedCloud& p, const PrimitiveFitOptions& options, FitAxis fit, AxisFit* early = nullptr) {
    return searchAxis(axisStarts(p, options), fit, early);
}

}  // namespace

namespace {

// fitCapsule on prepared points (its circle: minCircle's double Welzl).
CapsuleShape capsuleFor(const PreparedCloud& p, const PrimitiveFitOptions& options) {
    resetCircleWarmStart();
    const std::span<const Vec3> pts = p.candidates;
    // The search stopped at kEarlyStop (the tapered fit runs the same search further, on CGAL's circle).
    const std::vector<Vec3> starts = axisStarts(p, options);
    AxisFit f = searchAxis(
        starts, [&](Vec3 u) { return capsuleForAxis(pts, u, false); }, nullptr, kEarlyStop);
    if (AxisFit g = capsuleForAxis(pts, f.axis); g.volume <= f.volume) f = g;  // the final, fine evaluation
    CapsuleShape c;
    c.rotation = frameQuat(f);
    c.center = lineCentre(f, 0.5 * (f.lo + f.hi));
    c.half_height = 0.5 * (f.hi - f.lo);
    c.radius = f.r_lo;
    c.radius += excess(p.local, Primitive{c}) + p.margin;
    c.center = c.center + p.origin;
    return c;
}

}  // namespace

Result<CapsuleShape> fitCapsule(std::span<const Vec3> points, const PrimitiveFitOptions& options) {
    Result<PreparedCloud> prep = prepare(points, options);
    if (!prep) return prep.error();
    return capsuleFor(*prep, options);
}

Result<TaperedCapsuleShape> fitTaperedCapsule(std::span<const Vec3> points, const PrimitiveFitOptions& options) {
    Result<PreparedCloud> prep = prepare(points, options);
    if (!prep) return prep.error();
    const PreparedCloud& p = *prep;
    const std::span<const Vec3> pts = p.candidates;
    // fitCapsule's capsule: the result is never larger (checked at the end).
    const CapsuleShape capsule = capsuleFor(p, options);
    // Everything below runs on CGAL's circle, which makes every evaluation, and so every tapered volume, the same
    // bits as before the capsule fit got its own circle (see t_cgal_circle).
    const CircleMode cgal_circle(true);
    // The axis search starts from the capsule's best axis as well as the usual starts. The capsule search runs to
    // full precision; its early result is the capsule this fit kept before (kept when it is the smallest of all).
    AxisFit early;
    AxisFit cap = fitRound(
        p, options, [&](Vec3 u) { return capsuleForAxis(pts, u, false); }, &early);
    if (AxisFit g = capsuleForAxis(pts, cap.axis); g.volume <= cap.volume) cap = g;
    if (AxisFit g = capsuleForAxis(pts, early.axis); g.volume <= early.volume) early = g;
    // Each tapered evaluation costs a capsule evaluation and more, so the search starts from the capsule's best axis
    // (the capsule search already tried the principal axes) and the preferred axis only.
    std::vector<Vec3> starts{cap.axis};
    if (options.preferred_axis && isFinite(*options.preferred_axis) && length(*options.preferred_axis) > 0)
        starts.push_back(normalized(*options.preferred_axis));
    AxisFit f = searchAxis(starts, [&](Vec3 u) { return taperedForAxis(pts, u, false); });
    if (AxisFit g = taperedForAxis(pts, f.axis); g.volume <= f.volume) f = g;
    if (!(f.volume <= cap.volume)) f = cap;      // never worse than the capsule
    if (!(f.volume <= early.volume)) f = early;  // nor than that search's earlier state
    TaperedCapsuleShape c;
    c.rotation = frameQuat(f);
    c.center = lineCentre(f, 0.5 * (f.lo + f.hi));
    c.half_height = 0.5 * (f.hi - f.lo);
    c.radius_bottom = f.r_lo;
    c.radius_top = f.r_hi;
    const double grow = excess(p.local, Primitive{c}) + p.margin;  // both radii: the Minkowski sum with a ball
    c.radius_bottom += grow;
    c.radius_top += grow;
    c.center = c.center + p.origin;
    if (primitiveVolume(Primitive{capsule}) < primitiveVolume(Primitive{c}))  // no taper beats fitCapsule's
        return TaperedCapsuleShape{capsule.center, capsule.rotation, capsule.half_height, capsule.radius,
                                   capsule.radius};
    return c;
}

Result<Primitive> fitPrimitive(PrimitiveType type, std::span<const Vec3> points, const PrimitiveFitOptions& options) {
    auto wrap = [](auto r) -> Result<Primitive> {
        if (!r) return r.error();
        return Primitive{*r};
    };
    switch (type) {
        case PrimitiveType::Sphere:
            return wrap(fitSphere(points, options));
        case PrimitiveType::Box:
            return wrap(fitBox(points, options));
        case PrimitiveType::Capsule:
            return wrap(fitCapsule(points, options));
        case PrimitiveType::TaperedCapsule:
            return wrap(fitTaperedCapsule(points, options));
    }
    return wrap(fitSphere(points, options));
}

}  // namespace proxycook
