// cook: joints and stabilised masses for --bodies ragdoll (see ragdoll.h).
#include "cook/ragdoll.h"

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "hull/body_overlap.h"
#include "mass/ragdoll_stabilize.h"

namespace proxycook {

namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180;

Vec3 principalAxis0(const Quat& q) { return quatRotate(q, Vec3{1, 0, 0}); }

}  // namespace

Status addRagdollJoints(const Scene& scene, const CookSettings& settings, const Partition& partition,
                        ProxyDocument& document) {
    if (scene.animation_error) {
        Error error = *scene.animation_error;
        if (error.file.empty()) error.file = scene.file;
        return error;
    }
    std::vector<Vec3> fallback_axes;
    fallback_axes.reserve(document.bodies.size());
    for (const ProxyBody& body : document.bodies)
        fallback_axes.push_back(principalAxis0(body.mass.principal_orientation));
    auto computed = computeJointLimits(scene, scene.animations, partition, fallback_axes, settings.ragdoll.limits);
    if (!computed) {
        Error error = computed.error();
        if (error.file.empty()) error.file = scene.file;
        return error;
    }
    for (const JointLimits& limits : *computed) {
        const JointFrame& frame = limits.frame;
        ProxyJoint joint;
        joint.child = frame.child_body;
        joint.parent = frame.parent_body;
        joint.name = document.bodies[static_cast<size_t>(joint.child)].name;
        joint.pivot_in_child = frame.pivot_in_child;
        joint.pivot_in_parent = frame.pivot_in_parent;
        joint.frame_in_child = frame.orientation_in_child;
        joint.frame_in_parent = frame.orientation_in_parent;
        joint.source = limits.from_animation ? "animation" : "default";
        joint.swing = limits.swing_max;
        joint.twist_min = limits.twist_min;
        joint.twist_max = limits.twist_max;
        joint.animations = limits.animations;
        joint.samples = limits.samples;
        joint.observed_swing = limits.observed_swing_max;
        joint.observed_twist_min = limits.observed_twist_min;
        joint.observed_twist_max = limits.observed_twist_max;
        joint.swing_axes = limits.swing_kind == SwingLimitKind::Axes;
        joint.swing1_min = limits.swing1_min, joint.swing1_max = limits.swing1_max;
        joint.swing2_min = limits.swing2_min, joint.swing2_max = limits.swing2_max;
        joint.observed_swing1_min = limits.observed_swing1_min, joint.observed_swing1_max = limits.observed_swing1_max;
        joint.observed_swing2_min = limits.observed_swing2_min, joint.observed_swing2_max = limits.observed_swing2_max;
        for (const JointOverride& o : settings.joint_overrides) {
            if (!matchesGlob(o.pattern, joint.name)) continue;
            if (o.swing_deg) {
                joint.swing = *o.swing_deg * kRadiansPerDegree;
                joint.source = "config";
                // A cone given in the config: the per-axis ranges follow it (symmetric), and the joint is a cone
                // unless this override also gives per-axis ranges.
                joint.swing1_min = joint.swing2_min = -joint.swing;
                joint.swing1_max = joint.swing2_max = joint.swing;
                if (!o.swing1_deg && !o.swing2_deg) joint.swing_axes = false;
            }
            if (o.swing1_deg) {
                joint.swing1_min = o.swing1_deg->first * kRadiansPerDegree;
                joint.swing1_max = o.swing1_deg->second * kRadiansPerDegree;
                joint.swing_axes = true;
                joint.source = "config";
            }
            if (o.swing2_deg) {
                joint.swing2_min = o.swing2_deg->first * kRadiansPerDegree;
                joint.swing2_max = o.swing2_deg->second * kRadiansPerDegree;
                joint.swing_axes = true;
                joint.source = "config";
            }
            if (o.twist_deg) {
                joint.twist_min = o.twist_deg->first * kRadiansPerDegree;
                joint.twist_max = o.twist_deg->second * kRadiansPerDegree;
                joint.source = "config";
            }
            // Last, so an explicit kind wins over what a swing / swing1 / swing2 override implied.
            if (o.swing_kind) joint.swing_axes = *o.swing_kind == SwingLimitKind::Axes;
        }
        document.joints.push_back(std::move(joint));
    }
    // A body and its grandparent do not collide either: when an elbow or knee folds as far as the animations take
    // it, the hand meets the upper arm and the contact fights the two joints between them (in Jolt, Xbot's folded
    // right arm ended 2.4% of its height apart; 0.0001% without these pairs).
    std::vector<std::pair<int, int>> grandparents;
    for (size_t i = 0; i < document.bodies.size(); ++i) {
        const int parent = document.bodies[i].parent;
        if (parent < 0) continue;
        const int grandparent = document.bodies[static_cast<size_t>(parent)].parent;
        if (grandparent >= 0) grandparents.emplace_back(grandparent, static_cast<int>(i));
    }
    document.disabled_collisions = mergeBodyPairs(document.disabled_collisions, grandparents);
    if (!settings.ragdoll.stabilize) return Ok{};
    std::vector<RagdollMass> masses;
    masses.reserve(document.bodies.size());
    for (const ProxyBody& body : document.bodies)
        masses.push_back({body.mass.mass, body.mass.inertia, body.parent});
    auto stabilized = stabilizeRagdollMasses(masses);
    if (!stabilized) {
        Error error = stabilized.error();
        if (error.file.empty()) error.file = scene.file;
        return error;
    }
    for (size_t b = 0; b < document.bodies.size(); ++b) {
        const StabilizedMass& s = (*stabilized)[b];
        MassProperties m = document.bodies[b].mass;
        m.mass = s.mass;
        m.inertia = s.inertia;
        m.principal_moments = s.principal_moments;
        m.principal_orientation = s.principal_orientation;
        document.bodies[b].stabilized_mass = m;
    }
    return Ok{};
}

}  // namespace proxycook
