// Joint-name matching (see name_match.h).
#include "common/name_match.h"

#include <re2/re2.h>

#include <vector>

namespace proxycook {

struct NameRegex::Impl {
    std::unique_ptr<RE2> re;
};

NameRegex::NameRegex() = default;
NameRegex::~NameRegex() = default;
NameRegex::NameRegex(NameRegex&&) noexcept = default;
NameRegex& NameRegex::operator=(NameRegex&&) noexcept = default;

namespace {

// ECMAScript forms RE2 would read differently or not at all: refuse them with a clear reason instead of RE2's.
std::string unsupportedForm(std::string_view p) {
    bool in_class = false;
    for (size_t i = 0; i < p.size(); ++i) {
        const char c = p[i];
        if (c == '\\' && i + 1 < p.size()) {
            const char n = p[i + 1];
            if (n >= '1' && n <= '9' && !in_class)
                return "backreferences (\\" + std::string(1, n) + ") are not supported";
            if (n == 'c') return "control escapes (\\cX) are not supported";
            ++i;
            continue;
        }
        if (in_class) {
            if (c == ']') in_class = false;
            continue;
        }
        if (c == '[') {
            if (p.substr(i, 3) == "[^]") return "[^] is not supported (use (?s:.))";
            in_class = true;
            if (i + 1 < p.size() && p[i + 1] == '^') ++i;
            if (i + 1 < p.size() && p[i + 1] == ']') ++i;  // "[]...]": the first ']' is a member
            continue;
        }
        if (c == '(' && p.substr(i, 3) == "(?=") return "lookahead (?=...) is not supported";
        if (c == '(' && p.substr(i, 3) == "(?!") return "lookahead (?!...) is not supported";
        if (c == '(' && (p.substr(i, 4) == "(?<=" || p.substr(i, 4) == "(?<!"))
            return "lookbehind (?<=...) / (?<!...) is not supported";
    }
    return {};
}

}  // namespace

Result<NameRegex> NameRegex::compile(const std::string& pattern, const std::string& option) {
    auto invalid = [&](const std::string& why) {
        return makeError(ErrorKind::Usage, {}, option, "invalid regular expression '" + pattern + "': " + why,
                         "invalid-regex");
    };
    if (std::string why = unsupportedForm(pattern); !why.empty()) return invalid(why);
    RE2::Options options;
    options.set_log_errors(false);
    options.set_encoding(RE2::Options::EncodingUTF8);
    options.set_max_mem(int64_t(64) << 20);  // the compiled program; a pattern needing more is refused
    auto re = std::make_unique<RE2>(pattern, options);
    if (!re->ok()) return invalid(re->error());
    NameRegex out;
    out.impl_ = std::make_unique<Impl>();
    out.impl_->re = std::move(re);
    return out;
}

bool NameRegex::search(std::string_view name) const {
    if (!impl_ || !impl_->re) return false;
    return RE2::PartialMatch(re2::StringPiece(name.data(), name.size()), *impl_->re);
}

std::string quoteRegexLiteral(std::string_view text) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    for (char raw : text) {
        const auto c = static_cast<unsigned char>(raw);
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c >= 0x80) {
            out.push_back(raw);
        } else if (c < 0x20 || c == 0x7f) {
            out += "\\x";
            out.push_back(kHex[c >> 4]);
            out.push_back(kHex[c & 15]);
        } else {
            out.push_back('\\');
            out.push_back(raw);
        }
    }
    return out;
}

namespace {

// Length of the bracket expression starting at p[i] == '[' (through its ']'), or 0 when it is not closed. As
// fnmatch: a ']' right after '[' or '[!' / '[^' is a member.
size_t bracketLength(std::string_view p, size_t i) {
    size_t j = i + 1;
    if (j < p.size() && (p[j] == '!' || p[j] == '^')) ++j;
    if (j < p.size() && p[j] == ']') ++j;
    for (; j < p.size(); ++j) {
        if (p[j] == '\\' && j + 1 < p.size()) {
            ++j;
            continue;
        }
        if (p[j] == ']') return j - i + 1;
    }
    return 0;
}

bool bracketMatches(std::string_view set, unsigned char c) {
    // `set` is the text between '[' and ']'.
    size_t j = 0;
    bool negate = false;
    if (j < set.size() && (set[j] == '!' || set[j] == '^')) {
        negate = true;
        ++j;
    }
    bool found = false;
    while (j < set.size()) {
        unsigned char lo = static_cast<unsigned char>(set[j]);
        if (lo == '\\' && j + 1 < set.size()) lo = static_cast<unsigned char>(set[++j]);
        ++j;
        if (j + 1 < set.size() && set[j] == '-') {
            unsigned char hi = static_cast<unsigned char>(set[j + 1]);
            j += 2;
            if (hi == '\\' && j < set.size()) hi = static_cast<unsigned char>(set[j++]);
            if (c >= lo && c <= hi) found = true;
        } else if (c == lo) {
            found = true;
        }
    }
    return found != negate;
}

}  // namespace

bool checkGlob(std::string_view pattern, std::string& why) {
    for (size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] == '\\') {
            if (i + 1 == pattern.size()) {
                why = "ends with a lone '\\'";
                return false;
            }
            ++i;
        } else if (pattern[i] == '[') {
            const size_t length = bracketLength(pattern, i);
            if (length == 0) {
                why = "has a '[' at character " + std::to_string(i) + " without its closing ']'";
                return false;
            }
            i += length - 1;
        }
    }
    return true;
}

bool globMatch(std::string_view p, std::string_view s) {
    // Greedy matching with one backtrack point (the last '*'): each '*' only ever advances, so the work is bounded by
    // |p| x |s|, unlike recursive matchers.
    size_t pi = 0, si = 0;
    size_t star_p = std::string_view::npos, star_s = 0;
    while (si < s.size()) {
        bool advanced = false;
        if (pi < p.size()) {
            const char c = p[pi];
            if (c == '*') {
                star_p = pi++;
                star_s = si;
                continue;
            }
            if (c == '?') {
                ++pi;
                ++si;
                advanced = true;
            } else if (c == '[' && bracketLength(p, pi) > 0) {
                const size_t length = bracketLength(p, pi);
                if (bracketMatches(p.substr(pi + 1, length - 2), static_cast<unsigned char>(s[si]))) {
                    pi += length;
                    ++si;
                    advanced = true;
                }
            } else {
                char literal = c;
                size_t width = 1;
                if (c == '\\' && pi + 1 < p.size()) {
                    literal = p[pi + 1];
                    width = 2;
                }
                if (literal == s[si]) {
                    pi += width;
                    ++si;
                    advanced = true;
                }
            }
        }
        if (advanced) continue;
        if (star_p == std::string_view::npos) return false;
        pi = star_p + 1;
        si = ++star_s;
    }
    while (pi < p.size() && p[pi] == '*')
        ++pi;
    return pi == p.size();
}

}  // namespace proxycook
