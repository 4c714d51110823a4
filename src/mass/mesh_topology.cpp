#include "mass/mesh_topology.h"

#include <algorithm>
#include <memory>

#include "common/position_weld.h"

namespace proxycook {

namespace {

// Sorts a short run in place (the edges of one vertex: about six on a closed surface).
template <typename Word>
void insertionSort(Word* first, Word* last) {
    if (last - first < 2) return;  // also keeps first + 1 off a null pointer (an empty vector's data())
    for (Word* i = first + 1; i < last; ++i) {
        const Word value = *i;
        Word* j = i;
        for (; j > first && *(j - 1) > value; --j)
            *j = *(j - 1);
        *j = value;
    }
}

// Every edge use goes into the bucket of its lower vertex as (higher vertex << 1 | runs from low to high): a counting
// sort, O(V + E), and buckets are small (about six uses per vertex on a closed surface), so sorting each costs O(1)
// expected. Only counts come out, so no order reaches the output. `Word` holds a use and an offset.
template <typename Word>
void classifyEdges(const std::vector<uint32_t>& tris, size_t vertex_count, MeshTopology& topology) {
    std::vector<Word> offset(vertex_count + 1, 0);
    for (size_t t = 0; t < tris.size(); t += 3) {
        ++offset[std::min(tris[t], tris[t + 1])];
        ++offset[std::min(tris[t + 1], tris[t + 2])];
        ++offset[std::min(tris[t + 2], tris[t])];
    }
    for (size_t v = 1; v < vertex_count; ++v)
        offset[v] += offset[v - 1];
    offset[vertex_count] = static_cast<Word>(tris.size());
    // offset[v] is now the end of v's bucket; filling downwards leaves it at the bucket's start.
    // Not zero-filled: every slot is written exactly once below (the buckets' sizes are the counts just taken).
    const std::unique_ptr<Word[]> uses(new Word[tris.size()]);
    adviseHugePages(uses.get(), tris.size() * sizeof(Word));
    auto put = [&](uint32_t from, uint32_t to) {
        const uint32_t low = std::min(from, to), high = std::max(from, to);
        uses[--offset[low]] = static_cast<Word>((Word(high) << 1) | (from < to ? 1u : 0u));
    };
    for (size_t t = 0; t < tris.size(); t += 3) {
        put(tris[t], tris[t + 1]);
        put(tris[t + 1], tris[t + 2]);
        put(tris[t + 2], tris[t]);
    }
    for (size_t v = 0; v < vertex_count; ++v) {
        Word* first = uses.get() + offset[v];
        Word* last = uses.get() + offset[v + 1];
        if (last - first > 32) {
            std::sort(first, last);
        } else {
            insertionSort(first, last);
        }
        for (Word* i = first; i < last;) {
            Word* j = i;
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
}

// 32-bit scratch (half the memory traffic) whenever the counts allow it, which is every file we can read.
void classifyEdges(MeshTopology& topology) {
    const size_t vertex_count = topology.welded_vertices;
    const std::vector<uint32_t>& tris = topology.welded_triangles;
    if (tris.size() < (uint64_t(1) << 32) && vertex_count < (uint64_t(1) << 31)) {
        classifyEdges<uint32_t>(tris, vertex_count, topology);
    } else {
        classifyEdges<uint64_t>(tris, vertex_count, topology);
    }
}

}  // namespace

MeshTopology analyzeMeshTopology(std::span<const Vec3> vertices, std::span<const uint32_t> triangles,
                                 bool vertices_distinct) {
    MeshTopology topology;
    topology.input_vertices = vertices.size();

    // Weld by hashing; welded vertices are numbered in order of first appearance (deterministic).
    std::vector<uint32_t> remap;
    if (vertices_distinct) {
        topology.welded_positions.assign(vertices.begin(), vertices.end());
    } else {
        remap.resize(vertices.size());
        PositionWelder welder(vertices.size());
        // Hashes are computed kAhead vertices early, so their table slots are fetched while earlier ones are added.
        constexpr size_t kAhead = 16;
        uint64_t hashes[kAhead];
        for (size_t i = 0; i < std::min(kAhead, vertices.size()); ++i) {
            hashes[i] = PositionWelder::hashOf(vertices[i]);
            welder.prefetch(hashes[i]);
        }
        for (size_t i = 0; i < vertices.size(); ++i) {
            remap[i] = welder.add(vertices[i], hashes[i % kAhead]);
            if (i + kAhead < vertices.size()) {
                hashes[i % kAhead] = PositionWelder::hashOf(vertices[i + kAhead]);
                welder.prefetch(hashes[i % kAhead]);
            }
        }
        topology.welded_positions = welder.takePositions();
    }
    auto welded = [&](uint32_t i) { return vertices_distinct ? i : remap[i]; };
    topology.welded_vertices = topology.welded_positions.size();

    topology.welded_triangles.reserve(triangles.size() / 3 * 3);
    for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const uint32_t a = welded(triangles[t]), b = welded(triangles[t + 1]), c = welded(triangles[t + 2]);
        if (a == b || b == c || c == a) {
            ++topology.degenerate_triangles;
            continue;
        }
        topology.welded_triangles.push_back(a);
        topology.welded_triangles.push_back(b);
        topology.welded_triangles.push_back(c);
    }
    topology.triangles = topology.welded_triangles.size() / 3;
    std::vector<uint32_t>().swap(remap);

    classifyEdges(topology);
    return topology;
}

MeshTopology analyzeMeshTopology(std::vector<Vec3>&& vertices, std::vector<uint32_t>&& triangles,
                                 bool vertices_distinct) {
    if (!vertices_distinct) return analyzeMeshTopology(std::span<const Vec3>(vertices), triangles, false);
    MeshTopology topology;
    topology.input_vertices = vertices.size();
    topology.welded_vertices = vertices.size();
    topology.welded_positions = std::move(vertices);
    // Compact in place: the write position never passes the read position.
    size_t kept = 0;
    for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
        if (a == b || b == c || c == a) {
            ++topology.degenerate_triangles;
            continue;
        }
        triangles[kept++] = a;
        triangles[kept++] = b;
        triangles[kept++] = c;
    }
    triangles.resize(kept);
    topology.welded_triangles = std::move(triangles);
    topology.triangles = kept / 3;
    classifyEdges(topology);
    return topology;
}

}  // namespace proxycook
