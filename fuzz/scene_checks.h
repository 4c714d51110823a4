// The consistency a Scene must have whenever loadScene succeeds, shared by the loader targets (fuzz_gltf_load,
// fuzz_draco). A violation is a finding (failInvariant).
#pragma once

#include "io/scene.h"

namespace proxycook::fuzz {

// Parents and children agree, mesh/skin/joint indices are in range, every primitive's indices are below its
// position count, positions are finite, joints/weights match influences_per_vertex, weights are finite and >= 0,
// and each skin has one inverse bind matrix per joint.
void checkScene(const Scene& scene);

}  // namespace proxycook::fuzz
