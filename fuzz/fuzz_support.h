// Shared helpers of the libFuzzer targets: a per-process scratch folder, file writing, and the one way a target
// reports a broken invariant (a finding): print what broke, then abort() so libFuzzer saves the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace proxycook::fuzz {

// A folder private to this process, so parallel fuzzers (-jobs, -fork) never read each other's inputs. Created on
// first use under the system temp dir; removed at exit and by failInvariant (a sanitizer crash leaves it behind).
const std::filesystem::path& scratchDir();

// Writes `bytes` to `path`, replacing it; aborts when the file cannot be written (the target could not test).
void writeBytes(const std::filesystem::path& path, std::string_view bytes);

// A finding: the property `what` does not hold. Never returns.
[[noreturn]] void failInvariant(const std::string& what);

}  // namespace proxycook::fuzz
