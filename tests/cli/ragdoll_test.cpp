// --bodies ragdoll end to end (issue 15): joints in the proxy JSON (schema-valid, one per parent/child pair, limits
// covering what the animations showed), config overrides, stabilised masses beside the exact ones, cook(cook(x)) ==
// cook(x) for the glTF, and a real engine (Jolt in WebAssembly, tools/jolt-ragdoll.mjs) dropping every corpus
// character loaded from the .glb alone.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/cli_test_helpers.h"
#include "common/geometry.h"
#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::vector<fs::path> ragdollCharacters() {
    std::vector<fs::path> inputs;
    if (corpusDir().empty()) return inputs;
    for (const char* f : {"CesiumMan/glTF-Binary/CesiumMan.glb", "RiggedFigure/glTF-Binary/RiggedFigure.glb",
                          "Fox/glTF-Binary/Fox.glb", "Xbot/Xbot.glb"})
        if (fs::exists(corpusDir() / f)) inputs.push_back(corpusDir() / f);
    return inputs;
}

TEST(Ragdoll, ProxyJointsOnePerParentChildPairWithinSchemaAndLimits) {
    const std::vector<fs::path> inputs = ragdollCharacters();
    if (inputs.empty()) GTEST_SKIP() << "no corpus";
    const fs::path dir = makeTempDir("ragdoll-json");
    for (const fs::path& input : inputs) {
        const fs::path out = dir / (input.stem().string() + ".json");
        ProcessResult cook = runProxycook({"cook", input.string(), "-o", out.string(), "--bodies", "ragdoll", "-q"});
        ASSERT_EQ(cook.exit_code, 0) << input << cook.err;
        const Json doc = Json::parse(readFile(out));
        if (haveNodeTools()) {
            ProcessResult v =
                runProcess({"node", (sourceDir() / "tools/validate-json.mjs").string(),
                            (sourceDir() / "schemas/collision-proxy.schema.json").string(), out.string()});
            EXPECT_EQ(v.exit_code, 0) << input << v.out << v.err;
        }
        const Json& bodies = doc["bodies"];
        size_t with_parent = 0;
        for (const Json& b : bodies)
            with_parent += b["parent"].is_null() ? 0 : 1;
        ASSERT_EQ(doc["joints"].size(), with_parent) << input;
        double total_exact = 0, total_stabilized = 0;
        for (const Json& b : bodies) {
            total_exact += b["mass"]["mass"].get<double>();
            ASSERT_TRUE(b.contains("stabilizedMass")) << input;
            total_stabilized += b["stabilizedMass"]["mass"].get<double>();
        }
        // Stabilisation keeps every chain's (here: the whole character's) total mass.
        EXPECT_NEAR(total_stabilized, total_exact, 1e-9 * total_exact) << input;
        for (size_t i = 0; i < doc["joints"].size(); ++i) {
            const Json& j = doc["joints"][i];
            const int child = j["child"], parent = j["parent"];
            EXPECT_EQ(bodies[static_cast<size_t>(child)]["parent"], parent) << input << " joint " << i;
            // The ratio rule: every parent/child mass ratio within [0.8, 1.2] after stabilisation.
            const double ratio = bodies[static_cast<size_t>(child)]["stabilizedMass"]["mass"].get<double>() /
                                 bodies[static_cast<size_t>(parent)]["stabilizedMass"]["mass"].get<double>();
            EXPECT_GE(ratio, 0.8 - 1e-12) << input << " joint " << i;
            EXPECT_LE(ratio, 1.2 + 1e-12) << input << " joint " << i;
            // Limits hold what was observed, plus the 10 degree margin where the range is not clamped.
            const double margin = 10 * M_PI / 180;
            const double swing = j["limits"]["swing"], tmin = j["limits"]["twist"][0], tmax = j["limits"]["twist"][1];
            EXPECT_LT(tmin, tmax);
            if (j["source"] == "animation") {
                EXPECT_GE(swing + 1e-12, std::min(M_PI, j["observed"]["swing"].get<double>() + margin)) << input;
                EXPECT_LE(tmin - 1e-12, std::max(-M_PI, j["observed"]["twist"][0].get<double>() - margin)) << input;
                EXPECT_GE(tmax + 1e-12, std::min(M_PI, j["observed"]["twist"][1].get<double>() + margin)) << input;
                EXPECT_GT(j["observed"]["samples"].get<int>(), 0);
            }
            // Per-axis swing (the default --swing-limits axes): both ranges, covering what was observed plus the
            // margin, the bind pose (0) among the observed.
            ASSERT_TRUE(j["limits"].contains("swing1") && j["limits"].contains("swing2")) << input << " joint " << i;
            for (const char* key : {"swing1", "swing2"}) {
                const double lo = j["limits"][key][0], hi = j["limits"][key][1];
                EXPECT_LT(lo, hi) << input << " joint " << i;
                if (j["source"] != "animation") continue;
                const double seen_lo = j["observed"][key][0], seen_hi = j["observed"][key][1];
                EXPECT_LE(seen_lo, 0);
                EXPECT_GE(seen_hi, 0);
                EXPECT_LE(lo - 1e-12, std::max(-M_PI, seen_lo - margin)) << input << " joint " << i << key;
                EXPECT_GE(hi + 1e-12, std::min(M_PI, seen_hi + margin)) << input << " joint " << i << key;
            }
        }
    }
}

TEST(Ragdoll, DefaultsAndConfigOverridesAndNoStabilize) {
    const std::vector<fs::path> inputs = ragdollCharacters();
    if (inputs.empty()) GTEST_SKIP() << "no corpus";
    const fs::path dir = makeTempDir("ragdoll-config");
    const fs::path config = dir / "config.json";
    writeFile(config, R"({"joints": {"*": {"swing": 20, "twist": [-5, 15]}}})");
    const fs::path out = dir / "out.json";
    ProcessResult cook = runProxycook({"cook", inputs[0].string(), "-o", out.string(), "--bodies", "ragdoll",
                                       "--config", config.string(), "--no-stabilize", "-q"});
    ASSERT_EQ(cook.exit_code, 0) << cook.err;
    const Json doc = Json::parse(readFile(out));
    ASSERT_FALSE(doc["joints"].empty());
    for (const Json& j : doc["joints"]) {
        EXPECT_EQ(j["source"], "config");
        EXPECT_NEAR(j["limits"]["swing"].get<double>(), 20 * M_PI / 180, 1e-12);
        EXPECT_NEAR(j["limits"]["twist"][0].get<double>(), -5 * M_PI / 180, 1e-12);
        EXPECT_NEAR(j["limits"]["twist"][1].get<double>(), 15 * M_PI / 180, 1e-12);
    }
    for (const Json& b : doc["bodies"])
        EXPECT_FALSE(b.contains("stabilizedMass"));
    EXPECT_EQ(doc["settings"]["stabilize"], false);
    EXPECT_EQ(doc["settings"]["swingLimits"], "axes");  // the command line's default; the overrides are per joint
    // The cone override made every joint a cone: no per-axis swing in the JSON.
    for (const Json& j : doc["joints"])
        EXPECT_FALSE(j["limits"].contains("swing1"));

    // Per-axis overrides (degrees), and swingLimits switching a joint to the cone; the glTF carries what the JSON
    // says: two 1D limits on axes [1] and [2], or the cone on [1, 2].
    writeFile(config,
              R"({"joints": {"*": {"swing1": [-10, 80], "swing2": [-5, 5]}, "*neck*": {"swingLimits": "cone"},
                  "*arm*": {"swing": 30, "swingLimits": "axes"}}})");
    ASSERT_EQ(runProxycook({"cook", inputs[0].string(), "-o", out.string(), "--bodies", "ragdoll", "--config",
                            config.string(), "-q"})
                  .exit_code,
              0);
    const Json axes = Json::parse(readFile(out));
    // The overrides are recorded in the settings, as written in the file (degrees).
    EXPECT_EQ(axes["settings"]["joints[*].swing1Min"], -10);
    EXPECT_EQ(axes["settings"]["joints[*].swing1Max"], 80);
    EXPECT_EQ(axes["settings"]["joints[*].swing2Max"], 5);
    EXPECT_EQ(axes["settings"]["joints[*neck*].swingLimits"], "cone");
    const fs::path gltf_out = dir / "out.gltf";
    ASSERT_EQ(runProxycook({"cook", inputs[0].string(), "-o", gltf_out.string(), "--bodies", "ragdoll", "--config",
                            config.string(), "-q"})
                  .exit_code,
              0);
    const Json gltf = Json::parse(readFile(gltf_out));
    const Json& physics_joints = gltf["extensions"]["KHR_physics_rigid_bodies"]["physicsJoints"];
    ASSERT_EQ(physics_joints.size(), axes["joints"].size());
    size_t cones = 0, arms = 0;
    for (size_t i = 0; i < axes["joints"].size(); ++i) {
        const Json& j = axes["joints"][i];
        const bool cone = j["name"].get<std::string>().find("neck") != std::string::npos;
        cones += cone ? 1 : 0;
        std::vector<Json> angular;
        for (const Json& limit : physics_joints[i]["limits"])
            if (limit.contains("angularAxes")) angular.push_back(limit["angularAxes"]);
        if (cone) {
            EXPECT_FALSE(j["limits"].contains("swing1")) << j["name"];
            EXPECT_EQ(angular, (std::vector<Json>{Json::array({0}), Json::array({1, 2})})) << j["name"];
            continue;
        }
        EXPECT_EQ(j["source"], "config");
        // An arm's cone override with swingLimits axes: both axes [-30, 30] degrees, still per-axis.
        const bool arm = j["name"].get<std::string>().find("arm") != std::string::npos;
        arms += arm ? 1 : 0;
        EXPECT_NEAR(j["limits"]["swing1"][0].get<double>(), (arm ? -30 : -10) * M_PI / 180, 1e-12);
        EXPECT_NEAR(j["limits"]["swing1"][1].get<double>(), (arm ? 30 : 80) * M_PI / 180, 1e-12);
        EXPECT_NEAR(j["limits"]["swing2"][1].get<double>(), (arm ? 30 : 5) * M_PI / 180, 1e-12);
        EXPECT_EQ(angular, (std::vector<Json>{Json::array({0}), Json::array({1}), Json::array({2})})) << j["name"];
        for (const Json& limit : physics_joints[i]["limits"])
            if (limit.contains("angularAxes") && limit["angularAxes"] == Json::array({1})) {
                EXPECT_EQ(limit["min"].get<double>(), j["limits"]["swing1"][0].get<double>());
                EXPECT_EQ(limit["max"].get<double>(), j["limits"]["swing1"][1].get<double>());
            }
    }
    EXPECT_GT(cones, 0u) << "no neck joint: the cone override is not exercised";
    EXPECT_GT(arms, 0u) << "no arm joint: the swingLimits override is not exercised";

    ProcessResult bad = runProxycook(
        {"cook", inputs[0].string(), "-o", out.string(), "--bodies", "ragdoll", "--twist", "30,-30", "-q"});
    EXPECT_NE(bad.exit_code, 0) << bad.err;
    EXPECT_NE(bad.err.find("--twist"), std::string::npos) << bad.err;
}

// cook(cook(x)) == cook(x) byte for byte: the second cook replaces the joints the first one added.
TEST(Ragdoll, RecookingACookedRagdollGivesTheSameBytes) {
    const std::vector<fs::path> inputs = ragdollCharacters();
    if (inputs.empty()) GTEST_SKIP() << "no corpus";
    const fs::path dir = makeTempDir("ragdoll-recook");
    for (const fs::path& input : inputs) {
        const fs::path once = dir / (input.stem().string() + ".glb"), twice = dir / (input.stem().string() + "2.glb");
        ASSERT_EQ(runProxycook({"cook", input.string(), "-o", once.string(), "--bodies", "ragdoll", "-q"}).exit_code,
                  0);
        ASSERT_EQ(runProxycook({"cook", once.string(), "-o", twice.string(), "--bodies", "ragdoll", "-q"}).exit_code,
                  0);
        EXPECT_TRUE(readFile(once) == readFile(twice)) << input;
        const std::string text = readFile(once);
        EXPECT_NE(text.find("\"physicsJoints\""), std::string::npos) << input;
        EXPECT_NE(text.find("\"connectedNode\""), std::string::npos) << input;
    }
}

Mat4 nodeLocal(const Json& node) {
    if (node.contains("matrix")) {
        Mat4 m;
        for (size_t k = 0; k < 16; ++k)
            m.m[k] = node["matrix"][k].get<double>();
        return m;
    }
    Vec3 t{0, 0, 0}, s{1, 1, 1};
    Quat q;
    if (node.contains("translation")) t = {node["translation"][0], node["translation"][1], node["translation"][2]};
    if (node.contains("scale")) s = {node["scale"][0], node["scale"][1], node["scale"][2]};
    if (node.contains("rotation"))
        q = {node["rotation"][0], node["rotation"][1], node["rotation"][2], node["rotation"][3]};
    return composeTrs(t, q, s);
}

// A joint node and its connectedNode have the same world pose in the rest pose, also when the collider nodes they
// hang under carry a --shape primitive's own transform (the joint nodes are then given in that frame).
TEST(Ragdoll, JointFramesCoincideUnderConvexAndPrimitiveColliders) {
    const fs::path dir = makeTempDir("ragdoll-shapes");
    for (const char* shape : {"convex", "box", "capsule"}) {
        const fs::path out = dir / (std::string(shape) + ".gltf");
        ProcessResult cook = runProxycook({"cook", (testdataDir() / "boxman.glb").string(), "-o", out.string(),
                                           "--bodies", "ragdoll", "--shape", shape, "-q"});
        ASSERT_EQ(cook.exit_code, 0) << shape << cook.err;
        const Json gltf = Json::parse(readFile(out));
        const Json& nodes = gltf["nodes"];
        std::vector<int> parent(nodes.size(), -1);
        for (size_t n = 0; n < nodes.size(); ++n)
            if (nodes[n].contains("children"))
                for (const Json& c : nodes[n]["children"])
                    parent[c.get<size_t>()] = static_cast<int>(n);
        auto world = [&](size_t n) {
            Mat4 m = nodeLocal(nodes[n]);
            for (int p = parent[n]; p >= 0; p = parent[static_cast<size_t>(p)])
                m = multiply(nodeLocal(nodes[static_cast<size_t>(p)]), m);
            return m;
        };
        int joints = 0, moved_colliders = 0;
        for (size_t n = 0; n < nodes.size(); ++n) {
            const Json* khr =
                nodes[n].contains("extensions") && nodes[n]["extensions"].contains("KHR_physics_rigid_bodies")
                    ? &nodes[n]["extensions"]["KHR_physics_rigid_bodies"]
                    : nullptr;
            if (khr && khr->contains("collider") && nodes[n].contains("translation")) ++moved_colliders;
            if (!khr || !khr->contains("joint")) continue;
            ++joints;
            const Mat4 a = world(n), b = world((*khr)["joint"]["connectedNode"].get<size_t>());
            // boxman's numbers are short binary fractions: only rounding separates the two poses.
            for (size_t k = 0; k < 16; ++k)
                EXPECT_NEAR(a.m[k], b.m[k], 1e-9) << shape << " node " << n << " element " << k;
        }
        EXPECT_EQ(joints, 7) << shape;  // boxman: 8 bodies in one tree
        if (std::string(shape) != "convex") {
            EXPECT_GT(moved_colliders, 0) << shape << ": the case is not exercised";
        }
    }
}

// `validate` knows the ragdoll invariants: the cooked files pass, and each broken invariant is reported at its
// JSON pointer (exit 4), or refused by the reader (exit 3) when a joint names no body. boxman has no animation (its
// joints get the --swing/--twist defaults); CesiumMan's limits come from its animation.
TEST(Ragdoll, ValidateChecksJointsAndStabilizedMasses) {
    const fs::path dir = makeTempDir("ragdoll-validate");
    std::vector<fs::path> inputs = {testdataDir() / "boxman.glb"};
    for (const fs::path& c : ragdollCharacters())
        if (c.stem() == "CesiumMan") inputs.push_back(c);
    for (const fs::path& input : inputs) {
        const fs::path out = dir / (input.stem().string() + ".json"), bad = dir / "bad.json";
        ASSERT_EQ(runProxycook({"cook", input.string(), "-o", out.string(), "--bodies", "ragdoll", "-q"}).exit_code, 0)
            << input;
        ProcessResult ok = runProxycook({"validate", out.string()});
        EXPECT_EQ(ok.exit_code, 0) << input << ok.err;
        const Json doc = Json::parse(readFile(out));
        ASSERT_GE(doc["joints"].size(), 2u) << input;
        const bool animated = doc["joints"][0]["source"] == "animation";
        EXPECT_EQ(animated, input.stem() == "CesiumMan") << input;
        // A leaf body (no body names it as parent) and a body with children.
        size_t leaf = 0, inner = 0;
        for (size_t b = 0; b < doc["bodies"].size(); ++b) {
            bool has_child = false;
            for (const Json& o : doc["bodies"])
                has_child = has_child || o["parent"] == b;
            (has_child ? inner : leaf) = b;
        }
        ASSERT_FALSE(doc["bodies"][leaf]["parent"].is_null()) << input;

        struct Mutation {
            const char* what;
            std::function<void(Json&)> apply;
            std::string pointer;  // expected in the report
            int exit_code;
        };
        const std::string j0 = "/joints/0";
        const std::vector<Mutation> mutations = {
            {"parent is not the child's parent", [](Json& d) { d["joints"][0]["parent"] = d["joints"][0]["child"]; },
             j0 + "/parent", 4},
            {"joint names no body", [](Json& d) { d["joints"][0]["child"] = 100000; }, j0 + "/child", 3},
            {"twist min above max",
             [](Json& d) {
                 d["joints"][0]["limits"]["twist"] = Json::array({0.5, 0.1});
             },
             j0 + "/limits/twist", 4},
            {"swing beyond pi", [](Json& d) { d["joints"][0]["limits"]["swing"] = 3.5; }, j0 + "/limits/swing", 4},
            {"swing1 min above max",
             [](Json& d) {
                 d["joints"][0]["limits"]["swing1"] = Json::array({0.5, 0.1});
             },
             j0 + "/limits/swing1", 4},
            {"frame not a unit quaternion",
             [](Json& d) {
                 d["joints"][0]["frame"]["child"] = Json::array({0, 0, 0, 2});
             },
             j0 + "/frame/child", 4},
            {"unknown source", [](Json& d) { d["joints"][0]["source"] = "guess"; }, j0 + "/source", 4},
            {"a body with a parent has no joint", [](Json& d) { d["joints"].erase(d["joints"].size() - 1); }, "/joints",
             4},
            {"joints out of order", [](Json& d) { std::swap(d["joints"][0], d["joints"][1]); }, "/joints/1/child", 4},
            {"stabilised mass off its chain's total",
             [leaf](Json& d) {
                 d["bodies"][leaf]["stabilizedMass"]["mass"] =
                     1.05 * d["bodies"][leaf]["stabilizedMass"]["mass"].get<double>();
             },
             "/stabilizedMass/mass", 4},
            {"leaf inertia not scaled with its mass",
             [leaf](Json& d) {
                 Json& s = d["bodies"][leaf]["stabilizedMass"];
                 for (Json& row : s["inertia"])
                     for (Json& v : row)
                         v = 2 * v.get<double>();
                 for (Json& v : s["inertiaDiagonal"])
                     v = 2 * v.get<double>();
             },
             "/bodies/" + std::to_string(leaf) + "/stabilizedMass/inertia", 4},
            {"parent moments not raised",
             [inner](Json& d) {
                 Json& s = d["bodies"][inner]["stabilizedMass"];
                 for (Json& row : s["inertia"])
                     for (Json& v : row)
                         v = 1e-6 * v.get<double>();
                 for (Json& v : s["inertiaDiagonal"])
                     v = 1e-6 * v.get<double>();
             },
             "/bodies/" + std::to_string(inner) + "/stabilizedMass/inertiaDiagonal", 4},
            {"a parent cycle (validate must still finish)",
             [inner](Json& d) {
                 for (size_t b = 0; b < d["bodies"].size(); ++b)
                     if (d["bodies"][b]["parent"] == inner) d["bodies"][inner]["parent"] = b;
             },
             "/bodies/" + std::to_string(inner) + "/parent", 4},
            {"stabilizedMass on some bodies only", [leaf](Json& d) { d["bodies"][leaf].erase("stabilizedMass"); },
             "/bodies", 4},
        };
        for (const Mutation& m : mutations) {
            Json broken = doc;
            m.apply(broken);
            writeFile(bad, broken.dump(2));
            ProcessResult r = runProxycook({"validate", bad.string()});
            EXPECT_EQ(r.exit_code, m.exit_code) << input << ": " << m.what << "\n" << r.err;
            EXPECT_NE(r.err.find(m.pointer), std::string::npos) << input << ": " << m.what << "\n" << r.err;
        }
        // Limits that no longer cover what was seen (animation), or are not the recorded defaults (boxman).
        Json broken = doc;
        Json& limits = broken["joints"][0]["limits"];
        limits["swing"] = animated ? 0.5 * broken["joints"][0]["observed"]["swing"].get<double>()
                                   : limits["swing"].get<double>() + 0.01;
        writeFile(bad, broken.dump(2));
        ProcessResult r = runProxycook({"validate", bad.string()});
        EXPECT_EQ(r.exit_code, 4) << input << r.err;
        EXPECT_NE(r.err.find(animated ? j0 + "/limits" : j0 + "/limits/swing"), std::string::npos) << input << r.err;

        // `diff` compares the joints: a changed limit is named, equal files are equal.
        ProcessResult same = runProxycook({"diff", out.string(), out.string()});
        EXPECT_EQ(same.exit_code, 0) << input << same.out << same.err;
        ProcessResult differ = runProxycook({"diff", out.string(), bad.string()});
        EXPECT_EQ(differ.exit_code, 6) << input << differ.out << differ.err;
        EXPECT_NE(differ.out.find(j0 + "/limits/swing"), std::string::npos) << input << differ.out;
    }
}

// The real engine (issue 15's test): every corpus character cooked with --bodies ragdoll (--engine jolt, so Jolt's
// float hull builder accepts every hull) is dropped 0.5 m onto a floor for 4 s at 60 Hz by tools/jolt-ragdoll.mjs,
// which loads the .glb alone (per joint a SixDOF constraint with pyramid swing for per-axis swing limits, a
// SwingTwistConstraint for a cone). The solver runs 12 collision steps per frame with 30 velocity and 15 position
// iterations: the issue fixes the frame rate and a loader chooses its iterations; with Jolt's defaults (1 step,
// 10/2) Xbot separates 2.3% of its height at impact (per-axis limits; 11.9% with cones; numbers in the README).
//
// Measured with these settings, stabilised masses, per-axis swing limits (the default --swing-limits axes, loaded
// as SixDOF constraints with pyramid swing; run / end separation, % of height; KE at the end / its peak):
//   CesiumMan    0.036 / 0.000, 0.000%     RiggedFigure 0.013 / 0.000, 0.000%
//   Fox          0.092 / 0.000, 11.0%      Xbot         0.123 / 0.000, 0.000%
// (with --swing-limits cone, a circular cone centred on the bind pose: 1.83, 0.01, 0.35 and 2.91% during the run,
// Xbot's one-sided knee and forearm ranges under 115-142° cones swinging into the impact), so one of the issue's
// criteria does not hold on one character, and is not asserted there (kExpect below):
//   - Fox is 79 units tall, i.e. 79 m in glTF's metres: it takes ~7x longer than a human to fall over
//     (time ~ sqrt(height / g)), and at 4 s it is still toppling; "energy under 1% of its peak at 4 s" cannot hold.
// Asserted for every run (stabilised, --no-stabilize, floor contacts only): no NaN; both attachment frames of every
// joint coincide in the rest pose (1e-5, the tool's default: the writer placed the joint nodes right); one joint
// per non-root body; no body entirely more than 3 cm inside the floor at any step (the tool's default: Jolt's 2 cm
// penetration slop + 1 cm). For the stabilised file also: no vertex deeper than those 3 cm at the end, and with
// body-body collisions off every joint ends within the issue's 1%.
struct JoltExpectation {
    const char* stem;
    bool run_separation_holds;  // the issue's 2% during the run
    bool end_separation_holds;  // the issue's 1% at the end
    bool settles;               // the issue's "kinetic energy at the end under 1% of its peak"
};
constexpr JoltExpectation kExpect[] = {{"CesiumMan", true, true, true},
                                       {"RiggedFigure", true, true, true},
                                       {"Fox", true, true, false},
                                       {"Xbot", true, true, true}};

Json runJoltRagdoll(const fs::path& glb, const std::vector<std::string>& extra, int* exit_code) {
    std::vector<std::string> argv = {"node", (sourceDir() / "tools" / "jolt-ragdoll.mjs").string(), glb.string()};
    for (const char* arg : {"--substeps", "12", "--velocity-steps", "30", "--position-steps", "15"})
        argv.push_back(arg);
    argv.insert(argv.end(), extra.begin(), extra.end());
    ProcessResult run = runProcess(argv);
    *exit_code = run.exit_code;
    Json report = Json::parse(run.out, nullptr, false);
    if (report.is_discarded()) ADD_FAILURE() << glb << ": no JSON report\n" << run.out << run.err;
    std::printf("%s%s: %s\n", glb.filename().string().c_str(), extra.empty() ? "" : (" " + extra[0]).c_str(),
                report.is_discarded() ? "" : report.dump().c_str());
    return report;
}

// The properties that hold for every character, stabilised or not.
void expectSoundRun(const Json& report, const fs::path& input, const char* variant) {
    ASSERT_TRUE(report.is_object()) << input << variant;
    EXPECT_TRUE(std::isfinite(report["finalEnergy"].get<double>())) << input << variant << " (NaN in the simulation)";
    EXPECT_GT(report["peakEnergy"].get<double>(), 0) << input << variant << " (nothing fell)";
    for (const Json& f : report["failures"])
        EXPECT_EQ(f["why"].get<std::string>().find("NaN"), std::string::npos) << input << variant;
    // Every corpus character's bodies form one tree: one joint per body but the root.
    EXPECT_EQ(report["joints"].get<int>(), report["bodies"].get<int>() - 1) << input << variant;
    EXPECT_LE(report["restSeparation"].get<double>(), 1e-5) << input << variant;
    EXPECT_LE(report["restAngle"].get<double>(), 1e-5) << input << variant;
    EXPECT_EQ(report["throughFloor"].get<int>(), 0) << input << variant;
}

// One test per character, so the four simulations (about half a minute each) run side by side under ctest -j.
class JoltDrop : public ::testing::TestWithParam<JoltExpectation> {};

TEST_P(JoltDrop, HoldsTogether) {
    if (!haveJolt()) GTEST_SKIP() << "node or node_modules/jolt-physics missing (run tools/setup)";
    const JoltExpectation* expect = &GetParam();
    std::vector<fs::path> inputs;
    for (const fs::path& input : ragdollCharacters())
        if (input.stem() == expect->stem) inputs.push_back(input);
    if (inputs.empty()) GTEST_SKIP() << "no corpus (or no " << expect->stem << " in it)";
    const fs::path dir = makeTempDir("ragdoll-jolt");
    for (const fs::path& input : inputs) {
        const std::string stem = input.stem().string();
        const fs::path out = dir / (stem + ".glb"), unstable = dir / (stem + "_no_stabilize.glb");
        ProcessResult cook =
            runProxycook({"cook", input.string(), "-o", out.string(), "--bodies", "ragdoll", "--engine", "jolt", "-q"});
        ASSERT_EQ(cook.exit_code, 0) << input << cook.err;

        int exit_code = -1;
        const Json report = runJoltRagdoll(out, {}, &exit_code);
        expectSoundRun(report, input, "");
        if (!report.is_object()) continue;
        EXPECT_LE(report["finalSinkMetres"].get<double>(), 0.03) << input;
        if (expect->run_separation_holds) {
            EXPECT_LE(report["worstSeparation"].get<double>(), 0.02) << input;
        }
        if (expect->end_separation_holds) {
            EXPECT_LE(report["finalSeparation"].get<double>(), 0.01) << input;
        }
        if (expect->settles) {
            EXPECT_LE(report["finalEnergy"].get<double>(), 0.01 * report["peakEnergy"].get<double>()) << input;
        }
        // The tool's exit code is 0 exactly when every one of the issue's criteria holds.
        EXPECT_EQ(exit_code == 0, expect->run_separation_holds && expect->end_separation_holds && expect->settles)
            << input << report.dump(1);

        // Body-body collisions off (floor only): what separation is left comes from the joints and their limits.
        const Json floor_only = runJoltRagdoll(out, {"--no-body-collisions"}, &exit_code);
        expectSoundRun(floor_only, input, " --no-body-collisions");
        if (floor_only.is_object()) {
            EXPECT_LE(floor_only["finalSeparation"].get<double>(), 0.01) << input;
        }

        // Without stabilisation: measured and printed (the issue asks for the difference), checked for soundness only
        // (with Jolt's default solver Fox without it rests 1.3 m deep in the floor at the end: see the README).
        ASSERT_EQ(runProxycook({"cook", input.string(), "-o", unstable.string(), "--bodies", "ragdoll", "--engine",
                                "jolt", "--no-stabilize", "-q"})
                      .exit_code,
                  0)
            << input;
        expectSoundRun(runJoltRagdoll(unstable, {}, &exit_code), input, " --no-stabilize");
    }
}

INSTANTIATE_TEST_SUITE_P(Ragdoll, JoltDrop, ::testing::ValuesIn(kExpect),
                         [](const ::testing::TestParamInfo<JoltExpectation>& param_info) {
                             return param_info.param.stem;
                         });

}  // namespace
}  // namespace proxycook::test
