// Reading a collision-proxy JSON back (for `validate`, `diff` and tests): strict about what it needs, naming the
// JSON pointer of the first problem.
#include <nlohmann/json.hpp>

#include "common/json_nesting.h"
#include "export/proxy.h"

namespace proxycook {

namespace {

using Json = nlohmann::ordered_json;  // keeps the order of "settings"

// Thrown inside this file only; parseProxyJson turns it into an Error.
struct ReadFailure {
    std::string pointer;
    std::string what;
};

// A version 1 file: readable JSON, but its masses are in joint-local units; refused with its own message.
struct OldVersion {};

[[noreturn]] void fail(const std::string& pointer, const std::string& what) { throw ReadFailure{pointer, what}; }

const Json& member(const Json& object, const std::string& pointer, const char* key) {
    if (!object.is_object()) fail(pointer, "expected an object");
    auto it = object.find(key);
    if (it == object.end()) fail(pointer + "/" + key, "missing");
    return *it;
}

double number(const Json& value, const std::string& pointer) {
    if (!value.is_number()) fail(pointer, "expected a number");
    return value.get<double>();
}

int64_t integer(const Json& value, const std::string& pointer) {
    if (!value.is_number_integer()) fail(pointer, "expected an integer");
    return value.get<int64_t>();
}

int index(const Json& value, const std::string& pointer) {
    const int64_t v = integer(value, pointer);
    if (v < 0 || v > INT32_MAX) fail(pointer, "expected an index >= 0");
    return static_cast<int>(v);
}

std::string text(const Json& value, const std::string& pointer) {
    if (!value.is_string()) fail(pointer, "expected a string");
    return value.get<std::string>();
}

const Json& array(const Json& value, const std::string& pointer, size_t exact = 0) {
    if (!value.is_array()) fail(pointer, "expected an array");
    if (exact > 0 && value.size() != exact) fail(pointer, "expected " + std::to_string(exact) + " elements");
    return value;
}

Vec3 vec3(const Json& value, const std::string& pointer) {
    array(value, pointer, 3);
    return {number(value[0], pointer + "/0"), number(value[1], pointer + "/1"), number(value[2], pointer + "/2")};
}

// A primitive shape object (buildPrimitive in proxy_json.cpp): sizes come back exactly (halving is exact).
Primitive readPrimitive(const Json& shape, const std::string& p) {
    const std::string type = text(member(shape, p, "type"), p + "/type");
    const Vec3 center = vec3(member(shape, p, "center"), p + "/center");
    const Json& r = array(member(shape, p, "rotation"), p + "/rotation", 4);
    const Quat q{number(r[0], p + "/rotation/0"), number(r[1], p + "/rotation/1"), number(r[2], p + "/rotation/2"),
                 number(r[3], p + "/rotation/3")};
    auto get = [&](const char* key) { return number(member(shape, p, key), p + "/" + key); };
    if (type == "sphere") return SphereShape{center, get("radius")};
    if (type == "box") return BoxShape{center, q, vec3(member(shape, p, "size"), p + "/size") * 0.5};
    if (type == "capsule") return CapsuleShape{center, q, 0.5 * get("height"), get("radius")};
    if (type == "tapered-capsule")
        return TaperedCapsuleShape{center, q, 0.5 * get("height"), get("radiusTop"), get("radiusBottom")};
    fail(p + "/type", "unknown shape type (known: convex, sphere, box, capsule, tapered-capsule)");
}

ConvexHull readShape(const Json& shape, const std::string& p) {
    if (text(member(shape, p, "type"), p + "/type") != "convex") fail(p + "/type", "only convex shapes are known");
    ConvexHull hull;
    const Json& vertices = array(member(shape, p, "vertices"), p + "/vertices");
    for (size_t i = 0; i < vertices.size(); ++i)
        hull.vertices.push_back(vec3(vertices[i], p + "/vertices/" + std::to_string(i)));
    const Json& faces = array(member(shape, p, "faces"), p + "/faces");
    for (size_t f = 0; f < faces.size(); ++f) {
        const std::string fp = p + "/faces/" + std::to_string(f);
        std::vector<int> face;
        for (size_t k = 0; k < array(faces[f], fp).size(); ++k) {
            const int v = index(faces[f][k], fp + "/" + std::to_string(k));
            if (static_cast<size_t>(v) >= hull.vertices.size()) fail(fp + "/" + std::to_string(k), "no such vertex");
            face.push_back(v);
        }
        if (face.size() < 3) fail(fp, "a face needs at least 3 vertices");
        hull.faces.push_back(std::move(face));
    }
    const Json& planes = array(member(shape, p, "planes"), p + "/planes");
    if (planes.size() != hull.faces.size()) fail(p + "/planes", "expected one plane per face");
    for (size_t i = 0; i < planes.size(); ++i) {
        const std::string pp = p + "/planes/" + std::to_string(i);
        array(planes[i], pp, 4);
        hull.planes.push_back(
            {{number(planes[i][0], pp + "/0"), number(planes[i][1], pp + "/1"), number(planes[i][2], pp + "/2")},
             number(planes[i][3], pp + "/3")});
    }
    return hull;
}

Quat quat(const Json& value, const std::string& pointer) {
    array(value, pointer, 4);
    return {number(value[0], pointer + "/0"), number(value[1], pointer + "/1"), number(value[2], pointer + "/2"),
            number(value[3], pointer + "/3")};
}

// "inertia" (3 rows), "inertiaDiagonal" and "inertiaOrientation" of a mass object at pointer p, into `mass`.
void readInertia(const Json& m, const std::string& p, MassProperties& mass) {
    const Json& inertia = array(member(m, p, "inertia"), p + "/inertia", 3);
    for (int r = 0; r < 3; ++r) {
        const Vec3 row = vec3(inertia[static_cast<size_t>(r)], p + "/inertia/" + std::to_string(r));
        for (int c = 0; c < 3; ++c)
            mass.inertia.rows[static_cast<size_t>(r)][static_cast<size_t>(c)] = row[c];
    }
    mass.principal_moments = vec3(member(m, p, "inertiaDiagonal"), p + "/inertiaDiagonal");
    mass.principal_orientation = quat(member(m, p, "inertiaOrientation"), p + "/inertiaOrientation");
}

MassProperties readMass(const Json& m, const std::string& p) {
    MassProperties mass;
    mass.volume = number(member(m, p, "volumeUnits3"), p + "/volumeUnits3");
    mass.volume_m3 = number(member(m, p, "volumeM3"), p + "/volumeM3");
    mass.mass = number(member(m, p, "mass"), p + "/mass");
    mass.center_of_mass = vec3(member(m, p, "centerOfMass"), p + "/centerOfMass");
    readInertia(m, p, mass);
    return mass;
}

// --bodies ragdoll: "stabilizedMass" (buildStabilizedMass in proxy_json.cpp) holds mass, inertia and its principal
// form; volume and centre are the exact mass's, as ProxyBody::stabilized_mass says.
MassProperties readStabilizedMass(const Json& m, const std::string& p, const MassProperties& exact) {
    MassProperties mass = exact;
    mass.mass = number(member(m, p, "mass"), p + "/mass");
    readInertia(m, p, mass);
    return mass;
}

// One "joints" entry (buildJoint in proxy_json.cpp). Body indices must name bodies; what they must satisfy
// beyond that (the parent is the child's parent, limits cover what was observed) is validate's.
ProxyJoint readJoint(const Json& j, const std::string& p, size_t body_count) {
    ProxyJoint joint;
    joint.name = text(member(j, p, "name"), p + "/name");
    joint.child = index(member(j, p, "child"), p + "/child");
    if (static_cast<size_t>(joint.child) >= body_count) fail(p + "/child", "no such body");
    joint.parent = index(member(j, p, "parent"), p + "/parent");
    if (static_cast<size_t>(joint.parent) >= body_count) fail(p + "/parent", "no such body");
    const Json& pivot = member(j, p, "pivot");
    joint.pivot_in_child = vec3(member(pivot, p + "/pivot", "child"), p + "/pivot/child");
    joint.pivot_in_parent = vec3(member(pivot, p + "/pivot", "parent"), p + "/pivot/parent");
    const Json& frame = member(j, p, "frame");
    joint.frame_in_child = quat(member(frame, p + "/frame", "child"), p + "/frame/child");
    joint.frame_in_parent = quat(member(frame, p + "/frame", "parent"), p + "/frame/parent");
    joint.source = text(member(j, p, "source"), p + "/source");
    const Json& limits = member(j, p, "limits");
    joint.swing = number(member(limits, p + "/limits", "swing"), p + "/limits/swing");
    const Json& twist = array(member(limits, p + "/limits", "twist"), p + "/limits/twist", 2);
    joint.twist_min = number(twist[0], p + "/limits/twist/0");
    joint.twist_max = number(twist[1], p + "/limits/twist/1");
    const Json& observed = member(j, p, "observed");
    const std::string op = p + "/observed";
    const int64_t animations = integer(member(observed, op, "animations"), op + "/animations");
    const int64_t samples = integer(member(observed, op, "samples"), op + "/samples");
    if (animations < 0 || animations > INT32_MAX) fail(op + "/animations", "expected a count >= 0");
    if (samples < 0 || samples > INT32_MAX) fail(op + "/samples", "expected a count >= 0");
    joint.animations = static_cast<int>(animations);
    joint.samples = static_cast<int>(samples);
    joint.observed_swing = number(member(observed, op, "swing"), op + "/swing");
    const Json& seen = array(member(observed, op, "twist"), op + "/twist", 2);
    joint.observed_twist_min = number(seen[0], op + "/twist/0");
    joint.observed_twist_max = number(seen[1], op + "/twist/1");
    // Per-axis swing: both ranges or neither, in limits and observed alike.
    const bool s1 = limits.contains("swing1"), s2 = limits.contains("swing2");
    if (s1 != s2) fail(p + "/limits", "swing1 and swing2 come together");
    if (s1) {
        joint.swing_axes = true;
        auto range = [&](const Json& parent, const std::string& at, const char* key, double& lo, double& hi) {
            const Json& a = array(member(parent, at, key), at + "/" + key, 2);
            lo = number(a[0], at + "/" + key + "/0");
            hi = number(a[1], at + "/" + key + "/1");
        };
        range(limits, p + "/limits", "swing1", joint.swing1_min, joint.swing1_max);
        range(limits, p + "/limits", "swing2", joint.swing2_min, joint.swing2_max);
        range(observed, op, "swing1", joint.observed_swing1_min, joint.observed_swing1_max);
        range(observed, op, "swing2", joint.observed_swing2_min, joint.observed_swing2_max);
    }
    return joint;
}

ProxyDocument readDocument(const Json& root) {
    if (!root.is_object()) fail("", "expected a JSON object");
    if (text(member(root, "", "format"), "/format") != kProxyFormat) {
        fail("/format", std::string("expected \"") + kProxyFormat + "\"");
    }
    const int64_t version = integer(member(root, "", "version"), "/version");
    if (version == 1) {
        throw OldVersion{};
    }
    if (version != kProxyFormatVersion) {
        fail("/version", "expected version " + std::to_string(kProxyFormatVersion));
    }
    ProxyDocument doc;
    doc.generator = text(member(root, "", "generator"), "/generator");
    const Json& source = member(root, "", "source");
    doc.source_file = text(member(source, "/source", "file"), "/source/file");
    doc.source_sha256 = text(member(source, "/source", "sha256"), "/source/sha256");
    const Json& settings = member(root, "", "settings");
    if (!settings.is_object()) fail("/settings", "expected an object");
    for (const auto& [key, value] : settings.items()) {
        if (value.is_null())
            doc.settings.emplace_back(key, nullptr);
        else if (value.is_boolean())
            doc.settings.emplace_back(key, value.get<bool>());
        else if (value.is_number_integer())
            doc.settings.emplace_back(key, value.get<int64_t>());
        else if (value.is_number())
            doc.settings.emplace_back(key, value.get<double>());
        else if (value.is_string())
            doc.settings.emplace_back(key, value.get<std::string>());
        else
            fail("/settings/" + key, "expected a scalar");
    }
    const Json& bodies = array(member(root, "", "bodies"), "/bodies");
    for (size_t i = 0; i < bodies.size(); ++i) {
        const std::string p = "/bodies/" + std::to_string(i);
        const Json& b = bodies[i];
        ProxyBody body;
        body.name = text(member(b, p, "name"), p + "/name");
        body.node = index(member(b, p, "node"), p + "/node");
        body.skin = index(member(b, p, "skin"), p + "/skin");
        body.joint = index(member(b, p, "joint"), p + "/joint");
        const Json& parent = member(b, p, "parent");
        body.parent = parent.is_null() ? -1 : index(parent, p + "/parent");
        if (body.parent >= static_cast<int>(bodies.size())) fail(p + "/parent", "no such body");
        const Json& merged = array(member(b, p, "mergedNodes"), p + "/mergedNodes");
        for (size_t k = 0; k < merged.size(); ++k) {
            body.merged_nodes.push_back(index(merged[k], p + "/mergedNodes/" + std::to_string(k)));
        }
        if (text(member(b, p, "frame"), p + "/frame") != "joint") fail(p + "/frame", "expected \"joint\"");
        body.metric.metres_per_unit = number(member(b, p, "metresPerUnit"), p + "/metresPerUnit");
        const Json& stretch = array(member(b, p, "metricStretch"), p + "/metricStretch", 3);
        for (int r = 0; r < 3; ++r) {
            const Vec3 row = vec3(stretch[static_cast<size_t>(r)], p + "/metricStretch/" + std::to_string(r));
            for (int c = 0; c < 3; ++c)
                body.metric.stretch.rows[static_cast<size_t>(r)][static_cast<size_t>(c)] = row[c];
        }
        const auto& st = body.metric.stretch.rows;
        body.metric.uniform = st[0][1] == 0 && st[0][2] == 0 && st[1][0] == 0 && st[1][2] == 0 && st[2][0] == 0 &&
                              st[2][1] == 0 && st[0][0] == body.metric.metres_per_unit &&
                              st[1][1] == body.metric.metres_per_unit && st[2][2] == body.metric.metres_per_unit;
        const Json& shapes = array(member(b, p, "shapes"), p + "/shapes");
        if (shapes.empty()) fail(p + "/shapes", "a body needs a shape");
        for (size_t s = 0; s < shapes.size(); ++s) {
            const std::string sp = p + "/shapes/" + std::to_string(s);
            if (shapes[s].is_object() && shapes[s].contains("type") && shapes[s]["type"] != "convex") {
                if (shapes.size() != 1) fail(sp, "a primitive is a body's only shape");
                body.primitive = readPrimitive(shapes[s], sp);
            } else {
                body.shapes.push_back(readShape(shapes[s], sp));
            }
        }
        body.mass = readMass(member(b, p, "mass"), p + "/mass");
        if (b.contains("stabilizedMass"))
            body.stabilized_mass = readStabilizedMass(member(b, p, "stabilizedMass"), p + "/stabilizedMass", body.mass);
        const Json& q = member(b, p, "quality");
        const std::string qp = p + "/quality";
        body.quality.points = integer(member(q, qp, "points"), qp + "/points");
        body.quality.hull_volume = number(member(q, qp, "hullVolume"), qp + "/hullVolume");
        body.quality.full_hull_volume = number(member(q, qp, "fullHullVolume"), qp + "/fullHullVolume");
        body.quality.points_outside = integer(member(q, qp, "pointsOutside"), qp + "/pointsOutside");
        body.quality.max_outside_distance = number(member(q, qp, "maxOutsideDistance"), qp + "/maxOutsideDistance");
        body.quality.hull_vertices = integer(member(q, qp, "hullVertices"), qp + "/hullVertices");
        body.quality.hull_faces = integer(member(q, qp, "hullFaces"), qp + "/hullFaces");
        if (body.primitive) body.quality.shape_gap = number(member(q, qp, "shapeMaxGap"), qp + "/shapeMaxGap");
        doc.bodies.push_back(std::move(body));
    }
    const Json& pairs = array(member(root, "", "disabledCollisions"), "/disabledCollisions");
    for (size_t i = 0; i < pairs.size(); ++i) {
        const std::string p = "/disabledCollisions/" + std::to_string(i);
        array(pairs[i], p, 2);
        const int a = index(pairs[i][0], p + "/0"), b = index(pairs[i][1], p + "/1");
        if (a >= static_cast<int>(doc.bodies.size()) || b >= static_cast<int>(doc.bodies.size())) {
            fail(p, "no such body");
        }
        doc.disabled_collisions.emplace_back(a, b);
    }
    if (root.contains("joints")) {
        const Json& joints = array(member(root, "", "joints"), "/joints");
        for (size_t i = 0; i < joints.size(); ++i)
            doc.joints.push_back(readJoint(joints[i], "/joints/" + std::to_string(i), doc.bodies.size()));
    }
    if (root.contains("quality")) {
        const Json& c = member(member(root, "", "quality"), "/quality", "coverage");
        const std::string cp = "/quality/coverage";
        CoverageQuality& q = doc.quality.coverage;
        doc.quality.present = true;
        q.status = text(member(c, cp, "status"), cp + "/status");
        if (q.status == "measured") {
            q.covered = number(member(c, cp, "covered"), cp + "/covered");
            q.overlap = number(member(c, cp, "overlap"), cp + "/overlap");
            q.half_width = number(member(c, cp, "halfWidth95"), cp + "/halfWidth95");
            if (c.contains("overlapHalfWidth95"))
                q.overlap_half_width = number(member(c, cp, "overlapHalfWidth95"), cp + "/overlapHalfWidth95");
            q.samples = integer(member(c, cp, "samples"), cp + "/samples");
            q.covered_samples = integer(member(c, cp, "coveredSamples"), cp + "/coveredSamples");
            q.overlap_samples = integer(member(c, cp, "overlapSamples"), cp + "/overlapSamples");
            q.seed = text(member(c, cp, "seed"), cp + "/seed");
        } else if (q.status == "open-mesh") {
            q.boundary_edges = integer(member(c, cp, "boundaryEdges"), cp + "/boundaryEdges");
            q.non_manifold_edges = integer(member(c, cp, "nonManifoldEdges"), cp + "/nonManifoldEdges");
            q.inconsistent_edges = integer(member(c, cp, "inconsistentEdges"), cp + "/inconsistentEdges");
        } else if (q.status == "not-measured" || q.status == "empty-interior") {
            if (c.contains("reason")) q.reason = text(member(c, cp, "reason"), cp + "/reason");
        } else {
            fail(cp + "/status", "expected \"measured\", \"open-mesh\", \"empty-interior\" or \"not-measured\"");
        }
    }
    const Json& warnings = array(member(root, "", "warnings"), "/warnings");
    for (size_t i = 0; i < warnings.size(); ++i) {
        const std::string p = "/warnings/" + std::to_string(i);
        doc.warnings.push_back({text(member(warnings[i], p, "code"), p + "/code"),
                                text(member(warnings[i], p, "message"), p + "/message")});
    }
    return doc;
}

}  // namespace

Result<ProxyDocument> parseProxyJson(const std::string& json_text, const std::string& file) {
    // A binary glTF given where a proxy file belongs: say what it is, not what its binary chunk looks like as text.
    if (json_text.size() >= 4 && json_text.compare(0, 4, "glTF") == 0)
        return makeError(ErrorKind::InvalidInput, file, "",
                         "a binary glTF (GLB), not a collision-proxy JSON file (inspect reads glTF physics)",
                         "not-a-proxy");
    if (Status nesting = checkJsonNesting(json_text, file, ""); !nesting) return nesting.error();
    Json root = Json::parse(json_text, nullptr, false);
    if (root.is_discarded()) return makeError(ErrorKind::InvalidInput, file, "", "not valid JSON", "not-json");
    try {
        return readDocument(root);
    } catch (const OldVersion&) {
        return makeError(ErrorKind::InvalidInput, file, "/version",
                         "version 1 collision-proxy file: its masses and inertias are in joint-local units, wrong for "
                         "any rig whose joints are scaled (e.g. Mixamo's 0.01); cook the source again for version " +
                             std::to_string(kProxyFormatVersion) + " (kg and kg·m² from each joint's metric frame)",
                         "old-proxy-version");
    } catch (const ReadFailure& failure) {
        return makeError(ErrorKind::InvalidInput, file, failure.pointer.empty() ? "/" : failure.pointer,
                         failure.what + " (not a collision-proxy file)", "not-a-proxy");
    }
}

}  // namespace proxycook
