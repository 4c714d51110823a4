// skin: one ball-socket joint per parent/child body pair, with angular limits taken from the character's own
// animations (issue 15, --bodies ragdoll).
//
// Frames. Every body lives in its joint's bind frame (BonePoints::inverse_bind^-1 maps it to model space); during
// an animation that frame moves with the joint NODE's world transform (a skinned vertex is world(node, t) * IBM *
// p_model). So the child's rotation relative to its parent body is rot(world(parent, t)^-1 * world(child, t)) — the
// product of the local transforms of every node below the parent body's node down to the child's node, animated
// or not (bones merged into a body and helper nodes in between count) — and in the bind pose it is
// rot(IBM_parent * IBM_child^-1).
//
// The joint frame (one per child body). Pivot: the child joint's origin in the bind pose (the origin of the child's
// body frame). Column 0 of its orientation is the TWIST axis: from the pivot towards the centroid of the child's own
// child bodies' origins (bind pose), or, for a body without child bodies (or whose children all sit on the pivot),
// the caller's fallback axis (the body's longest principal axis, say) signed to point away from the parent body's
// origin. Columns 1 and 2 are the SWING axes: column 1 = normalize(twist x r) where r is the coordinate axis of the
// body frame least aligned with the twist axis (smallest |component|, ties to the lowest index), column 2 = twist x
// column 1, so (twist, swing1, swing2) is right-handed and depends on nothing but the twist axis.
//
// Which rotation the limits measure: KHR_physics_rigid_bodies' q_a^* q_b, with node a the `joint` node on the
// CHILD body and node b the `connectedNode` on the PARENT body, both at the joint frame in the bind pose, written
// in the joint frame. Holding the parent at its bind pose, q_b = F_p and q_a = R_t * B^-1 * F_p, so
//     r(t) = F_p^* * B * R_t^* * F_p
// where F_p is the joint frame's orientation in the parent body, B the bind-pose and R_t the animated child-in-parent
// rotation. r = identity in the bind pose.
//
// Limits, in the spec's "Appendix: Joint Limit Metrics" (the twist axis is column 0):
// - angularAxes [1, 2] (a 2D limit, a cone about axis 0): metric arccos(q_a e_0 . q_b e_0) = the swing angle of r
//   about the twist axis, in [0, pi]; we write max = swing_max and no min.
// - angularAxes [0] (1D): the twist of r about axis 0. The appendix writes 2 arccos(Tw_0(r)), which has no sign,
//   yet min/max may be negative (the spec's hinged door): we use the signed twist angle in (-pi, pi], positive for
//   a right-handed turn about +e_0, whose magnitude is that metric.
// - angularAxes [1] and [2] (two 1D limits, --swing-limits axes, the default): the swing limited per swing axis,
//   asymmetric. The appendix's 1D metric 2 arccos(Tw_i(q_a^* q_b)) is the twist of r about e_i: signed, as for axis
//   0, it is jointAxisAngle(r, i) = 2 atan2(r_i, r_w) (r with w >= 0), in (-pi, pi]. A one-sided range (a knee
//   bending 0..130 degrees about one swing axis) stays one-sided, where the cone centred on the bind pose also
//   allows the mirror-image bend. With these the 2D cone is not written (swing_max is still computed).
// - linearAxes [0, 1, 2] max 0: the pivots coincide (a ball socket).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"
#include "io/animation.h"
#include "io/scene.h"
#include "skin/bones.h"

namespace proxycook {

// ---- Quaternion helpers (unit quaternions, glTF's x y z w; Hamilton product, a*b applies b first) ----
Quat quatMultiply(const Quat& a, const Quat& b);
Quat quatConjugate(const Quat& q);
Quat quatNormalize(const Quat& q);  // q / |q|; identity when |q| is 0 or not finite
Vec3 quatRotate(const Quat& q, Vec3 v);
Quat quatFromAxisAngle(Vec3 unit_axis, double radians);
// Rotation angle between two unit quaternions as rotations, in [0, pi] (sign-insensitive).
double quatAngleBetween(const Quat& a, const Quat& b);
// The rotation of an affine matrix's 3x3 part: columns orthonormalised in x, y, z order (Gram-Schmidt), the third
// negated when the determinant is negative (a mirroring scale is not a rotation). Identity for a degenerate matrix.
Quat rotationOf(const Mat4& m);
// Frame with these orthonormal, right-handed columns -> quaternion.
Quat quatFromColumns(Vec3 c0, Vec3 c1, Vec3 c2);

// ---- Swing-twist ----
struct SwingTwist {
    Quat swing;              // unit, rotation axis perpendicular to the twist axis, w >= 0
    Quat twist;              // unit, rotation about the twist axis, w >= 0
    double twist_angle = 0;  // radians in (-pi, pi], right-handed about +axis
    double swing_angle = 0;  // radians in [0, pi]: angle between axis and q*axis
    // The swing's rotation vector (angle * unit axis) projected on the two swing axes given, radians.
    double swing1 = 0, swing2 = 0;
};
// q = swing * twist (as rotations: the product equals q or -q) about `twist_axis` (unit). When q turns the axis by
// exactly pi (no twist part is defined), twist is the identity and swing = q. `swing_axis1/2` only feed swing1/2.
SwingTwist decomposeSwingTwist(const Quat& q, Vec3 twist_axis, Vec3 swing_axis1, Vec3 swing_axis2);

// KHR_physics_rigid_bodies' 1D angular metric about axis e_axis (0, 1 or 2) of the joint frame, signed: the angle
// of r's twist about that axis, right-handed, in (-pi, pi] (pi when r turns the axis by exactly pi: no twist part).
double jointAxisAngle(const Quat& r, int axis);

// ---- Animation evaluation (glTF 2.0 §3.11 interpolation) ----
// Writes channel.components values at time `t` (seconds) to `out`: clamped to the first/last key outside the key
// range; STEP holds the previous key; LINEAR lerps, rotations by shortest-path slerp; CUBICSPLINE is the Hermite
// spline with tangents scaled by the key interval, rotations then normalised.
void evaluateChannel(const AnimationChannel& channel, double t, double* out);

// ---- Joint frames and limits ----
struct JointFrame {
    int child_body = -1;               // index into Partition::bodies
    int parent_body = -1;              // index into Partition::bodies
    Vec3 pivot_in_child;               // child body frame (its bind frame), model units; the origin
    Vec3 pivot_in_parent;              // parent body frame, same point in the bind pose
    Quat orientation_in_child;         // columns (twist, swing1, swing2) in the child body frame
    Quat orientation_in_parent;        // the same frame in the parent body frame (rot(B) * orientation_in_child)
    Quat bind_relative;                // B = rot(IBM_parent * IBM_child^-1)
    bool twist_from_children = false;  // false: the fallback axis was used
};

// How a joint's swing is limited (--swing-limits): a circular cone about the twist axis (KHR's 2D limit on axes
// [1, 2], symmetric about the bind pose), or per swing axis (two 1D limits on axes [1] and [2], each [min, max]).
enum class SwingLimitKind { Cone, Axes };

struct JointLimitSettings {
    SwingLimitKind swing_kind = SwingLimitKind::Axes;
    double margin_deg = 10;              // added to the observed range on each side (--limit-margin), >= 0
    double default_swing_deg = 45;       // cone half-angle of a joint no animation moves (--swing), in (0, 180]
    double default_twist_min_deg = -30;  // twist range of such a joint (--twist MIN,MAX), in [-180, 180], min < max
    double default_twist_max_deg = 30;
    int subsamples = 8;       // evenly spaced samples per key interval (between every two key times), >= 1
    double max_step_deg = 2;  // sub-intervals whose rotations differ by more are split further (<= 64 pieces)
};

struct JointLimits {
    JointFrame frame;
    bool from_animation = false;  // false: the defaults
    int animations = 0;           // animations that move this joint
    int samples = 0;              // poses sampled
    // Limits in radians (see the top of this file for the metrics).
    SwingLimitKind swing_kind = SwingLimitKind::Cone;  // which swing limit applies (withinLimits, the glTF)
    double swing_max = 0;                              // cone half-angle, in (0, pi]; computed for both kinds
    double twist_min = 0, twist_max = 0;               // in [-pi, pi], min < max
    // Per swing axis (jointAxisAngle about e_1 and e_2), in [-pi, pi], min < max; computed for both kinds (the
    // defaults: [-default swing, +default swing]).
    double swing1_min = 0, swing1_max = 0, swing2_min = 0, swing2_max = 0;
    // Observed ranges (radians; zero when not from animation), before the margin; swing1/2 in jointAxisAngle.
    double observed_swing_max = 0;
    double observed_twist_min = 0, observed_twist_max = 0;
    double observed_swing1_min = 0, observed_swing1_max = 0;
    double observed_swing2_min = 0, observed_swing2_max = 0;
};

// The joint frame of body `child` (which must have a parent body). `fallback_axis` is in the child's body frame
// (any length > 0; a zero or non-finite one falls back to the body frame's x axis).
JointFrame computeJointFrame(const Partition& partition, int child, Vec3 fallback_axis);

// Every sampled r(t) (see above) of the joint over all animations that move its node chain (a rotation or scale
// channel on a node strictly below the parent body's node, down to and including the child's node), in animation
// order, then time order. `animations_used` (optional) gets how many animations contributed.
std::vector<Quat> sampleJointRotations(const Scene& scene, const std::vector<Animation>& animations,
                                       const Partition& partition, const JointFrame& frame,
                                       const JointLimitSettings& settings, int* animations_used = nullptr);

// Limits covering every sample by construction (observed range plus the margin, clamped to the metric's range:
// swing to pi, twist to [-pi, pi]); the defaults when `samples` is empty. The bind pose (r = identity) counts as
// observed whenever there are samples, so the pose the ragdoll starts in is always inside its limits.
JointLimits limitsFromSamples(const JointFrame& frame, std::span<const Quat> samples,
                              const JointLimitSettings& settings);

// True when the relative rotation r (joint frame) satisfies the limits of limits.swing_kind: twist angle in
// [twist_min, twist_max] and, for Cone, swing angle <= swing_max, for Axes, jointAxisAngle(r, 1) in [swing1_min,
// swing1_max] and jointAxisAngle(r, 2) in [swing2_min, swing2_max] (closed: a margin of 0 puts the extreme samples
// exactly on the limit).
bool withinLimits(const JointLimits& limits, const Quat& r);

// One joint per body with a parent body, in body order. `fallback_axes[i]` is body i's leaf axis (its frame).
// Errors: Usage (code "bad-value") for settings out of range; Processing (code "bad-partition") when
// fallback_axes.size() != bodies.size() or a body's node / parent_body is out of range or its node is not below its
// parent body's node in the scene graph.
Result<std::vector<JointLimits>> computeJointLimits(const Scene& scene, const std::vector<Animation>& animations,
                                                    const Partition& partition, std::span<const Vec3> fallback_axes,
                                                    const JointLimitSettings& settings);

}  // namespace proxycook
