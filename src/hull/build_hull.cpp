// buildHull: the hull stage's one entry point for cook. Mode -> optional quantum planes -> engine limits -> audit.
//
// Engine limits are applied after simplification: when the hull breaks a limit, it is rebuilt with a tighter
// budget (a full hull becomes a simplified one) until it fits, and one "engine-limit" warning says which limit
// forced what. Budgets shrink by the bound each limit implies (V <= vertex limit; a plane hull's N planes give at
// most 2N - 4 vertices and N polygons; T triangles need V <= (T + 4) / 2), else by 10 %, never below 4.
#include <algorithm>
#include <cmath>
#include <string>

#include "hull/budget_hulls.h"

namespace proxycook {
namespace {

// `full`: the full hull of `points`, which buildHull builds first for every budgeted mode (so it is set whenever
// `mode` is Planes, the only mode that starts from it).
Result<ConvexHull> buildOnce(std::span<const Vec3> points, HullMode mode, int budget, const HullSettings& settings,
                             const std::optional<ConvexHull>& full, double& quantize_outside,
                             std::vector<Vec3>* extreme_points, HullContainment* containment) {
    Result<ConvexHull> hull = mode == HullMode::Full ? detail::buildFullHull(points, extreme_points, containment)
                              : mode == HullMode::Simplified
                                  ? buildSimplifiedHull(points, budget, settings.tolerance)
                                  : detail::buildPlaneHullOfFullHull(points, *full, budget, settings.tolerance);
    if (!hull || settings.quantize_planes <= 0) return hull;
    return quantizePlanes(*hull, settings.quantize_planes, points, &quantize_outside);
}

}  // namespace

const char* hullModeName(HullMode mode) {
    switch (mode) {
        case HullMode::Full:
            return "full";
        case HullMode::Simplified:
            return "simplified";
        case HullMode::Planes:
            return "planes";
    }
    return "full";
}

Result<ConvexHull> buildHull(std::span<const Vec3> points, const HullSettings& settings, std::vector<Warning>& warnings,
                             HullReport& report) {
    report = HullReport{};  // an output: nothing of an earlier call (a stale full_hull above all) may survive
    if (settings.mode == HullMode::Simplified && settings.max_vertices < 4)
        return makeError(ErrorKind::Usage, {}, {},
                         "max-vertices must be at least 4 (got " + std::to_string(settings.max_vertices) + ")",
                         "bad-budget");
    if (settings.mode == HullMode::Planes && settings.max_planes < 4)
        return makeError(ErrorKind::Usage, {}, {},
                         "max-planes must be at least 4 (got " + std::to_string(settings.max_planes) + ")",
                         "bad-budget");
    if (!(settings.tolerance >= 0) || !std::isfinite(settings.tolerance))
        return makeError(ErrorKind::Usage, {}, {}, "tolerance must be a finite number >= 0", "bad-budget");
    if (settings.quantize_planes < 0)
        return makeError(ErrorKind::Usage, {}, {}, "quantize-planes must be >= 0", "bad-quantize");

    // The budgeted modes refuse exactly what the full hull refuses (identical, collinear, coplanar within
    // rounding, numeric range): a simplified or plane hull of a set with no valid full hull would be a shape the
    // exact polytope does not bound.
    if (settings.mode != HullMode::Full) {
        Result<ConvexHull> full = buildFullHull(points);
        if (!full) return full.error();
        report.full_hull = std::move(full).value();
    }
    const EngineLimits limits = engineLimits(settings.engine);
    HullMode mode = settings.mode;
    int budget = mode == HullMode::Simplified ? settings.max_vertices
                 : mode == HullMode::Planes   ? settings.max_planes
                                              : 0;
    std::string first_violation;
    double quantize_outside = 0;
    // A full hull (unquantised, not coarsened by a limit) contains the input exactly when it contains the exact
    // hull's vertices: containment is measured on those (identical maximum distance, far fewer points).
    std::vector<Vec3> extreme_points;
    bool have_extreme_points = mode == HullMode::Full;
    HullContainment full_containment;  // measured by buildFullHull over extreme_points at the report's tolerance
    Result<ConvexHull> hull = buildOnce(points, mode, budget, settings, report.full_hull, quantize_outside,
                                        &extreme_points, &full_containment);
    for (;;) {
        if (!hull) return hull.error();
        const std::string violation = describeLimitViolation(*hull, limits);
        if (violation.empty()) break;
        if (first_violation.empty()) first_violation = violation;
        const int vertices = static_cast<int>(hull->vertices.size());
        int next = budget;
        if (mode == HullMode::Full) {
            mode = HullMode::Simplified;
            next = vertices;
        }
        int cap = next - 1;
        if (mode == HullMode::Simplified) {
            if (limits.max_vertices > 0) cap = std::min(cap, limits.max_vertices);
            if (limits.max_triangles > 0) cap = std::min(cap, (limits.max_triangles + 4) / 2);
        } else {
            if (limits.max_polygons > 0) cap = std::min(cap, limits.max_polygons);
            if (limits.max_vertices > 0) cap = std::min(cap, (limits.max_vertices + 4) / 2);
            if (limits.max_triangles > 0) cap = std::min(cap, (limits.max_triangles + 8) / 4);
        }
        // Limits that no count bound fixes (vertices per polygon, quantisation splitting vertices): shrink by 10 %.
        if (cap >= next - 1 && next > 10) cap = std::min(cap, next * 9 / 10);
        if (cap < 4)
            return makeError(ErrorKind::Processing, {}, {},
                             "no " + std::string(hullModeName(mode)) + " hull of at least 4 vertices meets the " +
                                 limits.name + " limits: " + violation,
                             "engine-limit");
        budget = cap;
        quantize_outside = 0;
        have_extreme_points = false;
        hull = buildOnce(points, mode, budget, settings, report.full_hull, quantize_outside, nullptr, nullptr);
    }
    if (!first_violation.empty()) {
        warnings.push_back({"engine-limit", first_violation + ": built a " + hullModeName(mode) +
                                                " hull with at most " + std::to_string(budget) +
                                                (mode == HullMode::Planes ? " planes" : " vertices") + " instead"});
    }

    report.check_tolerance = detail::hullCheckTolerance(points);
    // buildFullHull returns only hulls that passed checkHull at this very tolerance; a full hull that neither
    // quantising nor an engine limit changed need not pay for the O(vertices * faces) check twice.
    const bool already_checked = mode == HullMode::Full && settings.quantize_planes <= 0 && first_violation.empty();
    if (Status check = already_checked ? Status(Ok{}) : checkHull(*hull, report.check_tolerance); !check) {
        // Every builder returns only checked hulls, so this is a bug (quantising or a limit retry broke one): say
        // so, and never blame the coordinates.
        Error e = check.error();
        e.what =
            "internal error: the hull failed its own check: " + std::string(hullModeName(mode)) + " hull: " + e.what;
        e.kind = ErrorKind::Processing;
        e.code = "invalid-hull";
        return e;
    }
    report.mode_used = mode;
    report.vertex_budget = budget;
    report.vertex_count = static_cast<int>(hull->vertices.size());
    report.plane_count = static_cast<int>(hull->planes.size());
    if (have_extreme_points && !extreme_points.empty()) {
        // buildFullHull measured it on the hull it returned; quantising changes the hull, so it is measured again.
        report.containment = settings.quantize_planes <= 0
                                 ? full_containment
                                 : measureContainment(*hull, extreme_points, report.check_tolerance);
        // Counting the input points outside needs them all; by construction there are none.
        if (report.containment.points_outside != 0)
            report.containment = measureContainment(*hull, points, report.check_tolerance);
    } else {
        report.containment = measureContainment(*hull, points, report.check_tolerance);
    }
    report.quantize_max_outside = quantize_outside;
    return hull;
}

Result<ConvexHull> buildHull(std::span<const Vec3> points, const HullSettings& settings,
                             std::vector<Warning>& warnings) {
    HullReport report;
    return buildHull(points, settings, warnings, report);
}

}  // namespace proxycook
