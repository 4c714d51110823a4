// Private to src/export: the ragdoll joints (--bodies ragdoll, issue 15) as KHR_physics_rigid_bodies joints.
//
// Per ProxyJoint j (document order), after every collider and helper node:
//   - node "<child>_joint" (the child body's collider node's child): translation = pivot_in_child, rotation =
//     frame_in_child, extensions.KHR_physics_rigid_bodies.joint = { connectedNode, joint: <physicsJoints index> };
//   - node "<child>_joint_connected" (the parent body's collider node's child): translation = pivot_in_parent,
//     rotation = frame_in_parent, so both attachment frames coincide in the bind pose;
//   - physicsJoints entry { limits: [ {linearAxes [0,1,2], min 0, max 0} (ball socket), {angularAxes [0], min
//     twist_min, max twist_max} (twist about the frame's x axis), {angularAxes [1,2], max swing} (a cone about x) ] },
//     or with ProxyJoint::swing_axes, instead of the cone, {angularAxes [1], min swing1_min, max swing1_max} and
//     {angularAxes [2], min swing2_min, max swing2_max} (per-axis swing in the spec's signed 1D metric).
// A collider node with a transform of its own (a --shape primitive's, at the shape's frame) gets the joint
// nodes' translation and rotation re-expressed in that frame, so the attachment frames stay where they were.
// enableCollision is left out: jointed bodies do not collide (the spec's default). The collider nodes are the
// bodies' motion nodes and carry the joint frame (joint-local units), so the joint node's transform is the frame
// in the body. previous_cook.cpp recognises these nodes and the physicsJoints tail when the file is cooked again.
#pragma once

#include <cstddef>

#include <nlohmann/json.hpp>

#include "export/proxy.h"

namespace proxycook::gltf_detail {

// `nodes` is the glTF nodes array with body b's collider node at first_collider_node + b; `khr_root` the
// document-level KHR_physics_rigid_bodies object. Joint indices must name bodies (checked by the caller's writer).
void appendRagdollJoints(const ProxyDocument& document, nlohmann::ordered_json& nodes, size_t first_collider_node,
                         nlohmann::ordered_json& khr_root);

}  // namespace proxycook::gltf_detail
