// Seam points between bodies: equal-weight cuts on edges, equal-weight triple points in triangles. See seams.h.
#include "skin/seams.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

namespace proxycook {
namespace {

Error invalidMesh(const std::string& what) { return makeError(ErrorKind::InvalidInput, {}, {}, what, "invalid-skin"); }

// Per vertex: (owner, summed weight) for every owner with weight > 0, ascending by owner (CSR).
struct OwnerWeights {
    std::vector<uint32_t> offsets;
    std::vector<std::pair<int, double>> entries;

    double weight(size_t v, int owner) const {
        for (uint32_t i = offsets[v]; i < offsets[v + 1]; ++i)
            if (entries[i].first == owner) return entries[i].second;
        return 0.0;
    }
};

Status checkView(const SkinnedMeshView& mesh, const JointGrouping& grouping) {
    const size_t k = mesh.influences_per_vertex < 0 ? 0 : static_cast<size_t>(mesh.influences_per_vertex);
    if (mesh.influences_per_vertex < 0 || mesh.joints.size() != mesh.positions.size() * k ||
        mesh.weights.size() != mesh.positions.size() * k)
        return invalidMesh("joint/weight arrays do not match the vertex count");
    for (int owner : grouping.owner_of_joint)
        if (owner < -1 || owner >= grouping.owner_count)
            return invalidMesh("joint grouping names owner " + std::to_string(owner) + " outside [-1, " +
                               std::to_string(grouping.owner_count) + ")");
    for (size_t i = 0; i < mesh.weights.size(); ++i)
        if (mesh.weights[i] > 0 && mesh.joints[i] >= grouping.owner_of_joint.size())
            return invalidMesh("vertex " + std::to_string(i / k) + " uses joint " + std::to_string(mesh.joints[i]) +
                               " of a skin with " + std::to_string(grouping.owner_of_joint.size()) + " joints");
    return Ok{};
}

// Summed weight per JOINT of vertex v (weight > 0), in slot order of first appearance.
void jointWeights(const SkinnedMeshView& mesh, size_t v, std::vector<std::pair<uint32_t, double>>& out) {
    out.clear();
    const size_t k = static_cast<size_t>(mesh.influences_per_vertex);
    for (size_t slot = 0; slot < k; ++slot) {
        const double w = mesh.weights[v * k + slot];
        if (!(w > 0)) continue;
        const uint32_t j = mesh.joints[v * k + slot];
        auto it = std::find_if(out.begin(), out.end(), [j](const auto& e) { return e.first == j; });
        if (it == out.end()) {
            out.emplace_back(j, w);
        } else {
            it->second += w;
        }
    }
}

OwnerWeights ownerWeights(const SkinnedMeshView& mesh, const JointGrouping& grouping) {
    OwnerWeights result;
    result.offsets.reserve(mesh.positions.size() + 1);
    result.offsets.push_back(0);
    std::vector<std::pair<uint32_t, double>> joints;
    std::vector<std::pair<int, double>> owners;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        jointWeights(mesh, v, joints);
        owners.clear();
        for (const auto& [j, w] : joints) {
            const int o = grouping.owner_of_joint[j];
            if (o < 0) continue;
            auto it = std::find_if(owners.begin(), owners.end(), [o](const auto& e) { return e.first == o; });
            if (it == owners.end()) {
                owners.emplace_back(o, w);
            } else {
                it->second += w;
            }
        }
        std::sort(owners.begin(), owners.end());
        result.entries.insert(result.entries.end(), owners.begin(), owners.end());
        result.offsets.push_back(static_cast<uint32_t>(result.entries.size()));
    }
    return result;
}

bool contains(std::span<const int> sorted, int value) {
    return std::binary_search(sorted.begin(), sorted.end(), value);
}

// Owners of `own` that are in neither `other1` nor `other2` (ascending, as `own` is).
std::vector<int> exclusive(std::span<const int> own, std::span<const int> other1, std::span<const int> other2) {
    std::vector<int> result;
    for (int o : own)
        if (!contains(other1, o) && !contains(other2, o)) result.push_back(o);
    return result;
}

Vec3 lerp(Vec3 a, Vec3 b, double t) { return a * (1 - t) + b * t; }

// Cuts closer than this (as a fraction of the edge) to an endpoint are moved onto it, so they weld with the
// vertex instead of making a near-coincident pair (which the hull stage mishandles, and which adds nothing).
constexpr double kEndpointSnap = 1e-6;

double snapT(double t) { return t < kEndpointSnap ? 0.0 : (t > 1 - kEndpointSnap ? 1.0 : t); }

// Where d (linear from d0 at t = 0 to d1 at t = 1) is zero, clamped to [0, 1], or 1/2 when d is constant; see
// seams.h. Written symmetrically (swapping the ends and negating d give the same bits) so that an edge met from
// either side or as a triangle's edge gives the identical point.
double equalWeightT(double d0, double d1, bool& clamped) {
    if (d0 == d1) {
        clamped = d0 != 0;
        return 0.5;
    }
    const double t = d0 / (d0 - d1);
    if (!(t >= 0)) {
        clamped = true;
        return 0.0;
    }
    if (t > 1) {
        clamped = true;
        return 1.0;
    }
    return snapT(t);
}

// The t in [0, 1] minimising max_i |f_i(t)| where f_i(t) = (1 - t) f0[i] + t f1[i], i < 3, and its value. The
// function is convex and piecewise linear with pieces +-f_i: its minimum is at an endpoint or where two pieces cross.
std::pair<double, double> minimaxOnEdge(const std::array<double, 3>& f0, const std::array<double, 3>& f1) {
    auto value = [&](double t) {
        double m = 0;
        for (int i = 0; i < 3; ++i)
            m = std::max(m, std::fabs((1 - t) * f0[static_cast<size_t>(i)] + t * f1[static_cast<size_t>(i)]));
        return m;
    };
    std::vector<double> candidates{0.0, 1.0};
    // Pieces s*f_i for s = +-1: a piece is (p0, p1) at t = 0 and 1; two pieces cross at t = (q0 - p0) / ((p1 - p0)
    // - (q1 - q0)).
    std::array<std::pair<double, double>, 6> pieces;
    for (size_t i = 0; i < 3; ++i) {
        pieces[2 * i] = {f0[i], f1[i]};
        pieces[2 * i + 1] = {-f0[i], -f1[i]};
    }
    for (size_t i = 0; i < pieces.size(); ++i)
        for (size_t j = i + 1; j < pieces.size(); ++j) {
            const double denominator = (pieces[i].second - pieces[i].first) - (pieces[j].second - pieces[j].first);
            if (denominator == 0) continue;
            const double t = (pieces[j].first - pieces[i].first) / denominator;
            if (t > 0 && t < 1) candidates.push_back(t);
        }
    std::sort(candidates.begin(), candidates.end());
    double best_t = 0, best = HUGE_VAL;
    for (double t : candidates) {
        const double v = value(t);
        if (v < best) {
            best = v;
            best_t = t;
        }
    }
    return {best_t, best};
}

}  // namespace

JointGrouping JointGrouping::identity(size_t joint_count) {
    JointGrouping grouping;
    grouping.owner_count = static_cast<int>(joint_count);
    grouping.owner_of_joint.resize(joint_count);
    for (size_t j = 0; j < joint_count; ++j)
        grouping.owner_of_joint[j] = static_cast<int>(j);
    return grouping;
}

Result<VertexOwners> assignVertexOwners(const SkinnedMeshView& mesh, const JointGrouping& grouping, AssignMode mode,
                                        double weight_threshold) {
    if (mode == AssignMode::Threshold && !(weight_threshold > 0 && weight_threshold <= 1))
        return makeError(ErrorKind::Usage, {}, "--weight-threshold", "must be in (0, 1]", "bad-value");
    if (Status status = checkView(mesh, grouping); !status) return status.error();
    VertexOwners result;
    result.offsets.reserve(mesh.positions.size() + 1);
    result.offsets.push_back(0);
    std::vector<std::pair<uint32_t, double>> joints;
    std::vector<int> chosen;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        jointWeights(mesh, v, joints);
        chosen.clear();
        if (!joints.empty()) {
            if (mode == AssignMode::Dominant) {
                size_t best = 0;
                for (size_t i = 1; i < joints.size(); ++i) {
                    const auto& a = joints[i];
                    const auto& b = joints[best];
                    if (a.second > b.second || (a.second == b.second && a.first < b.first)) best = i;
                }
                chosen.push_back(grouping.owner_of_joint[joints[best].first]);
            } else {
                for (const auto& [j, w] : joints)
                    if (w >= weight_threshold) chosen.push_back(grouping.owner_of_joint[j]);
            }
        }
        std::erase(chosen, -1);
        std::sort(chosen.begin(), chosen.end());
        chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
        result.owners.insert(result.owners.end(), chosen.begin(), chosen.end());
        result.offsets.push_back(static_cast<uint32_t>(result.owners.size()));
    }
    return result;
}

Result<SeamPoints> computeSeamPoints(const SkinnedMeshView& mesh, const VertexOwners& owners,
                                     const JointGrouping& grouping) {
    if (Status status = checkView(mesh, grouping); !status) return status.error();
    const size_t n = mesh.positions.size();
    if (mesh.indices.size() % 3 != 0) return invalidMesh("triangle index count is not a multiple of 3");
    for (uint32_t index : mesh.indices)
        if (index >= n)
            return invalidMesh("triangle index " + std::to_string(index) + " >= vertex count " + std::to_string(n));
    if (owners.offsets.size() != n + 1 || owners.offsets.back() != owners.owners.size())
        return invalidMesh("vertex owners do not match the vertex count");
    for (size_t v = 0; v < n; ++v) {
        if (owners.offsets[v] > owners.offsets[v + 1]) return invalidMesh("vertex owners are not a valid list");
        for (int o : owners.of(v))
            if (o < 0 || o >= grouping.owner_count) return invalidMesh("vertex owner outside the grouping");
    }

    const OwnerWeights weights = ownerWeights(mesh, grouping);
    SeamPoints result;
    result.points.resize(static_cast<size_t>(grouping.owner_count));

    // Edges, each once: sorted (min, max) vertex pairs.
    std::vector<std::pair<uint32_t, uint32_t>> edges;
    edges.reserve(mesh.indices.size());
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
        for (size_t e = 0; e < 3; ++e) {
            const uint32_t a = mesh.indices[t + e], b = mesh.indices[t + (e + 1) % 3];
            if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    result.stats.edges = edges.size();

    for (const auto& [u, v] : edges) {
        const std::span<const int> ou = owners.of(u), ov = owners.of(v);
        if (ou.empty() || ov.empty()) continue;
        for (int a : ou) {
            if (contains(ov, a)) continue;
            for (int b : ov) {
                if (contains(ou, b)) continue;
                double du = weights.weight(u, a) - weights.weight(u, b);
                double dv = weights.weight(v, a) - weights.weight(v, b);
                Vec3 pu = mesh.positions[u], pv = mesh.positions[v];
                if (lessXyz(pv, pu)) {
                    std::swap(pu, pv);
                    std::swap(du, dv);
                }
                bool clamped = false;
                const Vec3 p = lerp(pu, pv, equalWeightT(du, dv, clamped));
                // A cut that landed on an end is that end's vertex: its owner has it already (possibly carried
                // into its frame along another path, so a copy would differ by rounding).
                if (!(p == mesh.positions[u])) result.points[static_cast<size_t>(a)].push_back(p);
                if (!(p == mesh.positions[v])) result.points[static_cast<size_t>(b)].push_back(p);
                ++result.stats.edge_points;
                if (clamped) ++result.stats.edge_points_clamped;
            }
        }
    }

    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        std::array<uint32_t, 3> c{mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
        if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
        // Corners in position order (ties by index), so the point does not depend on the triangle's rotation and
        // its substitute on an edge is computed from the same end as that edge's cut.
        std::sort(c.begin(), c.end(), [&](uint32_t x, uint32_t y) {
            const Vec3 &px = mesh.positions[x], &py = mesh.positions[y];
            return lessXyz(px, py) || (px == py && x < y);
        });
        const std::array<std::span<const int>, 3> o{owners.of(c[0]), owners.of(c[1]), owners.of(c[2])};
        const std::vector<int> e0 = exclusive(o[0], o[1], o[2]);
        if (e0.empty()) continue;
        const std::vector<int> e1 = exclusive(o[1], o[0], o[2]);
        if (e1.empty()) continue;
        const std::vector<int> e2 = exclusive(o[2], o[0], o[1]);
        for (int a : e0)
            for (int b : e1)
                for (int cc : e2) {
                    // Rows: (W_a - W_b)(corner k), (W_a - W_c)(corner k), 1; right-hand side (0, 0, 1).
                    std::array<std::array<double, 3>, 3> m{};
                    std::array<double, 3> dab{}, dac{}, dbc{};
                    for (size_t k = 0; k < 3; ++k) {
                        const double wa = weights.weight(c[k], a), wb = weights.weight(c[k], b),
                                     wc = weights.weight(c[k], cc);
                        dab[k] = wa - wb;
                        dac[k] = wa - wc;
                        dbc[k] = wb - wc;
                        m[0][k] = dab[k];
                        m[1][k] = dac[k];
                        m[2][k] = 1;
                    }
                    auto det3 = [](const std::array<std::array<double, 3>, 3>& x) {
                        return x[0][0] * (x[1][1] * x[2][2] - x[1][2] * x[2][1]) -
                               x[0][1] * (x[1][0] * x[2][2] - x[1][2] * x[2][0]) +
                               x[0][2] * (x[1][0] * x[2][1] - x[1][1] * x[2][0]);
                    };
                    auto norm = [](const std::array<double, 3>& r) {
                        return std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
                    };
                    const double det = det3(m);
                    const double scale = norm(m[0]) * norm(m[1]) * norm(m[2]);
                    std::array<double, 3> lambda{};
                    bool inside = false;
                    if (std::fabs(det) > 1e-12 * scale) {
                        // Cramer: replace column k by (0, 0, 1).
                        for (size_t k = 0; k < 3; ++k) {
                            auto mk = m;
                            mk[0][k] = 0;
                            mk[1][k] = 0;
                            mk[2][k] = 1;
                            lambda[k] = det3(mk) / det;
                        }
                        inside = lambda[0] >= 0 && lambda[1] >= 0 && lambda[2] >= 0;
                    }
                    Vec3 p;
                    if (inside) {
                        const double sum = lambda[0] + lambda[1] + lambda[2];  // 1 up to rounding
                        p = (mesh.positions[c[0]] * lambda[0] + mesh.positions[c[1]] * lambda[1] +
                             mesh.positions[c[2]] * lambda[2]) /
                            sum;
                    } else {
                        double best = HUGE_VAL;
                        constexpr std::array<std::pair<size_t, size_t>, 3> kEdges{{{0, 1}, {1, 2}, {0, 2}}};
                        for (const auto& [k, l] : kEdges) {
                            const auto [edge_t, value] =
                                minimaxOnEdge({dab[k], dac[k], dbc[k]}, {dab[l], dac[l], dbc[l]});
                            if (value < best) {
                                best = value;
                                p = lerp(mesh.positions[c[k]], mesh.positions[c[l]], snapT(edge_t));
                            }
                        }
                        ++result.stats.triple_substitutes;
                    }
                    if (!(p == mesh.positions[c[0]])) result.points[static_cast<size_t>(a)].push_back(p);
                    if (!(p == mesh.positions[c[1]])) result.points[static_cast<size_t>(b)].push_back(p);
                    if (!(p == mesh.positions[c[2]])) result.points[static_cast<size_t>(cc)].push_back(p);
                    ++result.stats.triple_points;
                }
    }
    return result;
}

Status addSeamPointsToPartition(const Scene& scene, Partition& partition) {
    // Body of each node (its own or merged), and the first (skin, joint) listing each node: that is the frame its
    // merged vertices were carried from.
    std::vector<int> body_of_node(scene.nodes.size(), -1);
    for (size_t b = 0; b < partition.bodies.size(); ++b) {
        const BonePoints& body = partition.bodies[b];
        if (body.node >= 0 && static_cast<size_t>(body.node) < body_of_node.size())
            body_of_node[static_cast<size_t>(body.node)] = static_cast<int>(b);
        for (int n : body.merged_nodes)
            if (n >= 0 && static_cast<size_t>(n) < body_of_node.size())
                body_of_node[static_cast<size_t>(n)] = static_cast<int>(b);
    }
    std::vector<const Mat4*> first_ibm(scene.nodes.size(), nullptr);
    for (const SceneSkin& skin : scene.skins)
        for (size_t j = 0; j < skin.joints.size() && j < skin.inverse_bind_matrices.size(); ++j) {
            const int n = skin.joints[j];
            if (n >= 0 && static_cast<size_t>(n) < first_ibm.size() && !first_ibm[static_cast<size_t>(n)])
                first_ibm[static_cast<size_t>(n)] = &skin.inverse_bind_matrices[j];
        }
    for (size_t n = 0; n < scene.nodes.size(); ++n) {
        const SceneNode& node = scene.nodes[n];
        if (node.mesh < 0 || node.skin < 0 || node.collision_geometry) continue;
        const SceneSkin& skin = scene.skins[static_cast<size_t>(node.skin)];
        JointGrouping grouping;
        grouping.owner_count = static_cast<int>(partition.bodies.size());
        grouping.owner_of_joint.assign(skin.joints.size(), -1);
        for (size_t j = 0; j < skin.joints.size(); ++j) {
            const int joint_node = skin.joints[j];
            if (joint_node >= 0 && static_cast<size_t>(joint_node) < body_of_node.size())
                grouping.owner_of_joint[j] = body_of_node[static_cast<size_t>(joint_node)];
        }
        // Mesh space -> each body's bind frame, for this skin.
        std::vector<Mat4> to_body(partition.bodies.size());
        std::vector<char> has_frame(partition.bodies.size(), 0);
        for (size_t j = 0; j < skin.joints.size(); ++j) {
            const int b = grouping.owner_of_joint[j];
            if (b < 0) continue;
            const BonePoints& body = partition.bodies[static_cast<size_t>(b)];
            if (skin.joints[j] == body.node) {
                to_body[static_cast<size_t>(b)] = skin.inverse_bind_matrices[j];
                has_frame[static_cast<size_t>(b)] = 2;  // the body's own joint: always preferred
            } else if (!has_frame[static_cast<size_t>(b)]) {
                Mat4 joint_bind;
                const Mat4* first = first_ibm[static_cast<size_t>(skin.joints[j])];
                if (!first || !invertAffine(*first, joint_bind)) continue;
                to_body[static_cast<size_t>(b)] =
                    multiply(body.inverse_bind, multiply(joint_bind, skin.inverse_bind_matrices[j]));
                has_frame[static_cast<size_t>(b)] = 1;
            }
        }
        for (const ScenePrimitive& primitive : scene.meshes[static_cast<size_t>(node.mesh)].primitives) {
            const SkinnedMeshView view{primitive.positions, primitive.indices, primitive.influences_per_vertex,
                                       primitive.joints, primitive.weights};
            auto owners = assignVertexOwners(view, grouping, AssignMode::Dominant, 0.5);
            if (!owners) return owners.error();
            auto seams = computeSeamPoints(view, *owners, grouping);
            if (!seams) return seams.error();
            for (size_t b = 0; b < partition.bodies.size(); ++b) {
                if (seams->points[b].empty() || !has_frame[b]) continue;
                std::vector<Vec3>& points = partition.bodies[b].points;
                points.reserve(points.size() + seams->points[b].size());
                for (const Vec3& p : seams->points[b])
                    points.push_back(transformPoint(to_body[b], p));
            }
        }
    }
    return Ok{};
}

}  // namespace proxycook
