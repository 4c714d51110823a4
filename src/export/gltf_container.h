// The glTF container helpers now live in io (io/gltf_container.h, one module for every reader and writer); this
// header keeps the export stage's gltf_detail names pointing at them.
#pragma once

#include "io/gltf_container.h"

namespace proxycook::gltf_detail {
using namespace ::proxycook::gltf_container;
}  // namespace proxycook::gltf_detail
