// cook: coverage of the character by its bodies, as a per-file quality (issue 17).
//
// The surface measured is every skinned, non-collision mesh instance's triangles, in mesh space at the bind pose
// (the node transform ignored, as glTF skinning does), welded as one surface; rigid attachments are not part of
// it. Each body's first shape (a convex hull in its joint's bind frame) is mapped back to mesh space with the
// body's bind pose (IBM^-1). Interior points are sampled by mass/coverage.h (fixed seed, 16 blocks run on the cook's
// worker threads, so any --jobs gives the same numbers); an open surface says so instead.
#pragma once

#include <cstddef>
#include <vector>

#include "common/geometry.h"
#include "export/proxy.h"
#include "io/scene.h"

namespace proxycook {

enum class CoverageMode {
    Auto,    // measure when the surface has at most kCoverageAutoTriangles triangles, else "not-measured"
    Always,  // measure whatever the size
    Never,   // "not-measured"
};

// The topology analysis and grid setup grow with the mesh (~2.5 s of one core at 1M triangles, against a cook of
// a few seconds): above this size --coverage auto skips the measurement and says so.
inline constexpr size_t kCoverageAutoTriangles = 300000;

// Fills document.quality.coverage (and document.uncovered_points when keep_points) from the document's bodies.
// Never fails: an open surface gives "open-mesh", a file without skinned triangles "not-measured".
void measureDocumentCoverage(const Scene& scene, CoverageMode mode, int jobs, bool keep_points,
                             ProxyDocument& document);

}  // namespace proxycook
