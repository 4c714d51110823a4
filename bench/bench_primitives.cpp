// Primitive fit time against the full hull (issue 16, "fit time per body (goal: a whole character's primitives
// faster than its full hulls)") and how tight each primitive is, on every corpus character.
//
// Each model is cooked in-process (cookScene, --hull full, keeping each body's points in its joint frame). For every
// body: the full hull (buildFullHull of the body's points) and each primitive fit as cook calls it (fitPrimitive with
// the body's points, its full hull handed in and the bone direction, towards its first child body's bind origin, as
// the preferred axis). Times are the thread's CPU time, the MINIMUM over repeated runs (robust on a shared
// machine: noise only adds); each run repeats a call until 5 ms have passed. Per model and shape it prints the
// total over the bodies of the per-body fit time and of the full-hull time (ms), their ratio, and the mean and
// worst (largest) primitive volume over the full hull's volume. Every fit's containment of every point is checked
// (measurePrimitiveContainment at primitiveContainmentTolerance); a point outside is reported and makes the exit
// status 1.
//
//   bench_primitives [--corpus DIR] [--runs N] [--model TEXT] [--shape NAME] [--dump FILE] [--compare FILE]
//   --corpus DIR    the corpus (default: $PROXYCOOK_CORPUS, else ../shared/corpus beside the source tree)
//   --runs N        runs per timing (default 3; 0: fit once, no timing)
//   --model TEXT    only models whose path contains TEXT; --shape NAME: only that primitive (e.g. capsule)
//   --dump FILE     write every body's volumes, one line "model body shape volume", for a later --compare
//   --compare FILE  list every body whose volume is above the one in FILE (a looser shape) by more than the
//                   tolerance, and count the tighter ones; exit status 1 when any is looser
//   --tolerance X   the relative volume change --compare counts as looser or tighter (default 1e-12)
// Other arguments are ignored (tools/bench passes its own). Exit 0 when the corpus folder is absent (it says so).
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "cook/cook.h"
#include "hull/hull.h"
#include "hull/primitives.h"
#include "io/scene.h"

#ifndef PROXYCOOK_SOURCE_DIR
#define PROXYCOOK_SOURCE_DIR "."
#endif
#ifndef PROXYCOOK_CORPUS_DIR
#define PROXYCOOK_CORPUS_DIR PROXYCOOK_SOURCE_DIR "/../shared/corpus"
#endif

namespace {

namespace fs = std::filesystem;
using namespace proxycook;

// The calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID), not wall clock: on a shared machine the time the
// thread waits for a core does not count (the wall clock of a fit doubled under a load of 4 on 2 cores).
double nowMs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// The least over `runs` runs of the mean time of one call, each run repeating the call for at least 5 ms.
template <typename F>
double timeMs(int runs, F f) {
    if (runs == 0) return 0;  // --runs 0: no timing (e.g. to count instructions of the fits alone)
    double best = HUGE_VAL;
    for (int r = 0; r < runs; ++r) {
        int calls = 0;
        const double start = nowMs();
        double now = start;
        do {
            f();
            ++calls;
            now = nowMs();
        } while (now - start < 5);
        best = std::min(best, (now - start) / calls);
    }
    return best;
}

// One file per character: the binary glTF where there is one, every AssetGenerator skin file.
std::vector<fs::path> corpusModels(const fs::path& corpus) {
    std::vector<fs::path> out;
    for (const char* rel :
         {"CesiumMan/glTF-Binary/CesiumMan.glb", "Fox/glTF-Binary/Fox.glb", "RiggedFigure/glTF-Binary/RiggedFigure.glb",
          "RiggedSimple/glTF-Binary/RiggedSimple.glb", "Xbot/Xbot.glb", "SimpleSkin/glTF-Embedded/SimpleSkin.gltf"})
        if (fs::exists(corpus / rel)) out.push_back(corpus / rel);
    std::vector<fs::path> generated;
    std::error_code ec;
    if (fs::is_directory(corpus / "AssetGenerator", ec))
        for (const auto& entry : fs::recursive_directory_iterator(corpus / "AssetGenerator", ec))
            if (entry.is_regular_file() && entry.path().extension() == ".gltf") generated.push_back(entry.path());
    std::sort(generated.begin(), generated.end());
    out.insert(out.end(), generated.begin(), generated.end());
    return out;
}

// As cook's boneDirection: towards the bind origin of the first child body, in this body's joint frame.
std::optional<Vec3> boneDirection(const ProxyDocument& doc, size_t index) {
    Mat4 inverse_bind;
    if (!invertAffine(doc.bodies[index].bind_pose, inverse_bind)) return std::nullopt;
    for (const ProxyBody& child : doc.bodies) {
        if (child.parent != static_cast<int>(index)) continue;
        const Vec3 d = transformPoint(inverse_bind, transformPoint(child.bind_pose, Vec3{}));
        if (isFinite(d) && length(d) > 0) return d;
    }
    return std::nullopt;
}

struct Row {
    double fit_ms = 0, hull_ms = 0;
    double ratio_sum = 0, ratio_max = 0;
    int bodies = 0;
};

}  // namespace

int main(int argc, char** argv) {
    fs::path corpus = std::getenv("PROXYCOOK_CORPUS") ? std::getenv("PROXYCOOK_CORPUS") : PROXYCOOK_CORPUS_DIR;
    int runs = 3;
    std::string dump, compare, only_model, only_shape;
    double tolerance = 1e-12;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        const bool has_value = i + 1 < argc;
        if (arg == "--corpus" && has_value)
            corpus = argv[++i];
        else if (arg == "--runs" && has_value)
            runs = std::max(0, std::atoi(argv[++i]));
        else if (arg == "--model" && has_value)
            only_model = argv[++i];
        else if (arg == "--shape" && has_value)
            only_shape = argv[++i];
        else if (arg == "--dump" && has_value)
            dump = argv[++i];
        else if (arg == "--compare" && has_value)
            compare = argv[++i];
        else if (arg == "--tolerance" && has_value)
            tolerance = std::atof(argv[++i]);
        else
            std::fprintf(stderr, "bench_primitives: ignoring argument %s\n", arg.c_str());
    }
    std::error_code ec;
    if (!fs::is_directory(corpus, ec)) {
        std::printf("corpus folder %s not found: nothing measured (pass --corpus DIR)\n", corpus.c_str());
        return 0;
    }
    const PrimitiveType types[] = {PrimitiveType::Sphere, PrimitiveType::Box, PrimitiveType::Capsule,
                                   PrimitiveType::TaperedCapsule};
    std::map<std::tuple<std::string, std::string, std::string>, double> volumes;  // (model, body, shape)
    int failures = 0;
    std::printf("%-34s %-16s %6s %10s %10s %7s %9s %9s\n", "model", "shape", "bodies", "fit ms/b", "hull ms/b",
                "fit/hull", "mean V/H", "worst V/H");
    for (const fs::path& path : corpusModels(corpus)) {
        const std::string model = fs::relative(path, corpus).generic_string();
        if (model.find(only_model) == std::string::npos) continue;
        auto scene = loadScene(path.string());
        if (!scene) {
            std::printf("%-34s skipped: %s\n", model.c_str(), scene.error().what.c_str());
            continue;
        }
        CookSettings settings;
        settings.keep_points = true;
        settings.jobs = 1;
        settings.coverage = CoverageMode::Never;
        auto doc = cookScene(*scene, settings);
        if (!doc) {
            std::printf("%-34s skipped: %s\n", model.c_str(), doc.error().what.c_str());
            continue;
        }
        Row rows[4];
        double hull_total = 0;
        int bodies = 0;
        for (size_t b = 0; b < doc->bodies.size(); ++b) {
            const ProxyBody& body = doc->bodies[b];
            const std::vector<Vec3>& pts = body.points;
            auto hull = buildFullHull(pts);
            if (!hull) continue;
            const double hull_volume = hullVolume(*hull);
            const double hull_ms = timeMs(runs, [&] { (void)buildFullHull(pts); });
            hull_total += hull_ms;
            ++bodies;
            PrimitiveFitOptions options;
            options.preferred_axis = boneDirection(*doc, b);
            options.full_hull = &*hull;
            for (int t = 0; t < 4; ++t) {
                if (!only_shape.empty() && only_shape != primitiveTypeName(types[t])) continue;
                auto fit = fitPrimitive(types[t], pts, options);
                if (!fit) {
                    std::printf("%s %s %s: fit failed: %s\n", model.c_str(), body.name.c_str(),
                                primitiveTypeName(types[t]), fit.error().what.c_str());
                    ++failures;
                    continue;
                }
                const PrimitiveContainment c =
                    measurePrimitiveContainment(*fit, pts, primitiveContainmentTolerance(pts));
                if (c.points_outside > 0) {
                    std::printf("%s %s %s: %d points outside (up to %.3g)\n", model.c_str(), body.name.c_str(),
                                primitiveTypeName(types[t]), c.points_outside, c.max_outside_distance);
                    ++failures;
                }
                const double v = primitiveVolume(*fit);
                volumes[{model, body.name + "#" + std::to_string(b), primitiveTypeName(types[t])}] = v;
                Row& row = rows[t];
                row.fit_ms += timeMs(runs, [&] { (void)fitPrimitive(types[t], pts, options); });
                row.hull_ms += hull_ms;
                row.ratio_sum += v / hull_volume;
                row.ratio_max = std::max(row.ratio_max, v / hull_volume);
                ++row.bodies;
            }
        }
        (void)hull_total;
        for (int t = 0; t < 4; ++t) {
            const Row& row = rows[t];
            if (row.bodies == 0) continue;
            std::printf("%-34s %-16s %6d %10.4f %10.4f %7.2f %9.4f %9.4f\n", model.c_str(), primitiveTypeName(types[t]),
                        row.bodies, row.fit_ms / row.bodies, row.hull_ms / row.bodies, row.fit_ms / row.hull_ms,
                        row.ratio_sum / row.bodies, row.ratio_max);
        }
        std::fflush(stdout);
        (void)bodies;
    }
    if (!dump.empty()) {
        std::ofstream out(dump);
        out.precision(17);
        for (const auto& [key, v] : volumes)
            out << std::get<0>(key) << ' ' << std::get<1>(key) << ' ' << std::get<2>(key) << ' ' << v << '\n';
    }
    if (!compare.empty()) {
        std::ifstream in(compare);
        std::string line;
        int looser = 0, tighter = 0, equal = 0, missing = 0;
        double worst_loss = 0, best_gain = 0;
        while (std::getline(in, line)) {
            std::istringstream s(line);
            std::string m, b, t;
            double before = 0;
            if (!(s >> m >> b >> t >> before)) continue;
            auto it = volumes.find({m, b, t});
            if (it == volumes.end()) {
                ++missing;
                continue;
            }
            const double rel = (it->second - before) / before;
            if (rel > tolerance) {
                ++looser;
                worst_loss = std::max(worst_loss, rel);
                std::printf("LOOSER %s %s %s: %.17g -> %.17g (%+.3g%%)\n", m.c_str(), b.c_str(), t.c_str(), before,
                            it->second, 100 * rel);
            } else if (rel < -tolerance) {
                ++tighter;
                best_gain = std::min(best_gain, rel);
            } else {
                ++equal;
            }
        }
        std::printf("compared with %s: %d looser (worst %+.3g%%), %d tighter (best %+.3g%%), %d equal, %d missing\n",
                    compare.c_str(), looser, 100 * worst_loss, tighter, 100 * best_gain, equal, missing);
        if (looser > 0) failures += looser;
    }
    return failures > 0 ? 1 : 0;
}
