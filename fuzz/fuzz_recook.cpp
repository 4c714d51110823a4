// fuzz_recook: arbitrary bytes as a .glb/.gltf file -> loadScene -> cookScene -> glTF output -> loadScene of that
// output -> cookScene -> glTF output again (issue 13: "fuzz the re-cook of cooked files").
//
// Invariants (a violation aborts, which libFuzzer reports as a crash):
// - no crash, leak or UB anywhere in the loader, the cook, the glTF writer or previous_cook's recognition;
// - a file the writer produced from an input the loader accepted loads again and cooks again;
// - re-cooking a cooked .glb gives the bytes of the first cook (the writer replaces the bodies it added earlier):
//   cook(cook(x)) == cook(x), byte for byte.
// The first byte picks the settings, so every writer path (KHR/OMI/both, node or mesh references, dynamic bodies)
// is driven; the rest is the file. Inputs that do not start with the GLB magic are written as .gltf.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "common/version.h"
#include "cook/cook.h"
#include "export/gltf_physics.h"
#include "fuzz_support.h"
#include "io/scene.h"

namespace {

using proxycook::fuzz::failInvariant;
using proxycook::fuzz::scratchDir;
using proxycook::fuzz::writeBytes;

// More vertices only cost time: the loader and hull have their own targets.
constexpr size_t kMaxVertices = 4096;

size_t vertexCount(const proxycook::Scene& scene) {
    size_t n = 0;
    for (const auto& mesh : scene.meshes)
        for (const auto& primitive : mesh.primitives)
            n += primitive.positions.size();
    return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace proxycook;
    if (size < 2 || size > (1u << 20)) return 0;
    const uint8_t flags = data[0];
    const std::string_view file(reinterpret_cast<const char*>(data + 1), size - 1);
    const bool glb = file.size() >= 4 && std::memcmp(file.data(), "glTF", 4) == 0;
    const auto input = scratchDir() / (glb ? "in.glb" : "in.gltf");
    writeBytes(input, file);

    Result<Scene> scene = loadScene(input.string());
    if (!scene || vertexCount(*scene) > kMaxVertices) return 0;

    CookSettings cook;
    cook.jobs = 1;
    cook.hull.mode = (flags & 1) ? HullMode::Simplified : HullMode::Full;
    cook.hull.max_vertices = 16;
    Result<ProxyDocument> document = cookScene(*scene, cook);
    if (!document) return 0;

    GltfPhysicsSettings physics;
    physics.flavor = (flags & 6) == 2   ? PhysicsFlavor::Omi
                     : (flags & 6) == 4 ? PhysicsFlavor::Both
                                        : PhysicsFlavor::Khr;
    physics.collider_ref = (flags & 8) ? ColliderRef::Node : ColliderRef::Mesh;
    physics.motion = (flags & 16) ? BodyMotion::Dynamic : BodyMotion::Kinematic;
    physics.generator = generatorName();
    const auto first_path = scratchDir() / "cooked.glb";
    Result<GltfPhysicsOutput> first =
        writeGltfPhysics(*document, input, scene->source_bytes, first_path, physics, &scene->buffer_bytes);
    if (!first) return 0;  // e.g. a hull the writer cannot encode: an error value, which is all we ask here
    writeBytes(first_path, first->files.front().bytes);

    Result<Scene> again = loadScene(first_path.string());
    if (!again) failInvariant("the cooked output does not load: " + again.error().message());
    Result<ProxyDocument> second_document = cookScene(*again, cook);
    if (!second_document) failInvariant("the cooked output does not cook: " + second_document.error().message());
    const auto second_path = scratchDir() / "recooked.glb";
    Result<GltfPhysicsOutput> second =
        writeGltfPhysics(*second_document, first_path, again->source_bytes, second_path, physics, &again->buffer_bytes);
    if (!second) failInvariant("the cooked output cannot be written again: " + second.error().message());
    if (second->files.front().bytes != first->files.front().bytes)
        failInvariant("re-cooking a cooked file changed its bytes (cook(cook(x)) != cook(x))");
    return 0;
}
