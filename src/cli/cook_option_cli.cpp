#include "cli/cook_option_cli.h"

#include <stdexcept>
#include <vector>

namespace proxycook::cli {

CLI::Validator cookOptionCheck(const CookOption& row) {
    switch (row.kind) {
        case OptionKind::Enum: {
            std::vector<std::string> names;
            for (const auto& [name, value] : row.choices)
                names.emplace_back(name);
            return CLI::IsMember(names);
        }
        case OptionKind::Int:
            return CLI::Range(static_cast<int>(row.min), static_cast<int>(row.max));
        case OptionKind::Number:
            if (!row.has_max) return row.min_exclusive ? CLI::PositiveNumber : CLI::NonNegativeNumber;
            return CLI::Range(row.min_exclusive ? row.min + 1e-9 : row.min, row.max);
        default:
            return CLI::Validator();
    }
}

CLI::Option* addCookOption(CLI::App& sub, const CookOption& row, CookSettings& settings,
                           std::map<std::string, std::string>& choices, const char* help) {
    const std::string text = help ? help : row.help;
    CLI::Option* option = nullptr;
    switch (row.kind) {
        case OptionKind::Int: {
            int& field = *row.int_field(settings);
            option = sub.add_option(row.flag, field, text)->check(cookOptionCheck(row));
            if (row.cli_default) option->default_val(field);
            break;
        }
        case OptionKind::Number: {
            double& field = *row.number_field(settings);
            option = sub.add_option(row.flag, field, text)->check(cookOptionCheck(row));
            if (row.cli_default) option->default_val(field);
            break;
        }
        case OptionKind::String:
        case OptionKind::Regex:
            option = sub.add_option(row.flag, *row.text_field(settings), text);
            break;
        case OptionKind::Enum: {
            std::string& name = choices[row.flag];
            name = row.default_text;
            option = sub.add_option(row.flag, name, text)->check(cookOptionCheck(row))->default_str(row.default_text);
            break;
        }
        case OptionKind::Bool:
        case OptionKind::Range:
            throw std::logic_error(std::string("no command-line form for ") + row.flag);
    }
    return option;
}

CLI::Option* addCookOption(CLI::App& sub, const char* flag, CookSettings& settings,
                           std::map<std::string, std::string>& choices, const char* help) {
    const CookOption* row = optionByFlag(flag);
    if (!row) throw std::logic_error(std::string("not in the cook option table: ") + flag);
    return addCookOption(sub, *row, settings, choices, help);
}

void applyChoices(const std::map<std::string, std::string>& choices, CookSettings& settings) {
    for (const auto& [flag, name] : choices) {
        const CookOption* row = optionByFlag(flag);
        int value = 0;
        if (row && row->choiceValue(name, value)) row->set_choice(settings, value);
    }
}

}  // namespace proxycook::cli
