// export: a cooked document -> one self-contained HTML page people can look at (`cook --report FILE.html`).
//
// The page needs no network and no scripts: inline CSS, inline SVG. It has a header (source file, SHA-256,
// generator, the effective settings, warnings that name no body), one table with exactly one <tr> per body in its
// <tbody> (name, points, hull vertices/faces, volume, mass, centre of mass, principal moments, points outside, the
// body's warnings), and per body three orthographic SVG views (XY, XZ, YZ) of its points and hull in the joint
// frame: the points as dots (every k-th point, so at most kMaxReportPointsPerView per view), points lying outside
// the hull in red, the hull's edges lightly and its silhouette (the 2D convex hull of the projected vertices)
// outlined. The three views of a body share one scale, shown by a scale bar in model units.
//
// A warning belongs to a body when its message names the body as "node N 'NAME'" (as every stage's messages do);
// the others are listed in the header. Every string from the document is escaped. Deterministic to the byte: no
// clock, no locale (numbers by std::to_chars), no unordered containers.
#pragma once

#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"
#include "export/proxy.h"

namespace proxycook {

inline constexpr size_t kMaxReportPointsPerView = 2000;

// `body_points[i]` holds the points body i was built from, in its joint frame (model units); it may be empty (only
// the hull is drawn). Errors (kind Processing): code "report-mismatch" when body_points.size() differs from
// document.bodies.size(); code "non-finite" when a point, hull vertex or printed number is NaN/Inf.
Result<std::string> renderHtmlReport(const ProxyDocument& document, const std::vector<std::vector<Vec3>>& body_points);

// The page's coverage section (document.quality.coverage): the figures, or why coverage was not measured, and for a
// measured file three views (XY, XZ, YZ) of the whole character in mesh space: every body's hull silhouette and the
// uncovered interior samples (document.uncovered_points, every k-th so at most 4000 per view) in red. Empty when the
// document has no quality. Part of renderHtmlReport's page, after the bodies table.
std::string renderCoverageSection(const ProxyDocument& document);

// Text escaped for HTML element content and quoted attribute values: & < > " ' become entities; C0 control
// characters other than tab, line feed and carriage return, and DEL, become U+FFFD. Bytes >= 0x80 pass through
// (the page is UTF-8, as glTF names are).
std::string escapeHtml(const std::string& text);

}  // namespace proxycook
