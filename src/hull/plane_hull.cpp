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
#include <optional>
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

namespace {

// The intersection of the half-spaces n_i·(x - origin) <= h_i (h_i > 0, normals unit), as a checked hull. The dual
// polytope (the convex hull of the dual points n_i / h_i) comes from buildFullHull, so its polygons are planar by
// construction and its near-concurrent planes (dual faces coplanar within rounding) already share one vertex;
// each dual polygon is one primal vertex, the best-conditioned three of its planes intersected in long double, and
// each dual vertex one primal face, the ring of dual polygons around it. Before the vertices are computed each
// h_i is pushed out to the largest n_i·(p - origin) over `points` (as evaluated), so the result contains them.
// Errors: whatever the dual full hull returns (flat, numeric range), or InternalCheck.
Result<ConvexHull> assembleHalfSpaces(Vec3 origin, const std::vector<Vec3>& normals, const std::vector<double>& h,
                                      double tolerance) {
    const int count = static_cast<int>(normals.size());
    std::vector<Vec3> dual(static_cast<size_t>(count));
    for (int i = 0; i < count; ++i)
        dual[i] = normals[i] / h[i];
    Result<ConvexHull> dual_hull = buildFullHull(dual);
    if (!dual_hull) return dual_hull.error();
    // Dual hull vertices are dual points copied exactly: back to plane indices (the first of equal planes).
    std::vector<int> order(static_cast<size_t>(count));
    for (int i = 0; i < count; ++i)
        order[i] = i;
    std::sort(order.begin(), order.end(), [&](int i, int j) {
        if (dual[i] == dual[j]) return i < j;
        return lessXyz(dual[i], dual[j]);
    });
    std::vector<int> plane_of(dual_hull->vertices.size());
    for (size_t v = 0; v < dual_hull->vertices.size(); ++v) {
        const Vec3 q = dual_hull->vertices[v];
        const auto it = std::lower_bound(order.begin(), order.end(), q,
                                         [&](int i, const Vec3& key) { return lessXyz(dual[i], key); });
        plane_of[v] = *it;
    }
    const auto& polygons = dual_hull->faces;
    std::map<std::pair<int, int>, int> polygon_of_edge;
    std::vector<int> first_polygon(dual_hull->vertices.size(), -1);
    for (int k = 0; k < static_cast<int>(polygons.size()); ++k) {
        const auto& poly = polygons[k];
        for (size_t j = 0; j < poly.size(); ++j) {
            polygon_of_edge[{poly[j], poly[(j + 1) % poly.size()]}] = k;
            if (first_polygon[poly[j]] < 0) first_polygon[poly[j]] = k;
        }
    }
    ConvexHull hull;
    for (const auto& poly : polygons) {
        std::vector<int> planes;
        for (const int v : poly)
            planes.push_back(plane_of[v]);
        hull.vertices.push_back(origin + intersectPlanes(planes, normals, h));
    }
    for (int v = 0; v < static_cast<int>(dual_hull->vertices.size()); ++v) {
        std::vector<int> ring;
        const int start = first_polygon[v];
        int k = start;
        do {
            ring.push_back(k);
            const auto& poly = polygons[k];
            const size_t pos = std::find(poly.begin(), poly.end(), v) - poly.begin();
            const int w = poly[(pos + 1) % poly.size()];
            const auto it = polygon_of_edge.find({w, v});
            if (it == polygon_of_edge.end()) break;
            k = it->second;
        } while (k != start && ring.size() <= polygons.size());
        hull.faces.push_back(std::move(ring));
    }
    // The ring's direction around a dual vertex maps to one orientation of the primal face; make each face
    // counter-clockwise about its plane's outward normal.
    for (size_t f = 0; f < hull.faces.size(); ++f) {
        auto& face = hull.faces[f];
        const Vec3 n = normals[plane_of[f]];
        Vec3 newell;
        for (size_t k = 0; k < face.size(); ++k)
            newell += cross(hull.vertices[face[k]] - origin, hull.vertices[face[(k + 1) % face.size()]] - origin);
        if (dot(newell, n) < 0) std::reverse(face.begin(), face.end());
    }
    // Canonical form and planes of the vertices as written (Newell, as every builder).
    std::vector<int> by_position(hull.vertices.size());
    for (size_t v = 0; v < by_position.size(); ++v)
        by_position[v] = static_cast<int>(v);
    std::sort(by_position.begin(), by_position.end(), [&](int i, int j) {
        if (hull.vertices[i] == hull.vertices[j]) return i < j;
        return lessXyz(hull.vertices[i], hull.vertices[j]);
    });
    std::vector<int> number(hull.vertices.size());
    std::vector<Vec3> sorted;
    for (size_t k = 0; k < by_position.size(); ++k) {
        number[by_position[k]] = static_cast<int>(k);
        sorted.push_back(hull.vertices[by_position[k]]);
    }
    hull.vertices = std::move(sorted);
    for (auto& face : hull.faces) {
        for (int& v : face)
            v = number[v];
        std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());
    }
    // Faces in sorted order, each with the plane it came from. The chosen planes are written as they are when
    // the computed vertices lie within the check tolerance of them (they are the full hull's own planes, so equal
    // inputs give equal planes); otherwise every plane is refitted to its face's vertices as written (Newell).
    std::vector<int> face_order(hull.faces.size());
    for (size_t f = 0; f < face_order.size(); ++f)
        face_order[f] = static_cast<int>(f);
    std::sort(face_order.begin(), face_order.end(), [&](int a, int b) { return hull.faces[a] < hull.faces[b]; });
    std::vector<std::vector<int>> faces;
    for (const int f : face_order) {
        faces.push_back(std::move(hull.faces[f]));
        const int i = plane_of[f];
        hull.planes.push_back({normals[i], -(h[i] + dot(normals[i], origin))});
    }
    hull.faces = std::move(faces);
    if (checkHull(hull, tolerance)) return hull;
    detail::setNewellPlanes(hull);
    if (Status check = checkHull(hull, tolerance); !check) return check.error();
    return hull;
}

Result<ConvexHull> intersectHalfSpaces(std::span<const Vec3> points, Vec3 origin, const std::vector<Vec3>& normals,
                                       std::vector<double> h, double tolerance) {
    const int count = static_cast<int>(normals.size());
    for (int i = 0; i < count; ++i) {
        for (const Vec3& p : points)
            h[i] = std::max(h[i], dot(normals[i], p - origin));
        if (!(h[i] > 0))
            return makeError(ErrorKind::Processing, {}, {},
                             "the hull is too flat to find a strictly interior point for its planes", "flat");
    }
    // When the chosen planes do not meet in the computed vertices within the tolerance (near-concurrent planes
    // share one vertex), the planes are refitted to the vertices, which can move a face inward by a few
    // tolerances: then every plane is pushed out by what the farthest point exceeds plus one tolerance, and the
    // intersection is computed again. A few rounds of at most a few tolerances each (1e-9 of the size): the
    // result contains every point, as every plane hull must.
    constexpr int kMaxPushRounds = 4;
    Result<ConvexHull> hull = assembleHalfSpaces(origin, normals, h, tolerance);
    for (int round = 0; hull; ++round) {
        const HullContainment containment = measureContainment(*hull, points, tolerance);
        if (containment.points_outside == 0) return hull;
        if (round == kMaxPushRounds)
            return makeError(ErrorKind::Processing, {}, {},
                             "internal error: the plane hull does not contain its points: " +
                                 std::to_string(containment.points_outside) + " outside by up to " +
                                 std::to_string(containment.max_outside_distance),
                             "invalid-hull");
        const double push = containment.max_outside_distance + tolerance;
        for (double& hi : h)
            hi += push;
        hull = assembleHalfSpaces(origin, normals, h, tolerance);
    }
    return hull;
}

}  // namespace

namespace detail {

Result<ConvexHull> buildPlaneHullOfFullHull(std::span<const Vec3> points, const ConvexHull& full, int max_planes,
                                            double tolerance) {
    if (Status budget = checkPlaneBudget(max_planes, tolerance); !budget) return budget.error();
    const int plane_count = static_cast<int>(full.planes.size());
    if (plane_count <= max_planes && tolerance == 0) return full;
    const double check_tolerance = hullCheckTolerance(points);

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
                             "the hull is too flat to find a strictly interior point for its planes", "flat");
        // Dual points beyond 1e150 (a plane within 1e-150 of the centre: a sliver thinner than any asset) would
        // overflow the greedy hull's products, as coordinates beyond 1e150 would the full hull's.
        if (hi < 1e-150)
            return makeError(ErrorKind::Processing, {}, {},
                             "the hull is too thin for a plane hull: a plane lies within 1e-150 of its centre",
                             "numeric-range");
        h[i] = hi;
        dual[i] = normals[i] / hi;
    }

    // The hull's own planes, chosen greedily in the dual.
    Aabb dual_box;
    for (const Vec3& q : dual)
        dual_box.add(q);
    const Vec3 zero{};
    detail::GreedyOptions options;
    options.max_vertices = max_planes;
    options.stop_distance = tolerance * dual_box.diagonal();
    options.must_contain = &zero;
    Result<detail::GreedyHull> greedy = detail::growGreedyHull(dual, options);
    std::optional<Error> first_error;
    if (greedy && greedy->contains_target && greedy->vertex_count <= max_planes) {
        std::vector<char> seen(static_cast<size_t>(plane_count), 0);
        std::vector<Vec3> chosen_normals;
        std::vector<double> chosen_h;
        for (const auto& t : greedy->triangles)
            for (const int v : t)
                if (!seen[static_cast<size_t>(v)]) {
                    seen[static_cast<size_t>(v)] = 1;
                    chosen_normals.push_back(normals[v]);
                    chosen_h.push_back(h[v]);
                }
        Result<ConvexHull> hull = intersectHalfSpaces(points, origin, chosen_normals, chosen_h, check_tolerance);
        if (hull && static_cast<int>(hull->planes.size()) <= max_planes && !hullIsFlat(*hull)) return hull;
        if (!hull) first_error = hull.error();
    } else if (!greedy) {
        first_error = greedy.error();
    }

    // The hull's own planes cannot bound it within the budget (a box needs all 6), or their intersection did not
    // survive rounding. Then the smallest (by volume) of these bounding polytopes, each plane pushed out to the
    // points: the face planes of a simplified hull with at most max_planes faces (V vertices give at most
    // 2V - 4); a tetrahedron with normals (+-1/ex, +-1/ey, +-1/ez) for the box extents e; with 5 planes a
    // triangular prism along each axis; with 6 the bounding box. The fixed shapes are always well-conditioned
    // (a simplified hull of a thin set can have near-parallel planes whose pushed-out intersection is a huge
    // sliver), so a result always exists.
    Aabb box;
    for (const Vec3& v : full.vertices)
        box.add(v);
    const Vec3 e = box.extent();
    const double ex = std::max(e.x, 1e-300), ey = std::max(e.y, 1e-300), ez = std::max(e.z, 1e-300);
    std::vector<std::vector<Vec3>> candidates;
    for (int vertices = std::max(4, (max_planes + 4) / 2), tries = 0;
         vertices >= 4 && tries<3; vertices = vertices> 10 ? vertices * 3 / 4 : vertices - 1, ++tries) {
        Result<ConvexHull> inner = buildSimplifiedHull(full.vertices, vertices, 0);
        if (!inner) {
            if (!first_error) first_error = inner.error();
            continue;
        }
        std::vector<Vec3> n;
        for (const Plane& plane : inner->planes)
            n.push_back(plane.normal);
        candidates.push_back(std::move(n));
    }
    {
        std::vector<Vec3> tetra;
        for (const Vec3 s : {Vec3{1, 1, 1}, Vec3{1, -1, -1}, Vec3{-1, 1, -1}, Vec3{-1, -1, 1}}) {
            const Vec3 t = Vec3{s.x / ex, s.y / ey, s.z / ez};
            tetra.push_back(t / length(t));
        }
        candidates.push_back(std::move(tetra));
    }
    if (max_planes >= 5) {
        const double pi = 3.14159265358979323846;
        for (int axis = 0; axis < 3; ++axis) {
            std::vector<Vec3> prism;
            Vec3 along, u, w;
            along[axis] = 1;
            u[(axis + 1) % 3] = 1;
            w[(axis + 2) % 3] = 1;
            const double eu = std::max(e[(axis + 1) % 3], 1e-300), ew = std::max(e[(axis + 2) % 3], 1e-300);
            prism.push_back(along);
            prism.push_back(-along);
            for (int k = 0; k < 3; ++k) {
                const double t = 2 * pi * k / 3;
                {
                    const Vec3 dir = u * (std::cos(t) / eu) + w * (std::sin(t) / ew);
                    prism.push_back(dir / length(dir));
                }
            }
            candidates.push_back(std::move(prism));
        }
    }
    if (max_planes >= 6) candidates.push_back({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}});
    std::optional<ConvexHull> best;
    double best_volume = HUGE_VAL;
    for (const auto& n : candidates) {
        std::vector<double> start_h(n.size(), -HUGE_VAL);
        for (size_t i = 0; i < n.size(); ++i)
            for (const Vec3& v : full.vertices)
                start_h[i] = std::max(start_h[i], dot(n[i], v - origin));
        Result<ConvexHull> hull = intersectHalfSpaces(points, origin, n, start_h, check_tolerance);
        if (!hull) {
            if (!first_error) first_error = hull.error();
            continue;
        }
        if (static_cast<int>(hull->planes.size()) > max_planes || hullIsFlat(*hull)) continue;
        const double volume = hullVolume(*hull);
        if (volume < best_volume) best_volume = volume, best = std::move(hull).value();
    }
    if (best) return *best;
    Error error = first_error
                      ? *first_error
                      : makeError(ErrorKind::Processing, {}, {}, "no plane hull within the budget", "invalid-hull");
    if (error.code == "invalid-hull" && error.what.rfind("internal error", 0) != 0)
        error.what = "internal error: the hull failed its own check: plane hull: " + error.what;
    return error;
}

}  // namespace detail

}  // namespace proxycook
