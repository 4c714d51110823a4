// --config FILE.json: cook settings as JSON (schemas/cook-config.schema.json), with per-joint overrides by glob.
// Precedence: command line > per-joint override > config file > defaults.
#include "cli/config.h"

#include "cli/commands.h"
#include "common/input_file.h"
#include "common/json_nesting.h"
#include "common/name_match.h"

#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

namespace proxycook::cli {

namespace {

// A sorted map (ordered_json inserts in O(n), so 200,000 globs took minutes); the file order of the joint globs,
// which decides how overrides apply, is recorded while parsing (applyConfigFile).
using Json = nlohmann::json;

struct ConfigError {
    std::string pointer;
    std::string what;
};

[[noreturn]] void fail(const std::string& pointer, const std::string& what) { throw ConfigError{pointer, what}; }

// "/" + the key as one RFC 6901 reference token.
std::string token(const std::string& key) { return "/" + escapePointerToken(key); }

std::string getString(const Json& v, const std::string& p, std::initializer_list<const char*> allowed = {}) {
    if (!v.is_string()) fail(p, "expected a string");
    std::string s = v.get<std::string>();
    if (allowed.size() == 0) return s;
    std::string list;
    for (const char* a : allowed) {
        if (s == a) return s;
        list += std::string(list.empty() ? "" : ", ") + a;
    }
    fail(p, "expected one of " + list);
}

double getNumber(const Json& v, const std::string& p, double min, double max, bool exclusive_min = false) {
    if (!v.is_number()) fail(p, "expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d) || d < min || d > max || (exclusive_min && d == min)) {
        fail(p, "out of range " + std::string(exclusive_min ? "(" : "[") + std::to_string(min) + ", " +
                    std::to_string(max) + "]");
    }
    return d;
}

int getInt(const Json& v, const std::string& p, int64_t min, int64_t max) {
    if (!v.is_number_integer()) fail(p, "expected an integer");
    const int64_t i = v.get<int64_t>();
    if (i < min || i > max) fail(p, "out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    return static_cast<int>(i);
}

// A regex setting, checked here so that a bad one names the config file and its JSON pointer (exit 3).
std::string getRegex(const Json& v, const std::string& p) {
    std::string s = getString(v, p);
    if (!s.empty())
        if (auto re = NameRegex::compile(s, p); !re) fail(p, re.error().what);
    return s;
}

bool getBool(const Json& v, const std::string& p) {
    if (!v.is_boolean()) fail(p, "expected true or false");
    return v.get<bool>();
}

HullMode hullMode(const std::string& s) {
    return s == "simplified" ? HullMode::Simplified : (s == "planes" ? HullMode::Planes : HullMode::Full);
}

Engine engine(const std::string& s) {
    if (s == "physx") return Engine::PhysX;
    if (s == "physx-gpu") return Engine::PhysXGpu;
    if (s == "jolt") return Engine::Jolt;
    if (s == "bullet") return Engine::Bullet;
    if (s == "unity") return Engine::Unity;
    return Engine::None;
}

// One top-level key: the command-line option it mirrors, and how to apply its value.
struct TopKey {
    const char* key;
    const char* option;
    std::function<void(const Json&, const std::string&, CookSettings&)> apply;
};

const std::vector<TopKey>& topKeys() {
    static const std::vector<TopKey> keys{
        {"hull", "--hull",
         [](const Json& v, const std::string& p, CookSettings& s) {
             s.hull.mode = hullMode(getString(v, p, {"full", "simplified", "planes"}));
         }},
        {"shape", "--shape",
         [](const Json& v, const std::string& p, CookSettings& s) {
             s.shape =
                 *parseShapeMode(getString(v, p, {"convex", "sphere", "box", "capsule", "tapered-capsule", "auto"}));
         }},
        {"coverage", "--coverage",
         [](const Json& v, const std::string& p, CookSettings& s) {
             const std::string mode = getString(v, p, {"auto", "always", "never"});
             s.coverage = mode == "always"  ? CoverageMode::Always
                          : mode == "never" ? CoverageMode::Never
                                            : CoverageMode::Auto;
         }},
        {"autoMaxExcess", "--auto-max-excess",
         [](const Json& v, const std::string& p, CookSettings& s) { s.auto_max_excess = getNumber(v, p, 1, 1e6); }},
        {"maxVertices", "--max-vertices",
         [](const Json& v, const std::string& p, CookSettings& s) { s.hull.max_vertices = getInt(v, p, 4, 100000); }},
        {"maxPlanes", "--max-planes",
         [](const Json& v, const std::string& p, CookSettings& s) { s.hull.max_planes = getInt(v, p, 4, 100000); }},
        {"tolerance", "--tolerance",
         [](const Json& v, const std::string& p, CookSettings& s) { s.hull.tolerance = getNumber(v, p, 0, 1); }},
        {"quantizePlanes", "--quantize-planes",
         [](const Json& v, const std::string& p, CookSettings& s) {
             s.hull.quantize_planes = getInt(v, p, 0, 1 << 20);
         }},
        {"engine", "--engine",
         [](const Json& v, const std::string& p, CookSettings& s) {
             s.hull.engine = engine(getString(v, p, {"none", "physx", "physx-gpu", "jolt", "bullet", "unity"}));
         }},
        {"assign", "--assign",
         [](const Json& v, const std::string& p, CookSettings& s) {
             const std::string mode = getString(v, p, {"dominant", "threshold", "split"});
             s.partition.assign = mode == "threshold" ? AssignMode::Threshold
                                  : mode == "split"   ? AssignMode::Split
                                                      : AssignMode::Dominant;
         }},
        {"weightThreshold", "--weight-threshold",
         [](const Json& v, const std::string& p, CookSettings& s) {
             s.partition.weight_threshold = getNumber(v, p, 0, 1, true);
         }},
        {"minPoints", "--min-points",
         [](const Json& v, const std::string& p, CookSettings& s) {
             s.partition.min_points = getInt(v, p, 0, 1 << 30);
         }},
        {"minSize", "--min-size",
         [](const Json& v, const std::string& p, CookSettings& s) {
             s.partition.min_size = getNumber(v, p, 0, std::numeric_limits<double>::max());
         }},
        {"include", "--include",
         [](const Json& v, const std::string& p, CookSettings& s) { s.partition.include_regex = getRegex(v, p); }},
        {"exclude", "--exclude",
         [](const Json& v, const std::string& p, CookSettings& s) { s.partition.exclude_regex = getRegex(v, p); }},
        {"flatThickness", "--flat-thickness",
         [](const Json& v, const std::string& p, CookSettings& s) { s.flat_thickness = getNumber(v, p, 0, 1); }},
        {"density", "--density",
         [](const Json& v, const std::string& p, CookSettings& s) {
             s.density = getNumber(v, p, 0, std::numeric_limits<double>::max(), true);
         }},
        {"totalMass", "--total-mass",
         [](const Json& v, const std::string& p, CookSettings& s) {
             s.total_mass = getNumber(v, p, 0, std::numeric_limits<double>::max(), true);
         }},
    };
    return keys;
}

JointOverride readOverride(const std::string& pattern, const Json& v, const std::string& p,
                           const std::function<bool(const char*)>& given_on_command_line) {
    if (!v.is_object()) fail(p, "expected an object of per-joint settings");
    if (std::string why; !checkGlob(pattern, why)) fail(p, "the joint-name glob '" + pattern + "' " + why);
    JointOverride o;
    o.pattern = pattern;
    for (const auto& [key, value] : v.items()) {
        const std::string kp = p + token(key);
        if (key == "exclude") {
            o.exclude = getBool(value, kp);
        } else if (key == "mergeChildren") {
            o.merge_children = getBool(value, kp);
        } else if (key == "hull") {
            const HullMode mode = hullMode(getString(value, kp, {"full", "simplified", "planes"}));
            if (!given_on_command_line("--hull")) o.hull = mode;
        } else if (key == "maxVertices") {
            const int n = getInt(value, kp, 4, 100000);
            if (!given_on_command_line("--max-vertices")) o.max_vertices = n;
        } else if (key == "maxPlanes") {
            const int n = getInt(value, kp, 4, 100000);
            if (!given_on_command_line("--max-planes")) o.max_planes = n;
        } else if (key == "tolerance") {
            const double t = getNumber(value, kp, 0, 1);
            if (!given_on_command_line("--tolerance")) o.tolerance = t;
        } else if (key == "swing") {
            o.swing_deg = getNumber(value, kp, 0, 180, true);
        } else if (key == "twist") {
            if (!value.is_array() || value.size() != 2) fail(kp, "expected [min, max] in degrees");
            const double lo = getNumber(value[0], kp + "/0", -180, 180);
            const double hi = getNumber(value[1], kp + "/1", -180, 180);
            if (!(lo < hi)) fail(kp, "the twist minimum must be below its maximum");
            o.twist_deg = std::make_pair(lo, hi);
        } else if (key == "swing1" || key == "swing2") {
            if (!value.is_array() || value.size() != 2) fail(kp, "expected [min, max] in degrees");
            const double lo = getNumber(value[0], kp + "/0", -180, 180);
            const double hi = getNumber(value[1], kp + "/1", -180, 180);
            if (!(lo < hi)) fail(kp, "the swing minimum must be below its maximum");
            (key == "swing1" ? o.swing1_deg : o.swing2_deg) = std::make_pair(lo, hi);
        } else if (key == "swingLimits") {
            o.swing_kind =
                getString(value, kp, {"cone", "axes"}) == "cone" ? SwingLimitKind::Cone : SwingLimitKind::Axes;
        } else if (key == "shape") {
            const ShapeMode mode = *parseShapeMode(
                getString(value, kp, {"convex", "sphere", "box", "capsule", "tapered-capsule", "auto"}));
            if (!given_on_command_line("--shape")) o.shape = mode;
        } else {
            fail(kp,
                 "unknown per-joint setting (known: exclude, mergeChildren, hull, maxVertices, maxPlanes, "
                 "tolerance, shape, swing, twist, swing1, swing2, swingLimits)");
        }
    }
    return o;
}

// Records the keys at depth 1 and those of the depth-1 object "joints", in order; builds no values.
struct KeyOrder : nlohmann::json_sax<Json> {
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
    Json::sax_parse(*text, &order);
    const std::vector<std::string>& top_order = order.top;
    const std::vector<std::string>& joint_order = order.joints;
    const Json root = Json::parse(*text, nullptr, false);
    if (root.is_discarded()) return makeError(ErrorKind::InvalidInput, path, "", "the config file is not valid JSON");
    try {
        if (!root.is_object()) fail("", "expected a JSON object");
        std::set<std::string> seen;
        for (const std::string& key : top_order) {
            if (key == "$schema" || key == "joints" || !seen.insert(key).second) continue;
            const Json& value = root.at(key);
            const TopKey* known = nullptr;
            for (const TopKey& k : topKeys()) {
                if (key == k.key) known = &k;
            }
            if (!known) fail(token(key), "unknown setting (see schemas/cook-config.schema.json)");
            // The command line wins; the value is still checked.
            CookSettings scratch;
            known->apply(value, token(key), scratch);
            // --density and --total-mass exclude each other: either on the command line beats both in the file.
            const bool mass_given = given_on_command_line("--density") || given_on_command_line("--total-mass");
            const bool is_mass_key = key == "density" || key == "totalMass";
            if (!given_on_command_line(known->option) && !(is_mass_key && mass_given)) {
                known->apply(value, token(key), settings);
            }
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
