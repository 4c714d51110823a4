// common: the one way proxycook reads an input file (glTF, GLB, buffers, plain meshes, configs, proxy files).
//
// Every input is opened once, checked to be a regular file (a FIFO would block, /dev/zero never ends, a directory
// has no bytes), and read against a size cap before any parser sees a byte: the cap is checked on the size the
// open file reports and again while reading, so a file that grows between the two cannot slip past it.
#pragma once

#include <cstdint>
#include <string>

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

}  // namespace proxycook
