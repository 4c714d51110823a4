#include "mass/mesh_topology.h"

#include <algorithm>

#include "common/position_weld.h"

namespace proxycook {

namespace {

// Sorts a short run in place (the edges of one vertex: about six on a closed surface).
void insertionSort(uint64_t* first, uint64_t* last) {
    for (uint64_t* i = first + 1; i < last; ++i) {
        const uint64_t value = *i;
        uint64_t* j = i;
        for (; j > first && *(j - 1) > value; --j)
            *j = *(j - 1);
        *j = value;
    }
}

}  // namespace

MeshTopology analyzeMeshTopology(std::span<const Vec3> vertices, std::span<const uint32_t> triangles) {
    MeshTopology topology;
    topology.input_vertices = vertices.size();

    // Weld by hashing; welded vertices are numbered in order of first appearance (deterministic).
    std::vector<uint32_t> remap(vertices.size());
    {
        PositionWelder welder(vertices.size());
        for (size_t i = 0; i < vertices.size(); ++i) {
            if (i + 8 < vertices.size()) welder.prefetch(vertices[i + 8]);
            remap[i] = welder.add(vertices[i]);
        }
        topology.welded_positions = welder.takePositions();
    }
    topology.welded_vertices = topology.welded_positions.size();

    topology.welded_triangles.reserve(triangles.size() / 3 * 3);
    for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const uint32_t a = remap[triangles[t]], b = remap[triangles[t + 1]], c = remap[triangles[t + 2]];
        if (a == b || b == c || c == a) {
            ++topology.degenerate_triangles;
            continue;
        }
        topology.welded_triangles.insert(topology.welded_triangles.end(), {a, b, c});
    }
    topology.triangles = topology.welded_triangles.size() / 3;
    std::vector<uint32_t>().swap(remap);

    // Every edge use goes into the bucket of its lower vertex as (higher vertex << 1 | runs from low to high): a
    // counting sort, O(V + E), and buckets are small, so sorting each one costs O(1) expected. Only counts come out,
    // so no order reaches the output.
    const std::vector<uint32_t>& tris = topology.welded_triangles;
    const size_t welded = topology.welded_vertices;
    std::vector<uint64_t> offset(welded + 1, 0);
    for (size_t t = 0; t < tris.size(); t += 3) {
        ++offset[std::min(tris[t], tris[t + 1])];
        ++offset[std::min(tris[t + 1], tris[t + 2])];
        ++offset[std::min(tris[t + 2], tris[t])];
    }
    for (size_t v = 1; v < welded; ++v)
        offset[v] += offset[v - 1];
    offset[welded] = tris.size();
    // offset[v] is now the end of v's bucket; filling downwards leaves it at the bucket's start.
    std::vector<uint64_t> uses(tris.size());
    auto put = [&](uint32_t from, uint32_t to) {
        const uint32_t low = std::min(from, to), high = std::max(from, to);
        uses[--offset[low]] = (uint64_t(high) << 1) | (from < to ? 1u : 0u);
    };
    for (size_t t = 0; t < tris.size(); t += 3) {
        put(tris[t], tris[t + 1]);
        put(tris[t + 1], tris[t + 2]);
        put(tris[t + 2], tris[t]);
    }
    for (size_t v = 0; v < welded; ++v) {
        uint64_t* first = uses.data() + offset[v];
        uint64_t* last = uses.data() + offset[v + 1];
        if (last - first > 32) {
            std::sort(first, last);
        } else {
            insertionSort(first, last);
        }
        for (uint64_t* i = first; i < last;) {
            uint64_t* j = i;
            size_t forward = 0;
            while (j < last && (*j >> 1) == (*i >> 1)) {
                forward += *j & 1;
                ++j;
            }
            const size_t count = static_cast<size_t>(j - i);
            if (count == 1) {
                ++topology.boundary_edges;
            } else if (count > 2) {
                ++topology.non_manifold_edges;
            } else if (forward != 1) {
                ++topology.inconsistent_edges;
            }
            i = j;
        }
    }
    return topology;
}

}  // namespace proxycook
