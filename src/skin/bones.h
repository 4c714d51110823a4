// skin: Scene -> one point set per body, each in its joint's bind-pose local frame.
//
// A skinned vertex's position in joint j's frame is inverseBindMatrix[j] * p_mesh (the skinned mesh node's own
// transform is ignored, as glTF specifies). A mesh that is not skinned but hangs under a joint node (a rigid
// attachment) belongs to the nearest joint ancestor; its points are carried into that joint's frame by the node
// transforms between them.
//
// The rules partitionBones follows (each a decision; the tests pin them):
// - Candidates: every node listed in skins.joints, in skin then joint order; a node listed by several skins is
//   one candidate with its FIRST (skin, joint) and that skin's inverse bind matrix as its frame. Points that a
//   later skin assigns to the node use that later skin's matrix (IBM_s[j] * p is the joint-local position for
//   any skin); frame changes between bodies use each body's own first-skin matrix.
// - Skinned mesh instances (a node with mesh and skin), nodes in index order, then primitives, then vertices:
//   every POSITION (the node's transform ignored) goes to joints of THAT node's skin. A joint repeated in
//   several influence slots of one vertex counts with the sum of its weights; weight 0 never assigns. Dominant:
//   largest weight, ties to the lowest joint index. Threshold: every joint with weight >= weight_threshold, in
//   ascending joint order. All-zero vertices are dropped and counted in one "unweighted-vertices" warning;
//   Threshold vertices with no weight reaching the threshold are dropped and counted in one
//   "unassigned-vertices" warning. A mesh instanced by several skinned nodes contributes once per instance.
// - Rigid attachments (a node with a mesh and no skin): the nearest joint node at or above it (the node itself
//   when it is a joint); points carried by the product of the local transforms from below that joint down to
//   the node, i.e. world(J)^-1 * world(node), in J's rest frame. A mesh with no joint above it is ignored with
//   one "unattached-mesh" warning per node.
// - Then joints bottom-up (deepest node first, ties in candidate order), each judged with all points its
//   descendants merged into it:
//   * excluded by the name filter (not matching include_regex, or matching exclude_regex; std::regex_search, so a
//     match anywhere in the name counts: anchor with ^...$ for whole names): no body; its points merge into the
//     nearest ancestor joint still alive (so fingers excluded end up in the hand), "joint-excluded" warning;
//     dropped when it has no ancestor joint;
//   * no points: no body, one "joint-without-points" warning;
//   * fewer than min_points distinct points (exact duplicates counted once) or point AABB diagonal (own frame)
//     below min_size: points carried into the nearest ancestor joint still alive and merged ("bone-merged"
//     warning naming the reason); kept with a "small-root-bone" warning when there is none.
//   Carrying between bind frames: p_parent = IBM_parent * IBM_child^-1 * p_child.
// - parent_body is the nearest ancestor NODE (scene graph, not skin order) that has a body.
// - Point order in a body: its own points in gathering order, then merged points in merge order.
// Warnings name skin, joint, node index and node name.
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
    Split,      // Dominant, plus the seam points between final bodies (skin/seams.h addSeamPointsToPartition)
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

// Errors: Usage for an invalid regex (code "invalid-regex", where "--include"/"--exclude") or a bad setting
// (weight_threshold outside (0, 1] with Threshold, negative min_points/min_size; code "bad-value"); InvalidInput
// (code "invalid-skin") when a skin's bind matrices cannot be used (not affine or not invertible, naming skin,
// joint and node), or the Scene is inconsistent (index out of range, parent cycle, weight arrays of the wrong size,
// a non-zero weight on a joint index outside the skin).
Result<Partition> partitionBones(const Scene& scene, const PartitionSettings& settings);

// Moves body `index`'s points (and its merged_nodes, and its own node) into its nearest ancestor body, carried
// into that body's frame, re-links the parents of its children and erases it. Returns false, changing nothing,
// when the body has no ancestor body (or `index` is out of range). `why` goes into the "bone-merged" warning added
// to `partition.warnings`. Points carried by IBM_parent * IBM_body^-1; parent_body indices above `index` shift down.
bool mergeBodyIntoParent(Partition& partition, int index, const std::string& why);

}  // namespace proxycook
