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

void Reporter::warning(const std::string& message) const {
    if (!quiet) std::cerr << "proxycook: warning: " << message << "\n";
}

int Reporter::fail(const Error& error) const {
    std::cerr << "proxycook: error: " << error.message() << "\n";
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
