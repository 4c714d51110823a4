// Coverage of the cooked bodies over the character's interior; see coverage_quality.h.
#include "cook/coverage_quality.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <string>

#include "common/parallel.h"
#include "hull/hull_intersect.h"
#include "mass/coverage.h"
#include "mass/mesh_topology.h"

namespace proxycook {

void measureDocumentCoverage(const Scene& scene, CoverageMode mode, int jobs, bool keep_points,
                             ProxyDocument& document) {
    CoverageQuality& q = document.quality.coverage;
    document.quality.present = true;
    q = CoverageQuality{};
    auto not_measured = [&](const std::string& reason) {
        q.status = "not-measured";
        q.reason = reason;
    };
    if (mode == CoverageMode::Never) return not_measured("--coverage never");

    // The skinned surface, every instance (a mesh instanced twice is two copies: both are rendered).
    std::vector<Vec3> positions;
    std::vector<uint32_t> triangles;
    for (const SceneNode& node : scene.nodes) {
        if (node.mesh < 0 || node.skin < 0 || node.collision_geometry) continue;
        if (static_cast<size_t>(node.mesh) >= scene.meshes.size()) continue;
        for (const ScenePrimitive& primitive : scene.meshes[static_cast<size_t>(node.mesh)].primitives) {
            const uint32_t base = static_cast<uint32_t>(positions.size());
            positions.insert(positions.end(), primitive.positions.begin(), primitive.positions.end());
            for (uint32_t i : primitive.indices)
                triangles.push_back(base + i);
        }
    }
    if (triangles.empty()) return not_measured("no skinned triangles");
    const size_t triangle_count = triangles.size() / 3;
    if (mode == CoverageMode::Auto && triangle_count > kCoverageAutoTriangles)
        return not_measured(std::to_string(triangle_count) + " triangles, over --coverage auto's limit of " +
                            std::to_string(kCoverageAutoTriangles) + " (use --coverage always)");

    std::vector<CoverageBody> bodies;
    bodies.reserve(document.bodies.size());
    for (const ProxyBody& body : document.bodies) {
        if (body.shapes.empty()) continue;
        const ConvexHull mesh_hull = transformHull(body.shapes[0], body.bind_pose);
        bodies.push_back({mesh_hull.planes, hullBounds(mesh_hull)});
    }

    CoverageSettings settings;
    settings.keep_uncovered_points = keep_points;
    // ±0.5% at 95% on the covered fraction, ±1% on the overlap: from 4,000 samples, about 5,000 for a corpus
    // character (its overlap near 0.1 sets the count; ±0.5% on it too would take 15,000-20,000).
    settings.target_half_width = 0.005;
    settings.overlap_target_half_width = 0.01;
    settings.jobs = resolveJobs(jobs);
    const CoverageResult r = measureCoverage(analyzeMeshTopology(positions, triangles), bodies, settings);
    q.status = coverageStatusName(r.status);
    char seed[24];
    std::snprintf(seed, sizeof seed, "0x%016" PRIx64, settings.seed);
    switch (r.status) {
        case CoverageStatus::Measured:
            q.samples = static_cast<int64_t>(r.samples);
            q.covered_samples = static_cast<int64_t>(r.covered);
            q.overlap_samples = static_cast<int64_t>(r.overlapped);
            q.covered = r.covered_fraction;
            q.overlap = r.overlap_fraction;
            q.half_width = r.covered_half_width;
            q.overlap_half_width = r.overlap_half_width;
            q.seed = seed;
            if (keep_points) document.uncovered_points = r.uncovered_points;
            break;
        case CoverageStatus::OpenMesh:
            q.boundary_edges = static_cast<int64_t>(r.boundary_edges);
            q.non_manifold_edges = static_cast<int64_t>(r.non_manifold_edges);
            q.inconsistent_edges = static_cast<int64_t>(r.inconsistent_edges);
            break;
        case CoverageStatus::EmptyInterior:
            q.reason = "no sample landed inside the closed surface";
            break;
    }
}

}  // namespace proxycook
