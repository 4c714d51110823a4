// analyzeMeshTopology (hash welding + counting-sort edge classification) against a plain std::map reference on random
// soups, and its numbering rule (order of first appearance).
#include "mass/mesh_topology.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <tuple>
#include <vector>

namespace proxycook {
namespace {

// The reference: weld through an ordered map (first appearance numbers), classify edges through a map of counts.
MeshTopology reference(const std::vector<Vec3>& vertices, const std::vector<uint32_t>& triangles) {
    MeshTopology r;
    r.input_vertices = vertices.size();
    std::map<std::tuple<double, double, double>, uint32_t> ids;
    std::vector<uint32_t> remap;
    for (const Vec3& v : vertices) {
        auto [it, added] = ids.try_emplace({v.x + 0.0, v.y + 0.0, v.z + 0.0}, uint32_t(r.welded_positions.size()));
        if (added) r.welded_positions.push_back(v);
        remap.push_back(it->second);
    }
    r.welded_vertices = r.welded_positions.size();
    std::map<std::pair<uint32_t, uint32_t>, std::pair<int, int>> edges;  // (low, high) -> (uses, forward uses)
    for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const uint32_t c[3] = {remap[triangles[t]], remap[triangles[t + 1]], remap[triangles[t + 2]]};
        if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0]) {
            ++r.degenerate_triangles;
            continue;
        }
        r.welded_triangles.insert(r.welded_triangles.end(), c, c + 3);
        for (int k = 0; k < 3; ++k) {
            const uint32_t from = c[k], to = c[(k + 1) % 3];
            auto& e = edges[{std::min(from, to), std::max(from, to)}];
            ++e.first;
            e.second += from < to ? 1 : 0;
        }
    }
    r.triangles = r.welded_triangles.size() / 3;
    for (const auto& [key, e] : edges) {
        if (e.first == 1) {
            ++r.boundary_edges;
        } else if (e.first > 2) {
            ++r.non_manifold_edges;
        } else if (e.second != 1) {
            ++r.inconsistent_edges;
        }
    }
    return r;
}

void expectSame(const MeshTopology& a, const MeshTopology& b, const std::string& what) {
    EXPECT_EQ(a.input_vertices, b.input_vertices) << what;
    EXPECT_EQ(a.welded_vertices, b.welded_vertices) << what;
    EXPECT_EQ(a.triangles, b.triangles) << what;
    EXPECT_EQ(a.degenerate_triangles, b.degenerate_triangles) << what;
    EXPECT_EQ(a.boundary_edges, b.boundary_edges) << what;
    EXPECT_EQ(a.non_manifold_edges, b.non_manifold_edges) << what;
    EXPECT_EQ(a.inconsistent_edges, b.inconsistent_edges) << what;
    EXPECT_EQ(a.welded_triangles, b.welded_triangles) << what;
    ASSERT_EQ(a.welded_positions.size(), b.welded_positions.size()) << what;
    for (size_t i = 0; i < a.welded_positions.size(); ++i)
        EXPECT_TRUE(a.welded_positions[i] == b.welded_positions[i]) << what << " position " << i;
}

TEST(MeshTopology, MatchesAMapReferenceOnRandomSoups) {
    std::mt19937 rng(20261216);
    for (int round = 0; round < 300; ++round) {
        // A small lattice, so duplicates, shared edges, non-manifold and inconsistent edges all occur; -0 appears.
        const int lattice = 2 + round % 5;
        std::uniform_int_distribution<int> coordinate(-lattice, lattice);
        std::vector<Vec3> vertices(1 + rng() % 200);
        for (Vec3& v : vertices)
            v = {coordinate(rng) * 0.5, coordinate(rng) == 0 ? -0.0 : 1.0, coordinate(rng) * 0.25};
        std::vector<uint32_t> triangles(3 * (rng() % 400));
        for (uint32_t& i : triangles)
            i = uint32_t(rng() % vertices.size());
        const std::string what = "round " + std::to_string(round);
        expectSame(analyzeMeshTopology(vertices, triangles), reference(vertices, triangles), what);
    }
}

TEST(MeshTopology, ClosedSurfacesAndTheDistinctShortcut) {
    // A closed, consistently wound octahedron with every corner repeated per face (as STL stores it).
    const Vec3 corner[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const int faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    std::vector<Vec3> soup;
    std::vector<uint32_t> soup_triangles;
    std::vector<Vec3> distinct(corner, corner + 6);
    std::vector<uint32_t> distinct_triangles;
    for (const auto& f : faces)
        for (int k : f) {
            soup_triangles.push_back(uint32_t(soup.size()));
            soup.push_back(corner[k]);
            distinct_triangles.push_back(uint32_t(k));
        }
    const MeshTopology welded = analyzeMeshTopology(soup, soup_triangles);
    EXPECT_TRUE(welded.closed());
    EXPECT_EQ(welded.welded_vertices, 6u);
    EXPECT_EQ(welded.triangles, 8u);
    // Numbered in order of first appearance: 0, 2, 4 first, then 1, ...
    EXPECT_TRUE(welded.welded_positions[1] == corner[2]);
    EXPECT_TRUE(welded.welded_positions[3] == corner[1]);

    const MeshTopology shortcut = analyzeMeshTopology(distinct, distinct_triangles, true);
    expectSame(shortcut, analyzeMeshTopology(distinct, distinct_triangles, false), "vertices_distinct");
    EXPECT_TRUE(shortcut.closed());
    // The overload that takes the arrays over gives the same, degenerate triangles dropped in place.
    std::vector<uint32_t> with_degenerate = distinct_triangles;
    with_degenerate.insert(with_degenerate.begin() + 3, {4, 4, 2});
    const MeshTopology reference_result = analyzeMeshTopology(distinct, with_degenerate, false);
    EXPECT_EQ(reference_result.degenerate_triangles, 1u);
    for (const bool flag : {true, false}) {
        std::vector<Vec3> vertices_copy = distinct;
        std::vector<uint32_t> triangles_copy = with_degenerate;
        expectSame(analyzeMeshTopology(std::move(vertices_copy), std::move(triangles_copy), flag), reference_result,
                   flag ? "moved, distinct" : "moved");
    }

    // Flip one face: its three edges become inconsistent.
    std::swap(distinct_triangles[1], distinct_triangles[2]);
    const MeshTopology flipped = analyzeMeshTopology(distinct, distinct_triangles, true);
    EXPECT_EQ(flipped.inconsistent_edges, 3u);
    EXPECT_FALSE(flipped.closed());
}

TEST(MeshTopology, NanNeverWeldsAndNeverLoops) {
    const double nan = std::nan("");
    const std::vector<Vec3> vertices{{nan, 0, 0}, {nan, 0, 0}, {0, 0, 0}};
    const MeshTopology t = analyzeMeshTopology(vertices, std::vector<uint32_t>{0, 1, 2});
    EXPECT_EQ(t.welded_vertices, 3u);
    EXPECT_EQ(t.boundary_edges, 3u);
}

// fuzz_mesh_files' first finding: points and no triangles (empty edge buckets over an empty array) under UBSan.
TEST(MeshTopology, PointsWithoutTriangles) {
    const std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {1, 0, 0}};
    for (const bool distinct : {false, true}) {
        const MeshTopology t = analyzeMeshTopology(points, std::vector<uint32_t>{}, distinct);
        EXPECT_EQ(t.triangles, 0u);
        EXPECT_EQ(t.welded_vertices, distinct ? 3u : 2u);
        EXPECT_EQ(t.boundary_edges + t.non_manifold_edges + t.inconsistent_edges, 0u);
    }
}

}  // namespace
}  // namespace proxycook
