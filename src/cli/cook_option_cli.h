// cli: CLI11 options built from the cook option table (cook/cook_options.h).
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "cook/cook_options.h"

namespace proxycook::cli {

// The CLI11 check of a row: IsMember(names) for Enum, Range(min, max) for Int (as int) and Number (as double;
// an exclusive minimum m checks from m + 1e-9), PositiveNumber / NonNegativeNumber for a Number without maximum
// (exclusive / inclusive minimum 0). String and Regex rows have none (a regex is checked when it is compiled).
CLI::Validator cookOptionCheck(const CookOption& row);

// Adds the option of `row` (which must have a flag) to `sub`, with the row's help (or `help` when given), check
// and default. Int / Number / String / Regex rows bind their field in `settings`; Enum rows bind the name, in
// `choices[row.flag]` (created with the row's default), which applyChoices turns into the enum.
CLI::Option* addCookOption(CLI::App& sub, const CookOption& row, CookSettings& settings,
                           std::map<std::string, std::string>& choices, const char* help = nullptr);

// The row of `flag` (which must be in the table) added as above.
CLI::Option* addCookOption(CLI::App& sub, const char* flag, CookSettings& settings,
                           std::map<std::string, std::string>& choices, const char* help = nullptr);

// Sets each Enum field named in `choices` (by flag) from its name; names CLI11 did not check are ignored.
void applyChoices(const std::map<std::string, std::string>& choices, CookSettings& settings);

}  // namespace proxycook::cli
