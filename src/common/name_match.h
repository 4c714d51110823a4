// common: joint-name matching in linear time. Regular expressions (--include/--exclude) run on RE2, which never
// backtracks: a 30,000-character name costs microseconds and cannot overflow the stack (std::regex recursed per
// character and crashed). Globs (config `joints` keys) run on an iterative matcher with fnmatch's syntax.
//
// Regex syntax: the documented ECMAScript-style subset RE2 supports, searched anywhere in the name (use ^...$ to
// anchor): literals, ., [...] classes (ranges, negation, \d \w \s), * + ? {n,m} and their lazy forms, | and
// groups (...) / (?:...), ^ $ \b \B, (?i) flags. Not supported (refused as invalid, exit 1): backreferences (\1),
// lookahead and lookbehind ((?=, (?!, (?<=, (?<!), and ECMAScript's \cX and [^] forms. Names are UTF-8.
//
// Glob syntax (fnmatch without flags): * any run of characters, ? one character, [abc] [a-z] [!a-z] (also [^...])
// a set, \c the character c. A '[' without its ']' is refused (the config reader reports it with its JSON pointer).
// Matching is O(pattern x name) at worst, never exponential.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "common/result.h"

namespace proxycook {

class NameRegex {
public:
    NameRegex();
    ~NameRegex();
    NameRegex(NameRegex&&) noexcept;
    NameRegex& operator=(NameRegex&&) noexcept;

    // Errors: Usage "invalid-regex" (where = `option`, e.g. "--include") with RE2's reason.
    static Result<NameRegex> compile(const std::string& pattern, const std::string& option);
    // True when the pattern matches somewhere in `name` (std::regex_search semantics).
    bool search(std::string_view name) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// `text` as a regex matching exactly itself.
std::string quoteRegexLiteral(std::string_view text);

// False with `why` when `pattern` is not a well-formed glob (an unclosed '[', a trailing '\').
bool checkGlob(std::string_view pattern, std::string& why);
// fnmatch(pattern, name, 0) == 0 for well-formed globs, in O(|pattern| x |name|) at worst.
bool globMatch(std::string_view pattern, std::string_view name);

}  // namespace proxycook
