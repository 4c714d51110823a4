#include "draco_glb.h"

#include "io/gltf_container.h"

namespace proxycook::fuzz {

std::string makeDracoGlb(uint8_t variant, std::string_view payload) {
    static const char* const kIndexTypes[] = {"5121", "5123", "5125"};
    const int index_choice = variant & 3;
    const int position_id = (variant >> 2) & 3;
    const bool quantized = (variant & 16) != 0;
    const bool attached = (variant & 32) != 0;
    const std::string length = std::to_string(payload.size());

    std::string json = R"({"asset":{"version":"2.0"},"extensionsUsed":["KHR_draco_mesh_compression")";
    if (quantized) json += R"(,"KHR_mesh_quantization")";
    json += R"(],"extensionsRequired":["KHR_draco_mesh_compression")";
    if (quantized) json += R"(,"KHR_mesh_quantization")";
    json += R"(],"scene":0,"scenes":[{"nodes":[0]}],)";
    // A joint node with the mesh node below it: a rigid attachment of the skin's only joint.
    json += attached ? R"("nodes":[{"name":"joint","children":[1]},{"name":"body","mesh":0}],"skins":[{"joints":[0]}],)"
                     : R"("nodes":[{"name":"body","mesh":0}],)";
    json += R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},)";
    if (index_choice != 3) json += R"("indices":1,)";
    json += R"("mode":4,"extensions":{"KHR_draco_mesh_compression":{"bufferView":0,"attributes":{"POSITION":)" +
            std::to_string(position_id) + "}}}}]}],";
    json += quantized ? R"("accessors":[{"componentType":5122,"normalized":true,"count":3,"type":"VEC3",)"
                        R"("min":[-1,-1,-1],"max":[1,1,1]})"
                      : R"("accessors":[{"componentType":5126,"count":3,"type":"VEC3",)"
                        R"("min":[-1e9,-1e9,-1e9],"max":[1e9,1e9,1e9]})";
    if (index_choice != 3)
        json += R"(,{"componentType":)" + std::string(kIndexTypes[index_choice]) + R"(,"count":3,"type":"SCALAR"})";
    json +=
        R"(],"bufferViews":[{"buffer":0,"byteLength":)" + length + R"(}],"buffers":[{"byteLength":)" + length + "}]}";
    return gltf_container::joinGlb(json, std::string(payload));
}

}  // namespace proxycook::fuzz
