// cli: --config FILE.json (schemas/cook-config.schema.json).
#pragma once

#include <functional>
#include <string>

#include "common/result.h"
#include "cook/cook.h"

namespace proxycook::cli {

// Applies the config file's settings to `settings`, except those whose command-line option
// `given_on_command_line(option)` says was given (the command line wins, also over per-joint overrides).
// Errors: Io (cannot read), InvalidInput (not JSON, unknown key, wrong type or range; `where` is a JSON pointer).
Status applyConfigFile(const std::string& path, CookSettings& settings,
                       const std::function<bool(const char*)>& given_on_command_line);

}  // namespace proxycook::cli
