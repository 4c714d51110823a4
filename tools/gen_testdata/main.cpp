// proxycook_gen_testdata: writes proxycook's generated test data.
//
//   proxycook_gen_testdata OUT_DIR
//       boxman.gltf/.bin/.glb, boxman_offset.glb, layouts.gltf and expected/*.json into OUT_DIR (tools/gen-testdata
//       runs it on the checkout's testdata/). Byte-identical on every run.
//   proxycook_gen_testdata --big OUT.glb [--vertices N] [--joints J] [--seed S]
//       the benchmark character (defaults: 1000000 vertices, 100 joints, seed 0x1ee7c0de).
//
// Exit codes follow proxycook's: 0 success, 1 usage, 2 cannot write, 4 the generator's own exactness check failed.
#include <bit>
#include <clocale>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "characters.h"

namespace {

namespace fs = std::filesystem;
using proxycook::gen::OutputFile;

int usage(const std::string& why) {
    std::fprintf(stderr,
                 "proxycook_gen_testdata: error: %s\n"
                 "usage: proxycook_gen_testdata OUT_DIR\n"
                 "       proxycook_gen_testdata --big OUT.glb [--vertices N] [--joints J] [--seed S]\n",
                 why.c_str());
    return 1;
}

bool writeBytes(const fs::path& path, const std::string& bytes) {
    if (!proxycook::gltf_builder::writeFileBytes(path, bytes)) {
        std::fprintf(stderr, "proxycook_gen_testdata: error: %s: cannot write\n", path.string().c_str());
        return false;
    }
    return true;
}

bool parseCount(const std::string& text, long long& value) {
    try {
        std::size_t used = 0;
        value = std::stoll(text, &used, 0);
        return used == text.size() && value >= 0;
    } catch (const std::exception&) {
        return false;
    }
}

}  // namespace

int main(int argc, char** argv) {
    std::setlocale(LC_ALL, "C");
    static_assert(std::endian::native == std::endian::little, "the glTF writer packs bytes in host order");
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty()) return usage("missing OUT_DIR or --big OUT.glb");
    try {
        if (args[0] == "--big") {
            if (args.size() < 2) return usage("--big needs an output file");
            long long vertices = 1000000, joints = 100, seed = 0x1ee7c0de;
            for (std::size_t i = 2; i < args.size(); i += 2) {
                if (i + 1 >= args.size()) return usage("missing value after " + args[i]);
                long long* target = args[i] == "--vertices" ? &vertices
                                    : args[i] == "--joints" ? &joints
                                    : args[i] == "--seed"   ? &seed
                                                            : nullptr;
                if (target == nullptr) return usage("unknown option " + args[i]);
                if (!parseCount(args[i + 1], *target)) return usage("bad value for " + args[i] + ": " + args[i + 1]);
            }
            if (vertices > 100000000 || joints > 65535 || seed > 0xFFFFFFFFLL) return usage("value out of range");
            const std::string glb = proxycook::gen::makeBigCharacter(
                static_cast<int>(vertices), static_cast<int>(joints), static_cast<std::uint32_t>(seed));
            return writeBytes(args[1], glb) ? 0 : 2;
        }
        if (args.size() != 1 || args[0].starts_with("-")) return usage("expected exactly one OUT_DIR");
        const fs::path out_dir = args[0];
        std::vector<OutputFile> files = proxycook::gen::makeBoxman();
        for (OutputFile& f : proxycook::gen::makeLayouts())
            files.push_back(std::move(f));
        for (const OutputFile& f : files) {
            if (!writeBytes(out_dir / f.path, f.bytes)) return 2;
        }
        return 0;
    } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "proxycook_gen_testdata: error: %s\n", e.what());
        return 4;
    } catch (const std::invalid_argument& e) {
        return usage(e.what());
    }
}
