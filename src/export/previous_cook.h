// Private to src/export: finds the physics an earlier proxycook cook appended to a glTF and takes it out of the
// JSON again, so that cooking a cooked file replaces its bodies instead of adding a second set. Not a stage
// interface.
//
// What counts as an earlier cook is exactly what writeGltfPhysics appends (gltf_physics.h): asset.generator names
// proxycook, and the file ends in a run of "<name>_collider" nodes (only name, mesh and the physics / visibility
// extensions, in our shape) and "<name>_hull" helper nodes, whose hull meshes, accessors, bufferViews, collision
// filters and OMI shapes are each the tail of their array and are referenced from nowhere else (the only outside
// references allowed are the joints' `children` entries, which are removed). Because everything removed is a
// tail, no index that stays changes. Anything else (hand-made bodies, a cooked file edited since) is kept, with
// a warning naming what is kept and why.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/result.h"

namespace proxycook::gltf_detail {

struct PreviousCookRemoval {
    int bodies_removed = 0;
    // When set, buffers[0] is a GLB BIN chunk whose bytes from this offset on were the earlier cook's data: the
    // caller cuts the chunk to this length (buffers[0].byteLength already says so).
    std::optional<uint64_t> buffer0_length;
    std::vector<Warning> warnings;  // "previous-cook-replaced", "physics-kept"
};

// Edits `root` in place (a parsed glTF JSON object); leaves it untouched when there is nothing to remove or the
// earlier cook's data is not a clean tail.
PreviousCookRemoval removePreviousCook(nlohmann::ordered_json& root);

}  // namespace proxycook::gltf_detail
