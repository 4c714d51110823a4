// The hull stage's error contract: every code any src/hull source can return is a HullStatus code, every status
// is documented in hull.h by its code, and hullStatusOf / hullStatusIsDegenerate agree with the list.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "hull/hull.h"

namespace proxycook {
namespace {

std::string readText(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

const std::filesystem::path kHullSources = std::filesystem::path(PROXYCOOK_SOURCE_DIR) / "src" / "hull";

TEST(HullStatus, EveryStatusIsDocumentedInHullHeader) {
    const std::string header = readText(kHullSources / "hull.h");
    ASSERT_FALSE(header.empty());
    for (const HullStatus status : kAllHullStatuses) {
        const std::string code = hullStatusCode(status);
        EXPECT_NE(header.find("\"" + code + "\""), std::string::npos) << code << " is not documented in hull.h";
        ASSERT_TRUE(hullStatusOf(makeError(ErrorKind::Processing, {}, {}, "x", code)));
        EXPECT_EQ(*hullStatusOf(makeError(ErrorKind::Processing, {}, {}, "x", code)), status);
    }
    EXPECT_FALSE(hullStatusOf(makeError(ErrorKind::Processing, {}, {}, "x", "degenerate-mass")));
    std::set<std::string> codes;
    for (const HullStatus status : kAllHullStatuses)
        EXPECT_TRUE(codes.insert(hullStatusCode(status)).second) << "duplicate code " << hullStatusCode(status);
}

TEST(HullStatus, EveryCodeTheSourcesReturnIsAStatus) {
    std::set<std::string> known;
    for (const HullStatus status : kAllHullStatuses)
        known.insert(hullStatusCode(status));
    // makeError(kind, file, where, what, "code"): the code is the last string literal before the closing paren.
    const std::regex code_literal(R"re("([a-z][a-z0-9-]*)"\s*\))re");
    int seen = 0;
    for (const auto& entry : std::filesystem::directory_iterator(kHullSources)) {
        if (entry.path().extension() != ".cpp") continue;
        const std::string text = readText(entry.path());
        for (size_t at = text.find("makeError("); at != std::string::npos; at = text.find("makeError(", at + 1)) {
            // The call ends at the matching parenthesis.
            int depth = 0;
            size_t end = at + 9;
            for (; end < text.size(); ++end) {
                if (text[end] == '(') ++depth;
                if (text[end] == ')' && --depth == 0) break;
            }
            const std::string call = text.substr(at, end - at + 1);
            std::smatch last;
            for (auto it = std::sregex_iterator(call.begin(), call.end(), code_literal); it != std::sregex_iterator();
                 ++it)
                last = *it;
            if (last.empty()) continue;  // code passed through a variable (checked where it is produced)
            ++seen;
            EXPECT_TRUE(known.count(last[1].str()))
                << entry.path().filename() << ": code \"" << last[1] << "\" is not a HullStatus";
        }
    }
    EXPECT_GT(seen, 10);
}

TEST(HullStatus, DegenerateOutcomesAreExactlyTheNoSolidCases) {
    for (const HullStatus status : kAllHullStatuses) {
        const bool expected = status == HullStatus::TooFewPoints || status == HullStatus::Collinear ||
                              status == HullStatus::Coplanar || status == HullStatus::Flat;
        EXPECT_EQ(hullStatusIsDegenerate(status), expected) << hullStatusCode(status);
    }
}

TEST(HullStatus, BuildersReturnOnlyStatuses) {
    // One input per outcome the builders can reach from points alone.
    const std::vector<std::vector<Vec3>> inputs = {
        {},
        {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}},
        {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 3, 0}},
        {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, NAN}},
        {{0, 0, 0}, {1e200, 0, 0}, {0, 1, 0}, {0, 0, 1}},
    };
    for (const auto& points : inputs) {
        for (HullMode m : {HullMode::Full, HullMode::Simplified, HullMode::Planes}) {
            HullSettings s;
            s.mode = m;
            std::vector<Warning> w;
            Result<ConvexHull> hull = buildHull(points, s, w);
            ASSERT_FALSE(hull);
            EXPECT_TRUE(hullStatusOf(hull.error())) << hull.error().code;
        }
    }
}

}  // namespace
}  // namespace proxycook
