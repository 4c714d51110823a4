#include "common/input_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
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

Error tooLarge(const std::string& name, uint64_t size, const InputFileOptions& options) {
    return makeError(
        ErrorKind::InvalidInput, name, "",
        "the file has " + std::to_string(size) + " bytes or more; the limit is " + std::to_string(options.max_bytes),
        "file-too-large");
}

// Opens `path` and runs the checks every input passes before a byte is read: regular file, size within the cap.
// On success `file` holds the descriptor (blocking again) and `size` what fstat reported.
Result<Ok> openChecked(const std::string& path, const InputFileOptions& options, const std::string& name,
                       FileDescriptor& file, uint64_t& size) {
    // O_NONBLOCK: opening a FIFO with no writer would otherwise block forever; it is refused right after by fstat.
    int flags = O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY;
    if (options.refuse_symlink) flags |= O_NOFOLLOW;
    file.fd = ::open(path.c_str(), flags);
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
    size = static_cast<uint64_t>(info.st_size);
    if (size > options.max_bytes) return tooLarge(name, size, options);
    // Back to blocking reads for a regular file (O_NONBLOCK has no effect on them, but be explicit).
    ::fcntl(file.fd, F_SETFL, ::fcntl(file.fd, F_GETFL) & ~O_NONBLOCK);
    return Ok{};
}

// Reads the open `file` (fstat said `size`) to its end, against the cap.
Result<std::string> readChecked(FileDescriptor& file, uint64_t size, const InputFileOptions& options,
                                const std::string& name) {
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
        if (bytes.size() + static_cast<uint64_t>(got) > options.max_bytes)
            return tooLarge(name, bytes.size() + static_cast<uint64_t>(got), options);
        bytes.append(chunk, static_cast<size_t>(got));
    }
    return bytes;
}

}  // namespace

Result<std::string> readInputFile(const std::string& path, const InputFileOptions& options,
                                  const std::string& display) {
    const std::string& name = display.empty() ? path : display;
    FileDescriptor file;
    uint64_t size = 0;
    if (auto opened = openChecked(path, options, name, file, size); !opened) return opened.error();
    return readChecked(file, size, options, name);
}

InputFileBytes& InputFileBytes::operator=(InputFileBytes&& other) noexcept {
    if (this == &other) return *this;
    if (mapped_ != nullptr) ::munmap(const_cast<char*>(mapped_), mapped_size_);
    copy_ = std::move(other.copy_);
    mapped_ = other.mapped_;
    mapped_size_ = other.mapped_size_;
    other.mapped_ = nullptr;
    other.mapped_size_ = 0;
    return *this;
}

InputFileBytes::~InputFileBytes() {
    if (mapped_ != nullptr) ::munmap(const_cast<char*>(mapped_), mapped_size_);
}

Result<InputFileBytes> mapInputFile(const std::string& path, const InputFileOptions& options,
                                    const std::string& display) {
    const std::string& name = display.empty() ? path : display;
    FileDescriptor file;
    uint64_t size = 0;
    if (auto opened = openChecked(path, options, name, file, size); !opened) return opened.error();
    InputFileBytes out;
    if (size >= kMapInputFileBytes && size <= SIZE_MAX) {
        // MAP_POPULATE: the whole file is mapped in one call instead of one page fault per few pages; the pages are
        // the page cache's (read ahead from disk if they are not there yet), never copied.
        void* mapped = ::mmap(nullptr, static_cast<size_t>(size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, file.fd, 0);
        if (mapped != MAP_FAILED) {
            ::madvise(mapped, static_cast<size_t>(size), MADV_SEQUENTIAL);
            out.mapped_ = static_cast<const char*>(mapped);
            out.mapped_size_ = static_cast<size_t>(size);
            return out;
        }
    }
    auto bytes = readChecked(file, size, options, name);
    if (!bytes) return bytes.error();
    out.copy_ = std::move(*bytes);
    return out;
}

}  // namespace proxycook
