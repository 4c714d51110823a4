// cli: the subcommands and the one place where errors become messages and exit codes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/result.h"

namespace CLI {
class App;
}

namespace proxycook::cli {

struct Reporter {
    bool quiet = false;    // no warnings, no progress
    bool verbose = false;  // effective settings and per-body details

    // "proxycook: warning: MESSAGE" on stderr unless quiet.
    void warning(const std::string& message) const;
    // "proxycook: error: FILE: WHERE: WHAT" on stderr; returns the error's exit code.
    int fail(const Error& error) const;
};

// Each command registers its subcommand and options on `app`; run() is called when it was chosen.
class Command {
public:
    virtual ~Command() = default;
    virtual void registerOn(CLI::App& app) = 0;
    virtual bool chosen() const = 0;
    virtual int run() = 0;  // exit code
};

// The subcommands, in the order `proxycook --help` lists them (commands.cpp); each factory lives with its command.
std::vector<std::unique_ptr<Command>> makeCommands();
std::unique_ptr<Command> makeCookCommand();      // cook_command.cpp
std::unique_ptr<Command> makeInspectCommand();   // inspect_command.cpp
std::unique_ptr<Command> makeHullCommand();      // mesh_commands.cpp
std::unique_ptr<Command> makeMassCommand();      // mesh_commands.cpp
std::unique_ptr<Command> makeValidateCommand();  // proxy_commands.cpp
std::unique_ptr<Command> makeDiffCommand();      // proxy_commands.cpp

// `text` with control characters (below 0x20, and DEL) written as \xHH: names from a file (joint names, URIs) cannot
// forge lines such as "proxycook: error: ..." or move the terminal's cursor. Every message printed goes through it.
std::string escapeControl(const std::string& text);

// One RFC 6901 reference token: '~' -> "~0", '/' -> "~1".
std::string escapePointerToken(const std::string& key);

// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a failure or a kill
// leaves the old file or none, never a partial one. Error kind Io.
Status writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace proxycook::cli
