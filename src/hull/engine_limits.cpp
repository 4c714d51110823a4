// Physics engines' hard limits on convex shapes, from their documentation:
//   PhysX 4/5 (PxConvexMeshDesc): at most 255 vertices (vertexLimit, hard maximum) and 255 polygons
//     (PxConvexMeshCookingResult::ePOLYGONS_LIMIT_REACHED); polygon vertex indices are 8-bit.
//   PhysX GPU (PxConvexFlag::eGPU_COMPATIBLE, PxConvexMesh::isGpuCompatible): at most 64 vertices and 64 polygons,
//     at most 32 vertices in a polygon; the descriptor also limits faces per vertex to 32.
//   Jolt (ConvexHullShape::cMaxPointsInHull): at most 256 points in the hull.
//   Bullet (btConvexHullShape): no hard limit.
//   Unity (convex MeshCollider, PhysX underneath): at most 255 triangles, plus PhysX's 255 vertices and polygons.
#include <algorithm>
#include <map>
#include <string>

#include "hull/hull.h"

namespace proxycook {

EngineLimits engineLimits(Engine engine) {
    switch (engine) {
        case Engine::None:
            return {"none", 0, 0, 0, 0, 0};
        case Engine::PhysX:
            return {"PhysX", 255, 255, 255, 0, 0};
        case Engine::PhysXGpu:
            return {"PhysX GPU", 64, 64, 32, 32, 0};
        case Engine::Jolt:
            return {"Jolt", 256, 0, 0, 0, 0};
        case Engine::Bullet:
            return {"Bullet", 0, 0, 0, 0, 0};
        case Engine::Unity:
            return {"Unity", 255, 255, 255, 0, 255};
    }
    return {};
}

std::string describeLimitViolation(const ConvexHull& hull, const EngineLimits& limits) {
    const std::string engine = limits.name;
    const int vertices = static_cast<int>(hull.vertices.size());
    const int polygons = static_cast<int>(hull.faces.size());
    if (limits.max_vertices > 0 && vertices > limits.max_vertices)
        return std::to_string(vertices) + " vertices exceed the " + engine + " limit of " +
               std::to_string(limits.max_vertices);
    if (limits.max_polygons > 0 && polygons > limits.max_polygons)
        return std::to_string(polygons) + " polygons exceed the " + engine + " limit of " +
               std::to_string(limits.max_polygons);
    int triangles = 0, widest = 0;
    std::map<int, int> faces_at;  // only for an engine that limits it: a map insert per corner of a 1e5-vertex hull
    const bool count_faces_at = limits.max_polygons_per_vertex > 0;
    for (const auto& face : hull.faces) {
        triangles += static_cast<int>(face.size()) - 2;
        widest = std::max(widest, static_cast<int>(face.size()));
        if (count_faces_at)
            for (int v : face)
                ++faces_at[v];
    }
    if (limits.max_vertices_per_polygon > 0 && widest > limits.max_vertices_per_polygon)
        return "a polygon with " + std::to_string(widest) + " vertices exceeds the " + engine + " limit of " +
               std::to_string(limits.max_vertices_per_polygon);
    if (limits.max_polygons_per_vertex > 0)
        for (const auto& [v, count] : faces_at)
            if (count > limits.max_polygons_per_vertex)
                return "a vertex on " + std::to_string(count) + " polygons exceeds the " + engine + " limit of " +
                       std::to_string(limits.max_polygons_per_vertex);
    if (limits.max_triangles > 0 && triangles > limits.max_triangles)
        return std::to_string(triangles) + " triangles exceed the " + engine + " limit of " +
               std::to_string(limits.max_triangles);
    return {};
}

}  // namespace proxycook
