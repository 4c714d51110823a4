// Errors as values. Every stage returns Result<T>; only the CLI turns an Error into a message and exit code.
#pragma once

#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace proxycook {

// The exit-code classes of CONTRACTS.md; the numeric value is the process exit code.
enum class ErrorKind {
    Usage = 1,         // unknown option, bad value, missing argument
    Io = 2,            // cannot read an input or write the output
    InvalidInput = 3,  // malformed glTF/GLB/JSON, out-of-range indices, NaN/Inf, broken skin, unsafe path
    Processing = 4,    // no body could be built; a hull or mass computation failed its own checks
    Unsupported = 5,   // an extension or feature the tool does not handle
};

struct Error {
    ErrorKind kind = ErrorKind::Processing;
    std::string file;   // the file concerned (as the user named it), may be empty
    std::string where;  // "mesh 0 'Body' primitive 1 accessor 7", "skin 0 joint 12 'spine_02'", may be empty
    std::string what;   // the problem, lower case, no trailing period
    std::string code;  // short machine tag for callers that branch on it ("degenerate", "too-few-points"), may be empty

    // "FILE: WHERE: WHAT" with empty parts left out.
    std::string message() const {
        std::string s;
        auto add = [&s](const std::string& part) {
            if (part.empty()) return;
            if (!s.empty()) s += ": ";
            s += part;
        };
        add(file);
        add(where);
        add(what);
        return s;
    }
};

struct Warning {
    std::string code;     // stable kebab-case tag, e.g. "weights-renormalized", "bone-merged"
    std::string message;  // one sentence for people, naming the object
    friend bool operator==(const Warning&, const Warning&) = default;
};

template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : data_(std::move(value)) {}      // NOLINT: implicit by design
    Result(Error error) : data_(std::move(error)) {}  // NOLINT: implicit by design

    bool ok() const { return data_.index() == 0; }
    explicit operator bool() const { return ok(); }
    T& value() & { return std::get<0>(data_); }
    const T& value() const& { return std::get<0>(data_); }
    T&& value() && { return std::get<0>(std::move(data_)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    const Error& error() const { return std::get<1>(data_); }

private:
    std::variant<T, Error> data_;
};

// For functions with nothing to return but success.
struct Ok {};
using Status = Result<Ok>;

inline Error makeError(ErrorKind kind, std::string file, std::string where, std::string what, std::string code = {}) {
    return Error{kind, std::move(file), std::move(where), std::move(what), std::move(code)};
}

}  // namespace proxycook
