// The bind-pose overlap search (hull/body_overlap.h): which body pairs touch, overlap or lie within a gap.
#include <gtest/gtest.h>

#include <vector>

#include "hull/body_overlap.h"
#include "hull/box_hull.h"

namespace proxycook {
namespace {

using test::boxHull;

Mat4 translation(Vec3 t) { return composeTrs(t, Quat{}, {1, 1, 1}); }

// A hip cube at the origin, a spine cube on top of it (touching), and an arm box reaching into the hip.
struct Bodies {
    std::vector<ConvexHull> hip{boxHull({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5})};
    std::vector<ConvexHull> spine{boxHull({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5})};
    std::vector<ConvexHull> arm{boxHull({0.25, -0.25, -0.25}, {1.25, 0.25, 0.25})};
    std::vector<OverlapBody> list(bool with_arm, Vec3 spine_at = {0, 1, 0}) const {
        std::vector<OverlapBody> bodies{{hip, nullptr, Mat4{}}, {spine, nullptr, translation(spine_at)}};
        if (with_arm) bodies.push_back({arm, nullptr, Mat4{}});
        return bodies;
    }
};

TEST(BodyOverlap, FindsTouchingAndOverlappingPairsNotAlreadyDisabled) {
    const Bodies b;
    const std::vector<std::pair<int, int>> disabled{{1, 0}};  // either order
    BodyOverlapReport r = findOverlappingBodies(b.list(true), disabled);
    EXPECT_EQ(r.overlapping, (std::vector<std::pair<int, int>>{{0, 2}}));
    EXPECT_EQ(r.pairs_considered, 2);
    EXPECT_EQ(r.pairs_tested, 1);  // arm (y -0.25..0.25) and spine (y 0.5..1.5): the boxes already separate them
    r = findOverlappingBodies(b.list(true), {});
    EXPECT_EQ(r.overlapping, (std::vector<std::pair<int, int>>{{0, 1}, {0, 2}}));
    EXPECT_EQ(r.pairs_considered, 3);
}

TEST(BodyOverlap, GapCatchesNearPairs) {
    const Bodies b;
    const std::vector<OverlapBody> apart = b.list(false, {0, 1.1, 0});  // 0.1 apart
    EXPECT_TRUE(findOverlappingBodies(apart, {}).overlapping.empty());
    EXPECT_TRUE(findOverlappingBodies(apart, {}, 0.05).overlapping.empty());
    EXPECT_EQ(findOverlappingBodies(apart, {}, 0.15).overlapping, (std::vector<std::pair<int, int>>{{0, 1}}));
}

TEST(BodyOverlap, APrimitiveStandsInForItsShapes) {
    // The spine's cube is 0.1 above the hip; a sphere of radius 0.7 about the cube's centre reaches 0.1 into it.
    const Bodies b;
    std::vector<OverlapBody> bodies = b.list(false, {0, 1.1, 0});
    EXPECT_TRUE(findOverlappingBodies(bodies, {}).overlapping.empty());
    Primitive sphere = SphereShape{{0, 0, 0}, 0.7};
    bodies[1].primitive = &sphere;
    EXPECT_EQ(findOverlappingBodies(bodies, {}).overlapping, (std::vector<std::pair<int, int>>{{0, 1}}));
    sphere = SphereShape{{0, 0, 0}, 0.55};  // 0.05 short of the hip's top face
    EXPECT_TRUE(findOverlappingBodies(bodies, {}).overlapping.empty());
}

// The search uses a body's primitive, which is what engines collide (cookScene runs it while a primitive body
// still has its hull): two capsules around thin rods, 0.9 apart along x with radius 0.5, overlap while their rods'
// hulls (0.2 wide) are 0.7 apart, so the pair is found; 1.1 apart it is not. Body 1 sits at its bind pose's
// translation, so the test also maps the primitive to model space.
TEST(BodyOverlap, CapsulesOverlapWhereTheirHullsDoNot) {
    std::vector<Vec3> rod;
    for (int c = 0; c < 8; ++c)
        rod.push_back({c & 1 ? 0.1 : -0.1, c & 2 ? 1.0 : -1.0, c & 4 ? 0.1 : -0.1});
    auto hull = buildFullHull(rod);
    ASSERT_TRUE(hull);
    const std::vector<ConvexHull> shapes{*hull};
    const Primitive capsule = CapsuleShape{{0, 0, 0}, {}, 1.0, 0.5};
    auto bodies = [&](double dx, bool primitives) {
        std::vector<OverlapBody> list(2);
        for (OverlapBody& body : list) {
            body.shapes = shapes;
            if (primitives) body.primitive = &capsule;
        }
        list[1].bind_pose.at(0, 3) = dx;
        return list;
    };
    const std::vector<std::pair<int, int>> pair{{0, 1}};
    EXPECT_EQ(findOverlappingBodies(bodies(0.9, true), {}).overlapping, pair);
    EXPECT_TRUE(findOverlappingBodies(bodies(0.9, false), {}).overlapping.empty());  // the hulls alone: apart
    EXPECT_TRUE(findOverlappingBodies(bodies(1.1, true), {}).overlapping.empty());
    EXPECT_EQ(findOverlappingBodies(bodies(1.1, true), {}, 0.15).overlapping, pair);  // within a 0.15 gap
    // A capsule against a plain hull body: the rod at 0.55 is inside capsule a's radius, at 0.65 outside.
    std::vector<OverlapBody> mixed = bodies(0.55, true);
    mixed[1].primitive = nullptr;
    EXPECT_EQ(findOverlappingBodies(mixed, {}).overlapping, pair);
    mixed[1].bind_pose.at(0, 3) = 0.65;
    EXPECT_TRUE(findOverlappingBodies(mixed, {}).overlapping.empty());
}

TEST(BodyOverlap, MergedPairListsAreSortedNormalisedAndWithoutSelfPairs) {
    const auto merged = mergeBodyPairs(std::vector<std::pair<int, int>>{{1, 0}, {2, 2}},
                                       std::vector<std::pair<int, int>>{{0, 2}, {0, 1}});
    EXPECT_EQ(merged, (std::vector<std::pair<int, int>>{{0, 1}, {0, 2}}));
}

}  // namespace
}  // namespace proxycook
