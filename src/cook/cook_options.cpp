// The table of cook settings (cook_options.h). Help texts are those of `proxycook cook --help`.
#include "cook/cook_options.h"

#include <limits>

namespace proxycook {

const char* CookOption::choiceName(int value) const {
    for (const auto& [name, v] : choices)
        if (v == value) return name;
    return "";
}

bool CookOption::choiceValue(const std::string& name, int& value) const {
    for (const auto& [n, v] : choices) {
        if (name == n) {
            value = v;
            return true;
        }
    }
    return false;
}

std::string CookOption::choiceList() const {
    std::string list;
    for (const auto& [name, v] : choices)
        list += std::string(list.empty() ? "" : ", ") + name;
    return list;
}

void CookOption::apply(const OptionValue& value, CookSettings& settings) const {
    switch (kind) {
        case OptionKind::Int:
            if (int_field) *int_field(settings) = static_cast<int>(value.integer);
            break;
        case OptionKind::Number:
            if (number_field) *number_field(settings) = value.number;
            break;
        case OptionKind::Enum:
            if (set_choice) set_choice(settings, value.choice);
            break;
        case OptionKind::String:
        case OptionKind::Regex:
            if (text_field) *text_field(settings) = value.text;
            break;
        case OptionKind::Bool:
        case OptionKind::Range:
            break;  // per-joint only
    }
}

namespace {

constexpr double kNoMax = std::numeric_limits<double>::max();

const std::vector<std::pair<const char*, int>> kHullModes{
    {"full", int(HullMode::Full)}, {"simplified", int(HullMode::Simplified)}, {"planes", int(HullMode::Planes)}};

const std::vector<std::pair<const char*, int>> kShapes{{"convex", int(ShapeMode::Convex)},
                                                       {"sphere", int(ShapeMode::Sphere)},
                                                       {"box", int(ShapeMode::Box)},
                                                       {"capsule", int(ShapeMode::Capsule)},
                                                       {"tapered-capsule", int(ShapeMode::TaperedCapsule)},
                                                       {"auto", int(ShapeMode::Auto)}};

std::vector<CookOption> buildTable() {
    std::vector<CookOption> rows;
    auto add = [&rows](CookOption row) -> CookOption& { return rows.emplace_back(std::move(row)); };

    {
        CookOption& r = add({});
        r.flag = "--hull", r.key = "hull", r.joint_key = "hull", r.kind = OptionKind::Enum, r.choices = kHullModes;
        r.default_text = "full";
        r.help =
            "full: exact convex hull; simplified: greedy volume-maximising hull with at most "
            "--max-vertices vertices (may leave points outside, reported); planes: at most "
            "--max-planes planes containing every point (at most 2N-4 vertices)";
        r.set_choice = [](CookSettings& s, int v) { s.hull.mode = HullMode(v); };
        r.get_choice = [](const CookSettings& s) { return int(s.hull.mode); };
    }
    {
        CookOption& r = add({});
        r.flag = "--shape", r.key = "shape", r.joint_key = "shape", r.kind = OptionKind::Enum, r.choices = kShapes;
        r.default_text = "convex";
        r.help =
            "Collision shape per body: convex (the --hull family), sphere, box, capsule, "
            "tapered-capsule (each the tightest found containing every point) or auto (the primitive "
            "with the least volume, if within --auto-max-excess times the full hull's, else convex)";
        r.set_choice = [](CookSettings& s, int v) { s.shape = ShapeMode(v); };
        r.get_choice = [](const CookSettings& s) { return int(s.shape); };
    }
    {
        CookOption& r = add({});
        r.flag = "--coverage", r.key = "coverage", r.kind = OptionKind::Enum;
        r.choices = {{"auto", int(CoverageMode::Auto)},
                     {"always", int(CoverageMode::Always)},
                     {"never", int(CoverageMode::Never)}};
        r.default_text = "auto";
        r.help =
            "Measure how much of the closed skinned mesh the bodies cover (quality.coverage): auto "
            "(only up to 300,000 triangles), always or never";
        r.set_choice = [](CookSettings& s, int v) { s.coverage = CoverageMode(v); };
        r.get_choice = [](const CookSettings& s) { return int(s.coverage); };
    }
    {
        CookOption& r = add({});
        r.flag = "--auto-max-excess", r.key = "autoMaxExcess", r.kind = OptionKind::Number, r.min = 1, r.max = 1e6;
        r.help = "--shape auto keeps a primitive only up to this many times the full hull's volume";
        r.number_field = [](CookSettings& s) { return &s.auto_max_excess; };
    }
    {
        CookOption& r = add({});
        r.flag = "--max-vertices", r.key = "maxVertices", r.joint_key = "maxVertices", r.kind = OptionKind::Int;
        r.min = 4, r.max = 100000;
        r.help = "Vertex budget of --hull simplified";
        r.int_field = [](CookSettings& s) { return &s.hull.max_vertices; };
    }
    {
        CookOption& r = add({});
        r.flag = "--max-planes", r.key = "maxPlanes", r.joint_key = "maxPlanes", r.kind = OptionKind::Int;
        r.min = 4, r.max = 100000;
        r.help = "Plane budget of --hull planes";
        r.int_field = [](CookSettings& s) { return &s.hull.max_planes; };
    }
    {
        CookOption& r = add({});
        r.flag = "--tolerance", r.key = "tolerance", r.joint_key = "tolerance", r.kind = OptionKind::Number;
        r.min = 0, r.max = 1;
        r.help =
            "Stop adding vertices/planes once the next changes the hull by less than T times the "
            "bone's size";
        r.number_field = [](CookSettings& s) { return &s.hull.tolerance; };
    }
    {
        CookOption& r = add({});
        r.flag = "--quantize-planes", r.key = "quantizePlanes", r.kind = OptionKind::Int, r.min = 0, r.max = 1 << 20;
        r.help = "Snap plane coefficients so that |s*p| <= K are integers (0: off)";
        r.int_field = [](CookSettings& s) { return &s.hull.quantize_planes; };
    }
    {
        CookOption& r = add({});
        r.flag = "--engine", r.key = "engine", r.kind = OptionKind::Enum;
        r.choices = {{"none", int(Engine::None)}, {"physx", int(Engine::PhysX)},   {"physx-gpu", int(Engine::PhysXGpu)},
                     {"jolt", int(Engine::Jolt)}, {"bullet", int(Engine::Bullet)}, {"unity", int(Engine::Unity)}};
        r.default_text = "none";
        r.help =
            "Apply a physics engine's convex-hull limits: physx (255 vertices/polygons), physx-gpu "
            "(64 vertices), jolt, bullet, unity (255 triangles)";
        r.set_choice = [](CookSettings& s, int v) { s.hull.engine = Engine(v); };
        r.get_choice = [](const CookSettings& s) { return int(s.hull.engine); };
    }
    {
        CookOption& r = add({});
        r.flag = "--assign", r.key = "assign", r.kind = OptionKind::Enum;
        r.choices = {{"dominant", int(AssignMode::Dominant)},
                     {"threshold", int(AssignMode::Threshold)},
                     {"split", int(AssignMode::Split)}};
        // The command line's default; PartitionSettings' own (dominant) is what a config file's key falls back to
        // in code that builds CookSettings directly.
        r.default_text = "split";
        r.help =
            "Vertex to bone assignment: split (dominant plus the seam points where two bones' weights are "
            "equal, so neighbouring bodies meet), dominant (largest weight) or threshold (every joint "
            "with weight >= --weight-threshold)";
        r.set_choice = [](CookSettings& s, int v) { s.partition.assign = AssignMode(v); };
        r.get_choice = [](const CookSettings& s) { return int(s.partition.assign); };
    }
    {
        CookOption& r = add({});
        r.flag = "--weight-threshold", r.key = "weightThreshold", r.kind = OptionKind::Number;
        r.min = 0, r.max = 1, r.min_exclusive = true;
        r.help = "Minimum weight for --assign threshold, in (0, 1]";
        r.number_field = [](CookSettings& s) { return &s.partition.weight_threshold; };
    }
    {
        CookOption& r = add({});
        r.flag = "--min-points", r.key = "minPoints", r.kind = OptionKind::Int, r.min = 0, r.max = 1 << 30;
        r.help = "Bones with fewer distinct points merge into their nearest ancestor body";
        r.int_field = [](CookSettings& s) { return &s.partition.min_points; };
    }
    {
        CookOption& r = add({});
        r.flag = "--min-size", r.key = "minSize", r.kind = OptionKind::Number, r.min = 0, r.max = kNoMax;
        r.has_max = false;
        r.help = "Bones whose points' bounding-box diagonal is below S (model units) merge likewise";
        r.number_field = [](CookSettings& s) { return &s.partition.min_size; };
    }
    {
        CookOption& r = add({});
        r.flag = "--include", r.key = "include", r.kind = OptionKind::Regex;
        r.help = "Only joints whose names match this ECMAScript regex get bodies (others merge upward)";
        r.text_field = [](CookSettings& s) { return &s.partition.include_regex; };
    }
    {
        CookOption& r = add({});
        r.flag = "--exclude", r.key = "exclude", r.kind = OptionKind::Regex;
        r.help = "Joints whose names match this regex get no body of their own (they merge upward)";
        r.text_field = [](CookSettings& s) { return &s.partition.exclude_regex; };
    }
    {
        CookOption& r = add({});
        r.flag = "--flat-thickness", r.key = "flatThickness", r.kind = OptionKind::Number, r.min = 0, r.max = 1;
        r.help =
            "A flat or linear body with no ancestor body to merge into gets this thickness, relative "
            "to its size (0: drop it)";
        r.number_field = [](CookSettings& s) { return &s.flat_thickness; };
    }
    {
        CookOption& r = add({});
        r.flag = "--density", r.key = "density", r.kind = OptionKind::Number, r.min = 0, r.max = kNoMax;
        r.min_exclusive = true, r.has_max = false;
        r.help = "Density in kg/m^3 (hulls mapped to metres)";
        r.number_field = [](CookSettings& s) { return &s.density; };
    }
    {
        CookOption& r = add({});
        r.flag = "--total-mass", r.key = "totalMass", r.kind = OptionKind::Number, r.min = 0, r.max = kNoMax;
        r.min_exclusive = true, r.has_max = false;
        r.help = "Distribute this total mass (kg) by volume";
        r.cli_default = false;
        r.number_field = [](CookSettings& s) { return &s.total_mass; };
    }

    // Per-joint only, and the ragdoll options whose per-joint keys mean the same for one joint.
    {
        CookOption& r = add({});
        r.joint_key = "exclude", r.kind = OptionKind::Bool;
        r.help = "true: the joint gets no body of its own; its points merge into the nearest ancestor body";
        r.set_joint = [](JointOverride& o, const OptionValue& v) { o.exclude = v.flag; };
    }
    {
        CookOption& r = add({});
        r.joint_key = "mergeChildren", r.kind = OptionKind::Bool;
        r.help = "true: every descendant body merges into this joint's body";
        r.set_joint = [](JointOverride& o, const OptionValue& v) { o.merge_children = v.flag; };
    }
    {
        CookOption& r = add({});
        r.flag = "--swing", r.joint_key = "swing", r.kind = OptionKind::Number, r.min = 0, r.max = 180;
        r.min_exclusive = true;
        r.help = "--bodies ragdoll: cone half-angle (degrees) of a joint no animation moves";
        r.number_field = [](CookSettings& s) { return &s.ragdoll.limits.default_swing_deg; };
        r.set_joint = [](JointOverride& o, const OptionValue& v) { o.swing_deg = v.number; };
    }
    for (const char* key : {"twist", "swing1", "swing2"}) {
        CookOption& r = add({});
        r.joint_key = key, r.kind = OptionKind::Range, r.min = -180, r.max = 180;
        const bool twist = std::string(key) == "twist";
        r.range_noun = twist ? "twist" : "swing";
        r.help = twist ? "--bodies ragdoll: this joint's twist range [min, max] in degrees"
                       : "--bodies ragdoll: this joint's swing range [min, max] in degrees about one swing axis";
        if (twist)
            r.set_joint = [](JointOverride& o, const OptionValue& v) { o.twist_deg = std::make_pair(v.low, v.high); };
        else if (std::string(key) == "swing1")
            r.set_joint = [](JointOverride& o, const OptionValue& v) { o.swing1_deg = std::make_pair(v.low, v.high); };
        else
            r.set_joint = [](JointOverride& o, const OptionValue& v) { o.swing2_deg = std::make_pair(v.low, v.high); };
    }
    {
        CookOption& r = add({});
        r.flag = "--swing-limits", r.joint_key = "swingLimits", r.kind = OptionKind::Enum;
        r.choices = {{"axes", int(SwingLimitKind::Axes)}, {"cone", int(SwingLimitKind::Cone)}};
        r.default_text = "axes";
        r.help =
            "--bodies ragdoll: axes (each swing axis its own [min, max]: two 1D limits, one-sided "
            "ranges stay one-sided) or cone (one circular cone about the twist axis, symmetric)";
        r.set_choice = [](CookSettings& s, int v) { s.ragdoll.limits.swing_kind = SwingLimitKind(v); };
        r.get_choice = [](const CookSettings& s) { return int(s.ragdoll.limits.swing_kind); };
        r.set_joint = [](JointOverride& o, const OptionValue& v) { o.swing_kind = SwingLimitKind(v.choice); };
    }
    {
        CookOption& r = add({});
        r.flag = "--limit-margin", r.kind = OptionKind::Number, r.min = 0, r.max = 180;
        r.help = "--bodies ragdoll: degrees added on each side of the range the animations move a joint";
        r.number_field = [](CookSettings& s) { return &s.ragdoll.limits.margin_deg; };
    }
    return rows;
}

template <typename Match>
const CookOption* find(Match match) {
    for (const CookOption& row : cookOptions())
        if (match(row)) return &row;
    return nullptr;
}

}  // namespace

const std::vector<CookOption>& cookOptions() {
    static const std::vector<CookOption> table = buildTable();
    return table;
}

const CookOption* optionByFlag(const std::string& flag) {
    return find([&](const CookOption& r) { return r.flag && flag == r.flag; });
}

const CookOption* optionByKey(const std::string& key) {
    return find([&](const CookOption& r) { return r.key && key == r.key; });
}

const CookOption* optionByJointKey(const std::string& joint_key) {
    return find([&](const CookOption& r) { return r.joint_key && joint_key == r.joint_key; });
}

const char* optionChoiceName(const char* key, int value) {
    const CookOption* row = optionByKey(key);
    if (!row) row = optionByJointKey(key);
    return row ? row->choiceName(value) : "";
}

}  // namespace proxycook
