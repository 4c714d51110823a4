// cli: the subcommand registry (commands.h). One place lists the commands; each lives in its own file.
#include "cli/commands.h"

namespace proxycook::cli {

std::vector<std::unique_ptr<Command>> makeCommands() {
    std::vector<std::unique_ptr<Command>> commands;
    commands.push_back(makeCookCommand());
    commands.push_back(makeInspectCommand());
    commands.push_back(makeHullCommand());
    commands.push_back(makeMassCommand());
    commands.push_back(makeValidateCommand());
    commands.push_back(makeDiffCommand());
    return commands;
}

}  // namespace proxycook::cli
