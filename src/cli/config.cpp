// --config FILE.json: cook settings as JSON (schemas/cook-config.schema.json), with per-joint overrides by glob.
// Precedence: command line > per-joint override > config file > defaults.
#include "cli/config.h"

#include "cli/commands.h"
#include "common/input_file.h"
#include "common/json_nesting.h"
#include "common/name_match.h"
#include "cook/cook_options.h"

#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

namespace proxycook::cli {

namespace {

// A sorted map (ordered_json inserts in O(n), so 200,000 globs took minutes); the file order of the joint globs,
// which decides how overrides apply, is recorded while parsing (applyConfigFile).
using SortedJson = nlohmann::json;

struct ConfigError {
    std::string pointer;
    std::string what;
};

[[noreturn]] void fail(const std::string& pointer, const std::string& what) { throw ConfigError{pointer, what}; }

// "/" + the key as one RFC 6901 reference token.
std::string token(const std::string& key) { return "/" + escapePointerToken(key); }

std::string getString(const SortedJson& v, const std::string& p) {
    if (!v.is_string()) fail(p, "expected a string");
    return v.get<std::string>();
}

double getNumber(const SortedJson& v, const std::string& p, double min, double max, bool exclusive_min = false) {
    if (!v.is_number()) fail(p, "expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d) || d < min || d > max || (exclusive_min && d == min)) {
        fail(p, "out of range " + std::string(exclusive_min ? "(" : "[") + std::to_string(min) + ", " +
                    std::to_string(max) + "]");
    }
    return d;
}

int getInt(const SortedJson& v, const std::string& p, int64_t min, int64_t max) {
    if (!v.is_number_integer()) fail(p, "expected an integer");
    const int64_t i = v.get<int64_t>();
    if (i < min || i > max) fail(p, "out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    return static_cast<int>(i);
}

// A regex setting, checked here so that a bad one names the config file and its JSON pointer (exit 3).
std::string getRegex(const SortedJson& v, const std::string& p) {
    std::string s = getString(v, p);
    if (!s.empty())
        if (auto re = NameRegex::compile(s, p); !re) fail(p, re.error().what);
    return s;
}

bool getBool(const SortedJson& v, const std::string& p) {
    if (!v.is_boolean()) fail(p, "expected true or false");
    return v.get<bool>();
}

// Reads and checks one value of `row`'s kind at JSON pointer `p`, with the table's range and enum names.
OptionValue readValue(const CookOption& row, const SortedJson& v, const std::string& p) {
    OptionValue out;
    switch (row.kind) {
        case OptionKind::Int:
            out.integer = getInt(v, p, static_cast<int64_t>(row.min), static_cast<int64_t>(row.max));
            break;
        case OptionKind::Number:
            out.number = getNumber(v, p, row.min, row.max, row.min_exclusive);
            break;
        case OptionKind::Enum: {
            if (!v.is_string()) fail(p, "expected a string");
            if (!row.choiceValue(v.get<std::string>(), out.choice)) fail(p, "expected one of " + row.choiceList());
            break;
        }
        case OptionKind::String:
            out.text = getString(v, p);
            break;
        case OptionKind::Regex:
            out.text = getRegex(v, p);
            break;
        case OptionKind::Bool:
            out.flag = getBool(v, p);
            break;
        case OptionKind::Range: {
            if (!v.is_array() || v.size() != 2) fail(p, "expected [min, max] in degrees");
            out.low = getNumber(v[0], p + "/0", row.min, row.max);
            out.high = getNumber(v[1], p + "/1", row.min, row.max);
            if (!(out.low < out.high))
                fail(p, "the " + std::string(row.range_noun) + " minimum must be below its maximum");
            break;
        }
    }
    return out;
}

// "hull, shape, ..." : the keys the table knows, top level or per joint.
std::string knownKeys(bool per_joint) {
    std::string list;
    for (const CookOption& row : cookOptions()) {
        const char* key = per_joint ? row.joint_key : row.key;
        if (key) list += std::string(list.empty() ? "" : ", ") + key;
    }
    return list;
}

JointOverride readOverride(const std::string& pattern, const SortedJson& v, const std::string& p,
                           const std::function<bool(const char*)>& given_on_command_line) {
    if (!v.is_object()) fail(p, "expected an object of per-joint settings");
    if (std::string why; !checkGlob(pattern, why)) fail(p, "the joint-name glob '" + pattern + "' " + why);
    JointOverride o;
    o.pattern = pattern;
    for (const auto& [key, value] : v.items()) {
        const std::string kp = p + token(key);
        const CookOption* row = optionByJointKey(key);
        if (!row) fail(kp, "unknown per-joint setting (known: " + knownKeys(true) + ")");
        const OptionValue read = readValue(*row, value, kp);
        // A hull or shape setting given on the command line beats the override (its value is still checked). The
        // ragdoll keys (swing, swingLimits) replace the joint's limits whatever the command line's defaults say.
        const bool cli_wins = row->flag && row->key && given_on_command_line(row->flag);
        if (cli_wins) continue;
        if (row->key) {
            o.setBodySetting(*row, read);  // a per-body setting: the same field the command line sets
        } else {
            row->set_joint(o, read);
        }
    }
    return o;
}

// Records the keys at depth 1 and those of the depth-1 object "joints", in order; builds no values.
struct KeyOrder : nlohmann::json_sax<SortedJson> {
    std::vector<std::string> top, joints;
    int depth = 0;
    std::string current_top;

    bool null() override { return true; }
    bool boolean(bool) override { return true; }
    bool number_integer(number_integer_t) override { return true; }
    bool number_unsigned(number_unsigned_t) override { return true; }
    bool number_float(number_float_t, const string_t&) override { return true; }
    bool string(string_t&) override { return true; }
    bool binary(binary_t&) override { return true; }
    bool start_object(std::size_t) override {
        ++depth;
        return true;
    }
    bool end_object() override {
        --depth;
        return true;
    }
    bool start_array(std::size_t) override {
        ++depth;
        return true;
    }
    bool end_array() override {
        --depth;
        return true;
    }
    bool key(string_t& k) override {
        if (depth == 1) {
            current_top = k;
            top.push_back(k);
        } else if (depth == 2 && current_top == "joints") {
            joints.push_back(k);
        }
        return true;
    }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }
};

}  // namespace

Status applyConfigFile(const std::string& path, CookSettings& settings,
                       const std::function<bool(const char*)>& given_on_command_line) {
    // Regular files only, at most 64 MiB (a FIFO or /dev/zero as --config is refused, not read forever).
    InputFileOptions options;
    options.max_bytes = uint64_t(64) << 20;
    auto text = readInputFile(path, options);
    if (!text) return text.error();
    if (Status nesting = checkJsonNesting(*text, path, ""); !nesting) return nesting.error();
    // The keys of the root object and of "joints" in file order (a duplicate key keeps its first place), from a
    // SAX pass that builds nothing (nlohmann's parser callbacks cost O(n) per nested object: quadratic here).
    KeyOrder order;
    SortedJson::sax_parse(*text, &order);
    const std::vector<std::string>& top_order = order.top;
    const std::vector<std::string>& joint_order = order.joints;
    const SortedJson root = SortedJson::parse(*text, nullptr, false);
    if (root.is_discarded()) return makeError(ErrorKind::InvalidInput, path, "", "the config file is not valid JSON");
    try {
        if (!root.is_object()) fail("", "expected a JSON object");
        std::set<std::string> seen;
        for (const std::string& key : top_order) {
            if (key == "$schema" || key == "joints" || !seen.insert(key).second) continue;
            const SortedJson& value = root.at(key);
            const CookOption* known = optionByKey(key);
            if (!known) {
                fail(token(key),
                     "unknown setting (known: " + knownKeys(false) + "; see schemas/cook-config.schema.json)");
            }
            // The command line wins; the value is still checked.
            const OptionValue read = readValue(*known, value, token(key));
            // --density and --total-mass exclude each other: either on the command line beats both in the file.
            const bool mass_given = given_on_command_line("--density") || given_on_command_line("--total-mass");
            const bool is_mass_key = key == "density" || key == "totalMass";
            if (!given_on_command_line(known->flag) && !(is_mass_key && mass_given)) known->apply(read, settings);
        }
        if (root.contains("density") && root.contains("totalMass")) {
            fail("/totalMass", "density and totalMass exclude each other");
        }
        if (auto joints = root.find("joints"); joints != root.end()) {
            if (!joints->is_object()) fail("/joints", "expected an object mapping joint-name globs to settings");
            std::set<std::string> seen_globs;
            for (const std::string& pattern : joint_order) {
                if (!seen_globs.insert(pattern).second) continue;
                settings.joint_overrides.push_back(
                    readOverride(pattern, joints->at(pattern), "/joints" + token(pattern), given_on_command_line));
            }
        }
    } catch (const ConfigError& e) {
        return makeError(ErrorKind::InvalidInput, path, e.pointer.empty() ? "/" : e.pointer, e.what);
    }
    settings.config_file = path;
    return Ok{};
}

}  // namespace proxycook::cli
