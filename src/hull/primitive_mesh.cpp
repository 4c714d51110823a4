#include <cmath>
#include <vector>

#include "hull/hull.h"
#include "hull/primitives.h"

namespace proxycook {

namespace {

void addBall(std::vector<Vec3>& points, Vec3 centre, double radius) {
    constexpr int kLatitudes = 8, kLongitudes = 16;
    points.push_back(centre + Vec3{0, radius, 0});
    points.push_back(centre - Vec3{0, radius, 0});
    for (int i = 1; i < kLatitudes; ++i) {
        const double polar = M_PI * i / kLatitudes;
        for (int j = 0; j < kLongitudes; ++j) {
            const double azimuth = 2 * M_PI * j / kLongitudes;
            points.push_back(centre + Vec3{std::sin(polar) * std::cos(azimuth), std::cos(polar),
                                           std::sin(polar) * std::sin(azimuth)} *
                                          radius);
        }
    }
}

}  // namespace

Result<ConvexHull> primitiveMeshLocal(const Primitive& shape) {
    std::vector<Vec3> points;
    if (const auto* s = std::get_if<SphereShape>(&shape)) {
        addBall(points, {}, s->radius);
    } else if (const auto* b = std::get_if<BoxShape>(&shape)) {
        for (int corner = 0; corner < 8; ++corner)
            points.push_back({corner & 1 ? b->half_extents.x : -b->half_extents.x,
                              corner & 2 ? b->half_extents.y : -b->half_extents.y,
                              corner & 4 ? b->half_extents.z : -b->half_extents.z});
    } else if (const auto* c = std::get_if<CapsuleShape>(&shape)) {
        addBall(points, {0, c->half_height, 0}, c->radius);
        addBall(points, {0, -c->half_height, 0}, c->radius);
    } else {
        const auto& t = std::get<TaperedCapsuleShape>(shape);
        addBall(points, {0, t.half_height, 0}, t.radius_top);
        addBall(points, {0, -t.half_height, 0}, t.radius_bottom);
    }
    return buildFullHull(points);
}

}  // namespace proxycook
