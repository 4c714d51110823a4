// Accessor decoding: everything that touches raw buffer bytes lives here.
#include "io/accessor_decode.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace proxycook {
namespace {

// a * b + c without wrapping; false on overflow of uint64_t.
bool mulAdd(uint64_t a, uint64_t b, uint64_t c, uint64_t& out) {
    uint64_t product = 0;
    if (__builtin_mul_overflow(a, b, &product)) return false;
    return !__builtin_add_overflow(product, c, &out);
}

int componentSizeOf(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;  // INT and DOUBLE are not glTF 2.0 accessor component types
    }
}

const char* typeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return "SCALAR";
        case TINYGLTF_TYPE_VEC2:
            return "VEC2";
        case TINYGLTF_TYPE_VEC3:
            return "VEC3";
        case TINYGLTF_TYPE_VEC4:
            return "VEC4";
        case TINYGLTF_TYPE_MAT2:
            return "MAT2";
        case TINYGLTF_TYPE_MAT3:
            return "MAT3";
        case TINYGLTF_TYPE_MAT4:
            return "MAT4";
        default:
            return "unknown";
    }
}

// One component at p, converted per glTF 2.0 §3.11 (normalized integers map to [0,1] or [-1,1]).
double readComponent(const unsigned char* p, int component_type, bool normalized) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t v;
            std::memcpy(&v, p, 1);
            return normalized ? std::max(v / 127.0, -1.0) : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            uint8_t v;
            std::memcpy(&v, p, 1);
            return normalized ? v / 255.0 : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(v / 32767.0, -1.0) : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0 : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return normalized ? v / 4294967295.0 : double(v);
        }
        default: {
            float v;
            std::memcpy(&v, p, 4);
            return double(v);
        }
    }
}

// Byte layout of one element: matrix columns start on 4-byte boundaries (glTF 2.0 §3.6.2.4).
struct ElementLayout {
    int components = 0;
    int rows = 0;           // components per column (1 for non-matrix types: each component its own "column")
    int column_stride = 0;  // bytes between columns
    uint64_t size = 0;      // bytes of one element
};

ElementLayout layoutOf(int type, int component_size) {
    ElementLayout layout;
    layout.components = componentCountOf(type);
    if (type == TINYGLTF_TYPE_MAT2 || type == TINYGLTF_TYPE_MAT3 || type == TINYGLTF_TYPE_MAT4) {
        layout.rows = type == TINYGLTF_TYPE_MAT2 ? 2 : (type == TINYGLTF_TYPE_MAT3 ? 3 : 4);
        layout.column_stride = (layout.rows * component_size + 3) / 4 * 4;
        layout.size = uint64_t(layout.column_stride) * uint64_t(layout.components / layout.rows);
    } else {
        layout.rows = layout.components;
        layout.column_stride = layout.components * component_size;
        layout.size = uint64_t(layout.components) * uint64_t(component_size);
    }
    return layout;
}

// Where a run of elements lives after all checks: data[offset + i * stride].
struct ByteRange {
    const unsigned char* data = nullptr;
    uint64_t stride = 0;
};

Result<ByteRange> locateElements(const tinygltf::Model& model, int view_index, uint64_t accessor_offset, uint64_t count,
                                 uint64_t element_size, bool allow_stride, const AccessorContext& ctx,
                                 const std::string& what_part) {
    auto fail = [&](const std::string& what) {
        return makeError(ErrorKind::InvalidInput, *ctx.file, ctx.where, what_part + what);
    };
    if (view_index < 0 || size_t(view_index) >= model.bufferViews.size())
        return fail("bufferView " + std::to_string(view_index) + " does not exist (the file has " +
                    std::to_string(model.bufferViews.size()) + ")");
    const tinygltf::BufferView& view = model.bufferViews[size_t(view_index)];
    if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
        return fail("bufferView " + std::to_string(view_index) + " names buffer " + std::to_string(view.buffer) +
                    ", which does not exist");
    const tinygltf::Buffer& buffer = model.buffers[size_t(view.buffer)];
    const bool synthetic = view_index >= ctx.first_synthetic_view;
    const uint64_t view_offset = synthetic ? 0 : uint64_t(view.byteOffset);
    const uint64_t view_length = synthetic ? uint64_t(buffer.data.size()) : uint64_t(view.byteLength);
    uint64_t view_end = 0;
    if (!mulAdd(1, view_offset, view_length, view_end) || view_end > buffer.data.size())
        return fail("bufferView " + std::to_string(view_index) + " (byteOffset " + std::to_string(view_offset) +
                    ", byteLength " + std::to_string(view_length) + ") runs past the end of buffer " +
                    std::to_string(view.buffer) + " (" + std::to_string(buffer.data.size()) + " bytes)");
    uint64_t stride = element_size;
    if (allow_stride && !synthetic && view.byteStride != 0) {
        stride = uint64_t(view.byteStride);
        if (stride < element_size)
            return fail("byteStride " + std::to_string(stride) + " of bufferView " + std::to_string(view_index) +
                        " is smaller than the element size " + std::to_string(element_size));
    }
    if (count > 0) {
        // Last byte needed: accessor_offset + (count - 1) * stride + element_size, all overflow-checked.
        uint64_t end = 0;
        if (!mulAdd(count - 1, stride, accessor_offset, end) || __builtin_add_overflow(end, element_size, &end) ||
            end > view_length)
            return fail("count " + std::to_string(count) + " x stride " + std::to_string(stride) + " from byteOffset " +
                        std::to_string(accessor_offset) + " needs more than the " + std::to_string(view_length) +
                        " bytes of bufferView " + std::to_string(view_index));
    }
    return ByteRange{buffer.data.data() + view_offset + accessor_offset, stride};
}

}  // namespace

int componentCountOf(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        case TINYGLTF_TYPE_MAT2:
            return 4;
        case TINYGLTF_TYPE_MAT3:
            return 9;
        case TINYGLTF_TYPE_MAT4:
            return 16;
        default:
            return 0;
    }
}

Result<std::vector<double>> decodeAccessor(const tinygltf::Model& model, int accessor_index, int expected_type,
                                           const AccessorContext& ctx, DecodeBudget& budget) {
    auto fail = [&](const std::string& what) { return makeError(ErrorKind::InvalidInput, *ctx.file, ctx.where, what); };
    if (accessor_index < 0 || size_t(accessor_index) >= model.accessors.size())
        return fail("accessor " + std::to_string(accessor_index) + " does not exist (the file has " +
                    std::to_string(model.accessors.size()) + ")");
    const tinygltf::Accessor& accessor = model.accessors[size_t(accessor_index)];
    const int component_size = componentSizeOf(accessor.componentType);
    if (component_size == 0)
        return fail("componentType " + std::to_string(accessor.componentType) + " is not a glTF 2.0 type");
    if (componentCountOf(accessor.type) == 0) return fail("type " + std::to_string(accessor.type) + " is unknown");
    if (expected_type >= 0 && accessor.type != expected_type)
        return fail(std::string("type is ") + typeName(accessor.type) + ", expected " + typeName(expected_type));
    const ElementLayout layout = layoutOf(accessor.type, component_size);
    const uint64_t count = uint64_t(accessor.count);

    // Locate (and bounds-check) the base data before allocating anything from `count`.
    ByteRange base;
    if (accessor.bufferView >= 0) {
        auto located = locateElements(model, accessor.bufferView, uint64_t(accessor.byteOffset), count, layout.size,
                                      true, ctx, "");
        if (!located) return located.error();
        base = located.value();
    }
    const auto& sparse = accessor.sparse;
    ByteRange sparse_indices, sparse_values;
    int sparse_index_size = 0;
    const uint64_t sparse_count = sparse.isSparse ? uint64_t(std::max(sparse.count, 0)) : 0;
    if (sparse.isSparse) {
        if (sparse.count <= 0 || uint64_t(sparse.count) > count)
            return fail("sparse count " + std::to_string(sparse.count) + " is not in 1.." + std::to_string(count));
        sparse_index_size = componentSizeOf(sparse.indices.componentType);
        if (sparse_index_size == 0 || sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
            sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT ||
            sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
            return fail("sparse indices componentType " + std::to_string(sparse.indices.componentType) +
                        " is not an unsigned integer type");
        auto indices = locateElements(model, sparse.indices.bufferView, uint64_t(sparse.indices.byteOffset),
                                      sparse_count, uint64_t(sparse_index_size), false, ctx, "sparse indices: ");
        if (!indices) return indices.error();
        sparse_indices = indices.value();
        auto values = locateElements(model, sparse.values.bufferView, uint64_t(sparse.values.byteOffset), sparse_count,
                                     layout.size, false, ctx, "sparse values: ");
        if (!values) return values.error();
        sparse_values = values.value();
    }

    // Charged before allocating: 8 bytes per decoded double (count x components), all overflow-checked.
    uint64_t values_count = 0, bytes = 0;
    const bool representable =
        mulAdd(count, uint64_t(layout.components), 0, values_count) && mulAdd(values_count, 8, 0, bytes);
    if (!representable || bytes > budget.limit - std::min(budget.limit, budget.used))
        return fail("decoded data would exceed the limit of " + std::to_string(budget.limit) + " bytes (count " +
                    std::to_string(count) + " of " + typeName(accessor.type) + " needs " +
                    (representable ? std::to_string(bytes) : std::string("more than 2^64")) + " bytes of doubles, " +
                    std::to_string(budget.used) + " bytes decoded before" +
                    (budget.limit_origin.empty() ? std::string() : "; " + budget.limit_origin) + ")");
    budget.used += bytes;

    const int columns = layout.components / layout.rows;
    auto readElement = [&](const unsigned char* element, double* out) {
        for (int c = 0; c < columns; ++c)
            for (int r = 0; r < layout.rows; ++r)
                out[c * layout.rows + r] = readComponent(element + c * layout.column_stride + r * component_size,
                                                         accessor.componentType, accessor.normalized);
    };
    std::vector<double> values(size_t(values_count), 0.0);  // no bufferView: zeros (glTF 2.0 §3.6.2.3)
    if (base.data != nullptr)
        for (uint64_t i = 0; i < count; ++i)
            readElement(base.data + i * base.stride, values.data() + i * uint64_t(layout.components));
    int64_t previous = -1;
    for (uint64_t s = 0; s < sparse_count; ++s) {
        const double index_value =
            readComponent(sparse_indices.data + s * uint64_t(sparse_index_size), sparse.indices.componentType, false);
        const auto target = int64_t(index_value);
        if (target <= previous || uint64_t(target) >= count)
            return fail("sparse index " + std::to_string(target) + " at position " + std::to_string(s) +
                        (target <= previous ? " is not increasing" : " is not below count " + std::to_string(count)));
        previous = target;
        readElement(sparse_values.data + s * sparse_values.stride,
                    values.data() + uint64_t(target) * uint64_t(layout.components));
    }
    return values;
}

}  // namespace proxycook
