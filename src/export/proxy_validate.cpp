#include "export/proxy_validate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>

#include "mass/mass.h"
#include "mass/shape_mass.h"

namespace proxycook {

namespace {

double hullDiagonal(const ConvexHull& hull) {
    Aabb box;
    for (const Vec3& v : hull.vertices)
        box.add(v);
    return box.diagonal();
}

bool close(double a, double b, double tolerance) { return std::fabs(a - b) <= tolerance; }

std::string exactText(double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return buffer;
}

// R * diag(d) * R^T for the unit quaternion q (principal axes -> body frame).
Mat3 inertiaFromPrincipal(const Quat& q, Vec3 d) {
    const Mat4 r = composeTrs({}, q, {1, 1, 1});
    Mat3 out;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k)
                s += r.at(i, k) * d[k] * r.at(j, k);
            out.rows[static_cast<size_t>(i)][static_cast<size_t>(j)] = s;
        }
    }
    return out;
}

std::optional<double> numericSetting(const ProxyDocument& document, const std::string& name) {
    for (const auto& [key, value] : document.settings) {
        if (key != name) continue;
        if (const double* d = std::get_if<double>(&value)) return *d;
        if (const int64_t* i = std::get_if<int64_t>(&value)) return static_cast<double>(*i);
        return std::nullopt;
    }
    return std::nullopt;
}

// The metric frame as written: metricStretch symmetric positive definite, metresPerUnit its |det|^(1/3).
void checkMetricFrame(const MetricFrame& metric, const std::string& where,
                      const std::function<void(std::string, std::string)>& report) {
    const auto& s = metric.stretch.rows;
    bool finite = std::isfinite(metric.metres_per_unit);
    for (const auto& row : s)
        for (double v : row)
            finite = finite && std::isfinite(v);
    if (!finite) {
        report(where + "/metricStretch", "not finite");
        return;
    }
    if (s[0][1] != s[1][0] || s[0][2] != s[2][0] || s[1][2] != s[2][1]) {
        report(where + "/metricStretch", "not symmetric");
    }
    const double m2 = s[0][0] * s[1][1] - s[0][1] * s[1][0];
    const double det = s[0][0] * (s[1][1] * s[2][2] - s[1][2] * s[2][1]) -
                       s[0][1] * (s[1][0] * s[2][2] - s[1][2] * s[2][0]) +
                       s[0][2] * (s[1][0] * s[2][1] - s[1][1] * s[2][0]);
    if (!(s[0][0] > 0 && m2 > 0 && det > 0)) {
        report(where + "/metricStretch", "not positive definite");
        return;
    }
    if (!close(metric.metres_per_unit, std::cbrt(det), 1e-12 * std::cbrt(det))) {
        report(where + "/metresPerUnit",
               "stored " + exactText(metric.metres_per_unit) + ", metricStretch gives " + exactText(std::cbrt(det)));
    }
}

// A primitive's own invariants (containment needs the points, which the file does not hold): finite centre, unit
// rotation with w >= 0, every size positive and finite. `size` gets the shape's largest extent (for tolerances).
bool checkPrimitive(const Primitive& shape, const std::string& where,
                    const std::function<void(std::string, std::string)>& report, double& size) {
    bool ok = true;
    auto positive = [&](double v, const char* name) {
        if (!(v > 0 && std::isfinite(v))) {
            report(where + "/" + name, "must be positive and finite (is " + exactText(v) + ")");
            ok = false;
        }
        size = std::max(size, v);
    };
    std::visit(
        [&](const auto& p) {
            using T = std::decay_t<decltype(p)>;
            if (!isFinite(p.center)) report(where + "/center", "not finite"), ok = false;
            if constexpr (!std::is_same_v<T, SphereShape>) {
                const Quat& q = p.rotation;
                const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
                if (!close(norm, 1, 1e-12) || q.w < 0)
                    report(where + "/rotation", "not a unit quaternion with w >= 0"), ok = false;
            }
            if constexpr (std::is_same_v<T, SphereShape>) {
                positive(2 * p.radius, "radius");
            } else if constexpr (std::is_same_v<T, BoxShape>) {
                for (int k = 0; k < 3; ++k)
                    positive(2 * p.half_extents[k], "size");
            } else if constexpr (std::is_same_v<T, CapsuleShape>) {
                positive(2 * p.half_height, "height");
                positive(2 * p.radius, "radius");
                size = 2 * (p.half_height + p.radius);
            } else {
                positive(2 * p.half_height, "height");
                positive(2 * p.radius_top, "radiusTop");
                positive(2 * p.radius_bottom, "radiusBottom");
                size = 2 * p.half_height + p.radius_top + p.radius_bottom;
            }
        },
        shape);
    return ok;
}

bool unitQuat(const Quat& q) {
    const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    return close(norm, 1, 1e-12);
}

double largest(Vec3 v) { return std::max({v.x, v.y, v.z}); }

// Per-axis swing (limits.swing1 / swing2): each a range in [-pi, pi] with min < max; the observed ranges finite, and,
// for limits from animation, holding the bind pose (0) and covered by the limits.
void checkSwingAxes(const ProxyJoint& joint, const std::string& where,
                    const std::function<void(std::string, std::string)>& report) {
    constexpr double kPi = 3.141592653589793;
    const double lo[2] = {joint.swing1_min, joint.swing2_min}, hi[2] = {joint.swing1_max, joint.swing2_max};
    const double seen_lo[2] = {joint.observed_swing1_min, joint.observed_swing2_min};
    const double seen_hi[2] = {joint.observed_swing1_max, joint.observed_swing2_max};
    for (int a = 0; a < 2; ++a) {
        const std::string key = a == 0 ? "swing1" : "swing2";
        if (!(lo[a] >= -kPi && lo[a] < hi[a] && hi[a] <= kPi))
            report(where + "/limits/" + key, "must be [min, max] with -pi <= min < max <= pi");
        if (!(std::isfinite(seen_lo[a]) && std::isfinite(seen_hi[a]) && seen_lo[a] <= seen_hi[a]))
            report(where + "/observed/" + key, "must be a finite [min, max]");
        if (joint.source != "animation") continue;
        if (!(seen_lo[a] <= 0 && seen_hi[a] >= 0))
            report(where + "/observed/" + key, "does not hold the bind pose (0)");
        if (lo[a] > seen_lo[a] || hi[a] < seen_hi[a])
            report(where + "/limits/" + key, "does not cover the observed range");
    }
}

// --bodies ragdoll: the joints (one per body with a parent, in body order, between it and its parent; limits in
// the KHR metrics' ranges; a joint whose limits came from animation covers every observed sample and, when the
// settings record it, exactly by observed + limitMargin clamped to the metric's range; a default joint has the
// recorded --swing / --twist), and the stabilised masses (mass/ragdoll_stabilize.h: each chain's total mass kept,
// parent/child ratios in [0.8, 1.2], a leaf's inertia scaled with its mass, a parent's principal moments at least
// min(2 x its largest, its descendants' largest sum), tensor and principal form consistent).
void validateRagdoll(const ProxyDocument& document, const std::function<void(std::string, std::string)>& report) {
    const size_t body_count = document.bodies.size();
    constexpr double kPi = 3.14159265358979323846;
    constexpr double kRadiansPerDegree = kPi / 180;
    // Limits are radians computed from degrees and clamped: 1e-12 absorbs the rounding of that arithmetic only.
    constexpr double kAngle = 1e-12;
    if (!document.joints.empty()) {
        std::vector<int> joint_of(body_count, -1);
        int previous_child = -1;
        for (size_t i = 0; i < document.joints.size(); ++i) {
            const ProxyJoint& joint = document.joints[i];
            const std::string where = "/joints/" + std::to_string(i);
            if (joint.child < 0 || joint.parent < 0 || static_cast<size_t>(joint.child) >= body_count ||
                static_cast<size_t>(joint.parent) >= body_count) {
                report(where, "child and parent must be body indices");
                continue;
            }
            const ProxyBody& child = document.bodies[static_cast<size_t>(joint.child)];
            if (joint.child <= previous_child) report(where + "/child", "joints must be in ascending child order");
            previous_child = std::max(previous_child, joint.child);
            joint_of[static_cast<size_t>(joint.child)] = static_cast<int>(i);
            if (child.parent != joint.parent)
                report(where + "/parent", "body " + std::to_string(joint.child) + "'s parent is " +
                                              std::to_string(child.parent) + ", not " + std::to_string(joint.parent));
            if (joint.name != child.name) report(where + "/name", "is not the child body's name '" + child.name + "'");
            if (!isFinite(joint.pivot_in_child) || !isFinite(joint.pivot_in_parent))
                report(where + "/pivot", "not finite");
            if (!unitQuat(joint.frame_in_child)) report(where + "/frame/child", "not a unit quaternion");
            if (!unitQuat(joint.frame_in_parent)) report(where + "/frame/parent", "not a unit quaternion");
            if (!(joint.swing > 0 && joint.swing <= kPi))
                report(where + "/limits/swing", "must lie in (0, pi] (is " + exactText(joint.swing) + ")");
            if (!(joint.twist_min >= -kPi && joint.twist_min < joint.twist_max && joint.twist_max <= kPi))
                report(where + "/limits/twist", "must be [min, max] with -pi <= min < max <= pi");
            if (!(joint.observed_swing >= 0 && joint.observed_swing <= kPi) ||
                !(joint.observed_twist_min <= joint.observed_twist_max) || !std::isfinite(joint.observed_twist_min) ||
                !std::isfinite(joint.observed_twist_max))
                report(where + "/observed", "swing must lie in [0, pi] and twist be [min, max]");
            if (joint.swing_axes) checkSwingAxes(joint, where, report);
            if (joint.source == "animation") {
                if (joint.animations <= 0 || joint.samples <= 0)
                    report(where + "/observed", "limits from animation need animations and samples");
                // The bind pose always counts as a sample.
                if (!(joint.observed_twist_min <= 0 && joint.observed_twist_max >= 0))
                    report(where + "/observed/twist", "does not hold the bind pose (twist 0)");
                if (joint.swing < joint.observed_swing || joint.twist_min > joint.observed_twist_min ||
                    joint.twist_max < joint.observed_twist_max)
                    report(where + "/limits", "do not cover the observed range");
                if (const std::optional<double> margin = numericSetting(document, "limitMargin")) {
                    const double m = *margin * kRadiansPerDegree;
                    if (!close(joint.swing, std::min(kPi, joint.observed_swing + m), kAngle) ||
                        !close(joint.twist_min, std::max(-kPi, joint.observed_twist_min - m), kAngle) ||
                        !close(joint.twist_max, std::min(kPi, joint.observed_twist_max + m), kAngle))
                        report(where + "/limits",
                               "are not the observed range plus limitMargin " + exactText(*margin) + "°");
                    if (joint.swing_axes &&
                        (!close(joint.swing1_min, std::max(-kPi, joint.observed_swing1_min - m), kAngle) ||
                         !close(joint.swing1_max, std::min(kPi, joint.observed_swing1_max + m), kAngle) ||
                         !close(joint.swing2_min, std::max(-kPi, joint.observed_swing2_min - m), kAngle) ||
                         !close(joint.swing2_max, std::min(kPi, joint.observed_swing2_max + m), kAngle)))
                        report(where + "/limits", "swing1/swing2 are not the observed ranges plus limitMargin " +
                                                      exactText(*margin) + "°");
                }
            } else if (joint.source == "default") {
                const std::optional<double> swing = numericSetting(document, "swing");
                const std::optional<double> lo = numericSetting(document, "twistMin");
                const std::optional<double> hi = numericSetting(document, "twistMax");
                if (swing && !close(joint.swing, *swing * kRadiansPerDegree, kAngle))
                    report(where + "/limits/swing", "is not settings.swing " + exactText(*swing) + "°");
                if (lo && hi &&
                    (!close(joint.twist_min, *lo * kRadiansPerDegree, kAngle) ||
                     !close(joint.twist_max, *hi * kRadiansPerDegree, kAngle)))
                    report(where + "/limits/twist", "is not settings.twistMin, twistMax");
            } else if (joint.source != "config") {
                report(where + "/source", "expected \"animation\", \"default\" or \"config\"");
            }
        }
        for (size_t b = 0; b < body_count; ++b)
            if (document.bodies[b].parent >= 0 && joint_of[b] < 0)
                report("/joints", "body " + std::to_string(b) + " has a parent but no joint");
    }

    size_t stabilized = 0;
    for (const ProxyBody& body : document.bodies)
        stabilized += body.stabilized_mass ? 1 : 0;
    if (stabilized == 0) return;
    if (stabilized != body_count) {
        report("/bodies", "stabilizedMass on some bodies only");
        return;
    }
    // Each body's chain root, its children, and its largest principal moment after the ratio step (the exact one
    // scaled by new mass / old mass, as the rule scales the tensor).
    std::vector<size_t> root(body_count);
    std::vector<std::vector<size_t>> children(body_count);
    std::vector<double> scaled_max(body_count);
    for (size_t b = 0; b < body_count; ++b) {
        const ProxyBody& body = document.bodies[b];
        size_t r = b;
        for (size_t steps = 0; document.bodies[r].parent >= 0 && steps <= body_count; ++steps)
            r = static_cast<size_t>(document.bodies[r].parent);
        root[b] = r;
        if (body.parent >= 0 && static_cast<size_t>(body.parent) < body_count)
            children[static_cast<size_t>(body.parent)].push_back(b);
        scaled_max[b] = largest(body.mass.principal_moments) * body.stabilized_mass->mass / body.mass.mass;
    }
    std::vector<double> exact_total(body_count, 0), stable_total(body_count, 0);
    for (size_t b = 0; b < body_count; ++b) {
        const ProxyBody& body = document.bodies[b];
        const MassProperties& s = *body.stabilized_mass;
        const std::string where = "/bodies/" + std::to_string(b) + "/stabilizedMass";
        exact_total[root[b]] += body.mass.mass;
        stable_total[root[b]] += s.mass;
        if (!(s.mass > 0 && std::isfinite(s.mass))) {
            report(where + "/mass", "must be positive and finite");
            continue;
        }
        if (body.parent >= 0) {
            const double ratio = s.mass / document.bodies[static_cast<size_t>(body.parent)].stabilized_mass->mass;
            // 1e-9: the rule's weights are products of clamped ratios, scaled; only rounding separates the
            // ratio from the bound.
            if (!(ratio >= 0.8 * (1 - 1e-9) && ratio <= 1.2 * (1 + 1e-9)))
                report(where + "/mass", "child/parent mass ratio " + exactText(ratio) + " is outside [0.8, 1.2]");
        }
        double scale = 0;
        for (const auto& row : s.inertia.rows)
            for (double v : row)
                scale = std::max(scale, std::fabs(v));
        for (size_t r = 0; r < 3; ++r)
            for (size_t c = 0; c < 3; ++c)
                if (s.inertia.rows[r][c] != s.inertia.rows[c][r]) report(where + "/inertia", "not symmetric");
        const Vec3 d = s.principal_moments;
        if (!(d.x > 0 && d.x <= d.y && d.y <= d.z))
            report(where + "/inertiaDiagonal", "must be positive and ascending");
        if (!unitQuat(s.principal_orientation)) {
            report(where + "/inertiaOrientation", "not a unit quaternion");
        } else {
            const Mat3 rebuilt = inertiaFromPrincipal(s.principal_orientation, d);
            bool same = true;
            for (size_t r = 0; r < 3; ++r)
                for (size_t c = 0; c < 3; ++c)
                    same = same && close(rebuilt.rows[r][c], s.inertia.rows[r][c], 1e-8 * scale);
            if (!same)
                report(where + "/inertiaOrientation", "rotating inertiaDiagonal by it does not give the inertia");
        }
        if (children[b].empty()) {
            // A leaf keeps its tensor's shape: the exact one scaled by new mass / old mass.
            const double k = s.mass / body.mass.mass;
            bool same = true;
            for (size_t r = 0; r < 3; ++r)
                for (size_t c = 0; c < 3; ++c)
                    same = same && close(s.inertia.rows[r][c], k * body.mass.inertia.rows[r][c], 1e-9 * scale);
            if (!same) report(where + "/inertia", "a leaf's inertia must be its exact one scaled with its mass");
        } else {
            // S(b): every descendant's largest moment after the ratio step, once.
            double sum = 0;
            std::vector<size_t> stack(children[b].begin(), children[b].end());
            // At most body_count visits: a parent cycle (reported above) must not loop forever.
            for (size_t visits = 0; !stack.empty() && visits < body_count; ++visits) {
                const size_t c = stack.back();
                stack.pop_back();
                sum += scaled_max[c];
                stack.insert(stack.end(), children[c].begin(), children[c].end());
            }
            const double bound = std::min(2 * scaled_max[b], sum);
            if (d.x < bound * (1 - 1e-9))
                report(where + "/inertiaDiagonal", "smallest moment " + exactText(d.x) +
                                                       " is below min(2 x own largest, " +
                                                       "descendants' largest sum) = " + exactText(bound));
        }
    }
    for (size_t b = 0; b < body_count; ++b)
        if (root[b] == b && !close(stable_total[b], exact_total[b], 1e-9 * exact_total[b]))
            report("/bodies/" + std::to_string(b) + "/stabilizedMass/mass",
                   "the chain from this root weighs " + exactText(stable_total[b]) + " kg stabilised, " +
                       exactText(exact_total[b]) + " kg exact");
}

}  // namespace

std::vector<ValidationProblem> validateProxyDocument(const ProxyDocument& document) {
    std::vector<ValidationProblem> problems;
    auto report = [&](std::string where, std::string what) { problems.push_back({std::move(where), std::move(what)}); };
    const int body_count = static_cast<int>(document.bodies.size());
    // Every mass is density × volumeM3 with the density the cook recorded: settings.density (kg/m³), or for a
    // --total-mass cook the one density that spreads settings.totalMass over the bodies' metric volumes. Deriving
    // it from each body's own mass/volume would accept a file whose masses were all multiplied by 10.
    // 0 = unknown (reported); a plain double, since GCC's -Wmaybe-uninitialized misreads an optional here.
    double density = numericSetting(document, "density").value_or(0.0);
    const std::optional<double> total_mass = numericSetting(document, "totalMass");
    if (total_mass) {
        double total_volume = 0;
        for (const ProxyBody& body : document.bodies)
            total_volume += body.mass.volume_m3;
        if (!(*total_mass > 0 && std::isfinite(*total_mass))) {
            report("/settings/totalMass", "not a positive finite mass");
            density = 0;
        } else {
            density = total_volume > 0 && std::isfinite(total_volume) ? *total_mass / total_volume : 0.0;
        }
    } else if (!numericSetting(document, "density")) {
        report("/settings", "records neither density nor totalMass, so the masses cannot be checked");
    } else if (!(density >= kMinDensity && density <= kMaxDensity)) {
        report("/settings/density", "density " + exactText(density) + " kg/m³ is outside [1e-06, 1e+06]");
        density = 0;
    }
    for (int i = 0; i < body_count; ++i) {
        const ProxyBody& body = document.bodies[static_cast<size_t>(i)];
        const std::string where = "/bodies/" + std::to_string(i);
        // Parents must form a forest whose parents come first... only acyclicity is required.
        int steps = 0;
        for (int p = body.parent; p >= 0 && steps <= body_count; p = document.bodies[static_cast<size_t>(p)].parent) {
            ++steps;
        }
        if (steps > body_count) report(where + "/parent", "the parent chain is a cycle");
        double size = 0;
        if (body.primitive && !checkPrimitive(*body.primitive, where + "/shapes/0", report, size)) continue;
        if (!body.primitive && body.shapes.size() != 1) {
            report(where + "/shapes", "expected exactly one convex shape");
            continue;
        }
        const ConvexHull hull = body.primitive ? ConvexHull{} : body.shapes[0];
        if (!body.primitive) size = hullDiagonal(hull);
        if (!body.primitive) {
            if (Status check = checkHull(hull, 1e-8 * std::max(size, 1e-300)); !check) {
                report(where + "/shapes/0", check.error().what);
                continue;
            }
        }
        // Issue 11's invariants: no body is a sliver (the hull stage's one flatness definition), and none is so
        // light against its parent that a solver's mass ratio breaks (1e-6).
        if (!body.primitive && hullIsFlat(hull)) {
            report(where + "/shapes/0", "the hull is flat: thinner than 2^-20 of its size (relative thickness " +
                                            exactText(hullRelativeThickness(hull)) + ")");
        }
        if (body.parent >= 0 && body.parent < body_count) {
            const double parent_mass = document.bodies[static_cast<size_t>(body.parent)].mass.mass;
            if (body.mass.mass < 1e-6 * parent_mass) {
                report(where + "/mass/mass", "lighter than 1e-6 of its parent's mass (" + exactText(body.mass.mass) +
                                                 " against " + exactText(parent_mass) + ")");
            }
        }
        if (!body.primitive && (body.quality.hull_vertices != static_cast<int64_t>(hull.vertices.size()) ||
                                body.quality.hull_faces != static_cast<int64_t>(hull.faces.size()))) {
            report(where + "/quality", "hullVertices/hullFaces do not match the shape");
        }
        checkMetricFrame(body.metric, where, report);
        const MassProperties& stored = body.mass;
        if (!(stored.volume > 0) || !(stored.volume_m3 > 0) || !(stored.mass > 0)) {
            report(where + "/mass", "volumeUnits3, volumeM3 and mass must be positive");
            continue;
        }
        if (density > 0 && !close(stored.mass, density * stored.volume_m3, 1e-9 * stored.mass)) {
            report(where + "/mass/mass", "stored " + exactText(stored.mass) + " kg, density " + exactText(density) +
                                             " kg/m³ × volumeM3 gives " + exactText(density * stored.volume_m3));
        }
        // Without a recorded density (already reported) the shape is still checked at the body's own density.
        const double body_density = density > 0 ? density : stored.mass / stored.volume_m3;
        auto recomputed = body.primitive ? computeShapeMassMetric(*body.primitive, body_density, body.metric)
                                         : computeHullMassMetric(hull, body_density, body.metric.stretch);
        if (!recomputed) {
            report(where + "/mass", "cannot recompute the mass of the shape: " + recomputed.error().what);
            continue;
        }
        const double kRel = 1e-9;
        if (!close(recomputed->volume, stored.volume, kRel * stored.volume)) {
            report(where + "/mass/volumeUnits3",
                   "stored " + exactText(stored.volume) + ", the shape gives " + exactText(recomputed->volume));
        }
        if (!close(recomputed->volume_m3, stored.volume_m3, kRel * stored.volume_m3)) {
            report(where + "/mass/volumeM3", "stored " + exactText(stored.volume_m3) +
                                                 ", the shape mapped by metricStretch gives " +
                                                 exactText(recomputed->volume_m3));
        }
        if (!close(body.quality.hull_volume, stored.volume, kRel * stored.volume)) {
            report(where + "/quality/hullVolume", "differs from mass.volumeUnits3");
        }
        for (int k = 0; k < 3; ++k) {
            if (!close(recomputed->center_of_mass[k], stored.center_of_mass[k], kRel * size)) {
                report(where + "/mass/centerOfMass/" + std::to_string(k),
                       "stored " + exactText(stored.center_of_mass[k]) + ", the shape gives " +
                           exactText(recomputed->center_of_mass[k]));
            }
        }
        double scale = 0;
        for (const auto& row : stored.inertia.rows) {
            for (double v : row)
                scale = std::max(scale, std::fabs(v));
        }
        for (size_t r = 0; r < 3; ++r) {
            for (size_t c = 0; c < 3; ++c) {
                if (!close(recomputed->inertia.rows[r][c], stored.inertia.rows[r][c], 1e-8 * scale)) {
                    report(where + "/mass/inertia/" + std::to_string(r) + "/" + std::to_string(c),
                           "stored " + exactText(stored.inertia.rows[r][c]) + ", the shape gives " +
                               exactText(recomputed->inertia.rows[r][c]));
                }
                if (stored.inertia.rows[r][c] != stored.inertia.rows[c][r]) {
                    report(where + "/mass/inertia", "not symmetric");
                }
            }
        }
        const Vec3 d = stored.principal_moments;
        if (!(d.x <= d.y && d.y <= d.z)) report(where + "/mass/inertiaDiagonal", "not ascending");
        if (!(d.x > 0) || d.z > d.x + d.y + 1e-9 * scale) {
            report(where + "/mass/inertiaDiagonal", "violates positivity or the triangle inequality");
        }
        const Quat& q = stored.principal_orientation;
        const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
        if (!close(norm, 1, 1e-12)) {
            report(where + "/mass/inertiaOrientation", "not a unit quaternion (norm " + exactText(norm) + ")");
        } else {
            const Mat3 rebuilt = inertiaFromPrincipal(q, d);
            for (size_t r = 0; r < 3; ++r) {
                for (size_t c = 0; c < 3; ++c) {
                    if (!close(rebuilt.rows[r][c], stored.inertia.rows[r][c], 1e-8 * scale)) {
                        report(where + "/mass/inertiaOrientation",
                               "rotating inertiaDiagonal by it does not give the inertia tensor");
                        r = c = 3;
                        break;
                    }
                }
            }
        }
    }
    for (size_t i = 0; i < document.disabled_collisions.size(); ++i) {
        const auto [a, b] = document.disabled_collisions[i];
        if (!(a < b) || a < 0 || b >= body_count) {
            report("/disabledCollisions/" + std::to_string(i), "expected a pair of body indices a < b");
        }
    }
    validateRagdoll(document, report);
    return problems;
}

}  // namespace proxycook
