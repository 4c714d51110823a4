// --assign split and quality.coverage end to end through `proxycook cook`: two boxes skinned to two bones with a
// shared seam give two hulls that touch and do not intersect, the coverage is in the proxy JSON (schema-valid),
// on the --summary line and in the HTML report, `diff` compares it, and the bytes do not depend on --jobs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gltf_builder/gltf_builder.h"
#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using gltf_builder::GltfBuilder;
using gltf_builder::GltfFormat;
using gltf_builder::kFloat;
using gltf_builder::kUnsignedByte;

// Two stacked 2 x 2 x 3 boxes: square rings at z = 0, 1, 2, 3 with weights (1, 0), (0.75, 0.25), (0, 1), (0, 1)
// for joints "lower" (origin) and "upper" (at z = 1, bind frame shifted by -1). Every edge from ring 1 to ring 2 is
// cut at t = 1/3: the seam plane z = 4/3.
fs::path twoBoxes(const fs::path& dir) {
    GltfBuilder g;
    const std::vector<double> z{0, 1, 2, 3}, w1{0, 0.25, 1, 1};
    const float corner[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
    std::vector<float> positions, weights;
    std::vector<uint8_t> joints;
    for (size_t r = 0; r < z.size(); ++r)
        for (const auto& c : corner) {
            positions.insert(positions.end(), {c[0], c[1], static_cast<float>(z[r])});
            joints.insert(joints.end(), {0, 1, 0, 0});
            weights.insert(weights.end(), {static_cast<float>(1 - w1[r]), static_cast<float>(w1[r]), 0, 0});
        }
    std::vector<uint32_t> indices;
    auto at = [](size_t r, int j) { return static_cast<uint32_t>(r * 4 + static_cast<size_t>(j % 4)); };
    for (size_t r = 0; r + 1 < z.size(); ++r)
        for (int j = 0; j < 4; ++j) {
            indices.insert(indices.end(), {at(r, j), at(r, j + 1), at(r + 1, j + 1)});
            indices.insert(indices.end(), {at(r, j), at(r + 1, j + 1), at(r + 1, j)});
        }
    indices.insert(indices.end(), {at(0, 0), at(0, 2), at(0, 1), at(0, 0), at(0, 3), at(0, 2)});
    indices.insert(indices.end(), {at(3, 0), at(3, 1), at(3, 2), at(3, 0), at(3, 2), at(3, 3)});
    const int pos = g.addPositions(positions);
    float lo[3] = {-1, -1, 0}, hi[3] = {1, 1, 3};
    g.doc["accessors"][pos]["min"] = {lo[0], lo[1], lo[2]};
    g.doc["accessors"][pos]["max"] = {hi[0], hi[1], hi[2]};
    const int idx = g.addIndices(indices);
    const int jnt = g.addData(joints, kUnsignedByte, "VEC4", 4);
    const int wgt = g.addData(weights, kFloat, "VEC4", 4);
    const std::vector<float> ibm{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0,  1,
                                 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -1, 1};
    const int ibm_accessor = g.addData(ibm, kFloat, "MAT4", 16);
    g.addMesh({{"attributes", {{"POSITION", pos}, {"JOINTS_0", jnt}, {"WEIGHTS_0", wgt}}}, {"indices", idx}}, "boxes");
    g.addNode({{"name", "lower"}, {"children", {1}}});
    g.addNode({{"name", "upper"}, {"translation", {0, 0, 1}}});
    g.addNode({{"name", "skinned"}, {"mesh", 0}, {"skin", 0}});
    g.doc["skins"] = Json::array({{{"joints", {0, 1}}, {"inverseBindMatrices", ibm_accessor}}});
    g.doc["scenes"] = Json::array({{{"nodes", {0, 2}}}});
    g.doc["scene"] = 0;
    return g.write(dir, "two_boxes", GltfFormat::Glb);
}

// The body's hull vertices carried from its joint frame back to mesh space (bind frames are translations here).
std::vector<double> meshZ(const Json& body, double joint_z) {
    std::vector<double> zs;
    for (const Json& v : body["shapes"][0]["vertices"])
        zs.push_back(v[2].get<double>() + joint_z);
    return zs;
}

TEST(SplitCoverageCli, TwoBoxesWithASharedSeamTouchAndDoNotIntersect) {
    const fs::path dir = makeTempDir("split-boxes");
    const fs::path input = twoBoxes(dir);
    const fs::path out = dir / "boxes.json";
    const ProcessResult r = runProxycook({"cook", input.string(), "-o", out.string(), "-q", "--summary"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("coverage: 100.00%"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("of the interior in a body, 0.00% ±"), std::string::npos) << r.out;
    const Json doc = Json::parse(readFile(out));
    ASSERT_EQ(doc["bodies"].size(), 2u);
    EXPECT_EQ(doc["settings"]["assign"], "split");
    // A separating plane z = 4/3 that both hulls reach: they touch, and neither crosses it.
    const std::vector<double> lower = meshZ(doc["bodies"][0], 0), upper = meshZ(doc["bodies"][1], 1);
    const double seam = 4.0 / 3;
    double lower_top = -HUGE_VAL, upper_bottom = HUGE_VAL;
    for (double z : lower)
        lower_top = std::max(lower_top, z);
    for (double z : upper)
        upper_bottom = std::min(upper_bottom, z);
    EXPECT_NEAR(lower_top, seam, 1e-6);
    EXPECT_NEAR(upper_bottom, seam, 1e-6);
    EXPECT_LE(lower_top, upper_bottom + 1e-12);
    // Volumes add up to the boxes' 12: nothing missing, nothing counted twice.
    const double volume =
        doc["bodies"][0]["mass"]["volumeUnits3"].get<double>() + doc["bodies"][1]["mass"]["volumeUnits3"].get<double>();
    EXPECT_NEAR(volume, 12, 1e-5);
    const Json& c = doc["quality"]["coverage"];
    EXPECT_EQ(c["status"], "measured");
    EXPECT_EQ(c["coveredSamples"], c["samples"]);
    EXPECT_EQ(c["overlapSamples"], 0);

    if (!nodeModulesDir().empty()) {
        const ProcessResult v =
            runProcess({"node", (sourceDir() / "tools/validate-json.mjs").string(),
                        (sourceDir() / "schemas/collision-proxy.schema.json").string(), out.string()});
        EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
    }

    // --assign dominant leaves the band between ring 1 and ring 2 (1 of 3) uncovered, and says so.
    const fs::path dominant = dir / "dominant.json";
    const fs::path report = dir / "dominant.html";
    const ProcessResult d = runProxycook({"cook", input.string(), "-o", dominant.string(), "-q", "--assign", "dominant",
                                          "--min-points", "4", "--report", report.string()});
    ASSERT_EQ(d.exit_code, 0) << d.err;
    const Json ddoc = Json::parse(readFile(dominant));
    const double covered = ddoc["quality"]["coverage"]["covered"].get<double>();
    EXPECT_NEAR(covered, 2.0 / 3, 0.01);
    const std::string html = readFile(report);
    EXPECT_NE(html.find("id=\"coverage\""), std::string::npos);
    EXPECT_NE(html.find("class=\"out uncovered\""), std::string::npos);

    // diff sees the coverage change.
    const ProcessResult diff = runProxycook({"diff", out.string(), dominant.string()});
    EXPECT_EQ(diff.exit_code, 6);
    EXPECT_NE(diff.out.find("/quality/coverage/covered"), std::string::npos) << diff.out;
}

TEST(SplitCoverageCli, SameBytesAtOneAndTwoJobs) {
    const fs::path dir = makeTempDir("split-jobs");
    const fs::path input = twoBoxes(dir);
    const fs::path a = dir / "a.json", b = dir / "b.json";
    ASSERT_EQ(runProxycook({"cook", input.string(), "-o", a.string(), "-q", "--jobs", "1"}).exit_code, 0);
    ASSERT_EQ(runProxycook({"cook", input.string(), "-o", b.string(), "-q", "--jobs", "2"}).exit_code, 0);
    EXPECT_EQ(readFile(a), readFile(b));
    const fs::path never = dir / "never.json";
    ASSERT_EQ(runProxycook({"cook", input.string(), "-o", never.string(), "-q", "--coverage", "never"}).exit_code, 0);
    EXPECT_EQ(Json::parse(readFile(never))["quality"]["coverage"]["status"], "not-measured");
}

// The config key "coverage" mirrors --coverage, and the command line wins over it.
TEST(SplitCoverageCli, CoverageConfigKey) {
    const fs::path dir = makeTempDir("coverage-config");
    const fs::path input = twoBoxes(dir);
    const fs::path config = dir / "config.json";
    writeFile(config, R"({"coverage": "never"})");
    const fs::path from_config = dir / "from_config.json", overridden = dir / "overridden.json";
    ProcessResult r =
        runProxycook({"cook", input.string(), "-o", from_config.string(), "-q", "--config", config.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(Json::parse(readFile(from_config))["quality"]["coverage"]["status"], "not-measured");
    r = runProxycook(
        {"cook", input.string(), "-o", overridden.string(), "-q", "--config", config.string(), "--coverage", "always"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(Json::parse(readFile(overridden))["quality"]["coverage"]["status"], "measured");
    // A value outside the enum names the config file's pointer and is an invalid-input error.
    writeFile(config, R"({"coverage": "sometimes"})");
    r = runProxycook({"cook", input.string(), "-o", (dir / "bad.json").string(), "-q", "--config", config.string()});
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_NE(r.err.find("/coverage"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "bad.json"));
}

}  // namespace
}  // namespace proxycook::test
