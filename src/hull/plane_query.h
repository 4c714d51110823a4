// hull/plane_query: a static kd-tree over a point set answering "which points lie above this plane, and by how
// much" in about O(log N + answer) per plane instead of O(N). Used by the floating-point hull audits (checkHull,
// measureContainment), whose results must stay bit-identical to a brute-force scan of every point.
//
// Guarantee (conservative pruning): a subtree is skipped only when a rigorous upper bound of plane.distance(p)
// over its bounding box is at most the threshold. The bound includes a rounding slack that covers the error of
// both the box evaluation and of plane.distance itself (see plane_query.cpp), so every point whose COMPUTED
// plane.distance(p) exceeds the threshold is visited. Visited points are judged by exactly plane.distance(p) on
// the same double coordinates, so anything derived from the visits (counts, maxima, first offender) equals the
// brute-force result bit for bit. Points with a NaN coordinate have a NaN distance, which never exceeds a
// threshold; non-finite boxes make the bound non-finite or NaN, and such subtrees are never skipped.
// Deterministic: the tree depends on the points and their order only (ties broken by index).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "common/geometry.h"

namespace proxycook {

class PlaneQuery {
public:
    explicit PlaneQuery(std::span<const Vec3> points);

    size_t size() const { return points_.size(); }

    // Calls visit(index, distance) for every point (index into the constructor's span) whose plane.distance is
    // > threshold, in a deterministic tree order (not index order), and possibly never for the others. visit
    // returns the threshold for the rest of the query, which must not be lower than the current one (raising it
    // is how a maximum query prunes more). Subtrees are skipped only when no point in them can exceed it.
    template <class Visit>
    void visitAbove(const Plane& plane, double threshold, Visit&& visit) const {
        if (nodes_.empty()) return;
        int stack[kMaxDepth * 2 + 4];
        int top = 0;
        stack[top++] = 0;
        while (top > 0) {
            const Node& node = nodes_[static_cast<size_t>(stack[--top])];
            if (canSkip(node, plane, threshold)) continue;
            if (node.left < 0) {
                for (uint32_t k = node.begin; k < node.end; ++k) {
                    const double distance = plane.distance(points_[k]);
                    if (distance > threshold) threshold = visit(static_cast<int>(indices_[k]), distance);
                }
                continue;
            }
            stack[top++] = node.right;
            stack[top++] = node.left;
        }
    }

    // max(floor, the largest plane.distance(p) over the points), folded with std::max as a scan from `floor`
    // would fold it (NaN distances are ignored): bit-identical to the brute-force scan.
    double maxDistance(const Plane& plane, double floor) const;

    // Indices of the points with plane.distance(p) > threshold, ascending.
    std::vector<int> indicesAbove(const Plane& plane, double threshold) const;

private:
    static constexpr int kMaxDepth = 64;
    static constexpr uint32_t kLeafSize = 8;

    struct Node {
        Vec3 lo, hi;  // bounding box of the node's non-NaN coordinates
        uint32_t begin = 0, end = 0;
        int left = -1, right = -1;  // -1: leaf
    };

    static bool canSkip(const Node& node, const Plane& plane, double threshold);
    int build(uint32_t begin, uint32_t end, int depth);

    std::vector<Vec3> points_;       // reordered copies of the input points (same doubles)
    std::vector<uint32_t> indices_;  // input index of points_[k]
    std::vector<Node> nodes_;
};

}  // namespace proxycook
