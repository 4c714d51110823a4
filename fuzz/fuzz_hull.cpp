// fuzz_hull: bytes -> settings + a point set (raw doubles with NaN/Inf, float32 or a small integer lattice full of
// coplanar and collinear runs) -> buildFullHull, then buildHull in Full, Simplified and Planes mode.
//
// Invariants (abort = finding): no crash or UB; when buildFullHull succeeds, the hull passes checkHull and no input
// point lies outside it (the audit tolerance of HullReport), and buildHull(Full) succeeds too; a simplified hull
// passes checkHull and its vertices lie inside the full hull; a plane hull passes checkHull and contains every
// input point.
//
// Which budgeted builders run is chosen by flag bits 0x08 and 0x80 (both clear: all of them, as every input did
// before the split; 0x08: the audited full hull only; 0x80: simplified; both: planes). buildFullHull always runs as
// the reference. One builder per input instead of four makes an execution about three times cheaper, which is what
// lets a 10-million-execution campaign fit; the saved regressions keep reproducing because the full hull, where
// their bugs were, is built and checked in every mode.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "../tests/hull/point_set_generator.h"
#include "fuzz_support.h"
#include "hull/budget_hulls.h"  // detail::hullCheckTolerance, the tolerance buildHull audits with
#include "hull/hull.h"

namespace {

using proxycook::HullMode;
using proxycook::Vec3;
using proxycook::fuzz::failInvariant;

// Enough for rich combinatorics (every saved regression has at most 60 points), small enough for thousands of runs a
// second.
constexpr size_t kMaxPoints = 96;

double readCoordinate(FuzzedDataProvider& in, int encoding, double scale, Vec3 offset, int axis) {
    switch (encoding) {
        case 0: {  // raw IEEE doubles: NaN, Inf, subnormals, huge and tiny magnitudes
            const uint64_t bits = in.ConsumeIntegral<uint64_t>();
            double v;
            std::memcpy(&v, &bits, sizeof v);
            return v;
        }
        case 1: {  // float32, as glTF stores positions
            const uint32_t bits = in.ConsumeIntegral<uint32_t>();
            float v;
            std::memcpy(&v, &bits, sizeof v);
            return double(v);
        }
        default:  // a lattice of -8..7 steps: many exactly coplanar faces and duplicate points, then scaled/offset
            return double(int(in.ConsumeIntegral<uint8_t>() & 15) - 8) * scale + offset[axis];
    }
}

void requireInside(const proxycook::ConvexHull& hull, std::span<const Vec3> points, double tolerance,
                   const std::string& what) {
    const proxycook::HullContainment c = proxycook::measureContainment(hull, points, tolerance);
    if (c.points_outside != 0)
        failInvariant(what + ": " + std::to_string(c.points_outside) + " points outside, the farthest by " +
                      std::to_string(c.max_outside_distance) + " (tolerance " + std::to_string(tolerance) + ")");
}

// Generated mode (first byte 0x47, 'G'): a real-looking float32 point set from tests/hull/point_set_generator.h
// (seeded by the next 8 bytes, at most 8..519 points), run through one of issue 11's modes and budgets. Every
// builder must return a checked hull or a documented degenerate status; full and plane hulls contain every point.
int runGeneratedSet(FuzzedDataProvider& in) {
    const uint64_t seed = in.ConsumeIntegral<uint64_t>();
    const size_t max_points = 8 + in.ConsumeIntegral<uint16_t>() % 512;
    const int choice = in.ConsumeIntegral<uint8_t>();
    const proxycook::testgen::PointSet set = proxycook::testgen::generatePointSet(seed, max_points);
    static const int kSimplified[] = {4, 5, 6, 8, 12, 16, 24, 32, 48, 64, 100, 256};
    static const int kPlanes[] = {4, 5, 6, 8, 12, 16, 34, 64};
    static const proxycook::Engine kEngines[] = {proxycook::Engine::PhysX, proxycook::Engine::PhysXGpu,
                                                 proxycook::Engine::Jolt, proxycook::Engine::Bullet,
                                                 proxycook::Engine::Unity};
    proxycook::HullSettings settings;
    const int which = choice % 27;
    if (which >= 1 && which <= 12) settings.mode = HullMode::Simplified, settings.max_vertices = kSimplified[which - 1];
    if (which >= 13 && which <= 20) settings.mode = HullMode::Planes, settings.max_planes = kPlanes[which - 13];
    if (which == 21) settings.quantize_planes = 64;
    if (which >= 22) settings.engine = kEngines[which - 22];
    std::vector<proxycook::Warning> warnings;
    proxycook::HullReport report;
    auto hull = proxycook::buildHull(set.points, settings, warnings, report);
    if (!hull) {
        const auto status = proxycook::hullStatusOf(hull.error());
        if (!status || !proxycook::hullStatusIsDegenerate(*status))
            failInvariant(set.name + " mode " + std::to_string(which) + ": " + hull.error().code + ": " +
                          hull.error().what);
        return 0;
    }
    if (auto s = proxycook::checkHull(*hull, report.check_tolerance); !s)
        failInvariant(set.name + " mode " + std::to_string(which) + " fails checkHull: " + s.error().message());
    if (proxycook::hullIsFlat(*hull)) failInvariant(set.name + " mode " + std::to_string(which) + ": flat hull");
    if (report.mode_used != HullMode::Simplified && settings.mode != HullMode::Simplified)
        requireInside(*hull, set.points, report.check_tolerance, set.name + " mode " + std::to_string(which));
    return 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    FuzzedDataProvider in(data, size);
    if (size >= 1 && data[0] == 0x47) {
        in.ConsumeIntegral<uint8_t>();
        return runGeneratedSet(in);
    }
    const uint8_t flags = in.ConsumeIntegral<uint8_t>();
    const int encoding = flags % 3;
    const int max_vertices = 4 + in.ConsumeIntegral<uint8_t>() % 61;
    const int max_planes = 4 + in.ConsumeIntegral<uint8_t>() % 29;
    const double tolerance = (flags & 0x10) ? double(in.ConsumeIntegral<uint8_t>()) / 256.0 : 0.0;
    const int quantize = (flags & 0x20) ? 1 + in.ConsumeIntegral<uint8_t>() : 0;
    // Lattice scale 2^-30 .. 2^30 and an offset far from the origin exercise the local-origin arithmetic.
    const double scale = std::ldexp(1.0, int(in.ConsumeIntegral<uint8_t>() % 61) - 30);
    const Vec3 offset = (flags & 0x40) ? Vec3{12345.0, -67890.5, 1e7} : Vec3{};

    std::vector<Vec3> points;
    while (in.remaining_bytes() > 0 && points.size() < kMaxPoints) {
        Vec3 p;
        for (int axis = 0; axis < 3; ++axis)
            p[axis] = readCoordinate(in, encoding, scale, offset, axis);
        points.push_back(p);
    }

    // PROXYCOOK_FUZZ_DUMP=1 prints the decoded point set (hex floats, exact) and mode, to turn a finding into a test.
    static const bool dump = std::getenv("PROXYCOOK_FUZZ_DUMP") != nullptr;
    if (dump) {
        std::fprintf(stderr, "flags 0x%02x max_vertices %d max_planes %d tolerance %a quantize %d, %zu points:\n",
                     flags, max_vertices, max_planes, tolerance, quantize, points.size());
        for (const Vec3& p : points)
            std::fprintf(stderr, "{%a, %a, %a},\n", p.x, p.y, p.z);
    }

    const int selection = ((flags >> 3) & 1) | ((flags >> 6) & 2);
    const bool run_audited_full = selection == 0 || selection == 1;
    const bool run_simplified = selection == 0 || selection == 2;
    const bool run_planes = selection == 0 || selection == 3;

    auto full = proxycook::buildFullHull(points);
    const double check_tolerance = proxycook::detail::hullCheckTolerance(points);
    if (full) {
        if (auto s = proxycook::checkHull(*full, check_tolerance); !s)
            failInvariant("full hull fails checkHull: " + s.error().message());
        requireInside(*full, points, check_tolerance, "full hull");
        if (run_audited_full) {
            std::vector<proxycook::Warning> warnings;
            proxycook::HullReport report;
            auto audited = proxycook::buildHull(points, proxycook::HullSettings{}, warnings, report);
            if (!audited)
                failInvariant("buildFullHull succeeded but buildHull(Full) failed: " + audited.error().message());
            if (report.check_tolerance != check_tolerance) failInvariant("buildHull(Full) used another tolerance");
        }
    }

    for (HullMode mode : {HullMode::Simplified, HullMode::Planes}) {
        if (!(mode == HullMode::Simplified ? run_simplified : run_planes)) continue;
        proxycook::HullSettings settings;
        settings.mode = mode;
        settings.max_vertices = max_vertices;
        settings.max_planes = max_planes;
        settings.tolerance = tolerance;
        settings.quantize_planes = quantize;
        std::vector<proxycook::Warning> warnings;
        proxycook::HullReport report;
        auto hull = proxycook::buildHull(points, settings, warnings, report);
        if (!hull) continue;
        const char* name = mode == HullMode::Simplified ? "simplified hull" : "plane hull";
        if (!full)
            failInvariant(std::string(name) + " succeeded where the full hull failed: " + full.error().message());
        if (auto s = proxycook::checkHull(*hull, report.check_tolerance); !s)
            failInvariant(std::string(name) + " fails checkHull: " + s.error().message());
        if (quantize != 0) continue;  // snapped planes move vertices outward by design
        if (mode == HullMode::Simplified)
            requireInside(*full, hull->vertices, check_tolerance, "simplified hull vertices vs the full hull");
        if (mode == HullMode::Planes) requireInside(*hull, points, report.check_tolerance, "plane hull");
    }
    return 0;
}
