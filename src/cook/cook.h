// cook: the only place the stages meet. load -> partition -> hull -> mass -> export, per body in parallel.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "export/proxy.h"
#include "hull/hull.h"
#include "io/scene.h"
#include "skin/bones.h"

namespace proxycook {

// Per-joint settings from a config file, chosen by a glob on the joint name (fnmatch: * ? [...]). Every
// override whose pattern matches applies, in file order; a later one wins for the same key.
struct JointOverride {
    std::string pattern;
    std::optional<bool> exclude;         // no body of its own: its points merge into the nearest ancestor body
    std::optional<bool> merge_children;  // every descendant body merges into this one
    std::optional<HullMode> hull;
    std::optional<int> max_vertices;
    std::optional<int> max_planes;
    std::optional<double> tolerance;
};

struct CookSettings {
    PartitionSettings partition;
    HullSettings hull;
    double density = 1000;  // kg per model unit^3
    double total_mass = 0;  // > 0: distribute this mass over the bodies by volume (overrides density)
    // A flat or linear body with no ancestor to merge into is thickened by this much relative to its size
    // (0 = drop it instead), with a warning.
    double flat_thickness = 0.01;
    int jobs = 0;  // worker threads over bodies; 0 = hardware concurrency. Never changes the output.
    LoadOptions load;
    std::vector<JointOverride> joint_overrides;
    bool keep_points = false;  // copy each body's points into ProxyBody::points (for --report)
    std::string config_file;  // recorded in the output's settings (file name only); empty when none
};

// The hull settings for one joint: settings.hull with every matching override applied.
HullSettings hullSettingsForJoint(const CookSettings& settings, const std::string& joint_name);
bool matchesGlob(const std::string& pattern, const std::string& name);

// Cooks one input into a proxy document (not yet rendered). Errors carry the input file name.
Result<ProxyDocument> cookScene(const Scene& scene, const CookSettings& settings);

// The settings as written under "settings" in the proxy file.
SettingsList describeSettings(const CookSettings& settings);

// "proxycook X.Y.Z"
std::string generatorName();

struct ValidationProblem {
    std::string where;  // JSON pointer into the proxy file
    std::string what;
};

// The invariants every proxy file keeps: each shape passes checkHull (convex, planar faces, unit outward planes,
// closed), its mass recomputed from the shape equals the stored one (volume, centre, inertia; relative 1e-9),
// principal moments ascending and consistent with the orientation, parents acyclic, disabled pairs valid.
std::vector<ValidationProblem> validateProxyDocument(const ProxyDocument& document);

}  // namespace proxycook
