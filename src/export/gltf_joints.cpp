// Ragdoll joints in glTF (see gltf_joints.h).
#include "export/gltf_joints.h"

#include <string>

#include "export/gltf_container.h"

namespace proxycook::gltf_detail {

namespace {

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
        node["name"] = baseName(nodes[first_collider_node + static_cast<size_t>(joint.child)]) + "_joint";
        node["translation"] = vec3(joint.pivot_in_child);
        node["rotation"] = quat(joint.frame_in_child);
        Json ext = Json::object();
        ext["joint"] = Json::object({{"connectedNode", first_joint_node + count + j}, {"joint", first_joint + j}});
        node["extensions"] = Json::object({{kKhrPhysics, std::move(ext)}});
        nodes.push_back(std::move(node));
    }
    for (size_t j = 0; j < count; ++j) {
        const ProxyJoint& joint = document.joints[j];
        Json node = Json::object();
        node["name"] = baseName(nodes[first_collider_node + static_cast<size_t>(joint.child)]) + "_joint_connected";
        node["translation"] = vec3(joint.pivot_in_parent);
        node["rotation"] = quat(joint.frame_in_parent);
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
        limits.push_back(Json::object({{"angularAxes", Json::array({1, 2})}, {"max", clean(joint.swing)}}));
        physics_joints.push_back(Json::object({{"limits", std::move(limits)}}));
    }
}

}  // namespace proxycook::gltf_detail
