// Volume kept by vertex-budgeted hulls on every bone of the real corpus (issue 11, "Measured, in the note"):
// proxycook's simplified hull (buildHull, HullMode::Simplified) at N = 8, 16, 32, 64 and 256 vertices against the
// exact full hull, next to Melax's HullLibrary (Bullet LinearMath, double precision, the talk's own algorithm) at the
// same budget and, at 256, Jolt's own reduction (ConvexHullShape keeps at most 256 vertices;
// bench/jolt_simplified_volume.mjs runs it through the npm package jolt-physics).
//
// Steps: every .gltf/.glb under the corpus is cooked with `proxycook cook --hull full` (models without a skin have
// no bones and are listed as skipped); each body's full hull vertices (bodies[i].shapes[0].vertices, joint frame,
// model units) are the input of all three reducers, which is what they would see (a reducer keeps only hull
// vertices anyway; on CesiumMan's neck at 256 and torso at 16 the kept fraction equals what `cook --hull simplified`
// reports from all the bone's points). Only bodies with more full-hull vertices than N are measured at N (the others
// keep everything). Every volume is measured alike: the exact full hull (buildFullHull) of a result's vertex set, its
// hullVolume, divided by the body's full hull volume. Jolt's vertices come back as float32 and are matched to the
// nearest input vertex (the script reports the largest snap), so Jolt's choice is measured at our exact coordinates.
// "ours < peer" counts a body when ours keeps less volume than the peer by more than 1e-12 of the full volume.
//
//   bench_simplified_corpus [--corpus DIR] [--cooked DIR] [--proxycook PATH] [--node PATH] [--jolt FILE]
//                           [--no-jolt] [--no-per-model] [--keep]
//   --corpus DIR     models to cook (default: $PROXYCOOK_CORPUS, else the PROXYCOOK_CORPUS_DIR cache entry, which
//                    defaults to ../shared/corpus beside the source tree)
//   --cooked DIR     use the *.json already cooked in DIR (full hulls) instead of cooking
//   --proxycook PATH the proxycook binary (default: the one this tree builds)
//   --jolt FILE      Jolt's kept vertices, as printed by bench/jolt_simplified_volume.mjs (default: run it)
//   --no-jolt        leave Jolt out; --no-per-model: only the summary; --keep: keep the temporary folder
// Other arguments (tools/bench passes its own to every benchmark) are ignored. Exit 0 when the tables were made
// (whatever they show) or when the corpus folder is absent (it says so), 1 on a missing proxycook binary or an
// unreadable file.
#include <LinearMath/btConvexHull.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hull/hull.h"

#ifndef PROXYCOOK_BINARY
#define PROXYCOOK_BINARY "proxycook"
#endif
#ifndef PROXYCOOK_SOURCE_DIR
#define PROXYCOOK_SOURCE_DIR "."
#endif
#ifndef PROXYCOOK_CORPUS_DIR
#define PROXYCOOK_CORPUS_DIR PROXYCOOK_SOURCE_DIR "/../shared/corpus"
#endif

namespace {

namespace fs = std::filesystem;
using proxycook::Vec3;
using Cloud = std::vector<Vec3>;
using Json = nlohmann::json;

constexpr int kBudgets[] = {8, 16, 32, 64, 256};
constexpr int kBudgetCount = static_cast<int>(sizeof kBudgets / sizeof kBudgets[0]);
constexpr int kJoltLimit = 256;  // Jolt's ConvexHullShape keeps at most this many vertices
constexpr double kTie = 1e-12;   // relative volume difference below which two results count as equal

const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string shellQuote(const std::string& s) {
    std::string out = "'";
    for (char c : s) {
        if (c == '\'')
            out += "'\\''";
        else
            out += c;
    }
    return out + "'";
}

// Volume of the exact full hull of a vertex set; NaN when it has none (fewer than 4 points, flat, ...).
double hullVolumeOf(const Cloud& vertices) {
    if (vertices.size() < 4) return kNaN;
    const auto hull = proxycook::buildFullHull(vertices);
    return hull ? proxycook::hullVolume(*hull) : kNaN;
}

// Melax's HullLibrary with a vertex limit; its output vertices (input points), empty on failure.
Cloud runHullLibrary(const Cloud& points, int max_vertices) {
    std::vector<btVector3> bt;
    bt.reserve(points.size());
    for (const Vec3& p : points)
        bt.emplace_back(p.x, p.y, p.z);
    HullDesc desc(QF_TRIANGLES, static_cast<unsigned>(bt.size()), bt.data());
    desc.mMaxVertices = static_cast<unsigned>(max_vertices);
    HullLibrary library;
    HullResult result;
    Cloud out;
    if (library.CreateConvexHull(desc, result) == QE_OK) {
        for (unsigned i = 0; i < result.mNumOutputVertices; ++i) {
            const btVector3& v = result.m_OutputVertices[i];
            out.push_back({v.x(), v.y(), v.z()});
        }
    }
    library.ReleaseResult(result);
    return out;
}

struct Measure {
    double fraction = kNaN;  // volume kept / full hull volume; NaN = no result
    int vertices = 0;
    std::string error;
};

struct BodyRow {
    std::string model;
    std::string body;
    int full_vertices = 0;
    double full_volume = 0;
    Measure ours[kBudgetCount];
    Measure bullet[kBudgetCount];
    std::optional<Measure> jolt;  // at kJoltLimit, when the body has more vertices and Jolt ran
};

struct Stat {
    int count = 0;
    double sum = 0;
    double worst = kNaN;
    std::string worst_body;
    void add(double fraction, const std::string& who) {
        if (std::isnan(fraction)) return;
        ++count;
        sum += fraction;
        if (std::isnan(worst) || fraction < worst) {
            worst = fraction;
            worst_body = who;
        }
    }
    std::string mean() const { return format(count ? sum / count : kNaN); }
    std::string min() const { return format(worst); }
    static std::string format(double v) {
        if (std::isnan(v)) return "n/a";
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.6f", v);
        return buffer;
    }
};

// Jolt's kept vertex indices per (cooked file name, body index).
using JoltKept = std::map<std::pair<std::string, int>, std::pair<std::vector<int>, std::string>>;

bool readJson(const fs::path& path, Json& out) {
    std::ifstream in(path);
    if (!in) return false;
    out = Json::parse(in, nullptr, false);
    return !out.is_discarded();
}

struct Options {
    fs::path corpus = std::getenv("PROXYCOOK_CORPUS") ? std::getenv("PROXYCOOK_CORPUS") : PROXYCOOK_CORPUS_DIR;
    fs::path cooked;
    std::string proxycook = PROXYCOOK_BINARY;
    std::string node = "node";
    fs::path jolt;
    bool use_jolt = true;
    bool per_model = true;
    bool keep = false;
};

}  // namespace

int main(int argc, char** argv) {
    Options options;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        const bool has_value = i + 1 < argc;
        if (arg == "--corpus" && has_value)
            options.corpus = argv[++i];
        else if (arg == "--cooked" && has_value)
            options.cooked = argv[++i];
        else if (arg == "--proxycook" && has_value)
            options.proxycook = argv[++i];
        else if (arg == "--node" && has_value)
            options.node = argv[++i];
        else if (arg == "--jolt" && has_value)
            options.jolt = argv[++i];
        else if (arg == "--no-jolt")
            options.use_jolt = false;
        else if (arg == "--no-per-model")
            options.per_model = false;
        else if (arg == "--keep")
            options.keep = true;
        else
            std::fprintf(stderr, "bench_simplified_corpus: ignoring argument %s\n", arg.c_str());
    }

    // 1. Cooked full hulls: (model label, cooked JSON path).
    std::vector<std::pair<std::string, fs::path>> cooked;
    std::vector<std::pair<std::string, std::string>> skipped;  // model, first line of proxycook's error
    // Everything this run writes (cooked files, Jolt's output) goes to a fresh temporary folder.
    std::string pattern = (fs::temp_directory_path() / "proxycook-corpus-XXXXXX").string();
    if (!mkdtemp(pattern.data())) {
        std::perror("bench_simplified_corpus: mkdtemp");
        return 1;
    }
    const fs::path work = pattern;
    const auto finish = [&](int code) {
        std::error_code ec;
        if (options.keep)
            std::printf("\n(temporary files kept in %s)\n", work.c_str());
        else
            fs::remove_all(work, ec);
        return code;
    };
    if (!options.cooked.empty()) {
        std::error_code ec;
        for (const auto& entry : fs::directory_iterator(options.cooked, ec))
            if (entry.path().extension() == ".json") cooked.emplace_back(entry.path().stem().string(), entry.path());
        if (ec) {
            std::fprintf(stderr, "bench_simplified_corpus: cannot list %s: %s\n", options.cooked.c_str(),
                         ec.message().c_str());
            return finish(1);
        }
    } else {
        std::error_code ec;
        if (!fs::is_directory(options.corpus, ec)) {
            std::printf("corpus folder %s not found: nothing measured (pass --corpus DIR)\n", options.corpus.c_str());
            return finish(0);
        }
        if (!fs::exists(options.proxycook)) {
            std::fprintf(stderr, "bench_simplified_corpus: no proxycook binary at %s (pass --proxycook PATH)\n",
                         options.proxycook.c_str());
            return finish(1);
        }
        std::vector<fs::path> models;
        for (const auto& entry : fs::recursive_directory_iterator(options.corpus, ec)) {
            const std::string ext = entry.path().extension().string();
            if (entry.is_regular_file() && (ext == ".gltf" || ext == ".glb")) models.push_back(entry.path());
        }
        std::sort(models.begin(), models.end());
        int serial = 0;
        for (const fs::path& model : models) {
            const std::string label = fs::relative(model, options.corpus).generic_string();
            const fs::path out = work / (std::to_string(serial) + "-" + model.stem().string() + ".json");
            const fs::path err = work / (std::to_string(serial++) + ".err");
            const std::string command = shellQuote(options.proxycook) + " cook " + shellQuote(model.string()) + " -o " +
                                        shellQuote(out.string()) + " --hull full --jobs 1 >/dev/null 2>" +
                                        shellQuote(err.string());
            if (std::system(command.c_str()) == 0) {
                cooked.emplace_back(label, out);
            } else {
                std::ifstream in(err);
                std::string line;
                std::getline(in, line);
                const std::string prefix = model.string() + ": ";
                if (const size_t at = line.find(prefix); at != std::string::npos)
                    line = line.substr(at + prefix.size());
                skipped.emplace_back(label, line);
            }
        }
    }
    std::sort(cooked.begin(), cooked.end());

    // 2. Jolt's reduction of the same files.
    JoltKept jolt_kept;
    std::string jolt_note;
    if (options.use_jolt) {
        fs::path jolt_file = options.jolt;
        if (jolt_file.empty() && !cooked.empty()) {
            jolt_file = work / "jolt.json";
            std::string command =
                shellQuote(options.node) + " " +
                shellQuote((fs::path(PROXYCOOK_SOURCE_DIR) / "bench" / "jolt_simplified_volume.mjs").string());
            for (const auto& [label, path] : cooked)
                command += " " + shellQuote(path.string());
            command += " > " + shellQuote(jolt_file.string());
            if (std::system(command.c_str()) != 0) jolt_note = "bench/jolt_simplified_volume.mjs failed";
        }
        Json report;
        if (jolt_note.empty() && !jolt_file.empty()) {
            if (!readJson(jolt_file, report)) {
                jolt_note = "cannot read " + jolt_file.string();
            } else {
                double snap = 0;
                for (const Json& file : report["files"]) {
                    const std::string name = fs::path(file["file"].get<std::string>()).filename().string();
                    for (const Json& body : file["bodies"]) {
                        jolt_kept[{name, body["index"].get<int>()}] = {body["kept"].get<std::vector<int>>(),
                                                                       body.value("error", std::string())};
                        snap = std::max(snap, body.value("snap", 0.0));
                    }
                }
                char note[200];
                std::snprintf(
                    note, sizeof note,
                    "jolt-physics %s, mHullTolerance %g x body diagonal, largest snap to an input vertex %.2g x "
                    "diagonal",
                    report.value("joltVersion", std::string("?")).c_str(), report.value("hullTolerance", 0.0), snap);
                jolt_note = note;
            }
        }
    } else {
        jolt_note = "left out (--no-jolt)";
    }

    // 3. Every body at every budget.
    std::vector<BodyRow> rows;
    std::vector<std::string> problems;
    for (const auto& [label, path] : cooked) {
        Json proxy;
        if (!readJson(path, proxy)) {
            std::fprintf(stderr, "bench_simplified_corpus: cannot read %s\n", path.c_str());
            return finish(1);
        }
        const Json& bodies = proxy["bodies"];
        for (size_t b = 0; b < bodies.size(); ++b) {
            const Json& body = bodies[b];
            if (!body.contains("shapes") || body["shapes"].empty() || !body["shapes"][0].contains("vertices")) continue;
            Cloud points;
            for (const Json& v : body["shapes"][0]["vertices"])
                points.push_back({v[0].get<double>(), v[1].get<double>(), v[2].get<double>()});
            BodyRow row;
            row.model = label;
            // Joints without names (the 2018 and Draco files) are named by their node index.
            row.body = body.value("name", std::string());
            if (row.body.empty())
                row.body = "node " + (body.contains("node") ? body["node"].dump() : std::to_string(b) + " (body)");
            row.full_vertices = static_cast<int>(points.size());
            row.full_volume = hullVolumeOf(points);
            if (!(row.full_volume > 0)) {
                problems.push_back(label + ": " + row.body + ": its cooked full hull has no volume");
                continue;
            }
            for (int k = 0; k < kBudgetCount; ++k) {
                const int n = kBudgets[k];
                if (row.full_vertices <= n) continue;
                proxycook::HullSettings settings;
                settings.mode = proxycook::HullMode::Simplified;
                settings.max_vertices = n;
                std::vector<proxycook::Warning> warnings;
                const auto ours = proxycook::buildHull(points, settings, warnings);
                if (ours) {
                    row.ours[k].vertices = static_cast<int>(ours->vertices.size());
                    row.ours[k].fraction = hullVolumeOf(ours->vertices) / row.full_volume;
                    if (row.ours[k].vertices > n)
                        problems.push_back(label + ": " + row.body + ": ours has " +
                                           std::to_string(row.ours[k].vertices) +
                                           " vertices at N = " + std::to_string(n));
                } else {
                    row.ours[k].error = ours.error().code + ": " + ours.error().what;
                    problems.push_back(label + ": " + row.body + ": ours failed at N = " + std::to_string(n) + ": " +
                                       row.ours[k].error);
                }
                const Cloud melax = runHullLibrary(points, n);
                row.bullet[k].vertices = static_cast<int>(melax.size());
                row.bullet[k].fraction = hullVolumeOf(melax) / row.full_volume;
                if (melax.empty())
                    problems.push_back(label + ": " + row.body + ": HullLibrary failed at N = " + std::to_string(n));
            }
            const auto jolt = jolt_kept.find({path.filename().string(), static_cast<int>(b)});
            if (row.full_vertices > kJoltLimit && jolt != jolt_kept.end()) {
                Measure m;
                if (!jolt->second.second.empty()) {
                    m.error = jolt->second.second;
                    problems.push_back(label + ": " + row.body + ": Jolt refused it: " + m.error);
                } else {
                    Cloud kept;
                    for (int index : jolt->second.first)
                        kept.push_back(points[static_cast<size_t>(index)]);
                    m.vertices = static_cast<int>(kept.size());
                    m.fraction = hullVolumeOf(kept) / row.full_volume;
                }
                row.jolt = m;
            }
            rows.push_back(std::move(row));
        }
    }

    // 4. Tables. Several corpus files are encodings of one model (glTF, GLB, 2018, Draco), so the summary is given
    // over every body and over distinct bodies (the first of those with equal full-hull vertex count and volume);
    // the list of losses names each distinct body once, with how many files hold it.
    const int budget_index_256 = kBudgetCount - 1;
    std::map<std::pair<int, double>, int> copies;
    std::vector<bool> first_copy(rows.size());
    for (size_t r = 0; r < rows.size(); ++r)
        first_copy[r] = copies[{rows[r].full_vertices, rows[r].full_volume}]++ == 0;
    struct Loss {
        std::string model, body, peer;
        int full_vertices, n, copies;
        double ours, theirs;
    };
    std::vector<Loss> losses;
    std::vector<std::string> worst_lines;
    std::printf("## Simplified hulls on the corpus: fraction of the full hull's volume kept\n\n");
    std::printf(
        "%zu cooked models, %zu bodies (%zu distinct); a body counts at N only if its full hull has more than N "
        "vertices. Jolt: %s.\n",
        cooked.size(), rows.size(), copies.size(), jolt_note.empty() ? "not run" : jolt_note.c_str());
    const auto summary = [&](bool distinct) {
        std::printf("\n### %s\n\n", distinct ? "Distinct bodies" : "Every body of every file");
        std::printf(
            "| N | bodies | ours mean | ours worst | HullLibrary mean | HullLibrary worst | Jolt mean | Jolt worst | "
            "ours < HullLibrary | ours < Jolt | mean vertices ours / HullLibrary / Jolt |\n");
        std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
        for (int k = 0; k < kBudgetCount; ++k) {
            Stat ours, bullet, jolt;
            int bodies = 0, below_bullet = 0, below_jolt = 0, jolt_bodies = 0;
            double ours_vertices = 0, bullet_vertices = 0, jolt_vertices = 0;
            for (size_t r = 0; r < rows.size(); ++r) {
                const BodyRow& row = rows[r];
                if (row.full_vertices <= kBudgets[k] || (distinct && !first_copy[r])) continue;
                ++bodies;
                const std::string who = row.model + ": " + row.body;
                const int count = copies[{row.full_vertices, row.full_volume}];
                ours.add(row.ours[k].fraction, who);
                bullet.add(row.bullet[k].fraction, who);
                ours_vertices += row.ours[k].vertices;
                bullet_vertices += row.bullet[k].vertices;
                const double o = std::isnan(row.ours[k].fraction) ? 0 : row.ours[k].fraction;
                if (!std::isnan(row.bullet[k].fraction) && o < row.bullet[k].fraction - kTie) {
                    ++below_bullet;
                    if (distinct)
                        losses.push_back({row.model, row.body, "HullLibrary", row.full_vertices, kBudgets[k], count, o,
                                          row.bullet[k].fraction});
                }
                if (k == budget_index_256 && row.jolt) {
                    ++jolt_bodies;
                    jolt.add(row.jolt->fraction, who);
                    jolt_vertices += row.jolt->vertices;
                    if (!std::isnan(row.jolt->fraction) && o < row.jolt->fraction - kTie) {
                        ++below_jolt;
                        if (distinct)
                            losses.push_back({row.model, row.body, "Jolt", row.full_vertices, kBudgets[k], count, o,
                                              row.jolt->fraction});
                    }
                }
            }
            if (bodies == 0) continue;
            const bool has_jolt = k == budget_index_256 && jolt_bodies > 0;
            char jolt_count[32] = "-";
            if (has_jolt) std::snprintf(jolt_count, sizeof jolt_count, "%.1f", jolt_vertices / jolt_bodies);
            std::printf("| %d | %d | %s | %s | %s | %s | %s | %s | %d | %s | %.1f / %.1f / %s |\n", kBudgets[k], bodies,
                        ours.mean().c_str(), ours.min().c_str(), bullet.mean().c_str(), bullet.min().c_str(),
                        has_jolt ? jolt.mean().c_str() : "-", has_jolt ? jolt.min().c_str() : "-", below_bullet,
                        has_jolt ? std::to_string(below_jolt).c_str() : "-", ours_vertices / bodies,
                        bullet_vertices / bodies, jolt_count);
            if (distinct)
                worst_lines.push_back("| " + std::to_string(kBudgets[k]) + " | " + ours.worst_body + " | " +
                                      bullet.worst_body + " | " + (has_jolt ? jolt.worst_body : std::string("-")) +
                                      " |");
        }
    };
    summary(false);
    summary(true);
    std::printf("\n### Worst bodies\n\n| N | ours | HullLibrary | Jolt |\n|---|---|---|---|\n");
    for (const std::string& line : worst_lines)
        std::printf("%s\n", line.c_str());

    std::printf(
        "\n### Distinct bodies where ours keeps less volume than a peer (by more than %.0e of the full volume)\n\n",
        kTie);
    if (losses.empty()) {
        std::printf("None.\n");
    } else {
        std::printf("| model (first file) | body | files | full vertices | N | peer | ours | peer's | difference |\n");
        std::printf("|---|---|---|---|---|---|---|---|---|\n");
        for (const Loss& l : losses)
            std::printf("| %s | %s | %d | %d | %d | %s | %.6f | %.6f | %.2e |\n", l.model.c_str(), l.body.c_str(),
                        l.copies, l.full_vertices, l.n, l.peer.c_str(), l.ours, l.theirs, l.theirs - l.ours);
    }

    if (options.per_model) {
        std::printf("\n### Per model (mean / worst kept fraction)\n\n");
        std::printf(
            "| model | N | bodies | ours mean | ours worst | HullLibrary mean | HullLibrary worst | Jolt mean | "
            "Jolt worst |\n|---|---|---|---|---|---|---|---|---|\n");
        for (const auto& [label, path] : cooked) {
            for (int k = 0; k < kBudgetCount; ++k) {
                Stat ours, bullet, jolt;
                int bodies = 0;
                for (const BodyRow& row : rows) {
                    if (row.model != label || row.full_vertices <= kBudgets[k]) continue;
                    ++bodies;
                    ours.add(row.ours[k].fraction, row.body);
                    bullet.add(row.bullet[k].fraction, row.body);
                    if (k == budget_index_256 && row.jolt) jolt.add(row.jolt->fraction, row.body);
                }
                if (bodies == 0) continue;
                const bool has_jolt = jolt.count > 0;
                std::printf("| %s | %d | %d | %s | %s | %s | %s | %s | %s |\n", label.c_str(), kBudgets[k], bodies,
                            ours.mean().c_str(), ours.min().c_str(), bullet.mean().c_str(), bullet.min().c_str(),
                            has_jolt ? jolt.mean().c_str() : "-", has_jolt ? jolt.min().c_str() : "-");
            }
        }
    }

    if (!skipped.empty()) {
        std::printf("\n### Models not cooked (no bodies to measure)\n\n| model | proxycook says |\n|---|---|\n");
        for (const auto& [label, line] : skipped)
            std::printf("| %s | %s |\n", label.c_str(), line.substr(0, 160).c_str());
    }
    if (!problems.empty()) {
        std::printf("\n### Failures\n\n");
        for (const std::string& p : problems)
            std::printf("- %s\n", p.c_str());
    }
    return finish(0);
}
