#include "fuzz_support.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include <unistd.h>

namespace proxycook::fuzz {
namespace {

bool scratch_made = false;  // so failInvariant removes the folder only when there is one

std::filesystem::path makeScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "proxycook-fuzz-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) failInvariant("cannot create a scratch folder from " + pattern);
    return pattern;
}

void removeScratchDir() {
    std::error_code ec;  // best effort: a leftover folder in the temp dir is harmless
    std::filesystem::remove_all(scratchDir(), ec);
}

}  // namespace

const std::filesystem::path& scratchDir() {
    static const std::filesystem::path dir = [] {
        std::filesystem::path made = makeScratchDir();
        scratch_made = true;
        std::atexit(removeScratchDir);
        return made;
    }();
    return dir;
}

void writeBytes(const std::filesystem::path& path, std::string_view bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) failInvariant("cannot write the fuzz input to " + path.string());
}

void failInvariant(const std::string& what) {
    std::fprintf(stderr, "proxycook fuzz invariant broken: %s\n", what.c_str());
    std::fflush(stderr);
    if (scratch_made) removeScratchDir();  // abort() skips atexit; libFuzzer keeps its own copy of the input
    std::abort();
}

}  // namespace proxycook::fuzz
