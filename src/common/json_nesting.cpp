#include "common/json_nesting.h"

#include <algorithm>

namespace proxycook {

size_t jsonNestingDepth(std::string_view text, size_t limit) {
    size_t depth = 0, deepest = 0;
    bool in_string = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\')
                ++i;  // the escaped character
            else if (c == '"')
                in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
            if (deepest > limit) return deepest;
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return deepest;
}

Status checkJsonNesting(std::string_view text, const std::string& file, const std::string& where) {
    if (jsonNestingDepth(text) <= kMaxJsonNesting) return Ok{};
    return makeError(ErrorKind::InvalidInput, file, where,
                     "arrays and objects are nested more than " + std::to_string(kMaxJsonNesting) + " levels deep",
                     "json-nesting");
}

}  // namespace proxycook
