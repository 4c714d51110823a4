#include "mass/mesh_topology.h"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace proxycook {

MeshTopology analyzeMeshTopology(std::span<const Vec3> vertices, std::span<const uint32_t> triangles) {
    MeshTopology topology;
    topology.input_vertices = vertices.size();

    // Weld: sort vertex indices by position (ties by index, so the result is deterministic).
    std::vector<uint32_t> order(vertices.size());
    std::iota(order.begin(), order.end(), 0u);
    auto key = [&](uint32_t i) { return std::tie(vertices[i].x, vertices[i].y, vertices[i].z); };
    std::sort(order.begin(), order.end(),
              [&](uint32_t a, uint32_t b) { return key(a) < key(b) || (key(a) == key(b) && a < b); });
    std::vector<uint32_t> remap(vertices.size());
    for (size_t k = 0; k < order.size(); ++k) {
        if (k == 0 || !(vertices[order[k]] == vertices[order[k - 1]])) {
            topology.welded_positions.push_back(vertices[order[k]]);
        }
        remap[order[k]] = static_cast<uint32_t>(topology.welded_positions.size() - 1);
    }
    topology.welded_vertices = topology.welded_positions.size();

    // Directed edges (from, to) of every kept triangle.
    struct Edge {
        uint32_t low, high;
        bool forward;  // from low to high
    };
    std::vector<Edge> edges;
    edges.reserve(triangles.size());
    for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const uint32_t a = remap[triangles[t]], b = remap[triangles[t + 1]], c = remap[triangles[t + 2]];
        if (a == b || b == c || c == a) {
            ++topology.degenerate_triangles;
            continue;
        }
        topology.welded_triangles.insert(topology.welded_triangles.end(), {a, b, c});
        for (auto [from, to] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
            edges.push_back({std::min(from, to), std::max(from, to), from < to});
        }
    }
    topology.triangles = topology.welded_triangles.size() / 3;
    std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
        return std::tie(x.low, x.high, x.forward) < std::tie(y.low, y.high, y.forward);
    });
    for (size_t i = 0; i < edges.size();) {
        size_t j = i;
        size_t forward = 0;
        while (j < edges.size() && edges[j].low == edges[i].low && edges[j].high == edges[i].high) {
            forward += edges[j].forward ? 1 : 0;
            ++j;
        }
        const size_t uses = j - i;
        if (uses == 1) {
            ++topology.boundary_edges;
        } else if (uses > 2) {
            ++topology.non_manifold_edges;
        } else if (forward != 1) {
            ++topology.inconsistent_edges;
        }
        i = j;
    }
    return topology;
}

}  // namespace proxycook
