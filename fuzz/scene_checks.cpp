// See scene_checks.h.
#include "scene_checks.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "fuzz_support.h"

namespace proxycook::fuzz {

void checkScene(const Scene& scene) {
    const size_t nodes = scene.nodes.size();
    for (size_t n = 0; n < nodes; ++n) {
        const proxycook::SceneNode& node = scene.nodes[n];
        if (node.parent >= int(nodes) || node.parent < -1) failInvariant("node parent out of range");
        for (int child : node.children)
            if (child < 0 || size_t(child) >= nodes || scene.nodes[size_t(child)].parent != int(n))
                failInvariant("node " + std::to_string(n) + " lists a child that does not name it as parent");
        if (node.mesh >= int(scene.meshes.size()) || node.skin >= int(scene.skins.size()))
            failInvariant("node " + std::to_string(n) + " names a mesh or skin out of range");
    }
    for (const proxycook::SceneMesh& mesh : scene.meshes)
        for (const proxycook::ScenePrimitive& prim : mesh.primitives) {
            if (prim.indices.size() % 3 != 0) failInvariant("a primitive's index count is not a multiple of 3");
            for (uint32_t i : prim.indices)
                if (i >= prim.positions.size()) failInvariant("a primitive index is out of range");
            for (const proxycook::Vec3& p : prim.positions)
                if (!proxycook::isFinite(p)) failInvariant("a loaded position is not finite");
            const size_t slots = prim.positions.size() * size_t(std::max(prim.influences_per_vertex, 0));
            if (prim.joints.size() != slots || prim.weights.size() != slots)
                failInvariant("joints/weights arrays do not match influences_per_vertex");
            for (double w : prim.weights)
                if (!(w >= 0) || !std::isfinite(w)) failInvariant("a loaded weight is negative or not finite");
        }
    for (const proxycook::SceneSkin& skin : scene.skins) {
        if (skin.inverse_bind_matrices.size() != skin.joints.size())
            failInvariant("a skin has not one inverse bind matrix per joint");
        for (int j : skin.joints)
            if (j < 0 || size_t(j) >= nodes) failInvariant("a skin joint is out of range");
    }
}

}  // namespace proxycook::fuzz
