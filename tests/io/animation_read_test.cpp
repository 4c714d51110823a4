// readAnimations: real animated corpus files loaded with tinygltf directly, and small in-memory models for every
// rule it enforces.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include "io/animation.h"
#include "io/gltf_precheck.h"
#include "support/test_env.h"

namespace proxycook {
namespace {

namespace fs = std::filesystem;

// ---- In-memory models ----
struct ModelBuilder {
    tinygltf::Model model;

    ModelBuilder(int nodes = 3) {
        model.buffers.emplace_back();
        for (int i = 0; i < nodes; ++i) {
            tinygltf::Node n;
            n.name = "n" + std::to_string(i);
            model.nodes.push_back(n);
        }
    }
    // Appends raw bytes as a new bufferView + accessor; returns the accessor index.
    int accessor(const void* bytes, size_t size, int type, int component_type, size_t count, bool normalized = false) {
        auto& data = model.buffers[0].data;
        while (data.size() % 4)
            data.push_back(0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = data.size();
        view.byteLength = size;
        const auto* p = static_cast<const unsigned char*>(bytes);
        data.insert(data.end(), p, p + size);
        model.bufferViews.push_back(view);
        tinygltf::Accessor a;
        a.bufferView = int(model.bufferViews.size()) - 1;
        a.type = type;
        a.componentType = component_type;
        a.count = count;
        a.normalized = normalized;
        model.accessors.push_back(a);
        return int(model.accessors.size()) - 1;
    }
    int floats(const std::vector<float>& v, int type, int per_element) {
        return accessor(v.data(), v.size() * 4, type, TINYGLTF_COMPONENT_TYPE_FLOAT, v.size() / size_t(per_element));
    }
    // One animation with one channel on `node`.
    void channel(int node, const std::string& path, int input, int output,
                 const std::string& interpolation = "LINEAR") {
        if (model.animations.empty()) model.animations.emplace_back();
        tinygltf::Animation& a = model.animations.back();
        tinygltf::AnimationSampler s;
        s.input = input;
        s.output = output;
        s.interpolation = interpolation;
        a.samplers.push_back(s);
        tinygltf::AnimationChannel c;
        c.sampler = int(a.samplers.size()) - 1;
        c.target_node = node;
        c.target_path = path;
        a.channels.push_back(c);
    }
};

struct ReadResult {
    Result<std::vector<Animation>> animations;
    std::vector<Warning> warnings;
};

ReadResult read(const tinygltf::Model& model) {
    DecodeBudget budget;
    budget.limit = 1 << 26;
    std::vector<Warning> warnings;
    auto r = readAnimations(model, "test.glb", budget, 1 << 30, warnings);
    return {std::move(r), std::move(warnings)};
}

void expectError(const tinygltf::Model& model, const std::string& what_part, const std::string& where_part) {
    const ReadResult r = read(model);
    ASSERT_FALSE(r.animations.ok());
    EXPECT_EQ(r.animations.error().kind, ErrorKind::InvalidInput);
    EXPECT_NE(r.animations.error().what.find(what_part), std::string::npos) << r.animations.error().message();
    EXPECT_NE(r.animations.error().where.find(where_part), std::string::npos) << r.animations.error().message();
    EXPECT_EQ(r.animations.error().file, "test.glb");
}

TEST(AnimationRead, LinearRotationDecodedAndNormalised) {
    ModelBuilder b;
    const int in = b.floats({0.0f, 0.5f, 1.0f}, TINYGLTF_TYPE_SCALAR, 1);
    // Second key unnormalised (length 2), third with w < 0.
    const int out = b.floats({0, 0, 0, 1, 0, 0, 2 * 0.70710678f, 2 * 0.70710678f, 0, 0, 0, -1}, TINYGLTF_TYPE_VEC4, 4);
    b.channel(1, "rotation", in, out);
    b.model.animations[0].name = "Wave";
    const ReadResult r = read(b.model);
    ASSERT_TRUE(r.animations.ok()) << r.animations.error().message();
    ASSERT_EQ(r.animations->size(), 1u);
    const Animation& a = r.animations->front();
    EXPECT_EQ(a.name, "Wave");
    ASSERT_EQ(a.channels.size(), 1u);
    const AnimationChannel& c = a.channels[0];
    EXPECT_EQ(c.node, 1);
    EXPECT_EQ(c.path, AnimationPath::Rotation);
    EXPECT_EQ(c.interpolation, Interpolation::Linear);
    EXPECT_EQ(c.components, 4);
    ASSERT_EQ(c.times.size(), 3u);
    EXPECT_DOUBLE_EQ(c.times[1], 0.5);
    ASSERT_EQ(c.values.size(), 12u);
    for (size_t k = 0; k < 3; ++k) {
        const double* q = &c.values[k * 4];
        EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12);
        EXPECT_GE(q[3], 0);
    }
    EXPECT_NEAR(c.values[6], 0.70710678, 1e-6);
    EXPECT_DOUBLE_EQ(c.values[11], 1.0);  // (0,0,0,-1) flipped to (0,0,0,1)
    EXPECT_TRUE(c.in_tangents.empty());
}

TEST(AnimationRead, NormalizedShortRotationsAccepted) {
    ModelBuilder b;
    const int in = b.floats({0.0f, 1.0f}, TINYGLTF_TYPE_SCALAR, 1);
    const int16_t q[8] = {0, 0, 0, 32767, 0, 23170, 0, 23170};  // identity, 90 degrees about y
    const int out = b.accessor(q, sizeof q, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_SHORT, 2, true);
    b.channel(0, "rotation", in, out, "STEP");
    const ReadResult r = read(b.model);
    ASSERT_TRUE(r.animations.ok()) << r.animations.error().message();
    const AnimationChannel& c = r.animations->front().channels[0];
    EXPECT_EQ(c.interpolation, Interpolation::Step);
    EXPECT_NEAR(c.values[5], std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(c.values[7], std::sqrt(0.5), 1e-9);
}

TEST(AnimationRead, IntegerRotationWithoutNormalizedRefused) {
    ModelBuilder b;
    const int in = b.floats({0.0f}, TINYGLTF_TYPE_SCALAR, 1);
    const int16_t q[4] = {0, 0, 0, 32767};
    const int out = b.accessor(q, sizeof q, TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_SHORT, 1, false);
    b.channel(0, "rotation", in, out);
    expectError(b.model, "must be normalized", "animation 0 sampler 0 output accessor");
}

TEST(AnimationRead, IntegerTranslationRefused) {
    ModelBuilder b;
    const int in = b.floats({0.0f}, TINYGLTF_TYPE_SCALAR, 1);
    const int16_t t[3] = {1, 2, 3};
    const int out = b.accessor(t, sizeof t, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_SHORT, 1, true);
    b.channel(0, "translation", in, out);
    expectError(b.model, "FLOAT only", "output accessor");
}

TEST(AnimationRead, CubicSplineSplitsTangentsAndVertices) {
    ModelBuilder b;
    const int in = b.floats({0.0f, 2.0f}, TINYGLTF_TYPE_SCALAR, 1);
    // Per key: in-tangent, vertex, out-tangent.
    const int out = b.floats({9, 9, 9, 1, 2, 3, 4, 5, 6, 7, 7, 7, 10, 20, 30, 8, 8, 8}, TINYGLTF_TYPE_VEC3, 3);
    b.channel(2, "translation", in, out, "CUBICSPLINE");
    const ReadResult r = read(b.model);
    ASSERT_TRUE(r.animations.ok()) << r.animations.error().message();
    const AnimationChannel& c = r.animations->front().channels[0];
    EXPECT_EQ(c.interpolation, Interpolation::CubicSpline);
    EXPECT_EQ(c.values, (std::vector<double>{1, 2, 3, 10, 20, 30}));
    EXPECT_EQ(c.in_tangents, (std::vector<double>{9, 9, 9, 7, 7, 7}));
    EXPECT_EQ(c.out_tangents, (std::vector<double>{4, 5, 6, 8, 8, 8}));
}

TEST(AnimationRead, CubicSplineNeedsTwoKeysAndThreeOutputsPerKey) {
    {
        ModelBuilder b;
        const int in = b.floats({0.0f}, TINYGLTF_TYPE_SCALAR, 1);
        const int out = b.floats({0, 0, 0, 1, 1, 1, 0, 0, 0}, TINYGLTF_TYPE_VEC3, 3);
        b.channel(0, "scale", in, out, "CUBICSPLINE");
        expectError(b.model, "at least two keyframes", "animation 0 sampler 0");
    }
    {
        ModelBuilder b;
        const int in = b.floats({0.0f, 1.0f}, TINYGLTF_TYPE_SCALAR, 1);
        const int out = b.floats({1, 1, 1, 2, 2, 2}, TINYGLTF_TYPE_VEC3, 3);
        b.channel(0, "scale", in, out, "CUBICSPLINE");
        expectError(b.model, "expected 6", "output accessor");
    }
}

TEST(AnimationRead, TimesMustBeFiniteNonNegativeAndStrictlyIncreasing) {
    const float nan = std::nanf("");
    const std::vector<std::pair<std::vector<float>, std::string>> cases = {
        {{0.0f, 0.0f}, "strictly increasing"}, {{0.0f, 1.0f, 0.5f}, "strictly increasing"},
        {{-1.0f, 1.0f}, "negative"},           {{0.0f, nan}, "not finite"},
        {{0.0f, INFINITY}, "not finite"},
    };
    for (const auto& [times, what] : cases) {
        ModelBuilder b;
        const int in = b.floats(times, TINYGLTF_TYPE_SCALAR, 1);
        std::vector<float> values(times.size() * 3, 0.0f);
        const int out = b.floats(values, TINYGLTF_TYPE_VEC3, 3);
        b.channel(0, "translation", in, out);
        SCOPED_TRACE(what);
        expectError(b.model, what, "input accessor");
    }
}

TEST(AnimationRead, InputMustBeScalarFloat) {
    ModelBuilder b;
    const uint8_t t[2] = {0, 1};
    const int in = b.accessor(t, sizeof t, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, 2, true);
    const int out = b.floats({0, 0, 0, 1, 1, 1}, TINYGLTF_TYPE_VEC3, 3);
    b.channel(0, "translation", in, out);
    expectError(b.model, "is not FLOAT", "input accessor");
}

TEST(AnimationRead, WrongOutputTypeAndCountRefused) {
    {
        ModelBuilder b;
        const int in = b.floats({0.0f, 1.0f}, TINYGLTF_TYPE_SCALAR, 1);
        const int out = b.floats({0, 0, 0, 1, 0, 0, 0, 1}, TINYGLTF_TYPE_VEC4, 4);
        b.channel(0, "translation", in, out);  // VEC4 for a translation
        expectError(b.model, "expected VEC3", "output accessor");
    }
    {
        ModelBuilder b;
        const int in = b.floats({0.0f, 1.0f}, TINYGLTF_TYPE_SCALAR, 1);
        const int out = b.floats({0, 0, 0, 1}, TINYGLTF_TYPE_VEC4, 4);
        b.channel(0, "rotation", in, out);  // 1 output for 2 keys
        expectError(b.model, "does not match the 2 keyframes", "output accessor");
    }
}

TEST(AnimationRead, NonFiniteValuesAndZeroQuaternionsRefused) {
    {
        ModelBuilder b;
        const int in = b.floats({0.0f}, TINYGLTF_TYPE_SCALAR, 1);
        const int out = b.floats({0, std::nanf(""), 0}, TINYGLTF_TYPE_VEC3, 3);
        b.channel(0, "scale", in, out);
        expectError(b.model, "not finite", "output accessor");
    }
    {
        ModelBuilder b;
        const int in = b.floats({0.0f, 1.0f}, TINYGLTF_TYPE_SCALAR, 1);
        const int out = b.floats({0, 0, 0, 1, 0, 0, 0, 0}, TINYGLTF_TYPE_VEC4, 4);
        b.channel(0, "rotation", in, out);
        expectError(b.model, "zero length", "output accessor");
    }
}

TEST(AnimationRead, TargetsSamplersAndInterpolationChecked) {
    ModelBuilder base;
    const int in = base.floats({0.0f}, TINYGLTF_TYPE_SCALAR, 1);
    const int out = base.floats({0, 0, 0}, TINYGLTF_TYPE_VEC3, 3);
    {
        ModelBuilder b = base;
        b.channel(7, "translation", in, out);
        expectError(b.model, "target node 7 does not exist", "animation 0 channel 0");
    }
    {
        ModelBuilder b = base;
        b.channel(1, "translation", in, out);
        b.channel(1, "translation", in, out);
        expectError(b.model, "targeted by an earlier channel", "animation 0 channel 1");
    }
    {
        ModelBuilder b = base;
        b.channel(1, "translation", in, out);
        b.model.animations[0].channels[0].sampler = 5;
        b.model.animations[0].name = "Run";
        expectError(b.model, "sampler 5 does not exist", "animation 0 'Run' channel 0");
    }
    {
        ModelBuilder b = base;
        b.channel(1, "translation", in, out, "BEZIER");
        expectError(b.model, "interpolation 'BEZIER'", "animation 0 sampler 0");
    }
    {
        ModelBuilder b = base;
        b.channel(1, "weights", in, out);  // node 1 has no mesh
        expectError(b.model, "no mesh with morph targets", "animation 0");
    }
}

TEST(AnimationRead, ChannelsWithoutNodeOrWithUnknownPathAreSkippedWithWarnings) {
    ModelBuilder b;
    const int in = b.floats({0.0f}, TINYGLTF_TYPE_SCALAR, 1);
    const int out = b.floats({0, 0, 0}, TINYGLTF_TYPE_VEC3, 3);
    b.channel(-1, "translation", in, out);
    b.channel(0, "pointer", in, out);
    b.channel(0, "translation", in, out);
    const ReadResult r = read(b.model);
    ASSERT_TRUE(r.animations.ok()) << r.animations.error().message();
    ASSERT_EQ(r.animations->front().channels.size(), 1u);
    EXPECT_EQ(r.animations->front().channels[0].sampler, 2);
    ASSERT_EQ(r.warnings.size(), 2u);
    for (const Warning& w : r.warnings)
        EXPECT_EQ(w.code, "animation-channel-skipped");
}

TEST(AnimationRead, DecodeBudgetApplies) {
    ModelBuilder b;
    std::vector<float> times(1000);
    for (size_t i = 0; i < times.size(); ++i)
        times[i] = float(i);
    const int in = b.floats(times, TINYGLTF_TYPE_SCALAR, 1);
    const int out = b.floats(std::vector<float>(3000, 0.0f), TINYGLTF_TYPE_VEC3, 3);
    b.channel(0, "translation", in, out);
    DecodeBudget budget;
    budget.limit = 8 * 2000;  // the times fit, the values do not
    std::vector<Warning> warnings;
    auto r = readAnimations(b.model, "test.glb", budget, 1 << 30, warnings);
    EXPECT_FALSE(r.ok());
}

// tinygltf straight from disk, images skipped (collision cooking never reads them; the loader insists on a callback).
bool loadModel(const fs::path& path, tinygltf::Model& model, std::string& err) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*,
                             int, void*) { return true; },
                          nullptr);
    std::string warn;
    return path.extension() == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path.string())
                                      : loader.LoadASCIIFromFile(&model, &err, &warn, path.string());
}

// ---- The animated corpus characters, checked against their own JSON ----
TEST(AnimationRead, CorpusCharactersMatchTheirJson) {
    PROXYCOOK_REQUIRE_CORPUS();
    for (const char* rel :
         {"CesiumMan/glTF-Binary/CesiumMan.glb", "Fox/glTF-Binary/Fox.glb", "RiggedSimple/glTF-Binary/RiggedSimple.glb",
          "RiggedFigure/glTF-Binary/RiggedFigure.glb", "Xbot/Xbot.glb", "Fox/glTF/Fox.gltf"}) {
        SCOPED_TRACE(rel);
        const fs::path path = test::corpusDir() / rel;
        tinygltf::Model model;
        std::string err;
        ASSERT_TRUE(loadModel(path, model, err)) << err;
        DecodeBudget budget;
        budget.limit = uint64_t(1) << 30;
        std::vector<Warning> warnings;
        auto r = readAnimations(model, path.string(), budget, int(model.bufferViews.size()), warnings);
        ASSERT_TRUE(r.ok()) << r.error().message();
        EXPECT_TRUE(warnings.empty());
        ASSERT_FALSE(r->empty());
        ASSERT_EQ(r->size(), model.animations.size());
        for (size_t a = 0; a < r->size(); ++a) {
            const Animation& anim = (*r)[a];
            const tinygltf::Animation& src = model.animations[a];
            EXPECT_EQ(anim.name, src.name);
            EXPECT_EQ(anim.index, int(a));
            ASSERT_EQ(anim.channels.size(), src.channels.size());
            for (size_t c = 0; c < anim.channels.size(); ++c) {
                const AnimationChannel& ch = anim.channels[c];
                const tinygltf::AnimationChannel& sc = src.channels[c];
                const tinygltf::AnimationSampler& ss = src.samplers[size_t(sc.sampler)];
                EXPECT_EQ(ch.node, sc.target_node);
                const tinygltf::Accessor& input = model.accessors[size_t(ss.input)];
                ASSERT_EQ(ch.times.size(), size_t(input.count));
                ASSERT_EQ(ch.values.size(), ch.times.size() * size_t(ch.components));
                // The accessor's own min/max bound the decoded times (glTF requires them on sampler inputs).
                if (input.minValues.size() == 1 && input.maxValues.size() == 1) {
                    EXPECT_NEAR(ch.times.front(), input.minValues[0], 1e-6);
                    EXPECT_NEAR(ch.times.back(), input.maxValues[0], 1e-6);
                }
                for (size_t k = 1; k < ch.times.size(); ++k)
                    ASSERT_GT(ch.times[k], ch.times[k - 1]);
                const char* expected_path = ch.path == AnimationPath::Rotation      ? "rotation"
                                            : ch.path == AnimationPath::Translation ? "translation"
                                            : ch.path == AnimationPath::Scale       ? "scale"
                                                                                    : "weights";
                EXPECT_EQ(sc.target_path, expected_path);
                if (ch.path == AnimationPath::Rotation) {
                    EXPECT_EQ(ch.components, 4);
                    for (size_t k = 0; k < ch.times.size(); ++k) {
                        const double* q = &ch.values[k * 4];
                        EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12);
                    }
                }
            }
        }
    }
}

TEST(AnimationRead, FoxHasItsThreeClips) {
    PROXYCOOK_REQUIRE_CORPUS();
    tinygltf::Model model;
    std::string err;
    ASSERT_TRUE(loadModel(test::corpusDir() / "Fox/glTF-Binary/Fox.glb", model, err)) << err;
    DecodeBudget budget;
    budget.limit = uint64_t(1) << 30;
    std::vector<Warning> warnings;
    auto r = readAnimations(model, "Fox.glb", budget, int(model.bufferViews.size()), warnings);
    ASSERT_TRUE(r.ok()) << r.error().message();
    ASSERT_EQ(r->size(), 3u);
    EXPECT_EQ((*r)[0].name, "Survey");
    EXPECT_EQ((*r)[1].name, "Walk");
    EXPECT_EQ((*r)[2].name, "Run");
    for (const Animation& a : *r) {
        int rotations = 0;
        for (const AnimationChannel& c : a.channels)
            rotations += c.path == AnimationPath::Rotation;
        EXPECT_EQ(rotations, 20);
        EXPECT_EQ(a.channels.size(), 21u);
    }
    EXPECT_NEAR((*r)[0].channels[0].times.back(), 3.4166667, 1e-6);
}

}  // namespace
}  // namespace proxycook
