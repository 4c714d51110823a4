// glTF animations -> plain AnimationChannel data, every rule of glTF 2.0 §3.11 "Animations" checked at the boundary.
#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "io/accessor_decode.h"
#include "io/animation.h"
#include "io/gltf_precheck.h"

namespace proxycook {
namespace {

const char* pathName(AnimationPath path) {
    switch (path) {
        case AnimationPath::Translation:
            return "translation";
        case AnimationPath::Rotation:
            return "rotation";
        case AnimationPath::Scale:
            return "scale";
        case AnimationPath::Weights:
            return "weights";
    }
    return "?";
}

bool isNormalizedIntegerType(int component_type) {
    return component_type == TINYGLTF_COMPONENT_TYPE_BYTE || component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
           component_type == TINYGLTF_COMPONENT_TYPE_SHORT || component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
}

std::string animationLabel(const tinygltf::Animation& animation, size_t index) {
    std::string s = "animation " + std::to_string(index);
    if (!animation.name.empty()) s += " '" + animation.name + "'";
    return s;
}

class AnimationReader {
public:
    AnimationReader(const tinygltf::Model& model, const std::string& file, DecodeBudget& budget, int first_synthetic,
                    std::vector<Warning>& warnings)
        : model_(model), file_(file), budget_(budget), first_synthetic_(first_synthetic), warnings_(warnings) {}

    Result<std::vector<Animation>> read() {
        std::vector<Animation> out;
        out.reserve(model_.animations.size());
        for (size_t a = 0; a < model_.animations.size(); ++a) {
            auto animation = readOne(a);
            if (!animation) return animation.error();
            out.push_back(std::move(animation.value()));
        }
        return out;
    }

private:
    Error fail(const std::string& where, const std::string& what) const {
        return makeError(ErrorKind::InvalidInput, file_, where, what, "invalid-animation");
    }

    Result<Animation> readOne(size_t a) {
        const tinygltf::Animation& src = model_.animations[a];
        const std::string label = animationLabel(src, a);
        Animation animation;
        animation.name = src.name;
        animation.index = int(a);
        std::set<std::pair<int, int>> targets;  // (node, path) already used in this animation
        for (size_t c = 0; c < src.channels.size(); ++c) {
            const tinygltf::AnimationChannel& channel = src.channels[c];
            const std::string where = label + " channel " + std::to_string(c);
            AnimationPath path;
            if (channel.target_path == "translation")
                path = AnimationPath::Translation;
            else if (channel.target_path == "rotation")
                path = AnimationPath::Rotation;
            else if (channel.target_path == "scale")
                path = AnimationPath::Scale;
            else if (channel.target_path == "weights")
                path = AnimationPath::Weights;
            else {
                warnings_.push_back({"animation-channel-skipped", where + ": path '" + channel.target_path +
                                                                      "' is not one this tool reads; channel ignored"});
                continue;
            }
            if (channel.target_node < 0) {
                // glTF 2.0: "When node isn't defined, channel SHOULD be ignored" (an extension targets something).
                warnings_.push_back({"animation-channel-skipped", where + ": no target node; channel ignored"});
                continue;
            }
            if (size_t(channel.target_node) >= model_.nodes.size())
                return fail(where, "target node " + std::to_string(channel.target_node) +
                                       " does not exist (the file has " + std::to_string(model_.nodes.size()) +
                                       " nodes)");
            if (!targets.insert({channel.target_node, int(path)}).second)
                return fail(where, "node " + std::to_string(channel.target_node) + " " + pathName(path) +
                                       " is targeted by an earlier channel of the same animation");
            if (channel.sampler < 0 || size_t(channel.sampler) >= src.samplers.size())
                return fail(where, "sampler " + std::to_string(channel.sampler) +
                                       " does not exist (the animation has " + std::to_string(src.samplers.size()) +
                                       ")");
            auto decoded = readChannel(src, label, channel, path);
            if (!decoded) return decoded.error();
            animation.channels.push_back(std::move(decoded.value()));
        }
        return animation;
    }

    // Morph target count of the node's mesh (the first primitive's; glTF requires all primitives to agree), 0
    // when the node has no mesh or no targets.
    size_t morphTargetCount(int node) const {
        const int mesh = model_.nodes[size_t(node)].mesh;
        if (mesh < 0 || size_t(mesh) >= model_.meshes.size() || model_.meshes[size_t(mesh)].primitives.empty())
            return 0;
        return model_.meshes[size_t(mesh)].primitives[0].targets.size();
    }

    Result<AnimationChannel> readChannel(const tinygltf::Animation& src, const std::string& label,
                                         const tinygltf::AnimationChannel& channel, AnimationPath path) {
        const tinygltf::AnimationSampler& sampler = src.samplers[size_t(channel.sampler)];
        const std::string swhere = label + " sampler " + std::to_string(channel.sampler);
        AnimationChannel out;
        out.node = channel.target_node;
        out.path = path;
        out.sampler = channel.sampler;
        if (sampler.interpolation == "LINEAR" || sampler.interpolation.empty())
            out.interpolation = Interpolation::Linear;
        else if (sampler.interpolation == "STEP")
            out.interpolation = Interpolation::Step;
        else if (sampler.interpolation == "CUBICSPLINE")
            out.interpolation = Interpolation::CubicSpline;
        else
            return fail(swhere, "interpolation '" + sampler.interpolation + "' is not LINEAR, STEP or CUBICSPLINE");

        // Input: SCALAR FLOAT times.
        if (sampler.input < 0 || size_t(sampler.input) >= model_.accessors.size())
            return fail(swhere, "input accessor " + std::to_string(sampler.input) + " does not exist");
        const tinygltf::Accessor& input = model_.accessors[size_t(sampler.input)];
        if (input.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
            return fail(swhere + " input accessor " + std::to_string(sampler.input),
                        "componentType " + std::to_string(input.componentType) + " is not FLOAT (5126)");
        AccessorContext ictx{&file_, swhere + " input accessor " + std::to_string(sampler.input), first_synthetic_};
        auto times = decodeAccessor(model_, sampler.input, TINYGLTF_TYPE_SCALAR, ictx, budget_);
        if (!times) return times.error();
        if (times->empty()) return fail(ictx.where, "has no keyframes (count 0)");
        for (size_t k = 0; k < times->size(); ++k) {
            const double t = (*times)[k];
            if (!std::isfinite(t)) return fail(ictx.where, "time " + std::to_string(k) + " is not finite");
            if (k == 0 && t < 0) return fail(ictx.where, "first time is negative (glTF requires time[0] >= 0)");
            if (k > 0 && !(t > (*times)[k - 1]))
                return fail(ictx.where, "times are not strictly increasing at key " + std::to_string(k));
        }
        const size_t keys = times->size();
        if (out.interpolation == Interpolation::CubicSpline && keys < 2)
            return fail(swhere, "CUBICSPLINE needs at least two keyframes, the input has 1");

        // Output: type and component type by path.
        if (sampler.output < 0 || size_t(sampler.output) >= model_.accessors.size())
            return fail(swhere, "output accessor " + std::to_string(sampler.output) + " does not exist");
        const tinygltf::Accessor& output = model_.accessors[size_t(sampler.output)];
        const std::string owhere = swhere + " output accessor " + std::to_string(sampler.output);
        int expected_type = TINYGLTF_TYPE_VEC3;
        size_t components = 3;
        bool integers_allowed = false;
        switch (path) {
            case AnimationPath::Translation:
            case AnimationPath::Scale:
                break;
            case AnimationPath::Rotation:
                expected_type = TINYGLTF_TYPE_VEC4;
                components = 4;
                integers_allowed = true;
                break;
            case AnimationPath::Weights:
                expected_type = TINYGLTF_TYPE_SCALAR;
                components = morphTargetCount(channel.target_node);
                integers_allowed = true;
                if (components == 0)
                    return fail(label + " channel targeting node " + std::to_string(channel.target_node),
                                "weights are animated but the node has no mesh with morph targets");
                break;
        }
        if (output.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) {
            if (!integers_allowed || !isNormalizedIntegerType(output.componentType))
                return fail(owhere,
                            std::string("componentType ") + std::to_string(output.componentType) +
                                " is not allowed for " + pathName(path) +
                                (integers_allowed ? " (FLOAT or a normalized BYTE/UNSIGNED_BYTE/SHORT/UNSIGNED_SHORT)"
                                                  : " (FLOAT only)"));
            if (!output.normalized)
                return fail(owhere, std::string("integer ") + pathName(path) + " output must be normalized");
        }
        const size_t per_key = out.interpolation == Interpolation::CubicSpline ? 3 : 1;
        // Weights: one SCALAR per morph target per element, so the element count scales with the target count.
        const size_t elements_per_key = per_key * (path == AnimationPath::Weights ? components : 1);
        if (size_t(output.count) != keys * elements_per_key)
            return fail(owhere, "count " + std::to_string(output.count) + " does not match the " +
                                    std::to_string(keys) + " keyframes of the input (expected " +
                                    std::to_string(keys * elements_per_key) + ")");
        AccessorContext octx{&file_, owhere, first_synthetic_};
        auto values = decodeAccessor(model_, sampler.output, expected_type, octx, budget_);
        if (!values) return values.error();
        for (size_t i = 0; i < values->size(); ++i)
            if (!std::isfinite((*values)[i]))
                return fail(owhere, "value " + std::to_string(i / components) + " is not finite");

        out.components = int(components);
        out.times = std::move(times.value());
        if (per_key == 1) {
            out.values = std::move(values.value());
        } else {
            // CUBICSPLINE: per key, in-tangent, spline vertex, out-tangent (each `components` wide).
            out.values.resize(keys * components);
            out.in_tangents.resize(keys * components);
            out.out_tangents.resize(keys * components);
            for (size_t k = 0; k < keys; ++k)
                for (size_t c = 0; c < components; ++c) {
                    out.in_tangents[k * components + c] = (*values)[(3 * k + 0) * components + c];
                    out.values[k * components + c] = (*values)[(3 * k + 1) * components + c];
                    out.out_tangents[k * components + c] = (*values)[(3 * k + 2) * components + c];
                }
        }
        if (path == AnimationPath::Rotation) {
            for (size_t k = 0; k < keys; ++k) {
                double* q = &out.values[k * 4];
                const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
                // 1e-6: far below any real quaternion (a normalized BYTE step is 1/127) and above rounding noise.
                if (!(n > 1e-6) || !std::isfinite(n))
                    return fail(owhere, "rotation " + std::to_string(k) + " has zero length and is not a rotation");
                // STEP/LINEAR: w >= 0 (slerp re-picks the shortest path per interval anyway). CUBICSPLINE keeps
                // each vertex's sign: the spline runs through the stored 4-vectors, and flipping one vertex but not
                // its tangents or neighbours would bend the curve through zero.
                const double s = (out.interpolation != Interpolation::CubicSpline && q[3] < 0 ? -1.0 : 1.0) / n;
                for (int c = 0; c < 4; ++c)
                    q[c] *= s;
            }
        }
        return out;
    }

    const tinygltf::Model& model_;
    const std::string& file_;
    DecodeBudget& budget_;
    int first_synthetic_;
    std::vector<Warning>& warnings_;
};

}  // namespace

Result<std::vector<Animation>> readAnimations(const tinygltf::Model& model, const std::string& file,
                                              DecodeBudget& budget, int first_synthetic_view,
                                              std::vector<Warning>& warnings) {
    return AnimationReader(model, file, budget, first_synthetic_view, warnings).read();
}

}  // namespace proxycook
