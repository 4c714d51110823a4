// Joint frames, swing-twist and animation-derived joint limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>

#include "skin/joint_limits.h"

namespace proxycook {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 unit(Vec3 v) { return v / length(v); }

// Same rotation (q or -q) within tol.
void expectSameRotation(const Quat& a, const Quat& b, double tol = 1e-9) {
    const double d = std::fabs(a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w);
    EXPECT_NEAR(d, 1.0, tol) << "(" << a.x << " " << a.y << " " << a.z << " " << a.w << ") vs (" << b.x << " " << b.y
                             << " " << b.z << " " << b.w << ")";
}

Quat randomRotation(std::mt19937_64& rng) {
    std::normal_distribution<double> n(0, 1);
    return quatNormalize({n(rng), n(rng), n(rng), n(rng)});
}

Vec3 randomUnit(std::mt19937_64& rng) {
    std::normal_distribution<double> n(0, 1);
    return unit({n(rng), n(rng), n(rng)});
}

// A unit vector perpendicular to a (deterministic).
Vec3 perpendicular(Vec3 a) {
    const Vec3 r = std::fabs(a.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    return unit(cross(a, r));
}

// ---- Swing-twist ----
TEST(SwingTwist, PureTwistAboutArbitraryAxes) {
    std::mt19937_64 rng(1);
    for (int i = 0; i < 200; ++i) {
        const Vec3 axis = randomUnit(rng);
        const double angle = std::uniform_real_distribution<double>(-kPi + 1e-6, kPi)(rng);
        const Vec3 s1 = perpendicular(axis), s2 = cross(axis, s1);
        const SwingTwist st = decomposeSwingTwist(quatFromAxisAngle(axis, angle), axis, s1, s2);
        EXPECT_NEAR(st.twist_angle, angle, 1e-9);
        EXPECT_NEAR(st.swing_angle, 0, 1e-7);
        expectSameRotation(st.swing, Quat{});
    }
}

TEST(SwingTwist, PureSwingAboutPerpendicularAxes) {
    std::mt19937_64 rng(2);
    for (int i = 0; i < 200; ++i) {
        const Vec3 axis = randomUnit(rng);
        const Vec3 s1 = perpendicular(axis), s2 = cross(axis, s1);
        const double phi = std::uniform_real_distribution<double>(0, kPi - 1e-6)(rng);
        const double dir = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
        const Vec3 swing_axis = std::cos(dir) * s1 + std::sin(dir) * s2;
        const SwingTwist st = decomposeSwingTwist(quatFromAxisAngle(swing_axis, phi), axis, s1, s2);
        EXPECT_NEAR(st.swing_angle, phi, 1e-8);
        EXPECT_NEAR(st.twist_angle, 0, 1e-8);
        EXPECT_NEAR(st.swing1, phi * std::cos(dir), 1e-8);
        EXPECT_NEAR(st.swing2, phi * std::sin(dir), 1e-8);
    }
}

TEST(SwingTwist, AxisAlignedCases) {
    const Vec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
    // 90 degrees about x with twist axis x: all twist.
    SwingTwist st = decomposeSwingTwist(quatFromAxisAngle(x, kPi / 2), x, y, z);
    EXPECT_NEAR(st.twist_angle, kPi / 2, 1e-12);
    EXPECT_NEAR(st.swing_angle, 0, 1e-12);
    // 90 degrees about y: all swing, about swing axis 1.
    st = decomposeSwingTwist(quatFromAxisAngle(y, kPi / 2), x, y, z);
    EXPECT_NEAR(st.twist_angle, 0, 1e-12);
    EXPECT_NEAR(st.swing_angle, kPi / 2, 1e-12);
    EXPECT_NEAR(st.swing1, kPi / 2, 1e-12);
    EXPECT_NEAR(st.swing2, 0, 1e-12);
    // -60 degrees about z: swing axis 2, negative.
    st = decomposeSwingTwist(quatFromAxisAngle(z, -kPi / 3), x, y, z);
    EXPECT_NEAR(st.swing2, -kPi / 3, 1e-12);
    EXPECT_NEAR(st.swing1, 0, 1e-12);
    // Identity.
    st = decomposeSwingTwist(Quat{}, x, y, z);
    EXPECT_EQ(st.twist_angle, 0);
    EXPECT_EQ(st.swing_angle, 0);
}

TEST(SwingTwist, ComposedSwingAfterTwistIsRecovered) {
    std::mt19937_64 rng(3);
    for (int i = 0; i < 500; ++i) {
        const Vec3 axis = randomUnit(rng);
        const Vec3 s1 = perpendicular(axis), s2 = cross(axis, s1);
        const double twist = std::uniform_real_distribution<double>(-kPi + 1e-3, kPi - 1e-3)(rng);
        const double swing = std::uniform_real_distribution<double>(0, kPi - 1e-3)(rng);
        const double dir = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
        const Quat qs = quatFromAxisAngle(std::cos(dir) * s1 + std::sin(dir) * s2, swing);
        const Quat qt = quatFromAxisAngle(axis, twist);
        const SwingTwist st = decomposeSwingTwist(quatMultiply(qs, qt), axis, s1, s2);
        EXPECT_NEAR(st.twist_angle, twist, 1e-8);
        EXPECT_NEAR(st.swing_angle, swing, 1e-8);
        expectSameRotation(st.swing, qs, 1e-12);
        expectSameRotation(st.twist, qt, 1e-12);
    }
}

TEST(SwingTwist, NearAndAtOneEighty) {
    const Vec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
    // Twist of exactly +-pi reports +pi: the range is (-pi, pi].
    EXPECT_NEAR(decomposeSwingTwist(quatFromAxisAngle(x, kPi), x, y, z).twist_angle, kPi, 1e-12);
    EXPECT_NEAR(decomposeSwingTwist(quatFromAxisAngle(x, -kPi), x, y, z).twist_angle, kPi, 1e-12);
    EXPECT_GT(decomposeSwingTwist(quatFromAxisAngle(x, -kPi), x, y, z).twist_angle, -kPi);
    // Just short of pi keeps its sign.
    EXPECT_NEAR(decomposeSwingTwist(quatFromAxisAngle(x, -kPi + 1e-6), x, y, z).twist_angle, -kPi + 1e-6, 1e-9);
    // A swing of pi: the twist is undefined and taken as none.
    const SwingTwist st = decomposeSwingTwist(quatFromAxisAngle(y, kPi), x, y, z);
    EXPECT_NEAR(st.swing_angle, kPi, 1e-12);
    EXPECT_EQ(st.twist_angle, 0);
    expectSameRotation(quatMultiply(st.swing, st.twist), quatFromAxisAngle(y, kPi));
    // Near a swing of pi with a twist: still recomposes.
    const Quat q = quatMultiply(quatFromAxisAngle(z, kPi - 1e-7), quatFromAxisAngle(x, 0.3));
    const SwingTwist near = decomposeSwingTwist(q, x, y, z);
    expectSameRotation(quatMultiply(near.swing, near.twist), q, 1e-12);
}

TEST(SwingTwist, RandomRotationsRecomposeAndMatchTheSpecMetrics) {
    std::mt19937_64 rng(4);
    for (int i = 0; i < 2000; ++i) {
        const Quat q = randomRotation(rng);
        const Vec3 axis = randomUnit(rng);
        const Vec3 s1 = perpendicular(axis), s2 = cross(axis, s1);
        const SwingTwist st = decomposeSwingTwist(q, axis, s1, s2);
        expectSameRotation(quatMultiply(st.swing, st.twist), q, 1e-12);
        // The twist turns about the axis only; the swing's axis is perpendicular to it.
        EXPECT_NEAR(length(cross(Vec3{st.twist.x, st.twist.y, st.twist.z}, axis)), 0, 1e-12);
        EXPECT_NEAR(dot(Vec3{st.swing.x, st.swing.y, st.swing.z}, axis), 0, 1e-12);
        EXPECT_GT(st.twist_angle, -kPi);
        EXPECT_LE(st.twist_angle, kPi);
        // KHR's 2D (cone) metric: arccos(axis . q axis) equals the swing angle.
        EXPECT_NEAR(std::acos(std::clamp(dot(axis, quatRotate(q, axis)), -1.0, 1.0)), st.swing_angle, 1e-6);
        // KHR's 1D metric: 2 arccos(Re(twist)) is |twist angle| (twist taken with w >= 0).
        EXPECT_NEAR(2 * std::acos(std::min(st.twist.w, 1.0)), std::fabs(st.twist_angle), 1e-6);
        // swing1/2 are the swing's rotation vector in the swing axes.
        EXPECT_NEAR(std::hypot(st.swing1, st.swing2), st.swing_angle, 1e-9);
    }
}

// ---- Channel evaluation ----
AnimationChannel rotationChannel(Interpolation interpolation, std::vector<double> times, std::vector<Quat> keys) {
    AnimationChannel c;
    c.path = AnimationPath::Rotation;
    c.interpolation = interpolation;
    c.components = 4;
    c.times = std::move(times);
    for (const Quat& q : keys)
        c.values.insert(c.values.end(), {q.x, q.y, q.z, q.w});
    if (interpolation == Interpolation::CubicSpline) {
        c.in_tangents.assign(c.values.size(), 0.0);
        c.out_tangents.assign(c.values.size(), 0.0);
    }
    return c;
}

Quat evalQuat(const AnimationChannel& c, double t) {
    double v[4];
    evaluateChannel(c, t, v);
    return {v[0], v[1], v[2], v[3]};
}

TEST(EvaluateChannel, InterpolationModes) {
    const Vec3 z{0, 0, 1};
    const Quat a = quatFromAxisAngle(z, 0), b = quatFromAxisAngle(z, kPi / 2);
    const AnimationChannel linear = rotationChannel(Interpolation::Linear, {1, 2}, {a, b});
    expectSameRotation(evalQuat(linear, 1.5), quatFromAxisAngle(z, kPi / 4));
    expectSameRotation(evalQuat(linear, 1.25), quatFromAxisAngle(z, kPi / 8));
    expectSameRotation(evalQuat(linear, 0), a);   // clamped before the first key
    expectSameRotation(evalQuat(linear, 10), b);  // and after the last
    const AnimationChannel step = rotationChannel(Interpolation::Step, {1, 2}, {a, b});
    expectSameRotation(evalQuat(step, 1.99), a);
    expectSameRotation(evalQuat(step, 2), b);
    // Zero tangents: the spline passes through the keys and is symmetric; normalised in between.
    const AnimationChannel cubic = rotationChannel(Interpolation::CubicSpline, {0, 1}, {a, b});
    expectSameRotation(evalQuat(cubic, 0), a);
    expectSameRotation(evalQuat(cubic, 1), b);
    const Quat mid = evalQuat(cubic, 0.5);
    EXPECT_NEAR(mid.x * mid.x + mid.y * mid.y + mid.z * mid.z + mid.w * mid.w, 1, 1e-12);
    expectSameRotation(mid, quatFromAxisAngle(z, kPi / 4));
    // Slerp takes the short way when the keys have opposite signs.
    const Quat b_neg{-b.x, -b.y, -b.z, -b.w};
    const AnimationChannel flipped = rotationChannel(Interpolation::Linear, {0, 1}, {a, b_neg});
    expectSameRotation(evalQuat(flipped, 0.5), quatFromAxisAngle(z, kPi / 4));
}

TEST(EvaluateChannel, CubicTangentsScaleWithTheKeyInterval) {
    AnimationChannel c;
    c.path = AnimationPath::Translation;
    c.interpolation = Interpolation::CubicSpline;
    c.components = 3;
    c.times = {0, 2};
    c.values = {0, 0, 0, 0, 0, 0};
    c.out_tangents = {1, 0, 0, 0, 0, 0};  // 1 unit/s leaving key 0
    c.in_tangents = {0, 0, 0, 0, 0, 0};
    double v[3];
    evaluateChannel(c, 1.0, v);
    // h10(0.5) = 0.125, times dt (2) times the tangent (1).
    EXPECT_NEAR(v[0], 0.25, 1e-12);
}

// ---- Frames ----
// A chain: node 0 (body 0) -> node 1 (body 1) -> node 2 (helper, no body) -> node 3 (body 2) -> node 4 (body 3);
// node 1 also has a second child body, node 5 (body 4). Bind pose = rest pose.
struct Rig {
    Scene scene;
    Partition partition;
};

Rig makeLimitRig(std::mt19937_64* rng = nullptr) {
    Rig rig;
    const std::vector<int> parents{-1, 0, 1, 2, 3, 1};
    const std::vector<Vec3> offsets{{0, 1, 0}, {0, 0.5, 0}, {0.1, 0.2, 0}, {0, 0.3, 0.05}, {0, 0.3, 0}, {0.2, 0.1, 0}};
    for (size_t i = 0; i < parents.size(); ++i) {
        SceneNode n;
        n.name = "n" + std::to_string(i);
        n.parent = parents[i];
        const Quat r = rng ? randomRotation(*rng) : Quat{};
        n.local = composeTrs(offsets[i], r, {1, 1, 1});
        rig.scene.nodes.push_back(n);
    }
    for (size_t i = 0; i < parents.size(); ++i)
        if (parents[i] >= 0) rig.scene.nodes[size_t(parents[i])].children.push_back(int(i));
    std::vector<Mat4> world(parents.size());
    for (size_t i = 0; i < parents.size(); ++i)
        world[i] =
            parents[i] < 0 ? rig.scene.nodes[i].local : multiply(world[size_t(parents[i])], rig.scene.nodes[i].local);
    const std::vector<int> body_nodes{0, 1, 3, 4, 5};
    const std::vector<int> body_parents{-1, 0, 1, 2, 1};
    for (size_t b = 0; b < body_nodes.size(); ++b) {
        BonePoints bp;
        bp.node = body_nodes[b];
        bp.name = rig.scene.nodes[size_t(bp.node)].name;
        bp.parent_body = body_parents[b];
        EXPECT_TRUE(invertAffine(world[size_t(bp.node)], bp.inverse_bind));
        rig.partition.bodies.push_back(bp);
    }
    return rig;
}

Vec3 column(const Quat& q, int i) {
    Vec3 e;
    e[i] = 1;
    return quatRotate(q, e);
}

TEST(JointFrame, RightHandedTwistTowardsChildrenAndLeafFallback) {
    std::mt19937_64 rng(5);
    const Rig rig = makeLimitRig(&rng);
    std::vector<Mat4> world(rig.scene.nodes.size());
    for (size_t i = 0; i < world.size(); ++i)
        world[i] = rig.scene.nodes[i].parent < 0
                       ? rig.scene.nodes[i].local
                       : multiply(world[size_t(rig.scene.nodes[i].parent)], rig.scene.nodes[i].local);
    for (int child = 1; child < 5; ++child) {
        SCOPED_TRACE(child);
        const JointFrame f = computeJointFrame(rig.partition, child, {0, 1, 0});
        const Vec3 c0 = column(f.orientation_in_child, 0), c1 = column(f.orientation_in_child, 1),
                   c2 = column(f.orientation_in_child, 2);
        EXPECT_NEAR(dot(c0, c1), 0, 1e-12);
        EXPECT_NEAR(dot(c0, c2), 0, 1e-12);
        EXPECT_NEAR(dot(cross(c0, c1), c2), 1, 1e-12);  // right-handed
        // Pivot in the parent frame is the child's bind origin.
        const Mat4& parent_ibm = rig.partition.bodies[size_t(f.parent_body)].inverse_bind;
        const Vec3 origin = transformPoint(world[size_t(rig.partition.bodies[size_t(child)].node)], {0, 0, 0});
        const Vec3 expected = transformPoint(parent_ibm, origin);
        EXPECT_NEAR(length(f.pivot_in_parent - expected), 0, 1e-12);
        // The two orientations are the same world frame in the bind pose.
        const Mat4 child_world = world[size_t(rig.partition.bodies[size_t(child)].node)];
        const Mat4 parent_world = world[size_t(rig.partition.bodies[size_t(f.parent_body)].node)];
        expectSameRotation(quatMultiply(rotationOf(child_world), f.orientation_in_child),
                           quatMultiply(rotationOf(parent_world), f.orientation_in_parent), 1e-12);
    }
    // Body 1 has two child bodies (2 and 4): the twist points at their origins' centroid.
    {
        const JointFrame f = computeJointFrame(rig.partition, 1, {0, 1, 0});
        EXPECT_TRUE(f.twist_from_children);
        const Mat4& ibm1 = rig.partition.bodies[1].inverse_bind;
        const Vec3 a = transformPoint(ibm1, transformPoint(world[3], {0, 0, 0}));
        const Vec3 b = transformPoint(ibm1, transformPoint(world[5], {0, 0, 0}));
        const Vec3 dir = unit((a + b) * 0.5);
        EXPECT_NEAR(length(column(f.orientation_in_child, 0) - dir), 0, 1e-12);
    }
    // Body 3 (node 4) is a leaf: the fallback axis, signed away from the parent's origin.
    {
        const JointFrame f = computeJointFrame(rig.partition, 3, {0, 1, 0});
        EXPECT_FALSE(f.twist_from_children);
        const Vec3 t = column(f.orientation_in_child, 0);
        EXPECT_NEAR(std::fabs(t.y), 1, 1e-12);
        const Vec3 parent_origin =
            transformPoint(rig.partition.bodies[3].inverse_bind, transformPoint(world[3], {0, 0, 0}));
        EXPECT_LE(dot(t, parent_origin), 0);
        const JointFrame g = computeJointFrame(rig.partition, 3, {0, -1, 0});
        EXPECT_EQ(g.orientation_in_child, f.orientation_in_child);  // the sign of the fallback does not matter
    }
}

// ---- Limits from random animations ----
// Random animation of nodes 1..5 (the helper node 2 included): LINEAR, STEP and CUBICSPLINE rotation channels.
std::vector<Animation> randomAnimations(std::mt19937_64& rng, int count) {
    std::vector<Animation> out;
    std::uniform_real_distribution<double> u(0, 1);
    for (int a = 0; a < count; ++a) {
        Animation anim;
        anim.name = "anim" + std::to_string(a);
        anim.index = a;
        for (int node = 1; node <= 5; ++node) {
            if (u(rng) < 0.2) continue;  // not every node in every animation
            const Interpolation interp = node % 3 == 0   ? Interpolation::CubicSpline
                                         : node % 3 == 1 ? Interpolation::Linear
                                                         : Interpolation::Step;
            AnimationChannel c;
            c.node = node;
            c.path = AnimationPath::Rotation;
            c.interpolation = interp;
            c.components = 4;
            const int keys = 2 + int(u(rng) * 6);
            double t = u(rng) * 0.5;
            for (int k = 0; k < keys; ++k) {
                c.times.push_back(t);
                t += 0.05 + u(rng);
                // Rotations up to ~100 degrees away from the identity.
                const Quat q = quatFromAxisAngle(randomUnit(rng), (u(rng) - 0.5) * 3.5);
                c.values.insert(c.values.end(), {q.x, q.y, q.z, q.w});
                if (interp == Interpolation::CubicSpline)
                    for (int i = 0; i < 4; ++i) {
                        c.in_tangents.push_back((u(rng) - 0.5) * 2);
                        c.out_tangents.push_back((u(rng) - 0.5) * 2);
                    }
            }
            if (node == 2 && u(rng) < 0.5) {  // also a scale channel on the helper
                AnimationChannel s;
                s.node = node;
                s.path = AnimationPath::Scale;
                s.interpolation = Interpolation::Linear;
                s.components = 3;
                s.times = {0, 1.5};
                s.values = {1, 1, 1, 1.2, 1.2, 1.2};
                anim.channels.push_back(s);
            }
            anim.channels.push_back(c);
        }
        out.push_back(anim);
    }
    return out;
}

// r(t) computed the way the spec defines it: q_a = world orientation of the child's joint node, q_b = that of the
// parent's connected node, both from node world transforms with the parent body held at its bind pose.
Quat specRelativeRotation(const Rig& rig, const std::vector<Animation>& anims, size_t a, const JointFrame& f,
                          double t) {
    std::vector<Mat4> local(rig.scene.nodes.size());
    for (size_t i = 0; i < local.size(); ++i)
        local[i] = rig.scene.nodes[i].local;
    std::vector<Vec3> translation(local.size()), scale(local.size(), Vec3{1, 1, 1});
    std::vector<Quat> rotation(local.size());
    std::vector<bool> animated(local.size(), false);
    for (size_t i = 0; i < local.size(); ++i) {
        translation[i] = {local[i].at(0, 3), local[i].at(1, 3), local[i].at(2, 3)};
        rotation[i] = rotationOf(local[i]);
    }
    for (const AnimationChannel& c : anims[a].channels) {
        double v[4];
        evaluateChannel(c, t, v);
        const size_t n = size_t(c.node);
        animated[n] = true;
        if (c.path == AnimationPath::Rotation) rotation[n] = {v[0], v[1], v[2], v[3]};
        if (c.path == AnimationPath::Scale) scale[n] = {v[0], v[1], v[2]};
    }
    for (size_t i = 0; i < local.size(); ++i)
        if (animated[i]) local[i] = composeTrs(translation[i], rotation[i], scale[i]);
    // World with the parent body's node pinned at its bind pose.
    const int parent_node = rig.partition.bodies[size_t(f.parent_body)].node;
    Mat4 parent_bind;
    EXPECT_TRUE(invertAffine(rig.partition.bodies[size_t(f.parent_body)].inverse_bind, parent_bind));
    Mat4 child_world = parent_bind;
    std::vector<int> chain;
    for (int n = rig.partition.bodies[size_t(f.child_body)].node; n != parent_node;
         n = rig.scene.nodes[size_t(n)].parent)
        chain.insert(chain.begin(), n);
    for (int n : chain)
        child_world = multiply(child_world, local[size_t(n)]);
    const Quat qa = quatMultiply(rotationOf(child_world), f.orientation_in_child);
    const Quat qb = quatMultiply(rotationOf(parent_bind), f.orientation_in_parent);
    return quatMultiply(quatConjugate(qa), qb);
}

// For both swing limit kinds (the per-axis one, --swing-limits axes, and the cone): every sampled pose lies inside,
// in the spec's metrics computed from the node transforms (q_a^* q_b), not from the code under test's samples.
TEST(JointLimits, EverySampledPoseLiesWithinItsLimits) {
    for (uint64_t seed = 10; seed < 50; ++seed) {
        SCOPED_TRACE(seed);
        std::mt19937_64 rng(seed);
        const Rig rig = makeLimitRig(&rng);
        const std::vector<Animation> anims = randomAnimations(rng, 3);
        JointLimitSettings settings;
        settings.margin_deg = seed % 2 ? 10 : 0;  // also with no margin: the extremes sit on the limits
        settings.swing_kind = seed < 30 ? SwingLimitKind::Axes : SwingLimitKind::Cone;
        const std::vector<Vec3> fallback(rig.partition.bodies.size(), Vec3{0, 1, 0});
        auto limits = computeJointLimits(rig.scene, anims, rig.partition, fallback, settings);
        ASSERT_TRUE(limits.ok()) << limits.error().message();
        ASSERT_EQ(limits->size(), 4u);  // every body but the root
        for (const JointLimits& l : *limits) {
            EXPECT_EQ(l.swing_kind, settings.swing_kind);
            EXPECT_GT(l.swing_max, 0);
            EXPECT_LE(l.swing_max, kPi);
            EXPECT_LT(l.twist_min, l.twist_max);
            EXPECT_GE(l.twist_min, -kPi);
            EXPECT_LE(l.twist_max, kPi);
            for (auto [lo, hi] : {std::pair{l.swing1_min, l.swing1_max}, std::pair{l.swing2_min, l.swing2_max}}) {
                EXPECT_LT(lo, hi);
                EXPECT_GE(lo, -kPi);
                EXPECT_LE(hi, kPi);
            }
            const std::vector<Quat> samples = sampleJointRotations(rig.scene, anims, rig.partition, l.frame, settings);
            EXPECT_EQ(int(samples.size()), l.samples);
            for (const Quat& r : samples)
                ASSERT_TRUE(withinLimits(l, r));
            if (!l.from_animation) continue;
            // The sampled r(t) is the spec's q_a^* q_b: check it at the keys of the chain's channels (sampled
            // times; with a margin of 0 poses between samples may lie just outside).
            std::vector<int> chain;
            for (int n = rig.partition.bodies[size_t(l.frame.child_body)].node;
                 n != rig.partition.bodies[size_t(l.frame.parent_body)].node; n = rig.scene.nodes[size_t(n)].parent)
                chain.push_back(n);
            for (size_t a = 0; a < anims.size(); ++a)
                for (const AnimationChannel& c : anims[a].channels)
                    for (double t : c.times) {
                        if (std::find(chain.begin(), chain.end(), c.node) == chain.end()) continue;
                        const Quat r = specRelativeRotation(rig, anims, a, l.frame, t);
                        const SwingTwist st = decomposeSwingTwist(r, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
                        EXPECT_LE(st.swing_angle, l.swing_max + 1e-9);
                        EXPECT_GE(st.twist_angle, l.twist_min - 1e-9);
                        EXPECT_LE(st.twist_angle, l.twist_max + 1e-9);
                        // The 1D metric about each swing axis, 2 atan2(r_i, r_w) (r with w >= 0), written out here.
                        const Quat rc = r.w < 0 ? Quat{-r.x, -r.y, -r.z, -r.w} : r;
                        const double a1 = 2 * std::atan2(rc.y, rc.w), a2 = 2 * std::atan2(rc.z, rc.w);
                        EXPECT_GE(a1, l.swing1_min - 1e-9);
                        EXPECT_LE(a1, l.swing1_max + 1e-9);
                        EXPECT_GE(a2, l.swing2_min - 1e-9);
                        EXPECT_LE(a2, l.swing2_max + 1e-9);
                    }
            // With the 10 degree margin, poses between the samples are inside too (dense random times).
            if (settings.margin_deg > 0 && l.observed_twist_max - l.observed_twist_min < 2 * kPi - 0.5) {
                std::uniform_real_distribution<double> ut(0, 8);
                for (size_t a = 0; a < anims.size(); ++a)
                    for (int i = 0; i < 50; ++i)
                        ASSERT_TRUE(withinLimits(l, specRelativeRotation(rig, anims, a, l.frame, ut(rng))));
            }
        }
    }
}

TEST(JointLimits, ObservedRangePlusMarginAndDefaults) {
    Rig rig = makeLimitRig();
    // One animation twisting node 4 (body 3's node) about body 3's twist axis from -20 to +40 degrees, and nothing
    // else: body 3 gets exactly that twist range plus the margin; the others get the defaults.
    const JointFrame f3 = computeJointFrame(rig.partition, 3, {0, 1, 0});
    const Vec3 axis_in_child = column(f3.orientation_in_child, 0);
    // r = F_p^* B R^* F_p; with bind = rest, a node rotation R = B * twist(-theta) about the child-frame axis gives
    // a spec twist of +theta.
    Animation anim;
    AnimationChannel c;
    c.node = 4;
    c.path = AnimationPath::Rotation;
    c.interpolation = Interpolation::Linear;
    c.components = 4;
    c.times = {0, 1, 2};
    for (double deg : {-20.0, 0.0, 40.0}) {
        const Quat q = quatMultiply(f3.bind_relative, quatFromAxisAngle(axis_in_child, -deg * kPi / 180));
        c.values.insert(c.values.end(), {q.x, q.y, q.z, q.w});
    }
    anim.channels.push_back(c);
    JointLimitSettings settings;
    settings.margin_deg = 5;
    const std::vector<Vec3> fallback(rig.partition.bodies.size(), Vec3{0, 1, 0});
    auto limits = computeJointLimits(rig.scene, {anim}, rig.partition, fallback, settings);
    ASSERT_TRUE(limits.ok()) << limits.error().message();
    ASSERT_EQ(limits->size(), 4u);
    for (const JointLimits& l : *limits) {
        if (l.frame.child_body == 3) {
            EXPECT_TRUE(l.from_animation);
            EXPECT_EQ(l.animations, 1);
            EXPECT_NEAR(l.observed_twist_min, -20 * kPi / 180, 1e-9);
            EXPECT_NEAR(l.observed_twist_max, 40 * kPi / 180, 1e-9);
            EXPECT_NEAR(l.observed_swing_max, 0, 1e-7);
            EXPECT_NEAR(l.twist_min, -25 * kPi / 180, 1e-9);
            EXPECT_NEAR(l.twist_max, 45 * kPi / 180, 1e-9);
            EXPECT_NEAR(l.swing_max, 5 * kPi / 180, 1e-7);
        } else {
            EXPECT_FALSE(l.from_animation);
            EXPECT_EQ(l.samples, 0);
            EXPECT_DOUBLE_EQ(l.swing_max, settings.default_swing_deg * kPi / 180);
            EXPECT_DOUBLE_EQ(l.twist_min, settings.default_twist_min_deg * kPi / 180);
            EXPECT_DOUBLE_EQ(l.twist_max, settings.default_twist_max_deg * kPi / 180);
        }
    }
}

TEST(JointLimits, RestPoseOffTheBindPoseIsMeasuredFromTheBindPose) {
    // Bind = the rig's rest; then node 4's rest rotation is changed by 30 degrees about its twist axis and an
    // animation holds node 4 still while only rotating an unrelated node (5, another chain). Body 3's chain is not
    // animated, so it gets the defaults; once node 4 itself is animated to hold the new rest rotation, the observed
    // twist is exactly that offset from the bind pose (and the bind pose, r = identity, is inside too).
    Rig rig = makeLimitRig();
    const JointFrame f3 = computeJointFrame(rig.partition, 3, {0, 1, 0});
    const Vec3 axis = column(f3.orientation_in_child, 0);
    const Quat held = quatMultiply(f3.bind_relative, quatFromAxisAngle(axis, -30 * kPi / 180));
    rig.scene.nodes[4].local = composeTrs({0, 0.3, 0}, held, {1, 1, 1});
    Animation other;
    AnimationChannel c5;
    c5.node = 5;
    c5.path = AnimationPath::Rotation;
    c5.interpolation = Interpolation::Linear;
    c5.components = 4;
    c5.times = {0, 1};
    c5.values = {0, 0, 0, 1, 0, 0.2588190451, 0, 0.9659258263};
    other.channels.push_back(c5);
    JointLimitSettings settings;
    settings.margin_deg = 0;
    const std::vector<Vec3> fallback(rig.partition.bodies.size(), Vec3{0, 1, 0});
    auto limits = computeJointLimits(rig.scene, {other}, rig.partition, fallback, settings);
    ASSERT_TRUE(limits.ok());
    for (const JointLimits& l : *limits) {
        if (l.frame.child_body == 3) {
            EXPECT_FALSE(l.from_animation);
        }
    }
    Animation hold = other;
    AnimationChannel c4 = c5;
    c4.node = 4;
    c4.values = {held.x, held.y, held.z, held.w, held.x, held.y, held.z, held.w};
    hold.channels.push_back(c4);
    limits = computeJointLimits(rig.scene, {hold}, rig.partition, fallback, settings);
    ASSERT_TRUE(limits.ok());
    bool seen = false;
    for (const JointLimits& l : *limits) {
        if (l.frame.child_body != 3) continue;
        seen = true;
        EXPECT_TRUE(l.from_animation);
        EXPECT_NEAR(l.observed_twist_max, 30 * kPi / 180, 1e-9);
        EXPECT_NEAR(l.observed_twist_min, 0, 1e-12);  // the bind pose
        EXPECT_TRUE(withinLimits(l, Quat{}));
    }
    EXPECT_TRUE(seen);
}

// The signed 1D metric: a rotation about axis i by theta measures theta about i and 0 about the others; Rz(a2) Ry(a1)
// (the swing region the HTML report draws) measures exactly a1 about axis 1 and a2 about axis 2.
TEST(JointLimits, AxisAngleIsTheSpecsSignedOneDimensionalMetric) {
    const Vec3 e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int i = 0; i < 3; ++i)
        for (double theta : {-2.5, -0.7, 0.0, 0.3, 1.9, 3.0}) {
            const Quat q = quatFromAxisAngle(e[i], theta);
            EXPECT_NEAR(jointAxisAngle(q, i), theta, 1e-12);
            EXPECT_NEAR(jointAxisAngle(q, (i + 1) % 3), 0, 1e-12);
            EXPECT_NEAR(jointAxisAngle({-q.x, -q.y, -q.z, -q.w}, i), theta, 1e-12);  // q and -q alike
        }
    for (double a1 : {-1.2, -0.4, 0.0, 0.8, 1.5})
        for (double a2 : {-1.4, 0.0, 0.6, 1.3}) {
            const Quat q = quatMultiply(quatFromAxisAngle(e[2], a2), quatFromAxisAngle(e[1], a1));
            EXPECT_NEAR(jointAxisAngle(q, 1), a1, 1e-12);
            EXPECT_NEAR(jointAxisAngle(q, 2), a2, 1e-12);
        }
}

// A one-sided range (a knee bending 0..100 degrees about swing axis 2, a little about axis 1) stays one-sided with
// per-axis limits: the mirror-image bend is outside them, while the cone centred on the bind pose lets it in.
TEST(JointLimits, PerAxisSwingKeepsAOneSidedRangeOneSided) {
    JointFrame frame;
    std::vector<Quat> samples;
    for (int k = 0; k <= 20; ++k) {
        const double bend = 100.0 * k / 20 * kPi / 180, side = (k % 3 - 1) * 4.0 * kPi / 180;
        samples.push_back(quatMultiply(quatFromAxisAngle({0, 0, 1}, bend), quatFromAxisAngle({0, 1, 0}, side)));
    }
    JointLimitSettings settings;
    settings.margin_deg = 10;
    const JointLimits axes = limitsFromSamples(frame, samples, settings);
    settings.swing_kind = SwingLimitKind::Cone;
    const JointLimits cone = limitsFromSamples(frame, samples, settings);
    const double d = kPi / 180;
    EXPECT_EQ(axes.swing_kind, SwingLimitKind::Axes);
    EXPECT_NEAR(axes.observed_swing2_min, 0, 1e-12);  // the bind pose counts
    EXPECT_NEAR(axes.observed_swing2_max, 100 * d, 1e-9);
    EXPECT_NEAR(axes.observed_swing1_min, -4 * d, 1e-9);
    EXPECT_NEAR(axes.observed_swing1_max, 4 * d, 1e-9);
    EXPECT_NEAR(axes.swing2_min, -10 * d, 1e-9);
    EXPECT_NEAR(axes.swing2_max, 110 * d, 1e-9);
    EXPECT_NEAR(axes.swing1_min, -14 * d, 1e-9);
    EXPECT_NEAR(axes.swing1_max, 14 * d, 1e-9);
    EXPECT_EQ(cone.swing_max, axes.swing_max);  // the cone is computed for both kinds
    for (const Quat& r : samples) {
        EXPECT_TRUE(withinLimits(axes, r));
        EXPECT_TRUE(withinLimits(cone, r));
    }
    const Quat mirror = quatFromAxisAngle({0, 0, 1}, -60 * d), sideways = quatFromAxisAngle({0, 1, 0}, 60 * d);
    EXPECT_FALSE(withinLimits(axes, mirror));
    EXPECT_FALSE(withinLimits(axes, sideways));
    EXPECT_TRUE(withinLimits(cone, mirror));
    EXPECT_TRUE(withinLimits(cone, sideways));
    // No animation: both axes get [-default swing, +default swing].
    const JointLimits none = limitsFromSamples(frame, {}, JointLimitSettings{});
    EXPECT_DOUBLE_EQ(none.swing1_min, -45 * d);
    EXPECT_DOUBLE_EQ(none.swing2_max, 45 * d);
}

TEST(JointLimits, MarginClampsToTheMetricRange) {
    JointFrame frame;
    JointLimitSettings settings;
    settings.margin_deg = 30;
    const std::vector<Quat> samples{quatFromAxisAngle({1, 0, 0}, 3.0), quatFromAxisAngle({0, 1, 0}, 3.0),
                                    quatFromAxisAngle({1, 0, 0}, -3.0)};
    const JointLimits l = limitsFromSamples(frame, samples, settings);
    EXPECT_DOUBLE_EQ(l.swing_max, kPi);
    EXPECT_DOUBLE_EQ(l.twist_min, -kPi);
    EXPECT_DOUBLE_EQ(l.twist_max, kPi);
    EXPECT_DOUBLE_EQ(l.swing1_max, kPi);
    EXPECT_GE(l.swing1_min, -kPi);
    for (const Quat& q : samples)
        EXPECT_TRUE(withinLimits(l, q));
}

TEST(JointLimits, DeterministicAndSettingsChecked) {
    std::mt19937_64 rng(40);
    const Rig rig = makeLimitRig(&rng);
    const std::vector<Animation> anims = randomAnimations(rng, 2);
    const std::vector<Vec3> fallback(rig.partition.bodies.size(), Vec3{1, 0, 0});
    auto a = computeJointLimits(rig.scene, anims, rig.partition, fallback, {});
    auto b = computeJointLimits(rig.scene, anims, rig.partition, fallback, {});
    ASSERT_TRUE(a.ok() && b.ok());
    for (size_t i = 0; i < a->size(); ++i) {
        EXPECT_EQ((*a)[i].swing_max, (*b)[i].swing_max);
        EXPECT_EQ((*a)[i].twist_min, (*b)[i].twist_min);
        EXPECT_EQ((*a)[i].frame.orientation_in_child, (*b)[i].frame.orientation_in_child);
    }
    JointLimitSettings bad;
    bad.margin_deg = -1;
    EXPECT_EQ(computeJointLimits(rig.scene, anims, rig.partition, fallback, bad).error().code, "bad-value");
    bad = {};
    bad.default_twist_min_deg = 40;
    EXPECT_EQ(computeJointLimits(rig.scene, anims, rig.partition, fallback, bad).error().code, "bad-value");
    EXPECT_EQ(computeJointLimits(rig.scene, anims, rig.partition, std::vector<Vec3>(2), {}).error().code,
              "bad-partition");
    Partition broken = rig.partition;
    broken.bodies[3].parent_body = 4;  // node 4 is not below node 5
    EXPECT_EQ(computeJointLimits(rig.scene, anims, broken, fallback, {}).error().code, "bad-partition");
}

}  // namespace
}  // namespace proxycook
