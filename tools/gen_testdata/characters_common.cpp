#include <cmath>
#include <stdexcept>

#include "characters.h"

namespace proxycook::gen {

GltfBuilder characterBuilder() {
    GltfBuilder b;
    b.doc["asset"]["generator"] = "proxycook_gen_testdata";
    b.doc["scene"] = 0;
    b.doc["scenes"] = Json::array({Json{{"nodes", Json::array()}}});
    b.doc["nodes"] = Json::array();
    b.doc["meshes"] = Json::array();
    b.doc["skins"] = Json::array();
    return b;
}

Mat4 exactLocalMatrix(const NodeSpec& spec) {
    Mat4 m = composeTrs(spec.translation, spec.rotation, {1, 1, 1});
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) {
            const double rounded = std::round(m.at(row, col));
            if (std::fabs(m.at(row, col) - rounded) < 1e-9) m.at(row, col) = rounded == 0.0 ? 0.0 : rounded;
        }
    }
    return m;
}

std::vector<Mat4> worldMatrices(const std::vector<NodeSpec>& specs) {
    std::vector<Mat4> world;
    for (const NodeSpec& spec : specs) {
        const Mat4 local = exactLocalMatrix(spec);
        world.push_back(spec.parent < 0 ? local : multiply(world[static_cast<std::size_t>(spec.parent)], local));
    }
    return world;
}

float exactFloat(double value, const char* what) {
    const float f = static_cast<float>(value);
    if (static_cast<double>(f) != value) {
        throw std::runtime_error(std::string(what) + " value " + std::to_string(value) + " is not exact in float");
    }
    return f;
}

Json nodeJson(const NodeSpec& spec) {
    Json node;
    node["name"] = spec.name;
    const Vec3 t = spec.translation;
    if (t.x != 0 || t.y != 0 || t.z != 0) node["translation"] = {t.x, t.y, t.z};
    const Quat q = spec.rotation;
    if (q.x != 0 || q.y != 0 || q.z != 0 || q.w != 1) node["rotation"] = {q.x, q.y, q.z, q.w};
    return node;
}

std::string matrixBytes(const std::vector<Mat4>& matrices) {
    std::string bytes;
    for (const Mat4& m : matrices) {
        for (double v : m.m)
            appendValue(bytes, exactFloat(v, "matrix"));
    }
    return bytes;
}

void pointBounds(const std::vector<Vec3>& points, std::vector<double>& min, std::vector<double>& max) {
    Aabb box;
    for (const Vec3& p : points)
        box.add(p);
    // The accessor holds floats: bounds are the float values (exact here, see exactFloat).
    min = {static_cast<float>(box.min.x), static_cast<float>(box.min.y), static_cast<float>(box.min.z)};
    max = {static_cast<float>(box.max.x), static_cast<float>(box.max.y), static_cast<float>(box.max.z)};
}

Json vec3Json(Vec3 v) { return Json::array({v.x, v.y, v.z}); }

Json expectedBodyJson(const ExpectedBody& body, double density) {
    const MassExpectation mass = massFromMoments(body.moments, density);
    Json j;
    j["name"] = body.name;
    j["node"] = body.node;
    j["skin"] = 0;
    j["joint"] = body.joint;
    j["parent"] = body.parent < 0 ? Json(nullptr) : Json(body.parent);
    j["mergedNodes"] = body.merged_nodes;
    j["points"] = body.points;
    j["solid"] = body.solid;
    Json vertices = Json::array();
    for (const Vec3& v : body.hull_vertices)
        vertices.push_back(vec3Json(v));
    j["hullVertices"] = vertices;
    j["hullFaces"] = body.hull_faces;
    j["volume"] = mass.volume;
    j["mass"] = mass.mass;
    j["centerOfMass"] = vec3Json(mass.center_of_mass);
    Json inertia = Json::array();
    for (const auto& row : mass.inertia.rows)
        inertia.push_back(Json::array({row[0], row[1], row[2]}));
    j["inertia"] = inertia;
    return j;
}

}  // namespace proxycook::gen
