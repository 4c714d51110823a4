// measureContainment and checkHull: floating-point audits of a finished hull (any mode), with tolerances in model
// units. They do not use the exact predicates: they judge the doubles that will be written.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "hull/budget_hulls.h"
#include "hull/hull.h"
#include "hull/plane_query.h"

namespace proxycook {
namespace {

// Shortest-ish human form for messages: 2.1e-06 -> "2.1e-06", 0.5 -> "0.5".
std::string formatNumber(double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", x);
    return buffer;
}

Status invalid(std::string what) { return makeError(ErrorKind::Processing, {}, {}, std::move(what), "invalid-hull"); }

// A unit normal may be off by rounding of its normalisation only.
constexpr double kUnitTolerance = 1e-9;

}  // namespace

const char* hullStatusCode(HullStatus status) {
    switch (status) {
        case HullStatus::TooFewPoints:
            return "too-few-points";
        case HullStatus::Collinear:
            return "collinear";
        case HullStatus::Coplanar:
            return "coplanar";
        case HullStatus::Flat:
            return "flat";
        case HullStatus::NonFinite:
            return "non-finite";
        case HullStatus::NumericRange:
            return "numeric-range";
        case HullStatus::TooManyPoints:
            return "too-many-points";
        case HullStatus::BadBudget:
            return "bad-budget";
        case HullStatus::BadQuantize:
            return "bad-quantize";
        case HullStatus::EngineLimit:
            return "engine-limit";
        case HullStatus::InternalCheck:
            return "invalid-hull";
    }
    return "invalid-hull";
}

std::optional<HullStatus> hullStatusOf(const Error& error) {
    for (const HullStatus status : kAllHullStatuses) {
        if (error.code == hullStatusCode(status)) return status;
    }
    return std::nullopt;
}

bool hullStatusIsDegenerate(HullStatus status) {
    return status == HullStatus::TooFewPoints || status == HullStatus::Collinear || status == HullStatus::Coplanar ||
           status == HullStatus::Flat;
}

double hullVolume(const ConvexHull& hull) {
    Aabb box;
    for (const Vec3& v : hull.vertices)
        box.add(v);
    const Vec3 c = box.center();
    double volume = 0;
    for (const auto& face : hull.faces) {
        if (face.size() < 3) continue;
        const Vec3 a = hull.vertices[static_cast<size_t>(face[0])] - c;
        for (size_t k = 1; k + 1 < face.size(); ++k) {
            const Vec3 b = hull.vertices[static_cast<size_t>(face[k])] - c;
            const Vec3 d = hull.vertices[static_cast<size_t>(face[k + 1])] - c;
            volume += dot(a, cross(b, d));
        }
    }
    return volume / 6;
}

double hullRelativeThickness(const ConvexHull& hull) {
    Aabb box;
    for (const Vec3& v : hull.vertices)
        box.add(v);
    const double diagonal = box.diagonal();
    if (hull.vertices.empty() || !(diagonal > 0)) return 0;
    double thinnest = HUGE_VAL;
    for (const Plane& plane : hull.planes) {
        double deepest = 0;
        for (const Vec3& v : hull.vertices)
            deepest = std::max(deepest, -plane.distance(v));
        thinnest = std::min(thinnest, deepest);
    }
    return hull.planes.empty() ? 0 : thinnest / diagonal;
}

bool hullIsFlat(const ConvexHull& hull) {
    Aabb box;
    for (const Vec3& v : hull.vertices)
        box.add(v);
    const double diagonal = box.diagonal();
    if (hull.vertices.size() < 4 || hull.faces.size() < 4 || !(diagonal > 0)) return true;
    if (hullVolume(hull) >= kFlatRelativeThickness * diagonal * diagonal * diagonal) return false;
    return hullRelativeThickness(hull) < kFlatRelativeThickness;
}

HullContainment measureContainment(const ConvexHull& hull, std::span<const Vec3> points, double tolerance) {
    // Per point the scan this replaces took worst = max(0, max over planes of distance), counted worst >
    // tolerance and kept the largest worst. worst >= 0, so a negative tolerance counts every point and a NaN one
    // none; otherwise a point counts exactly when some plane has it more than `tolerance` above. The maximum is
    // max(0, every non-NaN distance), reached by querying each plane above min(tolerance, best so far).
    HullContainment result;
    if (points.empty()) return result;
    const bool count_by_query = tolerance >= 0;
    if (tolerance < 0) result.points_outside = static_cast<int>(points.size());
    const PlaneQuery query(points);
    std::vector<unsigned char> outside(count_by_query ? points.size() : 0, 0);
    double best = 0;
    for (const Plane& plane : hull.planes) {
        const auto threshold = [&] { return count_by_query ? std::min(tolerance, best) : best; };
        query.visitAbove(plane, threshold(), [&](int index, double distance) {
            if (count_by_query && distance > tolerance) outside[static_cast<size_t>(index)] = 1;
            best = std::max(best, distance);
            return threshold();
        });
    }
    if (count_by_query) result.points_outside = static_cast<int>(std::count(outside.begin(), outside.end(), 1));
    result.max_outside_distance = best;
    return result;
}

namespace {

// checkHull, with or without its O(vertices x log faces) convexity pass (every vertex against every plane).
Status checkHullParts(const ConvexHull& hull, double tolerance, bool convexity) {
    const int vertex_count = static_cast<int>(hull.vertices.size());
    const int face_count = static_cast<int>(hull.faces.size());
    const std::string tol = " (tolerance " + formatNumber(tolerance) + ")";
    if (vertex_count < 4) return invalid("hull has " + std::to_string(vertex_count) + " vertices, needs at least 4");
    if (face_count < 4) return invalid("hull has " + std::to_string(face_count) + " faces, needs at least 4");
    if (hull.planes.size() != hull.faces.size()) {
        return invalid("hull has " + std::to_string(face_count) + " faces but " + std::to_string(hull.planes.size()) +
                       " planes");
    }
    for (int v = 0; v < vertex_count; ++v) {
        if (!isFinite(hull.vertices[v])) return invalid("vertex " + std::to_string(v) + " is not finite");
    }
    for (int f = 0; f < face_count; ++f) {
        const Plane& plane = hull.planes[f];
        if (!isFinite(plane.normal) || !std::isfinite(plane.d)) {
            return invalid("plane " + std::to_string(f) + " is not finite");
        }
        const double norm = length(plane.normal);
        if (std::fabs(norm - 1) > kUnitTolerance) {
            return invalid("plane " + std::to_string(f) + " normal has length " + std::to_string(norm) +
                           ", not 1 (tolerance " + formatNumber(kUnitTolerance) + ")");
        }
    }

    // Faces: valid indices, no repeats, planar, counter-clockwise seen from outside (Newell normal along the plane's).
    std::vector<std::pair<int, int>> edges;  // directed, as the faces run them
    std::vector<int> uses(static_cast<size_t>(vertex_count), 0);
    for (int f = 0; f < face_count; ++f) {
        const std::vector<int>& face = hull.faces[f];
        const std::string name = "face " + std::to_string(f);
        if (face.size() < 3) return invalid(name + " has " + std::to_string(face.size()) + " vertices, needs 3");
        std::vector<int> sorted = face;
        std::sort(sorted.begin(), sorted.end());
        if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
            return invalid(name + " repeats vertex " +
                           std::to_string(*std::adjacent_find(sorted.begin(), sorted.end())));
        }
        Vec3 newell;
        const Vec3 origin = hull.vertices[std::clamp(face[0], 0, vertex_count - 1)];
        for (size_t k = 0; k < face.size(); ++k) {
            const int a = face[k], b = face[(k + 1) % face.size()];
            if (a < 0 || a >= vertex_count) {
                return invalid(name + " vertex index " + std::to_string(a) + " out of range (" +
                               std::to_string(vertex_count) + " vertices)");
            }
            const double distance = std::fabs(hull.planes[f].distance(hull.vertices[a]));
            if (distance > tolerance) {
                return invalid(name + " vertex " + std::to_string(a) + " is " + formatNumber(distance) +
                               " off its own plane" + tol);
            }
            if (b >= 0 && b < vertex_count) {
                const Vec3 p = hull.vertices[a] - origin, q = hull.vertices[b] - origin;
                newell += cross(p, q);
            }
            edges.emplace_back(a, b);
            ++uses[a];
        }
        if (!(dot(newell, hull.planes[f].normal) > 0)) {
            return invalid(name + " is not counter-clockwise seen from outside its plane " + std::to_string(f));
        }
    }

    // Convexity: every vertex on or below every plane. The first offender in (face, vertex) order is reported, as
    // a scan of every pair would; the query skips only vertices that provably are not above.
    const PlaneQuery query(convexity ? std::span<const Vec3>(hull.vertices) : std::span<const Vec3>());
    for (int f = 0; f < face_count && convexity; ++f) {
        int first = vertex_count;
        query.visitAbove(hull.planes[f], tolerance, [&first, tolerance](int v, double) {
            first = std::min(first, v);
            return tolerance;
        });
        if (first < vertex_count) {
            const double distance = hull.planes[f].distance(hull.vertices[first]);
            return invalid("vertex " + std::to_string(first) + " is " + formatNumber(distance) +
                           " above the plane of face " + std::to_string(f) + tol);
        }
    }

    // Closed 2-manifold: each directed edge once, with its reverse once; every vertex on >= 3 faces; Euler.
    std::sort(edges.begin(), edges.end());
    for (size_t k = 0; k < edges.size(); ++k) {
        const auto [a, b] = edges[k];
        if (k + 1 < edges.size() && edges[k + 1] == edges[k]) {
            return invalid("edge " + std::to_string(a) + "-" + std::to_string(b) + " is used twice in one direction");
        }
        if (!std::binary_search(edges.begin(), edges.end(), std::make_pair(b, a))) {
            return invalid("edge " + std::to_string(a) + "-" + std::to_string(b) + " has no opposite edge (hole)");
        }
    }
    for (int v = 0; v < vertex_count; ++v) {
        if (uses[v] < 3) {
            return invalid("vertex " + std::to_string(v) + " is used by " + std::to_string(uses[v]) +
                           " faces, needs at least 3");
        }
    }
    const long long euler = static_cast<long long>(vertex_count) - static_cast<long long>(edges.size() / 2) +
                            static_cast<long long>(face_count);
    if (euler != 2) {
        return invalid("V - E + F = " + std::to_string(vertex_count) + " - " + std::to_string(edges.size() / 2) +
                       " + " + std::to_string(face_count) + " = " + std::to_string(euler) + ", not 2");
    }
    return Ok{};
}

}  // namespace

Status checkHull(const ConvexHull& hull, double tolerance) { return checkHullParts(hull, tolerance, true); }

Status detail::checkHullStructure(const ConvexHull& hull, double tolerance) {
    return checkHullParts(hull, tolerance, false);
}

}  // namespace proxycook
