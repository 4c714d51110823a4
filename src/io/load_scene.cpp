// loadScene: the boundary. Reads the file, pre-checks it (gltf_precheck), lets tinygltf parse it with a
// filesystem confined to the allowed folders, then validates and converts everything into a Scene of doubles.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include <tiny_gltf.h>

#include "common/input_file.h"
#include "io/accessor_decode.h"
#include "io/gltf_container.h"
#include "io/gltf_precheck.h"
#include "io/scene.h"
#include "io/sha256.h"

namespace proxycook {
namespace {

namespace fs = std::filesystem;

constexpr double kWeightSumTolerance = 1e-4;
constexpr double kAffineRowTolerance = 1e-6;

std::string expandFilePathNone(const std::string& path, void*) { return path; }  // no ~ or $VAR expansion

// tinygltf never opens a file: every buffer's uri is replaced by a token naming the bytes the pre-check already
// read (bufferToken), and these callbacks serve them. So the files are read once, by one set of URI rules.
std::string bufferToken(size_t index) { return "proxycook-buffer-" + std::to_string(index); }

struct TokenFiles {
    std::map<std::string, const std::string*> by_token;
};

bool fileExistsToken(const std::string& path, void* user) {
    return static_cast<const TokenFiles*>(user)->by_token.count(path) > 0;
}

bool readWholeFileToken(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    const auto& files = static_cast<const TokenFiles*>(user)->by_token;
    const auto it = files.find(path);
    if (it == files.end()) {
        if (err) *err += "no such buffer: " + path;
        return false;
    }
    out->assign(it->second->begin(), it->second->end());
    return true;
}

bool writeWholeFileRefused(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err += "writing is not allowed while loading";
    return false;
}

// Images are never needed for collision cooking: accept every embedded image without decoding it.
bool loadImageNone(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                   void*) {
    return true;
}

std::string describe(const char* kind, size_t index, const std::string& name) {
    std::string s = std::string(kind) + " " + std::to_string(index);
    if (!name.empty()) s += " '" + name + "'";
    return s;
}

std::string formatNumber(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

// Index and joint values are integers in the file: print them exactly (65535, not 6.55e+04).
std::string formatInteger(double v) {
    if (v == std::floor(v) && std::fabs(v) < 9007199254740992.0) return std::to_string(int64_t(v));
    return formatNumber(v);
}

// tinygltf's messages are newline-separated sentences; join them into one line.
std::string joinLines(const std::string& text) {
    std::string out;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' '))
            line.pop_back();
        if (line.empty()) continue;
        if (!out.empty()) out += "; ";
        out += line;
    }
    return out;
}

const char* modeName(int mode) {
    switch (mode) {
        case TINYGLTF_MODE_POINTS:
            return "POINTS";
        case TINYGLTF_MODE_LINE:
            return "LINES";
        case TINYGLTF_MODE_LINE_LOOP:
            return "LINE_LOOP";
        case TINYGLTF_MODE_LINE_STRIP:
            return "LINE_STRIP";
        case TINYGLTF_MODE_TRIANGLES:
            return "TRIANGLES";
        case TINYGLTF_MODE_TRIANGLE_STRIP:
            return "TRIANGLE_STRIP";
        case TINYGLTF_MODE_TRIANGLE_FAN:
            return "TRIANGLE_FAN";
        default:
            return "unknown";
    }
}

bool allFinite(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

class SceneBuilder {
public:
    SceneBuilder(const tinygltf::Model& model, Scene& scene, DecodeBudget& budget, int first_synthetic_view)
        : model_(model), scene_(scene), budget_(budget), first_synthetic_view_(first_synthetic_view) {}

    Status build() {
        if (auto s = buildNodes(); !s) return s;
        if (auto s = buildSkins(); !s) return s;
        if (auto s = collectMeshJointLimits(); !s) return s;
        for (size_t m = 0; m < model_.meshes.size(); ++m)
            if (auto s = buildMesh(m); !s) return s;
        return Ok{};
    }

private:
    Error fail(const std::string& where, const std::string& what, std::string code = {}) const {
        return makeError(ErrorKind::InvalidInput, scene_.file, where, what, std::move(code));
    }
    std::string nodeName(int n) const { return describe("node", size_t(n), model_.nodes[size_t(n)].name); }

    Status buildNodes() {
        const size_t count = model_.nodes.size();
        scene_.nodes.resize(count);
        for (size_t n = 0; n < count; ++n) {
            const tinygltf::Node& src = model_.nodes[n];
            SceneNode& dst = scene_.nodes[n];
            const std::string where = describe("node", n, src.name);
            dst.name = src.name;
            if (src.mesh < -1 || src.mesh >= int(model_.meshes.size()))
                return fail(where, "mesh " + std::to_string(src.mesh) + " does not exist");
            if (src.skin < -1 || src.skin >= int(model_.skins.size()))
                return fail(where, "skin " + std::to_string(src.skin) + " does not exist");
            dst.mesh = src.mesh;
            dst.skin = src.skin;
            if (auto s = buildLocalTransform(src, where, dst.local); !s) return s;
            for (int child : src.children)
                if (child < 0 || size_t(child) >= count)
                    return fail(where, "child " + std::to_string(child) + " does not exist (the file has " +
                                           std::to_string(count) + " nodes)");
            dst.children = src.children;
        }
        // Parents from children: glTF nodes form a forest, so every node has at most one parent.
        for (size_t n = 0; n < count; ++n) {
            for (int child : scene_.nodes[n].children) {
                if (size_t(child) == n) return fail(nodeName(int(n)), "the node lists itself as a child", "cycle");
                SceneNode& c = scene_.nodes[size_t(child)];
                if (c.parent != -1)
                    return fail(nodeName(child),
                                "the node has two parents (" + nodeName(c.parent) + " and " + nodeName(int(n)) + ")",
                                "two-parents");
                c.parent = int(n);
            }
        }
        // With one parent each, a cycle is a parent chain that never reaches a root. 0 unvisited, 1 on the
        // current chain, 2 known to reach a root.
        std::vector<uint8_t> state(count, 0);
        for (size_t start = 0; start < count; ++start) {
            std::vector<int> chain;
            int n = int(start);
            while (n != -1 && state[size_t(n)] == 0) {
                state[size_t(n)] = 1;
                chain.push_back(n);
                n = scene_.nodes[size_t(n)].parent;
            }
            if (n != -1 && state[size_t(n)] == 1)
                return fail(nodeName(n), "the node hierarchy has a cycle through this node", "cycle");
            for (int c : chain)
                state[size_t(c)] = 2;
        }
        markCollisionGeometry();
        return Ok{};
    }

    // Nodes whose mesh is collision geometry (SceneNode::collision_geometry). Only the presence of a collider or
    // trigger member matters; the extension's content is not validated here (we never use it as geometry).
    void markCollisionGeometry() {
        const size_t count = model_.nodes.size();
        for (size_t n = 0; n < count; ++n) {
            const tinygltf::ExtensionMap& extensions = model_.nodes[n].extensions;
            for (const char* name : {"KHR_physics_rigid_bodies", "OMI_physics_body"}) {
                const auto it = extensions.find(name);
                if (it == extensions.end() || !it->second.IsObject()) continue;
                for (const char* part : {"collider", "trigger"}) {
                    if (!it->second.Has(part)) continue;
                    scene_.nodes[n].collision_geometry = true;
                    const tinygltf::Value& geometry = it->second.Get(part).Get("geometry");
                    if (!geometry.IsObject() || !geometry.Has("node") || !geometry.Get("node").IsInt()) continue;
                    const int g = geometry.Get("node").GetNumberAsInt();
                    if (g >= 0 && size_t(g) < count) scene_.nodes[size_t(g)].collision_geometry = true;
                }
            }
        }
    }

    Status buildLocalTransform(const tinygltf::Node& src, const std::string& where, Mat4& local) const {
        if (!src.matrix.empty()) {
            if (src.matrix.size() != 16)
                return fail(where, "matrix has " + std::to_string(src.matrix.size()) + " numbers, expected 16");
            if (!allFinite(src.matrix)) return fail(where, "matrix has a non-finite element", "non-finite");
            std::copy(src.matrix.begin(), src.matrix.end(), local.m.begin());
            return Ok{};
        }
        Vec3 t{0, 0, 0}, s{1, 1, 1};
        Quat r{0, 0, 0, 1};
        auto sized = [&](const std::vector<double>& v, size_t n, const char* what) -> Status {
            if (!v.empty() && v.size() != n)
                return fail(where, std::string(what) + " has " + std::to_string(v.size()) + " numbers, expected " +
                                       std::to_string(n));
            if (!allFinite(v)) return fail(where, std::string(what) + " has a non-finite element", "non-finite");
            return Ok{};
        };
        if (auto st = sized(src.translation, 3, "translation"); !st) return st;
        if (auto st = sized(src.rotation, 4, "rotation"); !st) return st;
        if (auto st = sized(src.scale, 3, "scale"); !st) return st;
        if (!src.translation.empty()) t = {src.translation[0], src.translation[1], src.translation[2]};
        if (!src.scale.empty()) s = {src.scale[0], src.scale[1], src.scale[2]};
        if (!src.rotation.empty()) {
            r = {src.rotation[0], src.rotation[1], src.rotation[2], src.rotation[3]};
            // Exporters write quaternions rounded to float; renormalise so T*R*S is exactly a rotation.
            const double len = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w);
            if (!(len > 1e-6))
                return fail(where, "rotation quaternion has length " + formatNumber(len), "bad-rotation");
            r = {r.x / len, r.y / len, r.z / len, r.w / len};
        }
        local = composeTrs(t, r, s);
        return Ok{};
    }

    Status buildSkins() {
        scene_.skins.resize(model_.skins.size());
        for (size_t k = 0; k < model_.skins.size(); ++k) {
            const tinygltf::Skin& src = model_.skins[k];
            SceneSkin& dst = scene_.skins[k];
            const std::string where = describe("skin", k, src.name);
            dst.name = src.name;
            if (src.joints.empty()) return fail(where, "the skin has no joints");
            for (size_t j = 0; j < src.joints.size(); ++j)
                if (src.joints[j] < 0 || size_t(src.joints[j]) >= model_.nodes.size())
                    return fail(where + " joint " + std::to_string(j),
                                "joint names node " + std::to_string(src.joints[j]) + ", which does not exist");
            dst.joints = src.joints;
            if (src.skeleton < -1 || src.skeleton >= int(model_.nodes.size()))
                return fail(where, "skeleton node " + std::to_string(src.skeleton) + " does not exist");
            dst.skeleton = src.skeleton;
            dst.inverse_bind_matrices.assign(src.joints.size(), Mat4{});
            if (src.inverseBindMatrices < 0) continue;  // identity (glTF 2.0 §5.25)
            AccessorContext ctx{
                &scene_.file, where + " accessor " + std::to_string(src.inverseBindMatrices) + " (inverseBindMatrices)",
                first_synthetic_view_};
            auto values = decodeAccessor(model_, src.inverseBindMatrices, TINYGLTF_TYPE_MAT4, ctx, budget_);
            if (!values) return values.error();
            const size_t ibm_count = values->size() / 16;
            if (ibm_count < src.joints.size())
                return fail(ctx.where, "has " + std::to_string(ibm_count) + " matrices for " +
                                           std::to_string(src.joints.size()) + " joints");
            for (size_t j = 0; j < src.joints.size(); ++j) {
                Mat4& ibm = dst.inverse_bind_matrices[j];
                std::copy(values->begin() + long(16 * j), values->begin() + long(16 * j + 16), ibm.m.begin());
                const std::string jwhere = where + " joint " + std::to_string(j) + " " + nodeName(src.joints[j]);
                if (!isFinite(ibm)) return fail(jwhere, "inverse bind matrix has a non-finite element", "non-finite");
                const bool affine = std::fabs(ibm.at(3, 0)) <= kAffineRowTolerance &&
                                    std::fabs(ibm.at(3, 1)) <= kAffineRowTolerance &&
                                    std::fabs(ibm.at(3, 2)) <= kAffineRowTolerance &&
                                    std::fabs(ibm.at(3, 3) - 1) <= kAffineRowTolerance;
                if (!affine)
                    return fail(jwhere, "inverse bind matrix is not affine (last row " + formatNumber(ibm.at(3, 0)) +
                                            " " + formatNumber(ibm.at(3, 1)) + " " + formatNumber(ibm.at(3, 2)) + " " +
                                            formatNumber(ibm.at(3, 3)) + ")");
                // Float exporters leave ~1e-8 noise in the last row; make it exact so isAffine holds downstream.
                ibm.at(3, 0) = ibm.at(3, 1) = ibm.at(3, 2) = 0;
                ibm.at(3, 3) = 1;
                Mat4 inverse;
                if (!invertAffine(ibm, inverse)) return fail(jwhere, "inverse bind matrix is not invertible");
            }
        }
        return Ok{};
    }

    // For every mesh the smallest joint count among the skins of the nodes that draw it (joint values must be
    // below it for every use), and which node/skin set it, for messages.
    struct JointLimit {
        int64_t joints = -1;  // -1: no skinned node uses the mesh
        int node = -1;
        int skin = -1;
    };

    Status collectMeshJointLimits() {
        limits_.assign(model_.meshes.size(), JointLimit{});
        for (size_t n = 0; n < scene_.nodes.size(); ++n) {
            const SceneNode& node = scene_.nodes[n];
            if (node.mesh < 0 || node.skin < 0) continue;
            JointLimit& limit = limits_[size_t(node.mesh)];
            const auto joints = int64_t(scene_.skins[size_t(node.skin)].joints.size());
            if (limit.joints < 0 || joints < limit.joints) limit = {joints, int(n), node.skin};
        }
        return Ok{};
    }

    // Morph targets are not applied (the hulls fit the base mesh): say so when the default weights (the mesh's, or
    // a node's that draws it) would show a different shape.
    void warnMorphWeights(size_t m, const tinygltf::Mesh& src, const std::string& where) {
        const bool has_targets = std::any_of(src.primitives.begin(), src.primitives.end(),
                                             [](const tinygltf::Primitive& p) { return !p.targets.empty(); });
        if (!has_targets) return;
        auto nonzero = [](const std::vector<double>& w) {
            return std::any_of(w.begin(), w.end(), [](double x) { return x != 0; });
        };
        std::string by;
        if (nonzero(src.weights)) by = "the mesh's";
        for (size_t n = 0; n < model_.nodes.size() && by.empty(); ++n)
            if (model_.nodes[n].mesh == int(m) && nonzero(model_.nodes[n].weights)) by = nodeName(int(n)) + "'s";
        if (by.empty()) return;
        scene_.warnings.push_back(
            {"morph-weights", where + ": " + by +
                                  " default morph target weights are not all zero; the hulls fit the base mesh "
                                  "without morph targets, which differs from the shape as displayed"});
    }

    Status buildMesh(size_t m) {
        const tinygltf::Mesh& src = model_.meshes[m];
        SceneMesh dst;
        dst.name = src.name;
        const std::string mesh_where = describe("mesh", m, src.name);
        warnMorphWeights(m, src, mesh_where);
        for (size_t p = 0; p < src.primitives.size(); ++p) {
            const tinygltf::Primitive& prim = src.primitives[p];
            const std::string where = mesh_where + " primitive " + std::to_string(p);
            if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
                prim.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
                if (prim.mode < TINYGLTF_MODE_POINTS || prim.mode > TINYGLTF_MODE_TRIANGLE_FAN)
                    return fail(where, "mode " + std::to_string(prim.mode) + " is not a glTF primitive mode");
                scene_.warnings.push_back({"primitive-skipped", where + ": mode " + std::to_string(prim.mode) + " (" +
                                                                    modeName(prim.mode) +
                                                                    ") has no triangles; primitive skipped"});
                continue;
            }
            if (prim.attributes.find("POSITION") == prim.attributes.end()) {
                scene_.warnings.push_back({"primitive-skipped", where + ": no POSITION attribute; primitive skipped"});
                continue;
            }
            ScenePrimitive out;
            out.index = int(p);
            if (auto s = buildPrimitive(m, prim, where, out); !s) return s;
            dst.primitives.push_back(std::move(out));
        }
        scene_.meshes.push_back(std::move(dst));
        return Ok{};
    }

    AccessorContext contextFor(const std::string& where, int accessor, const std::string& semantic) const {
        return {&scene_.file, where + " accessor " + std::to_string(accessor) + " (" + semantic + ")",
                first_synthetic_view_};
    }

    Status buildPrimitive(size_t m, const tinygltf::Primitive& prim, const std::string& where, ScenePrimitive& out) {
        // tinygltf leaves a failed Draco decode silent: the accessors it should have filled keep bufferView -1.
        const bool draco = prim.extensions.count("KHR_draco_mesh_compression") > 0;
        auto checkDecoded = [&](int accessor, const std::string& semantic) -> Status {
            if (!draco || accessor < 0 || size_t(accessor) >= model_.accessors.size()) return Ok{};
            if (model_.accessors[size_t(accessor)].bufferView < 0)
                return fail(contextFor(where, accessor, semantic).where,
                            "KHR_draco_mesh_compression data could not be decoded", "draco-decode");
            return Ok{};
        };

        const int position_accessor = prim.attributes.at("POSITION");
        if (auto s = checkDecoded(position_accessor, "POSITION"); !s) return s;
        const AccessorContext pos_ctx = contextFor(where, position_accessor, "POSITION");
        auto positions = decodeAccessor(model_, position_accessor, TINYGLTF_TYPE_VEC3, pos_ctx, budget_);
        if (!positions) return positions.error();
        const size_t vertex_count = positions->size() / 3;
        out.positions.resize(vertex_count);
        for (size_t v = 0; v < vertex_count; ++v) {
            const Vec3 p{(*positions)[3 * v], (*positions)[3 * v + 1], (*positions)[3 * v + 2]};
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                return fail(pos_ctx.where,
                            "vertex " + std::to_string(v) + " has a non-finite coordinate (" + formatNumber(p.x) +
                                ", " + formatNumber(p.y) + ", " + formatNumber(p.z) + ")",
                            "non-finite");
            out.positions[v] = p;
        }

        // Vertex order of the primitive: its indices, or 0..n-1.
        std::vector<uint32_t> order;
        if (prim.indices >= 0) {
            if (auto s = checkDecoded(prim.indices, "indices"); !s) return s;
            const AccessorContext idx_ctx = contextFor(where, prim.indices, "indices");
            if (size_t(prim.indices) < model_.accessors.size()) {
                const int ct = model_.accessors[size_t(prim.indices)].componentType;
                if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                    ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                    return fail(idx_ctx.where,
                                "componentType " + std::to_string(ct) + " is not an unsigned integer type");
            }
            auto indices = decodeAccessor(model_, prim.indices, TINYGLTF_TYPE_SCALAR, idx_ctx, budget_);
            if (!indices) return indices.error();
            order.resize(indices->size());
            for (size_t i = 0; i < indices->size(); ++i) {
                const double value = (*indices)[i];
                if (!(value < double(vertex_count)))
                    return fail(idx_ctx.where,
                                "index " + formatInteger(value) + " at position " + std::to_string(i) +
                                    " is not below the vertex count " + std::to_string(vertex_count),
                                "index-out-of-range");
                order[i] = uint32_t(value);
            }
        } else {
            if (vertex_count > std::numeric_limits<uint32_t>::max())
                return fail(pos_ctx.where, "more than 2^32 vertices");
            order.resize(vertex_count);
            for (size_t i = 0; i < vertex_count; ++i)
                order[i] = uint32_t(i);
        }
        if (auto s = assembleTriangles(prim.mode, order, where, out.indices); !s) return s;

        return buildInfluences(m, prim, where, vertex_count, checkDecoded, out);
    }

    // Triangle lists from the three triangle modes, keeping each triangle's winding (glTF 2.0 §3.7.2.1).
    Status assembleTriangles(int mode, const std::vector<uint32_t>& order, const std::string& where,
                             std::vector<uint32_t>& triangles) const {
        const size_t n = order.size();
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (n % 3 != 0)
                return fail(where, "TRIANGLES with " + std::to_string(n) + " vertices, not a multiple of 3");
            triangles = order;
            return Ok{};
        }
        if (n < 3) return Ok{};
        triangles.reserve(3 * (n - 2));
        for (size_t i = 0; i + 2 < n; ++i) {
            uint32_t a, b, c;
            if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                // Triangle i = {v_i, v_(i+1+i%2), v_(i+2-i%2)}: every other triangle flips to keep the winding.
                a = order[i];
                b = order[i + 1 + i % 2];
                c = order[i + 2 - i % 2];
                if (a == b || b == c || a == c) continue;  // strip-restart triangles have no area
            } else {
                // Triangle fan: triangle i = {v_(i+1), v_(i+2), v_0}.
                a = order[i + 1];
                b = order[i + 2];
                c = order[0];
            }
            triangles.insert(triangles.end(), {a, b, c});
        }
        return Ok{};
    }

    template <typename CheckDecoded>
    Status buildInfluences(size_t m, const tinygltf::Primitive& prim, const std::string& where, size_t vertex_count,
                           CheckDecoded& checkDecoded, ScenePrimitive& out) {
        // JOINTS_n / WEIGHTS_n must come in pairs numbered 0..n-1.
        std::map<int, int> joint_sets, weight_sets;  // set number -> accessor
        for (const auto& [name, accessor] : prim.attributes) {
            for (auto [prefix, target] :
                 {std::pair{std::string("JOINTS_"), &joint_sets}, std::pair{std::string("WEIGHTS_"), &weight_sets}}) {
                if (name.rfind(prefix, 0) != 0) continue;
                const std::string digits = name.substr(prefix.size());
                if (digits.empty() || digits.size() > 3 ||
                    !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
                    return fail(where, "attribute " + name + " has no set number");
                (*target)[std::stoi(digits)] = accessor;
            }
        }
        const int sets = int(joint_sets.size());
        for (int n = 0; n < std::max(sets, int(weight_sets.size())); ++n)
            if (!joint_sets.count(n) || !weight_sets.count(n))
                return fail(where, "JOINTS_n and WEIGHTS_n must come in pairs numbered from 0; set " +
                                       std::to_string(n) + " has " +
                                       (joint_sets.count(n) ? "no WEIGHTS" : "no JOINTS"));
        if (sets == 0) return Ok{};

        const int per_vertex = 4 * sets;
        out.influences_per_vertex = per_vertex;
        out.joints.assign(vertex_count * size_t(per_vertex), 0);
        out.weights.assign(vertex_count * size_t(per_vertex), 0.0);
        const JointLimit& limit = limits_[m];
        for (int n = 0; n < sets; ++n) {
            const std::string jname = "JOINTS_" + std::to_string(n), wname = "WEIGHTS_" + std::to_string(n);
            if (auto s = checkDecoded(joint_sets[n], jname); !s) return s;
            if (auto s = checkDecoded(weight_sets[n], wname); !s) return s;
            const AccessorContext jctx = contextFor(where, joint_sets[n], jname);
            const AccessorContext wctx = contextFor(where, weight_sets[n], wname);
            auto joints = decodeAccessor(model_, joint_sets[n], TINYGLTF_TYPE_VEC4, jctx, budget_);
            if (!joints) return joints.error();
            if (joints->size() != 4 * vertex_count)
                return fail(jctx.where, "count " + std::to_string(joints->size() / 4) + " differs from POSITION's " +
                                            std::to_string(vertex_count));
            auto weights = decodeAccessor(model_, weight_sets[n], TINYGLTF_TYPE_VEC4, wctx, budget_);
            if (!weights) return weights.error();
            if (weights->size() != 4 * vertex_count)
                return fail(wctx.where, "count " + std::to_string(weights->size() / 4) + " differs from POSITION's " +
                                            std::to_string(vertex_count));
            for (size_t v = 0; v < vertex_count; ++v) {
                for (int k = 0; k < 4; ++k) {
                    const double j = (*joints)[4 * v + size_t(k)];
                    const double w = (*weights)[4 * v + size_t(k)];
                    const size_t slot = v * size_t(per_vertex) + size_t(4 * n + k);
                    if (!(j >= 0) || j != std::floor(j) || j > double(std::numeric_limits<uint32_t>::max()))
                        return fail(jctx.where, "vertex " + std::to_string(v) + " has joint value " + formatInteger(j));
                    if (limit.joints >= 0 && j >= double(limit.joints))
                        return fail(jctx.where,
                                    "vertex " + std::to_string(v) + " uses joint " + formatInteger(j) +
                                        ", not below the " + std::to_string(limit.joints) + " joints of " +
                                        describe("skin", size_t(limit.skin), scene_.skins[size_t(limit.skin)].name) +
                                        " (used by " + nodeName(limit.node) + ")",
                                    "joint-out-of-range");
                    if (!std::isfinite(w))
                        return fail(wctx.where, "vertex " + std::to_string(v) + " has a non-finite weight",
                                    "non-finite");
                    if (w < 0)
                        return fail(wctx.where,
                                    "vertex " + std::to_string(v) + " has negative weight " + formatNumber(w),
                                    "negative-weight");
                    out.joints[slot] = uint32_t(j);
                    out.weights[slot] = w;
                }
            }
        }
        // Renormalise weights that do not sum to 1 (2018-era exporters wrote sums as low as 0.185).
        size_t renormalised = 0;
        double min_sum = HUGE_VAL, max_sum = -HUGE_VAL;
        for (size_t v = 0; v < vertex_count; ++v) {
            double* w = out.weights.data() + v * size_t(per_vertex);
            double sum = 0;
            for (int k = 0; k < per_vertex; ++k)
                sum += w[k];
            if (!(sum > 0) || std::fabs(sum - 1) <= kWeightSumTolerance) continue;
            for (int k = 0; k < per_vertex; ++k)
                w[k] /= sum;
            ++renormalised;
            min_sum = std::min(min_sum, sum);
            max_sum = std::max(max_sum, sum);
        }
        if (renormalised > 0)
            scene_.warnings.push_back(
                {"weights-renormalized", where + ": renormalised the weights of " + std::to_string(renormalised) +
                                             " of " + std::to_string(vertex_count) + " vertices (sums " +
                                             formatNumber(min_sum) + " to " + formatNumber(max_sum) + ")"});
        return Ok{};
    }

    const tinygltf::Model& model_;
    Scene& scene_;
    DecodeBudget& budget_;
    int first_synthetic_view_;
    std::vector<JointLimit> limits_;
};

// tinygltf reports a Draco primitive whose decode failed as "accessor[N] invalid bufferView" (its indices accessor
// never got the decoded view): say what happened and where.
Error translateLoaderError(const std::string& file, const nlohmann::json& root, const std::string& err) {
    if (err.empty()) return makeError(ErrorKind::InvalidInput, file, "", "glTF loader failed without a message");
    const std::string prefix = "accessor[";
    if (err.rfind(prefix, 0) == 0 && err.find("] invalid bufferView") != std::string::npos) {
        const long accessor = std::strtol(err.c_str() + prefix.size(), nullptr, 10);
        const auto meshes = root.find("meshes");
        for (size_t m = 0; meshes != root.end() && meshes->is_array() && m < meshes->size(); ++m) {
            const nlohmann::json& mesh = (*meshes)[m];
            const auto prims = mesh.find("primitives");
            for (size_t p = 0; prims != mesh.end() && prims->is_array() && p < prims->size(); ++p) {
                const nlohmann::json& prim = (*prims)[p];
                if (!prim.contains("extensions") || !prim["extensions"].contains("KHR_draco_mesh_compression") ||
                    prim.value("indices", -1L) != accessor)
                    continue;
                const std::string name = mesh.value("name", std::string());
                return makeError(ErrorKind::InvalidInput, file,
                                 describe("mesh", m, name) + " primitive " + std::to_string(p) + " accessor " +
                                     std::to_string(accessor) + " (indices)",
                                 "KHR_draco_mesh_compression data could not be decoded", "draco-decode");
            }
        }
        return makeError(ErrorKind::InvalidInput, file, "accessor " + std::to_string(accessor),
                         "has no valid bufferView (glTF loader: " + err + ")");
    }
    return makeError(ErrorKind::InvalidInput, file, "", "glTF loader: " + err);
}

}  // namespace

Result<Scene> loadScene(const std::string& path, const LoadOptions& options) {
    Scene scene;
    scene.file = path;
    // A cheap look at the header first: /dev/zero, a FIFO or a 1 GiB file that is not glTF are refused unread.
    if (Status header = gltf_container::checkGltfHeader(path, path); !header) return header.error();
    auto bytes = readInputFile(path, InputFileOptions{}, path);
    if (!bytes) return bytes.error();
    scene.sha256 = computeSha256Hex(*bytes);
    scene.files_read.push_back(path);

    auto glb = gltf_container::splitGlb(*bytes, path);
    if (!glb) return glb.error();
    auto json = parseGltfJson(path, glb->json);
    if (!json) return json.error();

    fs::path base_dir = fs::path(path).parent_path();
    if (base_dir.empty()) base_dir = ".";
    ConfinedFiles fs_ctx;
    fs_ctx.roots = gltf_container::allowedRoots(path, options.allowed_dirs);
    fs_ctx.files_read = &scene.files_read;
    if (auto s = precheckGltfJson(path, *json, *glb, base_dir, fs_ctx, options.max_vertices_total,
                                  options.max_decoded_bytes, bytes->size());
        !s)
        return s.error();
    // tinygltf gets the checked JSON with every buffer uri replaced by its token (see bufferToken).
    patchJsonForTinygltf(*json);
    TokenFiles tokens;
    if (auto it = json->find("buffers"); it != json->end() && it->is_array())
        for (size_t i = 0; i < it->size(); ++i) {
            nlohmann::json& buffer = (*it)[i];
            if (!buffer.is_object() || !buffer.contains("uri")) continue;
            const auto loaded = fs_ctx.buffers.find(i);
            if (loaded == fs_ctx.buffers.end())  // the pre-check loads every buffer with a uri; never read one here
                return makeError(ErrorKind::InvalidInput, path, "buffer " + std::to_string(i), "was not loaded");
            buffer["uri"] = bufferToken(i);
            tokens.by_token[bufferToken(i)] = &loaded->second;
        }
    const std::string input = rebuildInput(*glb, *json);
    size_t json_buffer_views = 0;
    if (auto it = json->find("bufferViews"); it != json->end() && it->is_array()) json_buffer_views = it->size();

    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(loadImageNone, nullptr);
    loader.SetFsCallbacks({fileExistsToken, expandFilePathNone, readWholeFileToken, writeWholeFileRefused, &tokens});
    std::string err, warn;
    bool loaded = false;
    try {
        if (glb->glb)
            loaded = loader.LoadBinaryFromMemory(
                &model, &err, &warn, reinterpret_cast<const unsigned char*>(input.data()), unsigned(input.size()), "");
        else
            loaded = loader.LoadASCIIFromString(&model, &err, &warn, input.data(), unsigned(input.size()), "");
    } catch (const std::exception& e) {
        return makeError(ErrorKind::InvalidInput, path, "", std::string("glTF loader failed: ") + e.what());
    }
    // `warn` is dropped on purpose: tinygltf 2.7 only warns about images, which collision cooking never reads.
    if (!loaded || !err.empty()) return translateLoaderError(path, *json, joinLines(err));

    DecodeBudget budget;
    budget.limit =
        decodeLimitBytes(options.max_decoded_bytes, uint64_t(bytes->size()) + fs_ctx.bytes_read, &budget.limit_origin);
    SceneBuilder builder(model, scene, budget, int(json_buffer_views));
    if (auto s = builder.build(); !s) return s.error();
    if (auto animations = readAnimations(model, path, budget, int(json_buffer_views), scene.warnings))
        scene.animations = std::move(animations).value();
    else
        scene.animation_error = animations.error();
    scene.source_bytes = std::move(*bytes);
    scene.buffer_bytes = std::move(fs_ctx.buffers);
    return scene;
}

std::vector<Mat4> computeWorldTransforms(const Scene& scene) {
    std::vector<Mat4> world(scene.nodes.size());
    // Roots first, then children breadth-first: the Scene is acyclic with consistent parents (loadScene checked).
    std::vector<int> queue;
    for (size_t n = 0; n < scene.nodes.size(); ++n)
        if (scene.nodes[n].parent < 0) {
            world[n] = scene.nodes[n].local;
            queue.push_back(int(n));
        }
    for (size_t head = 0; head < queue.size(); ++head) {
        const int n = queue[head];
        for (int child : scene.nodes[size_t(n)].children) {
            world[size_t(child)] = multiply(world[size_t(n)], scene.nodes[size_t(child)].local);
            queue.push_back(child);
        }
    }
    return world;
}

}  // namespace proxycook
