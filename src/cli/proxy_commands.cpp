// Commands on proxy files: `proxycook validate FILE` and `proxycook diff A B`.
#include <CLI/CLI.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.h"
#include "common/input_file.h"
#include "export/proxy.h"
#include "export/proxy_validate.h"

namespace proxycook::cli {

namespace {

using SortedJson = nlohmann::json;

// Exit code of `diff` when the files differ (beyond CONTRACTS.md's 0-5).
constexpr int kExitDiffer = 6;

// Regular files only, against the input cap (common/input_file.h): `validate /dev/zero` is refused, not read forever.
Result<std::string> readText(const std::string& path) { return readInputFile(path); }

class ValidateCommand final : public Command {
public:
    void registerOn(CLI::App& app) override {
        sub_ = app.add_subcommand("validate",
                                  "Check a collision-proxy file: its structure, and the invariants of every body "
                                  "(convex closed hull, faces on their planes, mass recomputed from the shape equals "
                                  "the stored one). Exit 0 valid, 3 not a proxy file, 4 an invariant is broken.");
        sub_->add_option("file", file_, "Proxy .json file")->required();
    }

    bool chosen() const override { return sub_->parsed(); }

    int run() override {
        auto bytes = readText(file_);
        if (!bytes) return reporter_.fail(bytes.error());
        auto document = parseProxyJson(*bytes, file_);
        if (!document) return reporter_.fail(document.error());
        const std::vector<ValidationProblem> problems = validateProxyDocument(*document);
        for (const ValidationProblem& p : problems) {
            std::cerr << "proxycook: error: " << escapeControl(file_ + ": " + p.where + ": " + p.what) << "\n";
        }
        if (!problems.empty()) return static_cast<int>(ErrorKind::Processing);
        std::cout << file_ << ": valid (" << document->bodies.size() << " bodies)\n";
        return 0;
    }

private:
    CLI::App* sub_ = nullptr;
    std::string file_;
    Reporter reporter_;
};

std::string show(const SortedJson* value) { return value ? value->dump() : std::string("(missing)"); }

class DiffCommand final : public Command {
public:
    void registerOn(CLI::App& app) override {
        sub_ = app.add_subcommand("diff",
                                  "Compare two proxy files structurally and numerically; print each difference as a "
                                  "JSON pointer with both values. Exit 0 equal within the tolerances, 6 different, "
                                  "3 a file is not a proxy file.");
        sub_->add_option("a", a_, "First proxy file")->required();
        sub_->add_option("b", b_, "Second proxy file")->required();
        sub_->add_option("--rel-tol", rel_tol_, "Numbers a, b are equal when |a-b| <= abs-tol + rel-tol*max(|a|,|b|)")
            ->check(CLI::NonNegativeNumber)
            ->default_val(0.0);
        sub_->add_option("--abs-tol", abs_tol_, "Absolute tolerance (see --rel-tol)")
            ->check(CLI::NonNegativeNumber)
            ->default_val(0.0);
        sub_->add_option("--ignore", ignore_,
                         "Skip this JSON pointer and everything below it (repeatable), "
                         "e.g. --ignore /generator --ignore /source");
        sub_->add_flag("-q,--quiet", quiet_, "Print nothing; only the exit code tells");
    }

    bool chosen() const override { return sub_->parsed(); }

    int run() override {
        SortedJson a, b;
        if (int code = load(a_, a)) return code;
        if (int code = load(b_, b)) return code;
        size_t differences = 0;
        // Explicit stack: the walk is as deep as the files, and a file may be hostile.
        struct Item {
            const SortedJson* a;
            const SortedJson* b;
            std::string pointer;
        };
        std::vector<Item> stack{{&a, &b, ""}};
        while (!stack.empty()) {
            Item item = std::move(stack.back());
            stack.pop_back();
            if (ignored(item.pointer)) continue;
            const SortedJson* x = item.a;
            const SortedJson* y = item.b;
            if (x && y && x->is_object() && y->is_object()) {
                std::vector<std::string> keys;
                for (const auto& [key, value] : x->items())
                    keys.push_back(key);
                for (const auto& [key, value] : y->items()) {
                    if (!x->contains(key)) keys.push_back(key);
                }
                for (auto key = keys.rbegin(); key != keys.rend(); ++key) {
                    auto xi = x->find(*key);
                    auto yi = y->find(*key);
                    stack.push_back({xi == x->end() ? nullptr : &*xi, yi == y->end() ? nullptr : &*yi,
                                     item.pointer + "/" + escapePointerToken(*key)});
                }
                continue;
            }
            if (x && y && x->is_array() && y->is_array()) {
                const size_t n = std::max(x->size(), y->size());
                for (size_t i = n; i-- > 0;) {
                    stack.push_back({i < x->size() ? &(*x)[i] : nullptr, i < y->size() ? &(*y)[i] : nullptr,
                                     item.pointer + "/" + std::to_string(i)});
                }
                continue;
            }
            if (x && y && x->is_number() && y->is_number()) {
                const double u = x->get<double>(), v = y->get<double>();
                if (std::fabs(u - v) <= abs_tol_ + rel_tol_ * std::max(std::fabs(u), std::fabs(v))) continue;
            } else if (x && y && *x == *y) {
                continue;
            }
            ++differences;
            if (!quiet_)
                std::cout << (item.pointer.empty() ? "/" : item.pointer) << ": " << show(x) << " vs " << show(y)
                          << "\n";
        }
        if (differences == 0) return 0;
        if (!quiet_)
            std::cerr << "proxycook: " << differences << " differences between " << a_ << " and " << b_ << "\n";
        return kExitDiffer;
    }

private:
    int load(const std::string& path, SortedJson& out) {
        auto bytes = readText(path);
        if (!bytes) return reporter_.fail(bytes.error());
        auto document = parseProxyJson(*bytes, path);
        if (!document) return reporter_.fail(document.error());
        out = SortedJson::parse(*bytes);
        return 0;
    }

    bool ignored(const std::string& pointer) const {
        for (const std::string& prefix : ignore_) {
            if (pointer == prefix ||
                (pointer.size() > prefix.size() && pointer.compare(0, prefix.size(), prefix) == 0 &&
                 pointer[prefix.size()] == '/')) {
                return true;
            }
        }
        return false;
    }

    CLI::App* sub_ = nullptr;
    std::string a_, b_;
    double rel_tol_ = 0, abs_tol_ = 0;
    std::vector<std::string> ignore_;
    bool quiet_ = false;
    Reporter reporter_;
};

}  // namespace

std::unique_ptr<Command> makeValidateCommand() { return std::make_unique<ValidateCommand>(); }
std::unique_ptr<Command> makeDiffCommand() { return std::make_unique<DiffCommand>(); }

}  // namespace proxycook::cli
