// cook/cook_options: the one table of cook settings. Each row names a setting's command-line flag, its key in a
// --config file (top level and/or per joint), its kind, range, enum names, default, help text, and how to reach its
// field in CookSettings / JointOverride. The CLI (CLI11 options), the config reader (src/cli/config.cpp),
// describeSettings' enum names and tests/cli/option_table_test.cpp (against schemas/cook-config.schema.json) all
// read this table, so a range or a name is written once. Plain data: no CLI11 or JSON types here.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cook/cook.h"
#include "cook/option_value.h"

namespace proxycook {

enum class OptionKind {
    Int,     // integer in [min, max]; the config file rejects 4.0 (no fraction or exponent)
    Number,  // finite double in [min, max], or (min, max] when min_exclusive
    Enum,    // one of `choices` (name <-> enum value as int)
    String,  // any string
    Regex,   // an ECMAScript regex (common/name_match.h NameRegex); "" = none
    Bool,    // true / false (per-joint keys only)
    Range,   // [low, high] degrees: a two-number array, each in [min, max], low < high (per-joint keys only)
};

struct CookOption {
    const char* flag = nullptr;       // "--max-vertices"; nullptr: no command-line option
    const char* key = nullptr;        // top-level config key; nullptr: none
    const char* joint_key = nullptr;  // per-joint config key (under "joints"); nullptr: none
    // Precedence: a row with a flag and both keys (hull, maxVertices, maxPlanes, tolerance, shape) is a hull setting
    // the command line wins over per-joint overrides for; a per-joint key without a top-level one (swing,
    // swingLimits) replaces that joint's value whatever the command line says (src/cli/config.cpp).
    OptionKind kind = OptionKind::Number;
    // Int / Number / Range: the accepted interval. has_max false: no upper bound (max is then the largest double,
    // which the config reader's message still prints, and the schema has no "maximum").
    double min = 0, max = 0;
    bool min_exclusive = false;
    bool has_max = true;
    // Enum: names with their enum values, in the order messages, --help and the schema list them.
    std::vector<std::pair<const char*, int>> choices;
    // The default as --help shows it for Enum / String rows (numeric rows show the CookSettings default).
    const char* default_text = nullptr;
    // false: --help shows no default (--total-mass: its default 0 means "off" and is outside its range).
    bool cli_default = true;
    const char* help = "";
    // Range rows: the word in "the <noun> minimum must be below its maximum".
    const char* range_noun = "";

    // The CookSettings field of a row with a flag or a top-level key; exactly the one of the row's kind is set.
    int* (*int_field)(CookSettings&) = nullptr;
    double* (*number_field)(CookSettings&) = nullptr;
    std::string* (*text_field)(CookSettings&) = nullptr;  // String, Regex
    void (*set_choice)(CookSettings&, int) = nullptr;     // Enum
    int (*get_choice)(const CookSettings&) = nullptr;     // Enum
    // The JointOverride field of a per-joint-only row (a joint_key without a top-level key). A row with both keys
    // is a per-body setting: a config file's per-joint value goes into JointOverride::body_settings and reaches the
    // joint's copy of the CookSettings field through apply(), so no second field mirrors it.
    void (*set_joint)(JointOverride&, const OptionValue&) = nullptr;

    // Enum: the name of `value`, or "" when none has it.
    const char* choiceName(int value) const;
    // Enum: the value of `name`; false when the name is unknown.
    bool choiceValue(const std::string& name, int& value) const;
    // Enum: the names joined by ", " ("full, simplified, planes").
    std::string choiceList() const;
    // Applies a checked value to the CookSettings field (top-level rows).
    void apply(const OptionValue& value, CookSettings& settings) const;
};

// Every cook setting, in the order of the top-level config keys of schemas/cook-config.schema.json; per-joint-only
// rows (exclude, mergeChildren, swing, twist, swing1, swing2, swingLimits) follow. Never empty; built once.
const std::vector<CookOption>& cookOptions();

// The row with this command-line flag / top-level key / per-joint key; nullptr when none.
const CookOption* optionByFlag(const std::string& flag);
const CookOption* optionByKey(const std::string& key);
const CookOption* optionByJointKey(const std::string& joint_key);

// The enum names of the table, for describeSettings and messages ("" for a value no row names).
const char* optionChoiceName(const char* key, int value);

}  // namespace proxycook
