// Draco encode/decode of small triangle meshes (see draco_encode.h).
#include "io/draco_encode.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include "io/gltf_precheck.h"

namespace proxycook {

Result<DracoTriangleMesh> decodeDracoTriangles(std::string_view bytes, int position_attribute_id) {
    // The loader's default decode limit for a file of these bytes, charged from the stream's header before Draco
    // allocates from it (gltf_precheck.h).
    DecodeBudget budget;
    budget.limit = decodeLimitBytes(0, bytes.size(), &budget.limit_origin);
    if (Status charged = chargeDracoStream(bytes, budget); !charged) {
        Error error = charged.error();
        error.where = "Draco";
        error.what = "the stream " + error.what;
        return error;
    }
    draco::DecoderBuffer buffer;
    buffer.Init(bytes.data(), bytes.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok())
        return makeError(ErrorKind::InvalidInput, {}, "Draco",
                         std::string("cannot decode: ") + decoded.status().error_msg_string(), "draco-decode");
    const std::unique_ptr<draco::Mesh>& mesh = decoded.value();
    const draco::PointAttribute* attribute =
        position_attribute_id < 0 ? nullptr
                                  : mesh->GetAttributeByUniqueId(static_cast<uint32_t>(position_attribute_id));
    if (!attribute || attribute->num_components() != 3)
        return makeError(ErrorKind::InvalidInput, {}, "Draco",
                         "no 3-component attribute with id " + std::to_string(position_attribute_id), "draco-decode");
    DracoTriangleMesh out;
    out.position_attribute_id = position_attribute_id;
    out.min = {HUGE_VALF, HUGE_VALF, HUGE_VALF};
    out.max = {-HUGE_VALF, -HUGE_VALF, -HUGE_VALF};
    for (uint32_t p = 0; p < mesh->num_points(); ++p) {
        float xyz[3];
        if (!attribute->ConvertValue<float, 3>(attribute->mapped_index(draco::PointIndex(p)), xyz))
            return makeError(ErrorKind::InvalidInput, {}, "Draco", "cannot read point " + std::to_string(p),
                             "draco-decode");
        for (int k = 0; k < 3; ++k) {
            out.positions.push_back(xyz[k]);
            out.min[static_cast<size_t>(k)] = std::min(out.min[static_cast<size_t>(k)], xyz[k]);
            out.max[static_cast<size_t>(k)] = std::max(out.max[static_cast<size_t>(k)], xyz[k]);
        }
    }
    for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
        for (int k = 0; k < 3; ++k)
            out.indices.push_back(mesh->face(f)[k].value());
    return out;
}

Result<DracoTriangleMesh> encodeDracoTriangles(std::span<const float> positions, std::span<const uint32_t> indices,
                                               int position_bits) {
    if (position_bits < 0 || position_bits > 30)
        return makeError(ErrorKind::Usage, {}, "Draco",
                         "position bits must be 0..30, not " + std::to_string(position_bits), "bad-bits");
    if (positions.size() % 3 != 0 || indices.size() % 3 != 0 || indices.empty())
        return makeError(ErrorKind::Usage, {}, "Draco", "positions and indices must come in threes", "bad-mesh");
    const uint32_t point_count = static_cast<uint32_t>(positions.size() / 3);
    for (uint32_t index : indices)
        if (index >= point_count)
            return makeError(ErrorKind::Usage, {}, "Draco", "index " + std::to_string(index) + " out of range",
                             "bad-mesh");
    draco::Mesh mesh;
    mesh.set_num_points(point_count);
    draco::GeometryAttribute position;
    position.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
    const int attribute_id = mesh.AddAttribute(position, true, point_count);
    draco::PointAttribute* attribute = mesh.attribute(attribute_id);
    for (uint32_t p = 0; p < point_count; ++p)
        attribute->SetAttributeValue(draco::AttributeValueIndex(p), &positions[3 * static_cast<size_t>(p)]);
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        draco::Mesh::Face face;
        for (int k = 0; k < 3; ++k)
            face[k] = draco::PointIndex(indices[t + static_cast<size_t>(k)]);
        mesh.AddFace(face);
    }
    draco::Encoder encoder;
    encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
    encoder.SetSpeedOptions(0, 0);  // best compression: hulls are tiny, time does not matter
    if (position_bits > 0) encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, position_bits);
    draco::EncoderBuffer buffer;
    const draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
    if (!status.ok())
        return makeError(ErrorKind::Processing, {}, "Draco", std::string("encoding failed: ") + status.error_msg(),
                         "draco-encode");
    const std::string bytes(buffer.data(), buffer.size());
    auto decoded = decodeDracoTriangles(bytes, static_cast<int>(attribute->unique_id()));
    if (!decoded)
        return makeError(ErrorKind::Processing, {}, "Draco", "own output does not decode: " + decoded.error().what,
                         "draco-encode");
    if (decoded->indices.size() != indices.size() || decoded->positions.empty())
        return makeError(ErrorKind::Processing, {}, "Draco",
                         "decoded mesh has " + std::to_string(decoded->indices.size() / 3) + " triangles, not " +
                             std::to_string(indices.size() / 3),
                         "draco-encode");
    decoded->bytes = bytes;
    return std::move(*decoded);
}

}  // namespace proxycook
