// The report's coverage section: the whole character in mesh space (bind pose), every body's silhouette and the
// interior samples no body covers, in red, in the three orthographic views. See html_report.h.
#include <algorithm>
#include <array>
#include <charconv>
#include <string>
#include <vector>

#include "export/html_report.h"
#include "hull/hull_intersect.h"

namespace proxycook {
namespace {

constexpr double kSize = 350;   // px, as the body views
constexpr double kMargin = 24;  // px
constexpr size_t kMaxUncoveredDrawn = 4000;

struct Axes {
    int u, v;
    const char* name;
};
constexpr std::array<Axes, 3> kAxes{{{0, 1, "XY"}, {0, 2, "XZ"}, {1, 2, "YZ"}}};

std::string fixed1(double value) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, 1);
    std::string s(buffer, result.ptr);
    if (s == "-0.0") s.erase(0, 1);
    return s;
}

std::string percent(double fraction) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, 100 * fraction, std::chars_format::fixed, 2);
    return std::string(buffer, result.ptr) + "%";
}

using P2 = std::array<double, 2>;

double cross(const P2& o, const P2& a, const P2& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// Andrew's monotone chain (the outline of a projected hull).
std::vector<P2> outline(std::vector<P2> points) {
    std::sort(points.begin(), points.end());
    points.erase(std::unique(points.begin(), points.end()), points.end());
    if (points.size() < 3) return points;
    std::vector<P2> hull(2 * points.size());
    size_t k = 0;
    for (const P2& p : points) {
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

}  // namespace

std::string renderCoverageSection(const ProxyDocument& document) {
    if (!document.quality.present) return {};
    const CoverageQuality& c = document.quality.coverage;
    std::string html = "<section class=\"panel\" id=\"coverage\"><h2>Coverage</h2>\n<p class=\"facts\">";
    if (c.status == "measured") {
        html += percent(c.covered) + " &plusmn;" + percent(c.half_width) + " of the interior in a body, " +
                percent(c.overlap) + " &plusmn;" + percent(c.overlap_half_width) + " in two or more (" +
                std::to_string(c.samples) + " samples); " + std::to_string(document.uncovered_points.size()) +
                " uncovered samples in red (mesh space, bind pose)";
    } else if (c.status == "open-mesh") {
        html += "cannot be measured: the mesh is open (" + std::to_string(c.boundary_edges) + " boundary, " +
                std::to_string(c.non_manifold_edges) + " non-manifold, " + std::to_string(c.inconsistent_edges) +
                " inconsistently wound edges)";
    } else {
        html += escapeHtml(c.status) + (c.reason.empty() ? "" : ": " + escapeHtml(c.reason));
    }
    html += "</p>\n";
    if (c.status != "measured") return html + "</section>\n";

    // Every body's hull in mesh space: IBM^-1 carries it out of its joint frame.
    std::vector<ConvexHull> hulls;
    Aabb box;
    for (const ProxyBody& body : document.bodies) {
        if (body.shapes.empty()) continue;
        hulls.push_back(transformHull(body.shapes[0], body.bind_pose));
        for (const Vec3& v : hulls.back().vertices)
            box.add(v);
    }
    for (const Vec3& p : document.uncovered_points)
        box.add(p);
    if (box.empty()) box.add({0, 0, 0});
    const Vec3 centre = box.center();
    const Vec3 extent = box.extent();
    double largest = std::max({extent.x, extent.y, extent.z});
    if (!(largest > 0)) largest = 1;
    const double scale = (kSize - 2 * kMargin) / largest;
    const size_t stride =
        std::max<size_t>(1, (document.uncovered_points.size() + kMaxUncoveredDrawn - 1) / kMaxUncoveredDrawn);
    const std::string size = fixed1(kSize);
    html += "<div class=\"views\">\n";
    for (const Axes& view : kAxes) {
        auto sx = [&](Vec3 p) { return kSize / 2 + (p[view.u] - centre[view.u]) * scale; };
        auto sy = [&](Vec3 p) { return kSize / 2 - (p[view.v] - centre[view.v]) * scale; };
        html += "<svg class=\"view\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + size + " " + size +
                "\" width=\"" + size + "\" height=\"" + size + "\" role=\"img\" aria-label=\"" + view.name +
                " view of the coverage\">\n<rect class=\"frame\" x=\"0.5\" y=\"0.5\" width=\"" + fixed1(kSize - 1) +
                "\" height=\"" + fixed1(kSize - 1) + "\" rx=\"6\"/>\n";
        for (const ConvexHull& hull : hulls) {
            std::vector<P2> projected;
            for (const Vec3& v : hull.vertices)
                projected.push_back({sx(v), sy(v)});
            std::string list;
            for (const P2& q : outline(std::move(projected)))
                list += (list.empty() ? "" : " ") + fixed1(q[0]) + "," + fixed1(q[1]);
            html += "<polygon class=\"sil-fill\" points=\"" + list + "\"/><polygon class=\"sil\" points=\"" + list +
                    "\"/>\n";
        }
        std::string dots;
        for (size_t i = 0; i < document.uncovered_points.size(); i += stride) {
            const Vec3 p = document.uncovered_points[i];
            dots += "M" + fixed1(sx(p)) + " " + fixed1(sy(p)) + "h0";
        }
        if (!dots.empty()) html += "<path class=\"out uncovered\" d=\"" + dots + "\"/>\n";
        html += "<text class=\"vname\" x=\"12\" y=\"21\">" + std::string(view.name) + "</text>\n</svg>\n";
    }
    html += "</div>\n</section>\n";
    return html;
}

}  // namespace proxycook
