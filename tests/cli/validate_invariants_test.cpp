// validate's issue-11 invariants, each on a proxy file tampered in exactly the way the invariant forbids: a body whose
// hull is a valid convex polytope but flat (thinner than 2^-20 of its size), and a body lighter than 1e-6 of its
// parent. Each must be reported at the body's JSON pointer with exit 4, and the untampered file must pass.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;
using OrderedJson = nlohmann::ordered_json;

// boxman.glb cooked with full hulls: body 1 is a box (8 vertices, 6 axis-aligned faces) whose parent is body 0.
OrderedJson cookedBoxman(const fs::path& dir) {
    const fs::path out = dir / "boxman.json";
    const ProcessResult r = runProxycook({"cook", (testdataDir() / "boxman.glb").string(), "-o", out.string(), "-q"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const ProcessResult valid = runProxycook({"validate", out.string()});
    EXPECT_EQ(valid.exit_code, 0) << valid.out << valid.err;
    return OrderedJson::parse(readFile(out));
}

TEST(ValidateInvariants, FlatBodyIsABrokenInvariant) {
    const fs::path dir = makeTempDir("validate-flat");
    OrderedJson doc = cookedBoxman(dir);
    OrderedJson& shape = doc["bodies"][1]["shapes"][0];
    ASSERT_EQ(shape["vertices"].size(), 8u);
    // Squash the box along z to a thickness of 2e-9 of its 0.25-unit height: still closed, convex, every face on its
    // plane, so only the flatness rule can object.
    for (auto& v : shape["vertices"])
        v[2] = v[2].get<double>() > 0 ? 1e-9 : -1e-9;
    for (auto& p : shape["planes"])
        if (p[2].get<double>() != 0) p[3] = -1e-9;
    const fs::path tampered = dir / "flat.json";
    writeFile(tampered, doc.dump(2));
    const ProcessResult r = runProxycook({"validate", tampered.string()});
    EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
    const std::string all = r.out + r.err;
    EXPECT_NE(all.find("/bodies/1/shapes/0"), std::string::npos) << all;
    EXPECT_NE(all.find("the hull is flat"), std::string::npos) << all;
}

TEST(ValidateInvariants, BodyLighterThanAMillionthOfItsParentIsABrokenInvariant) {
    const fs::path dir = makeTempDir("validate-light");
    OrderedJson doc = cookedBoxman(dir);
    ASSERT_EQ(doc["bodies"][1]["parent"], 0);
    // Just above the bound: no report of this kind.
    const double parent_mass = doc["bodies"][0]["mass"]["mass"].get<double>();
    OrderedJson heavy = doc;
    heavy["bodies"][1]["mass"]["mass"] = 2e-6 * parent_mass;
    writeFile(dir / "heavy.json", heavy.dump(2));
    const ProcessResult above = runProxycook({"validate", (dir / "heavy.json").string()});
    EXPECT_EQ((above.out + above.err).find("lighter than 1e-6"), std::string::npos) << above.out << above.err;
    // Below it: reported at the body's mass.
    doc["bodies"][1]["mass"]["mass"] = 0.5e-6 * parent_mass;
    writeFile(dir / "light.json", doc.dump(2));
    const ProcessResult r = runProxycook({"validate", (dir / "light.json").string()});
    EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
    const std::string all = r.out + r.err;
    EXPECT_NE(all.find("/bodies/1/mass/mass"), std::string::npos) << all;
    EXPECT_NE(all.find("lighter than 1e-6 of its parent"), std::string::npos) << all;
}

}  // namespace
}  // namespace proxycook::test
