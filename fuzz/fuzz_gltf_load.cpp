// fuzz_gltf_load: arbitrary bytes as a .glb/.gltf file -> loadScene -> partitionBones -> buildFullHull per body.
//
// Invariants (a violation aborts, which libFuzzer reports as a crash): no crash, leak or UB anywhere; a scene that
// loads is consistent (parents/children, indices < positions, finite positions, weights >= 0); every hull that
// builds passes checkHull and contains its points.
//
// The custom mutator knows GLB: it mutates the JSON chunk's text or the BIN chunk's bytes on their own and then
// rewrites the header and chunk lengths, so most mutants get past the container checks and reach the JSON and
// accessor validation. One mutation in eight is a plain byte mutation of the whole file, which keeps the container
// checks themselves fuzzed. Inputs not starting with the GLB magic are mutated as plain bytes (.gltf JSON).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_support.h"
#include "hull/hull.h"
#include "io/gltf_container.h"
#include "io/scene.h"
#include "scene_checks.h"
#include "skin/bones.h"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

using proxycook::fuzz::failInvariant;

// Hulls of more points only cost time: the builder's behaviour on many points is fuzz_hull's job.
constexpr size_t kMaxHullPoints = 512;

uint32_t readU32(const uint8_t* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// A GLB split into its two chunks; `ok` false when the bytes are not a well-formed two-chunk (or JSON-only) GLB.
// Laxer than io's splitGlb on purpose: a BIN chunk longer than the file is cut to what is there, so that mutants
// with broken lengths still split and are mended by the join.
struct GlbParts {
    bool ok = false;
    std::string json;
    std::optional<std::string> bin;
};

GlbParts splitGlbParts(const uint8_t* data, size_t size) {
    GlbParts parts;
    if (size < 20 || readU32(data) != proxycook::gltf_container::kGlbMagic) return parts;
    const uint64_t json_length = readU32(data + 12);
    if (readU32(data + 16) != proxycook::gltf_container::kChunkJson || 20 + json_length > size) return parts;
    parts.json.assign(reinterpret_cast<const char*>(data + 20), size_t(json_length));
    const size_t bin_header = size_t(20 + json_length);
    if (bin_header + 8 <= size) {
        const uint64_t bin_length = std::min<uint64_t>(readU32(data + bin_header), size - bin_header - 8);
        parts.bin.emplace(reinterpret_cast<const char*>(data + bin_header + 8), size_t(bin_length));
    }
    parts.ok = true;
    return parts;
}

// Mutates one chunk in place with libFuzzer's own mutator, allowing it to grow by up to `room` bytes.
void mutateChunk(std::string& chunk, size_t room) {
    const size_t size = chunk.size();
    chunk.resize(size + room);
    if (chunk.empty()) return;
    const size_t new_size = LLVMFuzzerMutate(reinterpret_cast<uint8_t*>(chunk.data()), size, chunk.size());
    chunk.resize(new_size);
}

// "body 'NAME' (N points, box MIN..MAX) points {x, y, z}...": findings name the magnitudes involved, which is most of a
// hull bug's story.
std::string describeBody(const proxycook::BonePoints& body, std::span<const proxycook::Vec3> points) {
    proxycook::Aabb box;
    for (const proxycook::Vec3& p : points)
        box.add(p);
    char text[256];
    std::snprintf(text, sizeof text, " (%zu points, box %.17g %.17g %.17g .. %.17g %.17g %.17g)", points.size(),
                  box.min.x, box.min.y, box.min.z, box.max.x, box.max.y, box.max.z);
    std::string out = "body '" + body.name + "'" + text;
    if (points.size() <= 16) {  // small enough to paste into a hull unit test
        out += " points";
        for (const proxycook::Vec3& p : points) {
            std::snprintf(text, sizeof text, " {%.17g, %.17g, %.17g}", p.x, p.y, p.z);
            out += text;
        }
    }
    return out;
}

void checkBodies(const proxycook::Partition& partition) {
    for (const proxycook::BonePoints& body : partition.bodies) {
        const size_t count = std::min(body.points.size(), kMaxHullPoints);
        const std::span<const proxycook::Vec3> points(body.points.data(), count);
        auto hull = proxycook::buildFullHull(points);
        if (!hull) continue;
        // The same audit buildHull applies, with its tolerance.
        std::vector<proxycook::Warning> warnings;
        proxycook::HullReport report;
        auto audited = proxycook::buildHull(points, proxycook::HullSettings{}, warnings, report);
        if (!audited)
            failInvariant("buildFullHull succeeded but buildHull(Full) failed on " + describeBody(body, points) + ": " +
                          audited.error().message());
        if (auto s = proxycook::checkHull(*hull, report.check_tolerance); !s)
            failInvariant("full hull of " + describeBody(body, points) + " fails checkHull: " + s.error().message());
        if (proxycook::measureContainment(*hull, points, report.check_tolerance).points_outside != 0)
            failInvariant("full hull of " + describeBody(body, points) + " leaves input points outside");
    }
}

}  // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
    std::minstd_rand rng(seed);
    GlbParts parts = splitGlbParts(data, size);
    if (!parts.ok || rng() % 8 == 0) return LLVMFuzzerMutate(data, size, max_size);
    const size_t bin_size = parts.bin ? parts.bin->size() : 0;
    const size_t overhead = 20 + (parts.bin ? 8 : 0) + 6;  // header, chunk headers, padding
    if (max_size <= overhead + parts.json.size() + bin_size) return LLVMFuzzerMutate(data, size, max_size);
    const size_t room = max_size - overhead - parts.json.size() - bin_size;
    switch (rng() % 4) {
        case 0:  // BIN only (accessor data, Draco streams)
            if (parts.bin) {
                mutateChunk(*parts.bin, room);
                break;
            }
            [[fallthrough]];
        case 1:
        case 2:  // JSON text, the richer half
            mutateChunk(parts.json, room);
            break;
        default:  // both
            mutateChunk(parts.json, room / 2);
            if (parts.bin) mutateChunk(*parts.bin, room - room / 2);
            break;
    }
    // The lengths rewritten, chunks padded to 4 bytes (JSON with spaces, BIN with zeros) as the spec requires.
    const std::string out = proxycook::gltf_container::joinGlb(parts.json, parts.bin);
    if (out.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
    std::memcpy(data, out.data(), out.size());
    return out.size();
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::filesystem::path& dir = proxycook::fuzz::scratchDir();
    const bool glb = size > 0 && data[0] == 'g';
    const std::filesystem::path path = dir / (glb ? "input.glb" : "input.gltf");
    // Only one input file at a time: a uri naming the other must not see a previous input (reproducibility).
    std::error_code ec;
    std::filesystem::remove(dir / (glb ? "input.gltf" : "input.glb"), ec);
    proxycook::fuzz::writeBytes(path, std::string_view(reinterpret_cast<const char*>(data), size));

    auto scene = proxycook::loadScene(path.string());
    if (!scene) return 0;
    proxycook::fuzz::checkScene(*scene);
    auto partition = proxycook::partitionBones(*scene, proxycook::PartitionSettings{});
    if (!partition) return 0;
    checkBodies(*partition);
    return 0;
}
