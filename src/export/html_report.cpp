// export: the HTML report (see html_report.h). Plain string building; every SVG coordinate is in pixels of a
// kViewSize square with one decimal, so the page stays small and its bytes do not depend on the platform.
#include "export/html_report.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <set>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

namespace proxycook {

namespace {

constexpr double kViewSize = 350;   // px: each view is a square SVG of this size
constexpr double kViewMargin = 24;  // px kept free around the drawing for the labels and the scale bar
// A drawn point is red when it lies above a plane of every shape by more than this times the body's diagonal
// (a display threshold only; the table's count is the cook's own quality record).
constexpr double kOutsideRelTolerance = 1e-6;
// Centre-of-mass coordinates below this times the body's diagonal are shown as 0 (rounding noise of an exact 0).
constexpr double kShowAsZeroRel = 1e-12;

struct ViewAxes {
    int u;  // model axis drawn to the right
    int v;  // model axis drawn upwards
    const char* name;
    const char* u_name;
    const char* v_name;
};
constexpr std::array<ViewAxes, 3> kViews{{{0, 1, "XY", "x", "y"}, {0, 2, "XZ", "x", "z"}, {1, 2, "YZ", "y", "z"}}};

std::string formatChars(double value, std::chars_format format, int precision) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, format, precision);
    std::string s(buffer, result.ptr);
    if (s == "-0" || s == "-0.0") s.erase(0, 1);
    return s;
}

// Pixel coordinate, one decimal.
std::string px(double value) { return formatChars(value, std::chars_format::fixed, 1); }

// A number for people: 6 significant digits.
std::string num(double value) { return formatChars(value, std::chars_format::general, 6); }

// The exact value (shortest round trip), for settings.
std::string exact(double value) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

// One component per line, so the table stays narrow.
std::string vec3Cell(Vec3 v) { return num(v.x) + "<br>" + num(v.y) + "<br>" + num(v.z); }

std::string settingText(const SettingValue& value) {
    return std::visit(
        [](const auto& v) -> std::string {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, std::nullptr_t>) {
                return "null";
            } else if constexpr (std::is_same_v<T, bool>) {
                return v ? "true" : "false";
            } else if constexpr (std::is_same_v<T, int64_t>) {
                return std::to_string(v);
            } else if constexpr (std::is_same_v<T, double>) {
                return exact(v);
            } else {
                return v.empty() ? std::string("\"\"") : v;
            }
        },
        value);
}

// "node N 'NAME'": how every stage's messages name a joint (src/skin/bones.cpp describeJoint, cook.cpp).
std::string bodyTag(const ProxyBody& body) { return "node " + std::to_string(body.node) + " '" + body.name + "'"; }

using Point2 = std::array<double, 2>;

// Andrew's monotone chain; counter-clockwise in the coordinates given, collinear points dropped. Sorting the
// coordinates themselves makes the result independent of the input order.
std::vector<Point2> convexHull2d(std::vector<Point2> points) {
    std::sort(points.begin(), points.end());
    points.erase(std::unique(points.begin(), points.end()), points.end());
    if (points.size() < 3) return points;
    auto cross = [](const Point2& o, const Point2& a, const Point2& b) {
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
    std::vector<Point2> hull(2 * points.size());
    size_t k = 0;
    for (const Point2& p : points) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0)
            --k;
        hull[k++] = p;
    }
    for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
        while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0)
            --k;
        hull[k++] = points[i];
    }
    hull.resize(k - 1);
    return hull;
}

// The largest 1, 2 or 5 times a power of ten not above `limit` (> 0).
double niceLength(double limit) {
    const double power = std::pow(10.0, std::floor(std::log10(limit)));
    for (double step : {5.0, 2.0, 1.0}) {
        if (step * power <= limit) return step * power;
    }
    return power;
}

bool isOutside(const ProxyBody& body, Vec3 p, double tolerance) {
    if (body.primitive) return primitiveSignedDistance(*body.primitive, p) > tolerance;  // the exact shape
    if (body.shapes.empty()) return false;
    for (const ConvexHull& shape : body.shapes) {
        bool above_some_plane = false;
        for (const Plane& plane : shape.planes) {
            if (plane.distance(p) > tolerance) {
                above_some_plane = true;
                break;
            }
        }
        if (!above_some_plane) return false;  // inside (or on) this shape
    }
    return true;
}

// The three SVG views of one body.
// `stride` receives k: every k-th point is drawn.
// A ragdoll joint's limits drawn in the child body's frame: the swing cone (apex at the pivot, about the twist axis,
// column 0 of the joint frame; the circle of directions at the swing angle, at a length of `reach`, and four of its
// generators; with per-axis swing limits instead the boundary of the swing region and the generators to its four
// corners, see jointLimitPolylines) and the twist arc (from twist min to max about the twist axis, measured from swing
// axis 1, at half the reach, with its two end radii). Polylines in model units; the views project them like the hull.
struct JointLimitLines {
    std::vector<std::vector<Vec3>> cone, twist;
};

JointLimitLines jointLimitPolylines(const ProxyJoint& joint, double reach) {
    const Mat4 frame = composeTrs(joint.pivot_in_child, joint.frame_in_child, {1, 1, 1});
    auto at = [&](double along, double across, double angle) {
        return transformPoint(frame, {along, across * std::cos(angle), across * std::sin(angle)});
    };
    constexpr int kSegments = 48;
    constexpr double kPi = 3.14159265358979323846;
    JointLimitLines lines;
    if (joint.swing_axes) {
        // Per-axis swing: the region of directions Rz(a2) Ry(a1) e_0 (frame axes) for (a1, a2) in the rectangle
        // [swing1_min, swing1_max] x [swing2_min, swing2_max]; that rotation's KHR 1D metrics about axes 1 and 2
        // are exactly a1 and a2. Its boundary at `reach` and the generators to its four corners.
        auto direction = [&](double a1, double a2) {
            const Vec3 d{std::cos(a2) * std::cos(a1), std::sin(a2) * std::cos(a1), -std::sin(a1)};
            return transformPoint(frame, d * reach);
        };
        const double c1[4] = {joint.swing1_min, joint.swing1_max, joint.swing1_max, joint.swing1_min};
        const double c2[4] = {joint.swing2_min, joint.swing2_min, joint.swing2_max, joint.swing2_max};
        std::vector<Vec3> boundary;
        for (int k = 0; k < 4; ++k)
            for (int i = 0; i < kSegments; ++i) {
                const double u = double(i) / kSegments;
                boundary.push_back(
                    direction(c1[k] + (c1[(k + 1) % 4] - c1[k]) * u, c2[k] + (c2[(k + 1) % 4] - c2[k]) * u));
            }
        boundary.push_back(boundary.front());
        lines.cone.push_back(std::move(boundary));
        for (int k = 0; k < 4; ++k)
            lines.cone.push_back({joint.pivot_in_child, direction(c1[k], c2[k])});
    }
    const double along = reach * std::cos(joint.swing), across = reach * std::sin(joint.swing);
    if (!joint.swing_axes) {
        std::vector<Vec3> circle;
        for (int i = 0; i <= kSegments; ++i)
            circle.push_back(at(along, across, 2 * kPi * i / kSegments));
        lines.cone.push_back(std::move(circle));
        for (int k = 0; k < 4; ++k)
            lines.cone.push_back({joint.pivot_in_child, at(along, across, kPi / 2 * k)});
    }
    const double radius = 0.5 * reach;
    std::vector<Vec3> arc;
    for (int i = 0; i <= kSegments; ++i)
        arc.push_back(at(0, radius, joint.twist_min + (joint.twist_max - joint.twist_min) * i / kSegments));
    lines.twist.push_back({joint.pivot_in_child, arc.front()});
    lines.twist.push_back({joint.pivot_in_child, arc.back()});
    lines.twist.push_back(std::move(arc));
    return lines;
}

std::string renderViews(const ProxyBody& body, const std::vector<Vec3>& points, const ProxyJoint* joint,
                        size_t& stride) {
    Aabb box;
    for (const Vec3& p : points)
        box.add(p);
    for (const ConvexHull& shape : body.shapes) {
        for (const Vec3& v : shape.vertices)
            box.add(v);
    }
    if (box.empty()) box.add({0, 0, 0});
    const Vec3 centre = box.center();
    const Vec3 extent = box.extent();
    double largest = std::max({extent.x, extent.y, extent.z});
    if (!(largest > 0)) largest = 1;                               // a single point: any scale will do
    const double scale = (kViewSize - 2 * kViewMargin) / largest;  // px per model unit, shared by the views
    const double tolerance = kOutsideRelTolerance * box.diagonal();

    // Every k-th point, k = ceil(n / limit): deterministic and spread over the whole input order.
    stride = std::max<size_t>(1, (points.size() + kMaxReportPointsPerView - 1) / kMaxReportPointsPerView);
    std::vector<Vec3> drawn;
    std::vector<bool> outside;
    for (size_t i = 0; i < points.size(); i += stride) {
        drawn.push_back(points[i]);
        outside.push_back(isOutside(body, points[i], tolerance));
    }

    // Undirected hull edges, each once, in (shape, smaller index, larger index) order.
    std::vector<std::set<std::pair<int, int>>> edges(body.shapes.size());
    for (size_t s = 0; s < body.shapes.size(); ++s) {
        for (const std::vector<int>& face : body.shapes[s].faces) {
            for (size_t i = 0; i < face.size(); ++i) {
                const int a = face[i], b = face[(i + 1) % face.size()];
                edges[s].insert({std::min(a, b), std::max(a, b)});
            }
        }
    }

    // Scale bar: a round length of at most 30% of the drawing width.
    const double bar_length = niceLength(0.3 * largest);
    const double bar_px = bar_length * scale;

    // The joint to the parent (ragdolls): its swing cone and twist arc, at 40% of the body's largest extent, drawn
    // in every view.
    const JointLimitLines joint_lines = joint ? jointLimitPolylines(*joint, 0.4 * largest) : JointLimitLines{};

    const std::string size = px(kViewSize);
    std::string out;
    for (const ViewAxes& view : kViews) {
        auto sx = [&](Vec3 p) { return kViewSize / 2 + (p[view.u] - centre[view.u]) * scale; };
        auto sy = [&](Vec3 p) { return kViewSize / 2 - (p[view.v] - centre[view.v]) * scale; };
        out += "<svg class=\"view\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + size + " " + size +
               "\" width=\"" + size + "\" height=\"" + size + "\" role=\"img\" aria-label=\"";
        out += std::string(view.name) + " view of " + escapeHtml(body.name) + "\">\n";
        out += "<rect class=\"frame\" x=\"0.5\" y=\"0.5\" width=\"" + px(kViewSize - 1) + "\" height=\"" +
               px(kViewSize - 1) + "\" rx=\"6\"/>\n";

        std::vector<std::string> silhouettes;
        for (const ConvexHull& shape : body.shapes) {
            std::vector<Point2> projected;
            for (const Vec3& v : shape.vertices)
                projected.push_back({sx(v), sy(v)});
            std::string list;
            for (const Point2& q : convexHull2d(std::move(projected))) {
                if (!list.empty()) list += ' ';
                list += px(q[0]) + "," + px(q[1]);
            }
            silhouettes.push_back(std::move(list));
        }
        for (const std::string& s : silhouettes)
            out += "<polygon class=\"sil-fill\" points=\"" + s + "\"/>\n";

        std::string edge_path;
        for (size_t s = 0; s < body.shapes.size(); ++s) {
            const std::vector<Vec3>& v = body.shapes[s].vertices;
            for (const auto& [a, b] : edges[s]) {
                if (a < 0 || b < 0 || static_cast<size_t>(a) >= v.size() || static_cast<size_t>(b) >= v.size()) {
                    continue;  // a malformed face index draws nothing; validate reports it
                }
                const Vec3 p = v[static_cast<size_t>(a)], q = v[static_cast<size_t>(b)];
                edge_path += "M" + px(sx(p)) + " " + px(sy(p)) + "L" + px(sx(q)) + " " + px(sy(q));
            }
        }
        if (!edge_path.empty()) out += "<path class=\"edges\" d=\"" + edge_path + "\"/>\n";

        // The outline goes under the dots: points on the hull (its vertices) stay visible.
        for (const std::string& s : silhouettes)
            out += "<polygon class=\"sil\" points=\"" + s + "\"/>\n";

        // Dots are zero-length subpaths with round caps: one element for all points of a view. Few points get
        // bigger dots.
        std::string inside_path, outside_path;
        for (size_t i = 0; i < drawn.size(); ++i) {
            (outside[i] ? outside_path : inside_path) += "M" + px(sx(drawn[i])) + " " + px(sy(drawn[i])) + "h0";
        }
        const double dot = drawn.size() < 100 ? 5 : (drawn.size() < 500 ? 3.2 : 2.2);
        if (!inside_path.empty()) {
            out += "<path class=\"pts\" style=\"stroke-width:" + px(dot) + "\" d=\"" + inside_path + "\"/>\n";
        }
        if (!outside_path.empty()) {
            out += "<path class=\"out\" style=\"stroke-width:" + px(dot + 1.4) + "\" d=\"" + outside_path + "\"/>\n";
        }

        if (joint) {
            for (const auto& [name, lines] : {std::pair{"cone", &joint_lines.cone}, {"twist", &joint_lines.twist}}) {
                std::string path;
                for (const std::vector<Vec3>& line : *lines)
                    for (size_t k = 0; k < line.size(); ++k)
                        path += (k ? "L" : "M") + px(sx(line[k])) + " " + px(sy(line[k]));
                out += std::string("<path class=\"") + name + "\" d=\"" + path + "\"/>\n";
            }
        }

        const Vec3 origin{0, 0, 0};
        const double ox = sx(origin), oy = sy(origin);
        if (ox >= 0 && ox <= kViewSize && oy >= 0 && oy <= kViewSize) {
            out += "<path class=\"origin\" d=\"M" + px(ox - 6) + " " + px(oy) + "h12M" + px(ox) + " " + px(oy - 6) +
                   "v12\"/>\n";
        }

        // Axis cross in the bottom-left corner: u to the right, v upwards.
        const std::string base = px(kViewSize - 12);
        out += "<path class=\"axes\" d=\"M12 " + base + "h26M12 " + base + "v-26M34 " + px(kViewSize - 15) +
               "l4 3-4 3M9 " + px(kViewSize - 34) + "l3-4 3 4\"/>\n";
        out += "<text class=\"axis\" x=\"42\" y=\"" + px(kViewSize - 8) + "\">" + std::string(view.u_name) + "</text>";
        out +=
            "<text class=\"axis\" x=\"8\" y=\"" + px(kViewSize - 43) + "\">" + std::string(view.v_name) + "</text>\n";
        out += "<text class=\"vname\" x=\"12\" y=\"21\">" + std::string(view.name) + "</text>\n";
        const double bar_right = kViewSize - 12, bar_y = kViewSize - 10;
        out += "<path class=\"bar\" d=\"M" + px(bar_right - bar_px) + " " + px(bar_y - 4) + "v4H" + px(bar_right) +
               "v-4\"/>";
        out += "<text class=\"bar\" x=\"" + px(bar_right - bar_px / 2) + "\" y=\"" + px(bar_y - 7) +
               "\" text-anchor=\"middle\">" + num(bar_length) + "</text>\n";
        out += "</svg>\n";
    }
    return out;
}

constexpr const char* kStyle = R"CSS(
:root { color-scheme: light; }
* { box-sizing: border-box; }
body { margin: 0; background: #f4f6f8; color: #1f2933; font: 14px/1.45 system-ui, -apple-system, "Segoe UI", Roboto,
  "Helvetica Neue", Arial, sans-serif; }
main { max-width: 1160px; margin: 0 auto; padding: 20px 16px 40px; }
header.doc { background: #1f2933; color: #f5f7fa; padding: 18px 0 16px; }
header.doc .inner { max-width: 1160px; margin: 0 auto; padding: 0 16px; }
h1 { font-size: 22px; margin: 0 0 4px; font-weight: 600; }
h1 .file { color: #9fd3ff; font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, monospace; }
.meta { margin: 0; color: #cbd2d9; font-size: 13px; }
.meta code { color: #e4e7eb; }
h2 { font-size: 17px; margin: 0 0 6px; font-weight: 600; }
h2 .idx { display: inline-block; min-width: 26px; padding: 0 6px; margin-right: 6px; border-radius: 4px;
  background: #1f2933; color: #fff; font-size: 13px; text-align: center; vertical-align: 2px; }
code { font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, monospace; font-size: 12.5px; }
.panel { background: #fff; border: 1px solid #d9dee3; border-radius: 8px; padding: 14px 16px; margin: 0 0 18px;
  overflow-x: auto; }
.panel > h2 { font-size: 15px; color: #3e4c59; }
dl.settings { display: grid; grid-template-columns: repeat(auto-fill, minmax(250px, 1fr)); gap: 2px 18px; margin: 0; }
dl.settings div { display: flex; gap: 8px; min-width: 0; border-bottom: 1px dotted #e4e7eb; padding: 2px 0; }
dl.settings dt { color: #616e7c; }
dl.settings dd { margin: 0 0 0 auto; font-family: ui-monospace, Menlo, Consolas, monospace; font-size: 12.5px;
  overflow-wrap: anywhere; text-align: right; }
table.bodies { width: 100%; border-collapse: collapse; font-size: 13px; }
table.bodies th { text-align: left; font-weight: 600; color: #3e4c59; background: #eef1f4; padding: 6px 6px;
  border-bottom: 2px solid #cbd2d9; white-space: nowrap; vertical-align: bottom; }
table.bodies th .sub { font-weight: 400; }
table.bodies td { padding: 6px 6px; border-bottom: 1px solid #e4e7eb; vertical-align: top; }
table.bodies tbody tr:nth-child(even) td { background: #fafbfc; }
table.bodies td.n { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.bodies td.v { font-variant-numeric: tabular-nums; white-space: nowrap; font-size: 12.5px; text-align: right; }
table.bodies th.v { text-align: right; }
table.bodies td.w { min-width: 220px; }
table.bodies td.b { min-width: 140px; max-width: 220px; overflow-wrap: break-word; }
table.bodies .sub a { font-weight: 400; }
table.bodies th.n { text-align: right; }
table.bodies a { color: #0b69a3; text-decoration: none; font-weight: 600; }
.sub { color: #7b8794; font-size: 12px; }
.bad { color: #c62828; font-weight: 600; }
.none { color: #9aa5b1; }
ul.warn { margin: 0; padding: 0; list-style: none; }
ul.warn li { margin: 0 0 3px; font-size: 12px; color: #8d5a00; }
ul.warn code { background: #fff3d6; color: #7a4d00; border-radius: 3px; padding: 0 4px; font-size: 11.5px; }
.legend { display: flex; flex-wrap: wrap; gap: 6px 20px; margin: 10px 0 0; color: #52606d; font-size: 12.5px; }
.legend span::before { content: ""; display: inline-block; width: 12px; height: 12px; margin-right: 6px;
  vertical-align: -2px; border-radius: 2px; }
.legend .l-pts::before { background: #37474f; border-radius: 50%; width: 7px; height: 7px; vertical-align: 1px; }
.legend .l-out::before { background: #d32f2f; border-radius: 50%; width: 8px; height: 8px; vertical-align: 1px; }
.legend .l-sil::before { background: rgba(25, 118, 210, 0.12); border: 2px solid #1565c0; }
.legend .l-edge::before { height: 0; border-top: 1.5px solid rgba(25, 118, 210, 0.5); vertical-align: 3px; }
.legend .l-org::before { width: 12px; height: 12px; background:
  linear-gradient(#ef6c00, #ef6c00) center / 12px 2px no-repeat, linear-gradient(#ef6c00, #ef6c00) center / 2px 12px no-repeat; }
section.body { background: #fff; border: 1px solid #d9dee3; border-radius: 8px; padding: 14px 16px 16px;
  margin: 0 0 18px; break-inside: avoid; }
.facts { margin: 0 0 10px; color: #52606d; font-size: 13px; }
.views { display: flex; flex-wrap: wrap; gap: 12px; }
svg.view { display: block; background: #fbfcfd; }
svg .frame { fill: none; stroke: #d9dee3; }
svg .sil-fill { fill: rgba(25, 118, 210, 0.10); stroke: none; }
svg .sil { fill: none; stroke: #1565c0; stroke-width: 1.6; stroke-linejoin: round; }
svg .edges { fill: none; stroke: rgba(25, 118, 210, 0.38); stroke-width: 0.8; }
svg .pts { fill: none; stroke: #37474f; stroke-width: 2.2; stroke-linecap: round; }
svg .out { fill: none; stroke: #d32f2f; stroke-width: 3.4; stroke-linecap: round; }
svg .origin { fill: none; stroke: #ef6c00; stroke-width: 1.6; }
svg .cone { fill: none; stroke: #2e7d32; stroke-width: 1.3; stroke-linejoin: round; }
svg .twist { fill: none; stroke: #8e24aa; stroke-width: 1.6; stroke-linejoin: round; }
.legend .l-cone::before { height: 0; border-top: 2px solid #2e7d32; vertical-align: 3px; }
.legend .l-twist::before { height: 0; border-top: 2px solid #8e24aa; vertical-align: 3px; }
svg .axes { fill: none; stroke: #7b8794; stroke-width: 1.2; }
svg text { font: 11px system-ui, -apple-system, "Segoe UI", Roboto, Arial, sans-serif; fill: #616e7c; }
svg text.vname { font-weight: 700; font-size: 12px; fill: #3e4c59; }
svg path.bar { fill: none; stroke: #52606d; stroke-width: 1.2; }
)CSS";

Status checkFinite(const ProxyDocument& document, const std::vector<std::vector<Vec3>>& body_points) {
    for (size_t i = 0; i < document.bodies.size(); ++i) {
        const ProxyBody& body = document.bodies[i];
        bool finite = true;
        for (const Vec3& p : body_points[i])
            finite = finite && isFinite(p);
        for (const ConvexHull& shape : body.shapes) {
            for (const Vec3& v : shape.vertices)
                finite = finite && isFinite(v);
            for (const Plane& plane : shape.planes)
                finite = finite && isFinite(plane.normal) && std::isfinite(plane.d);
        }
        const MassProperties& m = body.mass;
        finite = finite && std::isfinite(m.volume) && std::isfinite(m.mass) && isFinite(m.center_of_mass) &&
                 isFinite(m.principal_moments) && std::isfinite(body.quality.max_outside_distance) &&
                 std::isfinite(body.quality.full_hull_volume);
        if (!finite) {
            return makeError(ErrorKind::Processing, "", "body " + std::to_string(i) + " '" + body.name + "'",
                             "a point, hull or mass value is not finite; no report written", "non-finite");
        }
    }
    return Ok{};
}

}  // namespace

std::string escapeHtml(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
        const auto byte = static_cast<unsigned char>(c);
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                if ((byte < 0x20 && c != '\t' && c != '\n' && c != '\r') || byte == 0x7f) {
                    out += "&#xFFFD;";  // not allowed in HTML text
                } else {
                    out += c;
                }
        }
    }
    return out;
}

namespace {

// A --shape primitive is drawn by the outline of its display mesh (hull/primitives.h primitiveMeshLocal, mapped
// into the joint frame); the outside test above uses the exact shape.
ProxyDocument withPrimitiveOutlines(const ProxyDocument& document) {
    ProxyDocument copy = document;
    for (ProxyBody& body : copy.bodies) {
        if (!body.primitive || !body.shapes.empty()) continue;
        auto mesh = primitiveMeshLocal(*body.primitive);
        if (!mesh) continue;
        Vec3 center;
        Quat rotation;
        std::visit(
            [&](const auto& p) {
                center = p.center;
                if constexpr (!std::is_same_v<std::decay_t<decltype(p)>, SphereShape>) rotation = p.rotation;
            },
            *body.primitive);
        const Mat4 frame = composeTrs(center, rotation, {1, 1, 1});
        for (Vec3& v : mesh->vertices)
            v = transformPoint(frame, v);
        if (auto placed = buildFullHull(mesh->vertices)) body.shapes.push_back(std::move(*placed));
    }
    return copy;
}

}  // namespace

Result<std::string> renderHtmlReport(const ProxyDocument& document_in,
                                     const std::vector<std::vector<Vec3>>& body_points) {
    const ProxyDocument document = withPrimitiveOutlines(document_in);
    if (body_points.size() != document.bodies.size()) {
        return makeError(ErrorKind::Processing, document.source_file, "",
                         "report: " + std::to_string(body_points.size()) + " point sets for " +
                             std::to_string(document.bodies.size()) + " bodies",
                         "report-mismatch");
    }
    if (Status finite = checkFinite(document, body_points); !finite) {
        Error error = finite.error();
        error.file = document.source_file;
        return error;
    }

    // Warnings by body (a warning naming several bodies is listed with each), and those naming none.
    const size_t body_count = document.bodies.size();
    std::vector<std::vector<const Warning*>> body_warnings(body_count);
    std::vector<const Warning*> other_warnings;
    for (const Warning& w : document.warnings) {
        bool placed = false;
        for (size_t i = 0; i < body_count; ++i) {
            if (w.message.find(bodyTag(document.bodies[i])) != std::string::npos) {
                body_warnings[i].push_back(&w);
                placed = true;
            }
        }
        if (!placed) other_warnings.push_back(&w);
    }
    auto warningItem = [](const Warning& w) {
        return "<li><code>" + escapeHtml(w.code) + "</code> " + escapeHtml(w.message) + "</li>";
    };

    const std::string file = escapeHtml(document.source_file);
    std::string html;
    html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
    html += "<meta name=\"generator\" content=\"" + escapeHtml(document.generator) + "\">\n";
    html += "<title>proxycook report: " + file + "</title>\n<style>" + std::string(kStyle) + "</style>\n</head>\n";
    html += "<body>\n<header class=\"doc\"><div class=\"inner\">\n";
    html += "<h1>Collision proxies of <span class=\"file\">" + file + "</span></h1>\n";
    html += "<p class=\"meta\">" + std::to_string(body_count) + (body_count == 1 ? " body" : " bodies") + " &middot; " +
            std::to_string(document.disabled_collisions.size()) + " disabled collision pairs &middot; " +
            std::to_string(document.warnings.size()) + " warnings &middot; generated by <code>" +
            escapeHtml(document.generator) + "</code></p>\n";
    html += "<p class=\"meta\">source SHA-256 <code>" + escapeHtml(document.source_sha256) + "</code></p>\n";
    html += "</div></header>\n<main>\n";

    html += "<section class=\"panel\"><h2>Settings</h2>\n<dl class=\"settings\">\n";
    for (const auto& [key, value] : document.settings) {
        html += "<div><dt>" + escapeHtml(key) + "</dt><dd>" + escapeHtml(settingText(value)) + "</dd></div>\n";
    }
    html += "</dl>\n";
    if (!other_warnings.empty()) {
        html += "<h2 style=\"margin-top:12px\">Warnings</h2>\n<ul class=\"warn\">\n";
        for (const Warning* w : other_warnings)
            html += warningItem(*w) + "\n";
        html += "</ul>\n";
    }
    html += "</section>\n";

    html += "<section class=\"panel\"><h2>Bodies</h2>\n<table class=\"bodies\">\n<thead><tr>";
    // Units under each heading: u is the input's length unit (glTF: metre).
    html +=
        "<th class=\"n\">#</th><th>body</th><th class=\"n\">points</th>"
        "<th class=\"n\">hull<div class=\"sub\">vertices / faces</div></th>"
        "<th class=\"n\">volume<div class=\"sub\">joint units&sup3;</div></th>"
        "<th class=\"n\">mass<div class=\"sub\">kg</div></th>"
        "<th class=\"v\">centre of mass<div class=\"sub\">u, joint frame</div></th>"
        "<th class=\"v\">principal moments<div class=\"sub\">kg&middot;m&sup2;, ascending</div></th>"
        "<th class=\"n\">outside<div class=\"sub\">points</div></th><th>warnings</th></tr></thead>\n<tbody>\n";
    for (size_t i = 0; i < body_count; ++i) {
        const ProxyBody& body = document.bodies[i];
        const std::string index = std::to_string(i);
        std::string parent = "none";
        if (body.parent >= 0 && static_cast<size_t>(body.parent) < body_count) {
            parent = "<a href=\"#body-" + std::to_string(body.parent) + "\">" +
                     escapeHtml(document.bodies[static_cast<size_t>(body.parent)].name) + "</a>";
        }
        Aabb box;
        for (const ConvexHull& shape : body.shapes) {
            for (const Vec3& v : shape.vertices)
                box.add(v);
        }
        Vec3 com = body.mass.center_of_mass;
        for (int k = 0; k < 3; ++k) {
            if (std::fabs(com[k]) < kShowAsZeroRel * box.diagonal()) com[k] = 0;
        }
        std::string outside = "0";
        if (body.quality.points_outside > 0) {
            outside = "<span class=\"bad\">" + std::to_string(body.quality.points_outside) +
                      "</span><div class=\"sub\">max " + num(body.quality.max_outside_distance) + "</div>";
        }
        std::string warnings = "<span class=\"none\">&mdash;</span>";
        if (!body_warnings[i].empty()) {
            warnings = "<ul class=\"warn\">";
            for (const Warning* w : body_warnings[i])
                warnings += warningItem(*w);
            warnings += "</ul>";
        }
        html += "<tr id=\"row-" + index + "\"><td class=\"n\">" + index + "</td><td class=\"b\"><a href=\"#body-" +
                index + "\">" + escapeHtml(body.name) + "</a><div class=\"sub\">node " + std::to_string(body.node) +
                " &middot; skin " + std::to_string(body.skin) + " joint " + std::to_string(body.joint) + "<br>parent " +
                parent + "</div></td><td class=\"n\">" + std::to_string(body.quality.points) + "</td><td class=\"n\">" +
                std::to_string(body.quality.hull_vertices) + " / " + std::to_string(body.quality.hull_faces) +
                "</td><td class=\"n\">" + num(body.mass.volume) + "</td><td class=\"n\">" + num(body.mass.mass) +
                "</td><td class=\"v\">" + vec3Cell(com) + "</td><td class=\"v\">" +
                vec3Cell(body.mass.principal_moments) + "</td><td class=\"n\">" + outside + "</td><td class=\"w\">" +
                warnings + "</td></tr>\n";
    }
    html += "</tbody>\n</table>\n";
    html +=
        "<div class=\"legend\"><span class=\"l-pts\">points (joint frame)</span><span class=\"l-out\">points "
        "outside the hull</span><span class=\"l-sil\">hull silhouette</span><span class=\"l-edge\">hull "
        "edges</span><span class=\"l-org\">joint origin</span>" +
        std::string(document.joints.empty() ? ""
                                            : "<span class=\"l-cone\">joint swing cone (at the pivot, about the twist "
                                              "axis)</span><span class=\"l-twist\">joint twist range</span>") +
        "<span>views share one scale per body; "
        "units of the input (glTF: metres)</span></div>\n";
    html += "</section>\n";
    html += renderCoverageSection(document);

    std::vector<const ProxyJoint*> joint_of(body_count, nullptr);  // the joint whose child each body is
    for (const ProxyJoint& joint : document.joints)
        if (joint.child >= 0 && static_cast<size_t>(joint.child) < body_count)
            joint_of[static_cast<size_t>(joint.child)] = &joint;
    for (size_t i = 0; i < body_count; ++i) {
        const ProxyBody& body = document.bodies[i];
        const std::vector<Vec3>& points = body_points[i];
        size_t stride = 1;
        const std::string views = renderViews(body, points, joint_of[i], stride);
        std::string merged;
        for (int node : body.merged_nodes)
            merged += (merged.empty() ? "" : ", ") + std::to_string(node);
        html += "<section class=\"body\" id=\"body-" + std::to_string(i) + "\">\n<h2><span class=\"idx\">" +
                std::to_string(i) + "</span>" + escapeHtml(body.name) + "</h2>\n<p class=\"facts\">node " +
                std::to_string(body.node) + " &middot; skin " + std::to_string(body.skin) + " joint " +
                std::to_string(body.joint);
        if (!merged.empty()) html += " &middot; merged nodes " + merged;
        html += " &middot; " + std::to_string(points.size()) + " points";
        if (stride > 1) {
            html += " (1 in " + std::to_string(stride) +
                    " drawn: " + std::to_string((points.size() + stride - 1) / stride) + ")";
        }
        html += " &middot; hull " + std::to_string(body.quality.hull_vertices) + " vertices, " +
                std::to_string(body.quality.hull_faces) + " faces &middot; volume " + num(body.mass.volume);
        if (body.quality.full_hull_volume > 0) {
            html += " (" +
                    formatChars(100 * body.mass.volume / body.quality.full_hull_volume, std::chars_format::fixed, 1) +
                    "% of the full hull)";
        }
        if (const ProxyJoint* joint = joint_of[i]) {
            constexpr double kDegrees = 57.29577951308232;
            std::string parent = "?";
            if (joint->parent >= 0 && static_cast<size_t>(joint->parent) < body_count)
                parent = "<a href=\"#body-" + std::to_string(joint->parent) + "\">" +
                         escapeHtml(document.bodies[static_cast<size_t>(joint->parent)].name) + "</a>";
            auto deg = [&](double v) { return formatChars(v * kDegrees, std::chars_format::fixed, 1) + "&deg;"; };
            const std::string swing = joint->swing_axes
                                          ? "swing 1 " + deg(joint->swing1_min) + " to " + deg(joint->swing1_max) +
                                                ", swing 2 " + deg(joint->swing2_min) + " to " + deg(joint->swing2_max)
                                          : "swing &le; " + deg(joint->swing);
            html += "<br>joint to " + parent + ": " + swing + ", twist " +
                    formatChars(joint->twist_min * kDegrees, std::chars_format::fixed, 1) + "&deg; to " +
                    formatChars(joint->twist_max * kDegrees, std::chars_format::fixed, 1) + "&deg; (" +
                    escapeHtml(joint->source) +
                    (joint->animations > 0
                         ? ", " + std::to_string(joint->samples) + " poses of " + std::to_string(joint->animations) +
                               (joint->animations == 1 ? " animation" : " animations")
                         : std::string()) +
                    ")";
        }
        html += "</p>\n<div class=\"views\">\n" + views + "</div>\n</section>\n";
    }
    html += "</main>\n</body>\n</html>\n";
    return html;
}

}  // namespace proxycook
