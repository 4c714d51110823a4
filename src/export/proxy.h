// export: bodies -> the collision-proxy JSON of CONTRACTS.md (schemas/collision-proxy.schema.json).
//
// Deterministic to the byte: keys in a fixed order, numbers in shortest round-trip form, bodies in the order
// given, two-space indentation, one trailing newline. NaN/Inf never reach the output (they are a bug upstream and
// fail the write with a Processing error).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"
#include "hull/hull.h"
#include "hull/primitives.h"
#include "mass/mass.h"

namespace proxycook {

// One effective setting, written under "settings" in the order given.
using SettingValue = std::variant<std::nullptr_t, bool, int64_t, double, std::string>;
using SettingsList = std::vector<std::pair<std::string, SettingValue>>;

struct BodyQuality {
    int64_t points = 0;               // points the body's hull was built from (before welding)
    double hull_volume = 0;           // volume of the written shape
    double full_hull_volume = 0;      // volume of the exact full hull of the same points
    int64_t points_outside = 0;       // points above some plane of the written shape (beyond tolerance)
    double max_outside_distance = 0;  // largest such distance, model units
    int64_t hull_vertices = 0;
    int64_t hull_faces = 0;
    // Primitive bodies only (written then): the largest distance from the shape's surface to the full hull, model
    // units (cook/shape_mode.h says how it is measured). Volume over the full hull = hull_volume / full_hull_volume.
    double shape_gap = 0;
};

struct ProxyBody {
    std::string name;
    int node = -1;
    int skin = -1;
    int joint = -1;
    int parent = -1;  // index into bodies, or -1 (written as null)
    std::vector<int> merged_nodes;
    Mat4 bind_pose;  // joint bind frame -> skinned-mesh (model) space: inverse(inverseBindMatrix); not written
    // Joint-local units -> metres (the joint's world transform at the rest pose, mass/mass.h): written as
    // "metresPerUnit" and "metricStretch"; `mirrored` is not written (mass does not depend on it).
    MetricFrame metric;
    std::vector<ConvexHull> shapes;  // convex shapes in the joint frame
    // --shape: the body's collision shape is this primitive (joint frame) instead; `shapes` is then empty once
    // the document is complete (cookScene uses the full hull for its overlap test first).
    std::optional<Primitive> primitive;
    std::vector<Vec3> points;  // the points the shape was built from (joint frame), when the cook kept them
                               // for a report; not written
    MassProperties mass;       // volume joint-local units^3, volume_m3, mass kg, centre joint-local, inertia kg·m^2
    BodyQuality quality;
    // --bodies ragdoll with stabilisation: the stabilised mass properties (mass/ragdoll_stabilize.h; volume and
    // centre as in `mass`), written as "stabilizedMass" beside the exact ones; the glTF gets these.
    std::optional<MassProperties> stabilized_mass;
};

// One ball-socket joint of a ragdoll (--bodies ragdoll), between body `child` and its parent body `parent`.
// Frames: the pivot and the frame's orientation (columns twist, swing 1, swing 2; x y z w) in each body's joint
// frame (model units), the same world pose in the bind pose. Limits in radians in KHR_physics_rigid_bodies'
// metrics (skin/joint_limits.h): swing = cone half-angle about the twist axis, twist = [min, max] about it.
struct ProxyJoint {
    std::string name;  // the child body's name
    int child = -1;    // index into bodies
    int parent = -1;   // index into bodies
    Vec3 pivot_in_child, pivot_in_parent;
    Quat frame_in_child, frame_in_parent;
    std::string source;  // "animation", "default" or "config" (a config override replaced some limit)
    double swing = 0, twist_min = 0, twist_max = 0;
    int animations = 0, samples = 0;  // animations moving the joint, poses sampled
    double observed_swing = 0, observed_twist_min = 0, observed_twist_max = 0;  // before the margin; 0 without
    // Per-axis swing (--swing-limits axes): [min, max] of the signed KHR 1D angular metric about swing axis 1 / 2
    // (skin/joint_limits.h jointAxisAngle), written to glTF as two 1D limits instead of the cone `swing` (which is
    // then kept in the proxy JSON as the cone holding every observed pose, for engines with cones only).
    bool swing_axes = false;
    double swing1_min = 0, swing1_max = 0, swing2_min = 0, swing2_max = 0;
    double observed_swing1_min = 0, observed_swing1_max = 0, observed_swing2_min = 0, observed_swing2_max = 0;
};

// How much of the character's interior the bodies cover (cook/coverage_quality.h), written as the document-level
// "quality": {"coverage": ...}.
struct CoverageQuality {
    std::string status;  // "measured", "open-mesh", "empty-interior", or "not-measured" (reason says why)
    std::string reason;  // for "not-measured"
    int64_t samples = 0, covered_samples = 0, overlap_samples = 0;
    double covered = 0;             // fraction of the interior samples in at least one body
    double overlap = 0;             // fraction in two or more bodies
    double half_width = 0;          // 95% confidence half-width of `covered` (Wilson score interval)
    double overlap_half_width = 0;  // the same for `overlap` (0 when read from a file without it)
    std::string seed;               // the sampler's fixed seed, "0x" + 16 hex digits
    int64_t boundary_edges = 0, non_manifold_edges = 0, inconsistent_edges = 0;  // for "open-mesh"
};

struct DocumentQuality {
    bool present = false;  // false: no "quality" member (files written before it existed)
    CoverageQuality coverage;
};

struct ProxyDocument {
    std::string generator;    // "proxycook X.Y.Z"
    std::string source_file;  // file name as given (no directories are added)
    std::string source_sha256;
    SettingsList settings;
    std::vector<ProxyBody> bodies;
    std::vector<std::pair<int, int>> disabled_collisions;  // body index pairs, first < second, ascending
    std::vector<Warning> warnings;
    std::vector<ProxyJoint> joints;    // --bodies ragdoll only, in child body order; written as "joints" when any
    int64_t overlap_pairs_tested = 0;  // body pairs the exact overlap test ran on (for reports; not written)
    DocumentQuality quality;
    std::vector<Vec3>
        uncovered_points;  // mesh space, bind pose: interior samples in no body (for reports; not written)
};

inline constexpr const char* kProxySchemaId =
    "https://proxycook.dev/schemas/collision-proxy.schema.json";  // written as "$schema"
inline constexpr const char* kProxyFormat = "proxycook.collision-proxy";
// Version 2: mass and inertia in kg and kg·m² from each body's metric frame ("metresPerUnit", "metricStretch",
// "volumeUnits3", "volumeM3"). Version 1 files (mass in joint-local units, "volume") are refused by the reader
// with a message saying to cook them again: their numbers are wrong for any rig whose joints are scaled.
inline constexpr int kProxyFormatVersion = 2;

// The proxy JSON text. Error (Processing, code "non-finite") if any number is NaN/Inf.
Result<std::string> renderProxyJson(const ProxyDocument& document);

// Reads a proxy JSON back. Error kind InvalidInput (code "not-json" or "not-a-proxy"; "old-proxy-version" for a
// version 1 file) with `where` the JSON pointer of the first problem. Settings come back as scalars;
// ProxyBody::bind_pose is not stored (identity). "stabilizedMass" and "joints" (--bodies ragdoll) come back when
// present; a joint's body indices must name bodies ("not-a-proxy" otherwise), the rest is validate's to check.
Result<ProxyDocument> parseProxyJson(const std::string& text, const std::string& file);

}  // namespace proxycook
