// The benchmark character: many joints, each owning a deformed ellipsoid cloud in its own frame, weights split
// between the joint (dominant, > 0.5) and its parent. Not committed; the benchmark generates it on the fly.
#include <cmath>
#include <random>
#include <stdexcept>

#include "characters.h"

namespace proxycook::gen {

namespace {

// Uniform double in [0, 1) from two raw mt19937 draws (53 bits). Avoids std::uniform_real_distribution, whose
// algorithm differs between standard libraries, so the file is the same everywhere.
double uniform(std::mt19937& rng) {
    const std::uint64_t a = rng() >> 5, b = rng() >> 6;  // 27 + 26 bits
    return static_cast<double>((a << 26) | b) * (1.0 / 9007199254740992.0);
}

double between(std::mt19937& rng, double lo, double hi) { return lo + (hi - lo) * uniform(rng); }

}  // namespace

std::string makeBigCharacter(int vertices, int joints, std::uint32_t seed) {
    if (joints < 1 || joints > 65535) throw std::runtime_error("--joints must be in [1, 65535]");
    if (vertices < 4 * joints) throw std::runtime_error("--vertices must be at least 4 per joint");
    std::mt19937 rng(seed);

    // Skeleton: chains of about 8 joints, each new chain starting at a random earlier joint. Every joint is offset
    // along its parent's x by the parent's bone length and turned by a random rotation.
    std::vector<NodeSpec> specs;
    std::vector<double> bone_length;
    for (int j = 0; j < joints; ++j) {
        NodeSpec spec;
        spec.name = "joint_" + std::to_string(j);
        if (j == 0) {
            spec.translation = {0, 1, 0};
        } else {
            spec.parent = (j % 8 == 0) ? static_cast<int>(rng() % static_cast<std::uint32_t>(j)) : j - 1;
            spec.translation = {bone_length[static_cast<std::size_t>(spec.parent)], 0, 0};
            double q[4];
            double norm = 0;
            do {
                norm = 0;
                for (double& c : q) {
                    c = between(rng, -1, 1);
                    norm += c * c;
                }
            } while (norm > 1 || norm < 1e-4);
            norm = std::sqrt(norm);
            spec.rotation = {q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm};
        }
        bone_length.push_back(between(rng, 0.08, 0.25));
        specs.push_back(spec);
    }
    std::vector<Mat4> world;
    for (const NodeSpec& spec : specs) {
        const Mat4 local = composeTrs(spec.translation, spec.rotation, {1, 1, 1});
        world.push_back(spec.parent < 0 ? local : multiply(world[static_cast<std::size_t>(spec.parent)], local));
    }

    const bool byte_joints = joints <= 256;
    std::string positions, joint_bytes, weights, indices;
    positions.reserve(static_cast<std::size_t>(vertices) * 12);
    weights.reserve(static_cast<std::size_t>(vertices) * 16);
    Aabb bounds;
    int base = 0;
    std::size_t index_count = 0;
    for (int j = 0; j < joints; ++j) {
        const int n = vertices / joints + (j < vertices % joints ? 1 : 0);
        const double length = bone_length[static_cast<std::size_t>(j)];
        const Vec3 radii{length / 2, between(rng, 0.02, 0.06), between(rng, 0.02, 0.06)};
        const double wobble = between(rng, 0.05, 0.25);  // deformation amplitude
        const int parent = specs[static_cast<std::size_t>(j)].parent;
        for (int v = 0; v < n; ++v) {
            Vec3 d;  // uniform in the unit ball (rejection), pushed towards the surface
            do {
                d = {between(rng, -1, 1), between(rng, -1, 1), between(rng, -1, 1)};
            } while (dot(d, d) > 1 || dot(d, d) < 1e-6);
            const double r = std::cbrt(between(rng, 0.3, 1.0)) / std::sqrt(dot(d, d));
            const double deform = 1 + wobble * std::sin(3 * d.x) * std::cos(2 * d.y + d.z);
            const Vec3 local{radii.x + radii.x * d.x * r * deform, radii.y * d.y * r * deform,
                             radii.z * d.z * r * deform};
            const Vec3 p = transformPoint(world[static_cast<std::size_t>(j)], local);
            bounds.add({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
            for (int axis = 0; axis < 3; ++axis)
                appendValue(positions, static_cast<float>(p[axis]));
            const float dominant = parent < 0 ? 1.0f : static_cast<float>(between(rng, 0.55, 1.0));
            // A weight that rounds to exactly 1 leaves the second slot unused: its joint index must then be 0.
            const int second = parent < 0 || dominant == 1.0f ? 0 : parent;
            if (byte_joints) {
                for (int k : {j, second, 0, 0})
                    appendValue(joint_bytes, static_cast<std::uint8_t>(k));
            } else {
                for (int k : {j, second, 0, 0})
                    appendValue(joint_bytes, static_cast<std::uint16_t>(k));
            }
            for (float w : {dominant, 1.0f - dominant, 0.0f, 0.0f})
                appendValue(weights, w);
        }
        // Triangles over consecutive vertices of this cloud, wrapping so every vertex is referenced.
        for (int t = 0; t < (n + 2) / 3; ++t) {
            for (int k = 0; k < 3; ++k)
                appendValue(indices, static_cast<std::uint32_t>(base + (3 * t + k) % n));
            index_count += 3;
        }
        base += n;
    }

    GltfBuilder b = characterBuilder();
    const int position_accessor =
        b.addAccessor(b.addBufferView(positions, kArrayBuffer), 0, kFloat, vertices, "VEC3", false,
                      {bounds.min.x, bounds.min.y, bounds.min.z}, {bounds.max.x, bounds.max.y, bounds.max.z});
    const int joint_accessor = b.addAccessor(b.addBufferView(joint_bytes, kArrayBuffer), 0,
                                             byte_joints ? kUnsignedByte : kUnsignedShort, vertices, "VEC4");
    const int weight_accessor = b.addAccessor(b.addBufferView(weights, kArrayBuffer), 0, kFloat, vertices, "VEC4");
    const int index_accessor = b.addAccessor(b.addBufferView(indices, kElementArrayBuffer), 0, kUnsignedInt,
                                             static_cast<int>(index_count), "SCALAR");
    std::string ibm_bytes;
    for (const Mat4& m : world) {
        Mat4 inverse;
        if (!invertAffine(m, inverse)) throw std::runtime_error("singular joint matrix");
        for (double v : inverse.m)
            appendValue(ibm_bytes, static_cast<float>(v));
    }
    const int ibm = b.addAccessor(b.addBufferView(ibm_bytes, 0), 0, kFloat, joints, "MAT4");

    std::vector<Json> children(static_cast<std::size_t>(joints), Json::array());
    for (int j = 1; j < joints; ++j)
        children[static_cast<std::size_t>(specs[static_cast<std::size_t>(j)].parent)].push_back(j);
    for (int j = 0; j < joints; ++j) {
        Json node = nodeJson(specs[static_cast<std::size_t>(j)]);
        if (!children[static_cast<std::size_t>(j)].empty()) node["children"] = children[static_cast<std::size_t>(j)];
        b.doc["nodes"].push_back(node);
    }
    b.doc["nodes"].push_back(Json{{"name", "big_mesh"}, {"mesh", 0}, {"skin", 0}});
    b.doc["scenes"][0]["nodes"] = Json::array({0, joints});
    b.doc["meshes"].push_back(Json{
        {"name", "big_body"},
        {"primitives",
         Json::array(
             {Json{{"attributes",
                    {{"POSITION", position_accessor}, {"JOINTS_0", joint_accessor}, {"WEIGHTS_0", weight_accessor}}},
                   {"indices", index_accessor}}})}});
    Json skin_joints = Json::array();
    for (int j = 0; j < joints; ++j)
        skin_joints.push_back(j);
    b.doc["skins"].push_back(
        Json{{"name", "big_skin"}, {"inverseBindMatrices", ibm}, {"skeleton", 0}, {"joints", skin_joints}});
    return b.glb();
}

}  // namespace proxycook::gen
