// fuzz_draco: byte 0 picks a variant of a fixed valid glTF (draco_glb.h), the rest is the Draco payload of its one
// KHR_draco_mesh_compression primitive -> loadScene (and, for the rigid-attachment variant, partitionBones).
//
// Invariants: no crash, leak or UB; a scene that loads passes checkScene (scene_checks.h).
#include <cmath>
#include <string>
#include <string_view>

#include "draco_glb.h"
#include "fuzz_support.h"
#include "io/scene.h"
#include "scene_checks.h"
#include "skin/bones.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using proxycook::fuzz::failInvariant;
    if (size < 1) return 0;
    const std::string glb =
        proxycook::fuzz::makeDracoGlb(data[0], std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
    const std::filesystem::path path = proxycook::fuzz::scratchDir() / "input.glb";
    proxycook::fuzz::writeBytes(path, glb);

    auto scene = proxycook::loadScene(path.string());
    if (!scene) return 0;
    proxycook::fuzz::checkScene(*scene);
    if (!scene->skins.empty()) {
        auto partition = proxycook::partitionBones(*scene, proxycook::PartitionSettings{});
        (void)partition;  // any result is fine; only crashes and UB are findings
    }
    return 0;
}
