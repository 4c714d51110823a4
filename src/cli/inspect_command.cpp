// proxycook inspect INPUT [--json]: skeleton tree, skins, meshes, per-joint vertex counts and the problems found.
#include <CLI/CLI.hpp>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cook/cook_file.h"

namespace proxycook::cli {

namespace {

using Json = nlohmann::ordered_json;

size_t vertexCount(const SceneMesh& mesh) {
    size_t n = 0;
    for (const ScenePrimitive& p : mesh.primitives)
        n += p.positions.size();
    return n;
}

size_t triangleCount(const SceneMesh& mesh) {
    size_t n = 0;
    for (const ScenePrimitive& p : mesh.primitives)
        n += p.indices.size() / 3;
    return n;
}

// Names come from the file: control characters are escaped (escapeControl), so a name cannot forge output lines.
std::string quoted(const std::string& name) { return "'" + escapeControl(name) + "'"; }

// Depth-first, with an explicit stack: a hostile file may chain a million nodes.
void printTree(const Scene& scene, const SceneInventory& inventory, int root) {
    std::vector<std::pair<int, int>> stack{{root, 0}};
    while (!stack.empty()) {
        const auto [node, depth] = stack.back();
        stack.pop_back();
        const SceneNode& n = scene.nodes[static_cast<size_t>(node)];
        // Indentation stops growing at kMaxIndentDepth (the depth is printed instead), so the output stays linear
        // in the node count: a 100,000-node chain would otherwise print 10^10 spaces.
        constexpr int kMaxIndentDepth = 32;
        if (depth <= kMaxIndentDepth)
            std::cout << std::string(static_cast<size_t>(2 * depth + 2), ' ');
        else
            std::cout << std::string(static_cast<size_t>(2 * kMaxIndentDepth + 2), ' ') << "(depth " << depth << ") ";
        std::cout << "node " << node << " " << quoted(n.name);
        if (auto it = inventory.joint_uses.find(node); it != inventory.joint_uses.end()) {
            for (const JointUse& use : it->second)
                std::cout << " [skin " << use.skin << " joint " << use.joint << "]";
            auto count = inventory.points_per_node.find(node);
            std::cout << " " << (count == inventory.points_per_node.end() ? 0 : count->second) << " points";
        }
        if (n.mesh >= 0) std::cout << " mesh " << n.mesh;
        if (n.skin >= 0) std::cout << " skin " << n.skin;
        std::cout << "\n";
        for (auto child = n.children.rbegin(); child != n.children.rend(); ++child)
            stack.emplace_back(*child, depth + 1);
    }
}

Json inventoryJson(const Scene& scene, const SceneInventory& inventory) {
    Json out;
    out["file"] = scene.file;
    out["sha256"] = scene.sha256;
    Json nodes = Json::array();
    for (size_t i = 0; i < scene.nodes.size(); ++i) {
        const SceneNode& n = scene.nodes[i];
        Json node;
        node["index"] = i;
        node["name"] = n.name;
        node["parent"] = n.parent >= 0 ? Json(n.parent) : Json(nullptr);
        node["children"] = n.children;
        node["mesh"] = n.mesh >= 0 ? Json(n.mesh) : Json(nullptr);
        node["skin"] = n.skin >= 0 ? Json(n.skin) : Json(nullptr);
        Json joints = Json::array();
        if (auto it = inventory.joint_uses.find(static_cast<int>(i)); it != inventory.joint_uses.end()) {
            for (const JointUse& use : it->second)
                joints.push_back({{"skin", use.skin}, {"joint", use.joint}});
        }
        node["joints"] = joints;
        auto count = inventory.points_per_node.find(static_cast<int>(i));
        node["points"] = count == inventory.points_per_node.end() ? 0 : count->second;
        nodes.push_back(node);
    }
    out["nodes"] = nodes;
    Json skins = Json::array();
    for (const SceneSkin& s : scene.skins) {
        skins.push_back(
            {{"name", s.name}, {"joints", s.joints}, {"skeleton", s.skeleton >= 0 ? Json(s.skeleton) : Json(nullptr)}});
    }
    out["skins"] = skins;
    Json meshes = Json::array();
    for (const SceneMesh& m : scene.meshes) {
        meshes.push_back({{"name", m.name},
                          {"primitives", m.primitives.size()},
                          {"vertices", vertexCount(m)},
                          {"triangles", triangleCount(m)}});
    }
    out["meshes"] = meshes;
    Json problems = Json::array();
    for (const Warning& w : inventory.problems)
        problems.push_back({{"code", w.code}, {"message", w.message}});
    out["problems"] = problems;
    return out;
}

Json physicsJson(const PhysicsReadback& physics) {
    Json bodies = Json::array();
    for (const PhysicsBodyReadback& b : physics.bodies) {
        Json body{{"node", b.node},
                  {"name", b.name},
                  {"parentNode", b.parent_node >= 0 ? Json(b.parent_node) : Json(nullptr)},
                  {"extension", b.extension},
                  {"kinematic", b.is_kinematic},
                  {"mesh", b.mesh >= 0 ? Json(b.mesh) : Json(nullptr)},
                  {"convexHull", b.convex_hull},
                  {"dracoCompressed", b.draco_compressed},
                  {"vertices", b.vertices.size()}};
        if (b.has_mass) body["mass"] = b.mass;
        if (!b.implicit_shape.empty()) body["shape"] = b.implicit_shape;  // --shape primitive colliders
        bodies.push_back(body);
    }
    return bodies;
}

class InspectCommand final : public Command {
public:
    void registerOn(CLI::App& app) override {
        sub_ = app.add_subcommand(
            "inspect", "Print the skeleton tree, skins, meshes, per-joint vertex counts and problems found.");
        sub_->add_option("input", input_, "Input .gltf or .glb file")->required();
        sub_->add_flag("--json", json_, "Print the same as JSON");
        sub_->add_option("--allow-path", load_.allowed_dirs,
                         "Also let external buffer URIs resolve into this folder (repeatable)");
    }

    bool chosen() const override { return sub_->parsed(); }

    int run() override {
        auto scene = loadScene(input_, load_);
        if (!scene) return reporter_.fail(scene.error());
        const SceneInventory inventory = takeInventory(*scene);
        auto physics = readScenePhysics(*scene);
        if (!physics) return reporter_.fail(physics.error());
        if (json_) {
            Json out = inventoryJson(*scene, inventory);
            out["physicsBodies"] = physicsJson(*physics);
            if (!physics->joints.empty()) {
                Json joints = Json::array();
                for (const PhysicsJointReadback& j : physics->joints) {
                    Json joint{{"node", j.node},
                               {"name", j.name},
                               {"bodyNode", j.parent_node},
                               {"connectedNode", j.connected_node},
                               {"connectedBodyNode", j.connected_parent},
                               {"joint", j.joint}};
                    if (j.has_swing) joint["swing"] = j.swing;
                    if (j.has_twist) joint["twist"] = Json::array({j.twist_min, j.twist_max});
                    if (j.has_swing1) joint["swing1"] = Json::array({j.swing1_min, j.swing1_max});
                    if (j.has_swing2) joint["swing2"] = Json::array({j.swing2_min, j.swing2_max});
                    joints.push_back(joint);
                }
                out["physicsJoints"] = joints;
            }
            std::cout << out.dump(2, ' ', false, Json::error_handler_t::replace) << "\n";
            return 0;
        }
        std::cout << scene->file << " (sha256 " << scene->sha256 << ")\n";
        std::cout << scene->nodes.size() << " nodes, " << scene->meshes.size() << " meshes, " << scene->skins.size()
                  << " skins\n";
        for (size_t s = 0; s < scene->skins.size(); ++s) {
            std::cout << "skin " << s << " " << quoted(scene->skins[s].name) << ": " << scene->skins[s].joints.size()
                      << " joints\n";
        }
        for (size_t m = 0; m < scene->meshes.size(); ++m) {
            const SceneMesh& mesh = scene->meshes[m];
            std::cout << "mesh " << m << " " << quoted(mesh.name) << ": " << mesh.primitives.size() << " primitives, "
                      << vertexCount(mesh) << " vertices, " << triangleCount(mesh) << " triangles\n";
        }
        std::cout << "tree:\n";
        for (size_t i = 0; i < scene->nodes.size(); ++i) {
            if (scene->nodes[i].parent < 0) printTree(*scene, inventory, static_cast<int>(i));
        }
        std::cout << "physics bodies: " << physics->bodies.size() << "\n";
        for (const PhysicsBodyReadback& b : physics->bodies) {
            std::cout << "  node " << b.node << " " << quoted(b.name) << " (" << b.extension << ", "
                      << (b.is_kinematic ? "kinematic" : "dynamic");
            if (b.parent_node >= 0) std::cout << ", child of node " << b.parent_node;
            if (b.has_mass) std::cout << ", mass " << b.mass << " kg";
            if (!b.implicit_shape.empty()) std::cout << ", shape " << b.implicit_shape;
            std::cout << ", " << b.vertices.size() << " hull vertices" << (b.draco_compressed ? ", Draco" : "")
                      << ")\n";
        }
        if (!physics->joints.empty()) std::cout << "physics joints: " << physics->joints.size() << "\n";
        for (const PhysicsJointReadback& j : physics->joints) {
            std::cout << "  node " << j.node << " " << quoted(j.name) << " (body node " << j.parent_node
                      << ", connected node " << j.connected_node << " on body node " << j.connected_parent;
            if (j.has_swing) std::cout << ", swing " << j.swing * 180 / 3.141592653589793 << " deg";
            if (j.has_twist)
                std::cout << ", twist " << j.twist_min * 180 / 3.141592653589793 << ".."
                          << j.twist_max * 180 / 3.141592653589793 << " deg";
            if (j.has_swing1)
                std::cout << ", swing1 " << j.swing1_min * 180 / 3.141592653589793 << ".."
                          << j.swing1_max * 180 / 3.141592653589793 << " deg";
            if (j.has_swing2)
                std::cout << ", swing2 " << j.swing2_min * 180 / 3.141592653589793 << ".."
                          << j.swing2_max * 180 / 3.141592653589793 << " deg";
            std::cout << ")\n";
        }
        std::cout << "problems: " << (inventory.problems.empty() ? "none" : std::to_string(inventory.problems.size()))
                  << "\n";
        for (const Warning& w : inventory.problems)
            std::cout << "  " << w.code << ": " << escapeControl(w.message) << "\n";
        return 0;
    }

private:
    CLI::App* sub_ = nullptr;
    std::string input_;
    bool json_ = false;
    LoadOptions load_;
    Reporter reporter_;
};

}  // namespace

std::unique_ptr<Command> makeInspectCommand() { return std::make_unique<InspectCommand>(); }

}  // namespace proxycook::cli
