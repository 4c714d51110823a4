#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "cli/commands.h"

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
    namespace fs = std::filesystem;
    const fs::path target(path);
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::string temp = (folder / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
    const int fd = ::mkstemp(temp.data());
    if (fd < 0) {
        return makeError(ErrorKind::Io, path, "",
                         std::string("cannot create a file in its folder: ") + std::strerror(errno));
    }
    auto failWith = [&](const char* what) -> Status {
        const std::string reason = std::strerror(errno);
        ::close(fd);
        ::unlink(temp.c_str());
        return makeError(ErrorKind::Io, path, "", std::string(what) + ": " + reason);
    };
    size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0) {
            if (errno == EINTR) continue;
            return failWith("cannot write");
        }
        written += static_cast<size_t>(n);
    }
    // The same permissions a plain create would give (mkstemp makes 0600).
    const mode_t mask = ::umask(0);
    ::umask(mask);
    if (::fchmod(fd, 0666 & ~mask) != 0) return failWith("cannot set permissions");
    if (::fsync(fd) != 0) return failWith("cannot flush");
    if (::close(fd) != 0) {
        const std::string reason = std::strerror(errno);
        ::unlink(temp.c_str());
        return makeError(ErrorKind::Io, path, "", "cannot close: " + reason);
    }
    if (::rename(temp.c_str(), path.c_str()) != 0) {
        const std::string reason = std::strerror(errno);
        ::unlink(temp.c_str());
        return makeError(ErrorKind::Io, path, "", "cannot rename the finished file into place: " + reason);
    }
    return Ok{};
}

}  // namespace proxycook::cli
