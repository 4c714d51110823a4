// renderProxyJson: golden bytes, exact round trip, normalisation, failure cases, and the schema as an outside judge.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "export/proxy.h"
#include "support/test_env.h"

namespace proxycook {
namespace {

using nlohmann::json;

ConvexHull makeCube() {
    ConvexHull hull;
    for (int i = 0; i < 8; ++i)
        hull.vertices.push_back({i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5});
    // Counter-clockwise seen from outside: -x, +x, -y, +y, -z, +z.
    hull.faces = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    hull.planes = {{{-1, 0, 0}, -0.5}, {{1, 0, 0}, -0.5},  {{0, -1, 0}, -0.5},
                   {{0, 1, 0}, -0.5},  {{0, 0, -1}, -0.5}, {{0, 0, 1}, -0.5}};
    return hull;
}

ConvexHull makeTetrahedron() {
    ConvexHull hull;
    hull.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    hull.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    const double s = 1 / std::sqrt(3.0);
    hull.planes = {{{0, 0, -1}, 0}, {{0, -1, 0}, 0}, {{-1, 0, 0}, 0}, {{s, s, s}, -s}};
    return hull;
}

// Two bodies: a unit cube (root) and the unit corner tetrahedron (child), density 1000. The mass values are the
// closed forms: cube I = m/6; tetrahedron about its centre (1/4,1/4,1/4): Ixx = rho/80, Ixy = +rho/480, principal
// moments rho/80 - rho/480 (twice) and rho/80 + 2 rho/480 about (1,1,1). inertiaOrientation is just some unit
// quaternion with awkward digits: the writer copies it, it does not check it.
ProxyDocument makeProxyDocument() {
    ProxyDocument doc;
    doc.generator = "proxycook 0.1.0";
    doc.source_file = "two-bodies.glb";
    doc.source_sha256 = "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";
    doc.settings = {{"hull", std::string("full")}, {"maxVertices", int64_t{32}}, {"tolerance", 0.0},
                    {"density", 1000.0},           {"include", nullptr},         {"quiet", false}};

    ProxyBody root;
    root.name = "root";
    root.node = 1;
    root.skin = 0;
    root.joint = 0;
    root.parent = -1;
    root.shapes = {makeCube()};
    root.mass.volume = 1;
    root.mass.volume_m3 = 1;
    root.mass.mass = 1000;
    root.mass.center_of_mass = {0, 0, 0};
    const double ic = 1000.0 / 6;
    root.mass.inertia = Mat3{{{{ic, 0, 0}, {0, ic, 0}, {0, 0, ic}}}};
    root.mass.principal_moments = {ic, ic, ic};
    root.mass.principal_orientation = {0, 0, 0, 1};
    root.quality = {8, 1.0, 1.0, 0, 0.0, 8, 6};

    ProxyBody child;
    child.name = "child";
    child.node = 2;
    child.skin = 0;
    child.joint = 1;
    child.parent = 0;
    child.merged_nodes = {3, 4};
    child.shapes = {makeTetrahedron()};
    child.mass.volume = 1.0 / 6;
    child.mass.volume_m3 = 1.0 / 6;
    child.mass.mass = 1000.0 / 6;
    child.mass.center_of_mass = {0.25, 0.25, 0.25};
    const double a = 1000.0 / 80, b = 1000.0 / 480;
    child.mass.inertia = Mat3{{{{a, b, b}, {b, a, b}, {b, b, a}}}};
    child.mass.principal_moments = {a - b, a - b, a + 2 * b};
    child.mass.principal_orientation = {0.3647051710913511, -0.27984814233312133, 0.1159169153482025,
                                        0.8804762392171492};
    child.quality = {4, 1.0 / 6, 1.0 / 6, 1, 1e-9, 4, 4};

    doc.bodies = {root, child};
    doc.disabled_collisions = {{0, 1}};
    doc.warnings = {{"bone-merged", "joints 3 'toe' and 4 'toe_end' merged into body 1 'child'"}};
    return doc;
}

const char* const kGolden = R"({
  "$schema": "https://proxycook.dev/schemas/collision-proxy.schema.json",
  "format": "proxycook.collision-proxy",
  "version": 2,
  "generator": "proxycook 0.1.0",
  "source": {
    "file": "two-bodies.glb",
    "sha256": "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef"
  },
  "settings": {
    "hull": "full",
    "maxVertices": 32,
    "tolerance": 0.0,
    "density": 1000.0,
    "include": null,
    "quiet": false
  },
  "bodies": [
    {
      "name": "root",
      "node": 1,
      "skin": 0,
      "joint": 0,
      "parent": null,
      "mergedNodes": [],
      "frame": "joint",
      "metresPerUnit": 1.0,
      "metricStretch": [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0]
      ],
      "shapes": [
        {
          "type": "convex",
          "vertices": [
            [-0.5, -0.5, -0.5],
            [0.5, -0.5, -0.5],
            [-0.5, 0.5, -0.5],
            [0.5, 0.5, -0.5],
            [-0.5, -0.5, 0.5],
            [0.5, -0.5, 0.5],
            [-0.5, 0.5, 0.5],
            [0.5, 0.5, 0.5]
          ],
          "faces": [
            [0, 4, 6, 2],
            [1, 3, 7, 5],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 2, 3, 1],
            [4, 5, 7, 6]
          ],
          "planes": [
            [-1.0, 0.0, 0.0, -0.5],
            [1.0, 0.0, 0.0, -0.5],
            [0.0, -1.0, 0.0, -0.5],
            [0.0, 1.0, 0.0, -0.5],
            [0.0, 0.0, -1.0, -0.5],
            [0.0, 0.0, 1.0, -0.5]
          ]
        }
      ],
      "mass": {
        "volumeUnits3": 1.0,
        "volumeM3": 1.0,
        "mass": 1000.0,
        "centerOfMass": [0.0, 0.0, 0.0],
        "inertia": [
          [166.66666666666666, 0.0, 0.0],
          [0.0, 166.66666666666666, 0.0],
          [0.0, 0.0, 166.66666666666666]
        ],
        "inertiaDiagonal": [166.66666666666666, 166.66666666666666, 166.66666666666666],
        "inertiaOrientation": [0.0, 0.0, 0.0, 1.0]
      },
      "quality": {
        "points": 8,
        "hullVolume": 1.0,
        "fullHullVolume": 1.0,
        "pointsOutside": 0,
        "maxOutsideDistance": 0.0,
        "hullVertices": 8,
        "hullFaces": 6
      }
    },
    {
      "name": "child",
      "node": 2,
      "skin": 0,
      "joint": 1,
      "parent": 0,
      "mergedNodes": [3, 4],
      "frame": "joint",
      "metresPerUnit": 1.0,
      "metricStretch": [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0]
      ],
      "shapes": [
        {
          "type": "convex",
          "vertices": [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0]
          ],
          "faces": [
            [0, 2, 1],
            [0, 1, 3],
            [0, 3, 2],
            [1, 2, 3]
          ],
          "planes": [
            [0.0, 0.0, -1.0, 0.0],
            [0.0, -1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0, 0.0],
            [0.5773502691896258, 0.5773502691896258, 0.5773502691896258, -0.5773502691896258]
          ]
        }
      ],
      "mass": {
        "volumeUnits3": 0.16666666666666666,
        "volumeM3": 0.16666666666666666,
        "mass": 166.66666666666666,
        "centerOfMass": [0.25, 0.25, 0.25],
        "inertia": [
          [12.5, 2.0833333333333335, 2.0833333333333335],
          [2.0833333333333335, 12.5, 2.0833333333333335],
          [2.0833333333333335, 2.0833333333333335, 12.5]
        ],
        "inertiaDiagonal": [10.416666666666666, 10.416666666666666, 16.666666666666668],
        "inertiaOrientation": [0.3647051710913511, -0.27984814233312133, 0.1159169153482025, 0.8804762392171492]
      },
      "quality": {
        "points": 4,
        "hullVolume": 0.16666666666666666,
        "fullHullVolume": 0.16666666666666666,
        "pointsOutside": 1,
        "maxOutsideDistance": 1e-09,
        "hullVertices": 4,
        "hullFaces": 4
      }
    }
  ],
  "disabledCollisions": [
    [0, 1]
  ],
  "warnings": [
    {
      "code": "bone-merged",
      "message": "joints 3 'toe' and 4 'toe_end' merged into body 1 'child'"
    }
  ]
}
)";

std::string renderOrFail(const ProxyDocument& doc) {
    Result<std::string> text = renderProxyJson(doc);
    EXPECT_TRUE(text.ok()) << (text.ok() ? "" : text.error().message());
    return text.ok() ? text.value() : std::string();
}

// Doubles compared by bit pattern: "equal" must not hide a different rounding or a -0.0.
void expectSameDouble(const json& value, double expected, const std::string& what) {
    ASSERT_TRUE(value.is_number_float()) << what << " is " << value.dump();
    EXPECT_EQ(std::bit_cast<uint64_t>(value.get<double>()), std::bit_cast<uint64_t>(expected))
        << what << ": read back " << value.dump() << ", wrote " << expected;
}

void expectSameVec3(const json& value, Vec3 v, const std::string& what) {
    ASSERT_EQ(value.size(), 3u) << what;
    for (int i = 0; i < 3; ++i)
        expectSameDouble(value[i], v[i], what + "[" + std::to_string(i) + "]");
}

// Every value of the parsed output equals the document's, doubles bit for bit (with -0.0 written as +0.0).
void expectRoundTrip(const ProxyDocument& doc, const std::string& text) {
    json j = json::parse(text);
    auto plus_zero = [](double v) { return v == 0.0 ? 0.0 : v; };
    EXPECT_EQ(j["$schema"], kProxySchemaId);
    EXPECT_EQ(j["format"], kProxyFormat);
    EXPECT_EQ(j["version"], kProxyFormatVersion);
    EXPECT_EQ(j["generator"], doc.generator);
    EXPECT_EQ(j["source"]["file"], doc.source_file);
    EXPECT_EQ(j["source"]["sha256"], doc.source_sha256);
    ASSERT_EQ(j["settings"].size(), doc.settings.size());
    for (const auto& [name, value] : doc.settings) {
        const json& v = j["settings"][name];
        if (std::holds_alternative<std::nullptr_t>(value)) {
            EXPECT_TRUE(v.is_null()) << name;
        }
        if (auto* b = std::get_if<bool>(&value)) {
            EXPECT_EQ(v, *b) << name;
        }
        if (auto* i = std::get_if<int64_t>(&value)) {
            EXPECT_TRUE(v.is_number_integer()) << name;
            EXPECT_EQ(v.get<int64_t>(), *i) << name;
        }
        if (auto* d = std::get_if<double>(&value)) expectSameDouble(v, plus_zero(*d), name);
        if (auto* s = std::get_if<std::string>(&value)) {
            EXPECT_EQ(v, *s) << name;
        }
    }
    ASSERT_EQ(j["bodies"].size(), doc.bodies.size());
    for (size_t bi = 0; bi < doc.bodies.size(); ++bi) {
        const ProxyBody& body = doc.bodies[bi];
        const json& jb = j["bodies"][bi];
        const std::string at = "body " + std::to_string(bi);
        EXPECT_EQ(jb["name"], body.name);
        EXPECT_EQ(jb["node"], body.node);
        EXPECT_EQ(jb["skin"], body.skin);
        EXPECT_EQ(jb["joint"], body.joint);
        if (body.parent < 0) {
            EXPECT_TRUE(jb["parent"].is_null()) << at;
        } else {
            EXPECT_EQ(jb["parent"], body.parent) << at;
        }
        EXPECT_EQ(jb["mergedNodes"].get<std::vector<int>>(), body.merged_nodes) << at;
        EXPECT_EQ(jb["frame"], "joint");
        ASSERT_EQ(jb["shapes"].size(), body.shapes.size()) << at;
        for (size_t si = 0; si < body.shapes.size(); ++si) {
            const ConvexHull& hull = body.shapes[si];
            const json& js = jb["shapes"][si];
            EXPECT_EQ(js["type"], "convex");
            ASSERT_EQ(js["vertices"].size(), hull.vertices.size()) << at;
            for (size_t vi = 0; vi < hull.vertices.size(); ++vi) {
                Vec3 v = hull.vertices[vi];
                expectSameVec3(js["vertices"][vi], {plus_zero(v.x), plus_zero(v.y), plus_zero(v.z)},
                               at + " vertex " + std::to_string(vi));
            }
            EXPECT_EQ(js["faces"].get<std::vector<std::vector<int>>>(), hull.faces) << at;
            ASSERT_EQ(js["planes"].size(), hull.planes.size()) << at;
            for (size_t pi = 0; pi < hull.planes.size(); ++pi) {
                const Plane& p = hull.planes[pi];
                const json& jp = js["planes"][pi];
                ASSERT_EQ(jp.size(), 4u);
                const double expected[4] = {p.normal.x, p.normal.y, p.normal.z, p.d};
                for (int k = 0; k < 4; ++k)
                    expectSameDouble(jp[k], plus_zero(expected[k]), at + " plane");
            }
        }
        const MassProperties& m = body.mass;
        const json& jm = jb["mass"];
        expectSameDouble(jm["volumeUnits3"], m.volume, at + " volumeUnits3");
        expectSameDouble(jm["volumeM3"], m.volume_m3, at + " volumeM3");
        expectSameDouble(jb["metresPerUnit"], body.metric.metres_per_unit, at + " metresPerUnit");
        expectSameDouble(jm["mass"], m.mass, at + " mass");
        const Vec3 com = m.center_of_mass;
        expectSameVec3(jm["centerOfMass"], {plus_zero(com.x), plus_zero(com.y), plus_zero(com.z)}, at + " com");
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                expectSameDouble(jm["inertia"][r][c], plus_zero(m.inertia.rows[r][c]), at + " inertia");
        const Vec3 d = m.principal_moments;
        expectSameVec3(jm["inertiaDiagonal"], {plus_zero(d.x), plus_zero(d.y), plus_zero(d.z)}, at + " diagonal");
        const Quat& q = m.principal_orientation;
        const double quat[4] = {q.x, q.y, q.z, q.w};
        for (int k = 0; k < 4; ++k)
            expectSameDouble(jm["inertiaOrientation"][k], plus_zero(quat[k]), at + " quat");
        const json& jq = jb["quality"];
        EXPECT_EQ(jq["points"], body.quality.points);
        expectSameDouble(jq["hullVolume"], body.quality.hull_volume, at + " hullVolume");
        expectSameDouble(jq["fullHullVolume"], body.quality.full_hull_volume, at + " fullHullVolume");
        EXPECT_EQ(jq["pointsOutside"], body.quality.points_outside);
        expectSameDouble(jq["maxOutsideDistance"], plus_zero(body.quality.max_outside_distance), at + " outside");
        EXPECT_EQ(jq["hullVertices"], body.quality.hull_vertices);
        EXPECT_EQ(jq["hullFaces"], body.quality.hull_faces);
    }
    ASSERT_EQ(j["disabledCollisions"].size(), doc.disabled_collisions.size());
    for (size_t i = 0; i < doc.disabled_collisions.size(); ++i) {
        EXPECT_EQ(j["disabledCollisions"][i][0], doc.disabled_collisions[i].first);
        EXPECT_EQ(j["disabledCollisions"][i][1], doc.disabled_collisions[i].second);
    }
    ASSERT_EQ(j["warnings"].size(), doc.warnings.size());
    for (size_t i = 0; i < doc.warnings.size(); ++i) {
        EXPECT_EQ(j["warnings"][i]["code"], doc.warnings[i].code);
        EXPECT_EQ(j["warnings"][i]["message"], doc.warnings[i].message);
    }
}

TEST(ProxyJson, MatchesGoldenTextByteForByte) {
    const std::string text = renderOrFail(makeProxyDocument());
    EXPECT_EQ(text, kGolden) << "rendered:\n" << text;
}

TEST(ProxyJson, IsDeterministic) {
    const ProxyDocument doc = makeProxyDocument();
    EXPECT_EQ(renderOrFail(doc), renderOrFail(doc));
}

TEST(ProxyJson, RoundTripsEveryValueExactly) {
    const ProxyDocument doc = makeProxyDocument();
    expectRoundTrip(doc, renderOrFail(doc));
}

// A proxy file nested deeper than the JSON limit is refused before parsing (diff and validate recurse per level).
TEST(ProxyJson, DeepNestingIsRefusedBeforeParsing) {
    const std::string deep = "{\"extra\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
    Result<ProxyDocument> parsed = parseProxyJson(deep, "deep.json");
    ASSERT_FALSE(parsed.ok());
    EXPECT_EQ(parsed.error().kind, ErrorKind::InvalidInput);
    EXPECT_EQ(parsed.error().code, "json-nesting");
    EXPECT_EQ(parsed.error().file, "deep.json");
}

TEST(ProxyJson, ABinaryGltfIsNamedAsSuch) {
    // A GLB's bytes ("glTF", version 2, length, then a JSON chunk and a binary one full of brackets).
    std::string glb("glTF\x02\x00\x00\x00\x40\x00\x00\x00", 12);
    glb += std::string(64, '[');
    Result<ProxyDocument> parsed = parseProxyJson(glb, "hero.glb");
    ASSERT_FALSE(parsed.ok());
    EXPECT_EQ(parsed.error().code, "not-a-proxy");
    EXPECT_NE(parsed.error().message().find("hero.glb"), std::string::npos);
    EXPECT_NE(parsed.error().message().find("binary glTF"), std::string::npos) << parsed.error().message();
}

// The stage's own reader (parseProxyJson) gets back a document that renders to the same values. (Compared as
// values, not bytes: parseProxyJson currently reads "settings" into a sorted map, so their order is not kept.)
TEST(ProxyJson, ReaderAndWriterAgree) {
    const std::string text = renderOrFail(makeProxyDocument());
    Result<ProxyDocument> parsed = parseProxyJson(text, "two-bodies.json");
    ASSERT_TRUE(parsed.ok()) << parsed.error().message();
    EXPECT_EQ(json::parse(renderOrFail(*parsed)), json::parse(text));
}

// --bodies ragdoll: "joints" and "stabilizedMass" come back exactly (the same values render again), and a joint
// naming a body that does not exist is refused with the pointer to it.
TEST(ProxyJson, ReaderReadsRagdollJointsAndStabilizedMasses) {
    ProxyDocument doc = makeProxyDocument();
    ProxyJoint joint;
    joint.name = doc.bodies[1].name;
    joint.child = 1;
    joint.parent = 0;
    joint.pivot_in_child = {0, 0, 0};
    joint.pivot_in_parent = {0.1, -0.25, 1.0 / 3};
    joint.frame_in_child = {0.5, -0.5, 0.5, 0.5};
    joint.frame_in_parent = {0, 0.6, 0, 0.8};
    joint.source = "animation";
    joint.swing = 0.7;
    joint.twist_min = -0.3;
    joint.twist_max = 0.45;
    joint.animations = 2;
    joint.samples = 377;
    joint.observed_swing = 0.525;
    joint.observed_twist_min = -0.125;
    joint.observed_twist_max = 0.275;
    joint.swing_axes = true;  // per-axis swing limits (--swing-limits axes)
    joint.swing1_min = -0.2, joint.swing1_max = 0.375, joint.swing2_min = -0.0625, joint.swing2_max = 2.25;
    joint.observed_swing1_min = -0.03125, joint.observed_swing1_max = 0.2;
    joint.observed_swing2_min = 0, joint.observed_swing2_max = 2.0;
    doc.joints.push_back(joint);
    for (ProxyBody& body : doc.bodies) {
        MassProperties m = body.mass;
        m.mass *= 1.0 / 3;
        for (auto& row : m.inertia.rows)
            for (double& v : row)
                v *= 1.0 / 3;
        m.principal_moments = m.principal_moments * (1.0 / 3);
        body.stabilized_mass = m;
    }
    const std::string text = renderOrFail(doc);
    Result<ProxyDocument> parsed = parseProxyJson(text, "ragdoll.json");
    ASSERT_TRUE(parsed.ok()) << parsed.error().message();
    ASSERT_EQ(parsed->joints.size(), 1u);
    const ProxyJoint& back = parsed->joints[0];
    EXPECT_EQ(back.name, joint.name);
    EXPECT_EQ(back.child, 1);
    EXPECT_EQ(back.parent, 0);
    EXPECT_EQ(back.pivot_in_parent, joint.pivot_in_parent);
    EXPECT_EQ(back.frame_in_child, joint.frame_in_child);
    EXPECT_EQ(back.frame_in_parent, joint.frame_in_parent);
    EXPECT_EQ(back.source, "animation");
    EXPECT_EQ(back.swing, 0.7);
    EXPECT_EQ(back.twist_min, -0.3);
    EXPECT_EQ(back.twist_max, 0.45);
    EXPECT_EQ(back.animations, 2);
    EXPECT_EQ(back.samples, 377);
    EXPECT_EQ(back.observed_swing, 0.525);
    EXPECT_EQ(back.observed_twist_min, -0.125);
    EXPECT_EQ(back.observed_twist_max, 0.275);
    EXPECT_TRUE(back.swing_axes);
    EXPECT_EQ(back.swing1_min, -0.2);
    EXPECT_EQ(back.swing1_max, 0.375);
    EXPECT_EQ(back.swing2_min, -0.0625);
    EXPECT_EQ(back.swing2_max, 2.25);
    EXPECT_EQ(back.observed_swing1_min, -0.03125);
    EXPECT_EQ(back.observed_swing1_max, 0.2);
    EXPECT_EQ(back.observed_swing2_max, 2.0);
    for (size_t b = 0; b < doc.bodies.size(); ++b) {
        ASSERT_TRUE(parsed->bodies[b].stabilized_mass.has_value()) << b;
        EXPECT_EQ(parsed->bodies[b].stabilized_mass->mass, doc.bodies[b].stabilized_mass->mass) << b;
        EXPECT_EQ(parsed->bodies[b].stabilized_mass->inertia, doc.bodies[b].stabilized_mass->inertia) << b;
    }
    EXPECT_EQ(json::parse(renderOrFail(*parsed)), json::parse(text));

    json broken = json::parse(text);
    broken["joints"][0]["parent"] = 2;
    Result<ProxyDocument> refused = parseProxyJson(broken.dump(), "ragdoll.json");
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().code, "not-a-proxy");
    EXPECT_EQ(refused.error().where, "/joints/0/parent");
    broken = json::parse(text);
    broken["joints"][0]["limits"].erase("twist");
    refused = parseProxyJson(broken.dump(), "ragdoll.json");
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().where, "/joints/0/limits/twist");
    // swing1 and swing2 come together; without both (and the observed ones) the joint reads back as a cone.
    broken = json::parse(text);
    broken["joints"][0]["limits"].erase("swing2");
    refused = parseProxyJson(broken.dump(), "ragdoll.json");
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().where, "/joints/0/limits");
    json cone = json::parse(text);
    for (const char* key : {"swing1", "swing2"}) {
        cone["joints"][0]["limits"].erase(key);
        cone["joints"][0]["observed"].erase(key);
    }
    Result<ProxyDocument> as_cone = parseProxyJson(cone.dump(), "ragdoll.json");
    ASSERT_TRUE(as_cone.ok()) << as_cone.error().message();
    EXPECT_FALSE(as_cone->joints[0].swing_axes);
    EXPECT_EQ(json::parse(renderOrFail(*as_cone)), cone);
}

// A version 1 file (masses in joint-local units) is refused with its own code and a message saying to cook again,
// not read as if its numbers were kilograms; the metric frame of a scaled body survives a round trip.
TEST(ProxyJson, VersionOneIsRefusedAndMetricFrameRoundTrips) {
    json old = json::parse(renderOrFail(makeProxyDocument()));
    old["version"] = 1;
    Result<ProxyDocument> refused = parseProxyJson(old.dump(), "old.json");
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().code, "old-proxy-version");
    EXPECT_EQ(refused.error().where, "/version");
    EXPECT_NE(refused.error().what.find("cook the source again"), std::string::npos) << refused.error().what;

    ProxyDocument doc = makeProxyDocument();
    doc.bodies[1].metric.metres_per_unit = 0.01;
    doc.bodies[1].metric.stretch = Mat3{{{{0.01, 0, 0}, {0, 0.01, 0}, {0, 0, 0.01}}}};
    Result<ProxyDocument> parsed = parseProxyJson(renderOrFail(doc), "scaled.json");
    ASSERT_TRUE(parsed.ok()) << parsed.error().message();
    EXPECT_EQ(parsed->bodies[1].metric.metres_per_unit, 0.01);
    EXPECT_EQ(parsed->bodies[1].metric.stretch, doc.bodies[1].metric.stretch);
    EXPECT_TRUE(parsed->bodies[1].metric.uniform);
    EXPECT_EQ(parsed->bodies[1].mass.volume_m3, 1.0 / 6);
}

TEST(ProxyJson, KeysAppearInContractOrder) {
    const std::string text = renderOrFail(makeProxyDocument());
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
    auto keys = [](const nlohmann::ordered_json& object) {
        std::vector<std::string> out;
        for (const auto& item : object.items())
            out.push_back(item.key());
        return out;
    };
    using Keys = std::vector<std::string>;
    EXPECT_EQ(keys(j), (Keys{"$schema", "format", "version", "generator", "source", "settings", "bodies",
                             "disabledCollisions", "warnings"}));
    EXPECT_EQ(keys(j["source"]), (Keys{"file", "sha256"}));
    EXPECT_EQ(keys(j["settings"]), (Keys{"hull", "maxVertices", "tolerance", "density", "include", "quiet"}));
    const auto& body = j["bodies"][1];
    EXPECT_EQ(keys(body), (Keys{"name", "node", "skin", "joint", "parent", "mergedNodes", "frame", "metresPerUnit",
                                "metricStretch", "shapes", "mass", "quality"}));
    EXPECT_EQ(keys(body["shapes"][0]), (Keys{"type", "vertices", "faces", "planes"}));
    EXPECT_EQ(keys(body["mass"]), (Keys{"volumeUnits3", "volumeM3", "mass", "centerOfMass", "inertia",
                                        "inertiaDiagonal", "inertiaOrientation"}));
    EXPECT_EQ(keys(body["quality"]), (Keys{"points", "hullVolume", "fullHullVolume", "pointsOutside",
                                           "maxOutsideDistance", "hullVertices", "hullFaces"}));
    EXPECT_EQ(keys(j["warnings"][0]), (Keys{"code", "message"}));
}

TEST(ProxyJson, NegativeZeroIsWrittenAsPositiveZero) {
    ProxyDocument doc = makeProxyDocument();
    doc.bodies[0].shapes[0].planes[1].normal.y = -0.0;
    doc.bodies[0].mass.center_of_mass = {-0.0, -0.0, -0.0};
    doc.bodies[1].mass.inertia.rows[0][1] = -0.0;
    doc.settings.push_back({"offset", -0.0});
    const std::string text = renderOrFail(doc);
    EXPECT_EQ(text.find("-0.0,"), std::string::npos);
    EXPECT_EQ(text.find("-0.0]"), std::string::npos);
    EXPECT_EQ(text.find("-0.0\n"), std::string::npos);
    EXPECT_NE(text.find("\"centerOfMass\": [0.0, 0.0, 0.0]"), std::string::npos);
    EXPECT_NE(text.find("\"offset\": 0.0\n"), std::string::npos);
    // Same bytes as the document with +0.0 there: the sign of a zero never changes the output.
    ProxyDocument plus = makeProxyDocument();
    plus.bodies[1].mass.inertia.rows[0][1] = 0.0;
    plus.settings.push_back({"offset", 0.0});
    EXPECT_EQ(text, renderOrFail(plus));
    expectRoundTrip(doc, text);
}

// Shortest round trip on awkward doubles: extremes, subnormals, values where Grisu2 needs a 17th digit (nlohmann's
// own dump writes 275.37771434183003; the shortest is 275.37771434183), integral doubles keep ".0".
TEST(ProxyJson, NumbersAreShortestRoundTrip) {
    struct Case {
        double value;
        const char* text;
    };
    const Case cases[] = {
        {0.1, "0.1"},
        {1.0, "1.0"},
        {-2.0, "-2.0"},
        {1e-300, "1e-300"},
        {1.7976931348623157e308, "1.7976931348623157e+308"},
        {-1.7976931348623157e308, "-1.7976931348623157e+308"},
        {5e-324, "5e-324"},
        {2.2250738585072014e-308, "2.2250738585072014e-308"},
        {0.30000000000000004, "0.30000000000000004"},
        {2.5e-05, "2.5e-05"},
        {0.00025, "0.00025"},
        {1e14, "100000000000000.0"},
        {1e15, "1e+15"},
        {123456789012345.6, "123456789012345.6"},
        {1.2345678901234567e16, "1.2345678901234568e+16"},
        {275.37771434183, "275.37771434183"},
        {-1.706777165336792e-07, "-1.706777165336792e-07"},
    };
    for (const Case& c : cases) {
        ProxyDocument doc;
        doc.generator = "proxycook 0.1.0";
        doc.settings = {{"x", c.value}};
        const std::string text = renderOrFail(doc);
        EXPECT_NE(text.find(std::string("\"x\": ") + c.text + "\n"), std::string::npos) << c.text << " not in\n"
                                                                                        << text;
        json j = json::parse(text);
        expectSameDouble(j["settings"]["x"], c.value, c.text);
    }
}

// Random bit patterns over the whole double range plus random values of everyday magnitude: each is read back bit
// for bit and uses no more significant digits than std::to_chars' shortest form.
TEST(ProxyJson, RandomDoublesRoundTripBitExactInShortestForm) {
    std::mt19937 rng(0x1ee7c0de);
    std::uniform_int_distribution<uint64_t> bits;
    std::uniform_real_distribution<double> everyday(-100.0, 100.0);
    ProxyDocument doc;
    doc.generator = "proxycook 0.1.0";
    std::vector<double> values;
    while (values.size() < 10000) {
        double v = values.size() % 2 ? everyday(rng) : std::bit_cast<double>(bits(rng));
        if (!std::isfinite(v) || v == 0.0) continue;
        values.push_back(v);
        doc.settings.push_back({"v" + std::to_string(values.size() - 1), v});
    }
    const std::string text = renderOrFail(doc);
    json j = json::parse(text);
    auto significant_digits = [](std::string s) {
        s = s.substr(0, s.find_first_of("eE"));
        std::string digits;
        for (char ch : s)
            if (ch >= '0' && ch <= '9' && !(digits.empty() && ch == '0')) digits += ch;
        while (!digits.empty() && digits.back() == '0')
            digits.pop_back();
        return digits.size();
    };
    size_t line_start = text.find("\"v0\"");
    for (size_t i = 0; i < values.size(); ++i) {
        expectSameDouble(j["settings"]["v" + std::to_string(i)], values[i], "v" + std::to_string(i));
        const size_t colon = text.find(": ", line_start) + 2;
        const size_t end = text.find_first_of(",\n", colon);
        const std::string written = text.substr(colon, end - colon);
        char buffer[64];
        auto r = std::to_chars(buffer, buffer + sizeof buffer, values[i], std::chars_format::scientific);
        ASSERT_EQ(significant_digits(written), significant_digits(std::string(buffer, r.ptr)))
            << written << " vs " << std::string(buffer, r.ptr);
        line_start = end + 1;
    }
}

TEST(ProxyJson, NonFiniteNumberFailsNamingBodyAndField) {
    ProxyDocument doc = makeProxyDocument();
    doc.bodies[1].name = "spine";
    doc.bodies[1].mass.inertia.rows[2][1] = std::numeric_limits<double>::quiet_NaN();
    Result<std::string> text = renderProxyJson(doc);
    ASSERT_FALSE(text.ok());
    EXPECT_EQ(text.error().kind, ErrorKind::Processing);
    EXPECT_EQ(text.error().code, "non-finite");
    EXPECT_EQ(text.error().where, "body 1 'spine' mass.inertia");
    EXPECT_NE(text.error().what.find("NaN"), std::string::npos) << text.error().what;

    ProxyDocument vertex = makeProxyDocument();
    vertex.bodies[0].shapes[0].vertices[5].z = -std::numeric_limits<double>::infinity();
    vertex.bodies[1].mass.volume = std::numeric_limits<double>::infinity();  // later in the document
    text = renderProxyJson(vertex);
    ASSERT_FALSE(text.ok());
    EXPECT_EQ(text.error().where, "body 0 'root' shapes[0].vertices[5]");
    EXPECT_NE(text.error().what.find("-Inf"), std::string::npos) << text.error().what;

    ProxyDocument quality = makeProxyDocument();
    quality.bodies[1].quality.max_outside_distance = std::numeric_limits<double>::quiet_NaN();
    text = renderProxyJson(quality);
    ASSERT_FALSE(text.ok());
    EXPECT_EQ(text.error().where, "body 1 'child' quality.maxOutsideDistance");

    ProxyDocument setting = makeProxyDocument();
    setting.settings.push_back({"totalMass", std::numeric_limits<double>::infinity()});
    text = renderProxyJson(setting);
    ASSERT_FALSE(text.ok());
    EXPECT_EQ(text.error().code, "non-finite");
    EXPECT_EQ(text.error().where, "settings 'totalMass'");
}

TEST(ProxyJson, BadReferencesFail) {
    ProxyDocument doc = makeProxyDocument();
    doc.bodies[1].parent = 2;
    Result<std::string> text = renderProxyJson(doc);
    ASSERT_FALSE(text.ok());
    EXPECT_EQ(text.error().code, "invalid-reference");
    EXPECT_EQ(text.error().where, "body 1 'child'");

    for (auto pair : {std::pair{1, 0}, std::pair{0, 2}, std::pair{-1, 1}, std::pair{1, 1}}) {
        ProxyDocument d = makeProxyDocument();
        d.disabled_collisions = {pair};
        text = renderProxyJson(d);
        ASSERT_FALSE(text.ok()) << pair.first << "," << pair.second;
        EXPECT_EQ(text.error().code, "invalid-reference");
        EXPECT_EQ(text.error().where, "disabledCollisions[0]");
    }

    ProxyDocument duplicate = makeProxyDocument();
    duplicate.settings.push_back({"hull", std::string("planes")});
    text = renderProxyJson(duplicate);
    ASSERT_FALSE(text.ok());
    EXPECT_EQ(text.error().code, "duplicate-setting");
}

TEST(ProxyJson, StringsAreEscapedAndInvalidUtf8IsReplaced) {
    ProxyDocument doc = makeProxyDocument();
    doc.bodies[0].name =
        "h\xC3\xBC"
        "fte \"L\"\t\x01";                               // UTF-8 ü, quotes, tab, a control character
    doc.bodies[1].name = std::string("bad\xFF\xC3", 5);  // invalid byte and a truncated sequence
    Result<std::string> text = renderProxyJson(doc);
    ASSERT_TRUE(text.ok()) << text.error().message();
    EXPECT_NE(text->find(R"("name": "h)"
                         "\xC3\xBC"
                         R"(fte \"L\"\t\u0001",)"),
              std::string::npos)
        << *text;
    json j = json::parse(*text);  // valid UTF-8 throughout, or this throws
    EXPECT_EQ(j["bodies"][0]["name"], doc.bodies[0].name);
    EXPECT_EQ(j["bodies"][1]["name"], "bad\xEF\xBF\xBD\xEF\xBF\xBD");  // each bad sequence -> U+FFFD
}

TEST(ProxyJson, EmptyDocumentIsCompact) {
    ProxyDocument doc;
    doc.generator = "proxycook 0.1.0";
    EXPECT_EQ(renderOrFail(doc), R"({
  "$schema": "https://proxycook.dev/schemas/collision-proxy.schema.json",
  "format": "proxycook.collision-proxy",
  "version": 2,
  "generator": "proxycook 0.1.0",
  "source": {
    "file": "",
    "sha256": ""
  },
  "settings": {},
  "bodies": [],
  "disabledCollisions": [],
  "warnings": []
}
)");
}

// --- outside judges: ajv on the schema, the Khronos validator on a corpus file -------------------------------

bool haveNode() { return test::runProcess({"node", "--version"}).exit_code == 0; }

#define REQUIRE_NODE_JUDGES()                                                                          \
    do {                                                                                               \
        if (test::nodeModulesDir().empty() || !haveNode())                                             \
            GTEST_SKIP() << "node or node_modules missing (run tools/setup); skipping validator test"; \
    } while (0)

test::ProcessResult validateJson(const std::string& text, const std::string& label) {
    const auto dir = test::makeTempDir(label);
    test::writeFile(dir / "proxy.json", text);
    return test::runProcess({"node", (test::sourceDir() / "tools" / "validate-json.mjs").string(),
                             (test::sourceDir() / "schemas" / "collision-proxy.schema.json").string(),
                             (dir / "proxy.json").string()});
}

TEST(ProxySchema, AcceptsRenderedDocument) {
    REQUIRE_NODE_JUDGES();
    auto result = validateJson(renderOrFail(makeProxyDocument()), "schema-valid");
    EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
}

TEST(ProxySchema, RejectsBrokenDocuments) {
    REQUIRE_NODE_JUDGES();
    const json good = json::parse(renderOrFail(makeProxyDocument()));
    struct Case {
        const char* label;
        std::function<void(json&)> breakIt;
        const char* expected_in_output;  // the instancePath or keyword the validator must name
    };
    const std::vector<Case> cases = {
        {"missing-mass", [](json& j) { j["bodies"][1].erase("mass"); },
         "/bodies/1: must have required property 'mass'"},
        {"extra-key", [](json& j) { j["bodies"][0]["colour"] = "red"; },
         "/bodies/0: must NOT have additional properties"},
        {"extra-top-key", [](json& j) { j["extra"] = 1; }, "/: must NOT have additional properties"},
        {"short-vertex", [](json& j) { j["bodies"][0]["shapes"][0]["vertices"][2].erase(2); },
         "/bodies/0/shapes/0/vertices/2"},
        {"two-index-face",
         [](json& j) {
             j["bodies"][0]["shapes"][0]["faces"][0] = {0, 1};
         },
         "/bodies/0/shapes/0/faces/0"},
        {"zero-volume", [](json& j) { j["bodies"][1]["mass"]["volumeM3"] = 0.0; }, "/bodies/1/mass/volumeM3"},
        {"old-volume-key", [](json& j) { j["bodies"][1]["mass"]["volume"] = 1.0; },
         "/bodies/1/mass: must NOT have additional properties"},
        {"no-metric-scale", [](json& j) { j["bodies"][0].erase("metresPerUnit"); },
         "/bodies/0: must have required property 'metresPerUnit'"},
        {"bad-sha", [](json& j) { j["source"]["sha256"] = "ABC"; }, "/source/sha256"},
        {"version-1", [](json& j) { j["version"] = 1; }, "/version"},
        {"negative-parent", [](json& j) { j["bodies"][1]["parent"] = -1; }, "/bodies/1/parent"},
        {"object-setting", [](json& j) { j["settings"]["nested"] = json::object(); }, "/settings/nested"},
        {"warning-code", [](json& j) { j["warnings"][0]["code"] = "Bone Merged"; }, "/warnings/0/code"},
        {"inertia-rows", [](json& j) { j["bodies"][0]["mass"]["inertia"].erase(2); }, "/bodies/0/mass/inertia"},
        {"quaternion-3", [](json& j) { j["bodies"][0]["mass"]["inertiaOrientation"].erase(3); },
         "/bodies/0/mass/inertiaOrientation"},
    };
    // The two the task names, each on its own: exit 1 and the error named.
    for (size_t i = 0; i < 2; ++i) {
        json broken = good;
        cases[i].breakIt(broken);
        auto result = validateJson(broken.dump(2), std::string("schema-") + cases[i].label);
        EXPECT_EQ(result.exit_code, 1) << cases[i].label << "\n" << result.out << result.err;
        EXPECT_NE(result.out.find(cases[i].expected_in_output), std::string::npos) << cases[i].label << "\n"
                                                                                   << result.out;
    }
    // All of them in one node run (node start-up dominates): every file is rejected at the expected place, and a
    // new setting with a scalar value stays valid (settings are open to new option names).
    const auto dir = test::makeTempDir("schema-batch");
    std::vector<std::string> argv{"node", (test::sourceDir() / "tools" / "validate-json.mjs").string(),
                                  (test::sourceDir() / "schemas" / "collision-proxy.schema.json").string()};
    for (const Case& c : cases) {
        json broken = good;
        c.breakIt(broken);
        const std::string path = (dir / (std::string(c.label) + ".json")).string();
        test::writeFile(path, broken.dump(2));
        argv.push_back(path);
    }
    json extended = good;
    extended["settings"]["newOption"] = 3;
    const std::string extended_path = (dir / "new-setting.json").string();
    test::writeFile(extended_path, extended.dump(2));
    argv.push_back(extended_path);
    auto result = test::runProcess(argv);
    EXPECT_EQ(result.exit_code, 1) << result.out << result.err;
    for (const Case& c : cases) {
        const std::string path = (dir / (std::string(c.label) + ".json")).string();
        EXPECT_NE(result.out.find(path + ": " + c.expected_in_output), std::string::npos) << c.label << "\n"
                                                                                          << result.out;
        EXPECT_EQ(result.out.find(path + ": valid"), std::string::npos) << c.label;
    }
    EXPECT_NE(result.out.find(extended_path + ": valid\n"), std::string::npos) << result.out;
}

TEST(ProxySchema, ValidatorReportsUsageAndIoErrorsAsExitTwo) {
    REQUIRE_NODE_JUDGES();
    const std::string script = (test::sourceDir() / "tools" / "validate-json.mjs").string();
    EXPECT_EQ(test::runProcess({"node", script}).exit_code, 2);
    const auto dir = test::makeTempDir("schema-io");
    test::writeFile(dir / "bad.json", "{ not json");
    const std::string schema = (test::sourceDir() / "schemas" / "collision-proxy.schema.json").string();
    EXPECT_EQ(test::runProcess({"node", script, schema, (dir / "bad.json").string()}).exit_code, 2);
    EXPECT_EQ(test::runProcess({"node", script, schema, (dir / "missing.json").string()}).exit_code, 2);
}

TEST(GltfValidator, CorpusBoxHasNoErrors) {
    PROXYCOOK_REQUIRE_CORPUS();
    REQUIRE_NODE_JUDGES();
    const auto box = test::corpusDir() / "Box" / "glTF" / "Box.gltf";
    if (!std::filesystem::exists(box)) GTEST_SKIP() << box << " not in the corpus";
    auto result =
        test::runProcess({"node", (test::sourceDir() / "tools" / "validate-gltf.mjs").string(), box.string()});
    ASSERT_EQ(result.exit_code, 0) << result.out << result.err;
    json report = json::parse(result.out);
    EXPECT_EQ(report["numErrors"], 0);
    EXPECT_TRUE(report["errors"].empty());
}

TEST(GltfValidator, BrokenFileReportsErrors) {
    REQUIRE_NODE_JUDGES();
    // An accessor that points past its buffer view and a buffer whose file does not exist: errors, exit 1.
    const auto dir = test::makeTempDir("gltf-broken");
    test::writeFile(dir / "broken.gltf", R"({
  "asset": {"version": "2.0"},
  "buffers": [{"uri": "missing.bin", "byteLength": 36}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 30, "type": "VEC3"}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}]
})");
    auto result = test::runProcess(
        {"node", (test::sourceDir() / "tools" / "validate-gltf.mjs").string(), (dir / "broken.gltf").string()});
    ASSERT_EQ(result.exit_code, 1) << result.out << result.err;
    json report = json::parse(result.out);
    EXPECT_GT(report["numErrors"].get<int>(), 0);
    ASSERT_FALSE(report["errors"].empty());
    EXPECT_TRUE(report["errors"][0].contains("pointer"));
}

}  // namespace
}  // namespace proxycook
