// The JSON nesting scan every reader runs before parsing: exact depths, strings and escapes skipped, early stop.
#include "common/json_nesting.h"

#include <gtest/gtest.h>

#include <string>

namespace proxycook {
namespace {

TEST(JsonNesting, DepthOutsideStrings) {
    EXPECT_EQ(jsonNestingDepth(""), 0u);
    EXPECT_EQ(jsonNestingDepth("42"), 0u);
    EXPECT_EQ(jsonNestingDepth("{}"), 1u);
    EXPECT_EQ(jsonNestingDepth(R"({"a": [1, {"b": [[]]}], "c": {}})"), 5u);
    EXPECT_EQ(jsonNestingDepth(R"({"a": "[[[[{{{{"})"), 1u);
    EXPECT_EQ(jsonNestingDepth(R"({"a": "\"[[[", "b": ["\\"]})"), 2u);  // escaped quote, then an escaped backslash
    EXPECT_EQ(jsonNestingDepth("]]]][]"), 1u);                          // stray closers do not go below zero
}

TEST(JsonNesting, LimitAndEarlyStop) {
    const std::string at_limit = std::string(kMaxJsonNesting, '[') + std::string(kMaxJsonNesting, ']');
    EXPECT_EQ(jsonNestingDepth(at_limit), kMaxJsonNesting);
    EXPECT_TRUE(checkJsonNesting(at_limit, "f.json", "JSON").ok());
    const std::string over = "[" + at_limit + "]";
    Status refused = checkJsonNesting(over, "f.json", "JSON");
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().code, "json-nesting");
    EXPECT_EQ(refused.error().message(), "f.json: JSON: arrays and objects are nested more than 256 levels deep");
    // A million levels: the scan stops one past the limit.
    EXPECT_EQ(jsonNestingDepth(std::string(1000000, '{')), kMaxJsonNesting + 1);
    EXPECT_EQ(jsonNestingDepth(std::string(10, '['), 3), 4u);
}

}  // namespace
}  // namespace proxycook
