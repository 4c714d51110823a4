// proxycook entry point: parse, dispatch, and turn anything unexpected into a message and exit code 4.
#include <CLI/CLI.hpp>
#include <cctype>
#include <clocale>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/output_set.h"
#include "common/version.h"

namespace {

constexpr const char* kExitCodes =
    "Exit codes:\n"
    "  0  success (warnings may have been printed)\n"
    "  1  usage error (unknown option, bad value, missing argument)\n"
    "  2  I/O error (cannot read an input, cannot write the output)\n"
    "  3  invalid input (malformed glTF/GLB/JSON, out-of-range indices, NaN/Inf data, broken skin, unsafe path)\n"
    "  4  processing failed (no body could be built, a hull or mass computation failed its own checks)\n"
    "  5  unsupported feature (an extension or primitive mode the tool does not handle)\n"
    "  6  diff: the files differ beyond the tolerances\n";

// Every numeric option of every subcommand refuses NaN and infinities (a comparison with NaN is always false, so a
// range check would let it through), and unsigned ones refuse a sign ("-1" would wrap to 2^64 - 1). Exit 1.
void guardNumericOptions(CLI::App& app) {
    const CLI::Validator finite(
        [](std::string& value) -> std::string {
            std::string lower;
            for (char c : value)
                lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
            const size_t start = !lower.empty() && (lower[0] == '+' || lower[0] == '-') ? 1 : 0;
            const std::string body = lower.substr(start);
            if (body.rfind("nan", 0) == 0 || body.rfind("inf", 0) == 0) return "'" + value + "' is not a finite number";
            return {};
        },
        "FINITE");
    const CLI::Validator unsigned_value(
        [](std::string& value) -> std::string {
            const size_t first = value.find_first_not_of(" \t");
            if (first != std::string::npos && (value[first] == '-' || value[first] == '+'))
                return "'" + value + "' must be a plain non-negative integer";
            return {};
        },
        "UNSIGNED");
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
        for (CLI::Option* option : sub->get_options()) {
            const std::string type = option->get_type_name();
            if (type.find("FLOAT") != std::string::npos || type.find("INT") != std::string::npos) option->check(finite);
            if (type.find("UINT") != std::string::npos) option->check(unsigned_value);
        }
    }
}

}  // namespace

int main(int argc, char** argv) {
    std::setlocale(LC_ALL, "C");               // numbers are printed and parsed the same everywhere
    proxycook::cli::installTempFileCleanup();  // INT/TERM/HUP remove our temporary files; XFSZ fails the write
    CLI::App app{
        "proxycook: cooks skinned glTF 2.0 characters into per-bone convex collision proxies with mass "
        "properties.",
        "proxycook"};
    app.footer(kExitCodes);
    app.set_version_flag("--version", proxycook::generatorName());
    app.require_subcommand(1);
    auto commands = proxycook::cli::makeCommands();
    for (auto& command : commands)
        command->registerOn(app);
    guardNumericOptions(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "proxycook: error: " << e.what() << "\n(run 'proxycook --help' for usage)\n";
        return 1;
    }
    try {
        for (auto& command : commands) {
            if (command->chosen()) return command->run();
        }
    } catch (const std::bad_alloc&) {
        std::cerr << "proxycook: error: out of memory\n";
        return 4;
    } catch (const std::exception& e) {
        std::cerr << "proxycook: error: internal error: " << e.what() << "\n";
        return 4;
    }
    return 1;
}
