#include "common/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace proxycook {
namespace {

// Closes the descriptor on every return path.
struct FileDescriptor {
    int fd = -1;
    ~FileDescriptor() {
        if (fd >= 0) ::close(fd);
    }
};

}  // namespace

Result<std::string> readInputFile(const std::string& path, const InputFileOptions& options,
                                  const std::string& display) {
    const std::string& name = display.empty() ? path : display;
    // O_NONBLOCK: opening a FIFO with no writer would otherwise block forever; it is refused right after by fstat.
    int flags = O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY;
    if (options.refuse_symlink) flags |= O_NOFOLLOW;
    FileDescriptor file{::open(path.c_str(), flags)};
    if (file.fd < 0) {
        const int err = errno;
        if (options.refuse_symlink && err == ELOOP)
            return makeError(ErrorKind::Io, name, "", "is a symbolic link; refusing to follow it", "symlink");
        return makeError(ErrorKind::Io, name, "",
                         std::string("cannot open the file for reading: ") + std::strerror(err), "io");
    }
    struct stat info {};
    if (::fstat(file.fd, &info) != 0)
        return makeError(ErrorKind::Io, name, "", std::string("cannot stat the file: ") + std::strerror(errno), "io");
    if (S_ISDIR(info.st_mode)) return makeError(ErrorKind::Io, name, "", "is a directory, not a file", "io");
    if (!S_ISREG(info.st_mode))
        return makeError(ErrorKind::Io, name, "",
                         "is not a regular file (a pipe, socket or device); refusing to read it", "not-regular-file");
    const auto too_large = [&](uint64_t size) {
        return makeError(ErrorKind::InvalidInput, name, "",
                         "the file has " + std::to_string(size) + " bytes or more; the limit is " +
                             std::to_string(options.max_bytes),
                         "file-too-large");
    };
    const uint64_t size = static_cast<uint64_t>(info.st_size);
    if (size > options.max_bytes) return too_large(size);
    // Back to blocking reads for a regular file (O_NONBLOCK has no effect on them, but be explicit).
    ::fcntl(file.fd, F_SETFL, ::fcntl(file.fd, F_GETFL) & ~O_NONBLOCK);

    std::string bytes;
    bytes.resize(static_cast<size_t>(size));
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t got = ::read(file.fd, bytes.data() + done, bytes.size() - done);
        if (got < 0) {
            if (errno == EINTR) continue;
            return makeError(ErrorKind::Io, name, "", std::string("read error: ") + std::strerror(errno), "io");
        }
        if (got == 0) break;  // the file shrank since fstat: keep what is there
        done += static_cast<size_t>(got);
    }
    bytes.resize(done);
    // The file may have grown since fstat: read on, still against the cap.
    char chunk[65536];
    for (;;) {
        const ssize_t got = ::read(file.fd, chunk, sizeof chunk);
        if (got < 0) {
            if (errno == EINTR) continue;
            return makeError(ErrorKind::Io, name, "", std::string("read error: ") + std::strerror(errno), "io");
        }
        if (got == 0) break;
        if (bytes.size() + static_cast<uint64_t>(got) > options.max_bytes) return too_large(bytes.size() + got);
        bytes.append(chunk, static_cast<size_t>(got));
    }
    return bytes;
}

}  // namespace proxycook
