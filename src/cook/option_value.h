// cook/option_value: one value of a cook setting as read from the command line or a config file, before it is
// applied through its row of the option table (cook/cook_options.h). Its own header so that cook.h's JointOverride
// can hold per-joint values without including the table.
#pragma once

#include <cstdint>
#include <string>

namespace proxycook {

// One value read from the command line or a config file; only the member of the row's kind is meaningful.
struct OptionValue {
    int64_t integer = 0;       // Int
    double number = 0;         // Number
    int choice = 0;            // Enum: the enum's value (static_cast<int>)
    std::string text;          // String, Regex
    bool flag = false;         // Bool
    double low = 0, high = 0;  // Range
};

}  // namespace proxycook
