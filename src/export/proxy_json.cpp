// The collision-proxy JSON writer (CONTRACTS.md, schemas/collision-proxy.schema.json).
//
// Two steps: the document is first built as an nlohmann::ordered_json tree (keys in the contract's order; every
// double checked for NaN/Inf on the way, naming the first bad field), then written by our own serializer, because
// the layout we want is not one nlohmann's dump() can produce:
//   - two-space indentation, one key per line, except that an array holding only scalars (a vertex, a plane, a face
//     index list, an inertia row, a disabled pair, mergedNodes) goes on one line, elements separated by ", ";
//   - empty arrays and objects as [] and {};
//   - doubles in the shortest digit string that round-trips (std::to_chars, which is exact), laid out the way
//     nlohmann lays out its own numbers: fixed notation for decimal exponents -4 < n <= 15 with ".0" appended to
//     integral values (so 1.0 stays a double when read back), scientific "1e+20" / "2.5e-05" otherwise. nlohmann's
//     own Grisu2 is not always shortest (about 1 double in 1500 gets a 17th digit), hence to_chars;
//   - -0.0 is written as 0.0, so outputs never differ by the sign of a zero;
//   - strings through nlohmann (control characters escaped, invalid UTF-8 replaced by U+FFFD rather than throwing);
//   - one trailing newline.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "export/proxy.h"

namespace proxycook {

namespace {

using Json = nlohmann::ordered_json;

// Builds the ordered tree and remembers the first non-finite number (in document order).
class TreeBuilder {
public:
    // `where` is only called on failure, so the common path builds no strings.
    template <typename WhereFn>
    Json number(double value, WhereFn&& where) {
        if (!std::isfinite(value)) {
            if (failure_where_.empty()) {
                failure_where_ = where();
                failure_value_ = value;
            }
            return Json(0.0);
        }
        return Json(value == 0.0 ? 0.0 : value);  // -0.0 == 0.0: both become +0.0
    }

    template <typename WhereFn>
    Json vec3(Vec3 v, WhereFn&& where) {
        Json a = Json::array();
        for (int i = 0; i < 3; ++i)
            a.push_back(number(v[i], where));
        return a;
    }

    bool failed() const { return !failure_where_.empty(); }
    Error failure() const {
        std::string value = std::isnan(failure_value_) ? "NaN" : (failure_value_ > 0 ? "+Inf" : "-Inf");
        return makeError(ErrorKind::Processing, {}, failure_where_,
                         "non-finite number (" + value + ") cannot be written to the proxy JSON", "non-finite");
    }

private:
    std::string failure_where_;
    double failure_value_ = 0;
};

Json quatJson(TreeBuilder& builder, const Quat& q, const std::string& where) {
    Json a = Json::array();
    for (double v : {q.x, q.y, q.z, q.w})
        a.push_back(builder.number(v, [&] { return where; }));
    return a;
}

// --bodies ragdoll: the stabilised mass properties beside the exact ones (volume and centre are the exact ones').
Json buildStabilizedMass(TreeBuilder& builder, const MassProperties& m, const std::string& prefix) {
    Json mass;
    mass["mass"] = builder.number(m.mass, [&] { return prefix + " stabilizedMass.mass"; });
    Json inertia = Json::array();
    for (const auto& row : m.inertia.rows) {
        Json r = Json::array();
        for (double v : row)
            r.push_back(builder.number(v, [&] { return prefix + " stabilizedMass.inertia"; }));
        inertia.push_back(std::move(r));
    }
    mass["inertia"] = std::move(inertia);
    mass["inertiaDiagonal"] =
        builder.vec3(m.principal_moments, [&] { return prefix + " stabilizedMass.inertiaDiagonal"; });
    mass["inertiaOrientation"] =
        quatJson(builder, m.principal_orientation, prefix + " stabilizedMass.inertiaOrientation");
    return mass;
}

// --bodies ragdoll: one joint (export/proxy.h ProxyJoint).
Json buildJoint(TreeBuilder& builder, size_t index, const ProxyJoint& joint) {
    const std::string prefix = "joints[" + std::to_string(index) + "]";
    auto where = [&] { return prefix; };
    Json j;
    j["name"] = joint.name;
    j["child"] = joint.child;
    j["parent"] = joint.parent;
    j["pivot"] = Json{{"child", builder.vec3(joint.pivot_in_child, where)},
                      {"parent", builder.vec3(joint.pivot_in_parent, where)}};
    j["frame"] = Json{{"child", quatJson(builder, joint.frame_in_child, prefix)},
                      {"parent", quatJson(builder, joint.frame_in_parent, prefix)}};
    j["source"] = joint.source;
    j["limits"] =
        Json{{"swing", builder.number(joint.swing, where)},
             {"twist", Json::array({builder.number(joint.twist_min, where), builder.number(joint.twist_max, where)})}};
    auto range = [&](double lo, double hi) {
        return Json::array({builder.number(lo, where), builder.number(hi, where)});
    };
    // Per-axis swing (--swing-limits axes): present exactly when the glTF carries the two 1D limits.
    if (joint.swing_axes) {
        j["limits"]["swing1"] = range(joint.swing1_min, joint.swing1_max);
        j["limits"]["swing2"] = range(joint.swing2_min, joint.swing2_max);
    }
    j["observed"] = Json{{"animations", joint.animations},
                         {"samples", joint.samples},
                         {"swing", builder.number(joint.observed_swing, where)},
                         {"twist", Json::array({builder.number(joint.observed_twist_min, where),
                                                builder.number(joint.observed_twist_max, where)})}};
    if (joint.swing_axes) {
        j["observed"]["swing1"] = range(joint.observed_swing1_min, joint.observed_swing1_max);
        j["observed"]["swing2"] = range(joint.observed_swing2_min, joint.observed_swing2_max);
    }
    return j;
}

std::string describeBody(size_t index, const ProxyBody& body) {
    return "body " + std::to_string(index) + " '" + body.name + "'";
}

Json buildShape(TreeBuilder& builder, const ConvexHull& hull, const std::string& prefix) {
    Json shape;
    shape["type"] = "convex";
    Json vertices = Json::array();
    for (size_t i = 0; i < hull.vertices.size(); ++i)
        vertices.push_back(
            builder.vec3(hull.vertices[i], [&] { return prefix + ".vertices[" + std::to_string(i) + "]"; }));
    shape["vertices"] = std::move(vertices);
    Json faces = Json::array();
    for (const auto& face : hull.faces) {
        Json f = Json::array();
        for (int index : face)
            f.push_back(index);
        faces.push_back(std::move(f));
    }
    shape["faces"] = std::move(faces);
    Json planes = Json::array();
    for (size_t i = 0; i < hull.planes.size(); ++i) {
        auto where = [&] { return prefix + ".planes[" + std::to_string(i) + "]"; };
        Json p = builder.vec3(hull.planes[i].normal, where);
        p.push_back(builder.number(hull.planes[i].d, where));
        planes.push_back(std::move(p));
    }
    shape["planes"] = std::move(planes);
    return shape;
}

// A primitive as KHR_implicit_shapes names its parameters (box size = 2 × half extents, capsule height = the
// distance between the ball centres), plus its frame in the joint frame: "center" and "rotation" (x y z w; the
// identity for a sphere).
Json buildPrimitive(TreeBuilder& builder, const Primitive& primitive, const std::string& prefix) {
    auto where = [&prefix] { return prefix; };
    Json shape;
    shape["type"] = primitiveTypeName(primitiveType(primitive));
    std::visit(
        [&](const auto& p) {
            using T = std::decay_t<decltype(p)>;
            Quat q;
            if constexpr (!std::is_same_v<T, SphereShape>) q = p.rotation;
            shape["center"] = builder.vec3(p.center, where);
            Json rotation = Json::array();
            for (double v : {q.x, q.y, q.z, q.w})
                rotation.push_back(builder.number(v, where));
            shape["rotation"] = std::move(rotation);
            if constexpr (std::is_same_v<T, SphereShape>) {
                shape["radius"] = builder.number(p.radius, where);
            } else if constexpr (std::is_same_v<T, BoxShape>) {
                shape["size"] = builder.vec3(p.half_extents * 2.0, where);
            } else if constexpr (std::is_same_v<T, CapsuleShape>) {
                shape["height"] = builder.number(2 * p.half_height, where);
                shape["radius"] = builder.number(p.radius, where);
            } else {
                shape["height"] = builder.number(2 * p.half_height, where);
                shape["radiusTop"] = builder.number(p.radius_top, where);
                shape["radiusBottom"] = builder.number(p.radius_bottom, where);
            }
        },
        primitive);
    return shape;
}

Json buildBody(TreeBuilder& builder, size_t index, const ProxyBody& body) {
    const std::string prefix = describeBody(index, body);
    auto field = [&prefix](const char* name) { return [&prefix, name] { return prefix + " " + name; }; };

    Json b;
    b["name"] = body.name;
    b["node"] = body.node;
    b["skin"] = body.skin;
    b["joint"] = body.joint;
    b["parent"] = body.parent < 0 ? Json(nullptr) : Json(body.parent);
    Json merged = Json::array();
    for (int node : body.merged_nodes)
        merged.push_back(node);
    b["mergedNodes"] = std::move(merged);
    b["frame"] = "joint";
    b["metresPerUnit"] = builder.number(body.metric.metres_per_unit, field("metresPerUnit"));
    Json stretch = Json::array();
    for (const auto& row : body.metric.stretch.rows) {
        Json r = Json::array();
        for (double v : row)
            r.push_back(builder.number(v, field("metricStretch")));
        stretch.push_back(std::move(r));
    }
    b["metricStretch"] = std::move(stretch);
    Json shapes = Json::array();
    for (size_t s = 0; s < body.shapes.size(); ++s)
        shapes.push_back(buildShape(builder, body.shapes[s], prefix + " shapes[" + std::to_string(s) + "]"));
    if (body.primitive) shapes.push_back(buildPrimitive(builder, *body.primitive, prefix + " shapes[0]"));
    b["shapes"] = std::move(shapes);

    const MassProperties& m = body.mass;
    Json mass;
    mass["volumeUnits3"] = builder.number(m.volume, field("mass.volumeUnits3"));
    mass["volumeM3"] = builder.number(m.volume_m3, field("mass.volumeM3"));
    mass["mass"] = builder.number(m.mass, field("mass.mass"));
    mass["centerOfMass"] = builder.vec3(m.center_of_mass, field("mass.centerOfMass"));
    Json inertia = Json::array();
    for (const auto& row : m.inertia.rows) {
        Json r = Json::array();
        for (double v : row)
            r.push_back(builder.number(v, field("mass.inertia")));
        inertia.push_back(std::move(r));
    }
    mass["inertia"] = std::move(inertia);
    mass["inertiaDiagonal"] = builder.vec3(m.principal_moments, field("mass.inertiaDiagonal"));
    const Quat& q = m.principal_orientation;
    Json orientation = Json::array();
    for (double v : {q.x, q.y, q.z, q.w})
        orientation.push_back(builder.number(v, field("mass.inertiaOrientation")));
    mass["inertiaOrientation"] = std::move(orientation);
    b["mass"] = std::move(mass);
    if (body.stabilized_mass) b["stabilizedMass"] = buildStabilizedMass(builder, *body.stabilized_mass, prefix);

    const BodyQuality& qu = body.quality;
    Json quality;
    quality["points"] = qu.points;
    quality["hullVolume"] = builder.number(qu.hull_volume, field("quality.hullVolume"));
    quality["fullHullVolume"] = builder.number(qu.full_hull_volume, field("quality.fullHullVolume"));
    quality["pointsOutside"] = qu.points_outside;
    quality["maxOutsideDistance"] = builder.number(qu.max_outside_distance, field("quality.maxOutsideDistance"));
    quality["hullVertices"] = qu.hull_vertices;
    quality["hullFaces"] = qu.hull_faces;
    if (body.primitive) {
        quality["shapeVolumeOverHull"] =
            builder.number(qu.hull_volume / qu.full_hull_volume, field("quality.shapeVolumeOverHull"));
        quality["shapeMaxGap"] = builder.number(qu.shape_gap, field("quality.shapeMaxGap"));
    }
    b["quality"] = std::move(quality);
    return b;
}

// Checks the cross-references only this stage sees whole: parents and disabled pairs must name bodies, pairs must
// be ordered (first < second, ascending) as ProxyDocument promises, setting names unique (a JSON object cannot
// hold a key twice).
Status checkReferences(const ProxyDocument& document) {
    const auto count = static_cast<int64_t>(document.bodies.size());
    for (size_t i = 0; i < document.bodies.size(); ++i) {
        const ProxyBody& body = document.bodies[i];
        if (body.parent < -1 || body.parent >= count)
            return makeError(ErrorKind::Processing, {}, describeBody(i, body),
                             "parent index " + std::to_string(body.parent) + " is not -1 or a body index below " +
                                 std::to_string(count),
                             "invalid-reference");
    }
    for (size_t i = 0; i < document.disabled_collisions.size(); ++i) {
        auto [a, b] = document.disabled_collisions[i];
        std::string where = "disabledCollisions[" + std::to_string(i) + "]";
        if (a < 0 || b >= count || a >= b)
            return makeError(ErrorKind::Processing, {}, where,
                             "pair [" + std::to_string(a) + ", " + std::to_string(b) +
                                 "] is not two body indices with first < second",
                             "invalid-reference");
        if (i > 0 && !(document.disabled_collisions[i - 1] < document.disabled_collisions[i]))
            return makeError(ErrorKind::Processing, {}, where, "pairs are not strictly ascending", "invalid-reference");
    }
    std::set<std::string> names;
    for (const auto& [name, value] : document.settings)
        if (!names.insert(name).second)
            return makeError(ErrorKind::Processing, {}, "settings '" + name + "'", "setting written twice",
                             "duplicate-setting");
    return Ok{};
}

Json buildTree(TreeBuilder& builder, const ProxyDocument& document) {
    Json root;
    root["$schema"] = kProxySchemaId;
    root["format"] = kProxyFormat;
    root["version"] = kProxyFormatVersion;
    root["generator"] = document.generator;
    root["source"] = Json{{"file", document.source_file}, {"sha256", document.source_sha256}};

    Json settings = Json::object();
    for (const auto& [name, value] : document.settings) {
        Json v;
        if (std::holds_alternative<std::nullptr_t>(value))
            v = nullptr;
        else if (const bool* b = std::get_if<bool>(&value))
            v = *b;
        else if (const int64_t* i = std::get_if<int64_t>(&value))
            v = *i;
        else if (const double* d = std::get_if<double>(&value))
            v = builder.number(*d, [&settingName = name] { return "settings '" + settingName + "'"; });
        else
            v = std::get<std::string>(value);
        // The names are unique (checked above), so append without ordered_json's linear key search, which made
        // 200,000 config globs quadratic.
        auto& entries = settings.get_ref<Json::object_t&>();
        static_cast<Json::object_t::Container&>(entries).emplace_back(name, std::move(v));
    }
    root["settings"] = std::move(settings);

    Json bodies = Json::array();
    for (size_t i = 0; i < document.bodies.size(); ++i)
        bodies.push_back(buildBody(builder, i, document.bodies[i]));
    root["bodies"] = std::move(bodies);

    Json disabled = Json::array();
    for (auto [a, b] : document.disabled_collisions)
        disabled.push_back(Json::array({a, b}));
    root["disabledCollisions"] = std::move(disabled);
    if (!document.joints.empty()) {
        Json joints = Json::array();
        for (size_t i = 0; i < document.joints.size(); ++i)
            joints.push_back(buildJoint(builder, i, document.joints[i]));
        root["joints"] = std::move(joints);
    }

    if (document.quality.present) {
        const CoverageQuality& c = document.quality.coverage;
        Json coverage;
        coverage["status"] = c.status;
        if (c.status == "measured") {
            coverage["covered"] = builder.number(c.covered, [] { return std::string("quality.coverage.covered"); });
            coverage["overlap"] = builder.number(c.overlap, [] { return std::string("quality.coverage.overlap"); });
            coverage["halfWidth95"] =
                builder.number(c.half_width, [] { return std::string("quality.coverage.halfWidth95"); });
            coverage["overlapHalfWidth95"] =
                builder.number(c.overlap_half_width, [] { return std::string("quality.coverage.overlapHalfWidth95"); });
            coverage["samples"] = c.samples;
            coverage["coveredSamples"] = c.covered_samples;
            coverage["overlapSamples"] = c.overlap_samples;
            coverage["seed"] = c.seed;
        } else if (c.status == "open-mesh") {
            coverage["boundaryEdges"] = c.boundary_edges;
            coverage["nonManifoldEdges"] = c.non_manifold_edges;
            coverage["inconsistentEdges"] = c.inconsistent_edges;
        } else if (!c.reason.empty()) {
            coverage["reason"] = c.reason;
        }
        root["quality"] = Json{{"coverage", std::move(coverage)}};
    }

    Json warnings = Json::array();
    for (const Warning& w : document.warnings)
        warnings.push_back(Json{{"code", w.code}, {"message", w.message}});
    root["warnings"] = std::move(warnings);
    return root;
}

// Shortest round-trip digits (std::to_chars is exact and shortest), laid out like nlohmann's number output; see the
// file comment. `value` is finite and not -0.0.
void appendDouble(std::string& out, double value) {
    char buffer[64];
    auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::scientific);
    std::string_view text(buffer, static_cast<size_t>(result.ptr - buffer));  // "-d.ddde+XX" or "de-XX"
    if (!text.empty() && text.front() == '-') {
        out += '-';
        text.remove_prefix(1);
    }
    const size_t e = text.find('e');
    // The significant digits without the point, and the exponent of the first one (no allocation: this runs for
    // every number of the document).
    char digit_buffer[32];
    size_t digit_count = 0;
    for (char c : text.substr(0, e))
        if (c != '.') digit_buffer[digit_count++] = c;
    const std::string_view digits(digit_buffer, digit_count);
    int exponent = 0;
    std::from_chars(text.data() + e + 1 + (text[e + 1] == '+' ? 1 : 0), text.data() + text.size(), exponent);
    const int k = static_cast<int>(digits.size());
    const int n = exponent + 1;  // position of the decimal point relative to the start of digits
    constexpr int kMinExp = -4, kMaxExp = 15;
    if (k <= n && n <= kMaxExp) {
        out += digits;
        out.append(static_cast<size_t>(n - k), '0');
        out += ".0";
    } else if (0 < n && n <= kMaxExp) {
        out.append(digits.substr(0, static_cast<size_t>(n)));
        out += '.';
        out.append(digits.substr(static_cast<size_t>(n)));
    } else if (kMinExp < n && n <= 0) {
        out += "0.";
        out.append(static_cast<size_t>(-n), '0');
        out += digits;
    } else {
        out += digits[0];
        if (k > 1) {
            out += '.';
            out.append(digits.substr(1));
        }
        char exp_text[16];
        std::snprintf(exp_text, sizeof exp_text, "e%c%02d", exponent < 0 ? '-' : '+', std::abs(exponent));
        out += exp_text;
    }
}

// A JSON string as nlohmann's dump writes it: printable ASCII without '"' or '\\' is copied between quotes; anything
// else (escapes, UTF-8, invalid bytes replaced by U+FFFD) goes through dump, so the bytes are the same either way.
void appendString(std::string& out, const std::string& text) {
    for (char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u >= 0x7F || c == '"' || c == '\\') {
            out += Json(text).dump(-1, ' ', false, Json::error_handler_t::replace);
            return;
        }
    }
    out += '"';
    out += text;
    out += '"';
}

void appendScalar(std::string& out, const Json& value) {
    if (value.is_number_float()) {
        appendDouble(out, value.get<double>());
    } else if (value.is_number_integer()) {  // signed or unsigned: the same digits as dump
        char buffer[32];
        const auto result = value.is_number_unsigned()
                                ? std::to_chars(buffer, buffer + sizeof buffer, value.get<uint64_t>())
                                : std::to_chars(buffer, buffer + sizeof buffer, value.get<int64_t>());
        out.append(buffer, result.ptr);
    } else if (value.is_string()) {
        appendString(out, value.get_ref<const std::string&>());
    } else {
        out += value.dump(-1, ' ', false, Json::error_handler_t::replace);
    }
}

void appendIndent(std::string& out, int indent) { out.append(static_cast<size_t>(indent), ' '); }

void appendValue(std::string& out, const Json& value, int indent) {
    if (value.is_object()) {
        if (value.empty()) {
            out += "{}";
            return;
        }
        out += "{\n";
        size_t i = 0;
        for (const auto& [key, child] : value.items()) {
            appendIndent(out, indent + 2);
            appendString(out, key);
            out += ": ";
            appendValue(out, child, indent + 2);
            out += ++i < value.size() ? ",\n" : "\n";
        }
        appendIndent(out, indent);
        out += '}';
    } else if (value.is_array()) {
        if (value.empty()) {
            out += "[]";
            return;
        }
        bool flat = true;
        for (const auto& child : value)
            flat = flat && !child.is_structured();
        if (flat) {
            out += '[';
            for (size_t i = 0; i < value.size(); ++i) {
                if (i) out += ", ";
                appendScalar(out, value[i]);
            }
            out += ']';
            return;
        }
        out += "[\n";
        for (size_t i = 0; i < value.size(); ++i) {
            appendIndent(out, indent + 2);
            appendValue(out, value[i], indent + 2);
            out += i + 1 < value.size() ? ",\n" : "\n";
        }
        appendIndent(out, indent);
        out += ']';
    } else {
        appendScalar(out, value);
    }
}

}  // namespace

Result<std::string> renderProxyJson(const ProxyDocument& document) {
    if (Status status = checkReferences(document); !status) return status.error();
    TreeBuilder builder;
    Json tree = buildTree(builder, document);
    if (builder.failed()) return builder.failure();
    std::string out;
    appendValue(out, tree, 0);
    out += '\n';
    return out;
}

}  // namespace proxycook
