// hull: the bind-pose overlap search between a character's bodies (which body pairs touch, overlap or lie within
// a gap in model space), pure geometry over hulls and primitives. The cook disables collisions between the pairs it
// finds (a character's neighbouring bodies overlap at rest and would otherwise push each other apart).
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "common/geometry.h"
#include "hull/hull.h"
#include "hull/primitives.h"

namespace proxycook {

// One body as the search sees it: its convex shapes and optional primitive in the body's own frame, and the map
// from that frame to model space (its bind pose). Nothing is copied; the spans and pointer must outlive the call.
struct OverlapBody {
    std::span<const ConvexHull> shapes;
    const Primitive* primitive = nullptr;  // when set, the body is tested as this primitive, not as its shapes
    Mat4 bind_pose;                        // body frame -> model space
};

struct BodyOverlapReport {
    std::vector<std::pair<int, int>> overlapping;  // (i, j) with i < j, ascending; excludes pairs already disabled
    int64_t pairs_considered = 0;                  // body pairs not already in `disabled`
    int64_t pairs_tested = 0;  // of those, the ones whose bounding boxes overlap: the exact test ran
};

// Every pair of bodies whose shapes (each mapped to model space by its bind_pose) overlap or touch, or lie closer
// than `gap` model units (hullsOverlap in hull/hull_intersect.h). A body with a primitive is tested as the
// primitive (collidersOverlap / colliderHullOverlap in hull/primitives.h: exact for spheres, capsules, tapered
// capsules and boxes under a bind pose that is a uniform scale; a round shape under a non-uniform one by a polytope
// containing it, so an overlap is never missed); a primitive of zero size is skipped and its shapes, if any, stand
// in. Pairs listed in `disabled` (either order) are skipped. Deterministic; O(n^2) bounding-box broad phase. Never
// fails: a body without shapes overlaps nothing.
BodyOverlapReport findOverlappingBodies(std::span<const OverlapBody> bodies,
                                        std::span<const std::pair<int, int>> disabled, double gap = 0);

// The sorted union of two pair lists, each pair normalised to (low, high); pairs (i, i) are dropped.
std::vector<std::pair<int, int>> mergeBodyPairs(std::span<const std::pair<int, int>> a,
                                                std::span<const std::pair<int, int>> b);

}  // namespace proxycook
