// Test helper: the axis-aligned box [lo, hi] as a ConvexHull (8 vertices, 6 outward counter-clockwise quads, the
// planes filled by transformHull), for the hull tests that need exact boxes.
#pragma once

#include "hull/hull.h"
#include "hull/hull_intersect.h"

namespace proxycook::test {

inline ConvexHull boxHull(Vec3 lo, Vec3 hi) {
    ConvexHull h;
    for (int i = 0; i < 8; ++i)
        h.vertices.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
    h.faces = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    return transformHull(h, Mat4{});  // fills the planes
}

}  // namespace proxycook::test
