// The seed talk's simplified hull: greedy, volume-maximising, with a vertex budget.
//
// Start from the largest tetrahedron (extreme pair, farthest from their line, farthest from that plane), then
// repeatedly add the point farthest above its face: the talk's "vertex that increases hull size the most". Unlike
// the talk's code and Bullet's HullLibrary (which rescan every point for every new face, O(n·c)), each outside
// point sits in the conflict list of one face and only the points of removed faces are re-examined. A max-heap of
// (distance, point) per face gives the next step; ties go to the lowest point index, so output is deterministic.
//
// Small budgets (<= 32 vertices) depend mostly on the first few choices, so they run the greedy from four starting
// tetrahedra (GreedyOptions::start, including Melax's FindSimplex directions from HullLibrary) and keep the largest
// volume; larger budgets run once, which keeps N = 64 on 1e5 points near 20 ms.
//
// Visibility (point strictly above a face) is always decided by the exact orient3d on the input coordinates, so
// the visible region is exactly the faces the point sees, the horizon is a simple loop and no fold or wrongly
// facing face can appear. The distances that rank candidates come free from orient3d's own floating-point terms
// (relative to a corner of the face, so far-from-origin data keeps its precision).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <string>
#include <utility>

#include "hull/budget_hulls.h"
#include "hull/predicates.h"

namespace proxycook {
namespace detail {
namespace {

struct Face {
    std::array<int, 3> v{};
    std::array<int, 3> nb{-1, -1, -1};
    // orient3d's own floating-point terms for this face (u = v1 - v0, w = v2 - v0 in input coordinates): the
    // cross product u x w and the sums of its products' magnitudes, so one test costs a subtraction and two dot
    // products, decides the exact sign by orient3d's error bound, and gives the distance for ranking for free.
    Vec3 cross_uv;
    Vec3 abs_products;
    bool filterable = false;    // no product of cross_uv underflowed (predicates.h): the error bound holds
    double inverse_length = 0;  // 1 / |u x w|, 0 for a face within rounding of degenerate
    std::vector<int> conflict;
    int best = -1;  // conflict point farthest above, lowest index on ties
    double best_distance = 0;
    bool alive = true;
};

struct HeapEntry {
    double distance;
    int point;
    int face;
};

// Max-heap on distance, then lowest point index, then lowest face.
struct HeapLess {
    bool operator()(const HeapEntry& a, const HeapEntry& b) const {
        if (a.distance != b.distance) return a.distance < b.distance;
        if (a.point != b.point) return a.point > b.point;
        return a.face > b.face;
    }
};

class GreedyBuilder {
public:
    GreedyBuilder(std::span<const Vec3> points, const GreedyOptions& options) : points_(points), options_(options) {}

    Result<GreedyHull> run();

private:
    std::span<const Vec3> points_;
    GreedyOptions options_;
    std::vector<Vec3> local_;  // points relative to the bounding-box centre
    Vec3 center_;
    std::vector<Face> faces_;
    std::priority_queue<HeapEntry, std::vector<HeapEntry>, HeapLess> heap_;
    std::vector<int> face_stamp_;  // per face: step number when tested visible (positive) or not (negative)
    std::vector<int> horizon_of_;  // per point: new face whose edge 0 starts at this point, for linking
    std::vector<char> used_;       // per point: is a hull vertex
    int vertex_count_ = 0;
    int step_ = 0;

    // Exact side of point p (> 0 strictly above), and its distance above the face for ranking.
    int classify(const Face& f, int p, double& distance) const {
        const Vec3 w = points_[p] - points_[f.v[0]];
        const double det = w.x * f.cross_uv.x + w.y * f.cross_uv.y + w.z * f.cross_uv.z;
        const double permanent =
            f.abs_products.x * std::fabs(w.x) + f.abs_products.y * std::fabs(w.y) + f.abs_products.z * std::fabs(w.z);
        distance = det * f.inverse_length;
        if (f.filterable && permanent >= detail::kOrient3dMinPermanent && permanent < HUGE_VAL) {
            const double bound = detail::kOrient3dErrBound * permanent;
            if (det > bound) return 1;
            if (-det > bound) return -1;
        }
        return detail::orient3dSlow(points_[f.v[0]], points_[f.v[1]], points_[f.v[2]], points_[p]);
    }
    int orientTarget(const Face& f) const {
        return orient3d(points_[f.v[0]], points_[f.v[1]], points_[f.v[2]], *options_.must_contain);
    }

    // Among `candidates`, the face that p is farthest above and exactly (strictly) above, first on ties; -1 when p
    // is above none. The exact sign is needed only for the farthest face when that one is clearly above.
    int farthestAbove(const std::vector<int>& candidates, int p, double& distance) const {
        const Vec3 q = points_[p];
        int best = -1;
        double best_distance = 0;
        for (int f : candidates) {
            const Face& face = faces_[f];
            const Vec3 w = q - points_[face.v[0]];
            const double d =
                (w.x * face.cross_uv.x + w.y * face.cross_uv.y + w.z * face.cross_uv.z) * face.inverse_length;
            if (best < 0 || d > best_distance) best = f, best_distance = d;
        }
        double d;
        if (best >= 0 && classify(faces_[best], p, d) > 0) {
            distance = d;
            return best;
        }
        // The farthest face is not certainly above: decide every face exactly.
        best = -1;
        for (int f : candidates) {
            if (classify(faces_[f], p, d) <= 0) continue;
            if (best < 0 || d > distance) best = f, distance = d;
        }
        return best;
    }
    int makeFace(int a, int b, int c);
    void assign(int face, int p, double d);
    void finishFace(int face);
    Status chooseTetrahedron(std::array<int, 4>& tet);
    void enlargeTetrahedron(std::array<int, 4>& tet) const;
    void melaxTetrahedron(std::array<int, 4>& tet) const;
    void addPoint(int face, int p);
    bool targetInside() const;
    Error degenerateError(const char* what, const char* code) const;
};

int GreedyBuilder::makeFace(int a, int b, int c) {
    Face f;
    f.v = {a, b, c};
    // The same expressions, in the same order, as orient3d(a, b, c, d) in predicates.h.
    const Vec3 u = points_[b] - points_[a], v = points_[c] - points_[a];
    const double uyvz = u.y * v.z, uzvy = u.z * v.y, uzvx = u.z * v.x, uxvz = u.x * v.z, uxvy = u.x * v.y,
                 uyvx = u.y * v.x;
    f.cross_uv = {uyvz - uzvy, uzvx - uxvz, uxvy - uyvx};
    f.abs_products = {std::fabs(uyvz) + std::fabs(uzvy), std::fabs(uzvx) + std::fabs(uxvz),
                      std::fabs(uxvy) + std::fabs(uyvx)};
    f.filterable = detail::crossProductsFilterable(u.x, u.y, u.z, v.x, v.y, v.z);
    const double len = length(f.cross_uv);
    // A new face is never degenerate exactly (its apex is strictly above the old face); a zero-length double
    // normal only means the three points are within rounding of collinear, and the face then ranks nothing.
    f.inverse_length = len > 0 ? 1 / len : 0;
    faces_.push_back(std::move(f));
    face_stamp_.push_back(0);
    return static_cast<int>(faces_.size()) - 1;
}

void GreedyBuilder::assign(int face, int p, double d) {
    Face& f = faces_[face];
    f.conflict.push_back(p);
    if (f.best < 0 || d > f.best_distance || (d == f.best_distance && p < f.best)) {
        f.best = p;
        f.best_distance = d;
    }
}

void GreedyBuilder::finishFace(int face) {
    const Face& f = faces_[face];
    if (f.best >= 0) heap_.push({f.best_distance, f.best, face});
}

Error GreedyBuilder::degenerateError(const char* what, const char* code) const {
    // Count distinct points to tell "too few points" from a flat cloud.
    std::vector<int> order(points_.size());
    for (size_t i = 0; i < order.size(); ++i)
        order[i] = static_cast<int>(i);
    auto key = [&](int i) { return std::array<double, 3>{points_[i].x, points_[i].y, points_[i].z}; };
    std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b) || (key(a) == key(b) && a < b); });
    size_t distinct = order.empty() ? 0 : 1;
    for (size_t i = 1; i < order.size(); ++i)
        if (!(points_[order[i]] == points_[order[i - 1]])) ++distinct;
    if (distinct < 4)
        return makeError(ErrorKind::Processing, {}, {},
                         "only " + std::to_string(distinct) + " distinct points; a hull needs at least 4",
                         "too-few-points");
    return makeError(ErrorKind::Processing, {}, {}, what, code);
}

Status GreedyBuilder::chooseTetrahedron(std::array<int, 4>& tet) {
    const int n = static_cast<int>(points_.size());
    // Extreme points along 13 directions (axes, face diagonals, body diagonals), lowest index on ties; the
    // farthest pair among them seeds the tetrahedron. Axes alone miss a box's corners when its faces bulge.
    static const std::array<Vec3, 13> kDirections{{{1, 0, 0},
                                                   {0, 1, 0},
                                                   {0, 0, 1},
                                                   {1, 1, 0},
                                                   {1, -1, 0},
                                                   {1, 0, 1},
                                                   {1, 0, -1},
                                                   {0, 1, 1},
                                                   {0, 1, -1},
                                                   {1, 1, 1},
                                                   {1, 1, -1},
                                                   {1, -1, 1},
                                                   {-1, 1, 1}}};
    std::array<int, 26> extreme{};
    std::array<double, 26> extreme_value{};
    for (int k = 0; k < 13; ++k) {
        extreme_value[2 * k] = extreme_value[2 * k + 1] = dot(kDirections[k], local_[0]);
    }
    for (int i = 1; i < n; ++i) {
        for (int k = 0; k < 13; ++k) {
            const double t = dot(kDirections[k], local_[i]);
            if (t < extreme_value[2 * k]) extreme_value[2 * k] = t, extreme[2 * k] = i;
            if (t > extreme_value[2 * k + 1]) extreme_value[2 * k + 1] = t, extreme[2 * k + 1] = i;
        }
    }
    double best = -1;
    // Start 1 seeds from the axis extremes only (Melax's and Quickhull's classic choice).
    const int seeds = options_.start == 1 ? 6 : 26;
    for (int i = 0; i < seeds; ++i)
        for (int j = i + 1; j < seeds; ++j) {
            const Vec3 d = local_[extreme[j]] - local_[extreme[i]];
            const double l = dot(d, d);
            const int lo = std::min(extreme[i], extreme[j]), hi = std::max(extreme[i], extreme[j]);
            if (l > best || (l == best && std::make_pair(lo, hi) < std::make_pair(tet[0], tet[1]))) {
                best = l;
                tet[0] = lo;
                tet[1] = hi;
            }
        }
    if (!(best > 0)) return degenerateError("all points coincide", "too-few-points");

    // Farthest from the line tet[0] tet[1].
    const Vec3 a = local_[tet[0]], axis = local_[tet[1]] - a;
    best = -1;
    tet[2] = -1;
    for (int i = 0; i < n; ++i) {
        const Vec3 c = cross(local_[i] - a, axis);
        const double l = dot(c, c);
        if (l > best) best = l, tet[2] = i;
    }
    auto collinear = [&](int i) {
        for (int ax = 0; ax < 3; ++ax)
            if (orient2dProjected(points_[tet[0]], points_[tet[1]], points_[i], ax) != 0) return false;
        return true;
    };
    // tet[2] < 0: every distance was NaN (products overflowed to infinities of both signs); search exactly.
    if (tet[2] < 0 || collinear(tet[2])) {
        tet[2] = -1;
        for (int i = 0; i < n && tet[2] < 0; ++i)
            if (!collinear(i)) tet[2] = i;
        if (tet[2] < 0) return degenerateError("all points are collinear", "collinear");
    }

    // Farthest from the plane of the first three.
    const Vec3 normal = cross(local_[tet[1]] - a, local_[tet[2]] - a);
    best = -1;
    tet[3] = -1;
    for (int i = 0; i < n; ++i) {
        const double l = std::fabs(dot(normal, local_[i] - a));
        if (l > best) best = l, tet[3] = i;
    }
    auto coplanar = [&](int i) { return orient3d(points_[tet[0]], points_[tet[1]], points_[tet[2]], points_[i]) == 0; };
    if (tet[3] < 0 || coplanar(tet[3])) {
        tet[3] = -1;
        for (int i = 0; i < n && tet[3] < 0; ++i)
            if (!coplanar(i)) tet[3] = i;
        if (tet[3] < 0) return degenerateError("all points are coplanar", "coplanar");
    }
    if (options_.start == 2) enlargeTetrahedron(tet);
    if (options_.start == 3) melaxTetrahedron(tet);
    return Ok{};
}

// Start 3: the seed talk's own simplex (Melax's FindSimplex in Bullet's HullLibrary): extremes along a slightly
// tilted z axis, then along a direction across that pair, then off their plane. Kept only if exactly
// non-degenerate; otherwise `tet` (start 0) stands.
void GreedyBuilder::melaxTetrahedron(std::array<int, 4>& tet) const {
    const int n = static_cast<int>(points_.size());
    // HullLibrary first scales the cloud into a unit box, so its directions act on box-relative coordinates.
    Aabb box;
    for (const Vec3& q : local_)
        box.add(q);
    const Vec3 e = box.extent();
    const Vec3 scale{e.x > 0 ? 1 / e.x : 1, e.y > 0 ? 1 / e.y : 1, e.z > 0 ? 1 / e.z : 1};
    auto scaled = [&](Vec3 q) { return Vec3{q.x * scale.x, q.y * scale.y, q.z * scale.z}; };
    auto extreme = [&](Vec3 dir) {
        int best = 0;
        double best_value = dot(dir, scaled(local_[0]));
        for (int i = 1; i < n; ++i) {
            const double t = dot(dir, scaled(local_[i]));
            if (t > best_value) best = i, best_value = t;
        }
        return best;
    };
    const Vec3 tilt{0.01, 0.02, 1};
    const int p0 = extreme(tilt), p1 = extreme(-tilt);
    if (p0 == p1) return;
    const Vec3 axis = scaled(local_[p0]) - scaled(local_[p1]);
    Vec3 across = cross(Vec3{1, 0.02, 0}, axis);
    const Vec3 other = cross(Vec3{-0.02, 1, 0}, axis);
    if (length(other) > length(across)) across = other;
    int p2 = extreme(across);
    if (p2 == p0 || p2 == p1) p2 = extreme(-across);
    if (p2 == p0 || p2 == p1) return;
    const Vec3 up = cross(scaled(local_[p2]) - scaled(local_[p0]), axis);
    int p3 = extreme(up);
    if (p3 == p0 || p3 == p1 || p3 == p2) p3 = extreme(-up);
    if (p3 == p0 || p3 == p1 || p3 == p2) return;
    if (orient3d(points_[p0], points_[p1], points_[p2], points_[p3]) == 0) return;
    tet = {p0, p1, p2, p3};
}

// Start 2: toward the largest tetrahedron, replacing each corner by the point farthest from the plane of the other
// three while that grows the volume (at most three rounds of 4 n dot products). A corner is only replaced when the
// result is exactly non-degenerate.
void GreedyBuilder::enlargeTetrahedron(std::array<int, 4>& tet) const {
    auto volume = [&](const std::array<int, 4>& t) {
        const Vec3 o = local_[t[0]];
        return std::fabs(dot(cross(local_[t[1]] - o, local_[t[2]] - o), local_[t[3]] - o));
    };
    double current = volume(tet);
    const int n = static_cast<int>(points_.size());
    for (int round = 0; round < 3; ++round) {
        bool improved = false;
        for (int k = 0; k < 4; ++k) {
            std::array<int, 4> trial = tet;
            const Vec3 o = local_[tet[(k + 1) % 4]];
            const Vec3 across = cross(local_[tet[(k + 2) % 4]] - o, local_[tet[(k + 3) % 4]] - o);
            double far = -1;
            for (int i = 0; i < n; ++i) {
                const double l = std::fabs(dot(across, local_[i] - o));
                if (l > far) far = l, trial[k] = i;
            }
            const double v = volume(trial);
            if (v > current &&
                orient3d(points_[trial[0]], points_[trial[1]], points_[trial[2]], points_[trial[3]]) != 0) {
                tet = trial;
                current = v;
                improved = true;
            }
        }
        if (!improved) break;
    }
}

bool GreedyBuilder::targetInside() const {
    for (const Face& f : faces_)
        if (f.alive && orientTarget(f) >= 0) return false;
    return true;
}

// Adds point p, which is strictly above `face`: removes every face p sees, fans the horizon to p, and hands the
// removed faces' conflict points to the new faces.
void GreedyBuilder::addPoint(int face, int p) {
    ++step_;
    std::vector<int> visible{face};
    face_stamp_[face] = step_;
    std::vector<std::pair<int, int>> horizon;  // (visible face, edge index) with a non-visible neighbour
    for (size_t k = 0; k < visible.size(); ++k) {
        const int f = visible[k];
        for (int e = 0; e < 3; ++e) {
            const int g = faces_[f].nb[e];
            if (face_stamp_[g] == step_) continue;
            if (face_stamp_[g] == -step_) {
                horizon.push_back({f, e});
                continue;
            }
            double unused;
            if (classify(faces_[g], p, unused) > 0) {
                face_stamp_[g] = step_;
                visible.push_back(g);
            } else {
                face_stamp_[g] = -step_;
                horizon.push_back({f, e});
            }
        }
    }

    // Fan: for horizon edge a->b of a visible face, the new face (a, b, p) keeps the edge's direction, so it is
    // counter-clockwise from outside; edge 0 borders the old neighbour, edges 1 (b->p) and 2 (p->a) the fan.
    std::vector<int> created;
    created.reserve(horizon.size());
    for (const auto& [f, e] : horizon) {
        const int a = faces_[f].v[e], b = faces_[f].v[(e + 1) % 3];
        const int g = faces_[f].nb[e];
        const int nf = makeFace(a, b, p);
        faces_[nf].nb[0] = g;
        for (int ge = 0; ge < 3; ++ge)
            if (faces_[g].nb[ge] == f && faces_[g].v[ge] == b) faces_[g].nb[ge] = nf;
        horizon_of_[a] = nf;
        created.push_back(nf);
    }
    for (int nf : created) {
        const int b = faces_[nf].v[1];
        const int next = horizon_of_[b];  // the new face whose edge 0 starts at b
        faces_[nf].nb[1] = next;
        faces_[next].nb[2] = nf;
    }
    face_stamp_.resize(faces_.size(), 0);
    used_[p] = 1;
    ++vertex_count_;

    // Redistribute: each point goes to the new face it is farthest above (exactly above), or is dropped as inside.
    for (int f : visible) {
        faces_[f].alive = false;
        std::vector<int> moving = std::move(faces_[f].conflict);
        faces_[f].conflict = {};
        for (int q : moving) {
            if (q == p) continue;
            double target_distance = 0;
            const int target = farthestAbove(created, q, target_distance);
            if (target >= 0) assign(target, q, target_distance);
        }
    }
    for (int nf : created)
        finishFace(nf);
}

Result<GreedyHull> GreedyBuilder::run() {
    for (const Vec3& p : points_)
        if (!isFinite(p))
            return makeError(ErrorKind::Processing, {}, {}, "a point has a NaN or infinite coordinate", "non-finite");
    if (points_.size() < 4)
        return makeError(ErrorKind::Processing, {}, {},
                         "only " + std::to_string(points_.size()) + " points; a hull needs at least 4",
                         "too-few-points");
    Aabb box;
    for (const Vec3& p : points_)
        box.add(p);
    center_ = box.center();
    local_.resize(points_.size());
    for (size_t i = 0; i < points_.size(); ++i)
        local_[i] = points_[i] - center_;
    horizon_of_.assign(points_.size(), -1);
    used_.assign(points_.size(), 0);

    std::array<int, 4> tet{};
    if (Status s = chooseTetrahedron(tet); !s) return s.error();
    int a = tet[0], b = tet[1], c = tet[2];
    const int d = tet[3];
    if (orient3d(points_[a], points_[b], points_[c], points_[d]) > 0) std::swap(b, c);
    // d is below (a, b, c); these four are counter-clockwise from outside.
    const std::array<std::array<int, 3>, 4> tri{{{a, b, c}, {a, d, b}, {b, d, c}, {c, d, a}}};
    for (const auto& t : tri)
        makeFace(t[0], t[1], t[2]);
    for (int f = 0; f < 4; ++f)
        for (int e = 0; e < 3; ++e) {
            const int u = faces_[f].v[e], w = faces_[f].v[(e + 1) % 3];
            for (int g = 0; g < 4; ++g)
                for (int ge = 0; ge < 3; ++ge)
                    if (faces_[g].v[ge] == w && faces_[g].v[(ge + 1) % 3] == u) faces_[f].nb[e] = g;
        }
    for (int v : tet)
        used_[v] = 1;
    const std::vector<int> first{0, 1, 2, 3};
    vertex_count_ = 4;
    for (int q = 0; q < static_cast<int>(points_.size()); ++q) {
        if (used_[q]) continue;
        double target_distance = 0;
        const int target = farthestAbove(first, q, target_distance);
        if (target >= 0) assign(target, q, target_distance);
    }
    for (int f = 0; f < 4; ++f)
        finishFace(f);

    GreedyHull out;
    if (options_.must_contain) {
        // Phase 1: grow toward the target until it is strictly inside, by the farthest point above any face that
        // does not yet have the target strictly below it.
        while (!targetInside()) {
            int best_face = -1;
            for (int f = 0; f < static_cast<int>(faces_.size()); ++f) {
                const Face& face = faces_[f];
                if (!face.alive || face.best < 0 || orientTarget(face) < 0) continue;
                if (best_face < 0 || face.best_distance > faces_[best_face].best_distance ||
                    (face.best_distance == faces_[best_face].best_distance && face.best < faces_[best_face].best))
                    best_face = f;
            }
            if (best_face < 0) break;  // the target is not strictly inside the points' hull
            addPoint(best_face, faces_[best_face].best);
        }
        out.contains_target = targetInside();
    }

    while (vertex_count_ < options_.max_vertices && !heap_.empty()) {
        const HeapEntry top = heap_.top();
        const Face& f = faces_[top.face];
        if (!f.alive || f.best != top.point) {  // stale entry
            heap_.pop();
            continue;
        }
        if (options_.stop_distance > 0 && top.distance < options_.stop_distance) break;
        heap_.pop();
        addPoint(top.face, top.point);
    }
    if (options_.must_contain && !out.contains_target) out.contains_target = targetInside();

    std::vector<int> index(faces_.size(), -1);
    for (size_t f = 0; f < faces_.size(); ++f)
        if (faces_[f].alive) {
            index[f] = static_cast<int>(out.triangles.size());
            out.triangles.push_back(faces_[f].v);
        }
    for (size_t f = 0; f < faces_.size(); ++f)
        if (faces_[f].alive)
            out.neighbors.push_back({index[faces_[f].nb[0]], index[faces_[f].nb[1]], index[faces_[f].nb[2]]});
    std::vector<char> seen(points_.size(), 0);
    for (const auto& t : out.triangles)
        for (int v : t)
            if (!seen[v]) seen[v] = 1, ++out.vertex_count;
    return out;
}

}  // namespace

Result<GreedyHull> growGreedyHull(std::span<const Vec3> points, const GreedyOptions& options) {
    GreedyBuilder builder(points, options);
    return builder.run();
}

PolygonMesh mergeCoplanar(std::span<const Vec3> points, const GreedyHull& hull) {
    const int nt = static_cast<int>(hull.triangles.size());
    // Union-find over triangles joined across exactly coplanar edges.
    std::vector<int> parent(nt);
    for (int t = 0; t < nt; ++t)
        parent[t] = t;
    auto find = [&](int t) {
        while (parent[t] != t)
            t = parent[t] = parent[parent[t]];
        return t;
    };
    for (int t = 0; t < nt; ++t) {
        const auto& v = hull.triangles[t];
        for (int e = 0; e < 3; ++e) {
            const int u = hull.neighbors[t][e];
            if (u < t) continue;
            // The neighbour's vertex opposite the shared edge.
            int opposite = -1;
            for (int w : hull.triangles[u])
                if (w != v[e] && w != v[(e + 1) % 3]) opposite = w;
            if (orient3d(points[v[0]], points[v[1]], points[v[2]], points[opposite]) == 0) {
                const int ra = find(t), rb = find(u);
                if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
            }
        }
    }
    // Boundary edges of each group, chained into one counter-clockwise cycle per group.
    std::map<int, std::map<int, int>> next_of;  // group -> (from vertex -> to vertex)
    for (int t = 0; t < nt; ++t) {
        const int g = find(t);
        auto& next = next_of[g];
        for (int e = 0; e < 3; ++e)
            if (find(hull.neighbors[t][e]) != g) next[hull.triangles[t][e]] = hull.triangles[t][(e + 1) % 3];
    }
    PolygonMesh mesh;
    for (const auto& [g, next] : next_of) {
        std::vector<int> cycle;
        const int start = next.begin()->first;
        int v = start;
        do {
            cycle.push_back(v);
            v = next.at(v);
        } while (v != start && cycle.size() <= next.size());
        mesh.polygons.push_back(std::move(cycle));
    }
    // Drop vertices that lie on fewer than three polygons: inside a merged polygon they are on none (already gone),
    // on a straight edge between two polygons they are on two.
    std::map<int, int> count;
    for (const auto& poly : mesh.polygons)
        for (int v : poly)
            ++count[v];
    for (auto& poly : mesh.polygons)
        std::erase_if(poly, [&](int v) { return count[v] < 3; });
    std::erase_if(mesh.polygons, [](const std::vector<int>& poly) { return poly.size() < 3; });
    return mesh;
}

ConvexHull toConvexHull(std::span<const Vec3> points, const PolygonMesh& mesh) {
    // The full hull's canonical form (full_hull.cpp), so equal point sets give equal bytes: vertices by (x, y, z),
    // polygons from their smallest vertex, sorted; planes by Newell's normal about the vertices' box centre.
    std::vector<int> used;
    for (const auto& poly : mesh.polygons)
        used.insert(used.end(), poly.begin(), poly.end());
    std::sort(used.begin(), used.end(), [&](int i, int j) {
        const Vec3 a = points[i], b = points[j];
        if (a == b) return i < j;
        if (a.x != b.x) return a.x < b.x;
        if (a.y != b.y) return a.y < b.y;
        return a.z < b.z;
    });
    used.erase(std::unique(used.begin(), used.end()), used.end());
    std::map<int, int> number;
    ConvexHull hull;
    for (size_t k = 0; k < used.size(); ++k) {
        number[used[k]] = static_cast<int>(k);
        hull.vertices.push_back(points[used[k]]);
    }
    for (const auto& poly : mesh.polygons) {
        std::vector<int> face;
        for (int v : poly)
            face.push_back(number[v]);
        std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());
        hull.faces.push_back(std::move(face));
    }
    std::sort(hull.faces.begin(), hull.faces.end());
    setNewellPlanes(hull);
    return hull;
}

void setNewellPlanes(ConvexHull& hull) {
    // Long double (64-bit mantissa on x86-64): a sliver face of an exact hull (three nearly collinear vertices) has
    // a normal that double arithmetic gets wrong by up to eps / sin(angle) — the talk's "skinny triangle with bad
    // normal". Eleven more bits keep such planes within 1e-12 of their own vertices.
    Aabb box;
    for (const Vec3& v : hull.vertices)
        box.add(v);
    const Vec3 centre = box.center();
    hull.planes.clear();
    hull.planes.reserve(hull.faces.size());
    for (const auto& polygon : hull.faces) {
        long double nx = 0, ny = 0, nz = 0, mx = 0, my = 0, mz = 0;
        const size_t m = polygon.size();
        for (size_t k = 0; k < m; ++k) {
            const Vec3& a = hull.vertices[static_cast<size_t>(polygon[k])];
            const Vec3& b = hull.vertices[static_cast<size_t>(polygon[(k + 1) % m])];
            const long double px = static_cast<long double>(a.x) - centre.x,
                              py = static_cast<long double>(a.y) - centre.y,
                              pz = static_cast<long double>(a.z) - centre.z;
            const long double qx = static_cast<long double>(b.x) - centre.x,
                              qy = static_cast<long double>(b.y) - centre.y,
                              qz = static_cast<long double>(b.z) - centre.z;
            nx += (py - qy) * (pz + qz);
            ny += (pz - qz) * (px + qx);
            nz += (px - qx) * (py + qy);
            mx += px;
            my += py;
            mz += pz;
        }
        const long double norm = std::sqrt(nx * nx + ny * ny + nz * nz);
        nx /= norm;
        ny /= norm;
        nz /= norm;
        const long double count = static_cast<long double>(m);
        const long double d =
            -(nx * (mx / count + centre.x) + ny * (my / count + centre.y) + nz * (mz / count + centre.z));
        hull.planes.push_back(
            {{static_cast<double>(nx), static_cast<double>(ny), static_cast<double>(nz)}, static_cast<double>(d)});
    }
}

double greedyVolume(std::span<const Vec3> points, const GreedyHull& hull, Vec3 center) {
    double volume = 0;
    for (const auto& t : hull.triangles) {
        const Vec3 a = points[t[0]] - center, b = points[t[1]] - center, c = points[t[2]] - center;
        volume += dot(a, cross(b, c));
    }
    return volume / 6;
}

double hullCheckTolerance(std::span<const Vec3> points) {
    Aabb box;
    double magnitude = 0;
    for (const Vec3& p : points) {
        box.add(p);
        magnitude = std::max({magnitude, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    }
    return 1e-9 * box.diagonal() + 64 * std::numeric_limits<double>::epsilon() * magnitude;
}

}  // namespace detail

// Budgets up to this many vertices, and every budget without a tolerance stop (whose starts would differ in
// vertex count, not only volume) on sets of up to kMultiStartPoints points (every bone of the corpus), run the greedy
// from four starting tetrahedra and keep the largest. On the corpus that halves to thirds the bodies where Bullet's
// HullLibrary or Jolt keeps more volume at 64 and 256 vertices (bench_simplified_corpus); on a huge cloud the three
// extra runs would cost more than the full hull (1e5 sphere points at 256: +1.8 s).
constexpr int kMultiStartBudget = 32;
constexpr size_t kMultiStartPoints = 16384;

Result<ConvexHull> buildSimplifiedHull(std::span<const Vec3> points, int max_vertices, double tolerance) {
    if (max_vertices < 4)
        return makeError(ErrorKind::Usage, {}, {},
                         "max-vertices must be at least 4 (got " + std::to_string(max_vertices) + ")", "bad-budget");
    if (!(tolerance >= 0) || !std::isfinite(tolerance))
        return makeError(ErrorKind::Usage, {}, {}, "tolerance must be a finite number >= 0", "bad-budget");
    Aabb box;
    for (const Vec3& p : points)
        box.add(p);
    detail::GreedyOptions options;
    options.max_vertices = max_vertices;
    options.stop_distance = tolerance * box.diagonal();
    Result<detail::GreedyHull> greedy = detail::growGreedyHull(points, options);
    if (!greedy) return greedy.error();
    // The result depends on the starting tetrahedron, small budgets most: try the other three starts and keep the
    // largest volume (first start on ties). Each run costs about one initial assignment of the points.
    if (max_vertices <= kMultiStartBudget || (points.size() <= kMultiStartPoints && tolerance == 0)) {
        double best_volume = detail::greedyVolume(points, *greedy, box.center());
        for (int start = 1; start <= 3; ++start) {
            options.start = start;
            Result<detail::GreedyHull> other = detail::growGreedyHull(points, options);
            if (!other) continue;
            const double volume = detail::greedyVolume(points, *other, box.center());
            if (volume > best_volume) {
                best_volume = volume;
                greedy = std::move(other);
            }
        }
    }
    // The greedy hull is the convex hull of the points it chose. Its polygons come from the full hull of those
    // points, so the simplified hull is planar by construction exactly as the full hull is (degenerate and sliver
    // triangles never decide a merge; polygons are verified against the planes written): merging the greedy's
    // own triangles by orient3d would join every neighbour of a zero-area triangle.
    std::vector<Vec3> chosen;
    {
        std::vector<char> seen(points.size(), 0);
        for (const auto& t : greedy->triangles)
            for (const int v : t)
                if (!seen[static_cast<size_t>(v)]) seen[static_cast<size_t>(v)] = 1, chosen.push_back(points[v]);
    }
    return buildFullHull(chosen);
}

}  // namespace proxycook
