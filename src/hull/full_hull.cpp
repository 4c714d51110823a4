// buildFullHull: the exact convex hull by Quickhull (Barber, Dobkin, Huhdanpaa 1996), the seed talk's incremental
// hull with conflict lists.
//
// Exactness. Every above/on/below decision is orient3d's exact sign (predicates.h), so the combinatorics are those
// of the true hull of the input doubles: a point is added only when it is strictly above a face, points exactly on
// a face or edge are never vertices, and no point can "slip between" two faces. Each face caches the floating-point
// cross product and permanent that orient3d would compute for it, so a test costs a subtraction, two dot products
// and the error-bound comparison; only undecided cases go to CGAL's exact arithmetic.
//
// Duplicates. Welding is implicit: a point equal to a hull vertex is never strictly above any face (every current
// face plane supports the current hull, which contains its vertices), so duplicates are discarded like interior
// points and the output vertices are distinct. The distinct count is computed (sort + unique) only to word the
// too-few-points / degenerate errors.
//
// Output is canonical for the point set: vertices sorted by (x, y, z), each polygon starting at its smallest vertex
// index, polygons sorted lexicographically. The same points in any order give the same bytes.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "hull/budget_hulls.h"
#include "hull/hull.h"
#include "hull/predicates.h"

namespace proxycook {
namespace {

constexpr int kNone = -1;
// Beyond these magnitudes the floating-point planes overflow or underflow (see buildFullHull).
constexpr double kMaxHullCoordinate = 1e150;
constexpr double kMinHullExtent = 1e-150;

// A point in a conflict list, with its coordinates copied so redistribution streams through memory instead of
// gathering from the (large, spatially unordered) input array.
struct Conflict {
    Vec3 p;
    int index = 0;
};

// A triangle of the hull under construction. Edge i runs v[i] -> v[(i + 1) % 3]; adj[i] is the face across it.
struct Face {
    std::array<int, 3> v{};
    std::array<int, 3> adj{};
    Vec3 origin;                    // the point v[0]
    double nx = 0, ny = 0, nz = 0;  // cross(v1 - v0, v2 - v0), evaluated exactly as orient3d does
    double px = 0, py = 0, pz = 0;  // the matching permanent terms for the error bound
    bool filterable = false;        // no product of the normal underflowed: the error bound holds for this face
    int furthest = kNone;           // conflict point with the largest (floating) height, ties to the lower index
    double furthest_height = 0;
    std::uint32_t visit = 0;  // stamp of the last point addition that classified this face
    bool visible = false;     // valid when visit is the current stamp
    bool alive = false;
    std::vector<Conflict> conflicts;  // points strictly above this face, each assigned to exactly one face
};

struct HorizonEdge {
    int from = 0, to = 0;  // the edge as the visible face runs it
    int outside = 0;       // the non-visible face across it
    int visible = 0;       // the visible face it belonged to
};

class Quickhull {
public:
    explicit Quickhull(std::span<const Vec3> points) : points_(points) {}

    // Finds four affinely independent points spanning a large tetrahedron. Returns false when there are none;
    // degeneracy() then says why: "identical", "collinear" or "coplanar" (the caller counts distinct points).
    bool findSimplex();
    void build();
    // Removes exactly collinear triangles (see the definition); returns false if some remain.
    bool flipCollinearTriangles();
    // The hull's polygons and planes. `tolerant` also merges triangles coplanar within the input's rounding and
    // drops the vertices that leaves on only two polygons; exact-only extraction (false) is the polytope of the
    // exact combinatorics. Returns false when the tolerant merge produced a facet whose boundary is not one
    // simple loop (then `hull` is unusable and the caller retries exactly).
    bool extract(bool tolerant, ConvexHull& hull);
    const std::string& degeneracy() const { return degeneracy_; }
    // The vertices of the exact hull (every vertex of a live triangle, once): a polyhedron within a tolerance of
    // all of them contains every input point within that tolerance.
    std::vector<Vec3> exactVertices() const {
        std::vector<Vec3> result;
        for (const int v : exactVertexIndices())
            result.push_back(points_[v]);
        return result;
    }
    std::vector<int> exactVertexIndices() const {
        std::vector<char> seen(points_.size(), 0);
        std::vector<int> result;
        for (const Face& f : faces_) {
            if (!f.alive) continue;
            for (const int v : f.v) {
                if (seen[static_cast<size_t>(v)]) continue;
                seen[static_cast<size_t>(v)] = 1;
                result.push_back(v);
            }
        }
        return result;
    }
    // Vertices of the exact hull that lie within `distance` of a segment or triangle spanned by their neighbours
    // on the hull, chosen so that no two are adjacent (each one's distance is to neighbours that stay). Removing
    // them moves the surface by at most `distance`. In coordinate order, so the choice does not depend on the
    // input's order.
    std::vector<int> nearlyRedundantVertices(double distance) const;
    // measureContainment(hull, exactVertices(), tolerance) for the hull the last extract() wrote, without testing
    // every exact vertex against every plane: from each face's own vertices, a search over the exact hull's vertex
    // graph that enters only vertices at most tau below the face's plane. Same result, bit for bit, because every
    // vertex above a plane is reached: for a linear function on a convex polytope, the vertices of its
    // triangulated boundary at or above any level induce a connected subgraph (each one but a maximum has a
    // neighbour strictly higher: follow those to a maximum, and the maxima form a face of the polytope). The search
    // level is lowered by twice a bound on the rounding of plane.distance, so a vertex the exact function puts in
    // that connected set always passes the floating test, and the face's own vertices are in it. Linear in the
    // hull's size for a well-shaped hull (a search enters little more than its face) instead of vertices x log
    // faces through the point kd-tree, which boxes on a sphere's surface defeat. False (nothing measured) for a
    // non-finite plane or a tolerance that is not a positive number: the caller scans.
    bool containmentByWalk(const ConvexHull& hull, double tolerance, HullContainment& result) const;

private:
    // Exact sign of orient3d(face, q); `height` gets the floating determinant (proportional to the distance).
    int side(const Face& f, Vec3 p, double& height) const {
        const double wx = p.x - f.origin.x, wy = p.y - f.origin.y, wz = p.z - f.origin.z;
        const double det = wx * f.nx + wy * f.ny + wz * f.nz;
        const double permanent = std::fabs(wx) * f.px + std::fabs(wy) * f.py + std::fabs(wz) * f.pz;
        height = det;
        if (f.filterable && permanent >= detail::kOrient3dMinPermanent && permanent < HUGE_VAL) {
            const double bound = detail::kOrient3dErrBound * permanent;
            if (det > bound) return 1;
            if (-det > bound) return -1;
        }
        return detail::orient3dSlow(points_[f.v[0]], points_[f.v[1]], points_[f.v[2]], p);
    }
    int side(const Face& f, int q) const {
        double ignored = 0;
        return side(f, points_[q], ignored);
    }

    int allocateFace(int a, int b, int c);
    void setOrientTerms(Face& f) const;
    void addConflict(int face, const Conflict& c, double height);
    void addPoint(int face);

    std::span<const Vec3> points_;
    std::array<int, 4> simplex_{};
    std::string degeneracy_;
    std::vector<Face> faces_;
    std::vector<int> free_faces_;
    std::vector<int> work_;  // faces that may have conflicts, processed last-in first-out
    std::uint32_t stamp_ = 0;
    // Scratch, reused by every addition.
    std::vector<int> visible_;
    std::vector<HorizonEdge> horizon_;
    std::vector<int> new_faces_;
    std::vector<int> cone_;
    std::vector<int> face_starting_at_;  // per point: the new face whose horizon edge starts there
    std::vector<int> extracted_points_;  // the point index of each vertex of the hull extract() wrote last
    // The exact hull's vertex graph (CSR over point indices: neighbours[offsets[p] .. offsets[p + 1])) and the
    // largest coordinate magnitude of its vertices; built once, on the first containmentByWalk (the triangles do
    // not change after build(), and both extractions are measured against the same graph).
    struct VertexGraph {
        std::vector<int> offsets, neighbours;
        double largest = 0;
    };
    const VertexGraph& vertexGraph() const;
    mutable std::optional<VertexGraph> graph_;
};

const Quickhull::VertexGraph& Quickhull::vertexGraph() const {
    if (graph_) return *graph_;
    // Every directed edge of a live triangle, so each neighbour once per end.
    VertexGraph g;
    const size_t n = points_.size();
    g.offsets.assign(n + 1, 0);
    for (const Face& f : faces_)
        if (f.alive)
            for (const int v : f.v)
                ++g.offsets[static_cast<size_t>(v) + 1];
    for (size_t i = 0; i < n; ++i)
        g.offsets[i + 1] += g.offsets[i];
    g.neighbours.resize(static_cast<size_t>(g.offsets[n]));
    std::vector<int> cursor(g.offsets.begin(), g.offsets.end() - 1);
    for (const Face& f : faces_) {
        if (!f.alive) continue;
        for (int i = 0; i < 3; ++i) {
            const int v = f.v[static_cast<size_t>(i)];
            g.neighbours[static_cast<size_t>(cursor[static_cast<size_t>(v)]++)] = f.v[static_cast<size_t>((i + 1) % 3)];
            const Vec3& p = points_[v];
            g.largest = std::max({g.largest, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
        }
    }
    graph_ = std::move(g);
    return *graph_;
}

bool Quickhull::containmentByWalk(const ConvexHull& hull, double tolerance, HullContainment& result) const {
    if (!(tolerance > 0) || !std::isfinite(tolerance) || extracted_points_.size() != hull.vertices.size() ||
        hull.planes.size() != hull.faces.size())
        return false;
    for (const Plane& plane : hull.planes)
        if (!isFinite(plane.normal) || !std::isfinite(plane.d)) return false;
    const VertexGraph& graph = vertexGraph();
    const std::vector<int>& offsets = graph.offsets;
    const std::vector<int>& neighbours = graph.neighbours;
    const double largest = graph.largest;
    const size_t n = points_.size();
    std::vector<std::uint32_t> visited(n, 0);  // face index + 1 of the last search that entered the vertex
    std::vector<unsigned char> outside(n, 0);
    std::vector<int> queue;
    double best = 0;
    for (size_t f = 0; f < hull.faces.size(); ++f) {
        const Plane& plane = hull.planes[f];
        // |plane.distance(p) - (n.p + d)| <= 4u (|n|_1 |p|_inf + |d|) for its four roundings; 1e-15 > 8u covers
        // it with room to spare.
        const double rounding =
            1e-15 * ((std::fabs(plane.normal.x) + std::fabs(plane.normal.y) + std::fabs(plane.normal.z)) * largest +
                     std::fabs(plane.d));
        const auto stamp = static_cast<std::uint32_t>(f + 1);
        queue.clear();
        double lowest_start = 0;
        for (const int v : hull.faces[f]) {
            if (v < 0 || static_cast<size_t>(v) >= extracted_points_.size()) return false;
            const int q = extracted_points_[static_cast<size_t>(v)];
            lowest_start = std::min(lowest_start, plane.distance(points_[q]));
            if (visited[static_cast<size_t>(q)] != stamp) {
                visited[static_cast<size_t>(q)] = stamp;
                queue.push_back(q);
            }
        }
        const double floor = -(std::max(tolerance, -lowest_start) + 2 * rounding);
        for (size_t k = 0; k < queue.size(); ++k) {
            const int q = queue[k];
            const double distance = plane.distance(points_[q]);
            if (distance > tolerance) outside[static_cast<size_t>(q)] = 1;
            best = std::max(best, distance);
            for (int e = offsets[static_cast<size_t>(q)]; e < offsets[static_cast<size_t>(q) + 1]; ++e) {
                const int r = neighbours[static_cast<size_t>(e)];
                if (visited[static_cast<size_t>(r)] == stamp) continue;
                visited[static_cast<size_t>(r)] = stamp;
                if (plane.distance(points_[r]) >= floor) queue.push_back(r);
            }
        }
    }
    result = HullContainment{};
    result.points_outside = static_cast<int>(std::count(outside.begin(), outside.end(), 1));
    result.max_outside_distance = best;
    return true;
}

int Quickhull::allocateFace(int a, int b, int c) {
    int index;
    if (!free_faces_.empty()) {
        index = free_faces_.back();
        free_faces_.pop_back();
    } else {
        index = static_cast<int>(faces_.size());
        faces_.emplace_back();
    }
    Face& f = faces_[index];
    f.v = {a, b, c};
    f.adj = {kNone, kNone, kNone};
    setOrientTerms(f);
    f.furthest = kNone;
    f.furthest_height = 0;
    f.visit = 0;
    f.visible = false;
    f.alive = true;
    f.conflicts.clear();
    return index;
}

// The cross product and permanent orient3d computes for f's corners, cached for side().
void Quickhull::setOrientTerms(Face& f) const {
    const Vec3 pa = points_[f.v[0]], pb = points_[f.v[1]], pc = points_[f.v[2]];
    const double ux = pb.x - pa.x, uy = pb.y - pa.y, uz = pb.z - pa.z;
    const double vx = pc.x - pa.x, vy = pc.y - pa.y, vz = pc.z - pa.z;
    const double uyvz = uy * vz, uzvy = uz * vy, uzvx = uz * vx, uxvz = ux * vz, uxvy = ux * vy, uyvx = uy * vx;
    f.origin = pa;
    f.nx = uyvz - uzvy;
    f.ny = uzvx - uxvz;
    f.nz = uxvy - uyvx;
    f.px = std::fabs(uyvz) + std::fabs(uzvy);
    f.py = std::fabs(uzvx) + std::fabs(uxvz);
    f.pz = std::fabs(uxvy) + std::fabs(uyvx);
    f.filterable = detail::crossProductsFilterable(ux, uy, uz, vx, vy, vz);
}

void Quickhull::addConflict(int face, const Conflict& c, double height) {
    Face& f = faces_[face];
    f.conflicts.push_back(c);
    if (f.furthest == kNone || height > f.furthest_height || (height == f.furthest_height && c.index < f.furthest)) {
        f.furthest = c.index;
        f.furthest_height = height;
    }
}

bool Quickhull::findSimplex() {
    const int n = static_cast<int>(points_.size());
    const auto fail = [&](const char* why) {
        degeneracy_ = why;
        return false;
    };
    if (n == 0) return fail("identical");

    // A, B: the farthest pair among the axis extremes (first index on ties).
    std::array<int, 6> extremes{0, 0, 0, 0, 0, 0};
    for (int i = 1; i < n; ++i) {
        for (int axis = 0; axis < 3; ++axis) {
            if (points_[i][axis] < points_[extremes[2 * axis]][axis]) extremes[2 * axis] = i;
            if (points_[i][axis] > points_[extremes[2 * axis + 1]][axis]) extremes[2 * axis + 1] = i;
        }
    }
    int a = extremes[0], b = extremes[1];
    double best = -1;
    for (int i = 0; i < 6; ++i) {
        for (int j = i + 1; j < 6; ++j) {
            const Vec3 d = points_[extremes[j]] - points_[extremes[i]];
            if (dot(d, d) > best) {
                best = dot(d, d);
                a = extremes[i];
                b = extremes[j];
            }
        }
    }
    if (points_[a] == points_[b]) {  // only if the extremes coincide: then every point equals points_[a]
        return fail("identical");
    }

    // C: farthest from the line AB, then confirmed exactly non-collinear.
    const Vec3 pa = points_[a], ab = points_[b] - pa;
    const auto collinear = [&](int c) {
        return orient2dProjected(pa, points_[b], points_[c], 0) == 0 &&
               orient2dProjected(pa, points_[b], points_[c], 1) == 0 &&
               orient2dProjected(pa, points_[b], points_[c], 2) == 0;
    };
    int c = kNone;
    best = -1;
    for (int i = 0; i < n; ++i) {
        const Vec3 x = cross(points_[i] - pa, ab);
        if (dot(x, x) > best) {
            best = dot(x, x);
            c = i;
        }
    }
    if (collinear(c)) {  // rounding hid the best point; search exactly
        c = kNone;
        for (int i = 0; i < n && c == kNone; ++i) {
            if (!collinear(i)) c = i;
        }
        if (c == kNone) return fail("collinear");
    }

    // D: farthest from the plane ABC, then confirmed exactly off it.
    const Vec3 normal = cross(ab, points_[c] - pa);
    int d = kNone;
    best = -1;
    for (int i = 0; i < n; ++i) {
        const double h = std::fabs(dot(normal, points_[i] - pa));
        if (h > best) {
            best = h;
            d = i;
        }
    }
    if (orient3d(pa, points_[b], points_[c], points_[d]) == 0) {
        d = kNone;
        for (int i = 0; i < n && d == kNone; ++i) {
            if (orient3d(pa, points_[b], points_[c], points_[i]) != 0) d = i;
        }
        if (d == kNone) return fail("coplanar");
    }
    simplex_ = {a, b, c, d};
    return true;
}

void Quickhull::build() {
    const int n = static_cast<int>(points_.size());
    face_starting_at_.assign(static_cast<size_t>(n), kNone);
    faces_.reserve(4);

    // The tetrahedron: each face wound so the fourth vertex is below it.
    auto [a, b, c, d] = simplex_;
    if (orient3d(points_[a], points_[b], points_[c], points_[d]) > 0) std::swap(b, c);
    const std::array<std::array<int, 3>, 4> tetra{{{a, b, c}, {a, d, b}, {b, d, c}, {c, d, a}}};
    for (const auto& t : tetra)
        allocateFace(t[0], t[1], t[2]);
    for (int f = 0; f < 4; ++f) {
        for (int i = 0; i < 3; ++i) {
            const int from = faces_[f].v[i], to = faces_[f].v[(i + 1) % 3];
            for (int g = 0; g < 4; ++g) {
                for (int j = 0; j < 3; ++j) {
                    if (faces_[g].v[j] == to && faces_[g].v[(j + 1) % 3] == from) faces_[f].adj[i] = g;
                }
            }
        }
    }

    // Initial partition: each point to the first face it is strictly above; the rest are inside and dropped.
    for (int q = 0; q < n; ++q) {
        if (q == a || q == b || q == c || q == d) continue;
        for (int f = 0; f < 4; ++f) {
            double height = 0;
            if (side(faces_[f], points_[q], height) > 0) {
                addConflict(f, {points_[q], q}, height);
                break;
            }
        }
    }
    for (int f = 3; f >= 0; --f) {
        if (!faces_[f].conflicts.empty()) work_.push_back(f);
    }
    // A hull of V vertices has 2 V - 4 triangles; V <= 4 + (outside points). Reserving for that (capped: the
    // untouched tail of a large reservation costs address space only) avoids regrowing the face pool.
    size_t outside = 0;
    for (int f = 0; f < 4; ++f)
        outside += faces_[f].conflicts.size();
    faces_.reserve(std::min<size_t>(2 * outside + 16, size_t{1} << 18));

    while (!work_.empty()) {
        const int f = work_.back();
        work_.pop_back();
        if (faces_[f].alive && !faces_[f].conflicts.empty()) addPoint(f);
    }
    flipCollinearTriangles();
}

// A point strictly above a face but exactly on the line of a horizon edge makes a new triangle (M, A, B) whose
// corners are collinear: zero area, in every plane through its line, so it would let a facet grow across it into
// any neighbour, and its normal is meaningless. Its middle corner M lies strictly between A and B (B or A would
// otherwise not be extreme... M is the corner between the other two along the line). Flipping the long edge A-B
// with the triangle (B, A, Q) across it gives (M, A, Q) and (M, Q, B): the same surface (M is on segment A-B,
// which lies in that neighbour's plane), both in a supporting plane and both of positive area. A neighbour that
// is collinear too is handled in a later round, once its own neighbours changed.
bool Quickhull::flipCollinearTriangles() {
    const auto collinear = [&](const Face& f) {
        const Vec3 &a = points_[f.v[0]], &b = points_[f.v[1]], &c = points_[f.v[2]];
        return orient2dProjected(a, b, c, 0) == 0 && orient2dProjected(a, b, c, 1) == 0 &&
               orient2dProjected(a, b, c, 2) == 0;
    };
    const auto between = [&](int m, int a, int b) {  // exactly collinear points: is m strictly inside segment ab?
        for (int axis = 0; axis < 3; ++axis) {
            const double x = points_[m][axis], lo = std::min(points_[a][axis], points_[b][axis]),
                         hi = std::max(points_[a][axis], points_[b][axis]);
            if (lo < hi) return lo < x && x < hi;
        }
        return false;
    };
    const auto replaceAdj = [&](int face, int from, int to) {
        for (int& a : faces_[face].adj)
            if (a == from) a = to;
    };
    const int count = static_cast<int>(faces_.size());
    bool remaining = false;
    for (int round = 0; round < 64; ++round) {
        bool flipped = false;
        remaining = false;
        for (int f = 0; f < count; ++f) {
            if (!faces_[f].alive || !collinear(faces_[f])) continue;
            remaining = true;
            int m = -1;
            for (int k = 0; k < 3; ++k)
                if (between(faces_[f].v[k], faces_[f].v[(k + 1) % 3], faces_[f].v[(k + 2) % 3])) m = k;
            if (m < 0) continue;
            const int M = faces_[f].v[m], A = faces_[f].v[(m + 1) % 3], B = faces_[f].v[(m + 2) % 3];
            const int g = faces_[f].adj[(m + 1) % 3];  // across A -> B
            if (collinear(faces_[g])) continue;
            int gi = -1;  // g's edge B -> A
            for (int k = 0; k < 3; ++k)
                if (faces_[g].v[k] == B && faces_[g].v[(k + 1) % 3] == A) gi = k;
            if (gi < 0) continue;
            const int Q = faces_[g].v[(gi + 2) % 3];
            const int n_ma = faces_[f].adj[m], n_bm = faces_[f].adj[(m + 2) % 3];
            const int n_aq = faces_[g].adj[(gi + 1) % 3], n_qb = faces_[g].adj[(gi + 2) % 3];
            faces_[f].v = {M, A, Q};
            faces_[f].adj = {n_ma, n_aq, g};
            faces_[g].v = {M, Q, B};
            faces_[g].adj = {f, n_qb, n_bm};
            replaceAdj(n_aq, g, f);
            replaceAdj(n_bm, f, g);
            setOrientTerms(faces_[f]);  // new corners: new cached terms
            setOrientTerms(faces_[g]);
            flipped = true;
        }
        if (!remaining || !flipped) break;
    }
    return !remaining;
}

void Quickhull::addPoint(int start) {
    const int p = faces_[start].furthest;
    ++stamp_;

    // Visible faces: p strictly above. They form a connected patch (a disc), found by BFS from `start`.
    visible_.clear();
    faces_[start].visit = stamp_;
    faces_[start].visible = true;
    visible_.push_back(start);
    for (size_t k = 0; k < visible_.size(); ++k) {
        const int f = visible_[k];
        for (int i = 0; i < 3; ++i) {
            const int g = faces_[f].adj[i];
            Face& face = faces_[g];
            if (face.visit == stamp_) continue;
            face.visit = stamp_;
            face.visible = side(face, p) > 0;
            if (face.visible) visible_.push_back(g);
        }
    }

    // Horizon: edges from a visible to a non-visible face; they form one simple cycle.
    horizon_.clear();
    for (const int f : visible_) {
        for (int i = 0; i < 3; ++i) {
            const int g = faces_[f].adj[i];
            if (!faces_[g].visible || faces_[g].visit != stamp_) {
                horizon_.push_back({faces_[f].v[i], faces_[f].v[(i + 1) % 3], g, f});
            }
        }
    }

    // The cone of new faces (from, to, p), each keeping the visible face's winding of its horizon edge.
    new_faces_.clear();
    for (const HorizonEdge& h : horizon_) {
        const int nf = allocateFace(h.from, h.to, p);
        faces_[nf].adj[0] = h.outside;
        for (int& adj : faces_[h.outside].adj) {
            if (adj == h.visible) adj = nf;
        }
        face_starting_at_[h.from] = nf;
        new_faces_.push_back(nf);
    }
    for (const int nf : new_faces_) {
        const int next = face_starting_at_[faces_[nf].v[1]];  // the face (to, x, p): shares the edge to -> p
        faces_[nf].adj[1] = next;
        faces_[next].adj[2] = nf;
    }
    for (const HorizonEdge& h : horizon_)
        face_starting_at_[h.from] = kNone;
    // The cone in order around the horizon (adj[1] is the next face), so that faces near each other in space are
    // near each other in new_faces_; the search below exploits that.
    const int cone = static_cast<int>(new_faces_.size());
    cone_.clear();
    for (int f = new_faces_[0], k = 0; k < cone; ++k, f = faces_[f].adj[1])
        cone_.push_back(f);
    if (cone_.size() == new_faces_.size() && faces_[cone_.back()].adj[1] == cone_.front()) new_faces_.swap(cone_);

    // Redistribute only the deleted faces' conflict points; a point above none of the new faces is inside.
    // Consecutive points of one conflict list lie close together, so the search starts at the face that took the
    // previous point and widens alternately both ways around the cone: usually a hit within a few tests. A point
    // that is inside costs one test per cone face, whatever the order.
    int last = 0;
    for (const int f : visible_) {
        faces_[f].alive = false;
        for (const Conflict& q : faces_[f].conflicts) {
            if (q.index == p) continue;
            for (int k = 0; k < cone; ++k) {
                const int offset = (k & 1) ? (k + 1) / 2 : cone - k / 2;  // 0, +1, -1, +2, -2, ...
                const int slot = (last + offset) % cone;
                double height = 0;
                if (side(faces_[new_faces_[slot]], q.p, height) > 0) {
                    addConflict(new_faces_[slot], q, height);
                    last = slot;
                    break;
                }
            }
        }
        faces_[f].conflicts.clear();
    }
    for (auto it = visible_.rbegin(); it != visible_.rend(); ++it)
        free_faces_.push_back(*it);
    for (auto it = new_faces_.rbegin(); it != new_faces_.rend(); ++it) {
        if (!faces_[*it].conflicts.empty()) work_.push_back(*it);
    }
}

// Distance from p to the segment ab (a != b), in coordinates relative to p so the result keeps its digits far
// from the origin.
double distanceToSegment(Vec3 p, Vec3 a, Vec3 b) {
    const Vec3 pa = a - p, ab = b - a;
    const double length2 = dot(ab, ab);
    if (!(length2 > 0)) return std::sqrt(dot(pa, pa));
    const double t = std::clamp(-dot(pa, ab) / length2, 0.0, 1.0);
    const Vec3 closest = pa + ab * t;
    return std::sqrt(dot(closest, closest));
}

// Distance from p to the triangle abc when p projects inside it; infinity otherwise (the edges are tested as
// segments).
double distanceToTriangleInterior(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
    const Vec3 pa = a - p, pb = b - p, pc = c - p;
    const Vec3 n = cross(pb - pa, pc - pa);
    const double n2 = dot(n, n);
    if (!(n2 > 0)) return HUGE_VAL;
    // p's projection is inside when it is on the inner side of all three edges.
    const double ua = dot(cross(pa, pb), n), ub = dot(cross(pb, pc), n), uc = dot(cross(pc, pa), n);
    if (!((ua >= 0 && ub >= 0 && uc >= 0) || (ua <= 0 && ub <= 0 && uc <= 0))) return HUGE_VAL;
    return std::fabs(dot(pa, n)) / std::sqrt(n2);
}

std::vector<int> Quickhull::nearlyRedundantVertices(double distance) const {
    // Neighbours on the exact hull: both ends of every edge of a live triangle.
    std::vector<std::vector<int>> neighbours(points_.size());
    std::vector<int> vertices;
    for (const Face& f : faces_) {
        if (!f.alive) continue;
        for (int i = 0; i < 3; ++i) {
            auto& list = neighbours[static_cast<size_t>(f.v[i])];
            if (list.empty()) vertices.push_back(f.v[i]);
            list.push_back(f.v[(i + 1) % 3]);  // each edge is run once each way, so each neighbour appears once
        }
    }
    std::sort(vertices.begin(), vertices.end(), [&](int i, int j) {
        if (points_[i] == points_[j]) return i < j;
        return lessXyz(points_[i], points_[j]);
    });
    // Segments between any two neighbours; triangles only for small stars (a cone's apex may have hundreds of
    // neighbours, and the segment test is what finds the slivers that break plane fitting).
    constexpr size_t kMaxSegmentStar = 256, kMaxTriangleStar = 24;
    std::vector<char> blocked(points_.size(), 0);
    std::vector<int> result;
    for (const int v : vertices) {
        if (blocked[static_cast<size_t>(v)]) continue;
        const auto& star = neighbours[static_cast<size_t>(v)];
        const size_t k = std::min(star.size(), kMaxSegmentStar);
        const Vec3 p = points_[v];
        bool redundant = false;
        for (size_t i = 0; i < k && !redundant; ++i)
            for (size_t j = i + 1; j < k && !redundant; ++j)
                redundant = distanceToSegment(p, points_[star[i]], points_[star[j]]) <= distance;
        if (star.size() <= kMaxTriangleStar) {
            for (size_t i = 0; i < k && !redundant; ++i)
                for (size_t j = i + 1; j < k && !redundant; ++j)
                    for (size_t l = j + 1; l < k && !redundant; ++l)
                        redundant = distanceToTriangleInterior(p, points_[star[i]], points_[star[j]],
                                                               points_[star[l]]) <= distance;
        }
        if (!redundant) continue;
        result.push_back(v);
        blocked[static_cast<size_t>(v)] = 1;
        for (const int w : star)
            blocked[static_cast<size_t>(w)] = 1;
    }
    return result;
}

bool Quickhull::extract(bool tolerant, ConvexHull& hull) {
    const int face_count = static_cast<int>(faces_.size());
    bool broken = false;

    // Facets: connected sets of exactly coplanar triangles. Every triangle's plane supports the hull, so coplanar
    // neighbours lie in the same facet of the polytope.
    std::vector<int> facet_of(static_cast<size_t>(face_count), kNone);
    std::vector<int> facet_triangles;  // triangles grouped by facet: facet k is [facet_start[k], facet_start[k + 1])
    std::vector<int> facet_start;
    facet_triangles.reserve(static_cast<size_t>(face_count));
    const auto farVertex = [&](int f, int i) {  // the vertex of adj[i] that is not on edge i of f
        const Face& g = faces_[faces_[f].adj[i]];
        for (int j = 0; j < 3; ++j) {
            if (g.v[j] != faces_[f].v[i] && g.v[j] != faces_[f].v[(i + 1) % 3]) return g.v[j];
        }
        return kNone;
    };
    // Triangles also merge (when `tolerant`) if they are coplanar up to the input's own rounding: points carried
    // through rotations by node transforms are coplanar only to ~1e-16 relative. The tolerance for a point q
    // against a seed triangle is the rounding of THOSE points, 16 eps * max(|seed origin|, |q|) (max norm), and
    // never more than 1e-9 of the seed's longest edge: a huge coordinate elsewhere in the set (a spike at 1e16)
    // or a fine lattice far from the origin (steps of a few ulps) must not flatten faces that are not coplanar.
    // The seed's plane, not the neighbour's, so curved surfaces never drift into one facet; only well-shaped seeds
    // (sine of their angle >= 1e-4) are trusted.
    constexpr long double kMergeUlps = 16.0L * std::numeric_limits<double>::epsilon();
    const auto maxAbs = [](const Vec3& p) { return std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}); };
    struct SeedPlane {
        long double nx = 0, ny = 0, nz = 0;
        Vec3 origin;
        long double size_cap = 0;  // 1e-9 * the longest edge
        bool trusted = false;
    };
    const auto seedPlane = [&](int f) {
        const Vec3 &a = points_[faces_[f].v[0]], &b = points_[faces_[f].v[1]], &c = points_[faces_[f].v[2]];
        const long double ux = static_cast<long double>(b.x) - a.x, uy = static_cast<long double>(b.y) - a.y,
                          uz = static_cast<long double>(b.z) - a.z;
        const long double vx = static_cast<long double>(c.x) - a.x, vy = static_cast<long double>(c.y) - a.y,
                          vz = static_cast<long double>(c.z) - a.z;
        const long double wx = vx - ux, wy = vy - uy, wz = vz - uz;
        SeedPlane plane;
        plane.nx = uy * vz - uz * vy;
        plane.ny = uz * vx - ux * vz;
        plane.nz = ux * vy - uy * vx;
        plane.origin = a;
        const long double n = std::sqrt(plane.nx * plane.nx + plane.ny * plane.ny + plane.nz * plane.nz);
        const long double lu = std::sqrt(ux * ux + uy * uy + uz * uz), lv = std::sqrt(vx * vx + vy * vy + vz * vz);
        const long double lw = std::sqrt(wx * wx + wy * wy + wz * wz);
        plane.size_cap = 1e-9L * std::max({lu, lv, lw});
        plane.trusted = tolerant && n > 1e-4L * lu * lv && n > 0 && std::isfinite(n);
        if (plane.trusted) plane.nx /= n, plane.ny /= n, plane.nz /= n;
        return plane;
    };
    const auto nearSeedPlane = [&](const SeedPlane& plane, int q) {
        if (!plane.trusted || q == kNone) return false;
        const Vec3& p = points_[q];
        const long double distance = plane.nx * (static_cast<long double>(p.x) - plane.origin.x) +
                                     plane.ny * (static_cast<long double>(p.y) - plane.origin.y) +
                                     plane.nz * (static_cast<long double>(p.z) - plane.origin.z);
        const long double eps = std::min(kMergeUlps * std::max(maxAbs(plane.origin), maxAbs(p)), plane.size_cap);
        return std::fabs(distance) <= eps;
    };
    // A triangle whose three corners are exactly collinear (a point exactly on a hull edge, seen from above, makes
    // one) lies in every plane through its line: orient3d against it is 0 for any point, so it must never decide
    // a merge. It joins the facet of a neighbour (it is coplanar with every facet along its line), and every test
    // of a facet's growth is made against the facet's seed, which is never such a triangle. Seeds go in order of
    // trust: well-shaped triangles first, then slivers, so a sliver is absorbed into a well-shaped neighbour's
    // facet (when that is within rounding) instead of founding its own facet with a meaningless normal.
    std::vector<char> collinear_corners(static_cast<size_t>(face_count), 0);
    for (int f = 0; f < face_count; ++f) {
        if (!faces_[f].alive) continue;
        const Vec3 &a = points_[faces_[f].v[0]], &b = points_[faces_[f].v[1]], &c = points_[faces_[f].v[2]];
        collinear_corners[f] = orient2dProjected(a, b, c, 0) == 0 && orient2dProjected(a, b, c, 1) == 0 &&
                               orient2dProjected(a, b, c, 2) == 0;
    }
    std::vector<int> seed_of_facet;
    for (int pass = 0; pass < 3; ++pass) {
        for (int f = 0; f < face_count; ++f) {
            if (!faces_[f].alive || facet_of[f] != kNone) continue;
            const SeedPlane seed = seedPlane(f);
            if (pass == 0 && (collinear_corners[f] || !seed.trusted)) continue;
            if (pass == 1 && collinear_corners[f]) continue;
            if (pass == 2) broken = true;  // a collinear triangle no facet absorbed: cannot happen on a closed hull
            const int id = static_cast<int>(facet_start.size());
            facet_start.push_back(static_cast<int>(facet_triangles.size()));
            seed_of_facet.push_back(f);
            facet_of[f] = id;
            facet_triangles.push_back(f);
            for (size_t k = facet_start.back(); k < facet_triangles.size(); ++k) {  // BFS within the facet
                const int t = facet_triangles[k];
                for (int i = 0; i < 3; ++i) {
                    const int g = faces_[t].adj[i];
                    if (facet_of[g] != kNone) continue;
                    const int far = farVertex(t, i);
                    if (far == kNone) {  // not a proper neighbour (cannot happen on a closed hull): keep apart
                        broken = true;
                        continue;
                    }
                    // g shares two corners with t, which lie on the seed's plane (exactly, or within the tolerance
                    // for a tolerant merge), so g is coplanar when its third corner is.
                    if (side(faces_[f], far) == 0 ||
                        (nearSeedPlane(seed, far) && nearSeedPlane(seed, faces_[g].v[0]) &&
                         nearSeedPlane(seed, faces_[g].v[1]) && nearSeedPlane(seed, faces_[g].v[2]))) {
                        facet_of[g] = id;
                        facet_triangles.push_back(g);
                    }
                }
            }
        }
    }
    const int facet_count = static_cast<int>(facet_start.size());
    facet_start.push_back(static_cast<int>(facet_triangles.size()));

    // Each facet's boundary loop, without vertices where the boundary does not turn (points inside a hull edge).
    // A single triangle is its own polygon: its corners are never collinear.
    std::vector<int>& next_on_boundary = face_starting_at_;  // per point scratch, all kNone between uses
    std::vector<std::vector<int>> polygons(static_cast<size_t>(facet_count));
    std::vector<int> loop;
    for (int id = 0; id < facet_count; ++id) {
        const int begin = facet_start[id], end = facet_start[id + 1];
        if (end - begin == 1) {
            const Face& t = faces_[facet_triangles[begin]];
            polygons[id] = {t.v[0], t.v[1], t.v[2]};
            continue;
        }
        int first = kNone, edges = 0, off = kNone;
        for (int k = begin; k < end; ++k) {
            const int t = facet_triangles[k];
            for (int i = 0; i < 3; ++i) {
                if (facet_of[faces_[t].adj[i]] == id) continue;
                next_on_boundary[faces_[t].v[i]] = faces_[t].v[(i + 1) % 3];
                if (first == kNone) first = faces_[t].v[i];
                // A corner across the facet's boundary that is strictly below the seed's plane (a collinear
                // triangle across the boundary offers only a corner on the boundary's line).
                const int across = farVertex(t, i);
                if (off == kNone && across != kNone && side(faces_[seed_of_facet[id]], across) < 0) off = across;
                ++edges;
            }
        }
        loop.clear();
        bool closed = false;
        for (int v = first; v != kNone && static_cast<int>(loop.size()) <= edges;) {
            loop.push_back(v);
            const int next = next_on_boundary[v];
            if (next == first) closed = true;
            v = next == first ? kNone : next;
        }
        // Reset every entry this facet wrote (a facet that is not a disc leaves some off the loop); the scratch is
        // reused for the vertex numbering below, where a stale entry would be read as a vertex number.
        for (int k = begin; k < end; ++k) {
            const int t = facet_triangles[k];
            for (int i = 0; i < 3; ++i)
                next_on_boundary[faces_[t].v[i]] = kNone;
        }
        // A facet of a polytope is a disc bounded by one simple loop through each of its boundary edges once. A
        // tolerant merge of rounding-coplanar triangles can break that (a ring, a pinched pair of loops).
        if (!closed || static_cast<int>(loop.size()) != edges || off == kNone) {
            broken = true;
            continue;
        }
        // With `off` outside the facet's plane, "prev, v, next collinear" is exactly orient3d(prev, v, next, off) == 0.
        std::vector<int>& polygon = polygons[id];
        const int m = static_cast<int>(loop.size());
        for (int k = 0; k < m; ++k) {
            const int prev = loop[(k + m - 1) % m], v = loop[k], next = loop[(k + 1) % m];
            if (orient3d(points_[prev], points_[v], points_[next], points_[off]) != 0) polygon.push_back(v);
        }
    }

    // A vertex left in only two polygons lies, within rounding, on the edge those two near-coplanar facets share
    // (an exact hull has no such vertex): drop it from both, and drop a polygon that shrinks below a triangle (a
    // sliver flap of its neighbour). Repeats until stable; each pass removes a vertex, so it ends.
    if (tolerant && facet_count < face_count) {
        std::vector<int> uses(points_.size(), 0);
        for (bool changed = true; changed;) {
            changed = false;
            for (const auto& polygon : polygons) {
                for (const int v : polygon)
                    ++uses[static_cast<size_t>(v)];
            }
            for (auto& polygon : polygons) {
                const size_t before = polygon.size();
                polygon.erase(std::remove_if(polygon.begin(), polygon.end(),
                                             [&](int v) { return uses[static_cast<size_t>(v)] == 2; }),
                              polygon.end());
                changed = changed || polygon.size() != before;
            }
            std::fill(uses.begin(), uses.end(), 0);
            polygons.erase(std::remove_if(polygons.begin(), polygons.end(),
                                          [](const std::vector<int>& polygon) { return polygon.size() < 3; }),
                           polygons.end());
        }
    }

    // Canonical numbering: vertices by coordinates, polygons from their smallest vertex, sorted.
    std::vector<int> used;
    std::vector<int> number(points_.size(), kNone);  // kNone = not yet seen
    for (const auto& polygon : polygons) {
        for (const int v : polygon) {
            if (number[v] == kNone) {
                number[v] = 0;
                used.push_back(v);
            }
        }
    }
    std::sort(used.begin(), used.end(), [&](int i, int j) {
        if (points_[i] == points_[j]) return i < j;
        return lessXyz(points_[i], points_[j]);
    });
    hull = ConvexHull{};
    extracted_points_ = used;
    hull.vertices.reserve(used.size());
    for (size_t k = 0; k < used.size(); ++k) {
        number[used[k]] = static_cast<int>(k);
        hull.vertices.push_back(points_[used[k]]);
    }
    for (auto& polygon : polygons) {
        for (int& v : polygon)
            v = number[v];
        std::rotate(polygon.begin(), std::min_element(polygon.begin(), polygon.end()), polygon.end());
    }
    std::sort(polygons.begin(), polygons.end());
    hull.faces = std::move(polygons);

    // Planes: Newell's normal relative to the hull's bounding-box centre (in long double), d through the
    // polygon's centroid; shared with the budgeted hulls.
    detail::setNewellPlanes(hull);
    return !broken;
}

}  // namespace

namespace {

// One Quickhull and its extraction. When the tolerant extraction is not used and `pruned` is given, it gets the
// exact hull's vertices without those within `prune_distance` of the hull of their neighbours (see
// Quickhull::nearlyRedundantVertices), the set the caller may retry with; empty when there are none.
Result<ConvexHull> buildFullHullOnce(std::span<const Vec3> points, std::vector<Vec3>* exact_vertices,
                                     HullContainment* containment = nullptr, std::vector<Vec3>* pruned = nullptr,
                                     double prune_distance = 0) {
    if (points.size() > static_cast<size_t>(std::numeric_limits<int>::max() / 4)) {  // indices are int
        return makeError(ErrorKind::Processing, {}, {},
                         std::to_string(points.size()) + " points are more than a hull can index", "too-many-points");
    }
    for (size_t i = 0; i < points.size(); ++i) {
        if (!isFinite(points[i])) {
            return makeError(
                ErrorKind::Processing, {}, {},
                "point " + std::to_string(i) + " of " + std::to_string(points.size()) + " has a non-finite coordinate",
                "non-finite");
        }
    }
    // Range. Newell normals, plane offsets and the audit work in floating point on products of up to three
    // coordinate differences: beyond 1e150 they overflow, and a set whose whole extent is below 1e-150 has
    // products that underflow to zero (or subnormals). No asset lives there; refuse rather than emit a hull whose
    // planes are not finite.
    Aabb box;
    for (const Vec3& p : points) {
        if (std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}) > kMaxHullCoordinate) {
            return makeError(ErrorKind::Processing, {}, {},
                             "coordinates too large or too small for a hull: a coordinate exceeds 1e150 in magnitude",
                             "numeric-range");
        }
        box.add(p);
    }
    const Vec3 extent = points.empty() ? Vec3{} : box.extent();  // not diagonal(): its squares underflow
    const double span = std::max({extent.x, extent.y, extent.z});
    if (span > 0 && span < kMinHullExtent) {
        return makeError(ErrorKind::Processing, {}, {},
                         "coordinates too large or too small for a hull: the points span less than 1e-150",
                         "numeric-range");
    }
    Quickhull quickhull(points);
    if (!quickhull.findSimplex()) {
        std::vector<Vec3> sorted(points.begin(), points.end());
        std::sort(sorted.begin(), sorted.end(), lessXyz);
        const auto distinct = std::unique(sorted.begin(), sorted.end()) - sorted.begin();
        const std::string counts =
            std::to_string(points.size()) + " points (" + std::to_string(distinct) + " distinct)";
        if (distinct < 4) {
            return makeError(ErrorKind::Processing, {}, {}, "a hull needs 4 distinct points, got " + counts,
                             "too-few-points");
        }
        const std::string why = quickhull.degeneracy() == "collinear" ? "collinear" : "coplanar";
        return makeError(ErrorKind::Processing, {}, {}, "all " + counts + " are " + why, why);
    }
    quickhull.build();
    // Tolerant extraction first (triangles coplanar within the input's rounding merge into one polygon); if its
    // polyhedron is not a valid hull (a merge that left holes, two-polygon vertices or planes its vertices are not
    // within the check tolerance of), take the exact-only extraction, whose facets are those of the exact
    // polytope. Either way the result is then judged flat or not by the one definition (hullIsFlat): a sliver
    // that exact arithmetic sees as a solid (points coplanar to 1e-16 of their size) is not written as a body.
    const auto flatError = [&] {
        return makeError(ErrorKind::Processing, {}, {},
                         "all " + std::to_string(points.size()) +
                             " points are coplanar within rounding (the hull is thinner than 2^-20 of its size)",
                         "flat");
    };
    const double tolerance = detail::hullCheckTolerance(points);
    ConvexHull hull;
    const bool merged = quickhull.extract(true, hull);
    // The tolerant pass drops vertices; the result must still contain the exact hull's vertices (so every point).
    // A merge that leaves fewer than four polygons collapsed a solid (a prism with points on its top edges can
    // merge its cap into the sides): the exact extraction decides, and flatness is judged on what is written.
    // Both extractions write only exact-hull vertices, so "every exact vertex within the tolerance below every
    // plane" (the containment, which the report needs anyway) includes checkHull's convexity pass: the structure
    // check and the containment together are checkHull, at the cost of one pass over the planes instead of two.
    const std::vector<Vec3> extreme = quickhull.exactVertices();
    HullContainment measured;
    const auto contains = [&] {
        if (!quickhull.containmentByWalk(hull, tolerance, measured))
            measured = measureContainment(hull, extreme, tolerance);
        return measured.points_outside == 0;
    };
    if (!merged || hull.faces.size() < 4 || hull.vertices.size() < 4 || !detail::checkHullStructure(hull, tolerance) ||
        !contains()) {
        const bool closed = quickhull.extract(false, hull);
        if (closed && (hull.faces.size() < 4 || hull.vertices.size() < 4 || hullIsFlat(hull))) return flatError();
        Status check = closed ? detail::checkHullStructure(hull, tolerance)
                              : Status(makeError(ErrorKind::Processing, {}, {},
                                                 "the exact facets do not form closed polygons", "invalid-hull"));
        // The exact facets drop only vertices exactly on a facet's boundary line; their hull is accepted when
        // checkHull passes, and the containment reports what it is.
        if (check && !contains()) check = checkHull(hull, tolerance);
        if (pruned) {
            pruned->clear();
            const std::vector<int> redundant = quickhull.nearlyRedundantVertices(prune_distance);
            if (!redundant.empty()) {
                std::vector<char> drop(points.size(), 0);
                for (const int v : redundant)
                    drop[static_cast<size_t>(v)] = 1;
                for (const int v : quickhull.exactVertexIndices())
                    if (!drop[static_cast<size_t>(v)]) pruned->push_back(points[v]);
            }
        }
        if (!check) {
            return makeError(ErrorKind::Processing, {}, {},
                             "internal error: the hull failed its own check: full hull of " +
                                 std::to_string(points.size()) + " points: " + check.error().what,
                             "invalid-hull");
        }
    }
    if (hullIsFlat(hull)) return flatError();
    if (exact_vertices) *exact_vertices = extreme;
    if (containment) *containment = measured;
    return hull;
}

}  // namespace

Result<ConvexHull> buildFullHull(std::span<const Vec3> points) { return detail::buildFullHull(points, nullptr); }

Result<ConvexHull> detail::buildFullHull(std::span<const Vec3> points, std::vector<Vec3>* extreme_points,
                                         HullContainment* containment) {
    // When neither extraction passes the check, the exact hull has vertices within rounding of the hull of the
    // others (a point within 1e-15 of a hull edge makes a sliver triangle whose plane no floating point can
    // place). Such a vertex is dropped when it lies within a quarter of the check tolerance of a segment or triangle of
    // its hull neighbours (no two neighbours dropped in one round), and the hull of what remains is built again, for a
    // few rounds. The result is the full hull up to the check tolerance: every vertex an input point, and every input
    // point inside it within the tolerance (verified below, not assumed).
    const double tolerance = detail::hullCheckTolerance(points);
    const double prune_distance = 0.25 * tolerance;
    std::vector<Vec3> pruned;
    Result<ConvexHull> hull = buildFullHullOnce(points, extreme_points, containment, &pruned, prune_distance);
    if (hull ? pruned.empty() : hull.error().code != hullStatusCode(HullStatus::InternalCheck)) return hull;
    // Also when the exact extraction passed but has such vertices (a prism with points within rounding of its top
    // edges gets a sliver face per point): the pruned hull is kept when it is valid and has fewer faces.
    const auto accept = [&](const ConvexHull& candidate) {
        if (!checkHull(candidate, tolerance) || (hull && candidate.faces.size() >= hull->faces.size())) return false;
        const HullContainment measured = measureContainment(candidate, points, tolerance);
        if (measured.points_outside != 0) return false;
        if (containment) *containment = measured;
        return true;
    };
    constexpr int kMaxPruneRounds = 8;
    for (int round = 0; round < kMaxPruneRounds && !pruned.empty(); ++round) {
        std::vector<Vec3> current = std::move(pruned);
        pruned.clear();
        Result<ConvexHull> reduced = buildFullHullOnce(current, nullptr, nullptr, &pruned, prune_distance);
        if (reduced) {
            if (!accept(*reduced)) break;
            if (extreme_points) extreme_points->assign(points.begin(), points.end());
            return reduced;
        }
        if (reduced.error().code != hullStatusCode(HullStatus::InternalCheck)) return hull ? hull : reduced;
    }
    if (hull) return hull;
    // Last resort: the greedy hull with a stop distance of a fraction of the tolerance adds the farthest point
    // first and never one within that distance of the hull so far, so every input point is within the stop
    // distance of the hull of the chosen ones.
    for (const double fraction : {0.25, 0.5}) {
        detail::GreedyOptions options;
        options.max_vertices = static_cast<int>(points.size());
        options.stop_distance = fraction * tolerance;
        Result<detail::GreedyHull> greedy = detail::growGreedyHull(points, options);
        if (!greedy) break;
        std::vector<char> seen(points.size(), 0);
        std::vector<Vec3> chosen;
        for (const auto& t : greedy->triangles)
            for (const int v : t)
                if (!seen[static_cast<size_t>(v)]) seen[static_cast<size_t>(v)] = 1, chosen.push_back(points[v]);
        if (chosen.size() >= points.size()) break;
        Result<ConvexHull> reduced = buildFullHullOnce(chosen, nullptr);
        if (!reduced) {
            if (reduced.error().code == hullStatusCode(HullStatus::InternalCheck)) continue;
            return reduced;
        }
        if (accept(*reduced)) {
            if (extreme_points) extreme_points->assign(points.begin(), points.end());
            return reduced;
        }
    }
    return hull;
}

}  // namespace proxycook
