#include "cook/cook_file.h"

#include <span>
#include <utility>

#include "export/html_report.h"
#include "io/draco_encode.h"
#include "skin/bones.h"

namespace proxycook {

namespace {

// An error of a stage that names no file, or the wrong one (the renderers name none), credited to the input.
Error fromInput(Error error, const std::string& input, bool keep_own_file) {
    if (!keep_own_file || error.file.empty()) error.file = input;
    return error;
}

// 22 bits over the hull's extent: every vertex decodes within 1.2e-7 of the body's size.
Result<DracoEncodedMesh> encodeHullWithDraco(std::span<const float> positions, std::span<const uint32_t> indices) {
    auto encoded = encodeDracoTriangles(positions, indices, 22);
    if (!encoded) return encoded.error();
    return DracoEncodedMesh{std::move(encoded->bytes),
                            encoded->position_attribute_id,
                            static_cast<int64_t>(encoded->positions.size() / 3),
                            static_cast<int64_t>(encoded->indices.size()),
                            encoded->min,
                            encoded->max};
}

}  // namespace

Result<CookFileResult> cookFile(const CookFileRequest& request, const ReadFilesCheck& check_reads) {
    const std::string& input = request.input;
    CookSettings settings = request.settings;
    if (!request.report_path.empty()) settings.keep_points = true;  // the report draws each body's points
    auto scene = loadScene(input, settings.load);
    if (!scene) return scene.error();
    if (check_reads) {
        if (Status reads = check_reads(scene->files_read); !reads) return reads.error();
    }
    auto document = cookScene(*scene, settings);
    if (!document) return document.error();

    CookFileResult result;
    CookedFileBytes main_file{request.output, {}};
    if (request.output.ends_with(".json")) {
        auto text = renderProxyJson(*document);
        if (!text) return fromInput(text.error(), input, false);
        main_file.bytes = std::move(*text);
    } else {
        GltfPhysicsSettings gltf = request.gltf;
        if (request.draco) gltf.draco_encoder = encodeHullWithDraco;
        // The bytes the loader checked, never the file again (it may have changed since, or its URIs be read by
        // other rules).
        auto written =
            writeGltfPhysics(*document, input, scene->source_bytes, request.output, gltf, &scene->buffer_bytes);
        if (!written) return fromInput(written.error(), input, true);
        for (const Warning& w : written->summary.warnings)
            result.warnings.push_back(input + ": " + w.message);
        main_file.bytes = std::move(written->files[0].bytes);
        for (size_t k = 1; k < written->files.size(); ++k)
            result.files.push_back({written->files[k].path.string(), std::move(written->files[k].bytes)});
    }
    if (!request.report_path.empty()) {
        std::vector<std::vector<Vec3>> body_points;
        for (const ProxyBody& body : document->bodies)
            body_points.push_back(body.points);
        auto page = renderHtmlReport(*document, body_points);
        if (!page) return fromInput(page.error(), input, false);
        result.files.push_back({request.report_path, std::move(*page)});
    }
    result.files.push_back(std::move(main_file));
    for (const Warning& w : document->warnings)
        result.warnings.push_back(input + ": " + w.message);
    result.dependencies = scene->files_read;
    if (!request.config_file.empty()) result.dependencies.push_back(request.config_file);
    result.bodies = document->bodies.size();
    if (request.keep_document) result.document = std::move(document).value();
    return result;
}

SceneInventory takeInventory(const Scene& scene) {
    SceneInventory inventory;
    for (size_t s = 0; s < scene.skins.size(); ++s) {
        for (size_t j = 0; j < scene.skins[s].joints.size(); ++j) {
            inventory.joint_uses[scene.skins[s].joints[j]].push_back({static_cast<int>(s), static_cast<int>(j)});
        }
    }
    inventory.problems = scene.warnings;
    // Per-joint counts as a cook with no merging would see them.
    PartitionSettings raw;
    raw.min_points = 0;
    auto partition = partitionBones(scene, raw);
    if (partition) {
        for (const BonePoints& body : partition->bodies)
            inventory.points_per_node[body.node] = body.points.size();
        inventory.problems.insert(inventory.problems.end(), partition->warnings.begin(), partition->warnings.end());
    } else {
        inventory.problems.push_back({"partition-failed", partition.error().message()});
    }
    return inventory;
}

Result<PhysicsReadback> readScenePhysics(const Scene& scene) {
    DracoMeshDecoder decoder = [](std::string_view bytes, int position_attribute_id) -> Result<DracoDecodedMesh> {
        auto decoded = decodeDracoTriangles(bytes, position_attribute_id);
        if (!decoded) return decoded.error();
        return DracoDecodedMesh{std::move(decoded->positions), std::move(decoded->indices)};
    };
    return readGltfPhysics(scene.source_bytes, scene.file, &scene.buffer_bytes, decoder);
}

}  // namespace proxycook
