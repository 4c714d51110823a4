// skin: Scene -> one point set per body, each in its joint's bind-pose local frame.
//
// A skinned vertex's position in joint j's frame is inverseBindMatrix[j] * p_mesh (the skinned mesh node's own
// transform is ignored, as glTF specifies). A mesh that is not skinned but hangs under a joint node (a rigid
// attachment) belongs to the nearest joint ancestor; its points are carried into that joint's frame by the node
// transforms between them.
#pragma once

#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"
#include "io/scene.h"

namespace proxycook {

enum class AssignMode {
    Dominant,   // each vertex goes to the joint with its largest non-zero weight (ties: lowest joint index)
    Threshold,  // each vertex goes to every joint whose weight >= weight_threshold
};

struct PartitionSettings {
    AssignMode assign = AssignMode::Dominant;
    double weight_threshold = 0.5;  // with AssignMode::Threshold, in (0, 1]
    int min_points = 8;             // a bone with fewer distinct points merges into its nearest body ancestor
    double min_size = 0;            // a bone whose point AABB diagonal is below this (model units) merges too
    std::string include_regex;      // ECMAScript regex on joint names; empty = all joints
    std::string exclude_regex;      // ECMAScript regex on joint names; empty = none
};

struct BonePoints {
    std::string name;               // joint node name
    int node = -1;                  // glTF node index of the joint
    int skin = -1;                  // first skin (lowest index) that lists the node
    int joint = -1;                 // index into that skin's joints
    int parent_body = -1;           // index into Partition::bodies of the nearest ancestor body, or -1
    std::vector<int> merged_nodes;  // joint nodes whose points were merged into this body, ascending
    Mat4 inverse_bind;              // model space -> this joint's bind frame (the skin's inverseBindMatrix)
    std::vector<Vec3> points;       // joint bind frame, model units; duplicates kept (the hull welds)
};

struct Partition {
    std::vector<BonePoints> bodies;  // ordered by skin, then joint index; a node listed by two skins appears once
    std::vector<Warning> warnings;   // skipped joints (no points, excluded) and merged bones, one each
};

// Errors: Usage for an invalid regex; InvalidInput when a skin's bind matrices cannot be used (not invertible).
Result<Partition> partitionBones(const Scene& scene, const PartitionSettings& settings);

// Moves body `index`'s points (and its merged_nodes, and its own node) into its nearest ancestor body, carried
// into that body's frame, re-links the parents of its children and erases it. Returns false, changing nothing,
// when the body has no ancestor body. `why` goes into the warning added to `partition.warnings`.
bool mergeBodyIntoParent(const Scene& scene, Partition& partition, int index, const std::string& why);

}  // namespace proxycook
