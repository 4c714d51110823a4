// fuzz_draco_seeds OUT_DIR: writes fuzz_draco seed inputs (variant byte + Draco stream) made by our own encoder,
// so the corpus holds streams Draco's decoder fully accepts: closed and open meshes, lossless and quantised.
// Each seed is also wrapped the way fuzz_draco wraps it and loaded: a seed that does not load is an error (exit 1),
// since seeds are meant to reach the decoded-primitive code.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "draco_glb.h"
#include "io/draco_encode.h"
#include "io/scene.h"

namespace {

struct SeedMesh {
    const char* name;
    std::vector<float> positions;
    std::vector<uint32_t> indices;
};

bool writeFile(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    return bool(out);
}

bool writeSeed(const std::filesystem::path& path, uint8_t variant, const std::string& payload) {
    if (!writeFile(path, std::string(1, char(variant)) + payload)) {
        std::fprintf(stderr, "cannot write %s\n", path.c_str());
        return false;
    }
    const std::filesystem::path glb = path.string() + ".check.glb";
    const bool written = writeFile(glb, proxycook::fuzz::makeDracoGlb(variant, payload));
    auto scene = written ? proxycook::loadScene(glb.string()) : proxycook::Result<proxycook::Scene>(proxycook::Error{});
    std::filesystem::remove(glb);
    if (!scene) {
        std::fprintf(stderr, "seed %s does not load: %s\n", path.c_str(), scene.error().message().c_str());
        return false;
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: fuzz_draco_seeds OUT_DIR\n");
        return 1;
    }
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    const std::vector<SeedMesh> meshes = {
        {"tetra", {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}},
        {"cube",
         {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1},
         {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7}},
        {"open_quad", {0, 0, 0, 2, 0, 0, 2, 3, 0, 0, 3, 0.5f}, {0, 1, 2, 0, 2, 3}},
    };
    const int bits[] = {0, 8, 14};
    for (const SeedMesh& mesh : meshes)
        for (int b : bits) {
            auto encoded = proxycook::encodeDracoTriangles(mesh.positions, mesh.indices, b);
            if (!encoded) {
                std::fprintf(stderr, "%s: %s\n", mesh.name, encoded.error().message().c_str());
                return 1;
            }
            const uint8_t id = uint8_t((encoded->position_attribute_id & 3) << 2);
            const std::string stem = std::string(mesh.name) + "_bits" + std::to_string(b);
            // UNSIGNED_INT indices; and the rigid-attachment variant with UNSIGNED_SHORT indices.
            if (!writeSeed(dir / (stem + "_u32"), uint8_t(id | 2), encoded->bytes) ||
                !writeSeed(dir / (stem + "_u16_attached"), uint8_t(id | 1 | 32), encoded->bytes))
                return 1;
        }
    return 0;
}
