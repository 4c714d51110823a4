// Vertex-to-bone partition: skinned vertices by weight, rigid attachments by the node chain, then exclusion and
// small-bone merging bottom-up. See bones.h for the rules; the comments here say why they are done this way.
#include "skin/bones.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/name_match.h"
#include "skin/seams.h"

namespace proxycook {
namespace {

// One joint node that may become a body: the first (skin, joint) that lists it.
struct Candidate {
    int node = -1;
    int skin = -1;
    int joint = -1;
    Mat4 inverse_bind;  // model space -> joint bind frame
    Mat4 bind;          // its inverse: joint bind frame -> model space
    bool included = true;
    bool removed = false;
    std::vector<Vec3> points;
    std::vector<int> merged_nodes;
};

std::string quoted(const std::string& name) { return "'" + name + "'"; }

std::string describeJoint(int skin, int joint, int node, const std::string& name) {
    return "skin " + std::to_string(skin) + " joint " + std::to_string(joint) + " node " + std::to_string(node) + " " +
           quoted(name);
}

std::string describeNumber(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
    return buffer;
}

Error invalidScene(const std::string& where, const std::string& what) {
    return makeError(ErrorKind::InvalidInput, {}, where, what, "invalid-skin");
}

// Distinct points after exact deduplication (the hull welds; this is the count the user's --min-points means).
size_t countDistinct(std::vector<Vec3> points) {
    auto less = [](const Vec3& a, const Vec3& b) {
        if (a.x != b.x) return a.x < b.x;
        if (a.y != b.y) return a.y < b.y;
        return a.z < b.z;
    };
    std::sort(points.begin(), points.end(), less);
    return static_cast<size_t>(std::unique(points.begin(), points.end()) - points.begin());
}

double pointsDiagonal(const std::vector<Vec3>& points) {
    Aabb box;
    for (const Vec3& p : points)
        box.add(p);
    return box.diagonal();
}

// Appends `from`'s points, carried from its bind frame into `to`'s (p_to = IBM_to * IBM_from^-1 * p_from), and
// its node and merged nodes to `to`'s merged nodes.
void movePoints(const Mat4& to_inverse_bind, const Mat4& from_bind, std::vector<Vec3>& from_points,
                std::vector<Vec3>& to_points) {
    const Mat4 carry = multiply(to_inverse_bind, from_bind);
    to_points.reserve(to_points.size() + from_points.size());
    for (const Vec3& p : from_points)
        to_points.push_back(transformPoint(carry, p));
    from_points.clear();
    from_points.shrink_to_fit();
}

void addMergedNodes(std::vector<int>& into, int node, const std::vector<int>& more) {
    into.push_back(node);
    into.insert(into.end(), more.begin(), more.end());
    std::sort(into.begin(), into.end());
    into.erase(std::unique(into.begin(), into.end()), into.end());
}

struct NameFilter {
    std::optional<NameRegex> include;
    std::optional<NameRegex> exclude;

    bool accepts(const std::string& name) const {
        if (include && !include->search(name)) return false;
        if (exclude && exclude->search(name)) return false;
        return true;
    }
};

// RE2 (common/name_match.h): linear in the name's length, whatever the pattern.
Result<std::optional<NameRegex>> compileRegex(const std::string& pattern, const std::string& option) {
    if (pattern.empty()) return std::optional<NameRegex>{};
    auto re = NameRegex::compile(pattern, option);
    if (!re) return re.error();
    return std::optional<NameRegex>{std::move(re).value()};
}

Status checkSettings(const PartitionSettings& settings) {
    if (settings.assign == AssignMode::Threshold &&
        !(settings.weight_threshold > 0 && settings.weight_threshold <= 1)) {
        return makeError(ErrorKind::Usage, {}, "--weight-threshold",
                         "must be in (0, 1], got " + describeNumber(settings.weight_threshold), "bad-value");
    }
    if (settings.min_points < 0) {
        return makeError(ErrorKind::Usage, {}, "--min-points",
                         "must not be negative, got " + std::to_string(settings.min_points), "bad-value");
    }
    if (!(settings.min_size >= 0) || !std::isfinite(settings.min_size)) {
        return makeError(ErrorKind::Usage, {}, "--min-size",
                         "must be finite and not negative, got " + describeNumber(settings.min_size), "bad-value");
    }
    return Ok{};
}

// Structural checks the loader already guarantees; repeated here because Scene may be built by other code (tests,
// the mesh readers) and an out-of-range index must not become undefined behaviour.
Status checkScene(const Scene& scene) {
    const int node_count = static_cast<int>(scene.nodes.size());
    for (int n = 0; n < node_count; ++n) {
        const SceneNode& node = scene.nodes[static_cast<size_t>(n)];
        const std::string where = "node " + std::to_string(n) + " " + quoted(node.name);
        if (node.parent < -1 || node.parent >= node_count) return invalidScene(where, "parent index out of range");
        if (node.mesh < -1 || node.mesh >= static_cast<int>(scene.meshes.size())) {
            return invalidScene(where, "mesh index out of range");
        }
        if (node.skin < -1 || node.skin >= static_cast<int>(scene.skins.size())) {
            return invalidScene(where, "skin index out of range");
        }
    }
    // Every parent chain must reach a root. Each node is walked once (0 unvisited, 1 on the current chain, 2 known
    // to reach a root), so a 100,000-node chain costs 100,000 steps, not 5e9.
    std::vector<uint8_t> state(static_cast<size_t>(node_count), 0);
    for (int start = 0; start < node_count; ++start) {
        std::vector<int> chain;
        int cur = start;
        while (cur >= 0 && state[static_cast<size_t>(cur)] == 0) {
            state[static_cast<size_t>(cur)] = 1;
            chain.push_back(cur);
            cur = scene.nodes[static_cast<size_t>(cur)].parent;
        }
        if (cur >= 0 && state[static_cast<size_t>(cur)] == 1)
            return invalidScene(
                "node " + std::to_string(start) + " " + quoted(scene.nodes[static_cast<size_t>(start)].name),
                "node parents form a cycle");
        for (int c : chain)
            state[static_cast<size_t>(c)] = 2;
    }
    for (size_t s = 0; s < scene.skins.size(); ++s) {
        const SceneSkin& skin = scene.skins[s];
        const std::string where = "skin " + std::to_string(s) + " " + quoted(skin.name);
        if (skin.inverse_bind_matrices.size() != skin.joints.size()) {
            return invalidScene(where, std::to_string(skin.inverse_bind_matrices.size()) +
                                           " inverse bind matrices for " + std::to_string(skin.joints.size()) +
                                           " joints");
        }
        for (size_t j = 0; j < skin.joints.size(); ++j) {
            const int node = skin.joints[j];
            if (node < 0 || node >= node_count) {
                return invalidScene(where + " joint " + std::to_string(j),
                                    "joint node " + std::to_string(node) + " out of range");
            }
            Mat4 inverse;
            if (!isAffine(skin.inverse_bind_matrices[j]) || !invertAffine(skin.inverse_bind_matrices[j], inverse)) {
                return invalidScene(describeJoint(static_cast<int>(s), static_cast<int>(j), node,
                                                  scene.nodes[static_cast<size_t>(node)].name),
                                    "inverse bind matrix is not an invertible affine matrix");
            }
        }
    }
    return Ok{};
}

int nodeDepth(const Scene& scene, int node) {
    int depth = 0;
    for (int cur = scene.nodes[static_cast<size_t>(node)].parent; cur >= 0;
         cur = scene.nodes[static_cast<size_t>(cur)].parent) {
        ++depth;
    }
    return depth;
}

// Nearest proper ancestor of `node` whose candidate is still alive, or -1.
int nearestAliveAncestor(const Scene& scene, const std::vector<int>& candidate_of_node,
                         const std::vector<Candidate>& candidates, int node) {
    for (int cur = scene.nodes[static_cast<size_t>(node)].parent; cur >= 0;
         cur = scene.nodes[static_cast<size_t>(cur)].parent) {
        const int c = candidate_of_node[static_cast<size_t>(cur)];
        if (c >= 0 && !candidates[static_cast<size_t>(c)].removed) return c;
    }
    return -1;
}

struct VertexCounts {
    size_t count = 0;
    std::string detail;  // "node 3 'Body': 5, node 7 'Hat': 2"

    void add(size_t n, int node, const std::string& name) {
        if (n == 0) return;
        count += n;
        if (!detail.empty()) detail += ", ";
        detail += "node " + std::to_string(node) + " " + quoted(name) + ": " + std::to_string(n);
    }
};

// Skinned mesh instance at node `n`: every vertex of every primitive to joint(s) of the node's skin, in that
// joint's bind frame.
Status gatherSkinnedPoints(const Scene& scene, int n, const std::vector<int>& candidate_of_node,
                           const PartitionSettings& settings, std::vector<Candidate>& candidates,
                           VertexCounts& unweighted, VertexCounts& unassigned) {
    const SceneNode& node = scene.nodes[static_cast<size_t>(n)];
    const SceneSkin& skin = scene.skins[static_cast<size_t>(node.skin)];
    const SceneMesh& mesh = scene.meshes[static_cast<size_t>(node.mesh)];
    size_t node_unweighted = 0, node_unassigned = 0;
    std::vector<std::pair<uint32_t, double>> influences;  // (joint, summed weight), weight > 0
    for (const ScenePrimitive& primitive : mesh.primitives) {
        const std::string where = "node " + std::to_string(n) + " " + quoted(node.name) + " mesh " +
                                  std::to_string(node.mesh) + " " + quoted(mesh.name) + " primitive " +
                                  std::to_string(primitive.index);
        const size_t k = primitive.influences_per_vertex < 0 ? 0 : static_cast<size_t>(primitive.influences_per_vertex);
        if (primitive.joints.size() != primitive.positions.size() * k ||
            primitive.weights.size() != primitive.positions.size() * k) {
            return invalidScene(where, "joint/weight arrays do not match the vertex count");
        }
        for (size_t v = 0; v < primitive.positions.size(); ++v) {
            influences.clear();
            for (size_t slot = 0; slot < k; ++slot) {
                const double w = primitive.weights[v * k + slot];
                if (!(w > 0)) continue;  // zero (or NaN, which the loader rejects) never assigns
                const uint32_t j = primitive.joints[v * k + slot];
                if (j >= skin.joints.size()) {
                    return invalidScene(where, "vertex " + std::to_string(v) + " uses joint " + std::to_string(j) +
                                                   " of skin " + std::to_string(node.skin) + " which has " +
                                                   std::to_string(skin.joints.size()) + " joints");
                }
                // A joint repeated in several slots acts with the sum of its weights (skinning is linear).
                auto it = std::find_if(influences.begin(), influences.end(),
                                       [j](const auto& influence) { return influence.first == j; });
                if (it == influences.end()) {
                    influences.emplace_back(j, w);
                } else {
                    it->second += w;
                }
            }
            if (influences.empty()) {
                ++node_unweighted;
                continue;
            }
            auto assign = [&](uint32_t j) {
                const int c = candidate_of_node[static_cast<size_t>(skin.joints[j])];
                candidates[static_cast<size_t>(c)].points.push_back(
                    transformPoint(skin.inverse_bind_matrices[j], primitive.positions[v]));
            };
            if (settings.assign != AssignMode::Threshold) {  // Dominant, Split
                size_t best = 0;
                for (size_t i = 1; i < influences.size(); ++i) {
                    const auto& a = influences[i];
                    const auto& b = influences[best];
                    if (a.second > b.second || (a.second == b.second && a.first < b.first)) best = i;
                }
                assign(influences[best].first);
            } else {
                // Ascending joint index, so a vertex's copies land in a fixed order.
                std::sort(influences.begin(), influences.end());
                bool any = false;
                for (const auto& [j, w] : influences) {
                    if (w >= settings.weight_threshold) {
                        assign(j);
                        any = true;
                    }
                }
                if (!any) ++node_unassigned;
            }
        }
    }
    unweighted.add(node_unweighted, n, node.name);
    unassigned.add(node_unassigned, n, node.name);
    return Ok{};
}

}  // namespace

Result<Partition> partitionBones(const Scene& scene, const PartitionSettings& settings) {
    if (Status status = checkSettings(settings); !status) return status.error();
    NameFilter filter;
    {
        auto include = compileRegex(settings.include_regex, "--include");
        if (!include) return include.error();
        auto exclude = compileRegex(settings.exclude_regex, "--exclude");
        if (!exclude) return exclude.error();
        filter.include = std::move(include).value();
        filter.exclude = std::move(exclude).value();
    }
    if (Status status = checkScene(scene); !status) return status.error();

    Partition partition;
    const size_t node_count = scene.nodes.size();

    // Candidates in skin, joint order; a node listed again by a later skin keeps its first listing.
    std::vector<Candidate> candidates;
    std::vector<int> candidate_of_node(node_count, -1);
    for (size_t s = 0; s < scene.skins.size(); ++s) {
        const SceneSkin& skin = scene.skins[s];
        for (size_t j = 0; j < skin.joints.size(); ++j) {
            const int node = skin.joints[j];
            if (candidate_of_node[static_cast<size_t>(node)] >= 0) continue;
            Candidate c;
            c.node = node;
            c.skin = static_cast<int>(s);
            c.joint = static_cast<int>(j);
            c.inverse_bind = skin.inverse_bind_matrices[j];
            invertAffine(c.inverse_bind, c.bind);  // checkScene proved it invertible
            c.included = filter.accepts(scene.nodes[static_cast<size_t>(node)].name);
            candidate_of_node[static_cast<size_t>(node)] = static_cast<int>(candidates.size());
            candidates.push_back(std::move(c));
        }
    }

    // Points, node by node (so a mesh instanced by several nodes contributes once per instance).
    VertexCounts unweighted, unassigned;
    std::vector<int> collision_nodes;  // nodes whose mesh is collision geometry, skipped
    for (size_t n = 0; n < node_count; ++n) {
        const SceneNode& node = scene.nodes[n];
        if (node.mesh < 0) continue;
        // A collider's mesh (an earlier cook's hulls, a hand-made proxy) is not the character's surface: taking it
        // in would grow every re-cooked hull by the old one.
        if (node.collision_geometry) {
            collision_nodes.push_back(static_cast<int>(n));
            continue;
        }
        const SceneMesh& mesh = scene.meshes[static_cast<size_t>(node.mesh)];
        if (node.skin >= 0) {
            Status status = gatherSkinnedPoints(scene, static_cast<int>(n), candidate_of_node, settings, candidates,
                                                unweighted, unassigned);
            if (!status) return status.error();
            continue;
        }
        // Rigid attachment: the nearest joint at or above the node; points through the local transforms from
        // below that joint down to the node (p_J = world(J)^-1 world(node) p, without forming either world).
        Mat4 to_joint;  // identity when the node is itself a joint
        int joint_node = static_cast<int>(n);
        while (joint_node >= 0 && candidate_of_node[static_cast<size_t>(joint_node)] < 0) {
            to_joint = multiply(scene.nodes[static_cast<size_t>(joint_node)].local, to_joint);
            joint_node = scene.nodes[static_cast<size_t>(joint_node)].parent;
        }
        if (joint_node < 0) {
            partition.warnings.push_back({"unattached-mesh", "node " + std::to_string(n) + " " + quoted(node.name) +
                                                                 " mesh " + std::to_string(node.mesh) + " " +
                                                                 quoted(mesh.name) +
                                                                 " is neither skinned nor under a joint; ignored"});
            continue;
        }
        Candidate& c = candidates[static_cast<size_t>(candidate_of_node[static_cast<size_t>(joint_node)])];
        for (const ScenePrimitive& primitive : mesh.primitives) {
            for (const Vec3& p : primitive.positions)
                c.points.push_back(transformPoint(to_joint, p));
        }
    }
    if (!collision_nodes.empty()) {
        std::string named;
        for (size_t k = 0; k < collision_nodes.size() && k < 3; ++k) {
            const int n = collision_nodes[k];
            named +=
                (k ? ", node " : "node ") + std::to_string(n) + " " + quoted(scene.nodes[static_cast<size_t>(n)].name);
        }
        if (collision_nodes.size() > 3) named += " and " + std::to_string(collision_nodes.size() - 3) + " more";
        partition.warnings.push_back(
            {"collision-mesh-ignored", std::to_string(collision_nodes.size()) +
                                           (collision_nodes.size() == 1 ? " node with a physics collider mesh ("
                                                                        : " nodes with physics collider meshes (") +
                                           named + ") ignored: collision geometry, not the character's surface"});
    }
    if (unweighted.count > 0) {
        partition.warnings.push_back({"unweighted-vertices", std::to_string(unweighted.count) +
                                                                 " skinned vertices with all-zero weights dropped (" +
                                                                 unweighted.detail + ")"});
    }
    if (unassigned.count > 0) {
        partition.warnings.push_back({"unassigned-vertices", std::to_string(unassigned.count) +
                                                                 " skinned vertices with no weight >= " +
                                                                 describeNumber(settings.weight_threshold) +
                                                                 " dropped (" + unassigned.detail + ")"});
    }

    // Bottom-up: deepest joints first (ties in skin, joint order), so a chain of small or excluded bones collapses
    // into the first ancestor that keeps a body, and every bone is judged with all its descendants' points.
    std::vector<int> order(candidates.size());
    std::vector<int> depth(candidates.size());
    for (size_t c = 0; c < candidates.size(); ++c) {
        order[c] = static_cast<int>(c);
        depth[c] = nodeDepth(scene, candidates[c].node);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&depth](int a, int b) { return depth[static_cast<size_t>(a)] > depth[static_cast<size_t>(b)]; });
    auto describe = [&scene](const Candidate& c) {
        return describeJoint(c.skin, c.joint, c.node, scene.nodes[static_cast<size_t>(c.node)].name);
    };
    auto merge_into = [&](Candidate& from, Candidate& to) {
        movePoints(to.inverse_bind, from.bind, from.points, to.points);
        addMergedNodes(to.merged_nodes, from.node, from.merged_nodes);
        from.merged_nodes.clear();
        from.removed = true;
    };
    for (int index : order) {
        Candidate& c = candidates[static_cast<size_t>(index)];
        if (!c.included) {
            const size_t count = c.points.size();
            const int target = count > 0 ? nearestAliveAncestor(scene, candidate_of_node, candidates, c.node) : -1;
            std::string message = describe(c) + ": excluded by --include/--exclude; ";
            if (count == 0) {
                message += "it has no points";
            } else if (target >= 0) {
                message +=
                    std::to_string(count) + " points merged into " + describe(candidates[static_cast<size_t>(target)]);
                merge_into(c, candidates[static_cast<size_t>(target)]);
            } else {
                message += "no ancestor joint to take its " + std::to_string(count) + " points; dropped";
            }
            c.removed = true;
            partition.warnings.push_back({"joint-excluded", message});
            continue;
        }
        if (c.points.empty()) {
            c.removed = true;
            partition.warnings.push_back({"joint-without-points", describe(c) + ": no points; no body"});
            continue;
        }
        std::string reason;
        const size_t distinct = countDistinct(c.points);
        if (distinct < static_cast<size_t>(settings.min_points)) {
            reason = std::to_string(distinct) + " distinct points, fewer than --min-points " +
                     std::to_string(settings.min_points);
        } else if (const double size = pointsDiagonal(c.points); size < settings.min_size) {
            reason = "size " + describeNumber(size) + " below --min-size " + describeNumber(settings.min_size);
        }
        if (reason.empty()) continue;
        const int target = nearestAliveAncestor(scene, candidate_of_node, candidates, c.node);
        if (target < 0) {
            partition.warnings.push_back(
                {"small-root-bone", describe(c) + ": " + reason + ", but no ancestor body to merge into; kept"});
            continue;
        }
        partition.warnings.push_back({"bone-merged", describe(c) + ": " + reason + "; merged into " +
                                                         describe(candidates[static_cast<size_t>(target)])});
        merge_into(c, candidates[static_cast<size_t>(target)]);
    }

    // Bodies in candidate (skin, joint) order; parents by the node hierarchy.
    std::vector<int> body_of_node(node_count, -1);
    for (Candidate& c : candidates) {
        if (c.removed) continue;
        BonePoints body;
        body.name = scene.nodes[static_cast<size_t>(c.node)].name;
        body.node = c.node;
        body.skin = c.skin;
        body.joint = c.joint;
        body.merged_nodes = std::move(c.merged_nodes);
        body.inverse_bind = c.inverse_bind;
        body.points = std::move(c.points);
        body_of_node[static_cast<size_t>(c.node)] = static_cast<int>(partition.bodies.size());
        partition.bodies.push_back(std::move(body));
    }
    for (BonePoints& body : partition.bodies) {
        for (int cur = scene.nodes[static_cast<size_t>(body.node)].parent; cur >= 0;
             cur = scene.nodes[static_cast<size_t>(cur)].parent) {
            if (body_of_node[static_cast<size_t>(cur)] >= 0) {
                body.parent_body = body_of_node[static_cast<size_t>(cur)];
                break;
            }
        }
    }
    if (settings.assign == AssignMode::Split) {
        if (Status status = addSeamPointsToPartition(scene, partition); !status) return status.error();
    }
    return partition;
}

bool mergeBodyIntoParent(Partition& partition, int index, const std::string& why) {
    if (index < 0 || static_cast<size_t>(index) >= partition.bodies.size()) return false;
    const int parent = partition.bodies[static_cast<size_t>(index)].parent_body;
    if (parent < 0 || static_cast<size_t>(parent) >= partition.bodies.size() || parent == index) return false;
    BonePoints& child = partition.bodies[static_cast<size_t>(index)];
    BonePoints& target = partition.bodies[static_cast<size_t>(parent)];
    Mat4 child_bind;
    if (!invertAffine(child.inverse_bind, child_bind)) return false;

    partition.warnings.push_back(
        {"bone-merged", describeJoint(child.skin, child.joint, child.node, child.name) + ": " + why + "; merged into " +
                            describeJoint(target.skin, target.joint, target.node, target.name)});
    movePoints(target.inverse_bind, child_bind, child.points, target.points);
    addMergedNodes(target.merged_nodes, child.node, child.merged_nodes);

    partition.bodies.erase(partition.bodies.begin() + index);
    for (BonePoints& body : partition.bodies) {
        if (body.parent_body == index) {
            body.parent_body = parent;
        }
        if (body.parent_body > index) --body.parent_body;
    }
    return true;
}

}  // namespace proxycook
