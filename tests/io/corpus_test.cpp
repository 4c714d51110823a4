// loadScene on the real models of the shared corpus (skipped when the folder is absent).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>

#include "io/scene.h"
#include "support/test_env.h"

namespace proxycook {
namespace {

namespace fs = std::filesystem;

size_t countVertices(const Scene& s) {
    size_t n = 0;
    for (const SceneMesh& m : s.meshes)
        for (const ScenePrimitive& p : m.primitives)
            n += p.positions.size();
    return n;
}

Scene loadOrFail(const fs::path& path) {
    auto r = loadScene(path.string());
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message());
    return r.ok() ? std::move(r.value()) : Scene{};
}

TEST(Corpus, EveryModelLoadsWithConsistentData) {
    PROXYCOOK_REQUIRE_CORPUS();
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(test::corpusDir()))
        if (entry.path().extension() == ".gltf" || entry.path().extension() == ".glb") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 20u);
    for (const fs::path& path : files) {
        SCOPED_TRACE(path.string());
        auto r = loadScene(path.string());
        ASSERT_TRUE(r.ok()) << r.error().message();
        EXPECT_EQ(r->sha256.size(), 64u);
        EXPECT_EQ(r->files_read.front(), path.string());
        ASSERT_FALSE(r->meshes.empty());
        for (const SceneMesh& mesh : r->meshes)
            for (const ScenePrimitive& p : mesh.primitives) {
                EXPECT_EQ(p.indices.size() % 3, 0u);
                EXPECT_FALSE(p.indices.empty());
                for (uint32_t i : p.indices)
                    ASSERT_LT(i, p.positions.size());
                if (p.influences_per_vertex == 0) continue;
                ASSERT_EQ(p.weights.size(), p.positions.size() * size_t(p.influences_per_vertex));
                for (size_t v = 0; v < p.positions.size(); ++v) {
                    double sum = 0;
                    for (int k = 0; k < p.influences_per_vertex; ++k)
                        sum += p.weights[v * size_t(p.influences_per_vertex) + size_t(k)];
                    EXPECT_TRUE(sum == 0 || std::fabs(sum - 1) <= 1e-4) << "vertex " << v << " sums to " << sum;
                }
            }
        const std::vector<Mat4> world = computeWorldTransforms(*r);
        ASSERT_EQ(world.size(), r->nodes.size());
        for (const Mat4& m : world)
            EXPECT_TRUE(isFinite(m));
    }
}

TEST(Corpus, BoxCounts) {
    PROXYCOOK_REQUIRE_CORPUS();
    for (const char* rel : {"Box/glTF/Box.gltf", "Box/glTF-Binary/Box.glb", "Box/glTF-Draco/Box.gltf",
                            "Box/draco-testdata/Box_Draco.glb"}) {
        SCOPED_TRACE(rel);
        const Scene s = loadOrFail(test::corpusDir() / rel);
        ASSERT_EQ(s.meshes.size(), 1u);
        ASSERT_EQ(s.meshes[0].primitives.size(), 1u);
        EXPECT_EQ(s.meshes[0].primitives[0].positions.size(), 24u);
        EXPECT_EQ(s.meshes[0].primitives[0].indices.size(), 36u);  // 12 triangles
        EXPECT_TRUE(s.skins.empty());
    }
}

TEST(Corpus, CesiumManCountsAndRenormalisation) {
    PROXYCOOK_REQUIRE_CORPUS();
    for (const char* rel :
         {"CesiumMan/glTF/CesiumMan.gltf", "CesiumMan/glTF-Binary/CesiumMan.glb", "CesiumMan/glTF-2018/CesiumMan.gltf",
          "CesiumMan/glTF-Binary-2018/CesiumMan.glb", "CesiumMan/glTF-Draco/CesiumMan.gltf"}) {
        SCOPED_TRACE(rel);
        const Scene s = loadOrFail(test::corpusDir() / rel);
        // Draco decodes to its own point count (it splits vertices along its traversal's seams).
        const bool is_draco = std::string(rel).find("Draco") != std::string::npos;
        if (!is_draco) {
            EXPECT_EQ(countVertices(s), 3273u);
        }
        EXPECT_EQ(s.meshes[0].primitives[0].indices.size(), 3u * 4672u);
        ASSERT_EQ(s.skins.size(), 1u);
        EXPECT_EQ(s.skins[0].joints.size(), 19u);
        EXPECT_EQ(s.meshes[0].primitives[0].influences_per_vertex, 4);
        const bool is_2018 = std::string(rel).find("2018") != std::string::npos;
        size_t renormalised_warnings = 0;
        for (const Warning& w : s.warnings)
            if (w.code == "weights-renormalized") {
                ++renormalised_warnings;
                if (is_2018) {
                    EXPECT_NE(w.message.find("renormalised the weights of 210 of 3273 vertices"), std::string::npos)
                        << w.message;
                    EXPECT_NE(w.message.find("mesh 0 'Cesium_Man' primitive 0"), std::string::npos) << w.message;
                }
            }
        if (is_2018 || is_draco) {
            EXPECT_EQ(renormalised_warnings, 1u);
        }
        if (std::string(rel).find("glTF/") != std::string::npos) {
            EXPECT_EQ(renormalised_warnings, 0u);
        }
    }
}

// glTF-Draco files were encoded from the -2018 files: positions must agree within Draco's quantisation. Vertex
// order and count may differ, so each vertex of either file is matched to its nearest vertex in the other.
void expectSamePointSets(const fs::path& reference, const fs::path& draco) {
    SCOPED_TRACE(draco.string());
    const Scene a = loadOrFail(reference), b = loadOrFail(draco);
    ASSERT_FALSE(a.meshes.empty());
    ASSERT_FALSE(b.meshes.empty());
    const auto& pa = a.meshes[0].primitives[0].positions;
    const auto& pb = b.meshes[0].primitives[0].positions;
    // Point counts may differ (Draco splits or merges vertices); the triangles may not.
    EXPECT_EQ(a.meshes[0].primitives[0].indices.size(), b.meshes[0].primitives[0].indices.size());
    Aabb box;
    for (const Vec3& p : pa)
        box.add(p);
    const double tolerance = 1e-3 * box.diagonal();
    auto nearest = [](const std::vector<Vec3>& set, Vec3 q) {
        double best = HUGE_VAL;
        for (const Vec3& p : set)
            best = std::min(best, length(p - q));
        return best;
    };
    double worst = 0;
    for (size_t i = 0; i < pb.size(); ++i)
        worst = std::max(worst, nearest(pa, pb[i]));
    for (size_t i = 0; i < pa.size(); i += 7)
        worst = std::max(worst, nearest(pb, pa[i]));
    EXPECT_LE(worst, tolerance) << "box diagonal " << box.diagonal();
}

TEST(Corpus, DracoPositionsMatchTheUncompressedFiles) {
    PROXYCOOK_REQUIRE_CORPUS();
    const fs::path c = test::corpusDir();
    expectSamePointSets(c / "CesiumMan/glTF-2018/CesiumMan.gltf", c / "CesiumMan/glTF-Draco/CesiumMan.gltf");
    expectSamePointSets(c / "RiggedFigure/glTF-2018/RiggedFigure.gltf",
                        c / "RiggedFigure/glTF-Draco/RiggedFigure.gltf");
    expectSamePointSets(c / "RiggedSimple/glTF-2018/RiggedSimple.gltf",
                        c / "RiggedSimple/glTF-Draco/RiggedSimple.gltf");
    expectSamePointSets(c / "Box/glTF/Box.gltf", c / "Box/glTF-Draco/Box.gltf");
    expectSamePointSets(c / "Duck/glTF/Duck.gltf", c / "Duck/glTF-Draco/Duck.gltf");
}

TEST(Corpus, DracoSkinDataMatchesTheUncompressedFile) {
    PROXYCOOK_REQUIRE_CORPUS();
    // JOINTS_0/WEIGHTS_0 come out of the Draco stream: every Draco vertex must carry the (renormalised) influences
    // of the -2018 vertex at its position, joint by joint, within the weights' quantisation.
    const Scene ref = loadOrFail(test::corpusDir() / "CesiumMan/glTF-2018/CesiumMan.gltf");
    const Scene dra = loadOrFail(test::corpusDir() / "CesiumMan/glTF-Draco/CesiumMan.gltf");
    ASSERT_FALSE(ref.meshes.empty());
    ASSERT_FALSE(dra.meshes.empty());
    const ScenePrimitive& a = ref.meshes[0].primitives[0];
    const ScenePrimitive& b = dra.meshes[0].primitives[0];
    ASSERT_EQ(b.influences_per_vertex, 4);
    auto influences = [](const ScenePrimitive& p, size_t v) {
        std::array<double, 19> w{};
        for (int k = 0; k < p.influences_per_vertex; ++k) {
            const size_t slot = v * size_t(p.influences_per_vertex) + size_t(k);
            if (p.joints[slot] < w.size()) w[p.joints[slot]] += p.weights[slot];
        }
        return w;
    };
    double worst = 0;
    for (size_t v = 0; v < b.positions.size(); ++v) {
        ASSERT_LT(*std::max_element(b.joints.begin() + long(4 * v), b.joints.begin() + long(4 * v + 4)), 19u);
        size_t best = 0;
        double best_d = HUGE_VAL;
        for (size_t u = 0; u < a.positions.size(); ++u)
            if (const double d = length(a.positions[u] - b.positions[v]); d < best_d) best_d = d, best = u;
        const auto wa = influences(a, best), wb = influences(b, v);
        for (size_t j = 0; j < wa.size(); ++j)
            worst = std::max(worst, std::fabs(wa[j] - wb[j]));
    }
    EXPECT_LE(worst, 0.02);
}

TEST(Corpus, SimpleSkinInverseBindMatricesCarryTheShift) {
    PROXYCOOK_REQUIRE_CORPUS();
    const Scene s = loadOrFail(test::corpusDir() / "SimpleSkin/glTF-Embedded/SimpleSkin.gltf");
    ASSERT_EQ(s.skins.size(), 1u);
    ASSERT_EQ(s.skins[0].inverse_bind_matrices.size(), 2u);
    EXPECT_EQ(countVertices(s), 10u);
    EXPECT_DOUBLE_EQ(s.skins[0].inverse_bind_matrices[0].at(0, 3), -0.5);
}

// --max-vertices-total counts the JSON's POSITION counts before decoding: on the uncompressed models that is exactly
// the number of vertices loaded, so the cap at that number passes and one below refuses.
TEST(Corpus, VertexCapMatchesTheDecodedVertexCount) {
    PROXYCOOK_REQUIRE_CORPUS();
    size_t checked = 0;
    for (const auto& entry : fs::recursive_directory_iterator(test::corpusDir())) {
        const fs::path& path = entry.path();
        if (path.extension() != ".gltf" && path.extension() != ".glb") continue;
        if (path.string().find("raco") != std::string::npos) continue;  // Draco decodes to its own point count
        SCOPED_TRACE(path.string());
        const Scene full = loadOrFail(path);
        const size_t vertices = countVertices(full);
        ASSERT_GT(vertices, 0u);
        LoadOptions cap;
        cap.max_vertices_total = vertices;
        auto at_cap = loadScene(path.string(), cap);
        EXPECT_TRUE(at_cap.ok()) << (at_cap.ok() ? "" : at_cap.error().message());
        cap.max_vertices_total = vertices - 1;
        auto over = loadScene(path.string(), cap);
        ASSERT_FALSE(over.ok());
        EXPECT_EQ(over.error().kind, ErrorKind::InvalidInput);
        EXPECT_NE(over.error().what.find(std::to_string(vertices) + " vertices exceed --max-vertices-total " +
                                         std::to_string(vertices - 1)),
                  std::string::npos)
            << over.error().message();
        ++checked;
    }
    EXPECT_GE(checked, 10u);
}

}  // namespace
}  // namespace proxycook
