// cook: the only place the stages meet. load -> partition -> hull -> mass -> export, per body in parallel.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "cook/coverage_quality.h"
#include "cook/option_value.h"
#include "cook/shape_mode.h"
#include "export/proxy.h"
#include "hull/hull.h"
#include "io/scene.h"
#include "skin/bones.h"
#include "skin/joint_limits.h"

namespace proxycook {

struct CookOption;  // cook/cook_options.h

// Per-joint settings from a config file, chosen by a glob on the joint name (fnmatch: * ? [...]). Every
// override whose pattern matches applies, in file order; a later one wins for the same key.
struct JointOverride {
    std::string pattern;
    std::optional<bool> exclude;         // no body of its own: its points merge into the nearest ancestor body
    std::optional<bool> merge_children;  // every descendant body merges into this one
    // The per-body settings this joint overrides: the option table's rows with both a top-level and a per-joint key
    // (hull, maxVertices, maxPlanes, tolerance, shape), each applied through its row (CookOption::apply) to the
    // joint's copy of the same CookSettings field the command line sets. One entry per row, in the order first
    // given; setBodySetting replaces a repeated key's value.
    struct BodySetting {
        const CookOption* row = nullptr;
        OptionValue value;
    };
    std::vector<BodySetting> body_settings;
    // --bodies ragdoll: this joint's limits, replacing what the animations (or the defaults) gave. Degrees.
    std::optional<double> swing_deg;                     // cone half-angle, in (0, 180]
    std::optional<std::pair<double, double>> twist_deg;  // [min, max], in [-180, 180], min < max
    // Per swing axis [min, max] in [-180, 180], min < max (the joint's swing becomes per-axis); `swing_kind` switches
    // the joint between the cone and the per-axis swing limits (--swing-limits for this joint). A `swing` override
    // without swing1/swing2 makes the joint a cone (both axes [-swing, swing]) unless swing_kind says otherwise.
    std::optional<std::pair<double, double>> swing1_deg, swing2_deg;
    std::optional<SwingLimitKind> swing_kind;

    void setBodySetting(const CookOption& row, const OptionValue& value);
};

// --bodies ragdoll (issue 15): one joint per parent/child body pair, limits from the file's animations
// (skin/joint_limits.h), masses stabilised along each chain (mass/ragdoll_stabilize.h) unless `stabilize` is off.
struct RagdollSettings {
    bool enabled = false;
    bool stabilize = true;      // --no-stabilize turns it off
    JointLimitSettings limits;  // --limit-margin, --swing, --twist
};

struct CookSettings {
    PartitionSettings partition;
    HullSettings hull;
    ShapeMode shape = ShapeMode::Convex;  // --shape (cook/shape_mode.h)
    double auto_max_excess = 1.5;         // --auto-max-excess: auto keeps a primitive up to this × hull volume
    double density = 1000;  // kg/m^3, applied to each body's hull mapped to metres (mass/mass.h MetricFrame);
                            // cookScene refuses values outside [kMinDensity, kMaxDensity] (Usage, "bad-density")
    double total_mass = 0;  // != 0: distribute this mass (kg, in [1e-9, 1e12]) over the bodies by metric volume
    // A flat or linear body with no ancestor to merge into is thickened by this much relative to its size
    // (0 = drop it instead), with a warning.
    double flat_thickness = 0.01;
    int jobs = 0;  // worker threads over bodies; 0 = hardware concurrency. Never changes the output.
    LoadOptions load;
    std::vector<JointOverride> joint_overrides;
    bool keep_points = false;                    // copy each body's points into ProxyBody::points (for --report)
    std::string config_file;                     // recorded in the output's settings (file name only); empty when none
    CoverageMode coverage = CoverageMode::Auto;  // document-level quality.coverage (cook/coverage_quality.h)
    RagdollSettings ragdoll;                     // --bodies ragdoll
};

// The hull settings for one joint: settings.hull with every matching override applied.
HullSettings hullSettingsForJoint(const CookSettings& settings, const std::string& joint_name);
// The shape for one joint: settings.shape with every matching override applied.
ShapeMode shapeModeForJoint(const CookSettings& settings, const std::string& joint_name);
bool matchesGlob(const std::string& pattern, const std::string& name);

// Cooks one input into a proxy document (not yet rendered). Errors carry the input file name. Besides the stages'
// errors: Usage ("bad-density", "bad-total-mass"), InvalidInput ("singular-joint-transform": a body's joint has a
// zero or collapsed world scale at the rest pose), Processing ("mass-out-of-range": a mass or moment that is not a
// positive normal number). With --engine jolt, hull vertices within 0.1 mm (metric) of the hull of the other vertices
// are dropped so Jolt's float32 builder accepts the hull. Adds one "engine-limit-exceeded" warning when no engine is
// set and some hull breaks a common engine's convex-hull limit.
Result<ProxyDocument> cookScene(const Scene& scene, const CookSettings& settings);

// The settings as written under "settings" in the proxy file.
SettingsList describeSettings(const CookSettings& settings);

}  // namespace proxycook
