#include <algorithm>
#include <cmath>
#include <limits>

#include "cook/shape_mode.h"
#include "mass/shape_mass.h"

namespace proxycook {

namespace {

Vec3 unrotate(const Mat3& r, Vec3 u) {
    return {r.rows[0][0] * u.x + r.rows[1][0] * u.y + r.rows[2][0] * u.z,
            r.rows[0][1] * u.x + r.rows[1][1] * u.y + r.rows[2][1] * u.z,
            r.rows[0][2] * u.x + r.rows[1][2] * u.y + r.rows[2][2] * u.z};
}

// A capsule or tapered capsule with no length is the sphere it is (KHR_implicit_shapes wants height > 0).
Primitive normalize(Primitive shape) {
    if (auto* c = std::get_if<CapsuleShape>(&shape); c && !(c->half_height > 0))
        return SphereShape{c->center, c->radius};
    if (auto* t = std::get_if<TaperedCapsuleShape>(&shape); t && !(t->half_height > 0))
        return SphereShape{t->center, std::max(t->radius_top, t->radius_bottom)};
    return shape;
}

}  // namespace

// The largest distance from the shape's surface to the hull H inside it, exactly (shape_mode.h says why). The
// distance to a convex set is convex, so over the shape it peaks at an extreme point: a box corner, or a point on
// one of the (at most two) balls whose hull the round shape is. Over the ball B(c, r) it is r + sd_H(c) (sd_H: the
// signed distance, negative inside, where it is the largest face-plane distance): max over |p - c| <= r of
// dist(p, H) = max over unit v of (v . c + r - h_H(v)) = r - min_v (h_H(v) - v . c), and that least support value of
// H seen from c is minus the distance from c to H when c is outside, its depth below the nearest face inside.
double shapeGap(const Primitive& shape, const ConvexHull& hull) {
    double gap = 0;
    if (const auto* b = std::get_if<BoxShape>(&shape)) {
        const Mat3 r = quatToMatrix(b->rotation);
        for (int corner = 0; corner < 8; ++corner) {
            const Vec3 h = b->half_extents;
            const Vec3 l{corner & 1 ? h.x : -h.x, corner & 2 ? h.y : -h.y, corner & 4 ? h.z : -h.z};
            gap = std::max(gap, distanceToHull(hull, b->center + multiply(r, l)));
        }
        return gap;
    }
    auto ball = [&](Vec3 c, double radius) { gap = std::max(gap, radius + signedDistanceToHull(hull, c)); };
    if (const auto* s = std::get_if<SphereShape>(&shape)) {
        ball(s->center, s->radius);
    } else if (const auto* c = std::get_if<CapsuleShape>(&shape)) {
        const Vec3 axis = multiply(quatToMatrix(c->rotation), Vec3{0, c->half_height, 0});
        ball(c->center + axis, c->radius);
        ball(c->center - axis, c->radius);
    } else {
        const auto& t = std::get<TaperedCapsuleShape>(shape);
        const Vec3 axis = multiply(quatToMatrix(t.rotation), Vec3{0, t.half_height, 0});
        ball(t.center + axis, t.radius_top);
        ball(t.center - axis, t.radius_bottom);
    }
    return gap;
}

const char* shapeModeName(ShapeMode mode) {
    switch (mode) {
        case ShapeMode::Convex:
            return "convex";
        case ShapeMode::Sphere:
            return "sphere";
        case ShapeMode::Box:
            return "box";
        case ShapeMode::Capsule:
            return "capsule";
        case ShapeMode::TaperedCapsule:
            return "tapered-capsule";
        case ShapeMode::Auto:
            return "auto";
    }
    return "convex";
}

std::optional<ShapeMode> parseShapeMode(const std::string& name) {
    for (ShapeMode m : {ShapeMode::Convex, ShapeMode::Sphere, ShapeMode::Box, ShapeMode::Capsule,
                        ShapeMode::TaperedCapsule, ShapeMode::Auto})
        if (name == shapeModeName(m)) return m;
    return std::nullopt;
}

Vec3 primitiveSupport(const Primitive& shape, Vec3 u) {
    if (const auto* s = std::get_if<SphereShape>(&shape)) return s->center + u * s->radius;
    if (const auto* b = std::get_if<BoxShape>(&shape)) {
        const Mat3 r = quatToMatrix(b->rotation);
        const Vec3 l = unrotate(r, u);
        const Vec3 h = b->half_extents;
        return b->center + multiply(r, Vec3{l.x >= 0 ? h.x : -h.x, l.y >= 0 ? h.y : -h.y, l.z >= 0 ? h.z : -h.z});
    }
    if (const auto* c = std::get_if<CapsuleShape>(&shape)) {
        const Mat3 r = quatToMatrix(c->rotation);
        const double y = unrotate(r, u).y >= 0 ? c->half_height : -c->half_height;
        return c->center + multiply(r, Vec3{0, y, 0}) + u * c->radius;
    }
    const auto& t = std::get<TaperedCapsuleShape>(shape);
    const Mat3 r = quatToMatrix(t.rotation);
    const Vec3 top = t.center + multiply(r, Vec3{0, t.half_height, 0});
    const Vec3 bottom = t.center + multiply(r, Vec3{0, -t.half_height, 0});
    // The support function of the hull of two balls is the larger of the two balls' (ties: the top one).
    if (dot(top, u) + t.radius_top >= dot(bottom, u) + t.radius_bottom) return top + u * t.radius_top;
    return bottom + u * t.radius_bottom;
}

std::optional<BodyPrimitive> fitBodyPrimitive(ShapeMode mode, const std::vector<Vec3>& points,
                                              const ConvexHull& full_hull, double full_hull_volume,
                                              std::optional<Vec3> preferred_axis, double density,
                                              const MetricFrame& metric, double auto_max_excess,
                                              std::vector<Warning>& warnings) {
    if (mode == ShapeMode::Convex) return std::nullopt;
    if (!shapeKeepsTypeInMetres(metric)) {
        warnings.push_back(
            {"shape-fallback", std::string("--shape ") + shapeModeName(mode) +
                                   ": the joint's world transform stretches non-uniformly (more than 1e-6; a "
                                   "primitive would become an ellipsoid in metres); kept the convex "
                                   "hull"});
        return std::nullopt;
    }
    PrimitiveFitOptions options;
    options.preferred_axis = preferred_axis;
    options.full_hull = &full_hull;
    std::vector<PrimitiveType> types;
    switch (mode) {
        case ShapeMode::Sphere:
            types = {PrimitiveType::Sphere};
            break;
        case ShapeMode::Box:
            types = {PrimitiveType::Box};
            break;
        case ShapeMode::Capsule:
            types = {PrimitiveType::Capsule};
            break;
        case ShapeMode::TaperedCapsule:
            types = {PrimitiveType::TaperedCapsule};
            break;
        default:
            types = {PrimitiveType::Sphere, PrimitiveType::Box, PrimitiveType::Capsule, PrimitiveType::TaperedCapsule};
    }
    std::optional<Primitive> best;
    double best_volume = std::numeric_limits<double>::infinity();
    for (PrimitiveType type : types) {
        auto fit = fitPrimitive(type, points, options);
        if (!fit) {
            warnings.push_back({"shape-fallback", std::string("the ") + primitiveTypeName(type) + " fit failed (" +
                                                      fit.error().what + "); kept the convex hull"});
            return std::nullopt;
        }
        const Primitive shape = normalize(*fit);
        const double volume = primitiveVolume(shape);
        if (volume < best_volume) best_volume = volume, best = shape;  // ties keep the earlier type
    }
    if (mode == ShapeMode::Auto && !(best_volume <= auto_max_excess * full_hull_volume)) {
        char ratio[64];
        std::snprintf(ratio, sizeof ratio, "%.3g", best_volume / full_hull_volume);
        warnings.push_back({"shape-fallback", std::string("--shape auto: the tightest primitive (") +
                                                  primitiveTypeName(primitiveType(*best)) + ") has " + ratio +
                                                  " times the full hull's volume, above --auto-max-excess; kept "
                                                  "the convex hull"});
        return std::nullopt;
    }
    auto mass = computeShapeMassMetric(*best, density, metric);
    if (!mass) {
        warnings.push_back({"shape-fallback", std::string("the ") + primitiveTypeName(primitiveType(*best)) +
                                                  " has no mass (" + mass.error().what + "); kept the convex hull"});
        return std::nullopt;
    }
    BodyPrimitive result{*best, *mass, 0};
    result.gap = shapeGap(*best, full_hull);
    return result;
}

}  // namespace proxycook
