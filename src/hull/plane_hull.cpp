// The seed talk's plane minimisation: a hull with at most N planes that contains every input point.
//
// Polar duality about an interior origin o (the centroid of the full hull's vertices, strictly inside): the
// half-space n·(x - o) <= h (h > 0) maps to the dual point n / h. A set of half-spaces bounds a region exactly when
// o is strictly inside the convex hull of their dual points, and then
//   - each dual vertex (a kept plane) is one primal face, whose corners are the dual faces around it, and
//   - each dual face m·y = 1 (scaled) is one primal vertex x = o + m, on every plane of that face.
// So the greedy (simplified) hull of the dual points with N vertices picks N of the full hull's planes: the dual
// volume it maximises is the primal volume it minimises. Dual points inside a dual face or on a dual edge are planes
// that only touch the result at a vertex or edge: redundant, dropped.
//
// Boundedness. The greedy first grows the dual hull until it contains o strictly (GreedyOptions::must_contain),
// only then spends the rest of the budget on volume. If that alone needs more than N planes (a box needs all 6 of
// its planes: any 5 leave an unbounded prism), the budget cannot be met with the hull's own planes and the build
// fails with "plane-budget" rather than adding planes that are not faces of the full hull.
//
// Precision. h_i is the largest n_i·(v - o) over all full-hull vertices, so every vertex is below every plane as
// evaluated; vertices are three-plane intersections (the best-conditioned triple of the dual face) in long double.
// A final audit pushes out any plane that an input point still exceeds by rounding.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "hull/budget_hulls.h"

namespace proxycook {
namespace {

struct LongVec {
    long double x = 0, y = 0, z = 0;
};

LongVec toLong(Vec3 v) { return {v.x, v.y, v.z}; }
LongVec crossL(LongVec a, LongVec b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
long double dotL(LongVec a, LongVec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Intersection of n_a·y = h_a, n_b·y = h_b, n_c·y = h_c (y relative to the origin), choosing from `planes` the
// best-conditioned triple: the first plane, the one most across it, then the one most off both.
Vec3 intersectPlanes(const std::vector<int>& planes, const std::vector<Vec3>& normals, const std::vector<double>& h) {
    const int a = planes[0];
    int b = planes[1];
    long double best = -1;
    for (int p : planes) {
        const LongVec c = crossL(toLong(normals[a]), toLong(normals[p]));
        const long double l = dotL(c, c);
        if (l > best) best = l, b = p;
    }
    const LongVec ab = crossL(toLong(normals[a]), toLong(normals[b]));
    int c = planes[2];
    best = -1;
    for (int p : planes) {
        const long double l = std::fabs(dotL(ab, toLong(normals[p])));
        if (l > best) best = l, c = p;
    }
    const LongVec na = toLong(normals[a]), nb = toLong(normals[b]), nc = toLong(normals[c]);
    const long double det = dotL(na, crossL(nb, nc));
    const LongVec bc = crossL(nb, nc), ca = crossL(nc, na);
    const long double ha = h[a], hb = h[b], hc = h[c];
    const LongVec y{(ha * bc.x + hb * ca.x + hc * ab.x) / det, (ha * bc.y + hb * ca.y + hc * ab.y) / det,
                    (ha * bc.z + hb * ca.z + hc * ab.z) / det};
    return {static_cast<double>(y.x), static_cast<double>(y.y), static_cast<double>(y.z)};
}

Status checkPlaneBudget(int max_planes, double tolerance) {
    if (max_planes < 4)
        return makeError(ErrorKind::Usage, {}, {},
                         "max-planes must be at least 4 (got " + std::to_string(max_planes) + ")", "bad-budget");
    if (!(tolerance >= 0) || !std::isfinite(tolerance))
        return makeError(ErrorKind::Usage, {}, {}, "tolerance must be a finite number >= 0", "bad-budget");
    return Ok{};
}

}  // namespace

Result<ConvexHull> buildPlaneHull(std::span<const Vec3> points, int max_planes, double tolerance) {
    if (Status budget = checkPlaneBudget(max_planes, tolerance); !budget) return budget.error();
    Result<ConvexHull> full = buildFullHull(points);
    if (!full) return full.error();
    return detail::buildPlaneHullOfFullHull(points, *full, max_planes, tolerance);
}

namespace detail {

Result<ConvexHull> buildPlaneHullOfFullHull(std::span<const Vec3> points, const ConvexHull& full, int max_planes,
                                            double tolerance) {
    if (Status budget = checkPlaneBudget(max_planes, tolerance); !budget) return budget.error();
    const int plane_count = static_cast<int>(full.planes.size());
    if (plane_count <= max_planes && tolerance == 0) return full;

    Vec3 origin;
    for (const Vec3& v : full.vertices)
        origin += v;
    origin = origin / static_cast<double>(full.vertices.size());

    std::vector<Vec3> normals(plane_count), dual(plane_count);
    std::vector<double> h(plane_count);
    for (int i = 0; i < plane_count; ++i) {
        normals[i] = full.planes[i].normal;
        double hi = -HUGE_VAL;
        for (const Vec3& v : full.vertices)
            hi = std::max(hi, dot(normals[i], v - origin));
        if (!(hi > 0))
            return makeError(ErrorKind::Processing, {}, {},
                             "the hull is too flat to find a strictly interior point for its planes", "degenerate");
        // Dual points beyond 1e150 (a plane within 1e-150 of the centre: a sliver thinner than any asset) would
        // overflow the greedy hull's products, as coordinates beyond 1e150 would the full hull's.
        if (hi < 1e-150)
            return makeError(ErrorKind::Processing, {}, {},
                             "the hull is too thin for a plane hull: a plane lies within 1e-150 of its centre",
                             "numeric-range");
        h[i] = hi;
        dual[i] = normals[i] / hi;
    }

    Aabb dual_box;
    for (const Vec3& q : dual)
        dual_box.add(q);
    const Vec3 zero{};
    detail::GreedyOptions options;
    options.max_vertices = max_planes;
    options.stop_distance = tolerance * dual_box.diagonal();
    options.must_contain = &zero;
    Result<detail::GreedyHull> greedy = detail::growGreedyHull(dual, options);
    if (!greedy) return greedy.error();
    if (!greedy->contains_target)
        return makeError(ErrorKind::Processing, {}, {},
                         "the hull's planes do not bound a region about its centroid (numerically degenerate hull)",
                         "degenerate");
    if (greedy->vertex_count > max_planes)
        return makeError(ErrorKind::Processing, {}, {},
                         "max-planes " + std::to_string(max_planes) + " cannot bound the hull with its own planes: " +
                             std::to_string(greedy->vertex_count) + " are needed",
                         "plane-budget");
    const detail::PolygonMesh mesh = detail::mergeCoplanar(dual, *greedy);

    // Dual polygons are primal vertices; each kept dual vertex is a primal face: the dual polygons around it.
    std::map<std::pair<int, int>, int> polygon_of_edge;
    std::map<int, int> first_polygon;  // dual vertex -> a polygon containing it
    for (int k = 0; k < static_cast<int>(mesh.polygons.size()); ++k) {
        const auto& poly = mesh.polygons[k];
        for (size_t j = 0; j < poly.size(); ++j) {
            polygon_of_edge[{poly[j], poly[(j + 1) % poly.size()]}] = k;
            first_polygon.emplace(poly[j], k);
        }
    }
    std::vector<int> kept_planes;
    std::vector<std::vector<int>> faces;
    for (const auto& [v, start] : first_polygon) {
        std::vector<int> ring;
        int k = start;
        do {
            ring.push_back(k);
            const auto& poly = mesh.polygons[k];
            const size_t pos = std::find(poly.begin(), poly.end(), v) - poly.begin();
            const int w = poly[(pos + 1) % poly.size()];
            k = polygon_of_edge.at({w, v});
        } while (k != start && ring.size() <= mesh.polygons.size());
        kept_planes.push_back(v);
        faces.push_back(std::move(ring));
    }

    // Audit and vertices: push out any plane an input point exceeds (rounding only), then intersect.
    ConvexHull hull;
    for (int pass = 0; pass < 2; ++pass) {
        hull.vertices.clear();
        for (const auto& poly : mesh.polygons)
            hull.vertices.push_back(origin + intersectPlanes(poly, normals, h));
        hull.planes.clear();
        for (int i : kept_planes)
            hull.planes.push_back({normals[i], -(h[i] + dot(normals[i], origin))});
        bool pushed = false;
        for (size_t f = 0; f < kept_planes.size(); ++f) {
            double worst = 0;
            for (const Vec3& p : points)
                worst = std::max(worst, hull.planes[f].distance(p));
            if (worst > 0) h[kept_planes[f]] += worst, pushed = true;
        }
        if (!pushed) break;
    }
    hull.faces = std::move(faces);
    // The ring's direction around a dual vertex maps to one orientation of the primal face; make each face
    // counter-clockwise about its outward normal.
    for (size_t f = 0; f < hull.faces.size(); ++f) {
        auto& face = hull.faces[f];
        Vec3 newell;
        for (size_t k = 0; k < face.size(); ++k)
            newell += cross(hull.vertices[face[k]] - origin, hull.vertices[face[(k + 1) % face.size()]] - origin);
        if (dot(newell, hull.planes[f].normal) < 0) std::reverse(face.begin(), face.end());
        std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());
    }
    return hull;
}

}  // namespace detail

}  // namespace proxycook
