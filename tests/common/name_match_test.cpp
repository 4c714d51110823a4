// Joint-name matching: the glob matcher agrees with fnmatch, the regex matcher with std::regex_search on the
// syntax both accept, and neither takes super-linear time on long names.
#include "common/name_match.h"

#include <fnmatch.h>
#include <gtest/gtest.h>

#include <random>
#include <regex>

namespace proxycook {
namespace {

TEST(NameMatch, GlobAgreesWithFnmatch) {
    std::mt19937 rng(7);
    const std::string alphabet = "ab*?[]!-\\c";
    const std::string letters = "abc-";
    for (int trial = 0; trial < 20000; ++trial) {
        std::string pattern, name;
        const int pl = int(rng() % 7), nl = int(rng() % 7);
        for (int i = 0; i < pl; ++i)
            pattern += alphabet[rng() % alphabet.size()];
        for (int i = 0; i < nl; ++i)
            name += letters[rng() % letters.size()];
        std::string why;
        if (!checkGlob(pattern, why)) continue;  // fnmatch reads an unclosed '[' literally; we refuse it
        EXPECT_EQ(globMatch(pattern, name), ::fnmatch(pattern.c_str(), name.c_str(), 0) == 0)
            << "pattern '" << pattern << "' name '" << name << "'";
    }
}

TEST(NameMatch, GlobCheckRefusesWhatFnmatchWouldReadOtherwise) {
    std::string why;
    EXPECT_FALSE(checkGlob("arm[", why));
    EXPECT_NE(why.find("'['"), std::string::npos);
    EXPECT_FALSE(checkGlob("arm\\", why));
    EXPECT_TRUE(checkGlob("[]a]*", why));
}

TEST(NameMatch, RegexAgreesWithStdRegexOnTheCommonSyntax) {
    const std::vector<std::string> patterns{"^spine", "hand_[lr]$", "finger.*tip", "(?:a|b)+c", "\\d{2}",
                                            "^$",     "[^x]y",      "thumb|index", "a.c",       "\\bLeft"};
    const std::vector<std::string> names{"spine_01", "hand_l", "hand_r2", "finger3tip", "aabbc",    "x12",
                                         "",         "zy",     "index",   "abc",        "Left arm", "myLeft"};
    for (const std::string& p : patterns) {
        auto re = NameRegex::compile(p, "--include");
        ASSERT_TRUE(re.ok()) << p << ": " << re.error().message();
        const std::regex reference(p, std::regex::ECMAScript);
        for (const std::string& n : names)
            EXPECT_EQ(re->search(n), std::regex_search(n, reference)) << p << " / " << n;
    }
    for (const std::string bad : {"(a)\\1", "(?=a)", "(?!a)", "(?<=a)b", "[", "a{2,1}"}) {
        auto re = NameRegex::compile(bad, "--exclude");
        ASSERT_FALSE(re.ok()) << bad;
        EXPECT_EQ(re.error().code, "invalid-regex");
        EXPECT_EQ(re.error().where, "--exclude");
    }
}

TEST(NameMatch, LongNamesDoNotBlowUp) {
    const std::string name(200000, 'a');
    auto re = NameRegex::compile("(a|aa)*b", "--include");
    ASSERT_TRUE(re.ok());
    EXPECT_FALSE(re->search(name));  // exponential for a backtracking engine
    EXPECT_FALSE(globMatch("*a*a*a*a*a*b", name));
    EXPECT_TRUE(globMatch("*a*a*a*a*a*", name));
    EXPECT_EQ(quoteRegexLiteral("a.b(c)\n"), "a\\.b\\(c\\)\\x0a");
    auto literal = NameRegex::compile("^(" + quoteRegexLiteral("a.b(c)*") + ")$", "x");
    ASSERT_TRUE(literal.ok()) << literal.error().message();
    EXPECT_TRUE(literal->search("a.b(c)*"));
    EXPECT_FALSE(literal->search("axb(c)*"));
}

}  // namespace
}  // namespace proxycook
