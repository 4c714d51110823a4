#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/output_set.h"

namespace proxycook::cli {

std::string escapeControl(const std::string& text) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    out.reserve(text.size());
    for (char raw : text) {
        const auto c = static_cast<unsigned char>(raw);
        if (c < 0x20 || c == 0x7f) {
            out += "\\x";
            out += kHex[c >> 4];
            out += kHex[c & 15];
        } else {
            out += raw;
        }
    }
    return out;
}

void Reporter::warning(const std::string& message) const {
    if (!quiet) std::cerr << "proxycook: warning: " << escapeControl(message) << "\n";
}

int Reporter::fail(const Error& error) const {
    std::cerr << "proxycook: error: " << escapeControl(error.message()) << "\n";
    return static_cast<int>(error.kind);
}

std::string escapePointerToken(const std::string& key) {
    std::string out;
    for (char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

Status writeFileAtomically(const std::string& path, const std::string& bytes) {
    // One temporary file, removed on failure and on INT/TERM/HUP (output_set.h), then renamed.
    return commitOutputSet({OutputFile{path, bytes}});
}

}  // namespace proxycook::cli
