// cookFile: one input file from disk to the bytes of its outputs (load -> cookScene -> render), the whole job the
// `cook` command schedules per input. The CLI parses the options, plans and commits the outputs (cli/output_set.h),
// schedules files on the worker pool and prints; everything between reading the input and having its output bytes
// is here, so `cook`, tests and benchmarks run the same path.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "cook/cook.h"
#include "export/gltf_physics.h"
#include "export/gltf_physics_read.h"
#include "export/proxy.h"

namespace proxycook {

struct CookFileRequest {
    std::string input;   // .gltf or .glb, as the user named it
    std::string output;  // .json (collision proxy) or .gltf / .glb (the input scene with physics extensions)
    CookSettings settings;
    GltfPhysicsSettings gltf;    // for .gltf / .glb outputs (its draco_encoder is set by `draco`)
    bool draco = false;          // compress the added hull meshes with KHR_draco_mesh_compression (22-bit positions)
    std::string report_path;     // the HTML report's path (export/html_report.h); empty: no report
    std::string config_file;     // the --config file, a dependency of the output; empty when none
    bool keep_document = false;  // return the cooked document too (for --summary)
};

struct CookedFileBytes {
    std::string path;
    std::string bytes;
};

struct CookFileResult {
    // Every file of the output set, the main output last (side buffers and the report before it), none written.
    std::vector<CookedFileBytes> files;
    std::vector<std::string> warnings;      // full messages, "INPUT: message", in a fixed order
    std::vector<std::string> dependencies;  // every file read for the output: the input, its buffers, the config
    size_t bodies = 0;
    std::optional<ProxyDocument> document;  // when keep_document
};

// Called once the input is loaded, with every file it read (the input and its external buffers): the caller's
// chance to refuse (e.g. an output that would replace one of them). Its error is cookFile's.
using ReadFilesCheck = std::function<Status(const std::vector<std::string>& files_read)>;

// Loads request.input (io/scene.h loadScene, with request.settings.load), runs check_reads, cooks the scene
// (cookScene) and renders the outputs. Errors: every error of loadScene, cookScene, renderProxyJson,
// writeGltfPhysics and renderHtmlReport, with the input file's name where the stage gave none; whatever check_reads
// returns. Nothing is written to disk.
Result<CookFileResult> cookFile(const CookFileRequest& request, const ReadFilesCheck& check_reads);

// --- inspect: what a cook would see in a source file ----------------------------------------------------------

struct JointUse {
    int skin = 0;   // index into Scene::skins
    int joint = 0;  // index into that skin's joints
};

struct SceneInventory {
    std::map<int, std::vector<JointUse>> joint_uses;  // node -> the skins that list it
    std::map<int, size_t> points_per_node;            // joint node -> its dominant-assigned points, no merging
    std::vector<Warning> problems;                    // the loader's warnings, then the partition's (or its error)
};

// The skins' joints and the points a cook with no merging would give each (skin/bones.h partitionBones with
// min_points 0). Never fails: a partition error becomes a "partition-failed" problem.
SceneInventory takeInventory(const Scene& scene);

// The physics bodies and joints already in the loaded file (KHR_physics_rigid_bodies / OMI_physics_body, e.g. a
// cooked .glb), read from the bytes loadScene checked (Draco hull meshes decoded): nothing is read a second time.
// Errors: those of export/gltf_physics.h readGltfPhysics.
Result<PhysicsReadback> readScenePhysics(const Scene& scene);

}  // namespace proxycook
