// common: the one way proxycook reads an input file (glTF, GLB, buffers, plain meshes, configs, proxy files).
//
// Every input is opened once, checked to be a regular file (a FIFO would block, /dev/zero never ends, a directory
// has no bytes), and read against a size cap before any parser sees a byte: the cap is checked on the size the
// open file reports and again while reading, so a file that grows between the two cannot slip past it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "common/result.h"

namespace proxycook {

// The default cap on one input file: 4 GiB - 1 (tinygltf takes sizes as unsigned int; nothing we read is larger).
inline constexpr uint64_t kMaxInputFileBytes = (uint64_t(1) << 32) - 1;

struct InputFileOptions {
    uint64_t max_bytes = kMaxInputFileBytes;
    bool refuse_symlink = false;  // the last path component may not be a symbolic link (O_NOFOLLOW)
};

// The whole content of `path`. `display` names the file in errors (defaults to `path`). Errors (code in brackets):
// Io "io" when it cannot be opened or read, or is a directory; Io "not-regular-file" for a FIFO, socket or device
// (opened non-blocking, so a FIFO never hangs); Io "symlink" with refuse_symlink; InvalidInput "file-too-large" when
// it holds more than max_bytes.
Result<std::string> readInputFile(const std::string& path, const InputFileOptions& options = {},
                                  const std::string& display = {});

// The bytes of an input file, held for as long as this object lives: a read-only private mapping of the file for a
// large one (no copy into the heap and no zero-filled buffer: the page cache's pages are used as they are), a copy
// otherwise. Move-only.
class InputFileBytes {
public:
    InputFileBytes() = default;
    InputFileBytes(InputFileBytes&& other) noexcept { *this = std::move(other); }
    InputFileBytes& operator=(InputFileBytes&& other) noexcept;
    InputFileBytes(const InputFileBytes&) = delete;
    InputFileBytes& operator=(const InputFileBytes&) = delete;
    ~InputFileBytes();

    std::string_view view() const {
        return mapped_ ? std::string_view(mapped_, mapped_size_) : std::string_view(copy_);
    }
    bool mapped() const { return mapped_ != nullptr; }

private:
    friend Result<InputFileBytes> mapInputFile(const std::string&, const InputFileOptions&, const std::string&);
    std::string copy_;
    const char* mapped_ = nullptr;
    size_t mapped_size_ = 0;
};

// Files of at least this many bytes are mapped by mapInputFile; smaller ones are read (a copy costs less than a
// mapping there).
inline constexpr uint64_t kMapInputFileBytes = uint64_t(16) << 20;

// The content of `path` as readInputFile gives it, with the same checks and errors (opened once; regular file;
// size cap on the size fstat reports), but mapped when it has kMapInputFileBytes or more. A mapped file is taken at
// the size fstat reported (bytes appended later are not seen, so the cap holds). Failure case of a mapping: a file
// truncated by another process while it is mapped raises SIGBUS when the lost pages are touched (the reason small
// files, such as configs and glTF JSON, are read rather than mapped). A mapping that fails falls back to reading.
Result<InputFileBytes> mapInputFile(const std::string& path, const InputFileOptions& options = {},
                                    const std::string& display = {});

}  // namespace proxycook
