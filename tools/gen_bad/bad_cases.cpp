// Each case is the base model (bad_model.h) with one thing broken. Expected exit codes follow CONTRACTS.md: 3 for
// malformed or inconsistent input (including unsafe or missing external files), 4 when the input is valid but no
// body can be built, 5 for a feature we do not handle (a required extension, a GLB container of another version).
#include "bad_cases.h"

#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>

#include "bad_model.h"

namespace proxycook::genbad {
namespace {

using Mutation = std::function<void(Model&)>;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr uint64_t k2Pow31 = uint64_t(1) << 31;
constexpr uint64_t k2Pow61 = uint64_t(1) << 61;
// count * 12 bytes (VEC3 float) wraps to 8 in 32 bits: 357913942 * 12 = 2^32 + 8.
constexpr uint64_t kWrap32Count = 357913942;
// count * 12 wraps to 8 in 64 bits: 0x1555555555555556 * 12 = 2^64 + 8.
constexpr uint64_t kWrap64Count = 0x1555555555555556ull;

Model mutated(const Mutation& mutate) {
    Model model = makeBaseModel();
    if (mutate) mutate(model);
    return model;
}

class CaseList {
public:
    // A .glb of the mutated model.
    void glb(const std::string& name, int code, std::vector<std::string> expect, const std::string& description,
             const Mutation& mutate) {
        raw(name + ".glb", code, std::move(expect), description, toGlb(mutated(mutate)));
    }
    // A .gltf with buffer 0 as a data: URI.
    void gltf(const std::string& name, int code, std::vector<std::string> expect, const std::string& description,
              const Mutation& mutate) {
        raw(name + ".gltf", code, std::move(expect), description, toDataUriGltf(mutated(mutate)));
    }
    // A .gltf whose buffer 0 is the external `uri`; `bin` (if not empty) is written as `bin_path`.
    void external(const std::string& file, int code, std::vector<std::string> expect, const std::string& description,
                  const Mutation& mutate, const std::string& uri, const std::string& bin_path = {},
                  const std::string& bin = {}) {
        raw(file, code, std::move(expect), description, toExternalGltf(mutated(mutate), uri));
        if (!bin_path.empty()) cases_.back().files.push_back({bin_path, bin});
    }
    // Any bytes.
    void raw(const std::string& file, int code, std::vector<std::string> expect, const std::string& description,
             std::string bytes) {
        for (const BadCase& c : cases_)
            if (c.file == file) throw std::logic_error("duplicate case " + file);
        BadCase c;
        c.file = file;
        c.exit_code = code;
        c.expect = std::move(expect);
        c.description = description;
        c.files.push_back({file, std::move(bytes)});
        cases_.push_back(std::move(c));
    }
    std::vector<BadCase> take() { return std::move(cases_); }

private:
    std::vector<BadCase> cases_;
};

std::string raw(const std::string& text) { return "@RAW:" + text + "@"; }

// The base GLB with bytes [0, n) kept.
std::string truncatedGlb(size_t n) { return toGlb(makeBaseModel()).substr(0, n); }

void addFramingCases(CaseList& list) {
    const std::string glb = toGlb(makeBaseModel());
    const GlbLayout layout = glbLayout(glb);
    list.raw("empty.glb", 3, {"empty"}, "a zero-byte .glb", "");
    list.raw("empty.gltf", 3, {"empty"}, "a zero-byte .gltf", "");
    {
        std::string bytes = glb;
        bytes.replace(0, 4, "GLTF");
        list.raw("glb_bad_magic.glb", 3, {"GLB", "magic"}, "GLB whose magic is 'GLTF' instead of 'glTF'", bytes);
    }
    {
        std::string bytes = glb;
        storeU32(bytes, 4, 1);
        list.raw("glb_version_1.glb", 5, {"GLB", "version 1"}, "GLB header version 1 (the glTF 1.0 container)", bytes);
    }
    {
        std::string bytes = glb;
        storeU32(bytes, 8, 12);
        list.raw("glb_length_below_header.glb", 3, {"GLB", "12"}, "GLB header length 12, below the 20-byte minimum",
                 bytes);
    }
    {
        std::string bytes = glb;
        storeU32(bytes, 8, uint32_t(glb.size() - 8));
        list.raw("glb_length_too_short.glb", 3, {"GLB"},
                 "GLB header length 8 bytes short of the file: the BIN chunk runs past the declared end", bytes);
    }
    {
        std::string bytes = glb;
        const uint32_t declared = uint32_t(glb.size() + 64);
        storeU32(bytes, 8, declared);
        list.raw("glb_length_too_long.glb", 3, {"GLB", std::to_string(declared)},
                 "GLB header length 64 bytes more than the file has", bytes);
    }
    list.raw("glb_truncated_header_only.glb", 3, {"GLB"}, "GLB cut after the 12-byte header", truncatedGlb(12));
    list.raw("glb_truncated_mid_json_chunk_header.glb", 3, {"GLB"}, "GLB cut inside the JSON chunk header (16 bytes)",
             truncatedGlb(16));
    list.raw("glb_truncated_mid_json.glb", 3, {"GLB"}, "GLB cut in the middle of the JSON chunk",
             truncatedGlb((layout.json_begin + layout.json_end) / 2));
    list.raw("glb_truncated_before_bin_header.glb", 3, {"GLB"}, "GLB cut right after the JSON chunk, no BIN header",
             truncatedGlb(layout.json_end));
    list.raw("glb_truncated_mid_bin_header.glb", 3, {"GLB"}, "GLB cut inside the BIN chunk header",
             truncatedGlb(layout.json_end + 4));
    list.raw("glb_truncated_mid_bin.glb", 3, {"GLB"}, "GLB cut in the middle of the BIN chunk",
             truncatedGlb((layout.bin_begin + layout.bin_end) / 2));
    {
        std::string bytes = glb;
        storeU32(bytes, 16, 0x004E4942u);  // "BIN\0"
        list.raw("glb_first_chunk_not_json.glb", 3, {"GLB", "JSON"}, "GLB whose first chunk has type BIN", bytes);
    }
    {
        std::string bytes = glb;
        storeU32(bytes, 12, uint32_t(glb.size()));
        list.raw("glb_json_chunk_past_end.glb", 3, {"GLB"}, "JSON chunk length runs past the end of the GLB", bytes);
    }
    {
        std::string bytes = glb;
        storeU32(bytes, layout.json_end, uint32_t(layout.bin_end - layout.bin_begin + 16));
        list.raw("glb_bin_chunk_past_end.glb", 3, {"GLB"}, "BIN chunk length 16 bytes more than the GLB holds", bytes);
    }
    {
        std::string bytes = glb + std::string(4, '\0');
        storeU32(bytes, 8, uint32_t(bytes.size()));
        list.raw("glb_stray_bytes_after_chunks.glb", 3, {"GLB"}, "4 bytes after the last chunk, too few for a chunk",
                 bytes);
    }
}

void addJsonCases(CaseList& list) {
    const std::string text = toDataUriGltf(makeBaseModel());
    {
        std::string bad = text;
        bad.replace(bad.rfind('}'), 1, ",}");
        list.raw("json_trailing_comma.gltf", 3, {"syntax error", "line"}, "a comma before the closing brace", bad);
    }
    list.raw("json_truncated_text.gltf", 3, {"syntax error"}, "the JSON text cut in half",
             text.substr(0, text.size() / 2));
    {
        std::string json = dumpJson(makeBaseModel().doc);
        json.erase(json.rfind('}'));
        list.raw("json_syntax_error_in_glb.glb", 3, {"syntax error"},
                 "a well-framed GLB whose JSON chunk lacks the closing brace", toGlb(json, makeBaseModel().bin));
    }
    list.raw("json_root_not_object.gltf", 3, {"not an object"}, "the JSON root is an array", "[]\n");
    {
        // Valid JSON that tinygltf would copy with one stack frame per level (it crashed at ~16000 levels).
        std::string json = dumpJson(makeBaseModel().doc);
        json.replace(json.rfind('}'), 1, ",\"extras\":" + std::string(100000, '[') + std::string(100000, ']') + "}");
        list.raw("json_nested_100000_deep.glb", 3, {"JSON", "nested more than 256 levels"},
                 "root extras nested 100000 arrays deep", toGlb(json, makeBaseModel().bin));
    }
    {
        std::string bad = text;
        const std::string name = "\"root\"";
        bad.replace(bad.find(name), name.size(), "\"ro\xFFot\"");
        list.raw("json_invalid_utf8.gltf", 3, {"UTF-8"}, "a node name with the byte 0xFF (not UTF-8)", bad);
    }
    list.gltf("json_number_overflow_node_matrix", 3, {"1e400"},
              "node 1's matrix holds 1e400, which overflows a double to Inf (JSON has no NaN or Inf literals)",
              [](Model& m) {
                  Json& node = m.doc["nodes"][1];
                  node.erase("translation");
                  node["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, raw("1e400"), 0, 1};
              });

    list.gltf("type_nodes_not_array", 3, {"nodes"}, "top-level nodes is an object keyed by index", [](Model& m) {
        Json nodes = Json::object();
        for (size_t i = 0; i < m.doc["nodes"].size(); ++i)
            nodes[std::to_string(i)] = m.doc["nodes"][i];
        m.doc["nodes"] = nodes;
    });
    list.glb("type_accessor_count_string", 3, {"accessor 3", "count"}, "accessor 3's count is the string \"72\"",
             [](Model& m) { m.doc["accessors"][kIndices]["count"] = "72"; });
    list.glb("type_node_children_object", 3, {"node 0", "children"}, "node 0's children is an object, not an array",
             [](Model& m) {
                 m.doc["nodes"][0]["children"] = {{"first", 1}};
             });
    list.glb("type_node_matrix_15_numbers", 3, {"node 1", "matrix"}, "node 1's matrix has 15 numbers", [](Model& m) {
        Json& node = m.doc["nodes"][1];
        node.erase("translation");
        node["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1, 0};
    });
    list.glb("type_weights_vec3", 3, {"accessor 2", "VEC3"}, "the WEIGHTS_0 accessor is VEC3",
             [](Model& m) { m.doc["accessors"][kWeights]["type"] = "VEC3"; });
    list.glb("type_component_double", 3, {"accessor 0", "componentType"},
             "POSITION has componentType 5130 (DOUBLE, not a glTF 2.0 type)",
             [](Model& m) { m.doc["accessors"][kPositions]["componentType"] = 5130; });
    list.glb("type_indices_float", 3, {"accessor 3", "componentType"}, "the indices accessor is FLOAT",
             [](Model& m) { m.doc["accessors"][kIndices]["componentType"] = kFloat; });

    list.gltf("missing_asset", 3, {"asset"}, "no asset object", [](Model& m) { m.doc.erase("asset"); });
    list.gltf("missing_asset_version", 3, {"asset", "version"}, "asset without version",
              [](Model& m) { m.doc["asset"].erase("version"); });
    list.glb("missing_accessor_component_type", 3, {"accessor 4", "componentType"},
             "accessor 4 (inverse bind matrices) has no componentType",
             [](Model& m) { m.doc["accessors"][kInverseBinds].erase("componentType"); });
    list.glb("missing_buffer_byte_length", 3, {"buffer 0", "byteLength"}, "buffer 0 has no byteLength",
             [](Model& m) { m.doc["buffers"][0].erase("byteLength"); });
    list.glb("missing_buffer_view_buffer", 3, {"bufferView 1", "buffer"}, "bufferView 1 names no buffer",
             [](Model& m) { m.doc["bufferViews"][1].erase("buffer"); });
}

void addRangeCases(CaseList& list) {
    list.glb("range_accessor_buffer_view_missing", 3, {"accessor 0", "bufferView 9"},
             "POSITION accessor 0 names bufferView 9 of 5",
             [](Model& m) { m.doc["accessors"][kPositions]["bufferView"] = 9; });
    list.glb("range_indices_buffer_view_missing", 3, {"accessor 3", "bufferView"},
             "indices accessor 3 names bufferView 9 of 5",
             [](Model& m) { m.doc["accessors"][kIndices]["bufferView"] = 9; });
    list.glb("range_accessor_past_view_end", 3, {"accessor 0", "bufferView 0"},
             "accessor 0 has count 17: 204 bytes from a 192-byte bufferView",
             [](Model& m) { m.doc["accessors"][kPositions]["count"] = 17; });
    list.glb("range_accessor_offset_past_view_end", 3, {"accessor 2", "bufferView 2"},
             "accessor 2 starts 4 bytes into its view, so its last element ends 4 bytes past it",
             [](Model& m) { m.doc["accessors"][kWeights]["byteOffset"] = 4; });
    list.glb("range_view_past_buffer_end", 3, {"accessor 4", "bufferView 4", "buffer 0"},
             "bufferView 4 is 256 bytes from offset 656 of a 784-byte buffer",
             [](Model& m) { m.doc["bufferViews"][kInverseBinds]["byteLength"] = 256; });
    list.glb("range_view_offset_past_buffer_end", 3, {"accessor 1", "bufferView 1", "buffer 0"},
             "bufferView 1 starts at byte 100000 of a 784-byte buffer",
             [](Model& m) { m.doc["bufferViews"][kJoints]["byteOffset"] = 100000; });
    list.glb("range_view_buffer_missing", 3, {"bufferView 2", "buffer 5"}, "bufferView 2 names buffer 5 of 1",
             [](Model& m) { m.doc["bufferViews"][kWeights]["buffer"] = 5; });
    list.glb("range_buffer_longer_than_bin_chunk", 3, {"buffer 0", "byteLength"},
             "buffer 0 declares 10000 bytes, the BIN chunk has 784",
             [](Model& m) { m.doc["buffers"][0]["byteLength"] = 10000; });
    {
        const Model base = makeBaseModel();
        list.external("range_external_bin_too_short.gltf", 3, {"buffer 0"},
                      "buffer 0 declares 784 bytes, its external .bin has 700", nullptr,
                      "range_external_bin_too_short.bin", "range_external_bin_too_short.bin", base.bin.substr(0, 700));
    }
    list.glb("range_stride_below_element_size", 3, {"accessor 0", "byteStride"},
             "bufferView 0 has byteStride 4 for 12-byte VEC3 float elements",
             [](Model& m) { m.doc["bufferViews"][kPositions]["byteStride"] = 4; });
    list.glb("range_sparse_count_above_count", 3, {"accessor 0", "sparse"},
             "accessor 0 has 16 elements and a sparse count of 17", [](Model& m) {
                 m.doc["accessors"][kPositions]["sparse"] = {
                     {"count", 17},
                     {"indices", {{"bufferView", kIndices}, {"componentType", kUnsignedShort}}},
                     {"values", {{"bufferView", kPositions}}}};
             });
    list.glb("range_sparse_index_out_of_range", 3, {"accessor 0", "sparse index 16"},
             "a sparse substitution for element 16 of a 16-element accessor", [](Model& m) {
                 const int indices = appendView(m, std::string("\x10\x00", 2));
                 m.doc["accessors"][kPositions]["sparse"] = {
                     {"count", 1},
                     {"indices", {{"bufferView", indices}, {"componentType", kUnsignedShort}}},
                     {"values", {{"bufferView", kPositions}}}};
             });
}

void addOverflowCases(CaseList& list) {
    list.glb("count_2pow31", 3, {"accessor 0", std::to_string(k2Pow31)},
             "POSITION count 2^31: 24 GiB from a 192-byte view; its byte size overflows 32 bits",
             [](Model& m) { m.doc["accessors"][kPositions]["count"] = k2Pow31; });
    list.glb("count_2pow61", 3, {"accessor 0", std::to_string(k2Pow61)},
             "POSITION count 2^61: its byte size overflows 64 bits",
             [](Model& m) { m.doc["accessors"][kPositions]["count"] = k2Pow61; });
    list.glb("count_wraps_32_bits", 3, {"accessor 0", std::to_string(kWrap32Count)},
             "POSITION count 357913942: count * 12 bytes is 2^32 + 8, which wraps to 8 in 32-bit arithmetic",
             [](Model& m) { m.doc["accessors"][kPositions]["count"] = kWrap32Count; });
    list.glb("count_wraps_64_bits", 3, {"accessor 0", std::to_string(kWrap64Count)},
             "POSITION count 0x1555555555555556: count * 12 bytes is 2^64 + 8, which wraps to 8 in 64 bits",
             [](Model& m) { m.doc["accessors"][kPositions]["count"] = kWrap64Count; });
    list.glb("count_2pow31_without_buffer_view", 3, {"accessor 0", std::to_string(k2Pow31)},
             "POSITION without a bufferView (all zeros) and count 2^31: 48 GiB of doubles if decoded; refused first",
             [](Model& m) {
                 m.doc["accessors"][kPositions].erase("bufferView");
                 m.doc["accessors"][kPositions]["count"] = k2Pow31;
             });
    list.glb("count_10m_without_buffer_view", 3, {"accessor 0"},
             "POSITION without a bufferView and count 10^7 in a 2.4 kB file: 240 MB of decoded doubles, under a fixed "
             "256 MB decode cap but far above any cap relative to the file; must be refused before peak memory "
             "passes 256 MB",
             [](Model& m) {
                 m.doc["accessors"][kPositions].erase("bufferView");
                 m.doc["accessors"][kPositions]["count"] = 10000000;
             });
    list.glb("count_2pow61_inverse_bind_matrices", 3, {"accessor 4", std::to_string(k2Pow61)},
             "inverse bind matrices accessor 4 with count 2^61 (2^67 bytes)",
             [](Model& m) { m.doc["accessors"][kInverseBinds]["count"] = k2Pow61; });
    list.glb("count_sparse_2pow31", 3, {"accessor 0", "sparse"},
             "POSITION without a bufferView, count 2^31 and sparse count 2^31 read from 144-byte views", [](Model& m) {
                 Json& accessor = m.doc["accessors"][kPositions];
                 accessor.erase("bufferView");
                 accessor["count"] = k2Pow31;
                 accessor["sparse"] = {{"count", k2Pow31},
                                       {"indices", {{"bufferView", kIndices}, {"componentType", kUnsignedShort}}},
                                       {"values", {{"bufferView", kPositions}}}};
             });
}

void addDataCases(CaseList& list) {
    list.glb("index_out_of_range", 3, {"accessor 3", "index 16"},
             "index 5 is 16, the vertex count (valid indices are 0-15)", [](Model& m) { putU16(m, kIndices, 5, 16); });
    list.glb("index_max_u16", 3, {"accessor 3", "index 65535"}, "index 0 is 65535",
             [](Model& m) { putU16(m, kIndices, 0, 65535); });
    list.glb("joint_out_of_range", 3, {"accessor 1", "skin 0", "vertex 9"}, "vertex 9 uses joint 2 of a 2-joint skin",
             [](Model& m) { putU8(m, kJoints, 9, 0, 2); });
    list.glb("joint_255", 3, {"accessor 1", "skin 0", "vertex 0"}, "vertex 0 uses joint 255 (with weight 1)",
             [](Model& m) { putU8(m, kJoints, 0, 0, 255); });

    list.glb("skin_joint_node_missing", 3, {"skin 0", "node 7"}, "skin 0's joint 1 names node 7 of 3",
             [](Model& m) { m.doc["skins"][0]["joints"][1] = 7; });
    list.glb("skin_joint_node_negative", 3, {"skin 0", "joint 1"}, "skin 0's joint 1 names node -1",
             [](Model& m) { m.doc["skins"][0]["joints"][1] = -1; });
    list.glb("skin_no_joints", 3, {"skin 0"}, "skin 0 has an empty joints array", [](Model& m) {
        m.doc["skins"][0]["joints"] = Json::array();
        m.doc["skins"][0].erase("inverseBindMatrices");
    });
    list.glb("skin_skeleton_missing", 3, {"skin 0", "skeleton"}, "skin 0's skeleton is node 9 of 3",
             [](Model& m) { m.doc["skins"][0]["skeleton"] = 9; });
    list.glb("skin_too_few_inverse_bind_matrices", 3, {"skin 0", "accessor 4"}, "1 inverse bind matrix for 2 joints",
             [](Model& m) { m.doc["accessors"][kInverseBinds]["count"] = 1; });
    list.glb("skin_inverse_bind_matrices_mat3", 3, {"skin 0", "accessor 4", "MAT3"},
             "the inverse bind matrices accessor is MAT3",
             [](Model& m) { m.doc["accessors"][kInverseBinds]["type"] = "MAT3"; });
    list.glb("skin_ibm_nan", 3, {"skin 0", "joint 1", "non-finite"}, "joint 1's inverse bind matrix has a NaN",
             [](Model& m) { putFloat(m, kInverseBinds, 1, 5, kNaN); });
    list.glb("skin_ibm_inf", 3, {"skin 0", "joint 1", "non-finite"}, "joint 1's inverse bind translation is +Inf",
             [](Model& m) { putFloat(m, kInverseBinds, 1, 13, kInf); });
    list.glb("skin_ibm_singular", 3, {"skin 0", "joint 1", "invertible"},
             "joint 1's inverse bind matrix has a zero 3x3 part", [](Model& m) {
                 for (int e : {0, 5, 10})
                     putFloat(m, kInverseBinds, 1, e, 0.0f);
             });
    list.glb("skin_ibm_not_affine", 3, {"skin 0", "joint 0", "affine"},
             "joint 0's inverse bind matrix has 0.5 in its last row",
             [](Model& m) { putFloat(m, kInverseBinds, 0, 3, 0.5f); });

    list.glb("position_nan", 3, {"accessor 0", "vertex 3"}, "vertex 3's x is NaN",
             [](Model& m) { putFloat(m, kPositions, 3, 0, kNaN); });
    list.glb("position_inf", 3, {"accessor 0", "vertex 10"}, "vertex 10's y is -Inf",
             [](Model& m) { putFloat(m, kPositions, 10, 1, -kInf); });
    list.glb("weight_nan", 3, {"accessor 2", "vertex 4"}, "vertex 4's first weight is NaN",
             [](Model& m) { putFloat(m, kWeights, 4, 0, kNaN); });
    list.glb("weight_inf", 3, {"accessor 2", "vertex 12"}, "vertex 12's second weight is +Inf",
             [](Model& m) { putFloat(m, kWeights, 12, 1, kInf); });
    list.glb("weight_negative", 3, {"accessor 2", "vertex 6"}, "vertex 6 has weights 1.5 and -0.5 (sum 1)",
             [](Model& m) {
                 putFloat(m, kWeights, 6, 0, 1.5f);
                 putFloat(m, kWeights, 6, 1, -0.5f);
                 putU8(m, kJoints, 6, 1, 1);
             });
    list.glb("weights_all_zero", 4, {"no body"}, "every weight of every vertex is 0: no vertex belongs to a joint",
             [](Model& m) {
                 for (int v = 0; v < kVertexCount; ++v)
                     putFloat(m, kWeights, v, 0, 0.0f);
             });
}

void addHierarchyCases(CaseList& list) {
    list.glb("node_cycle", 3, {"node 0", "cycle"}, "node 0 is node 1's child and node 1 is node 0's child",
             [](Model& m) { m.doc["nodes"][1]["children"] = {0}; });
    list.glb("node_cycle_through_three", 3, {"cycle"}, "nodes 0 -> 1 -> 2 -> 0", [](Model& m) {
        m.doc["nodes"][1]["children"] = {2};
        m.doc["nodes"][2]["children"] = {0};
        m.doc["scenes"][0]["nodes"] = {0};
    });
    list.glb("node_self_parent", 3, {"node 1", "itself"}, "node 1 lists itself as its child",
             [](Model& m) { m.doc["nodes"][1]["children"] = {1}; });
    list.glb("node_two_parents", 3, {"node 2", "two parents"}, "node 2 is a child of both node 0 and node 1",
             [](Model& m) {
                 m.doc["nodes"][0]["children"] = {1, 2};
                 m.doc["nodes"][1]["children"] = {2};
                 m.doc["scenes"][0]["nodes"] = {0};
             });
    list.glb("node_child_missing", 3, {"node 0", "child 9"}, "node 0's children name node 9 of 3", [](Model& m) {
        m.doc["nodes"][0]["children"] = {1, 9};
    });
    list.glb("node_mesh_missing", 3, {"node 2", "mesh 4"}, "node 2 names mesh 4 of 1",
             [](Model& m) { m.doc["nodes"][2]["mesh"] = 4; });
    list.glb("node_skin_missing", 3, {"node 2", "skin 3"}, "node 2 names skin 3 of 1",
             [](Model& m) { m.doc["nodes"][2]["skin"] = 3; });
    list.glb("node_rotation_zero", 3, {"node 1", "rotation"}, "node 1's rotation quaternion is (0, 0, 0, 0)",
             [](Model& m) {
                 m.doc["nodes"][1]["rotation"] = {0, 0, 0, 0};
             });
}

void addFileCases(CaseList& list) {
    const Model base = makeBaseModel();
    const std::string payload = encodeBase64(base.bin);
    {
        // '!' is not base64: a decoder that stops there gets 3 bytes, one that skips it is a character short.
        list.external("uri_bad_base64.gltf", 3, {"buffer 0"}, "the data: URI's base64 has '!' in it", nullptr,
                      "data:application/octet-stream;base64,AAAA!" + payload.substr(5));
    }
    list.external("uri_base64_too_short.gltf", 3, {"buffer 0", "byteLength"},
                  "the data: URI decodes to 783 of the 784 declared bytes", nullptr,
                  gltf_builder::dataUri(base.bin.substr(0, 783)));
    list.external("uri_missing_file.gltf", 3, {"buffer 0", "uri_missing_file.bin"},
                  "buffer 0's external file does not exist", nullptr, "uri_missing_file.bin");
    // In escape/, "../control_external.bin" is a valid buffer one folder up: it would cook if it were read.
    list.external("escape/uri_dot_dot.gltf", 3, {"buffer 0", "../control_external.bin"},
                  "buffer 0 is '../control_external.bin', outside the input's folder", nullptr,
                  "../control_external.bin");
    list.external("escape/uri_percent_dot_dot.gltf", 3, {"buffer 0", "%2E%2E/control_external.bin"},
                  "buffer 0 is '%2E%2E/control_external.bin', '..' percent-encoded", nullptr,
                  "%2E%2E/control_external.bin");
    list.external("uri_absolute_path.gltf", 3, {"buffer 0", "/etc/passwd"}, "buffer 0 is the absolute path /etc/passwd",
                  nullptr, "/etc/passwd");
    list.external("uri_file_scheme.gltf", 3, {"buffer 0", "file:"}, "buffer 0 is file:///etc/passwd", nullptr,
                  "file:///etc/passwd");
    list.external("uri_https_scheme.gltf", 3, {"buffer 0", "https:"}, "buffer 0 is an https: URL", nullptr,
                  "https://example.com/control_external.bin");

    list.gltf("ext_meshopt_required", 5, {"EXT_meshopt_compression"},
              "extensionsRequired lists EXT_meshopt_compression", [](Model& m) {
                  m.doc["extensionsUsed"] = {"EXT_meshopt_compression"};
                  m.doc["extensionsRequired"] = {"EXT_meshopt_compression"};
              });
    list.glb("ext_meshopt_required", 5, {"EXT_meshopt_compression"},
             "a GLB whose bufferView 0 is EXT_meshopt_compression data, required", [](Model& m) {
                 m.doc["extensionsUsed"] = {"EXT_meshopt_compression"};
                 m.doc["extensionsRequired"] = {"EXT_meshopt_compression"};
                 m.doc["bufferViews"][kPositions]["extensions"] = {{"EXT_meshopt_compression",
                                                                    {{"buffer", 0},
                                                                     {"byteOffset", 0},
                                                                     {"byteLength", 192},
                                                                     {"byteStride", 12},
                                                                     {"count", 16},
                                                                     {"mode", "ATTRIBUTES"}}}};
             });
    list.glb("ext_gpu_instancing_required", 5, {"EXT_mesh_gpu_instancing"},
             "extensionsRequired lists EXT_mesh_gpu_instancing", [](Model& m) {
                 m.doc["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
                 m.doc["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};
             });
    list.glb("ext_draco_buffer_view_missing", 3, {"mesh 0", "primitive 0", "KHR_draco_mesh_compression"},
             "a KHR_draco_mesh_compression primitive whose bufferView is 9 of 5", [](Model& m) {
                 m.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
                 m.doc["meshes"][0]["primitives"][0]["extensions"] = {
                     {"KHR_draco_mesh_compression",
                      {{"bufferView", 9}, {"attributes", {{"POSITION", 0}, {"JOINTS_0", 1}, {"WEIGHTS_0", 2}}}}}};
             });
}

// Draco varint (LEB128, 7 bits per byte, low bits first).
void appendVarint(std::string& out, uint64_t value) {
    while (value >= 0x80) {
        out.push_back(char(0x80 | (value & 0x7f)));
        value >>= 7;
    }
    out.push_back(char(value));
}

// A Draco 2.2 edgebreaker mesh stream that is only a connectivity header: `faces` faces over `vertices` vertices,
// as many symbols as faces, no attribute connectivity, and nothing after it. Draco reserves memory for every face
// before it reads a single symbol.
std::string dracoHeaderOnly(uint64_t vertices, uint64_t faces) {
    std::string s = "DRACO";
    s += std::string("\x02\x02\x01\x01", 4);  // bitstream 2.2, triangular mesh, edgebreaker
    s += std::string("\x00\x00", 2);          // flags: no metadata
    s.push_back('\0');                        // standard edgebreaker traversal
    appendVarint(s, vertices);
    appendVarint(s, faces);
    s.push_back('\0');       // attribute connectivities
    appendVarint(s, faces);  // symbols
    appendVarint(s, 0);      // split symbols
    return s;
}

void addDracoSizeCases(CaseList& list) {
    // 2^29 faces over 2^16 vertices pass Draco's own consistency checks (3F/2 edges fit V(V-1)/2); decoding would
    // reserve 4 GiB before failing on the missing symbols.
    list.glb("ext_draco_declares_2pow29_faces", 3,
             {"mesh 0", "primitive 0", "KHR_draco_mesh_compression", "536870912 faces", "limit"},
             "a 24-byte Draco stream whose header declares 2^29 faces: refused from the header, before decoding",
             [](Model& m) {
                 m.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
                 const int view = appendView(m, dracoHeaderOnly(uint64_t(1) << 16, uint64_t(1) << 29));
                 m.doc["meshes"][0]["primitives"][0]["extensions"] = {
                     {"KHR_draco_mesh_compression", {{"bufferView", view}, {"attributes", {{"POSITION", 0}}}}}};
             });
    list.glb("ext_draco_header_cut_short", 3, {"mesh 0", "primitive 0", "KHR_draco_mesh_compression", "cut short"},
             "a Draco stream that ends inside its connectivity header", [](Model& m) {
                 m.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
                 std::string stream = dracoHeaderOnly(3, 1);
                 stream.resize(stream.size() - 3);
                 const int view = appendView(m, stream);
                 m.doc["meshes"][0]["primitives"][0]["extensions"] = {
                     {"KHR_draco_mesh_compression", {{"bufferView", view}, {"attributes", {{"POSITION", 0}}}}}};
             });
}

void addPrimitiveCases(CaseList& list) {
    list.glb("prim_points_mode", 4, {"no body"}, "the only primitive is POINTS (skipped): nothing to hull",
             [](Model& m) {
                 m.doc["meshes"][0]["primitives"][0]["mode"] = 0;
                 m.doc["meshes"][0]["primitives"][0].erase("indices");
             });
    list.glb("prim_lines_mode", 4, {"no body"}, "the only primitive is LINES (skipped): nothing to hull",
             [](Model& m) { m.doc["meshes"][0]["primitives"][0]["mode"] = 1; });
    list.glb("prim_mode_9", 3, {"primitive 0", "mode 9"}, "primitive mode 9 (modes are 0-6)",
             [](Model& m) { m.doc["meshes"][0]["primitives"][0]["mode"] = 9; });
    list.glb("prim_single_point", 4, {"no body"},
             "every vertex at (0.25, 0.5, 0.25), all weighted to joint 0: one distinct point, no solid", [](Model& m) {
                 for (int v = 0; v < kVertexCount; ++v) {
                     putFloat(m, kPositions, v, 0, 0.25f);
                     putFloat(m, kPositions, v, 1, 0.5f);
                     putFloat(m, kPositions, v, 2, 0.25f);
                     putU8(m, kJoints, v, 0, 0);
                 }
                 m.doc["accessors"][kPositions]["min"] = {0.25, 0.5, 0.25};
                 m.doc["accessors"][kPositions]["max"] = {0.25, 0.5, 0.25};
             });
    list.glb("prim_no_position", 4, {"no body"}, "the only primitive has no POSITION (skipped): nothing to hull",
             [](Model& m) { m.doc["meshes"][0]["primitives"][0]["attributes"].erase("POSITION"); });
    list.glb("prim_joints_without_weights", 3, {"primitive 0", "WEIGHTS"}, "JOINTS_0 without WEIGHTS_0",
             [](Model& m) { m.doc["meshes"][0]["primitives"][0]["attributes"].erase("WEIGHTS_0"); });
    list.glb("prim_weights_without_joints", 3, {"primitive 0", "JOINTS"}, "WEIGHTS_0 without JOINTS_0",
             [](Model& m) { m.doc["meshes"][0]["primitives"][0]["attributes"].erase("JOINTS_0"); });
    list.glb("prim_joints_count_mismatch", 3, {"accessor 1", "count 15"}, "JOINTS_0 has 15 elements for 16 vertices",
             [](Model& m) { m.doc["accessors"][kJoints]["count"] = 15; });
    list.glb("prim_index_count_not_triangles", 3, {"primitive 0", "71"}, "TRIANGLES with 71 indices",
             [](Model& m) { m.doc["accessors"][kIndices]["count"] = 71; });
}

}  // namespace

std::vector<BadCase> makeControls() {
    const Model base = makeBaseModel();
    std::vector<BadCase> controls(3);
    controls[0].file = "control.glb";
    controls[0].files = {{"control.glb", toGlb(base)}};
    controls[1].file = "control_data_uri.gltf";
    controls[1].files = {{"control_data_uri.gltf", toDataUriGltf(base)}};
    controls[2].file = "control_external.gltf";
    controls[2].files = {{"control_external.gltf", toExternalGltf(base, "control_external.bin")},
                         {"control_external.bin", base.bin}};
    for (BadCase& c : controls) {
        c.exit_code = 0;
        c.description = "the valid base model every case is mutated from";
    }
    // The escape/ cases with the folder above allowed: they fail only because the URI leaves the input's folder.
    // "{tests/bad}" stands for this folder's path; the test substitutes it. No files: the cases write them.
    for (const char* file : {"escape/uri_dot_dot.gltf", "escape/uri_percent_dot_dot.gltf"}) {
        BadCase c;
        c.file = file;
        c.exit_code = 0;
        c.args = {"--allow-path", "{tests/bad}"};
        c.description = "an escape/ case with --allow-path naming the folder its buffer is in";
        controls.push_back(c);
    }
    return controls;
}

// References a valid glTF keeps in range although the cook never follows them, a malformed extensionsRequired,
// and URIs whose query, fragment or escapes readers disagree about (issue 13: they must be refused, exit 3).
void addReferenceCases(CaseList& list) {
    list.glb("range_default_scene_missing", 3, {"scene", "5"}, "the default scene is 5 of 1",
             [](Model& m) { m.doc["scene"] = 5; });
    list.glb("range_scene_root_missing", 3, {"scene 0", "root node 9"}, "scene 0 lists node 9 of 3 as a root",
             [](Model& m) {
                 m.doc["scenes"][0]["nodes"] = {0, 2, 9};
             });
    list.glb("range_normal_accessor_missing", 3, {"mesh 0", "NORMAL", "accessor 40"},
             "mesh 0 primitive 0's NORMAL names accessor 40 of 5",
             [](Model& m) { m.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 40; });
    list.glb("range_texcoord_accessor_missing", 3, {"mesh 0", "TEXCOORD_0", "accessor 41"},
             "mesh 0 primitive 0's TEXCOORD_0 names accessor 41 of 5",
             [](Model& m) { m.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 41; });
    list.glb("range_material_missing", 3, {"mesh 0", "material 3"}, "mesh 0 primitive 0 uses material 3 of none",
             [](Model& m) { m.doc["meshes"][0]["primitives"][0]["material"] = 3; });
    list.glb(
        "range_animation_channel_node_missing", 3, {"animation 0", "node 99"},
        "animation 0's channel targets node 99 of 3", [](Model& m) {
            m.doc["animations"] = Json::array(
                {{{"samplers", Json::array({{{"input", 0}, {"output", 0}}})},
                  {"channels", Json::array({{{"sampler", 0}, {"target", {{"node", 99}, {"path", "rotation"}}}}})}}});
        });
    list.glb(
        "range_animation_sampler_missing", 3, {"animation 0", "sampler 4"}, "animation 0's channel uses sampler 4 of 1",
        [](Model& m) {
            m.doc["animations"] = Json::array(
                {{{"samplers", Json::array({{{"input", 0}, {"output", 0}}})},
                  {"channels", Json::array({{{"sampler", 4}, {"target", {{"node", 1}, {"path", "rotation"}}}}})}}});
        });
    list.glb("ext_required_string", 3, {"extensionsRequired"}, "extensionsRequired is a string, not an array",
             [](Model& m) { m.doc["extensionsRequired"] = "EXT_meshopt_compression"; });
    list.external("uri_query.gltf", 3, {"buffer 0", "query"},
                  "buffer 0 is 'control_external.bin?x': the query names no file (the glTF writer once cut it off "
                  "and read another file)",
                  nullptr, "control_external.bin?x");
    list.external("uri_fragment.gltf", 3, {"buffer 0", "fragment"},
                  "buffer 0 is 'control_external.bin#x': a fragment names no file", nullptr, "control_external.bin#x");
    list.external("uri_bad_percent_escape.gltf", 3, {"buffer 0", "percent escape"},
                  "buffer 0 is 'control%zzexternal.bin': a malformed percent escape", nullptr,
                  "control%zzexternal.bin");
}

std::vector<BadCase> makeBadCases() {
    CaseList list;
    addFramingCases(list);
    addJsonCases(list);
    addRangeCases(list);
    addOverflowCases(list);
    addDataCases(list);
    addHierarchyCases(list);
    addFileCases(list);
    addPrimitiveCases(list);
    addDracoSizeCases(list);
    addReferenceCases(list);
    return list.take();
}

}  // namespace proxycook::genbad
