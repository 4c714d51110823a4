#include "bad_model.h"

#include <array>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "io/gltf_container.h"

namespace proxycook::genbad {
namespace {

using gltf_builder::appendValue;

template <typename T>
void storeLe(std::string& out, size_t offset, T value) {
    if (offset + sizeof(T) > out.size()) throw std::out_of_range("store past the end of the buffer");
    std::memcpy(out.data() + offset, &value, sizeof(T));
}

void padTo4(std::string& bytes, char fill) {
    while (bytes.size() % 4 != 0)
        bytes.push_back(fill);
}

// Box corners by bit: x = bit 0, y = bit 1, z = bit 2; faces counter-clockwise seen from outside.
constexpr std::array<std::array<int, 4>, 6> kBoxQuads{{
    {0, 4, 6, 2},  // -x
    {1, 3, 7, 5},  // +x
    {0, 1, 5, 4},  // -y
    {2, 6, 7, 3},  // +y
    {0, 2, 3, 1},  // -z
    {4, 5, 7, 6},  // +z
}};

}  // namespace

Model makeBaseModel() {
    // Box A: [-0.5, 0.5] x [0, 1] x [-0.5, 0.5] on joint 0; box B: [-0.25, 0.25] x [1, 2] x [-0.25, 0.25] on joint 1.
    std::string positions, joints, weights, indices, inverse_binds;
    const float lo[2][3] = {{-0.5f, 0.0f, -0.5f}, {-0.25f, 1.0f, -0.25f}};
    const float hi[2][3] = {{0.5f, 1.0f, 0.5f}, {0.25f, 2.0f, 0.25f}};
    for (int box = 0; box < 2; ++box) {
        for (int corner = 0; corner < 8; ++corner) {
            for (int axis = 0; axis < 3; ++axis)
                appendValue(positions, (corner >> axis) & 1 ? hi[box][axis] : lo[box][axis]);
            for (uint8_t j : {uint8_t(box), uint8_t(0), uint8_t(0), uint8_t(0)})
                appendValue(joints, j);
            for (float w : {1.0f, 0.0f, 0.0f, 0.0f})
                appendValue(weights, w);
        }
        for (const auto& quad : kBoxQuads)
            for (int k : {0, 1, 2, 0, 2, 3})
                appendValue(indices, uint16_t(8 * box + quad[size_t(k)]));
    }
    // Column-major inverse bind matrices: identity for 'root', translation (0, -1, 0) for 'arm' at (0, 1, 0).
    for (int joint = 0; joint < kJointCount; ++joint)
        for (int e = 0; e < 16; ++e)
            appendValue(inverse_binds, e % 5 == 0 ? 1.0f : (joint == 1 && e == 13 ? -1.0f : 0.0f));
    gltf_builder::GltfBuilder b;
    b.doc["asset"]["generator"] = "proxycook tools/gen_bad";
    b.doc["scene"] = 0;
    b.doc["scenes"] = Json::array({{{"nodes", {0, 2}}}});
    b.doc["nodes"] = Json::array({
        {{"name", "root"}, {"children", {1}}},
        {{"name", "arm"}, {"translation", {0, 1, 0}}},
        {{"name", "body"}, {"mesh", 0}, {"skin", 0}},
    });
    b.doc["skins"] =
        Json::array({{{"name", "rig"}, {"inverseBindMatrices", kInverseBinds}, {"joints", {0, 1}}, {"skeleton", 0}}});
    Json primitive;
    primitive["attributes"] = {{"POSITION", kPositions}, {"JOINTS_0", kJoints}, {"WEIGHTS_0", kWeights}};
    primitive["indices"] = kIndices;
    primitive["mode"] = 4;
    b.doc["meshes"] = Json::array({{{"name", "body"}, {"primitives", Json::array({primitive})}}});
    // One view per accessor, in accessor order (kPositions ... kInverseBinds).
    b.addAccessor(b.addBufferView(positions), 0, kFloat, kVertexCount, "VEC3", false, {-0.5, 0.0, -0.5},
                  {0.5, 2.0, 0.5});
    b.addAccessor(b.addBufferView(joints), 0, kUnsignedByte, kVertexCount, "VEC4");
    b.addAccessor(b.addBufferView(weights), 0, kFloat, kVertexCount, "VEC4");
    b.addAccessor(b.addBufferView(indices), 0, kUnsignedShort, kIndexCount, "SCALAR");
    b.addAccessor(b.addBufferView(inverse_binds), 0, kFloat, kJointCount, "MAT4");

    Model model;
    model.doc = b.document("");
    model.bin = b.bin;
    return model;
}

size_t viewOffset(const Model& model, int view) {
    const Json& v = model.doc.at("bufferViews").at(size_t(view));
    return v.contains("byteOffset") ? v["byteOffset"].get<size_t>() : 0;
}

void putFloat(Model& model, int view, int index, int component, float value) {
    const int components = view == kPositions ? 3 : (view == kInverseBinds ? 16 : 4);
    storeLe(model.bin, viewOffset(model, view) + size_t(4 * (index * components + component)), value);
}

void putU16(Model& model, int view, int index, uint16_t value) {
    storeLe(model.bin, viewOffset(model, view) + size_t(2 * index), value);
}

void putU8(Model& model, int view, int index, int component, uint8_t value) {
    storeLe(model.bin, viewOffset(model, view) + size_t(4 * index + component), value);
}

int appendView(Model& model, std::string_view bytes) {
    const int view = gltf_builder::appendBufferView(model.doc["bufferViews"], model.bin, bytes);
    padTo4(model.bin, '\0');
    model.doc["buffers"][0]["byteLength"] = model.bin.size();
    return view;
}

std::string dumpJson(const Json& doc) {
    std::string text = doc.dump(1);
    const std::string open = "\"@RAW:";
    for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at)) {
        const size_t close = text.find("@\"", at + open.size());
        if (close == std::string::npos) throw std::logic_error("unterminated @RAW: placeholder");
        text.replace(at, close + 2 - at, text.substr(at + open.size(), close - at - open.size()));
    }
    return text + "\n";
}

void storeU32(std::string& bytes, size_t offset, uint32_t value) { storeLe(bytes, offset, value); }

std::string toGlb(const std::string& json_text, std::string_view bin) {
    return gltf_container::joinGlb(json_text, bin.empty() ? std::nullopt : std::optional<std::string>(bin));
}

std::string toGlb(const Model& model) { return toGlb(dumpJson(model.doc), model.bin); }

std::string toDataUriGltf(const Model& model) {
    Json doc = model.doc;
    doc["buffers"][0]["uri"] = gltf_builder::dataUri(model.bin);
    return dumpJson(doc);
}

std::string toExternalGltf(const Model& model, const std::string& uri) {
    Json doc = model.doc;
    doc["buffers"][0]["uri"] = uri;
    return dumpJson(doc);
}

GlbLayout glbLayout(std::string_view glb) {
    auto u32 = [&](size_t offset) {
        uint32_t v = 0;
        std::memcpy(&v, glb.data() + offset, 4);
        return size_t(v);
    };
    GlbLayout layout;
    layout.json_end = layout.json_begin + u32(12);
    layout.bin_begin = layout.json_end + 8;
    layout.bin_end = glb.size();
    return layout;
}

}  // namespace proxycook::genbad
