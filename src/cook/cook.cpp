#include "cook/cook.h"
#include "common/version.h"
#include "cook/cook_options.h"
#include "cook/ragdoll.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include <fnmatch.h>

#include "common/name_match.h"
#include "common/parallel.h"
#include "hull/body_overlap.h"
#include "mass/mass.h"

namespace proxycook {

namespace {

struct BodyResult {
    std::optional<ConvexHull> hull;
    std::optional<Error> error;  // set when the hull failed
    std::vector<Warning> warnings;
    double full_hull_volume = 0;
    MassProperties mass;
    HullContainment containment;
    std::optional<BodyPrimitive> primitive;  // --shape: the body's primitive (else the hull is its shape)
};

// No solid hull (too few points, collinear, coplanar, flat within rounding): the body merges into its parent or is
// thickened. Decided from the hull stage's status enum; "degenerate-mass" is the mass stage's own code.
bool isDegenerateFailure(const Error& error) {
    if (const std::optional<HullStatus> status = hullStatusOf(error)) return hullStatusIsDegenerate(*status);
    return error.code == "degenerate-mass";
}

std::string describeBody(const BonePoints& body) {
    return "skin " + std::to_string(body.skin) + " joint " + std::to_string(body.joint) + " node " +
           std::to_string(body.node) + " '" + body.name + "'";
}

// A flat or linear point set has no solid hull. When it cannot merge into an ancestor, it is given a thickness
// instead: copies of the points offset by +-thickness/2 along the plane normal (coplanar sets) or along two
// directions perpendicular to the line (collinear sets). Returns false when the points span less than a line.
bool thickenFlatPoints(std::vector<Vec3>& points, double relative_thickness) {
    if (points.size() < 2) return false;
    // Farthest pair from the first point, then the point farthest from that line: a well-conditioned frame.
    const Vec3 origin = points[0];
    Vec3 a = origin, b = origin;
    double best = 0;
    for (const Vec3& p : points) {
        const double d = length(p - origin);
        if (d > best) best = d, a = p;
    }
    best = 0;
    for (const Vec3& p : points) {
        const double d = length(p - a);
        if (d > best) best = d, b = p;
    }
    const double span = length(b - a);
    if (!(span > 0)) return false;
    const Vec3 axis = (b - a) / span;
    // "T times its size": the size is the body's own bounding-box diagonal (as --min-size), not the frame's span.
    Aabb box;
    for (const Vec3& p : points)
        box.add(p);
    const double size = box.diagonal();
    Vec3 normal;
    double widest = 0;
    for (const Vec3& p : points) {
        const Vec3 c = cross(axis, p - a);
        const double w = length(c);
        if (w > widest) widest = w, normal = c / w;
    }
    const double h = 0.5 * relative_thickness * size;
    std::vector<Vec3> offsets;
    if (widest > 1e-9 * size) {
        offsets = {normal * h, normal * -h};
    } else {
        // A line: any two directions perpendicular to it.
        const Vec3 helper = std::fabs(axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
        const Vec3 u = cross(axis, helper) / length(cross(axis, helper));
        const Vec3 v = cross(axis, u);
        offsets = {u * h, u * -h, v * h, v * -h};
    }
    std::vector<Vec3> thick;
    thick.reserve(points.size() * offsets.size());
    for (const Vec3& offset : offsets) {
        for (const Vec3& p : points)
            thick.push_back(p + offset);
    }
    points = std::move(thick);
    return true;
}

// Jolt's hull builder works in float32 with its hull tolerance (1e-6 m in our tests) and merges faces that are
// coplanar within it; around a vertex that stands only a few micrometres out of the hull of the others, that merge
// can leave the vertex outside by more than the tolerance, and Jolt refuses the whole hull ("Hull building failed,
// point N had an error of 4e-06": a 2 cm Mixamo finger joint). With --engine jolt, hull vertices closer than
// kJoltPruneMetres (100x that tolerance: seam points from --assign split stood 10-55 µm out of near-coplanar
// faces on CesiumMan and Jolt refused them at 10 µm) to the hull of the remaining vertices are dropped, rounds of
// non-adjacent vertices at a time until none is left; the hull changes by less than that distance. `max_stretch` is the
// metric stretch's largest singular value (metres per local unit along the most stretched axis), so the local threshold
// is conservative. Returns the pruned hull, or the input when nothing qualifies or a rebuild fails.
constexpr double kJoltPruneMetres = 1e-4;

ConvexHull pruneForJolt(const ConvexHull& input, double max_stretch) {
    const double threshold = kJoltPruneMetres / max_stretch;
    ConvexHull hull = input;
    for (int round = 0; round < 16 && hull.vertices.size() > 4; ++round) {
        const size_t n = hull.vertices.size();
        std::vector<std::pair<double, size_t>> close;  // (distance outside the others' hull, vertex)
        // Cheap lower bound first: with v's normal (the sum of its faces' normals), the gap between v and the
        // highest other vertex along it bounds v's distance to the others' hull from below; most vertices are far.
        std::vector<Vec3> normals(n);
        for (size_t f = 0; f < hull.faces.size(); ++f)
            for (int v : hull.faces[f])
                normals[static_cast<size_t>(v)] += hull.planes[f].normal;
        std::vector<Vec3> others;
        for (size_t i = 0; i < n; ++i) {
            const Vec3 normal = normals[i];
            double highest = -HUGE_VAL;
            for (size_t u = 0; u < n; ++u)
                if (u != i) highest = std::max(highest, dot(normal, hull.vertices[u]));
            const double norm = length(normal);
            if (norm > 0 && (dot(normal, hull.vertices[i]) - highest) / norm >= threshold) continue;
            others.assign(hull.vertices.begin(), hull.vertices.end());
            others.erase(others.begin() + static_cast<std::ptrdiff_t>(i));
            auto without = buildFullHull(others);
            if (!without) continue;
            double distance = 0;
            for (const Plane& plane : without->planes)
                distance = std::max(distance, plane.distance(hull.vertices[i]));
            if (distance < threshold) close.emplace_back(distance, i);
        }
        if (close.empty()) break;
        std::sort(close.begin(), close.end());
        // Non-adjacent vertices only (no shared face), nearest first: removing one changes its neighbours' distances.
        std::vector<bool> blocked(n, false), drop(n, false);
        for (const auto& [distance, i] : close) {
            if (blocked[i]) continue;
            drop[i] = true;
            for (const auto& face : hull.faces) {
                if (std::find(face.begin(), face.end(), static_cast<int>(i)) == face.end()) continue;
                for (int v : face)
                    blocked[static_cast<size_t>(v)] = true;
            }
        }
        std::vector<Vec3> kept;
        for (size_t i = 0; i < n; ++i)
            if (!drop[i]) kept.push_back(hull.vertices[i]);
        auto rebuilt = buildFullHull(kept);
        if (!rebuilt) break;
        hull = std::move(rebuilt).value();
    }
    return hull;
}

double largestSingularValue(const Mat3& stretch) {
    // P is symmetric positive definite: its largest eigenvalue is bounded by the largest row sum of |entries|.
    double bound = 0;
    for (const auto& row : stretch.rows)
        bound = std::max(bound, std::fabs(row[0]) + std::fabs(row[1]) + std::fabs(row[2]));
    return bound;
}

// Hull, full-hull volume and mass of one body (mass and inertia through its metric stretch: kg, kg·m²). Never
// throws; failures land in result.error.
BodyResult cookBody(const BonePoints& body, const CookSettings& settings, const MetricFrame& frame,
                    std::optional<Vec3> preferred_axis) {
    const Mat3& stretch = frame.stretch;
    BodyResult result;
    const HullSettings hull_settings = hullSettingsForJoint(settings, body.name);
    HullReport report;
    auto hull = buildHull(body.points, hull_settings, result.warnings, report);
    if (!hull) {
        result.error = hull.error();
        return result;
    }
    if (hull_settings.engine == Engine::Jolt) {
        ConvexHull pruned = pruneForJolt(*hull, largestSingularValue(stretch));
        if (pruned.vertices.size() != hull->vertices.size()) {
            report.containment = measureContainment(pruned, body.points, report.check_tolerance);
            if (report.mode_used == HullMode::Full && !report.full_hull) report.full_hull = *hull;
            report.mode_used = HullMode::Simplified;
            *hull = std::move(pruned);
        }
    }
    auto mass = computeHullMassMetric(*hull, settings.density, stretch);
    if (!mass) {
        result.error = mass.error();
        return result;
    }
    // A budgeted or engine-pruned hull can be thinner than the full hull the stage judged: the one flatness rule
    // (hullIsFlat, the hull stage's) applies to the hull as written, and a flat one merges or thickens like any
    // other degenerate body.
    if (hullIsFlat(*hull)) {
        result.error = makeError(ErrorKind::Processing, {}, {},
                                 "the hull is thinner than 2^-20 of its size (flat within float32 rounding)",
                                 hullStatusCode(HullStatus::Flat));
        return result;
    }
    result.mass = *mass;
    if (report.mode_used == HullMode::Full) {
        result.full_hull_volume = mass->volume;
    } else {
        // Budgeted modes hand back the full hull they checked; an engine limit that coarsened a full hull did not.
        auto full = report.full_hull ? Result<ConvexHull>(*report.full_hull) : buildFullHull(body.points);
        if (!full) {
            result.error = full.error();
            return result;
        }
        auto full_mass = computeHullMass(*full, 1.0);
        if (!full_mass) {
            result.error = full_mass.error();
            return result;
        }
        result.full_hull_volume = full_mass->volume;
    }
    if (const ShapeMode shape_mode = shapeModeForJoint(settings, body.name); shape_mode != ShapeMode::Convex) {
        std::optional<ConvexHull> full_hull = report.mode_used == HullMode::Full ? *hull : report.full_hull;
        if (!full_hull) {
            if (auto built = buildFullHull(body.points)) full_hull = std::move(built).value();
        }
        if (full_hull)
            result.primitive =
                fitBodyPrimitive(shape_mode, body.points, *full_hull, result.full_hull_volume, preferred_axis,
                                 settings.density, frame, settings.auto_max_excess, result.warnings);
    }
    // Measured against the hull as written (after any quantising or engine limit), at buildHull's check tolerance.
    result.containment = report.containment;
    result.hull = std::move(hull).value();
    return result;
}

// The bone direction of body `index` in its joint frame: towards the bind-pose origin of its first child body
// (the capsule fit's preferred axis); nullopt for a leaf.
std::optional<Vec3> boneDirection(const Partition& partition, int index) {
    const BonePoints& body = partition.bodies[static_cast<size_t>(index)];
    for (const BonePoints& child : partition.bodies) {
        if (child.parent_body != index) continue;
        Mat4 child_bind;
        if (!invertAffine(child.inverse_bind, child_bind)) continue;
        const Vec3 d = transformPoint(body.inverse_bind, transformPoint(child_bind, Vec3{}));
        if (isFinite(d) && length(d) > 0) return d;
    }
    return std::nullopt;
}

// Runs cookBody over `indices` on `jobs` threads; each result goes to its own slot, so the order of completion
// never reaches the output.
void cookBodies(const Partition& partition, const std::vector<int>& indices, const CookSettings& settings,
                const std::map<int, MetricFrame>& frames, std::map<int, BodyResult>& results_by_node) {
    std::vector<BodyResult> slots(indices.size());
    parallelFor(indices.size(), resolveJobs(settings.jobs), [&](size_t i) {
        try {
            const BonePoints& body = partition.bodies[static_cast<size_t>(indices[i])];
            slots[i] = cookBody(body, settings, frames.at(body.node), boneDirection(partition, indices[i]));
        } catch (const std::exception& e) {  // e.g. out of memory: this body fails, with a message
            slots[i].error = makeError(ErrorKind::Processing, "", "", std::string("internal error: ") + e.what());
        }
    });
    for (size_t i = 0; i < indices.size(); ++i) {
        results_by_node[partition.bodies[static_cast<size_t>(indices[i])].node] = std::move(slots[i]);
    }
}

bool overrideFlag(const CookSettings& settings, const std::string& name, std::optional<bool> JointOverride::*field) {
    bool value = false;
    for (const JointOverride& o : settings.joint_overrides) {
        if ((o.*field).has_value() && matchesGlob(o.pattern, name)) value = *(o.*field);
    }
    return value;
}

// Every descendant of a mergeChildren body merges into it (deepest first, so chains carry their points up).
void mergeChildrenBodies(const CookSettings& settings, Partition& partition) {
    // Each body's flag once (bodies x globs matches), not once per descendant: 200,000 globs stay fast.
    std::vector<char> merging(partition.bodies.size());
    for (size_t b = 0; b < partition.bodies.size(); ++b)
        merging[b] = overrideFlag(settings, partition.bodies[b].name, &JointOverride::merge_children);
    for (int i = static_cast<int>(partition.bodies.size()) - 1; i >= 0; --i) {
        bool under_merging_ancestor = false;
        for (int p = partition.bodies[static_cast<size_t>(i)].parent_body; p >= 0;
             p = partition.bodies[static_cast<size_t>(p)].parent_body) {
            if (static_cast<size_t>(p) < merging.size() && merging[static_cast<size_t>(p)]) {
                under_merging_ancestor = true;
                break;
            }
        }
        if (under_merging_ancestor) mergeBodyIntoParent(partition, i, "an ancestor has mergeChildren");
    }
}

// One metric frame per body node: the node's world transform at the rest pose (scene hierarchy, TRS or matrix, no
// animation). That is the transform an engine applies to the collider node we hang under the joint, so it maps the
// collider's joint-local units to metres whatever the inverse bind matrices say: they only define the joint-local
// coordinates of the skinned points, and the part of the mesh a joint skins renders at world(J)·IBM(J)·p, exactly
// where the collider's world(J)·(IBM(J)·p) lies, even when the rest pose is not the bind pose.
Result<std::map<int, MetricFrame>> metricFrames(const Scene& scene, const Partition& partition) {
    const std::vector<Mat4> world = computeWorldTransforms(scene);
    std::map<int, MetricFrame> frames;
    for (const BonePoints& body : partition.bodies) {
        if (body.node < 0 || static_cast<size_t>(body.node) >= world.size()) {
            return makeError(ErrorKind::InvalidInput, scene.file, describeBody(body), "joint node out of range",
                             "invalid-skin");
        }
        auto frame = computeMetricFrame(world[static_cast<size_t>(body.node)]);
        if (!frame) {
            Error error = frame.error();
            error.file = scene.file;
            error.where = describeBody(body);
            return error;
        }
        frames[body.node] = *frame;
    }
    return frames;
}

// Refuses densities and total masses no real body has (config files reach here without the CLI's checks).
Status checkMassSettings(const CookSettings& settings, const std::string& file) {
    char text[64];
    if (settings.total_mass != 0) {
        if (!(settings.total_mass >= 1e-9 && settings.total_mass <= 1e12)) {
            std::snprintf(text, sizeof text, "%.6g", settings.total_mass);
            return makeError(ErrorKind::Usage, file, "totalMass",
                             std::string("total mass ") + text + " kg is outside [1e-9, 1e12] kg", "bad-total-mass");
        }
        return Ok{};
    }
    if (!(settings.density >= kMinDensity && settings.density <= kMaxDensity)) {
        std::snprintf(text, sizeof text, "%.6g", settings.density);
        return makeError(ErrorKind::Usage, file, "density",
                         std::string("density ") + text +
                             " kg/m³ is outside [1e-06, 1e+06] kg/m³ (real materials lie "
                             "between about 1 and 22,590)",
                         "bad-density");
    }
    return Ok{};
}

// One warning per file when some hull breaks a common engine's convex-shape limit and no --engine was given: the
// engine then refuses the hull or, like Jolt, silently keeps 256 of its points (and loses mass). Names the three
// largest such bodies (most vertices, ties by body order) and counts the rest.
void warnEngineLimits(const ProxyDocument& document, std::vector<Warning>& warnings) {
    struct Over {
        size_t vertices;
        size_t index;
        std::string text;
    };
    std::vector<Over> over_hard;  // over the Jolt, PhysX or Unity limits
    int over_gpu = 0;
    for (size_t b = 0; b < document.bodies.size(); ++b) {
        const ProxyBody& body = document.bodies[b];
        if (body.shapes.empty() || body.primitive) continue;  // a primitive has no vertex limit
        const ConvexHull& hull = body.shapes[0];
        std::string broken;
        for (Engine engine : {Engine::Jolt, Engine::PhysX, Engine::Unity}) {
            const EngineLimits limits = engineLimits(engine);
            if (!describeLimitViolation(hull, limits).empty())
                broken += std::string(broken.empty() ? "" : ", ") + limits.name;
        }
        if (!describeLimitViolation(hull, engineLimits(Engine::PhysXGpu)).empty()) ++over_gpu;
        if (broken.empty()) continue;
        over_hard.push_back({hull.vertices.size(), b,
                             "'" + body.name + "' (node " + std::to_string(body.node) + ", " +
                                 std::to_string(hull.vertices.size()) + " vertices, " +
                                 std::to_string(hull.faces.size()) + " polygons: over " + broken + ")"});
    }
    if (over_hard.empty() && over_gpu == 0) return;
    std::stable_sort(over_hard.begin(), over_hard.end(),
                     [](const Over& a, const Over& b) { return a.vertices > b.vertices; });
    std::string message;
    if (!over_hard.empty()) {
        message = std::to_string(over_hard.size()) + (over_hard.size() == 1 ? " hull exceeds" : " hulls exceed") +
                  " a common engine's limit: ";
        for (size_t k = 0; k < over_hard.size() && k < 3; ++k)
            message += (k ? ", " : "") + over_hard[k].text;
        if (over_hard.size() > 3) message += " and " + std::to_string(over_hard.size() - 3) + " more";
        message += "; ";
    }
    message += std::to_string(over_gpu) + " of " + std::to_string(document.bodies.size()) +
               " exceed PhysX GPU's. Limits: Jolt 256 vertices (it silently drops the rest, losing mass), PhysX 255 "
               "vertices and 255 polygons, Unity 255 vertices, polygons and triangles, PhysX GPU 64 vertices, 64 "
               "polygons and 32 vertices per polygon, Bullet none. Cook with --engine jolt|physx|unity|physx-gpu to "
               "fit one, or with --hull simplified|planes";
    warnings.push_back({"engine-limit-exceeded", message});
}

// Why nothing could be cooked, in the terms `inspect` uses: no skin, no triangle primitive with POSITION (points or
// lines only), no skinning attributes, or mass properties that overflow; else too few points per joint.
Error noBodiesError(const Scene& scene, const std::string& mass_overflow) {
    auto fail = [&](const std::string& why) {
        return makeError(ErrorKind::Processing, scene.file, "", "no body could be built: " + why, "no-bodies");
    };
    size_t triangle_primitives = 0, skinned_primitives = 0;
    for (const SceneMesh& mesh : scene.meshes)
        for (const ScenePrimitive& p : mesh.primitives) {
            ++triangle_primitives;
            if (p.influences_per_vertex > 0) ++skinned_primitives;
        }
    std::string skipped;
    for (const Warning& w : scene.warnings)
        if (w.code.find("skipped") != std::string::npos || w.code.find("mode") != std::string::npos) {
            skipped = " (" + w.message + ")";
            break;
        }
    if (scene.skins.empty())
        return fail(
            "the file has no skin (proxycook cooks skinned characters; 'proxycook hull' and 'proxycook mass' "
            "take plain meshes)");
    if (triangle_primitives == 0)
        return fail("no mesh has a triangle primitive with POSITION (points and lines have no volume)" + skipped);
    if (skinned_primitives == 0) return fail("no triangle primitive carries JOINTS_0/WEIGHTS_0 skinning attributes");
    if (!mass_overflow.empty())
        return fail("the mass properties overflow double precision (" + mass_overflow +
                    "): the coordinates or the density are too large");
    return fail("no joint owns enough points for a solid hull");
}

}  // namespace

bool matchesGlob(const std::string& pattern, const std::string& name) {
    return globMatch(pattern, name);  // fnmatch's syntax in linear-bounded time (common/name_match.h)
}

void JointOverride::setBodySetting(const CookOption& row, const OptionValue& value) {
    for (BodySetting& setting : body_settings) {
        if (setting.row == &row) {
            setting.value = value;
            return;
        }
    }
    body_settings.push_back({&row, value});
}

namespace {

// The per-body fields of `settings` with every override matching `joint_name` applied, in file order (a later
// override wins for the same key).
CookSettings bodySettingsForJoint(const CookSettings& settings, const std::string& joint_name) {
    CookSettings joint;
    joint.hull = settings.hull;
    joint.shape = settings.shape;
    for (const JointOverride& o : settings.joint_overrides) {
        if (o.body_settings.empty() || !matchesGlob(o.pattern, joint_name)) continue;
        for (const JointOverride::BodySetting& setting : o.body_settings)
            setting.row->apply(setting.value, joint);
    }
    return joint;
}

// One per-joint value as the settings record lists it: the enum's name, the integer or the number.
SettingValue settingValueOf(const CookOption& row, const OptionValue& value) {
    switch (row.kind) {
        case OptionKind::Enum:
            return std::string(row.choiceName(value.choice));
        case OptionKind::Int:
            return int64_t{value.integer};
        default:
            return value.number;
    }
}

}  // namespace

HullSettings hullSettingsForJoint(const CookSettings& settings, const std::string& joint_name) {
    return bodySettingsForJoint(settings, joint_name).hull;
}

ShapeMode shapeModeForJoint(const CookSettings& settings, const std::string& joint_name) {
    return bodySettingsForJoint(settings, joint_name).shape;
}

SettingsList describeSettings(const CookSettings& settings) {
    SettingsList list;
    // The enum names of the option table (cook_options.h), as the command line and the config file spell them.
    auto name = [](const char* key, auto value) { return std::string(optionChoiceName(key, static_cast<int>(value))); };
    const HullSettings& hull = settings.hull;
    const PartitionSettings& partition = settings.partition;
    list.emplace_back("hull", name("hull", hull.mode));
    if (hull.mode == HullMode::Simplified) list.emplace_back("maxVertices", int64_t{hull.max_vertices});
    if (hull.mode == HullMode::Planes) list.emplace_back("maxPlanes", int64_t{hull.max_planes});
    list.emplace_back("tolerance", hull.tolerance);
    list.emplace_back("quantizePlanes", int64_t{hull.quantize_planes});
    list.emplace_back("engine", name("engine", hull.engine));
    list.emplace_back("assign", name("assign", partition.assign));
    if (partition.assign == AssignMode::Threshold) list.emplace_back("weightThreshold", partition.weight_threshold);
    list.emplace_back("minPoints", int64_t{partition.min_points});
    list.emplace_back("minSize", partition.min_size);
    list.emplace_back("include", partition.include_regex);
    list.emplace_back("exclude", partition.exclude_regex);
    list.emplace_back("flatThickness", settings.flat_thickness);
    if (settings.shape != ShapeMode::Convex) list.emplace_back("shape", name("shape", settings.shape));
    if (settings.shape == ShapeMode::Auto) list.emplace_back("autoMaxExcess", settings.auto_max_excess);
    if (settings.total_mass > 0) {
        list.emplace_back("totalMass", settings.total_mass);
    } else {
        list.emplace_back("density", settings.density);
    }
    if (settings.ragdoll.enabled) {
        list.emplace_back("bodies", std::string("ragdoll"));
        list.emplace_back("limitMargin", settings.ragdoll.limits.margin_deg);
        list.emplace_back("swingLimits", name("swingLimits", settings.ragdoll.limits.swing_kind));
        list.emplace_back("swing", settings.ragdoll.limits.default_swing_deg);
        list.emplace_back("twistMin", settings.ragdoll.limits.default_twist_min_deg);
        list.emplace_back("twistMax", settings.ragdoll.limits.default_twist_max_deg);
        list.emplace_back("stabilize", settings.ragdoll.stabilize);
    }
    if (!settings.config_file.empty()) {
        list.emplace_back("config", std::filesystem::path(settings.config_file).filename().string());
    }
    for (const JointOverride& o : settings.joint_overrides) {
        const std::string key = "joints[" + o.pattern + "].";
        if (o.exclude) list.emplace_back(key + "exclude", *o.exclude);
        if (o.merge_children) list.emplace_back(key + "mergeChildren", *o.merge_children);
        // The body settings in the order the record has always listed them (the hull family, then the shape), any
        // other in the order given.
        static constexpr const char* kListedFirst[] = {"hull", "maxVertices", "maxPlanes", "tolerance", "shape"};
        auto listed_first = [](const CookOption* row) {
            for (const char* k : kListedFirst)
                if (std::string(k) == row->joint_key) return true;
            return false;
        };
        for (const char* joint_key : kListedFirst)
            for (const JointOverride::BodySetting& setting : o.body_settings)
                if (std::string(joint_key) == setting.row->joint_key)
                    list.emplace_back(key + joint_key, settingValueOf(*setting.row, setting.value));
        for (const JointOverride::BodySetting& setting : o.body_settings)
            if (!listed_first(setting.row))
                list.emplace_back(key + setting.row->joint_key, settingValueOf(*setting.row, setting.value));
        if (o.swing_deg) list.emplace_back(key + "swing", *o.swing_deg);
        if (o.twist_deg) list.emplace_back(key + "twistMin", o.twist_deg->first);
        if (o.twist_deg) list.emplace_back(key + "twistMax", o.twist_deg->second);
        if (o.swing1_deg) list.emplace_back(key + "swing1Min", o.swing1_deg->first);
        if (o.swing1_deg) list.emplace_back(key + "swing1Max", o.swing1_deg->second);
        if (o.swing2_deg) list.emplace_back(key + "swing2Min", o.swing2_deg->first);
        if (o.swing2_deg) list.emplace_back(key + "swing2Max", o.swing2_deg->second);
        if (o.swing_kind) list.emplace_back(key + "swingLimits", name("swingLimits", *o.swing_kind));
    }
    return list;
}

Result<ProxyDocument> cookScene(const Scene& scene, const CookSettings& settings) {
    if (Status checked = checkMassSettings(settings, scene.file); !checked) return checked.error();
    // Config excludes join --exclude as anchored alternatives: the names of this scene's nodes that some exclude
    // glob matches, quoted, so the regex stays as small as the scene whatever the number of globs.
    PartitionSettings partition_settings = settings.partition;
    std::set<std::string> excluded_names;
    for (const SceneNode& node : scene.nodes) {
        if (excluded_names.count(node.name)) continue;
        for (const JointOverride& o : settings.joint_overrides)
            if (o.exclude.value_or(false) && matchesGlob(o.pattern, node.name)) {
                excluded_names.insert(node.name);
                break;
            }
    }
    for (const std::string& name : excluded_names) {
        if (!partition_settings.exclude_regex.empty()) partition_settings.exclude_regex += "|";
        partition_settings.exclude_regex += "^(" + quoteRegexLiteral(name) + ")$";
    }
    auto partitioned = partitionBones(scene, partition_settings);
    if (!partitioned) {
        Error error = partitioned.error();
        if (error.file.empty()) error.file = scene.file;
        return error;
    }
    Partition partition = std::move(partitioned).value();
    mergeChildrenBodies(settings, partition);
    auto frames_found = metricFrames(scene, partition);
    if (!frames_found) return frames_found.error();
    const std::map<int, MetricFrame> frames = std::move(frames_found).value();

    // Hull every body; a body too small or flat for a solid merges into its nearest ancestor body (or is dropped
    // when it has none), and the ancestor is cooked again. Each round removes at least one body, so this ends.
    std::map<int, BodyResult> results_by_node;
    std::vector<int> pending(partition.bodies.size());
    for (size_t i = 0; i < pending.size(); ++i)
        pending[i] = static_cast<int>(i);
    std::vector<Warning> cook_warnings;
    std::vector<int> thickened_nodes;
    std::string mass_overflow;  // a body whose mass properties overflowed double, for the no-bodies message
    while (!pending.empty()) {
        cookBodies(partition, pending, settings, frames, results_by_node);
        pending.clear();
        // Deepest failures first: walk bodies from the back, whose order (skin, joint) puts children after
        // parents in every well-formed skin; a failed body's re-cooked parent is handled in the next round.
        std::vector<int> failed;
        for (size_t i = 0; i < partition.bodies.size(); ++i) {
            const BodyResult& r = results_by_node[partition.bodies[i].node];
            if (r.error) {
                if (!isDegenerateFailure(*r.error)) {
                    Error error = *r.error;
                    error.file = scene.file;
                    error.where = describeBody(partition.bodies[i]);
                    if (error.kind != ErrorKind::Processing) error.kind = ErrorKind::Processing;
                    return error;
                }
                failed.push_back(static_cast<int>(i));
                if (r.error->code == "degenerate-mass" && r.error->what.find("not finite") != std::string::npos)
                    mass_overflow = describeBody(partition.bodies[i]) + ": " + r.error->what;
            }
        }
        std::vector<int> reprocess_nodes;
        for (auto it = failed.rbegin(); it != failed.rend(); ++it) {
            const BonePoints body = partition.bodies[static_cast<size_t>(*it)];
            // A child merged into this body in this round: its error is about its old points; cook it again
            // with all of them before deciding to thicken or drop it.
            if (std::find(reprocess_nodes.begin(), reprocess_nodes.end(), body.node) != reprocess_nodes.end()) continue;
            const std::string why = results_by_node[body.node].error->what;
            const int parent = body.parent_body;
            const int parent_node = parent >= 0 ? partition.bodies[static_cast<size_t>(parent)].node : -1;
            results_by_node.erase(body.node);
            const bool thickened_before =
                std::find(thickened_nodes.begin(), thickened_nodes.end(), body.node) != thickened_nodes.end();
            BonePoints& failed_body = partition.bodies[static_cast<size_t>(*it)];
            if (mergeBodyIntoParent(partition, *it, why)) {
                reprocess_nodes.push_back(parent_node);
            } else if (!thickened_before && settings.flat_thickness > 0 &&
                       thickenFlatPoints(failed_body.points, settings.flat_thickness)) {
                thickened_nodes.push_back(body.node);
                reprocess_nodes.push_back(body.node);
                cook_warnings.push_back({"body-thickened", describeBody(body) + ": no solid hull from its " +
                                                               std::to_string(body.points.size()) + " points (" + why +
                                                               ") and no ancestor body to merge into; given a "
                                                               "thickness of " +
                                                               std::to_string(settings.flat_thickness) +
                                                               " times its size"});
            } else {
                cook_warnings.push_back({"body-dropped", describeBody(body) + ": no solid hull (" + why +
                                                             ") and no ancestor body to merge into; no body"});
                partition.bodies.erase(partition.bodies.begin() + *it);
                for (BonePoints& other : partition.bodies) {
                    if (other.parent_body == *it)
                        other.parent_body = -1;
                    else if (other.parent_body > *it)
                        --other.parent_body;
                }
            }
        }
        for (size_t i = 0; i < partition.bodies.size(); ++i) {
            if (std::find(reprocess_nodes.begin(), reprocess_nodes.end(), partition.bodies[i].node) !=
                reprocess_nodes.end()) {
                pending.push_back(static_cast<int>(i));
            }
        }
    }
    if (partition.bodies.empty()) return noBodiesError(scene, mass_overflow);

    // --total-mass: one density for every body, so mass is distributed by volume.
    double mass_scale = 1;
    if (settings.total_mass > 0) {
        double total_volume = 0;
        for (const BonePoints& body : partition.bodies)
            total_volume += results_by_node[body.node].primitive ? results_by_node[body.node].primitive->mass.volume_m3
                                                                 : results_by_node[body.node].mass.volume_m3;
        mass_scale = settings.total_mass / (total_volume * settings.density);
    }

    ProxyDocument document;
    document.generator = generatorName();
    document.source_file = std::filesystem::path(scene.file).filename().string();
    document.source_sha256 = scene.sha256;
    document.settings = describeSettings(settings);
    document.warnings = scene.warnings;
    document.warnings.insert(document.warnings.end(), partition.warnings.begin(), partition.warnings.end());
    document.warnings.insert(document.warnings.end(), cook_warnings.begin(), cook_warnings.end());
    for (size_t i = 0; i < partition.bodies.size(); ++i) {
        const BonePoints& bone = partition.bodies[i];
        BodyResult& r = results_by_node[bone.node];
        ProxyBody body;
        body.name = bone.name;
        body.node = bone.node;
        body.skin = bone.skin;
        body.joint = bone.joint;
        body.parent = bone.parent_body;
        body.merged_nodes = bone.merged_nodes;
        if (!invertAffine(bone.inverse_bind, body.bind_pose)) body.bind_pose = Mat4{};
        body.metric = frames.at(bone.node);
        body.mass = r.primitive ? r.primitive->mass : r.mass;
        if (mass_scale != 1) scaleMass(body.mass, mass_scale);
        // kg and kg·m² that underflow or overflow (a body of 1e-200 m³, a huge scale) are refused, never written.
        const Vec3& moments = body.mass.principal_moments;
        auto positive = [](double v) { return std::isnormal(v) && v > 0; };
        if (!positive(body.mass.mass) || !positive(moments.x) || !positive(moments.y) || !positive(moments.z)) {
            return makeError(ErrorKind::Processing, scene.file, describeBody(bone),
                             "mass " + std::to_string(body.mass.mass) + " kg or a principal moment of inertia (" +
                                 std::to_string(moments.x) + " kg·m²) is not a positive normal number",
                             "mass-out-of-range");
        }
        body.quality.points = static_cast<int64_t>(bone.points.size());
        body.quality.hull_volume = r.mass.volume;
        body.quality.full_hull_volume = r.full_hull_volume;
        body.quality.points_outside = r.containment.points_outside;
        body.quality.max_outside_distance = r.containment.max_outside_distance;
        body.quality.hull_vertices = static_cast<int64_t>(r.hull->vertices.size());
        body.quality.hull_faces = static_cast<int64_t>(r.hull->faces.size());
        if (r.primitive) {
            body.primitive = r.primitive->shape;
            body.quality.hull_volume = r.primitive->mass.volume;
            body.quality.shape_gap = r.primitive->gap;
            const PrimitiveContainment contained = measurePrimitiveContainment(
                r.primitive->shape, bone.points, primitiveContainmentTolerance(bone.points));
            body.quality.points_outside = contained.points_outside;
            body.quality.max_outside_distance = contained.max_outside_distance;
        }
        body.shapes.push_back(std::move(*r.hull));
        if (settings.keep_points) body.points = bone.points;
        for (Warning& w : r.warnings) {
            w.message = describeBody(bone) + ": " + w.message;
            document.warnings.push_back(std::move(w));
        }
        if (bone.parent_body >= 0) document.disabled_collisions.emplace_back(bone.parent_body, static_cast<int>(i));
        document.bodies.push_back(std::move(body));
    }
    for (auto& pair : document.disabled_collisions) {
        if (pair.first > pair.second) std::swap(pair.first, pair.second);
    }
    std::sort(document.disabled_collisions.begin(), document.disabled_collisions.end());
    // Bodies whose hulls already touch in the bind pose would fight from the first simulation step: disable
    // those pairs too (exact separating-axis test after an AABB broad phase, in model space).
    if (settings.hull.engine == Engine::None) warnEngineLimits(document, document.warnings);
    // Primitive bodies are tested as their primitive (findOverlappingBodies: exact for round shapes and boxes), then
    // keep only the primitive.
    std::vector<OverlapBody> overlap_bodies;
    for (const ProxyBody& body : document.bodies)
        overlap_bodies.push_back({body.shapes, body.primitive ? &*body.primitive : nullptr, body.bind_pose});
    const BodyOverlapReport overlap = findOverlappingBodies(overlap_bodies, document.disabled_collisions);
    for (ProxyBody& body : document.bodies)
        if (body.primitive) body.shapes.clear();
    document.disabled_collisions = mergeBodyPairs(document.disabled_collisions, overlap.overlapping);
    document.overlap_pairs_tested = overlap.pairs_tested;
    measureDocumentCoverage(scene, settings.coverage, settings.jobs, settings.keep_points, document);
    if (settings.ragdoll.enabled)
        if (Status added = addRagdollJoints(scene, settings, partition, document); !added) return added.error();
    return document;
}

}  // namespace proxycook
