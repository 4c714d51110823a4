// assignVertexOwners / computeSeamPoints on hand-built meshes with weights linear in space, so the equal-weight
// plane and the triple point are known in closed form.
#include "skin/seams.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace proxycook {
namespace {

struct Skinned {
    std::vector<Vec3> positions;
    std::vector<uint32_t> indices;
    int k = 4;
    std::vector<uint32_t> joints;
    std::vector<double> weights;

    void add(Vec3 p, std::array<uint32_t, 4> j, std::array<double, 4> w) {
        positions.push_back(p);
        joints.insert(joints.end(), j.begin(), j.end());
        weights.insert(weights.end(), w.begin(), w.end());
    }
    SkinnedMeshView view() const { return {positions, indices, k, joints, weights}; }
};

SeamPoints seams(const Skinned& mesh, const JointGrouping& grouping, AssignMode mode = AssignMode::Dominant,
                 double threshold = 0.5) {
    auto owners = assignVertexOwners(mesh.view(), grouping, mode, threshold);
    EXPECT_TRUE(owners) << owners.error().message();
    auto result = computeSeamPoints(mesh.view(), *owners, grouping);
    EXPECT_TRUE(result) << result.error().message();
    return std::move(result).value();
}

// Closed cylinder along z from 0 to length, radius 1, `segments` around, rings at the given z; joint 0 weight
// 1 - z/length, joint 1 weight z/length (linear skinning): the equal-weight plane is z = length / 2.
Skinned cylinder(const std::vector<double>& rings, int segments, double length) {
    Skinned mesh;
    for (double z : rings)
        for (int j = 0; j < segments; ++j) {
            const double phi = 2 * std::numbers::pi * j / segments;
            mesh.add({std::cos(phi), std::sin(phi), z}, {0, 1, 0, 0}, {1 - z / length, z / length, 0, 0});
        }
    const auto at = [&](size_t ring, int j) { return static_cast<uint32_t>(ring * segments + (j % segments)); };
    for (size_t r = 0; r + 1 < rings.size(); ++r)
        for (int j = 0; j < segments; ++j) {
            mesh.indices.insert(mesh.indices.end(), {at(r, j), at(r, j + 1), at(r + 1, j + 1)});
            mesh.indices.insert(mesh.indices.end(), {at(r, j), at(r + 1, j + 1), at(r + 1, j)});
        }
    for (int j = 1; j + 1 < segments; ++j) {  // caps as fans
        mesh.indices.insert(mesh.indices.end(), {at(0, 0), at(0, j + 1), at(0, j)});
        const size_t last = rings.size() - 1;
        mesh.indices.insert(mesh.indices.end(), {at(last, 0), at(last, j), at(last, j + 1)});
    }
    return mesh;
}

TEST(SeamsTest, CylinderSkinnedLinearlyToTwoBonesIsCutOnTheEqualWeightPlane) {
    const double length = 3.0;
    const int segments = 12;
    const Skinned mesh = cylinder({0, 0.4, 1.1, 2.2, 3.0}, segments, length);
    const SeamPoints s = seams(mesh, JointGrouping::identity(2));
    ASSERT_EQ(s.points.size(), 2u);
    // The band between z = 1.1 and 2.2 is the only one whose rings have different owners: its 12 vertical and 12
    // diagonal edges are cut, each point to both bones.
    EXPECT_EQ(s.stats.edge_points, 2u * segments);
    EXPECT_EQ(s.stats.edge_points_clamped, 0u);
    EXPECT_EQ(s.stats.triple_points, 0u);
    EXPECT_EQ(s.points[0], s.points[1]);
    ASSERT_EQ(s.points[0].size(), 2u * segments);
    for (const Vec3& p : s.points[0]) {
        EXPECT_NEAR(p.z, length / 2, 1e-14);
        // On the edge: inside the unit circle, and on it for the vertical edges.
        EXPECT_LE(std::hypot(p.x, p.y), 1 + 1e-15);
        EXPECT_GE(std::hypot(p.x, p.y), std::cos(std::numbers::pi / segments) - 1e-15);
    }
}

TEST(SeamsTest, EdgesAreCutOnceInSortedVertexOrder) {
    // Two triangles sharing the diagonal 0-2 of a quad; vertices 0, 1 to joint 0 and 2, 3 to joint 1.
    Skinned mesh;
    mesh.add({0, 0, 0}, {0, 1, 0, 0}, {0.9, 0.1, 0, 0});
    mesh.add({1, 0, 0}, {0, 1, 0, 0}, {0.7, 0.3, 0, 0});
    mesh.add({1, 1, 0}, {0, 1, 0, 0}, {0.2, 0.8, 0, 0});
    mesh.add({0, 1, 0}, {0, 1, 0, 0}, {0.4, 0.6, 0, 0});
    mesh.indices = {0, 1, 2, 0, 2, 3};
    const SeamPoints s = seams(mesh, JointGrouping::identity(2));
    EXPECT_EQ(s.stats.edges, 5u);
    // Cut edges in order (0,2), (0,3), (1,2); edge (0,2) is shared and appears once.
    ASSERT_EQ(s.points[0].size(), 3u);
    EXPECT_EQ(s.points[0], s.points[1]);
    const double t02 = 0.8 / (0.8 + 0.6), t03 = 0.8 / (0.8 + 0.2), t12 = 0.4 / (0.4 + 0.6);
    EXPECT_NEAR(s.points[0][0].x, t02, 1e-15);
    EXPECT_NEAR(s.points[0][0].y, t02, 1e-15);
    EXPECT_NEAR(s.points[0][1].y, t03, 1e-15);
    EXPECT_EQ(s.points[0][1].x, 0.0);
    EXPECT_EQ(s.points[0][2].x, 1.0);
    EXPECT_NEAR(s.points[0][2].y, t12, 1e-15);
}

// Weights linear in (x, y) on the triangle (0,0), (1,0), (0,1): w_j = barycentric-like affine functions with
// corner values given per joint; the triple point satisfies w_0 = w_1 = w_2.
Skinned corner(std::array<std::array<double, 3>, 3> w) {
    Skinned mesh;
    const Vec3 p[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    for (size_t c = 0; c < 3; ++c)
        mesh.add(p[c], {0, 1, 2, 0}, {w[c][0], w[c][1], w[c][2], 0});
    mesh.indices = {0, 1, 2};
    return mesh;
}

// Weights of joint j at a point (x, y) of the corner triangle, interpolated linearly.
double weightAt(const Skinned& mesh, size_t j, Vec3 p) {
    const double l[3] = {1 - p.x - p.y, p.x, p.y};
    double w = 0;
    for (size_t c = 0; c < 3; ++c)
        w += l[c] * mesh.weights[c * 4 + j];
    return w;
}

TEST(SeamsTest, ThreeBoneCornerGetsTheTriplePoint) {
    const Skinned mesh = corner({{{0.6, 0.3, 0.1}, {0.2, 0.7, 0.1}, {0.1, 0.2, 0.7}}});
    const SeamPoints s = seams(mesh, JointGrouping::identity(3));
    EXPECT_EQ(s.stats.edge_points, 3u);
    EXPECT_EQ(s.stats.triple_points, 1u);
    EXPECT_EQ(s.stats.triple_substitutes, 0u);
    // Each bone: two edge points, then the triple point.
    for (size_t j = 0; j < 3; ++j)
        ASSERT_EQ(s.points[j].size(), 3u) << j;
    const Vec3 t = s.points[0].back();
    EXPECT_EQ(s.points[1].back(), t);
    EXPECT_EQ(s.points[2].back(), t);
    EXPECT_NEAR(weightAt(mesh, 0, t), weightAt(mesh, 1, t), 1e-14);
    EXPECT_NEAR(weightAt(mesh, 0, t), weightAt(mesh, 2, t), 1e-14);
    EXPECT_NEAR(weightAt(mesh, 0, t), 1.0 / 3, 1e-14);  // weights sum to 1 everywhere
    EXPECT_GT(t.x, 0);
    EXPECT_GT(t.y, 0);
    EXPECT_LT(t.x + t.y, 1);
    // Every edge point has the two weights of its bones equal.
    for (size_t j = 0; j < 3; ++j)
        for (size_t i = 0; i + 1 < s.points[j].size(); ++i) {
            const Vec3 p = s.points[j][i];
            const double w[3] = {weightAt(mesh, 0, p), weightAt(mesh, 1, p), weightAt(mesh, 2, p)};
            const int equal =
                (std::fabs(w[0] - w[1]) < 1e-14) + (std::fabs(w[0] - w[2]) < 1e-14) + (std::fabs(w[1] - w[2]) < 1e-14);
            EXPECT_GE(equal, 1);
        }

    // Pure barycentric weights: the triple point is the centroid.
    const Skinned pure = corner({{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}});
    const Vec3 centroid = seams(pure, JointGrouping::identity(3)).points[0].back();
    EXPECT_NEAR(centroid.x, 1.0 / 3, 1e-15);
    EXPECT_NEAR(centroid.y, 1.0 / 3, 1e-15);
}

TEST(SeamsTest, TriplePointOutsideTheTriangleIsReplacedByTheMostEqualPointOnItsBoundary) {
    // Each corner dominated by its own joint, but w_0 = w_1 = w_2 only outside the triangle (barycentric
    // (1.42, 0.95, -1.375)): joint 2's dominance sector is a narrow wedge.
    const Skinned mesh = corner({{{0.46, 0.09, 0.45}, {0.01, 0.72, 0.27}, {0.24, 0.35, 0.41}}});
    const SeamPoints s = seams(mesh, JointGrouping::identity(3));
    ASSERT_EQ(s.stats.triple_points, 1u);
    EXPECT_EQ(s.stats.triple_substitutes, 1u);
    const Vec3 t = s.points[0].back();
    // Inside the closed triangle, on its boundary.
    EXPECT_GE(t.x, 0);
    EXPECT_GE(t.y, 0);
    EXPECT_LE(t.x + t.y, 1 + 1e-15);
    EXPECT_TRUE(t.x == 0 || t.y == 0 || std::fabs(t.x + t.y - 1) < 1e-15);
    // No point of the triangle has the three weights closer together (checked on a fine grid).
    const auto spread = [&](Vec3 p) {
        const double w[3] = {weightAt(mesh, 0, p), weightAt(mesh, 1, p), weightAt(mesh, 2, p)};
        return std::max({w[0], w[1], w[2]}) - std::min({w[0], w[1], w[2]});
    };
    const double best = spread(t);
    for (int i = 0; i <= 200; ++i)
        for (int j = 0; i + j <= 200; ++j)
            EXPECT_GE(spread({i / 200.0, j / 200.0, 0}), best - 1e-12);
}

TEST(SeamsTest, ThresholdOwnersCutOnlyBetweenOwnersNotShared) {
    // Vertex 0 owned by {0, 2}, vertex 1 by {1, 2}: joint 2 spans the edge, the cut is between 0 and 1.
    Skinned mesh;
    mesh.add({0, 0, 0}, {0, 2, 1, 0}, {0.5, 0.4, 0.1, 0});
    mesh.add({2, 0, 0}, {1, 2, 0, 0}, {0.6, 0.4, 0, 0});
    mesh.add({1, 1, 0}, {2, 0, 0, 0}, {1, 0, 0, 0});
    mesh.indices = {0, 1, 2};
    const SeamPoints s = seams(mesh, JointGrouping::identity(3), AssignMode::Threshold, 0.4);
    EXPECT_EQ(s.stats.edge_points, 1u);
    EXPECT_EQ(s.stats.triple_points, 0u);  // corner 2's only owner, joint 2, also owns the others
    ASSERT_EQ(s.points[0].size(), 1u);
    EXPECT_EQ(s.points[1], s.points[0]);
    EXPECT_TRUE(s.points[2].empty());
    // d_0 = 0.5 - 0.1 = 0.4, d_1 = 0 - 0.6: t = 0.4 / 1.0.
    EXPECT_NEAR(s.points[0][0].x, 0.8, 1e-15);
}

TEST(SeamsTest, GroupedJointsCutBetweenBodiesWithSummedWeights) {
    // Joints 0 and 1 end up in body 0 (a merged bone), joint 2 in body 1, joint 3 in no body.
    Skinned mesh;
    mesh.add({0, 0, 0}, {0, 1, 2, 3}, {0.3, 0.3, 0.35, 0.05});
    mesh.add({1, 0, 0}, {0, 1, 2, 3}, {0.1, 0.1, 0.7, 0.1});
    mesh.add({0, 1, 0}, {3, 0, 0, 0}, {1, 0, 0, 0});
    mesh.indices = {0, 1, 2};
    JointGrouping grouping;
    grouping.owner_count = 2;
    grouping.owner_of_joint = {0, 0, 1, -1};
    auto owners = assignVertexOwners(mesh.view(), grouping, AssignMode::Dominant, 0.5);
    ASSERT_TRUE(owners);
    // Vertex 0's dominant JOINT is 2 (0.35): body 1, as partitionBones would assign it before merging.
    ASSERT_EQ(owners->of(0).size(), 1u);
    EXPECT_EQ(owners->of(0)[0], 1);
    EXPECT_EQ(owners->of(1)[0], 1);
    EXPECT_TRUE(owners->of(2).empty());  // joint 3 feeds no body
    const auto s = computeSeamPoints(mesh.view(), *owners, grouping);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->stats.edge_points, 0u);

    // With body-level owners given directly (vertex 0 to body 0), the cut uses summed weights: d_0 = 0.6 - 0.35,
    // d_1 = 0.2 - 0.7, t = 0.25 / 0.75.
    VertexOwners custom;
    custom.offsets = {0, 1, 2, 2};
    custom.owners = {0, 1};
    const auto c = computeSeamPoints(mesh.view(), custom, grouping);
    ASSERT_TRUE(c);
    ASSERT_EQ(c->points[0].size(), 1u);
    EXPECT_NEAR(c->points[0][0].x, 1.0 / 3, 1e-15);
    EXPECT_EQ(c->stats.edge_points_clamped, 0u);

    // An owner that is lighter at both ends: the point clamps to the end where it is closest to equal.
    custom.owners = {1, 0};
    const auto clamped = computeSeamPoints(mesh.view(), custom, grouping);
    ASSERT_TRUE(clamped);
    EXPECT_EQ(clamped->stats.edge_points_clamped, 0u);  // here d changes sign too: t = 0.25 / 0.75 again
    custom.offsets = {0, 1, 2, 2};
    Skinned flat = mesh;
    flat.weights = {0.5, 0.3, 0.2, 0, 0.5, 0.3, 0.1, 0.1, 1, 0, 0, 0};  // body 0 heavier at both ends
    custom.owners = {1, 0};
    const auto f = computeSeamPoints(flat.view(), custom, grouping);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->stats.edge_points_clamped, 1u);
    ASSERT_EQ(f->points[0].size(), 1u);
    EXPECT_EQ(f->points[0][0], (Vec3{0, 0, 0}));  // d = 0.6 at vertex 0, 0.7 at vertex 1: closest at vertex 0
}

TEST(SeamsTest, SameOwnersEverywhereGiveNoPointsAndBadInputIsAnError) {
    Skinned mesh = corner({{{1, 0, 0}, {1, 0, 0}, {0.9, 0.1, 0}}});
    const SeamPoints s = seams(mesh, JointGrouping::identity(3));
    EXPECT_EQ(s.stats.edge_points + s.stats.triple_points, 0u);
    for (const auto& points : s.points)
        EXPECT_TRUE(points.empty());

    auto owners = assignVertexOwners(mesh.view(), JointGrouping::identity(3), AssignMode::Dominant, 0.5);
    ASSERT_TRUE(owners);
    mesh.indices = {0, 1, 3};
    const auto bad_index = computeSeamPoints(mesh.view(), *owners, JointGrouping::identity(3));
    ASSERT_FALSE(bad_index);
    EXPECT_EQ(bad_index.error().code, "invalid-skin");
    mesh.indices = {0, 1, 2};
    const auto too_few_joints = assignVertexOwners(mesh.view(), JointGrouping::identity(1), AssignMode::Dominant, 0.5);
    ASSERT_FALSE(too_few_joints);
    EXPECT_EQ(too_few_joints.error().kind, ErrorKind::InvalidInput);
    const auto bad_threshold = assignVertexOwners(mesh.view(), JointGrouping::identity(3), AssignMode::Threshold, 0);
    ASSERT_FALSE(bad_threshold);
    EXPECT_EQ(bad_threshold.error().code, "bad-value");
}

TEST(SeamsTest, ACutIsTheSameBitsFromEitherSideAndIsNotGivenBackToTheEndsOwner) {
    // The same edge, stored once as (0 -> 1) and once, by two split vertices, as (3 -> 2) with the ends swapped.
    Skinned mesh;
    mesh.add({0.1, 0.7, 0.3}, {0, 1, 0, 0}, {0.7, 0.3, 0, 0});
    mesh.add({1.3, 0.2, 0.9}, {0, 1, 0, 0}, {0.1, 0.9, 0, 0});
    mesh.add({0.1, 0.7, 0.3}, {0, 1, 0, 0}, {0.7, 0.3, 0, 0});
    mesh.add({1.3, 0.2, 0.9}, {0, 1, 0, 0}, {0.1, 0.9, 0, 0});
    mesh.add({5, 5, 5}, {0, 1, 0, 0}, {1, 0, 0, 0});
    mesh.indices = {0, 1, 4, 3, 2, 4};
    const SeamPoints s = seams(mesh, JointGrouping::identity(2));
    // Edges (0,1), (1,4) and (2,3), (3,4) are cut; (1,4) and (3,4) coincide too.
    ASSERT_EQ(s.points[0].size(), 4u);
    EXPECT_EQ(s.points[0][0], s.points[0][2]);  // bitwise
    EXPECT_EQ(s.points[0][1], s.points[0][3]);

    // Equal weights at an end: the cut is that end. Its owner (joint 0, tie to the lower index) does not get a copy.
    Skinned tie;
    tie.add({0, 0, 0}, {0, 1, 0, 0}, {0.5, 0.5, 0, 0});
    tie.add({1, 0, 0}, {0, 1, 0, 0}, {0.2, 0.8, 0, 0});
    tie.add({0, 1, 0}, {0, 1, 0, 0}, {0.2, 0.8, 0, 0});
    tie.indices = {0, 1, 2};
    const SeamPoints t = seams(tie, JointGrouping::identity(2));
    EXPECT_EQ(t.stats.edge_points, 2u);
    EXPECT_TRUE(t.points[0].empty());
    ASSERT_EQ(t.points[1].size(), 2u);
    EXPECT_EQ(t.points[1][0], (Vec3{0, 0, 0}));
    EXPECT_EQ(t.points[1][1], (Vec3{0, 0, 0}));

    // A cut within 1e-6 of the edge from an end is moved onto it.
    tie.weights[0] = 0.5 + 1e-9;
    tie.weights[1] = 0.5 - 1e-9;
    const SeamPoints near = seams(tie, JointGrouping::identity(2));
    EXPECT_TRUE(near.points[0].empty());
    ASSERT_EQ(near.points[1].size(), 2u);
    EXPECT_EQ(near.points[1][0], (Vec3{0, 0, 0}));
}

TEST(SeamsTest, DominantOwnersFollowThePartitionRules) {
    // Repeated joint slots sum (0.3 + 0.3 beats 0.4); ties go to the lower joint index; zero weights never assign.
    Skinned mesh;
    mesh.add({0, 0, 0}, {1, 2, 1, 0}, {0.3, 0.4, 0.3, 0});
    mesh.add({1, 0, 0}, {2, 1, 0, 0}, {0.5, 0.5, 0, 0});
    mesh.add({0, 1, 0}, {0, 1, 2, 0}, {0, 0, 0, 0});
    mesh.indices = {0, 1, 2};
    auto owners = assignVertexOwners(mesh.view(), JointGrouping::identity(3), AssignMode::Dominant, 0.5);
    ASSERT_TRUE(owners);
    EXPECT_EQ(owners->of(0)[0], 1);
    EXPECT_EQ(owners->of(1)[0], 1);
    EXPECT_TRUE(owners->of(2).empty());
}

}  // namespace
}  // namespace proxycook
