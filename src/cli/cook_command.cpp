// proxycook cook INPUT... -o OUTPUT [options]
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "cli/commands.h"
#include "cli/config.h"
#include "cli/cook_option_cli.h"
#include "cli/output_set.h"
#include "common/parallel.h"
#include "common/version.h"
#include "cook/cook.h"
#include "cook/cook_file.h"
#include "export/gltf_physics.h"
#include "export/proxy.h"

namespace proxycook::cli {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// Make/Ninja depfile escaping: spaces and '#' get a backslash, '$' doubles.
std::string escapeForMake(const std::string& path) {
    std::string out;
    for (char c : path) {
        if (c == ' ' || c == '#') out += '\\';
        if (c == '$') out += '$';
        out += c;
    }
    return out;
}

// "coverage: 99.12% ±0.09% of the interior in a body, 5.10% ±0.61% in two or more (5000 samples)", or why not.
void printCoverageLine(const ProxyDocument& document) {
    if (!document.quality.present) return;
    const CoverageQuality& c = document.quality.coverage;
    if (c.status == "measured") {
        std::printf("coverage: %.2f%% ±%.2f%% of the interior in a body, %.2f%% ±%.2f%% in two or more (%" PRId64
                    " samples)\n",
                    100 * c.covered, 100 * c.half_width, 100 * c.overlap, 100 * c.overlap_half_width, c.samples);
    } else if (c.status == "open-mesh") {
        std::printf("coverage: cannot be measured, the mesh is open (%" PRId64 " boundary, %" PRId64
                    " non-manifold, %" PRId64 " inconsistently wound edges)\n",
                    c.boundary_edges, c.non_manifold_edges, c.inconsistent_edges);
    } else {
        std::printf("coverage: %s%s%s\n", c.status.c_str(), c.reason.empty() ? "" : ": ",
                    escapeControl(c.reason).c_str());
    }
}

void printSummary(const ProxyDocument& document) {
    std::printf("%s: %zu bodies, %zu disabled pairs (%lld pairs tested for bind-pose overlap)\n",
                document.source_file.c_str(), document.bodies.size(), document.disabled_collisions.size(),
                static_cast<long long>(document.overlap_pairs_tested));
    printCoverageLine(document);
    std::printf("%4s  %-32s %6s %6s %5s %5s %12s %10s  %s\n", "body", "joint", "parent", "points", "verts", "faces",
                "volume", "mass", "merged");
    for (size_t i = 0; i < document.bodies.size(); ++i) {
        const ProxyBody& b = document.bodies[i];
        std::string merged;
        for (int node : b.merged_nodes) {
            if (!merged.empty()) merged += ',';
            merged += std::to_string(node);
        }
        const std::string parent = b.parent >= 0 ? std::to_string(b.parent) : "-";
        std::printf("%4zu  %-32s %6s %6" PRId64 " %5" PRId64 " %5" PRId64 " %12.6g %10.6g  %s\n", i,
                    escapeControl(b.name.substr(0, 32)).c_str(), parent.c_str(), b.quality.points,
                    b.quality.hull_vertices, b.quality.hull_faces, b.mass.volume, b.mass.mass, merged.c_str());
    }
}

class CookCommand final : public Command {
public:
    void registerOn(CLI::App& app) override {
        sub_ = app.add_subcommand("cook",
                                  "Cook skinned glTF/GLB into one convex collision body per bone, written as "
                                  "collision-proxy JSON.");
        sub_->add_option("inputs", inputs_, "Input .gltf or .glb files")->required();
        sub_->add_option("-o,--output", output_,
                         "Output .json file; with several inputs, a directory (INPUT_STEM.proxy.json each)")
            ->required();
        // The cook settings come from the option table (cook/cook_options.h): flag, help, check and default.
        for (const char* flag : {"--hull", "--shape", "--auto-max-excess", "--max-vertices", "--max-planes",
                                 "--tolerance", "--quantize-planes", "--engine", "--assign", "--weight-threshold",
                                 "--min-points", "--min-size", "--include", "--exclude", "--flat-thickness"})
            addCookOption(*sub_, flag, settings_, choices_);
        auto* density = addCookOption(*sub_, "--density", settings_, choices_);
        addCookOption(*sub_, "--total-mass", settings_, choices_)->excludes(density);
        sub_->add_option("--jobs", settings_.jobs, "Worker threads (0: one per core); never changes the output")
            ->check(CLI::Range(0, 1024))
            ->default_val(0);
        sub_->add_option("--allow-path", settings_.load.allowed_dirs,
                         "Also let external buffer URIs resolve into this folder (repeatable)");
        sub_->add_option("--config", config_file_,
                         "Cook settings as JSON (schemas/cook-config.schema.json), with per-joint overrides by name "
                         "glob; the command line wins over per-joint overrides, which win over the file's settings");
        sub_->add_option("--depfile", depfile_,
                         "Write a Makefile-syntax depfile (Ninja reads it) naming each output and every file read "
                         "for it: the input and its external buffers");
        sub_->add_option("--output-format", output_format_,
                         "With -o DIR: write each input as json (collision proxy), glb or gltf (the input scene with "
                         "physics extensions)")
            ->check(CLI::IsMember({"json", "glb", "gltf"}))
            ->default_str("json");
        sub_->add_option("--bodies", bodies_,
                         "kinematic (hitboxes that follow the animation, glTF), dynamic (free bodies, glTF) or "
                         "ragdoll (dynamic bodies joined by limited joints, glTF and JSON)")
            ->check(CLI::IsMember({"kinematic", "dynamic", "ragdoll"}))
            ->default_str("kinematic");
        addCookOption(*sub_, "--limit-margin", settings_, choices_);
        addCookOption(*sub_, "--swing", settings_, choices_);
        sub_->add_option("--twist", twist_,
                         "--bodies ragdoll: MIN,MAX twist range (degrees) of a joint no animation moves")
            ->default_str("-30,30");
        addCookOption(*sub_, "--swing-limits", settings_, choices_);
        sub_->add_flag("--no-stabilize", no_stabilize_,
                       "--bodies ragdoll: keep the exact masses in the glTF (no chain mass-ratio and inertia "
                       "stabilisation)");
        sub_->add_option("--collider-ref", collider_ref_,
                         "glTF output: collider geometry by geometry.mesh (the 2026 draft; the Blender add-on's "
                         "exporter) or geometry.node with an out-of-scene helper node (the published 2025 schema; "
                         "Blender add-on revisions before 0.6.0)")
            ->check(CLI::IsMember({"mesh", "node"}))
            ->default_str("mesh");
        sub_->add_option("--gltf-physics", gltf_physics_,
                         "glTF output: khr (KHR_physics_rigid_bodies), omi (OMI_physics_body/shape, Godot 4) or both")
            ->check(CLI::IsMember({"khr", "omi", "both"}))
            ->default_str("khr");
        sub_->add_flag(
            "--draco", draco_,
            "glTF output: compress the added hull meshes with KHR_draco_mesh_compression (22-bit positions)");
        sub_->add_option("--report", report_,
                         "Write a self-contained HTML page with three views and a table row per body (with several "
                         "inputs: a directory, one OUTPUT_STEM.report.html each)");
        sub_->add_option("--max-vertices-total", settings_.load.max_vertices_total,
                         "Refuse inputs whose triangle primitives hold more vertices than this (0: no limit)")
            ->default_val(0);
        sub_->add_option("--max-decoded-bytes", settings_.load.max_decoded_bytes,
                         "Refuse inputs that would decode more than this many bytes of vertex data (0: 64 times the "
                         "input's size, at least 16 MiB)")
            ->default_val(0);
        addCookOption(*sub_, "--coverage", settings_, choices_);
        sub_->add_flag("--summary", summary_, "Print a per-body table to stdout");
        sub_->add_flag("--json-log", json_log_,
                       "Log one JSON object per event (warning, cooked, failed) to stderr instead of text");
        sub_->add_flag("-q,--quiet", reporter_.quiet, "No warnings on stderr");
        sub_->add_flag("-v,--verbose", reporter_.verbose, "Print the effective settings");
    }

    bool chosen() const override { return sub_->parsed(); }

    int run() override {
        applyChoices(choices_, settings_);  // --hull, --shape, --engine, --assign, --coverage, --swing-limits
        if (!config_file_.empty()) {
            auto applied = applyConfigFile(config_file_, settings_,
                                           [this](const char* option) { return sub_->count(option) > 0; });
            if (!applied) return reporter_.fail(applied.error());
        }
        if (settings_.total_mass > 0) settings_.density = 1;  // the mass comes from the total; density is scale

        const bool to_directory = inputs_.size() > 1 || fs::is_directory(output_);
        if (!to_directory && !output_.ends_with(".json") && !output_.ends_with(".gltf") && !output_.ends_with(".glb")) {
            return reporter_.fail(makeError(ErrorKind::Usage, output_, "",
                                            "the output must be a .json, .gltf or .glb file (or a directory for "
                                            "several inputs)"));
        }
        gltf_settings_.flavor = gltf_physics_ == "omi"    ? PhysicsFlavor::Omi
                                : gltf_physics_ == "both" ? PhysicsFlavor::Both
                                                          : PhysicsFlavor::Khr;
        gltf_settings_.collider_ref = collider_ref_ == "node" ? ColliderRef::Node : ColliderRef::Mesh;
        gltf_settings_.motion = bodies_ == "kinematic" ? BodyMotion::Kinematic : BodyMotion::Dynamic;
        if (Status ragdoll = applyRagdollOptions(); !ragdoll) return reporter_.fail(ragdoll.error());
        gltf_settings_.generator = generatorName();
        if (to_directory) {
            std::error_code ec;
            fs::create_directories(output_, ec);
            if (ec) {
                return reporter_.fail(
                    makeError(ErrorKind::Io, output_, "", "cannot create directory: " + ec.message()));
            }
        }
        if (reporter_.verbose) {
            std::cerr << "proxycook: settings:";
            for (const auto& [key, value] : describeSettings(settings_)) {
                std::cerr << " " << key << "=";
                std::visit(
                    [](const auto& v) {
                        using T = std::decay_t<decltype(v)>;
                        if constexpr (std::is_same_v<T, std::nullptr_t>)
                            std::cerr << "null";
                        else if constexpr (std::is_same_v<T, std::string>)
                            std::cerr << "'" << v << "'";
                        else
                            std::cerr << v;
                    },
                    value);
            }
            std::cerr << "\n";
        }
        // Outputs are named after their inputs' stems. Inputs sharing a stem (hero.gltf, hero.glb) keep their
        // extension in the name; inputs sharing a file name (a/hero.glb, b/hero.glb) are prefixed with their
        // folder's name (a-hero.glb); if even that collides the batch is refused rather than overwrite.
        std::vector<std::string> outputs;
        std::map<std::string, int> stems, names, qualified;
        for (const std::string& input : inputs_) {
            const fs::path path(input);
            ++stems[path.stem().string()];
            ++names[path.filename().string()];
        }
        std::vector<std::string> bases;
        for (const std::string& input : inputs_) {
            const fs::path path(input);
            std::string base = stems[path.stem().string()] > 1 ? path.filename().string() : path.stem().string();
            if (names[path.filename().string()] > 1) {
                base = fs::absolute(path).parent_path().filename().string() + "-" + base;
            }
            ++qualified[base];
            bases.push_back(base);
        }
        for (size_t i = 0; i < inputs_.size(); ++i) {
            if (to_directory && qualified[bases[i]] > 1) {
                return reporter_.fail(makeError(ErrorKind::Usage, inputs_[i], "",
                                                "another input has the same folder and file name; their outputs in " +
                                                    output_ + " would overwrite each other"));
            }
            const std::string suffix = output_format_ == "json" ? ".proxy.json" : ".physics." + output_format_;
            outputs.push_back(to_directory ? (fs::path(output_) / (bases[i] + suffix)).string() : output_);
        }
        if (!report_.empty()) {
            if (to_directory) {
                std::error_code ec;
                fs::create_directories(report_, ec);
                if (ec) {
                    return reporter_.fail(
                        makeError(ErrorKind::Io, report_, "", "cannot create the report directory: " + ec.message()));
                }
            }
            for (size_t i = 0; i < inputs_.size(); ++i) {
                // The output's name without its ".proxy.json" / ".physics.glb" suffix.
                std::string stem = fs::path(outputs[i]).filename().string();
                for (const char* suffix : {".proxy.json", ".physics.glb", ".physics.gltf"}) {
                    if (stem.ends_with(suffix)) stem.resize(stem.size() - std::string(suffix).size());
                }
                report_paths_.push_back(to_directory ? (fs::path(report_) / (stem + ".report.html")).string()
                                                     : report_);
            }
        }
        // Every output is planned before anything is written (output_set.h): none may be an input, another output,
        // or an existing file proxycook did not write. The inputs' own buffers are checked once each is loaded.
        std::vector<std::string> read_files = inputs_;
        if (!config_file_.empty()) read_files.push_back(config_file_);
        if (Status plan = checkOutputPlan(plannedOutputs(outputs), read_files); !plan)
            return reporter_.fail(plan.error());
        // With several inputs the depfile is written after the batch: make sure now that its folder takes it.
        if (!depfile_.empty() && inputs_.size() > 1) {
            const fs::path folder = fs::path(depfile_).has_parent_path() ? fs::path(depfile_).parent_path() : ".";
            if (::access(folder.c_str(), W_OK | X_OK) != 0)
                return reporter_.fail(makeError(ErrorKind::Io, depfile_, "",
                                                "cannot write the depfile: its folder is missing or not writable"));
        }
        return cookAll(outputs);
    }

private:
    // The outputs of input i (or of every input when i is npos): main, side buffers, report; the depfile once.
    std::vector<PlannedOutput> plannedOutputs(const std::vector<std::string>& outputs,
                                              size_t only = std::string::npos) const {
        std::vector<PlannedOutput> plan;
        for (size_t i = 0; i < outputs.size(); ++i) {
            if (only != std::string::npos && i != only) continue;
            plan.push_back({outputs[i], OutputRole::Main, {}});
            for (const std::string& side : gltfSideFiles(outputs[i]))
                plan.push_back({side, OutputRole::Side, outputs[i]});
            if (!report_paths_.empty()) plan.push_back({report_paths_[i], OutputRole::Report, {}});
        }
        if (!depfile_.empty()) plan.push_back({depfile_, OutputRole::Depfile, {}});
        return plan;
    }

    // What one input gave; printed by the main thread in input order, so logs do not depend on scheduling.
    struct FileOutcome {
        int code = 0;
        std::string output;
        std::vector<std::string> warnings;  // full messages
        std::string error;                  // full message when code != 0
        size_t bodies = 0;
        double seconds = 0;
        std::string depfile_rule;
        std::optional<ProxyDocument> document;  // kept for --summary
    };

    // Files in parallel when there are several (each cooked on one thread), bodies in parallel otherwise. Each
    // file is reported as soon as it and every file before it are done, in input order, so logs do not depend on
    // scheduling.
    int cookAll(const std::vector<std::string>& outputs) {
        const size_t n = inputs_.size();
        CookSettings file_settings = settings_;
        if (n > 1) file_settings.jobs = 1;
        std::vector<std::optional<FileOutcome>> outcomes(n);
        const bool progress = n > 1 && !reporter_.quiet && !json_log_ && ::isatty(2);
        std::mutex mutex;
        size_t reported = 0;
        int worst = 0;
        std::string depfile_text;
        parallelFor(n, resolveJobs(settings_.jobs), [&](size_t i) {
            FileOutcome outcome;
            try {
                outcome = cookOne(i, outputs[i], file_settings);
            } catch (const std::exception& e) {  // e.g. out of memory: this file fails, the batch goes on
                outcome.code = static_cast<int>(ErrorKind::Processing);
                outcome.error = inputs_[i] + ": internal error: " + e.what();
            }
            std::lock_guard<std::mutex> lock(mutex);
            outcomes[i] = std::move(outcome);
            for (; reported < n && outcomes[reported]; ++reported) {
                const FileOutcome& o = *outcomes[reported];
                if (progress) std::cerr << "\r\033[K";
                report(inputs_[reported], o, n);
                if (progress && reported + 1 < n)
                    std::cerr << "[" << (reported + 2) << "/" << n << "] cooking " << inputs_[reported + 1]
                              << std::flush;
                worst = std::max(worst, o.code);
                depfile_text += o.depfile_rule;
            }
        });
        if (n > 1 && !reporter_.quiet && !json_log_) printBatchTable(outcomes);
        if (!depfile_.empty() && !depfile_text.empty() && n > 1) {
            auto written = writeFileAtomically(depfile_, depfile_text);
            if (!written) worst = std::max(worst, reporter_.fail(written.error()));
        }
        return worst;
    }

    void report(const std::string& input, const FileOutcome& o, size_t file_count) const {
        if (json_log_) {
            for (const std::string& w : o.warnings) {
                std::cerr << Json{{"event", "warning"}, {"file", input}, {"message", w}}.dump(
                                 -1, ' ', false, Json::error_handler_t::replace)
                          << "\n";
            }
            Json event = o.code == 0 ? Json{{"event", "cooked"},
                                            {"file", input},
                                            {"output", o.output},
                                            {"bodies", o.bodies},
                                            {"warnings", o.warnings.size()},
                                            {"seconds", o.seconds}}
                                     : Json{{"event", "failed"},
                                            {"file", input},
                                            {"exitCode", o.code},
                                            {"message", o.error},
                                            {"seconds", o.seconds}};
            std::cerr << event.dump(-1, ' ', false, Json::error_handler_t::replace) << "\n";
        } else {
            for (const std::string& w : o.warnings)
                reporter_.warning(w);
            if (o.code != 0) std::cerr << "proxycook: error: " << escapeControl(o.error) << "\n";
            if (o.code == 0 && file_count > 1 && !reporter_.quiet) {
                std::fprintf(stderr, "proxycook: %s -> %s: %zu bodies, %zu warnings, %.3f s\n",
                             escapeControl(input).c_str(), escapeControl(o.output).c_str(), o.bodies, o.warnings.size(),
                             o.seconds);
            }
        }
        if (summary_ && o.document) printSummary(*o.document);
    }

    void printBatchTable(const std::vector<std::optional<FileOutcome>>& outcomes) const {
        std::fprintf(stderr, "%-40s %6s %8s %9s  %s\n", "file", "bodies", "warnings", "seconds", "result");
        double total = 0;
        for (size_t i = 0; i < outcomes.size(); ++i) {
            const FileOutcome& o = *outcomes[i];
            total += o.seconds;
            std::fprintf(stderr, "%-40s %6zu %8zu %9.3f  %s\n", fs::path(inputs_[i]).filename().string().c_str(),
                         o.bodies, o.warnings.size(), o.seconds,
                         o.code == 0 ? "ok" : ("exit " + std::to_string(o.code)).c_str());
        }
        std::fprintf(stderr, "%zu files, %.3f s of cooking\n", outcomes.size(), total);
    }

    FileOutcome cookOne(size_t at, const std::string& output, const CookSettings& settings) const {
        const std::string& input = inputs_[at];
        FileOutcome outcome;
        outcome.output = output;
        const auto start = std::chrono::steady_clock::now();
        auto finish = [&](const Error& error) {
            outcome.code = static_cast<int>(error.kind);
            outcome.error = error.message();
            outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            return outcome;
        };
        CookFileRequest request;
        request.input = input;
        request.output = output;
        request.settings = settings;
        request.gltf = gltf_settings_;
        request.draco = draco_;
        if (!report_paths_.empty()) request.report_path = report_paths_[at];
        request.config_file = config_file_;
        request.keep_document = summary_;
        // The input's own buffers are inputs too: no output may replace one.
        auto check_reads = [&](const std::vector<std::string>& files_read) -> Status {
            std::vector<std::string> read_files = files_read;
            if (!config_file_.empty()) read_files.push_back(config_file_);
            std::vector<std::string> outputs(inputs_.size());
            outputs[at] = output;
            return checkOutputPlan(plannedOutputs(outputs, at), read_files);
        };
        auto cooked = cookFile(request, check_reads);
        if (!cooked) return finish(cooked.error());
        outcome.warnings = std::move(cooked->warnings);
        outcome.depfile_rule = escapeForMake(output) + ":";
        for (const std::string& file : cooked->dependencies)
            outcome.depfile_rule += " " + escapeForMake(file);
        outcome.depfile_rule += "\n";
        // The whole set (side buffers, report, depfile, then the main file) is committed at once.
        std::vector<OutputFile> files;
        for (CookedFileBytes& file : cooked->files)
            files.push_back({std::move(file.path), std::move(file.bytes)});
        // One input: its depfile is part of its set (a depfile that cannot be written leaves no new output).
        if (!depfile_.empty() && inputs_.size() == 1)
            files.insert(files.end() - 1, OutputFile{depfile_, outcome.depfile_rule});
        const std::vector<std::string> stale = staleSideFiles(output, files);
        if (Status written = commitOutputSet(files); !written) return finish(written.error());
        // Side files the old output referenced and the new one does not (x.bin of an earlier GLB input).
        for (const std::string& path : stale)
            ::unlink(path.c_str());
        outcome.bodies = cooked->bodies;
        outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (summary_) outcome.document = std::move(cooked->document);
        return outcome;
    }

    CLI::App* sub_ = nullptr;
    std::vector<std::string> inputs_;
    std::string output_;
    std::map<std::string, std::string> choices_;  // the enum options' names by flag (cook_option_cli.h)
    bool summary_ = false;
    std::string depfile_;
    std::string config_file_;
    bool json_log_ = false;
    std::string output_format_ = "json";
    std::string report_;
    std::vector<std::string> report_paths_;  // one per input when --report is given
    std::string bodies_ = "kinematic";
    std::string twist_;
    bool no_stabilize_ = false;

    // --bodies ragdoll and its options into settings_.ragdoll; --twist parsed as "MIN,MAX" degrees.
    Status applyRagdollOptions() {
        settings_.ragdoll.enabled = bodies_ == "ragdoll";
        settings_.ragdoll.stabilize = !no_stabilize_;
        if (twist_.empty()) return Ok{};
        double lo = 0, hi = 0;
        char tail = 0;
        if (std::sscanf(twist_.c_str(), "%lf,%lf%c", &lo, &hi, &tail) != 2 || !(lo >= -180) || !(hi <= 180) ||
            !(lo < hi))
            return makeError(ErrorKind::Usage, "", "--twist",
                             "expected MIN,MAX in degrees with -180 <= MIN < MAX <= 180, got '" + twist_ + "'",
                             "bad-value");
        settings_.ragdoll.limits.default_twist_min_deg = lo;
        settings_.ragdoll.limits.default_twist_max_deg = hi;
        return Ok{};
    }
    std::string collider_ref_ = "mesh";
    std::string gltf_physics_ = "khr";
    bool draco_ = false;
    GltfPhysicsSettings gltf_settings_;
    CookSettings settings_;
    Reporter reporter_;
};

}  // namespace

std::unique_ptr<Command> makeCookCommand() { return std::make_unique<CookCommand>(); }

}  // namespace proxycook::cli
