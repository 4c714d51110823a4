// common: the nesting limit every JSON input is held to before it is parsed. Code that recurses once per level
// (tinygltf's copy of extras and extensions, nlohmann's dump, a structural diff) overflows a thread's stack on a
// few thousand levels of "[[[[", which a 20 kB file can hold; glTF and our own formats nest about 8 deep.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "common/result.h"

namespace proxycook {

inline constexpr size_t kMaxJsonNesting = 256;

// The deepest array/object nesting of a JSON text, counted by one scan that skips strings (escapes included); it
// stops counting past `limit` + 1. For invalid JSON the count is approximate (the parser then reports the error).
size_t jsonNestingDepth(std::string_view text, size_t limit = kMaxJsonNesting);

// Ok when `text` nests no deeper than kMaxJsonNesting, else InvalidInput (code "json-nesting") naming `file` and
// `where`. Every reader calls it before parsing.
Status checkJsonNesting(std::string_view text, const std::string& file, const std::string& where);

}  // namespace proxycook
