// PlaneQuery: kd-tree build (median splits on the box's longest axis) and the rigorous box bound.
#include "hull/plane_query.h"

#include <algorithm>
#include <cmath>

namespace proxycook {
namespace {

// Relative rounding slack of the box bound. plane.distance(p) = ((nx*px + ny*py) + nz*pz) + d rounds 4 times, so
// it is within gamma_4 * S of the exact n·p + d, S = sum |n_i p_i| + |d| <= M (M below, over the box), gamma_4 =
// 4u/(1-4u), u = 2^-53: about 4.4e-16 * M. The exact max of n·p + d over the box, U, is computed with the same
// kind of error (<= gamma_4 * M), M itself with gamma_5, and the two final additions round by u each. Together
// that is below 1.8e-15 * M; 1e-14 * M covers it more than 5 times over. kAbsoluteSlack covers underflow (each
// product loses at most 2^-1075 absolutely when it is subnormal, about 2.5e-324).
constexpr double kRelativeSlack = 1e-14;
constexpr double kAbsoluteSlack = 1e-300;

// Total order on one coordinate for the median split: non-NaN values ascending, then NaNs, ties by index, so
// nth_element sees a strict weak order and the tree does not depend on the library's tie handling.
bool before(const Vec3& a, uint32_t ia, const Vec3& b, uint32_t ib, int axis) {
    const double x = a[axis], y = b[axis];
    const bool nx = std::isnan(x), ny = std::isnan(y);
    if (nx != ny) return ny;
    if (!nx && x != y) return x < y;
    return ia < ib;
}

}  // namespace

PlaneQuery::PlaneQuery(std::span<const Vec3> points) {
    if (points.empty()) return;
    points_.assign(points.begin(), points.end());
    indices_.resize(points.size());
    for (size_t k = 0; k < points.size(); ++k)
        indices_[k] = static_cast<uint32_t>(k);
    nodes_.reserve(2 * (points.size() / kLeafSize + 1));
    build(0, static_cast<uint32_t>(points.size()), 0);
    // Reorder the copies along the leaves for locality: points_[k] is the input point indices_[k].
    std::vector<Vec3> ordered(points.size());
    for (size_t k = 0; k < points.size(); ++k)
        ordered[k] = points[indices_[k]];
    points_ = std::move(ordered);
}

int PlaneQuery::build(uint32_t begin, uint32_t end, int depth) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back({});
    Node node;
    node.begin = begin;
    node.end = end;
    // Box of the non-NaN coordinates (a NaN never passes the comparisons below); a point with a NaN coordinate
    // has a NaN distance to every plane, so leaving it out of the box cannot hide a point above a plane.
    node.lo = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
    node.hi = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (uint32_t k = begin; k < end; ++k) {
        const Vec3& p = points_[indices_[k]];
        for (int i = 0; i < 3; ++i) {
            if (p[i] < node.lo[i]) node.lo[i] = p[i];
            if (p[i] > node.hi[i]) node.hi[i] = p[i];
        }
    }
    // Median splits keep the depth at most ceil(log2(N)), well inside kMaxDepth for any 32-bit count.
    if (end - begin > kLeafSize && depth < kMaxDepth) {
        int axis = 0;
        double widest = -1;
        for (int i = 0; i < 3; ++i) {
            const double width = node.hi[i] - node.lo[i];
            if (width > widest) widest = width, axis = i;
        }
        const uint32_t middle = begin + (end - begin) / 2;
        std::nth_element(indices_.begin() + begin, indices_.begin() + middle, indices_.begin() + end,
                         [&](uint32_t a, uint32_t b) { return before(points_[a], a, points_[b], b, axis); });
        node.left = build(begin, middle, depth + 1);
        node.right = build(middle, end, depth + 1);
    }
    nodes_[static_cast<size_t>(id)] = node;
    return id;
}

bool PlaneQuery::canSkip(const Node& node, const Plane& plane, double threshold) {
    const Vec3& n = plane.normal;
    const double upper = std::max(n.x * node.lo.x, n.x * node.hi.x) + std::max(n.y * node.lo.y, n.y * node.hi.y) +
                         std::max(n.z * node.lo.z, n.z * node.hi.z) + plane.d;
    const double magnitude = std::fabs(n.x) * std::max(std::fabs(node.lo.x), std::fabs(node.hi.x)) +
                             std::fabs(n.y) * std::max(std::fabs(node.lo.y), std::fabs(node.hi.y)) +
                             std::fabs(n.z) * std::max(std::fabs(node.lo.z), std::fabs(node.hi.z)) + std::fabs(plane.d);
    // NaN or infinite parts make `bound` NaN or +inf: never skipped. std::max(x, NaN) would drop a NaN product
    // (0 * inf), but then `magnitude` is NaN too.
    const double bound = upper + (kRelativeSlack * magnitude + kAbsoluteSlack);
    return bound <= threshold;
}

double PlaneQuery::maxDistance(const Plane& plane, double floor) const {
    double best = floor;
    // A visited distance is > best, so std::max(best, distance) == distance: the fold of a full scan.
    visitAbove(plane, floor, [&best](int, double distance) { return best = distance; });
    return best;
}

std::vector<int> PlaneQuery::indicesAbove(const Plane& plane, double threshold) const {
    std::vector<int> out;
    visitAbove(plane, threshold, [&out, threshold](int index, double) {
        out.push_back(index);
        return threshold;
    });
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace proxycook
