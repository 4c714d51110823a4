// Joint frames and animation-derived limits; see joint_limits.h for the frames and metrics.
#include "skin/joint_limits.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace proxycook {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

double quatDot(const Quat& a, const Quat& b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }

Quat canonical(Quat q) {  // same rotation, w >= 0
    if (q.w < 0) q = {-q.x, -q.y, -q.z, -q.w};
    return q;
}

Vec3 normalized(Vec3 v) {
    const double n = length(v);
    return n > 0 ? v / n : Vec3{};
}

Quat slerp(Quat a, Quat b, double u) {
    double d = quatDot(a, b);
    if (d < 0) {  // shortest path
        b = {-b.x, -b.y, -b.z, -b.w};
        d = -d;
    }
    if (d > 0.9995) {  // nearly equal: nlerp is exact to rounding and avoids dividing by sin(~0)
        return quatNormalize(
            {a.x + (b.x - a.x) * u, a.y + (b.y - a.y) * u, a.z + (b.z - a.z) * u, a.w + (b.w - a.w) * u});
    }
    const double theta = std::acos(std::min(d, 1.0));
    const double s = std::sin(theta);
    const double wa = std::sin((1 - u) * theta) / s, wb = std::sin(u * theta) / s;
    return quatNormalize({wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z, wa * a.w + wb * b.w});
}

// Rest TRS of a node's local matrix (glTF forbids `matrix` on animated nodes, so for those it came from TRS).
struct Trs {
    Vec3 t;
    Quat r;
    Vec3 s{1, 1, 1};
};

Trs decompose(const Mat4& m) {
    Trs trs;
    trs.t = {m.at(0, 3), m.at(1, 3), m.at(2, 3)};
    const Vec3 c0{m.at(0, 0), m.at(1, 0), m.at(2, 0)}, c1{m.at(0, 1), m.at(1, 1), m.at(2, 1)},
        c2{m.at(0, 2), m.at(1, 2), m.at(2, 2)};
    const double det = dot(c0, cross(c1, c2));
    trs.s = {length(c0), length(c1), det < 0 ? -length(c2) : length(c2)};
    trs.r = rotationOf(m);
    return trs;
}

// The joint's node chain: nodes strictly below the parent body's node, down to the child's node, top first.
// Empty when the child's node is not below the parent's.
std::vector<int> nodeChain(const Scene& scene, int parent_node, int child_node) {
    std::vector<int> chain;
    int n = child_node;
    size_t guard = 0;
    while (n >= 0 && n != parent_node && guard++ <= scene.nodes.size()) {
        chain.push_back(n);
        n = scene.nodes[size_t(n)].parent;
    }
    if (n != parent_node) return {};
    std::reverse(chain.begin(), chain.end());
    return chain;
}

struct ChainChannels {
    // Per chain node: the animation's channels on it (nullptr when absent).
    std::vector<const AnimationChannel*> translation, rotation, scale;
    std::vector<double> key_times;  // of the rotation and scale channels, sorted, unique
};

ChainChannels chainChannels(const Animation& animation, const std::vector<int>& chain) {
    ChainChannels cc;
    cc.translation.assign(chain.size(), nullptr);
    cc.rotation.assign(chain.size(), nullptr);
    cc.scale.assign(chain.size(), nullptr);
    for (const AnimationChannel& ch : animation.channels) {
        auto it = std::find(chain.begin(), chain.end(), ch.node);
        if (it == chain.end()) continue;
        const size_t i = size_t(it - chain.begin());
        if (ch.path == AnimationPath::Translation) cc.translation[i] = &ch;
        if (ch.path == AnimationPath::Rotation) cc.rotation[i] = &ch;
        if (ch.path == AnimationPath::Scale) cc.scale[i] = &ch;
        if (ch.path == AnimationPath::Rotation || ch.path == AnimationPath::Scale)
            cc.key_times.insert(cc.key_times.end(), ch.times.begin(), ch.times.end());
    }
    std::sort(cc.key_times.begin(), cc.key_times.end());
    cc.key_times.erase(std::unique(cc.key_times.begin(), cc.key_times.end()), cc.key_times.end());
    return cc;
}

}  // namespace

Quat quatMultiply(const Quat& a, const Quat& b) {
    return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}

Quat quatConjugate(const Quat& q) { return {-q.x, -q.y, -q.z, q.w}; }

Quat quatNormalize(const Quat& q) {
    const double n = std::sqrt(quatDot(q, q));
    if (!(n > 0) || !std::isfinite(n)) return Quat{};
    return {q.x / n, q.y / n, q.z / n, q.w / n};
}

Vec3 quatRotate(const Quat& q, Vec3 v) {
    const Vec3 u{q.x, q.y, q.z};
    const Vec3 t = 2.0 * cross(u, v);
    return v + q.w * t + cross(u, t);
}

Quat quatFromAxisAngle(Vec3 unit_axis, double radians) {
    const double s = std::sin(radians / 2);
    return {unit_axis.x * s, unit_axis.y * s, unit_axis.z * s, std::cos(radians / 2)};
}

double quatAngleBetween(const Quat& a, const Quat& b) {
    const double d = std::min(std::fabs(quatDot(a, b)), 1.0);
    // 2 atan2(|a^* b|_vec, |w|) is accurate near 0 where 2 acos(d) is not.
    const Quat r = quatMultiply(quatConjugate(a), b);
    return 2 * std::atan2(std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z), d);
}

Quat quatFromColumns(Vec3 c0, Vec3 c1, Vec3 c2) {
    // Shepperd's method: pick the largest of the four squared components to divide by.
    const double m00 = c0.x, m11 = c1.y, m22 = c2.z;
    const double trace = m00 + m11 + m22;
    Quat q;
    if (trace > 0) {
        const double s = std::sqrt(trace + 1.0) * 2;
        q = {(c1.z - c2.y) / s, (c2.x - c0.z) / s, (c0.y - c1.x) / s, 0.25 * s};
    } else if (m00 > m11 && m00 > m22) {
        const double s = std::sqrt(1.0 + m00 - m11 - m22) * 2;
        q = {0.25 * s, (c1.x + c0.y) / s, (c2.x + c0.z) / s, (c1.z - c2.y) / s};
    } else if (m11 > m22) {
        const double s = std::sqrt(1.0 + m11 - m00 - m22) * 2;
        q = {(c1.x + c0.y) / s, 0.25 * s, (c2.y + c1.z) / s, (c2.x - c0.z) / s};
    } else {
        const double s = std::sqrt(1.0 + m22 - m00 - m11) * 2;
        q = {(c2.x + c0.z) / s, (c2.y + c1.z) / s, 0.25 * s, (c0.y - c1.x) / s};
    }
    return canonical(quatNormalize(q));
}

Quat rotationOf(const Mat4& m) {
    // The third column is cross(c0, c1): the matrix's own third column up to scale, or its negation when the
    // matrix mirrors (negative determinant).
    Vec3 c0{m.at(0, 0), m.at(1, 0), m.at(2, 0)}, c1{m.at(0, 1), m.at(1, 1), m.at(2, 1)};
    c0 = normalized(c0);
    c1 = normalized(c1 - dot(c1, c0) * c0);
    if (!(length(c0) > 0) || !(length(c1) > 0) || !isFinite(c0) || !isFinite(c1)) return Quat{};
    return quatFromColumns(c0, c1, cross(c0, c1));
}

SwingTwist decomposeSwingTwist(const Quat& q_in, Vec3 axis, Vec3 swing_axis1, Vec3 swing_axis2) {
    const Quat q = canonical(quatNormalize(q_in));
    SwingTwist st;
    const double proj = q.x * axis.x + q.y * axis.y + q.z * axis.z;
    const double tn = std::sqrt(proj * proj + q.w * q.w);
    if (tn < 1e-12) {
        // q turns the axis by pi: the twist is not defined; by convention none.
        st.twist = Quat{};
        st.swing = q;
    } else {
        st.twist = canonical({axis.x * proj / tn, axis.y * proj / tn, axis.z * proj / tn, q.w / tn});
        st.swing = canonical(quatMultiply(q, quatConjugate(st.twist)));
    }
    const double ty = st.twist.x * axis.x + st.twist.y * axis.y + st.twist.z * axis.z;
    st.twist_angle = 2 * std::atan2(ty, st.twist.w);
    if (st.twist_angle <= -kPi) st.twist_angle = kPi;  // (-pi, pi]
    const Vec3 sv{st.swing.x, st.swing.y, st.swing.z};
    const double sn = length(sv);
    st.swing_angle = 2 * std::atan2(sn, st.swing.w);
    if (sn > 0) {
        const Vec3 rv = sv * (st.swing_angle / sn);
        st.swing1 = dot(rv, swing_axis1);
        st.swing2 = dot(rv, swing_axis2);
    }
    return st;
}

double jointAxisAngle(const Quat& r, int axis) {
    const Vec3 e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const int a = std::clamp(axis, 0, 2);
    return decomposeSwingTwist(r, e[a], e[(a + 1) % 3], e[(a + 2) % 3]).twist_angle;
}

void evaluateChannel(const AnimationChannel& ch, double t, double* out) {
    const size_t n = size_t(ch.components);
    const size_t keys = ch.times.size();
    auto value = [&](size_t k) { return &ch.values[k * n]; };
    if (keys == 0) return;
    if (!(t > ch.times.front()) || keys == 1) {
        std::copy(value(0), value(0) + n, out);
        return;
    }
    if (t >= ch.times.back()) {
        std::copy(value(keys - 1), value(keys - 1) + n, out);
        return;
    }
    const size_t k = size_t(std::upper_bound(ch.times.begin(), ch.times.end(), t) - ch.times.begin()) - 1;
    const double t0 = ch.times[k], t1 = ch.times[k + 1];
    const double dt = t1 - t0;
    const double u = (t - t0) / dt;
    switch (ch.interpolation) {
        case Interpolation::Step:
            std::copy(value(k), value(k) + n, out);
            return;
        case Interpolation::Linear:
            if (ch.path == AnimationPath::Rotation) {
                const double* a = value(k);
                const double* b = value(k + 1);
                const Quat q = slerp({a[0], a[1], a[2], a[3]}, {b[0], b[1], b[2], b[3]}, u);
                out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
            } else {
                for (size_t c = 0; c < n; ++c)
                    out[c] = value(k)[c] + (value(k + 1)[c] - value(k)[c]) * u;
            }
            return;
        case Interpolation::CubicSpline: {
            const double u2 = u * u, u3 = u2 * u;
            const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
            for (size_t c = 0; c < n; ++c)
                out[c] = h00 * value(k)[c] + h10 * dt * ch.out_tangents[k * n + c] + h01 * value(k + 1)[c] +
                         h11 * dt * ch.in_tangents[(k + 1) * n + c];
            if (ch.path == AnimationPath::Rotation) {
                Quat q{out[0], out[1], out[2], out[3]};
                const double len = std::sqrt(quatDot(q, q));
                if (!(len > 1e-9)) {  // the spline passed through zero: no rotation there; hold the nearer key
                    const double* a = value(u < 0.5 ? k : k + 1);
                    q = {a[0], a[1], a[2], a[3]};
                }
                q = quatNormalize(q);
                out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
            }
            return;
        }
    }
}

JointFrame computeJointFrame(const Partition& partition, int child, Vec3 fallback_axis) {
    const BonePoints& body = partition.bodies[size_t(child)];
    JointFrame frame;
    frame.child_body = child;
    frame.parent_body = body.parent_body;
    Mat4 child_bind;  // child frame -> model space
    if (!invertAffine(body.inverse_bind, child_bind)) child_bind = Mat4{};
    const Mat4 child_in_parent = frame.parent_body >= 0
                                     ? multiply(partition.bodies[size_t(frame.parent_body)].inverse_bind, child_bind)
                                     : child_bind;
    frame.bind_relative = rotationOf(child_in_parent);
    frame.pivot_in_child = {0, 0, 0};
    frame.pivot_in_parent = transformPoint(child_in_parent, {0, 0, 0});

    // Twist axis: towards the centroid of the child bodies' origins, in this body's frame.
    Vec3 centroid;
    int children = 0;
    for (size_t i = 0; i < partition.bodies.size(); ++i) {
        if (partition.bodies[i].parent_body != child) continue;
        Mat4 grandchild_bind;
        if (!invertAffine(partition.bodies[i].inverse_bind, grandchild_bind)) continue;
        centroid += transformPoint(multiply(body.inverse_bind, grandchild_bind), {0, 0, 0});
        ++children;
    }
    Vec3 twist;
    if (children > 0) {
        centroid = centroid / double(children);
        // Relative to the bone's own scale: the pivot-to-parent distance (or 1 for a root) bounds "on the pivot".
        const double scale = std::max(length(frame.pivot_in_parent), 1e-300);
        if (length(centroid) > 1e-9 * scale && isFinite(centroid)) {
            twist = normalized(centroid);
            frame.twist_from_children = true;
        }
    }
    if (!frame.twist_from_children) {
        twist = isFinite(fallback_axis) && length(fallback_axis) > 0 ? normalized(fallback_axis) : Vec3{1, 0, 0};
        // Away from the parent's origin (the bone continues past its joint).
        if (frame.parent_body >= 0) {
            Mat4 parent_to_child = body.inverse_bind;
            Mat4 parent_bind;
            if (invertAffine(partition.bodies[size_t(frame.parent_body)].inverse_bind, parent_bind))
                parent_to_child = multiply(body.inverse_bind, parent_bind);
            const Vec3 parent_origin = transformPoint(parent_to_child, {0, 0, 0});
            if (dot(twist, parent_origin) > 0) twist = -twist;
        }
    }
    // Swing axes: the body-frame coordinate axis least aligned with the twist (ties to the lowest index).
    int r = 0;
    for (int i = 1; i < 3; ++i)
        if (std::fabs(twist[i]) < std::fabs(twist[r])) r = i;
    Vec3 ref;
    ref[r] = 1;
    const Vec3 s1 = normalized(cross(twist, ref));
    const Vec3 s2 = cross(twist, s1);
    frame.orientation_in_child = quatFromColumns(twist, s1, s2);
    frame.orientation_in_parent =
        canonical(quatNormalize(quatMultiply(frame.bind_relative, frame.orientation_in_child)));
    return frame;
}

std::vector<Quat> sampleJointRotations(const Scene& scene, const std::vector<Animation>& animations,
                                       const Partition& partition, const JointFrame& frame,
                                       const JointLimitSettings& settings, int* animations_used) {
    std::vector<Quat> samples;
    if (animations_used) *animations_used = 0;
    if (frame.parent_body < 0) return samples;
    const std::vector<int> chain = nodeChain(scene, partition.bodies[size_t(frame.parent_body)].node,
                                             partition.bodies[size_t(frame.child_body)].node);
    if (chain.empty()) return samples;
    std::vector<Trs> rest(chain.size());
    for (size_t i = 0; i < chain.size(); ++i)
        rest[i] = decompose(scene.nodes[size_t(chain[i])].local);
    const Quat fp = frame.orientation_in_parent;
    const Quat left = quatMultiply(quatConjugate(fp), frame.bind_relative);  // F_p^* B

    for (const Animation& animation : animations) {
        const ChainChannels cc = chainChannels(animation, chain);
        if (cc.key_times.empty()) continue;
        if (animations_used) ++*animations_used;
        // r(t) = F_p^* B R_t^* F_p with R_t = rot(L_1(t) ... L_n(t)).
        auto poseAt = [&](double t) {
            Mat4 m;
            for (size_t i = 0; i < chain.size(); ++i) {
                if (!cc.translation[i] && !cc.rotation[i] && !cc.scale[i]) {
                    m = multiply(m, scene.nodes[size_t(chain[i])].local);
                    continue;
                }
                Trs trs = rest[i];
                double v[4];
                if (cc.translation[i]) evaluateChannel(*cc.translation[i], t, v), trs.t = {v[0], v[1], v[2]};
                if (cc.rotation[i]) evaluateChannel(*cc.rotation[i], t, v), trs.r = {v[0], v[1], v[2], v[3]};
                if (cc.scale[i]) evaluateChannel(*cc.scale[i], t, v), trs.s = {v[0], v[1], v[2]};
                m = multiply(m, composeTrs(trs.t, trs.r, trs.s));
            }
            const Quat rt = rotationOf(m);
            return canonical(quatNormalize(quatMultiply(quatMultiply(left, quatConjugate(rt)), fp)));
        };
        const std::vector<double>& keys = cc.key_times;
        Quat previous = poseAt(keys[0]);
        samples.push_back(previous);
        const int base = std::max(settings.subsamples, 1);
        const double max_step = std::max(settings.max_step_deg, 0.01) * kDeg;
        for (size_t k = 0; k + 1 < keys.size(); ++k) {
            const double t0 = keys[k], t1 = keys[k + 1];
            for (int j = 1; j <= base; ++j) {
                const double ta = t0 + (t1 - t0) * double(j - 1) / base;
                const double tb = j == base ? t1 : t0 + (t1 - t0) * double(j) / base;
                const Quat qb = poseAt(tb);
                const double angle = quatAngleBetween(previous, qb);
                if (angle > max_step) {
                    const int pieces = std::min(64, int(std::ceil(angle / max_step)));
                    for (int p = 1; p < pieces; ++p)
                        samples.push_back(poseAt(ta + (tb - ta) * double(p) / pieces));
                }
                samples.push_back(qb);
                previous = qb;
            }
        }
    }
    return samples;
}

JointLimits limitsFromSamples(const JointFrame& frame, std::span<const Quat> samples,
                              const JointLimitSettings& settings) {
    JointLimits limits;
    limits.frame = frame;
    limits.samples = int(samples.size());
    limits.swing_kind = settings.swing_kind;
    if (samples.empty()) {
        limits.swing_max = settings.default_swing_deg * kDeg;
        limits.twist_min = settings.default_twist_min_deg * kDeg;
        limits.twist_max = settings.default_twist_max_deg * kDeg;
        limits.swing1_min = limits.swing2_min = -limits.swing_max;
        limits.swing1_max = limits.swing2_max = limits.swing_max;
        return limits;
    }
    limits.from_animation = true;
    // In the joint frame the twist axis is e_0 and the swing axes e_1, e_2. The bind pose (r = identity) always
    // counts as observed: the ragdoll starts in it, and a clip that never passes through it (a bent-knee idle)
    // must not give limits that exclude the pose the file is written in.
    double swing_max = 0, twist_min = 0, twist_max = 0;
    double s1min = 0, s1max = 0, s2min = 0, s2max = 0;
    for (const Quat& r : samples) {
        const SwingTwist st = decomposeSwingTwist(r, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
        swing_max = std::max(swing_max, st.swing_angle);
        twist_min = std::min(twist_min, st.twist_angle);
        twist_max = std::max(twist_max, st.twist_angle);
        const double a1 = jointAxisAngle(r, 1), a2 = jointAxisAngle(r, 2);
        s1min = std::min(s1min, a1), s1max = std::max(s1max, a1);
        s2min = std::min(s2min, a2), s2max = std::max(s2max, a2);
    }
    limits.observed_swing_max = swing_max;
    limits.observed_twist_min = twist_min, limits.observed_twist_max = twist_max;
    limits.observed_swing1_min = s1min, limits.observed_swing1_max = s1max;
    limits.observed_swing2_min = s2min, limits.observed_swing2_max = s2max;
    const double margin = settings.margin_deg * kDeg;
    limits.swing_max = std::min(swing_max + margin, kPi);
    limits.twist_min = std::max(twist_min - margin, -kPi);
    limits.twist_max = std::min(twist_max + margin, kPi);
    limits.swing1_min = std::max(s1min - margin, -kPi), limits.swing1_max = std::min(s1max + margin, kPi);
    limits.swing2_min = std::max(s2min - margin, -kPi), limits.swing2_max = std::min(s2max + margin, kPi);
    // A margin of 0 on a joint that never left the bind pose would give an empty range; keep min < max.
    if (!(limits.swing_max > 0)) limits.swing_max = std::min(1e-6, kPi);
    for (auto [lo, hi] :
         {std::pair{&limits.twist_min, &limits.twist_max}, std::pair{&limits.swing1_min, &limits.swing1_max},
          std::pair{&limits.swing2_min, &limits.swing2_max}})
        if (!(*hi > *lo)) {
            *lo = std::max(*lo - 1e-6, -kPi);
            *hi = std::min(*hi + 1e-6, kPi);
        }
    return limits;
}

bool withinLimits(const JointLimits& limits, const Quat& r) {
    const SwingTwist st = decomposeSwingTwist(r, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
    if (!(st.twist_angle >= limits.twist_min && st.twist_angle <= limits.twist_max)) return false;
    if (limits.swing_kind == SwingLimitKind::Cone) return st.swing_angle <= limits.swing_max;
    const double a1 = jointAxisAngle(r, 1), a2 = jointAxisAngle(r, 2);
    return a1 >= limits.swing1_min && a1 <= limits.swing1_max && a2 >= limits.swing2_min && a2 <= limits.swing2_max;
}

Result<std::vector<JointLimits>> computeJointLimits(const Scene& scene, const std::vector<Animation>& animations,
                                                    const Partition& partition, std::span<const Vec3> fallback_axes,
                                                    const JointLimitSettings& settings) {
    auto bad = [](const std::string& what) { return makeError(ErrorKind::Usage, "", "", what, "bad-value"); };
    if (!(settings.margin_deg >= 0) || !std::isfinite(settings.margin_deg))
        return bad("--limit-margin must be a finite angle >= 0 degrees");
    if (!(settings.default_swing_deg > 0 && settings.default_swing_deg <= 180))
        return bad("--swing must be in (0, 180] degrees");
    if (!(settings.default_twist_min_deg >= -180 && settings.default_twist_max_deg <= 180 &&
          settings.default_twist_min_deg < settings.default_twist_max_deg))
        return bad("--twist MIN,MAX must satisfy -180 <= MIN < MAX <= 180 degrees");
    if (settings.subsamples < 1 || !(settings.max_step_deg > 0)) return bad("joint sampling settings out of range");
    auto inconsistent = [](const std::string& what) {
        return makeError(ErrorKind::Processing, "", "", what, "bad-partition");
    };
    if (fallback_axes.size() != partition.bodies.size())
        return inconsistent("one fallback axis per body is needed (" + std::to_string(fallback_axes.size()) + " for " +
                            std::to_string(partition.bodies.size()) + " bodies)");
    std::vector<JointLimits> out;
    for (size_t i = 0; i < partition.bodies.size(); ++i) {
        const BonePoints& body = partition.bodies[i];
        if (body.node < 0 || size_t(body.node) >= scene.nodes.size())
            return inconsistent("body " + std::to_string(i) + " names node " + std::to_string(body.node));
        if (body.parent_body < 0) continue;
        if (size_t(body.parent_body) >= partition.bodies.size() || size_t(body.parent_body) == i)
            return inconsistent("body " + std::to_string(i) + " has parent body " + std::to_string(body.parent_body));
        const int parent_node = partition.bodies[size_t(body.parent_body)].node;
        if (parent_node < 0 || size_t(parent_node) >= scene.nodes.size() ||
            nodeChain(scene, parent_node, body.node).empty())
            return inconsistent("body " + std::to_string(i) + " '" + body.name +
                                "' is not below its parent body's node in the scene graph");
        const JointFrame frame = computeJointFrame(partition, int(i), fallback_axes[i]);
        int used = 0;
        const std::vector<Quat> samples = sampleJointRotations(scene, animations, partition, frame, settings, &used);
        JointLimits limits = limitsFromSamples(frame, samples, settings);
        limits.animations = used;
        out.push_back(limits);
    }
    return out;
}

}  // namespace proxycook
