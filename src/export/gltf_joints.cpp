// Ragdoll joints in glTF (see gltf_joints.h).
#include "export/gltf_joints.h"

#include <string>

#include "common/geometry.h"
#include "io/gltf_container.h"

namespace proxycook::gltf_detail {

namespace {

using namespace ::proxycook::gltf_container;

using Json = nlohmann::ordered_json;

double clean(double v) { return v == 0 ? 0.0 : v; }  // no -0.0 in the output

Json vec3(Vec3 v) { return Json::array({clean(v.x), clean(v.y), clean(v.z)}); }
Json quat(const Quat& q) { return Json::array({clean(q.x), clean(q.y), clean(q.z), clean(q.w)}); }

// The child body's collider node name without "_collider" (so unnamed joints get "joint<J>" as their colliders do).
std::string baseName(const Json& collider) {
    std::string name =
        collider.contains("name") && collider["name"].is_string() ? collider["name"].get<std::string>() : std::string();
    const std::string suffix = "_collider";
    if (name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        name.resize(name.size() - suffix.size());
    return name;
}

// A frame given in the body (joint-local units), re-expressed in the collider node's own frame: a --shape
// primitive's collider node carries the shape's translation and rotation, so a child node of it is placed relative
// to that. A collider node without a transform (convex hulls) leaves the frame as it is, bit for bit.
struct LocalFrame {
    Vec3 position;
    Quat rotation;
};

LocalFrame inColliderNode(const Json& collider, Vec3 position, Quat rotation) {
    const bool has_t = collider.contains("translation"), has_r = collider.contains("rotation");
    if (!has_t && !has_r) return {position, rotation};
    Vec3 t;
    if (has_t) {
        const Json& a = collider["translation"];
        t = {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
    }
    Quat r;
    if (has_r) {
        const Json& a = collider["rotation"];
        r = {a[0].get<double>(), a[1].get<double>(), a[2].get<double>(), a[3].get<double>()};
    }
    const Quat inverse{-r.x, -r.y, -r.z, r.w};
    const Vec3 local = transformPoint(composeTrs({}, inverse, {1, 1, 1}), position - t);
    // inverse * rotation (Hamilton product, x y z w)
    const Quat& a = inverse;
    const Quat& b = rotation;
    const Quat q{a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
                 a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
    return {local, q};
}

}  // namespace

void appendRagdollJoints(const ProxyDocument& document, Json& nodes, size_t first_collider_node, Json& khr_root) {
    if (document.joints.empty()) return;
    if (!khr_root.contains("physicsJoints") || !khr_root["physicsJoints"].is_array())
        khr_root["physicsJoints"] = Json::array();
    Json& physics_joints = khr_root["physicsJoints"];
    const size_t first_joint = physics_joints.size();
    const size_t first_joint_node = nodes.size();
    const size_t count = document.joints.size();
    for (size_t j = 0; j < count; ++j) {
        const ProxyJoint& joint = document.joints[j];
        Json node = Json::object();
        const Json& collider = nodes[first_collider_node + static_cast<size_t>(joint.child)];
        const LocalFrame frame = inColliderNode(collider, joint.pivot_in_child, joint.frame_in_child);
        node["name"] = baseName(collider) + "_joint";
        node["translation"] = vec3(frame.position);
        node["rotation"] = quat(frame.rotation);
        Json ext = Json::object();
        ext["joint"] = Json::object({{"connectedNode", first_joint_node + count + j}, {"joint", first_joint + j}});
        node["extensions"] = Json::object({{kKhrPhysics, std::move(ext)}});
        nodes.push_back(std::move(node));
    }
    for (size_t j = 0; j < count; ++j) {
        const ProxyJoint& joint = document.joints[j];
        Json node = Json::object();
        const Json& parent = nodes[first_collider_node + static_cast<size_t>(joint.parent)];
        const LocalFrame frame = inColliderNode(parent, joint.pivot_in_parent, joint.frame_in_parent);
        node["name"] = baseName(nodes[first_collider_node + static_cast<size_t>(joint.child)]) + "_joint_connected";
        node["translation"] = vec3(frame.position);
        node["rotation"] = quat(frame.rotation);
        nodes.push_back(std::move(node));
    }
    for (size_t j = 0; j < count; ++j) {
        const ProxyJoint& joint = document.joints[j];
        Json& child = nodes[first_collider_node + static_cast<size_t>(joint.child)];
        if (!child.contains("children")) child["children"] = Json::array();
        child["children"].push_back(first_joint_node + j);
        Json& parent = nodes[first_collider_node + static_cast<size_t>(joint.parent)];
        if (!parent.contains("children")) parent["children"] = Json::array();
        parent["children"].push_back(first_joint_node + count + j);
    }
    for (size_t j = 0; j < count; ++j) {
        const ProxyJoint& joint = document.joints[j];
        Json limits = Json::array();
        limits.push_back(Json::object({{"linearAxes", Json::array({0, 1, 2})}, {"min", 0.0}, {"max", 0.0}}));
        limits.push_back(Json::object(
            {{"angularAxes", Json::array({0})}, {"min", clean(joint.twist_min)}, {"max", clean(joint.twist_max)}}));
        if (joint.swing_axes) {
            // Per-axis swing: one 1D limit per swing axis, [min, max] in the spec's 1D metric (the twist of
            // q_a^* q_b about that axis), so a one-sided range stays one-sided.
            limits.push_back(Json::object({{"angularAxes", Json::array({1})},
                                           {"min", clean(joint.swing1_min)},
                                           {"max", clean(joint.swing1_max)}}));
            limits.push_back(Json::object({{"angularAxes", Json::array({2})},
                                           {"min", clean(joint.swing2_min)},
                                           {"max", clean(joint.swing2_max)}}));
        } else {
            limits.push_back(Json::object({{"angularAxes", Json::array({1, 2})}, {"max", clean(joint.swing)}}));
        }
        physics_joints.push_back(Json::object({{"limits", std::move(limits)}}));
    }
}

}  // namespace proxycook::gltf_detail
