// Separating axis test between convex polyhedra (see hull_intersect.h for the method and its tolerance).
#include "hull/hull_intersect.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace proxycook {

namespace {

// A hull prepared for the test: vertices relative to the shared local origin, one outward unit normal and a point
// per face, and each edge with its endpoints and the normals of its two faces.
struct PreparedHull {
    std::vector<Vec3> vertices;
    std::vector<Vec3> face_normals;
    std::vector<Vec3> face_points;  // a vertex of each face
    struct Edge {
        int from = 0, to = 0;
        int face_left = -1, face_right = -1;  // -1 when the face set is not a closed manifold there
    };
    std::vector<Edge> edges;
    Vec3 centroid;  // vertex mean: inside a convex hull
};

Vec3 newellNormal(const std::vector<Vec3>& vertices, const std::vector<int>& face) {
    Vec3 n;
    for (size_t i = 0; i < face.size(); ++i) {
        const Vec3& p = vertices[static_cast<size_t>(face[i])];
        const Vec3& q = vertices[static_cast<size_t>(face[(i + 1) % face.size()])];
        n.x += (p.y - q.y) * (p.z + q.z);
        n.y += (p.z - q.z) * (p.x + q.x);
        n.z += (p.x - q.x) * (p.y + q.y);
    }
    return n;
}

bool validFace(const ConvexHull& hull, const std::vector<int>& face) {
    if (face.size() < 3) return false;
    for (int index : face)
        if (index < 0 || static_cast<size_t>(index) >= hull.vertices.size()) return false;
    return true;
}

PreparedHull prepare(const ConvexHull& hull, Vec3 origin) {
    PreparedHull p;
    p.vertices.reserve(hull.vertices.size());
    for (const Vec3& v : hull.vertices) {
        p.vertices.push_back(v - origin);
        p.centroid += v - origin;
    }
    if (!p.vertices.empty()) p.centroid = p.centroid / static_cast<double>(p.vertices.size());

    // Edge key (low, high) -> index into p.edges; std::map keeps the order deterministic.
    std::map<std::pair<int, int>, size_t> edge_index;
    for (const std::vector<int>& face : hull.faces) {
        if (!validFace(hull, face)) continue;
        Vec3 n = newellNormal(p.vertices, face);
        double len = length(n);
        if (!(len > 0) || !std::isfinite(len)) continue;  // a degenerate sliver: its edges still get tested
        n = n / len;
        const Vec3& point = p.vertices[static_cast<size_t>(face[0])];
        if (dot(n, point - p.centroid) < 0) n = -n;  // defensive: keep normals outward whatever the winding
        const int face_id = static_cast<int>(p.face_normals.size());
        p.face_normals.push_back(n);
        p.face_points.push_back(point);
        for (size_t i = 0; i < face.size(); ++i) {
            const int u = face[i];
            const int v = face[(i + 1) % face.size()];
            if (u == v) continue;
            auto key = std::minmax(u, v);
            auto [it, inserted] = edge_index.try_emplace({key.first, key.second}, p.edges.size());
            if (inserted) {
                p.edges.push_back({key.first, key.second, face_id, -1});
            } else {
                PreparedHull::Edge& edge = p.edges[it->second];
                if (edge.face_right == -1 && edge.face_left != face_id)
                    edge.face_right = face_id;
                else
                    edge.face_left = edge.face_right = -1;  // three or more faces: not manifold here
            }
        }
    }
    for (PreparedHull::Edge& edge : p.edges)
        if (edge.face_right == -1) edge.face_left = -1;  // an open edge: no Gauss-map arc
    return p;
}

// Largest over a's faces of the signed distance from the face plane to b's deepest vertex.
double faceQuery(const PreparedHull& a, const PreparedHull& b) {
    double best = -HUGE_VAL;
    for (size_t f = 0; f < a.face_normals.size(); ++f) {
        const Vec3& n = a.face_normals[f];
        const Vec3& p = a.face_points[f];
        double lowest = HUGE_VAL;
        for (const Vec3& v : b.vertices)
            lowest = std::min(lowest, dot(n, v - p));
        best = std::max(best, lowest);
    }
    return best;
}

// Gregorius: edges (a: normals n1, n2) and (b: normals m1, m2) build a face of the Minkowski difference A - B when
// the arcs n1n2 and (-m1)(-m2) cross on the Gauss map: with b_x_a = n2 x n1 and d_x_c = (-m2) x (-m1),
//   (c·b_x_a)(d·b_x_a) < 0, (a·d_x_c)(b·d_x_c) < 0 and (c·b_x_a)(b·d_x_c) > 0   (a = n1, b = n2, c = -m1, d = -m2).
struct GaussArc {
    Vec3 a, b, b_x_a;
    bool valid = false;  // false on open or non-manifold edges
};

std::vector<GaussArc> gaussArcs(const PreparedHull& p, bool negate) {
    std::vector<GaussArc> arcs(p.edges.size());
    for (size_t e = 0; e < p.edges.size(); ++e) {
        const PreparedHull::Edge& edge = p.edges[e];
        if (edge.face_left < 0) continue;
        Vec3 a = p.face_normals[static_cast<size_t>(edge.face_left)];
        Vec3 b = p.face_normals[static_cast<size_t>(edge.face_right)];
        if (negate) a = -a, b = -b;
        arcs[e] = {a, b, cross(b, a), true};
    }
    return arcs;
}

// Largest gap over the edge pairs of a and b that are Minkowski faces (all pairs at an edge without a Gauss arc).
// Stops early once the gap exceeds `stop`.
double edgeQuery(const PreparedHull& a, const PreparedHull& b, double stop) {
    const std::vector<GaussArc> arcs_a = gaussArcs(a, false);
    const std::vector<GaussArc> arcs_b = gaussArcs(b, true);
    double best = -HUGE_VAL;
    for (size_t i = 0; i < a.edges.size(); ++i) {
        const PreparedHull::Edge& ea = a.edges[i];
        const GaussArc& arc_a = arcs_a[i];
        const Vec3 pa = a.vertices[static_cast<size_t>(ea.from)];
        const Vec3 da = a.vertices[static_cast<size_t>(ea.to)] - pa;
        const double la = length(da);
        for (size_t j = 0; j < b.edges.size(); ++j) {
            const GaussArc& arc_b = arcs_b[j];
            const bool manifold = arc_a.valid && arc_b.valid;
            if (manifold) {
                const double cba = dot(arc_b.a, arc_a.b_x_a);
                const double dba = dot(arc_b.b, arc_a.b_x_a);
                const double adc = dot(arc_a.a, arc_b.b_x_a);
                const double bdc = dot(arc_a.b, arc_b.b_x_a);
                if (!(cba * dba < 0 && adc * bdc < 0 && cba * bdc > 0)) continue;
            }
            const PreparedHull::Edge& eb = b.edges[j];
            const Vec3 pb = b.vertices[static_cast<size_t>(eb.from)];
            const Vec3 db = b.vertices[static_cast<size_t>(eb.to)] - pb;
            Vec3 axis = cross(da, db);
            const double len = length(axis);
            // Parallel edges: their Minkowski face is degenerate and the face normals cover that direction.
            if (!(len > 1e-12 * la * length(db))) continue;
            axis = axis / len;
            if (dot(axis, pa - a.centroid) < 0) axis = -axis;
            if (manifold) {
                best = std::max(best, dot(axis, pb - pa));
            } else {
                // Without a Gauss map, project both hulls fully on the axis (any separating axis is a valid one).
                double max_a = -HUGE_VAL, min_b = HUGE_VAL;
                for (const Vec3& v : a.vertices)
                    max_a = std::max(max_a, dot(axis, v));
                for (const Vec3& v : b.vertices)
                    min_b = std::min(min_b, dot(axis, v));
                best = std::max(best, min_b - max_a);
            }
            if (best > stop) return best;
        }
    }
    return best;
}

// The SAT separation; with a finite `stop` it returns as soon as some axis separates by more than `stop`.
double separationOf(const ConvexHull& a, const ConvexHull& b, const Aabb& box_a, const Aabb& box_b, double stop) {
    Aabb both = box_a;
    both.add(box_b.min);
    both.add(box_b.max);
    const Vec3 origin = both.center();
    const PreparedHull pa = prepare(a, origin);
    const PreparedHull pb = prepare(b, origin);
    double best = faceQuery(pa, pb);
    if (best > stop) return best;
    best = std::max(best, faceQuery(pb, pa));
    if (best > stop) return best;
    return std::max(best, edgeQuery(pa, pb, stop));
}

}  // namespace

Aabb hullBounds(const ConvexHull& hull) {
    Aabb box;
    for (const Vec3& v : hull.vertices)
        box.add(v);
    return box;
}

ConvexHull transformHull(const ConvexHull& hull, const Mat4& transform) {
    ConvexHull out;
    out.vertices.reserve(hull.vertices.size());
    for (const Vec3& v : hull.vertices)
        out.vertices.push_back(transformPoint(transform, v));
    const double det =
        transform.at(0, 0) * (transform.at(1, 1) * transform.at(2, 2) - transform.at(1, 2) * transform.at(2, 1)) -
        transform.at(0, 1) * (transform.at(1, 0) * transform.at(2, 2) - transform.at(1, 2) * transform.at(2, 0)) +
        transform.at(0, 2) * (transform.at(1, 0) * transform.at(2, 1) - transform.at(1, 1) * transform.at(2, 0));
    out.faces = hull.faces;
    if (det < 0)
        for (std::vector<int>& face : out.faces)
            std::reverse(face.begin(), face.end());
    out.planes.reserve(out.faces.size());
    for (const std::vector<int>& face : out.faces) {
        Plane plane;
        if (validFace(out, face)) {
            Vec3 n = newellNormal(out.vertices, face);
            Vec3 centre;
            for (int index : face)
                centre += out.vertices[static_cast<size_t>(index)];
            centre = centre / static_cast<double>(face.size());
            const double len = length(n);
            if (len > 0) n = n / len;
            plane.normal = n;
            plane.d = -dot(n, centre);
        }
        out.planes.push_back(plane);
    }
    return out;
}

double hullSeparation(const ConvexHull& a, const ConvexHull& b) {
    if (a.vertices.empty() || b.vertices.empty() || a.faces.empty() || b.faces.empty()) return HUGE_VAL;
    return separationOf(a, b, hullBounds(a), hullBounds(b), HUGE_VAL);
}

bool hullsOverlap(const ConvexHull& a, const ConvexHull& b, double gap) {
    if (a.vertices.empty() || b.vertices.empty() || a.faces.empty() || b.faces.empty()) return false;
    const Aabb box_a = hullBounds(a);
    const Aabb box_b = hullBounds(b);
    const double size = std::max(box_a.diagonal(), box_b.diagonal());
    const double slack = std::max(gap, 0.0) + kHullOverlapRelativeSlack * size;
    for (int axis = 0; axis < 3; ++axis)
        if (box_a.min[axis] - box_b.max[axis] > slack || box_b.min[axis] - box_a.max[axis] > slack) return false;
    return separationOf(a, b, box_a, box_b, slack) <= slack;
}

}  // namespace proxycook
