// "Quantum planes" (the seed talk): plane coefficients snapped to integers so vertices have bounded denominators.
//
// Frame: grid coordinates q = (x - o) / g with o the centre of the hull's bounding box and g = R / k, R the largest
// |x_i - o_i| over the hull's vertices, so every vertex has |q_i| <= k. Each plane's normal is scaled so its largest
// component is k and rounded to integers (|n_i| <= k); its offset d is the integer floor(-max_v n·q_v): rounded
// outward, so every vertex of the source hull stays on or below it. The snapped half-spaces are intersected by
// cropping a large box plane by plane (the talk's convex cropping), with every vertex an exact rational
// (Cramer's rule on three integer planes: |denominator| <= 6k^3) and every above/on/below decision an exact
// integer sign, so "the same vertex" is exact equality and no fixed epsilon is even needed. Planes that no
// longer cut anything are dropped.
//
// Magnitudes, for k <= 2^15 and the box at 64k: |n| <= 2^15, |d| <= 2^22, cross products <= 2^31, denominators
// <= 2^48, numerators <= 2^66, side tests <= 2^83: all inside signed 128-bit integers.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include "hull/budget_hulls.h"

namespace proxycook {
namespace {

__extension__ typedef __int128 Int128;

constexpr int kMaxK = 1 << 15;

struct IntPlane {
    std::array<std::int64_t, 3> n{};
    std::int64_t d = 0;  // n·q + d <= 0 inside
};

struct RationalPoint {
    std::array<Int128, 3> num{};
    Int128 den = 1;  // > 0
};

struct CropFace {
    int plane = 0;
    std::vector<int> cycle;  // counter-clockwise seen from outside
};

int sign(Int128 x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

int side(const IntPlane& p, const RationalPoint& v) {
    Int128 s = static_cast<Int128>(p.d) * v.den;
    for (int i = 0; i < 3; ++i)
        s += static_cast<Int128>(p.n[i]) * v.num[i];
    return sign(s);
}

std::array<Int128, 3> crossI(const std::array<std::int64_t, 3>& a, const std::array<std::int64_t, 3>& b) {
    return {static_cast<Int128>(a[1]) * b[2] - static_cast<Int128>(a[2]) * b[1],
            static_cast<Int128>(a[2]) * b[0] - static_cast<Int128>(a[0]) * b[2],
            static_cast<Int128>(a[0]) * b[1] - static_cast<Int128>(a[1]) * b[0]};
}

// The point on three independent planes: x = -(d_a (n_b x n_c) + d_b (n_c x n_a) + d_c (n_a x n_b)) / det.
RationalPoint intersect(const IntPlane& a, const IntPlane& b, const IntPlane& c) {
    const auto bc = crossI(b.n, c.n), ca = crossI(c.n, a.n), ab = crossI(a.n, b.n);
    Int128 det = 0;
    for (int i = 0; i < 3; ++i)
        det += static_cast<Int128>(a.n[i]) * bc[i];
    RationalPoint p;
    for (int i = 0; i < 3; ++i)
        p.num[i] = -(a.d * bc[i] + b.d * ca[i] + c.d * ab[i]);
    p.den = det;
    if (det < 0) {
        p.den = -det;
        for (auto& x : p.num)
            x = -x;
    }
    return p;
}

class Cropper {
public:
    std::vector<IntPlane> planes;
    std::vector<RationalPoint> vertices;
    std::vector<CropFace> faces;

    explicit Cropper(std::int64_t half) {
        for (int i = 0; i < 3; ++i)
            for (int s : {1, -1}) {
                IntPlane p;
                p.n[i] = s;
                p.d = -half;
                planes.push_back(p);
            }
        for (int k = 0; k < 8; ++k) {
            RationalPoint v;
            for (int i = 0; i < 3; ++i)
                v.num[i] = (k >> i) & 1 ? half : -half;
            vertices.push_back(v);
        }
        // Box faces: corners with the fixed coordinate on that side, in cyclic order, wound counter-clockwise
        // about the outward axis below.
        for (int i = 0; i < 3; ++i)
            for (int s = 0; s < 2; ++s) {
                const int bit = s == 0 ? (1 << i) : 0;  // plane 2i is +axis (bit set), 2i+1 is -axis
                const int u = 1 << ((i + 1) % 3), w = 1 << ((i + 2) % 3);
                std::vector<int> cycle{bit, bit | u, bit | u | w, bit | w};
                // (u, w) is counter-clockwise about +axis i; reverse for -axis.
                if (s == 1) std::reverse(cycle.begin(), cycle.end());
                faces.push_back({2 * i + s, cycle});
            }
    }

    // Crops by plane `h` (index into planes). Returns false on an inconsistency (never expected). Only faces with
    // a corner strictly above h change; the rest are scanned for edges lying in h, which border the new cap.
    bool crop(int h) {
        const IntPlane& plane = planes[h];
        side_.resize(vertices.size(), 0);
        bool any_above = false, any_below = false;
        for (int v : live_) {
            side_[v] = side(plane, vertices[v]);
            any_above |= side_[v] > 0;
            any_below |= side_[v] < 0;
        }
        if (!any_above) return true;  // redundant: cuts nothing
        if (!any_below) return false;
        std::vector<char> affected(faces.size(), 0);
        std::map<std::pair<int, int>, int> face_of_edge;  // directed edges of the affected faces
        for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
            const auto& c = faces[f].cycle;
            for (int v : c)
                affected[f] |= side_[v] > 0;
            if (!affected[f]) continue;
            for (size_t j = 0; j < c.size(); ++j)
                face_of_edge[{c[j], c[(j + 1) % c.size()]}] = f;
        }
        std::map<std::pair<int, int>, int> cut_vertex;  // undirected edge -> new vertex
        std::vector<CropFace> kept;
        std::map<int, int> cap_next;
        auto on_h = [&](int v) { return v >= static_cast<int>(side_.size()) || side_[v] == 0; };
        for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
            std::vector<int> cycle;
            bool has_below = false;
            if (!affected[f]) {
                cycle = std::move(faces[f].cycle);
                has_below = true;
            } else {
                const auto& c = faces[f].cycle;
                for (size_t j = 0; j < c.size(); ++j) {
                    const int u = c[j], w = c[(j + 1) % c.size()];
                    if (side_[u] <= 0) cycle.push_back(u);
                    has_below |= side_[u] < 0;
                    if (side_[u] * side_[w] < 0) {
                        const std::pair<int, int> key{std::min(u, w), std::max(u, w)};
                        auto it = cut_vertex.find(key);
                        if (it == cut_vertex.end()) {
                            const int g = face_of_edge.at({w, u});
                            vertices.push_back(intersect(planes[faces[f].plane], planes[faces[g].plane], plane));
                            it = cut_vertex.emplace(key, static_cast<int>(vertices.size()) - 1).first;
                        }
                        cycle.push_back(it->second);
                    }
                }
            }
            if (!has_below) continue;  // entirely above, or only touching h along an edge or at a vertex
            for (size_t j = 0; j < cycle.size(); ++j) {
                const int a = cycle[j], b = cycle[(j + 1) % cycle.size()];
                if (on_h(a) && on_h(b)) cap_next[b] = a;  // the cap runs the shared edge the other way
            }
            kept.push_back({faces[f].plane, std::move(cycle)});
        }
        if (cap_next.size() < 3) return false;
        std::vector<int> cap;
        const int start = cap_next.begin()->first;
        int v = start;
        do {
            cap.push_back(v);
            auto it = cap_next.find(v);
            if (it == cap_next.end()) return false;
            v = it->second;
        } while (v != start && cap.size() <= cap_next.size());
        if (v != start) return false;
        kept.push_back({h, std::move(cap)});
        faces = std::move(kept);
        // A vertex on fewer than three faces lies on a straight edge (exact degeneracies): not a corner.
        count_.assign(vertices.size(), 0);
        for (const auto& f : faces)
            for (int u : f.cycle)
                ++count_[u];
        live_.clear();
        for (int u = 0; u < static_cast<int>(vertices.size()); ++u)
            if (count_[u] >= 3) live_.push_back(u);
        for (auto& f : faces)
            std::erase_if(f.cycle, [&](int u) { return count_[u] < 3; });
        return std::all_of(faces.begin(), faces.end(), [](const CropFace& f) { return f.cycle.size() >= 3; });
    }

private:
    std::vector<int> live_{0, 1, 2, 3, 4, 5, 6, 7};  // vertices on some face
    std::vector<int> side_;                          // side of the plane being cropped by, per vertex
    std::vector<int> count_;
};

Error quantizeFailure(const std::string& what) {
    return makeError(ErrorKind::Processing, {}, {}, "quantizing planes failed: " + what, "invalid-hull");
}

}  // namespace

Result<ConvexHull> quantizePlanes(const ConvexHull& hull, int k, std::span<const Vec3> points,
                                  double* max_moved_outside) {
    if (k < 1 || k > kMaxK)
        return makeError(
            ErrorKind::Usage, {}, {},
            "quantize-planes must be between 1 and " + std::to_string(kMaxK) + " (got " + std::to_string(k) + ")",
            "bad-quantize");
    if (hull.vertices.size() < 4 || hull.planes.size() < 4) return quantizeFailure("the hull has fewer than 4 faces");
    Aabb box;
    for (const Vec3& v : hull.vertices)
        box.add(v);
    const Vec3 o = box.center();
    double r = 0;
    for (const Vec3& v : hull.vertices)
        r = std::max({r, std::fabs(v.x - o.x), std::fabs(v.y - o.y), std::fabs(v.z - o.z)});
    if (!(r > 0) || !std::isfinite(r)) return quantizeFailure("the hull has no extent");
    const long double g = static_cast<long double>(r) / k;
    std::vector<std::array<long double, 3>> grid;
    for (const Vec3& v : hull.vertices)
        grid.push_back({(v.x - o.x) / g, (v.y - o.y) / g, (v.z - o.z) / g});

    const std::int64_t half = 64 * static_cast<std::int64_t>(k);
    Cropper cropper(half);
    for (const Plane& p : hull.planes) {
        const double m = std::max({std::fabs(p.normal.x), std::fabs(p.normal.y), std::fabs(p.normal.z)});
        if (!(m > 0) || !isFinite(p.normal)) return quantizeFailure("a plane has no normal");
        IntPlane q;
        for (int i = 0; i < 3; ++i)
            q.n[i] = std::llround(static_cast<long double>(p.normal[i]) * k / m);
        long double top = -HUGE_VALL;
        for (const auto& v : grid)
            top = std::max(top, q.n[0] * v[0] + q.n[1] * v[1] + q.n[2] * v[2]);
        // Rounded outward. top is exact when the grid coordinates are (an axis-aligned box stays exact); otherwise
        // its rounding (~1e-19 k^2 grid units) is far below any tolerance, and the caller measures it.
        q.d = static_cast<std::int64_t>(std::floor(-top));
        cropper.planes.push_back(q);
        if (!cropper.crop(static_cast<int>(cropper.planes.size()) - 1))
            return quantizeFailure("cropping by a snapped plane left an inconsistent polytope");
    }

    // Back to model units: x = o + g * num / den; plane n·q + d <= 0 becomes (n/|n|)·x + (d g/|n| - n̂·o) <= 0.
    std::vector<int> used;
    for (const auto& f : cropper.faces)
        used.insert(used.end(), f.cycle.begin(), f.cycle.end());
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    std::map<int, int> number;
    ConvexHull out;
    for (int v : used) {
        const RationalPoint& p = cropper.vertices[v];
        const long double den = static_cast<long double>(p.den);
        Vec3 x;
        for (int i = 0; i < 3; ++i)
            x[i] = static_cast<double>(o[i] + g * (static_cast<long double>(p.num[i]) / den));
        number[v] = static_cast<int>(out.vertices.size());
        out.vertices.push_back(x);
    }
    for (const auto& f : cropper.faces) {
        std::vector<int> face;
        for (int v : f.cycle)
            face.push_back(number.at(v));
        std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());
        out.faces.push_back(std::move(face));
        const IntPlane& q = cropper.planes[f.plane];
        const long double len =
            std::sqrt(static_cast<long double>(q.n[0] * q.n[0] + q.n[1] * q.n[1] + q.n[2] * q.n[2]));
        Vec3 n;
        long double no = 0;
        for (int i = 0; i < 3; ++i) {
            n[i] = static_cast<double>(q.n[i] / len);
            no += (q.n[i] / len) * o[i];
        }
        out.planes.push_back({n, static_cast<double>(q.d * g / len - no)});
    }

    if (max_moved_outside) {
        double worst = 0;
        for (const Vec3& p : points) {
            double before = 0, after = 0;
            for (const Plane& plane : hull.planes)
                before = std::max(before, plane.distance(p));
            for (const Plane& plane : out.planes)
                after = std::max(after, plane.distance(p));
            worst = std::max(worst, after - before);
        }
        *max_moved_outside = worst;
    }
    return out;
}

}  // namespace proxycook
