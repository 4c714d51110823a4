#include "hull/body_overlap.h"

#include <algorithm>
#include <optional>
#include <set>

#include "hull/hull_intersect.h"

namespace proxycook {

BodyOverlapReport findOverlappingBodies(std::span<const OverlapBody> bodies,
                                        std::span<const std::pair<int, int>> disabled_pairs, double gap) {
    BodyOverlapReport report;
    const size_t n = bodies.size();
    std::set<std::pair<int, int>> disabled;
    for (auto [i, j] : disabled_pairs)
        disabled.insert(std::minmax(i, j));

    // Every shape in model space, with its bounding box grown by the gap (so the broad phase never rejects a pair
    // the exact test would accept).
    std::vector<std::vector<ConvexHull>> shapes(n);
    std::vector<std::vector<Aabb>> boxes(n);
    std::vector<Aabb> body_boxes(n);
    const double slack_gap = std::max(gap, 0.0);
    // A body with a primitive is tested as that primitive (it is what engines collide, and it is larger than the
    // hull it contains), mapped to model space exactly (round shapes under a similarity, boxes always) or by a
    // polytope containing it (primitiveCollider); its convex shapes are not used.
    std::vector<std::optional<PrimitiveCollider>> colliders(n);
    for (size_t b = 0; b < n; ++b) {
        if (!bodies[b].primitive) continue;
        auto collider = primitiveCollider(*bodies[b].primitive, bodies[b].bind_pose);
        if (!collider) continue;  // a zero-size shape (not written by cook): the hulls, if any, stand in
        Aabb box = colliderBounds(*collider);
        const double pad = slack_gap + kHullOverlapRelativeSlack * box.diagonal();
        box.min -= Vec3{pad, pad, pad};
        box.max += Vec3{pad, pad, pad};
        body_boxes[b] = box;
        colliders[b] = std::move(collider).value();
    }
    for (size_t b = 0; b < n; ++b) {
        if (colliders[b]) continue;
        for (const ConvexHull& hull : bodies[b].shapes) {
            ConvexHull model = transformHull(hull, bodies[b].bind_pose);
            Aabb box = hullBounds(model);
            if (!box.empty()) {
                // The exact test's own slack, so touching boxes always reach it.
                const double pad = slack_gap + kHullOverlapRelativeSlack * box.diagonal();
                box.min -= Vec3{pad, pad, pad};
                box.max += Vec3{pad, pad, pad};
                body_boxes[b].add(box.min);
                body_boxes[b].add(box.max);
            }
            shapes[b].push_back(std::move(model));
            boxes[b].push_back(box);
        }
    }
    auto boxesOverlap = [](const Aabb& a, const Aabb& b) {
        if (a.empty() || b.empty()) return false;
        for (int k = 0; k < 3; ++k)
            if (a.min[k] > b.max[k] || b.min[k] > a.max[k]) return false;
        return true;
    };
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = i + 1; j < n; ++j) {
            if (disabled.count({static_cast<int>(i), static_cast<int>(j)})) continue;
            ++report.pairs_considered;
            if (!boxesOverlap(body_boxes[i], body_boxes[j])) continue;
            ++report.pairs_tested;
            bool overlap = false;
            if (colliders[i] && colliders[j]) {
                overlap = collidersOverlap(*colliders[i], *colliders[j], gap);
            } else if (colliders[i] || colliders[j]) {
                const size_t p = colliders[i] ? i : j, h = colliders[i] ? j : i;
                for (size_t sh = 0; sh < shapes[h].size() && !overlap; ++sh)
                    overlap = colliderHullOverlap(*colliders[p], shapes[h][sh], gap);
            }
            for (size_t si = 0; si < shapes[i].size() && !overlap; ++si)
                for (size_t sj = 0; sj < shapes[j].size() && !overlap; ++sj)
                    if (boxesOverlap(boxes[i][si], boxes[j][sj]))
                        overlap = hullsOverlap(shapes[i][si], shapes[j][sj], gap);
            if (overlap) report.overlapping.emplace_back(static_cast<int>(i), static_cast<int>(j));
        }
    }
    return report;
}

std::vector<std::pair<int, int>> mergeBodyPairs(std::span<const std::pair<int, int>> a,
                                                std::span<const std::pair<int, int>> b) {
    std::set<std::pair<int, int>> all;
    for (auto list : {a, b})
        for (auto [i, j] : list)
            if (i != j) all.insert(std::minmax(i, j));
    return {all.begin(), all.end()};
}

}  // namespace proxycook
