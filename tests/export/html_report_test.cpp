// renderHtmlReport: escaping, one table row and three SVG views per body, subsampling, silhouettes, warnings by body,
// determinism, failure cases; and a real rendering in headless Chromium (screenshot + DOM) when it is installed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "export/html_report.h"
#include "export/proxy.h"
#include "hull/hull.h"
#include "mass/mass.h"
#include "support/test_env.h"

namespace proxycook {
namespace {

namespace fs = std::filesystem;

size_t countOf(const std::string& haystack, const std::string& needle) {
    size_t n = 0;
    for (size_t at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + needle.size()))
        ++n;
    return n;
}

// The text between the first `begin` at or after `from` and the next `end` after it ("" when absent).
std::string between(const std::string& text, const std::string& begin, const std::string& end, size_t from = 0) {
    const size_t a = text.find(begin, from);
    if (a == std::string::npos) return {};
    const size_t b = text.find(end, a + begin.size());
    if (b == std::string::npos) return {};
    return text.substr(a, b - a);
}

ProxyBody makeBody(const std::string& name, int node, int parent, const ConvexHull& hull,
                   const std::vector<Vec3>& points) {
    ProxyBody body;
    body.name = name;
    body.node = node;
    body.skin = 0;
    body.joint = node;
    body.parent = parent;
    body.shapes = {hull};
    auto mass = computeHullMass(hull, 1000);
    EXPECT_TRUE(mass.ok()) << name;
    if (mass) body.mass = *mass;
    auto full = buildFullHull(points);
    EXPECT_TRUE(full.ok()) << name;
    const HullContainment containment = measureContainment(hull, points, 1e-9);
    body.quality.points = static_cast<int64_t>(points.size());
    body.quality.hull_volume = body.mass.volume;
    body.quality.full_hull_volume = full ? computeHullMass(*full, 1000)->volume : 0;
    body.quality.points_outside = containment.points_outside;
    body.quality.max_outside_distance = containment.max_outside_distance;
    body.quality.hull_vertices = static_cast<int64_t>(hull.vertices.size());
    body.quality.hull_faces = static_cast<int64_t>(hull.faces.size());
    return body;
}

std::vector<Vec3> ellipsoidCloud(std::mt19937& rng, size_t n, Vec3 radii, Vec3 centre) {
    std::normal_distribution<double> normal(0, 1);
    std::uniform_real_distribution<double> uniform(0, 1);
    std::vector<Vec3> points;
    while (points.size() < n) {
        Vec3 d{normal(rng), normal(rng), normal(rng)};
        const double len = length(d);
        if (!(len > 1e-9)) continue;
        const double r = std::cbrt(uniform(rng));
        d = d * (r / len);
        points.push_back(centre + Vec3{d.x * radii.x, d.y * radii.y, d.z * radii.z});
    }
    return points;
}

struct ReportFixture {
    ProxyDocument document;
    std::vector<std::vector<Vec3>> points;
};

constexpr const char* kEvilName = "hips <b>&amp;\"x\"</b> 'q'";

// Three bodies: a box with points on and inside it (full hull), an ellipsoid of 5000 points (full hull; more than
// the per-view limit, so it is subsampled), and an ellipsoid of 600 points under an 8-vertex simplified hull
// (points stick out).
ReportFixture makeFixture() {
    std::mt19937 rng(0x1ee7c0de);
    ReportFixture f;
    ProxyDocument& doc = f.document;
    doc.generator = "proxycook 0.1.0";
    doc.source_file = "hero <1>.glb";
    doc.source_sha256 = "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";
    doc.settings = {{"hull", std::string("full")},
                    {"tolerance", 0.0},
                    {"minPoints", int64_t{8}},
                    {"include", std::string("<i>")},
                    {"exclude", std::string()},
                    {"density", 1000.0},
                    {"flag", true},
                    {"nothing", nullptr}};

    std::vector<Vec3> box_points;
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 8; ++i)
        box_points.push_back({i & 1 ? 0.2 : -0.2, i & 2 ? 0.1 : -0.1, i & 4 ? 0.05 : -0.05});
    for (int i = 0; i < 200; ++i)
        box_points.push_back({-0.2 + 0.4 * u(rng), -0.1 + 0.2 * u(rng), -0.05 + 0.1 * u(rng)});
    auto box_hull = buildFullHull(box_points);
    EXPECT_TRUE(box_hull.ok());

    const std::vector<Vec3> arm_points = ellipsoidCloud(rng, 5000, {0.3, 0.06, 0.05}, {0.3, 0, 0});
    auto arm_hull = buildFullHull(arm_points);
    EXPECT_TRUE(arm_hull.ok());

    const std::vector<Vec3> hand_points = ellipsoidCloud(rng, 600, {0.08, 0.05, 0.03}, {0.08, 0, 0});
    auto hand_hull = buildSimplifiedHull(hand_points, 8, 0);
    EXPECT_TRUE(hand_hull.ok());

    doc.bodies.push_back(makeBody(kEvilName, 0, -1, *box_hull, box_points));
    doc.bodies.push_back(makeBody("upperarm_l", 4, 0, *arm_hull, arm_points));
    doc.bodies.push_back(makeBody("hand_l", 5, 1, *hand_hull, hand_points));
    doc.bodies[2].merged_nodes = {6, 7};
    doc.disabled_collisions = {{0, 1}, {1, 2}};
    doc.warnings = {
        {"bone-merged",
         "skin 0 joint 6 node 6 'finger_l': 3 distinct points, fewer than --min-points 8; merged into skin 0 joint 5 "
         "node 5 'hand_l'"},
        {"unweighted-vertices", "<script>alert(1)</script> 12 vertices have no weights"},
    };
    f.points = {box_points, arm_points, hand_points};
    return f;
}

TEST(HtmlReport, EscapesTextAndAttributes) {
    EXPECT_EQ(escapeHtml("<a href='x'>&\"</a>"), "&lt;a href=&#39;x&#39;&gt;&amp;&quot;&lt;/a&gt;");
    EXPECT_EQ(escapeHtml(std::string("a\x01"
                                     "b\tc\x7f",
                                     6)),
              "a&#xFFFD;b\tc&#xFFFD;");
    EXPECT_EQ(escapeHtml("caf\xc3\xa9"), "caf\xc3\xa9");  // UTF-8 passes through
}

TEST(HtmlReport, EveryStringIsEscaped) {
    const ReportFixture f = makeFixture();
    auto html = renderHtmlReport(f.document, f.points);
    ASSERT_TRUE(html.ok()) << html.error().message();
    EXPECT_EQ(countOf(*html, kEvilName), 0u);
    EXPECT_EQ(countOf(*html, "<b>"), 0u);
    EXPECT_EQ(countOf(*html, "<i>"), 0u);
    EXPECT_EQ(countOf(*html, "<script"), 0u) << "the page needs no scripts, and a warning's text must not become one";
    EXPECT_GT(countOf(*html, "&lt;script&gt;alert(1)&lt;/script&gt;"), 0u);
    // The name escaped, in the table row, the section heading and the SVG labels (three views).
    const std::string escaped = "hips &lt;b&gt;&amp;amp;&quot;x&quot;&lt;/b&gt; &#39;q&#39;";
    EXPECT_EQ(countOf(*html, escaped), 1u + 1u + 3u + 1u /* parent link of body 1 */);
    EXPECT_GT(countOf(*html, "hero &lt;1&gt;.glb"), 0u);
}

TEST(HtmlReport, SelfContained) {
    const ReportFixture f = makeFixture();
    auto html = renderHtmlReport(f.document, f.points);
    ASSERT_TRUE(html.ok());
    // The only URL is the SVG namespace; no external resources of any kind.
    EXPECT_EQ(countOf(*html, "http"), countOf(*html, "xmlns=\"http://www.w3.org/2000/svg\""));
    for (const char* forbidden : {"<link", "<img", "<script", "<iframe", "@import", "url(", " src="})
        EXPECT_EQ(countOf(*html, forbidden), 0u) << forbidden;
    EXPECT_EQ(html->rfind("<!DOCTYPE html>\n", 0), 0u);
    EXPECT_EQ(html->substr(html->size() - 8), "</html>\n");
}

TEST(HtmlReport, OneRowAndThreeViewsPerBody) {
    const ReportFixture f = makeFixture();
    auto html = renderHtmlReport(f.document, f.points);
    ASSERT_TRUE(html.ok());
    EXPECT_EQ(countOf(*html, "<table"), 1u);
    const std::string tbody = between(*html, "<tbody>", "</tbody>");
    EXPECT_EQ(countOf(tbody, "<tr"), f.document.bodies.size());
    EXPECT_EQ(countOf(*html, "<tr"), f.document.bodies.size() + 1);  // plus the header row
    EXPECT_EQ(countOf(*html, "<svg"), 3 * f.document.bodies.size());
    for (size_t i = 0; i < f.document.bodies.size(); ++i) {
        const std::string section =
            between(*html, "<section class=\"body\" id=\"body-" + std::to_string(i) + "\"", "</section>");
        ASSERT_FALSE(section.empty()) << i;
        EXPECT_EQ(countOf(section, "<svg"), 3u) << i;
        for (const char* view : {">XY</text>", ">XZ</text>", ">YZ</text>"})
            EXPECT_EQ(countOf(section, view), 1u) << i << view;
        // Each view outlines the silhouette once (fill + stroke) per shape.
        EXPECT_EQ(countOf(section, "class=\"sil\""), 3u) << i;
        EXPECT_EQ(countOf(section, "class=\"sil-fill\""), 3u) << i;
    }
    // The table row carries the numbers: body 1's points, hull counts and volume (6 significant digits).
    const std::string row1 = between(*html, "<tr id=\"row-1\"", "</tr>");
    const ProxyBody& arm = f.document.bodies[1];
    EXPECT_NE(row1.find(">5000<"), std::string::npos) << row1;
    EXPECT_NE(row1.find(">" + std::to_string(arm.quality.hull_vertices) + " / " +
                        std::to_string(arm.quality.hull_faces) + "<"),
              std::string::npos)
        << row1;
    char volume[32];
    std::snprintf(volume, sizeof volume, "%.6g", arm.mass.volume);
    EXPECT_NE(row1.find(std::string(">") + volume + "<"), std::string::npos) << volume << "\n" << row1;
}

TEST(HtmlReport, WarningsGoToTheBodiesTheyName) {
    const ReportFixture f = makeFixture();
    auto html = renderHtmlReport(f.document, f.points);
    ASSERT_TRUE(html.ok());
    const std::string row0 = between(*html, "<tr id=\"row-0\"", "</tr>");
    const std::string row2 = between(*html, "<tr id=\"row-2\"", "</tr>");
    EXPECT_EQ(countOf(row2, "finger_l"), 1u) << row2;
    EXPECT_EQ(countOf(row0, "finger_l"), 0u);
    EXPECT_EQ(countOf(row0, "<code>"), 0u);
    // The warning naming no body is listed once, in the header panel before the table.
    const size_t at = html->find("unweighted-vertices");
    ASSERT_NE(at, std::string::npos);
    EXPECT_LT(at, html->find("<table"));
    EXPECT_EQ(countOf(*html, "unweighted-vertices"), 1u);
}

// Dots per view (zero-length subpaths "h0") in a body's section, and the silhouette polygon of its first view.
struct ViewCounts {
    size_t inside = 0, outside = 0;
};
ViewCounts countDots(const std::string& svg) {
    ViewCounts c;
    c.inside = countOf(between(svg, "<path class=\"pts\"", "/>"), "h0");
    c.outside = countOf(between(svg, "<path class=\"out\"", "/>"), "h0");
    return c;
}

TEST(HtmlReport, SubsamplesPointsAndMarksThoseOutside) {
    const ReportFixture f = makeFixture();
    auto html = renderHtmlReport(f.document, f.points);
    ASSERT_TRUE(html.ok());
    for (size_t i = 0; i < f.document.bodies.size(); ++i) {
        const std::string section = between(*html, "id=\"body-" + std::to_string(i) + "\"", "</section>");
        const size_t n = f.points[i].size();
        const size_t stride = (n + kMaxReportPointsPerView - 1) / kMaxReportPointsPerView;
        const size_t expected = (n + stride - 1) / stride;
        size_t from = 0;
        for (int view = 0; view < 3; ++view) {
            const size_t a = section.find("<svg", from);
            ASSERT_NE(a, std::string::npos);
            const std::string svg = section.substr(a, section.find("</svg>", a) - a);
            from = a + 4;
            const ViewCounts c = countDots(svg);
            EXPECT_EQ(c.inside + c.outside, expected) << "body " << i << " view " << view;
            EXPECT_LE(c.inside + c.outside, kMaxReportPointsPerView);
            if (i == 2) {
                EXPECT_GT(c.outside, 0u) << "the 8-vertex hull leaves points outside";
            } else {
                EXPECT_EQ(c.outside, 0u) << "a full hull contains its points";
            }
        }
    }
    // Body 1 has 5000 points: 1 in 3 is drawn, and the facts say so.
    EXPECT_NE(html->find("(1 in 3 drawn: 1667)"), std::string::npos);
}

std::vector<std::array<double, 2>> parsePolygon(const std::string& element) {
    std::vector<std::array<double, 2>> out;
    const std::string list = between(element, "points=\"", "\"/>");
    std::regex pair("(-?[0-9.]+),(-?[0-9.]+)");
    for (auto it = std::sregex_iterator(list.begin(), list.end(), pair); it != std::sregex_iterator(); ++it)
        out.push_back({std::stod((*it)[1]), std::stod((*it)[2])});
    return out;
}

TEST(HtmlReport, BoxSilhouetteIsItsRectangleAtOneSharedScale) {
    const ReportFixture f = makeFixture();
    auto html = renderHtmlReport(f.document, f.points);
    ASSERT_TRUE(html.ok());
    const std::string section = between(*html, "id=\"body-0\"", "</section>");
    // Box 0.4 x 0.2 x 0.1: the largest extent, 0.4, spans 350 - 2 * 24 = 302 px, so 755 px per unit, centred.
    const double scale = 302 / 0.4;
    const std::array<std::array<double, 2>, 3> sizes{{{0.4, 0.2}, {0.4, 0.1}, {0.2, 0.1}}};
    size_t from = 0;
    for (int view = 0; view < 3; ++view) {
        const size_t a = section.find("<polygon class=\"sil\"", from);
        ASSERT_NE(a, std::string::npos);
        from = a + 1;
        const auto polygon = parsePolygon(section.substr(a, section.find("/>", a) + 2 - a));
        ASSERT_EQ(polygon.size(), 4u) << "view " << view;
        double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
        for (const auto& p : polygon) {
            min_x = std::min(min_x, p[0]);
            max_x = std::max(max_x, p[0]);
            min_y = std::min(min_y, p[1]);
            max_y = std::max(max_y, p[1]);
        }
        EXPECT_NEAR(max_x - min_x, sizes[static_cast<size_t>(view)][0] * scale, 0.11) << view;
        EXPECT_NEAR(max_y - min_y, sizes[static_cast<size_t>(view)][1] * scale, 0.11) << view;
        EXPECT_NEAR((min_x + max_x) / 2, 175, 0.06) << view;
        EXPECT_NEAR((min_y + max_y) / 2, 175, 0.06) << view;
    }
}

// The points of every subpath of an SVG path made of "Mx y" and "Lx y" commands.
std::vector<std::vector<std::array<double, 2>>> parsePath(const std::string& d) {
    std::vector<std::vector<std::array<double, 2>>> paths;
    size_t i = 0;
    while (i < d.size()) {
        const char command = d[i++];
        char* end = nullptr;
        const double x = std::strtod(d.c_str() + i, &end);
        const double y = std::strtod(end, &end);
        i = static_cast<size_t>(end - d.c_str());
        if (command == 'M') paths.emplace_back();
        paths.back().push_back({x, y});
    }
    return paths;
}

constexpr double kDeg = 3.14159265358979323846 / 180;

// The fixture's upper arm (body 1) jointed to body 0, limits from animation: a swing cone of `swing_deg` about the
// twist axis (column 0 of the identity frame: +x from the pivot at 0) and a twist of -20..40 degrees.
ProxyJoint upperArmJoint(double swing_deg) {
    ProxyJoint joint;
    joint.name = "upperarm_l";
    joint.child = 1;
    joint.parent = 0;
    joint.source = "animation";
    joint.swing = swing_deg * kDeg;
    joint.twist_min = -20 * kDeg;
    joint.twist_max = 40 * kDeg;
    return joint;
}

TEST(HtmlReport, JointsDrawTheirSwingConeAndTwistArcInTheChildsViews) {
    ReportFixture f = makeFixture();
    ProxyJoint joint = upperArmJoint(30);
    joint.animations = 1;
    joint.samples = 12;
    f.document.joints = {joint};
    auto html = renderHtmlReport(f.document, f.points);
    ASSERT_TRUE(html.ok()) << html.error().message();
    EXPECT_EQ(countOf(*html, "<path class=\"cone\""), 3u);  // the child's three views only
    EXPECT_EQ(countOf(*html, "<path class=\"twist\""), 3u);
    const std::string child = between(*html, "id=\"body-1\"", "</section>");
    EXPECT_NE(child.find("swing &le; 30.0&deg;, twist -20.0&deg; to 40.0&deg; (animation, 12 poses of 1 animation)"),
              std::string::npos);
    EXPECT_EQ(between(*html, "id=\"body-0\"", "</section>").find("class=\"cone\""), std::string::npos);

    // Views XY, XZ, YZ in order. In XY the cone's circle (x = reach cos 30, |y| <= reach sin 30) is a segment
    // whose offset from the pivot over its half-length is cot 30; in YZ the twist arc runs from -20 to 40 degrees
    // about +x, seen from +x (y right, z up).
    std::vector<std::string> cones, twists;
    for (size_t at = child.find("<path class=\"cone\" d=\""); at != std::string::npos;
         at = child.find("<path class=\"cone\" d=\"", at + 1)) {
        const size_t start = at + std::string("<path class=\"cone\" d=\"").size();
        cones.push_back(child.substr(start, child.find('"', start) - start));
    }
    for (size_t at = child.find("<path class=\"twist\" d=\""); at != std::string::npos;
         at = child.find("<path class=\"twist\" d=\"", at + 1)) {
        const size_t start = at + std::string("<path class=\"twist\" d=\"").size();
        twists.push_back(child.substr(start, child.find('"', start) - start));
    }
    ASSERT_EQ(cones.size(), 3u);
    ASSERT_EQ(twists.size(), 3u);
    const auto xy = parsePath(cones[0]);
    ASSERT_EQ(xy.size(), 5u);  // the circle and four generators from the pivot
    const std::array<double, 2> pivot = xy[1][0];
    double min_y = 1e9, max_y = -1e9;
    for (const auto& q : xy[0]) {
        EXPECT_NEAR(q[0] - pivot[0], xy[0][0][0] - pivot[0], 0.011);  // one x for the whole circle
        min_y = std::min(min_y, q[1]);
        max_y = std::max(max_y, q[1]);
    }
    EXPECT_GT(xy[0][0][0], pivot[0]);  // ahead of the pivot along +x
    EXPECT_NEAR((xy[0][0][0] - pivot[0]) / ((max_y - min_y) / 2), 1 / std::tan(30 * kDeg), 0.01);
    const auto yz = parsePath(twists[2]);
    ASSERT_EQ(yz.size(), 3u);  // two end radii and the arc
    const auto angle = [&](const std::array<double, 2>& q) {
        return std::atan2(-(q[1] - yz[0][0][1]), q[0] - yz[0][0][0]) / kDeg;
    };
    EXPECT_NEAR(angle(yz[2].front()), -20, 0.5);
    EXPECT_NEAR(angle(yz[2].back()), 40, 0.5);
    EXPECT_NEAR(angle(yz[2][yz[2].size() / 2]), 10, 0.5);
}

// Per-axis swing limits: the cone becomes the swing region, the directions Rz(a2) Ry(a1) e_x for (a1, a2) in the
// rectangle of the two ranges. Seen in XY (down the z axis) a direction's angle from +x is a2 exactly, so the four
// corner generators sit at swing2's min and max and the whole boundary between them: one-sided, not mirrored.
TEST(HtmlReport, PerAxisSwingLimitsDrawTheSwingRegion) {
    ReportFixture f = makeFixture();
    ProxyJoint joint = upperArmJoint(65);
    joint.swing_axes = true;
    joint.swing1_min = -10 * kDeg, joint.swing1_max = 20 * kDeg;
    joint.swing2_min = 0, joint.swing2_max = 60 * kDeg;
    f.document.joints = {joint};
    auto html = renderHtmlReport(f.document, f.points);
    ASSERT_TRUE(html.ok()) << html.error().message();
    const std::string child = between(*html, "id=\"body-1\"", "</section>");
    EXPECT_NE(
        child.find("swing 1 -10.0&deg; to 20.0&deg;, swing 2 0.0&deg; to 60.0&deg;, twist -20.0&deg; to 40.0&deg;"),
        std::string::npos);
    const size_t at = child.find("<path class=\"cone\" d=\"");
    ASSERT_NE(at, std::string::npos);
    const size_t start = at + std::string("<path class=\"cone\" d=\"").size();
    const auto xy = parsePath(child.substr(start, child.find('"', start) - start));
    ASSERT_EQ(xy.size(), 5u);  // the boundary and four generators from the pivot
    const std::array<double, 2> pivot = xy[1][0];
    const auto angle = [&](const std::array<double, 2>& q) {
        return std::atan2(-(q[1] - pivot[1]), q[0] - pivot[0]) / kDeg;
    };
    const double corners[4] = {0, 0, 60, 60};
    for (int k = 0; k < 4; ++k) {
        ASSERT_EQ(xy[size_t(k) + 1].size(), 2u);
        EXPECT_NEAR(angle(xy[size_t(k) + 1][1]), corners[k], 0.5) << k;
    }
    double lo = 1e9, hi = -1e9;
    for (const auto& q : xy[0])
        lo = std::min(lo, angle(q)), hi = std::max(hi, angle(q));
    EXPECT_NEAR(lo, 0, 0.5);
    EXPECT_NEAR(hi, 60, 0.5);
}

TEST(HtmlReport, DeterministicBytes) {
    const ReportFixture f = makeFixture();
    auto first = renderHtmlReport(f.document, f.points);
    const ReportFixture g = makeFixture();  // rebuilt from scratch: same seed, same hulls
    auto second = renderHtmlReport(g.document, g.points);
    ASSERT_TRUE(first.ok() && second.ok());
    EXPECT_EQ(*first, *second);
    auto third = renderHtmlReport(f.document, f.points);
    EXPECT_EQ(*first, *third);
}

TEST(HtmlReport, FailureCases) {
    ReportFixture f = makeFixture();
    std::vector<std::vector<Vec3>> too_few(f.points.begin(), f.points.begin() + 2);
    auto mismatch = renderHtmlReport(f.document, too_few);
    ASSERT_FALSE(mismatch.ok());
    EXPECT_EQ(mismatch.error().code, "report-mismatch");
    EXPECT_EQ(mismatch.error().kind, ErrorKind::Processing);

    f.points[1][17].y = std::nan("");
    auto nan = renderHtmlReport(f.document, f.points);
    ASSERT_FALSE(nan.ok());
    EXPECT_EQ(nan.error().code, "non-finite");
    EXPECT_NE(nan.error().where.find("body 1 'upperarm_l'"), std::string::npos) << nan.error().where;

    // No points at all still draws the hull.
    ReportFixture g = makeFixture();
    for (auto& p : g.points)
        p.clear();
    auto hull_only = renderHtmlReport(g.document, g.points);
    ASSERT_TRUE(hull_only.ok());
    EXPECT_EQ(countOf(*hull_only, "class=\"pts\""), 0u);
    EXPECT_EQ(countOf(*hull_only, "class=\"sil\""), 9u);
}

// ---------------------------------------------------------------------------------------------------------------
// Headless Chromium: the page really renders, the DOM it builds has one row per body.

fs::path findExecutable(const std::string& name) {
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/bin:/bin";
    size_t start = 0;
    while (start <= dirs.size()) {
        const size_t end = std::min(dirs.find(':', start), dirs.size());
        const fs::path candidate = fs::path(dirs.substr(start, end - start)) / name;
        std::error_code ec;
        if (!candidate.empty() && fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0)
            return candidate;
        start = end + 1;
    }
    return {};
}

uint32_t bigEndian32(const std::string& bytes, size_t at) {
    return (uint32_t{static_cast<unsigned char>(bytes[at])} << 24) |
           (uint32_t{static_cast<unsigned char>(bytes[at + 1])} << 16) |
           (uint32_t{static_cast<unsigned char>(bytes[at + 2])} << 8) |
           uint32_t{static_cast<unsigned char>(bytes[at + 3])};
}

// Chromium under coreutils' timeout when present, so a hung browser fails the test instead of stalling the suite.
std::vector<std::string> chromiumArgs(const fs::path& chromium, const fs::path& profile) {
    std::vector<std::string> args;
    const fs::path timeout = findExecutable("timeout");
    if (!timeout.empty()) args = {timeout.string(), "120"};
    args.insert(args.end(), {chromium.string(), "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                             "--disable-dev-shm-usage", "--hide-scrollbars", "--user-data-dir=" + profile.string()});
    return args;
}

TEST(HtmlReport, RendersInHeadlessChromium) {
    const fs::path chromium = findExecutable("chromium");
    if (chromium.empty())
        GTEST_SKIP() << "chromium not found on PATH (Debian package 'chromium'); skipping the rendering test";
    const ReportFixture f = makeFixture();
    auto html = renderHtmlReport(f.document, f.points);
    ASSERT_TRUE(html.ok());
    const fs::path dir = test::makeTempDir("html-report");
    const fs::path page = dir / "report.html";
    test::writeFile(page, *html);
    const std::string url = "file://" + fs::absolute(page).string();

    const fs::path png = dir / "report.png";
    std::vector<std::string> shot = chromiumArgs(chromium, dir / "profile-shot");
    shot.push_back("--screenshot=" + png.string());
    shot.push_back("--window-size=1200,2000");
    shot.push_back(url);
    const test::ProcessResult taken = test::runProcess(shot);
    ASSERT_EQ(taken.exit_code, 0) << taken.err;
    ASSERT_TRUE(fs::exists(png)) << taken.err;
    const std::string image = test::readFile(png);
    std::cout << "screenshot: " << png.string() << " (" << image.size() << " bytes)\n";
    // PNG signature, then the IHDR chunk: width and height of the window.
    ASSERT_GT(image.size(), 33u);
    EXPECT_EQ(image.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(image.substr(12, 4), "IHDR");
    EXPECT_EQ(bigEndian32(image, 16), 1200u);
    EXPECT_EQ(bigEndian32(image, 20), 2000u);
    // A blank 1200x2000 page compresses to a few KB; header, table, text and dots need far more.
    EXPECT_GT(image.size(), 60u * 1024) << "the screenshot looks blank";

    std::vector<std::string> dump = chromiumArgs(chromium, dir / "profile-dom");
    dump.push_back("--dump-dom");
    dump.push_back(url);
    const test::ProcessResult dom = test::runProcess(dump);
    ASSERT_EQ(dom.exit_code, 0) << dom.err;
    const std::string body_rows = between(dom.out, "<tbody>", "</tbody>");
    EXPECT_EQ(countOf(body_rows, "<tr"), f.document.bodies.size()) << dom.out.substr(0, 2000);
    EXPECT_EQ(countOf(dom.out, "<table"), 1u);
    EXPECT_EQ(countOf(dom.out, "<svg"), 3 * f.document.bodies.size());
    // The escaped name came back as text, not markup.
    EXPECT_EQ(countOf(dom.out, "<b>"), 0u);
}

}  // namespace
}  // namespace proxycook
