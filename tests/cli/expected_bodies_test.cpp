// Cooks every generated character and compares each body with the closed-form expectation that the generator
// wrote into testdata/expected/ (boxes and prisms: hull vertices, face count, volume, centre of mass, inertia).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

double maxAbs(const Json& matrix) {
    double m = 0;
    for (const Json& row : matrix) {
        for (const Json& v : row)
            m = std::max(m, std::fabs(v.get<double>()));
    }
    return m;
}

// Every expected vertex has a cooked vertex within `tolerance` (and the counts agree).
void expectSameVertexSet(const Json& expected, const Json& actual, double tolerance, const std::string& what) {
    ASSERT_EQ(expected.size(), actual.size()) << what;
    for (const Json& e : expected) {
        double best = HUGE_VAL;
        for (const Json& a : actual) {
            double d = 0;
            for (int k = 0; k < 3; ++k)
                d = std::max(d, std::fabs(e[k].get<double>() - a[k].get<double>()));
            best = std::min(best, d);
        }
        EXPECT_LE(best, tolerance) << what << ": expected vertex " << e.dump() << " is missing";
    }
}

void compareWithExpectation(const fs::path& input, const fs::path& expectation) {
    const fs::path out = makeTempDir("expected") / "out.json";
    ProcessResult r = runProxycook({"cook", input.string(), "-o", out.string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << input << "\n" << r.err;
    const Json cooked = Json::parse(readFile(out));
    const Json expected = Json::parse(readFile(expectation));
    const Json& bodies = cooked["bodies"];
    ASSERT_EQ(bodies.size(), expected["bodies"].size()) << input;
    for (size_t i = 0; i < bodies.size(); ++i) {
        const Json& a = bodies[i];
        const Json& e = expected["bodies"][i];
        const std::string what = input.filename().string() + " body " + std::to_string(i) + " " + e["name"].dump();
        EXPECT_EQ(a["name"], e["name"]) << what;
        EXPECT_EQ(a["node"], e["node"]) << what;
        EXPECT_EQ(a["skin"], e["skin"]) << what;
        EXPECT_EQ(a["joint"], e["joint"]) << what;
        EXPECT_EQ(a["parent"], e["parent"]) << what;
        EXPECT_EQ(a["mergedNodes"], e["mergedNodes"]) << what;
        EXPECT_EQ(a["quality"]["points"], e["points"]) << what;
        EXPECT_EQ(a["quality"]["pointsOutside"], 0) << what;
        const Json& shape = a["shapes"][0];
        // Positions are exact in float32 and bind matrices are exact, so the hull is exact up to the double
        // roundoff of composed rotations (the rigid sword goes through node TRS with sqrt(1/2) entries).
        expectSameVertexSet(e["hullVertices"], shape["vertices"], 1e-12, what);
        EXPECT_EQ(shape["faces"].size(), e["hullFaces"].get<size_t>()) << what;
        const double volume = e["volume"].get<double>();
        EXPECT_NEAR(a["mass"]["volumeUnits3"].get<double>(), volume, 1e-12 * volume) << what;
        EXPECT_NEAR(a["mass"]["mass"].get<double>(), e["mass"].get<double>(), 1e-12 * e["mass"].get<double>()) << what;
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(a["mass"]["centerOfMass"][k].get<double>(), e["centerOfMass"][k].get<double>(), 1e-12)
                << what << " centerOfMass[" << k << "]";
        }
        const double scale = maxAbs(e["inertia"]);
        for (int row = 0; row < 3; ++row) {
            for (int col = 0; col < 3; ++col) {
                EXPECT_NEAR(a["mass"]["inertia"][row][col].get<double>(), e["inertia"][row][col].get<double>(),
                            1e-10 * scale)
                    << what << " inertia[" << row << "][" << col << "]";
            }
        }
        // The principal moments are the eigenvalues: their sum is the trace.
        const Json& d = a["mass"]["inertiaDiagonal"];
        const double trace =
            e["inertia"][0][0].get<double>() + e["inertia"][1][1].get<double>() + e["inertia"][2][2].get<double>();
        EXPECT_NEAR(d[0].get<double>() + d[1].get<double>() + d[2].get<double>(), trace, 1e-10 * scale) << what;
        EXPECT_LE(d[0].get<double>(), d[1].get<double>()) << what;
        EXPECT_LE(d[1].get<double>(), d[2].get<double>()) << what;
    }
}

TEST(ExpectedBodies, BoxmanGltf) {
    compareWithExpectation(testdataDir() / "boxman.gltf", testdataDir() / "expected/boxman.json");
}

TEST(ExpectedBodies, BoxmanGlb) {
    compareWithExpectation(testdataDir() / "boxman.glb", testdataDir() / "expected/boxman.json");
}

TEST(ExpectedBodies, BoxmanTenKilometresFromTheOrigin) {
    compareWithExpectation(testdataDir() / "boxman_offset.glb", testdataDir() / "expected/boxman_offset.json");
}

TEST(ExpectedBodies, StorageLayouts) {
    compareWithExpectation(testdataDir() / "layouts.gltf", testdataDir() / "expected/layouts.json");
}

}  // namespace
}  // namespace proxycook::test
