// cook: the ragdoll part of a cook (--bodies ragdoll, issue 15): joints with limits and stabilised masses added to
// a cooked document. Private to src/cook (cook.cpp calls it once at the end of cookScene).
#pragma once

#include "common/result.h"
#include "cook/cook.h"

namespace proxycook {

// Fills document.joints (one per body with a parent body, in body order), adds every (grandparent, body) pair to
// document.disabled_collisions, and, unless settings.ragdoll.stabilize is
// off, every body's stabilized_mass. `partition` is the one the document's bodies came from (same order).
// Frames: skin/joint_limits.h; the leaf fallback twist axis is the body's longest principal axis (the axis of its
// smallest principal moment). Config overrides (JointOverride::swing_deg / twist_deg / swing1_deg / swing2_deg /
// swing_kind) matching the child body's name replace the limits, in file order (see JointOverride).
// Errors: the Scene's animation_error (an animation readAnimations refused), computeJointLimits' and
// stabilizeRagdollMasses' errors, each with the input file name.
Status addRagdollJoints(const Scene& scene, const CookSettings& settings, const Partition& partition,
                        ProxyDocument& document);

}  // namespace proxycook
