#include "io/mesh_files.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

namespace proxycook {

namespace {

using OpenMesh::EdgeHandle;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;
using OpenMesh::IO::BaseImporter;

// Collects OpenMesh's parse as a raw soup: vertices in file order, polygons fanned. Everything but positions
// and faces is ignored. Building no half-edge mesh keeps non-manifold input intact for diagnosis.
class SoupImporter final : public BaseImporter {
public:
    explicit SoupImporter(PlainMesh& mesh) : mesh_(mesh) {}

    VertexHandle add_vertex(const OpenMesh::Vec3f& p) override { return add_vertex(OpenMesh::Vec3d(p)); }
    VertexHandle add_vertex(const OpenMesh::Vec3d& p) override {
        mesh_.vertices.push_back({p[0], p[1], p[2]});
        return VertexHandle(static_cast<int>(mesh_.vertices.size() - 1));
    }
    VertexHandle add_vertex() override { return add_vertex(OpenMesh::Vec3d(0, 0, 0)); }
    HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
    FaceHandle add_face(const VHandles& indices) override {
        if (indices.size() < 3) {
            ++degenerate_faces_;
            return FaceHandle();
        }
        for (const VertexHandle& v : indices) {
            if (!v.is_valid() || static_cast<size_t>(v.idx()) >= mesh_.vertices.size()) {
                ++bad_indices_;
                return FaceHandle();
            }
        }
        for (size_t k = 1; k + 1 < indices.size(); ++k) {
            mesh_.triangles.push_back(static_cast<uint32_t>(indices[0].idx()));
            mesh_.triangles.push_back(static_cast<uint32_t>(indices[k].idx()));
            mesh_.triangles.push_back(static_cast<uint32_t>(indices[k + 1].idx()));
        }
        return FaceHandle(static_cast<int>(faces_++));
    }
    FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
    void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec2f>&) override {}
    void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec3f>&) override {}
    void set_face_texindex(FaceHandle, int) override {}
    void set_point(VertexHandle v, const OpenMesh::Vec3f& p) override {
        if (v.is_valid() && static_cast<size_t>(v.idx()) < mesh_.vertices.size()) {
            mesh_.vertices[static_cast<size_t>(v.idx())] = {p[0], p[1], p[2]};
        }
    }
    void set_halfedge(VertexHandle, HalfedgeHandle) override {}
    void set_normal(VertexHandle, const OpenMesh::Vec3f&) override {}
    void set_normal(VertexHandle, const OpenMesh::Vec3d&) override {}
    void set_color(VertexHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(VertexHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(VertexHandle, const OpenMesh::Vec3f&) override {}
    void set_color(VertexHandle, const OpenMesh::Vec4f&) override {}
    void set_texcoord(VertexHandle, const OpenMesh::Vec2f&) override {}
    void set_status(VertexHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_next(HalfedgeHandle, HalfedgeHandle) override {}
    void set_face(HalfedgeHandle, FaceHandle) override {}
    void request_face_texcoords2D() override {}
    void set_texcoord(HalfedgeHandle, const OpenMesh::Vec2f&) override {}
    void set_texcoord(VertexHandle, const OpenMesh::Vec3f&) override {}
    void set_texcoord(HalfedgeHandle, const OpenMesh::Vec3f&) override {}
    void set_status(HalfedgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_color(EdgeHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(EdgeHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(EdgeHandle, const OpenMesh::Vec3f&) override {}
    void set_color(EdgeHandle, const OpenMesh::Vec4f&) override {}
    void set_status(EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_normal(FaceHandle, const OpenMesh::Vec3f&) override {}
    void set_normal(FaceHandle, const OpenMesh::Vec3d&) override {}
    void set_color(FaceHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(FaceHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(FaceHandle, const OpenMesh::Vec3f&) override {}
    void set_color(FaceHandle, const OpenMesh::Vec4f&) override {}
    void set_status(FaceHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void add_texture_information(int, std::string) override {}
    size_t n_vertices() const override { return mesh_.vertices.size(); }
    size_t n_faces() const override { return faces_; }
    size_t n_edges() const override { return 0; }

    size_t degenerate_faces_ = 0;
    size_t bad_indices_ = 0;

private:
    PlainMesh& mesh_;
    size_t faces_ = 0;
};

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

Result<PlainMesh> loadOpenMeshFile(const std::string& path) {
    {
        std::ifstream probe(path, std::ios::binary);
        if (!probe) return makeError(ErrorKind::Io, path, "", "cannot open the file");
    }
    PlainMesh mesh;
    mesh.file = path;
    SoupImporter importer(mesh);
    // OpenMesh reports parse problems on its own streams; ours are the only messages the user sees.
    omerr().disable();
    omlog().disable();
    omout().disable();
    OpenMesh::IO::Options options;
    const bool ok = OpenMesh::IO::IOManager().read(path, importer, options);
    if (!ok) return makeError(ErrorKind::InvalidInput, path, "", "the mesh reader could not parse the file");
    if (importer.bad_indices_ > 0) {
        return makeError(ErrorKind::InvalidInput, path, "",
                         std::to_string(importer.bad_indices_) + " faces refer to vertices that do not exist");
    }
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
        if (!isFinite(mesh.vertices[i])) {
            return makeError(ErrorKind::InvalidInput, path, "vertex " + std::to_string(i),
                             "coordinate is NaN or infinite");
        }
    }
    if (importer.degenerate_faces_ > 0) {
        mesh.warnings.push_back({"faces-skipped", path + ": skipped " + std::to_string(importer.degenerate_faces_) +
                                                      " faces with fewer than 3 vertices"});
    }
    return mesh;
}

Result<PlainMesh> loadGltfMesh(const std::string& path, const LoadOptions& options) {
    auto scene = loadScene(path, options);
    if (!scene) return scene.error();
    PlainMesh mesh;
    mesh.file = path;
    mesh.warnings = scene->warnings;
    const std::vector<Mat4> world = computeWorldTransforms(*scene);
    for (size_t n = 0; n < scene->nodes.size(); ++n) {
        const SceneNode& node = scene->nodes[n];
        if (node.mesh < 0) continue;
        // glTF: a skinned mesh's node transform is ignored; its positions are already in model space.
        const Mat4 transform = node.skin >= 0 ? Mat4{} : world[n];
        for (const ScenePrimitive& primitive : scene->meshes[static_cast<size_t>(node.mesh)].primitives) {
            const auto base = static_cast<uint32_t>(mesh.vertices.size());
            for (const Vec3& p : primitive.positions)
                mesh.vertices.push_back(transformPoint(transform, p));
            for (uint32_t index : primitive.indices)
                mesh.triangles.push_back(base + index);
        }
    }
    if (mesh.vertices.empty()) {
        return makeError(ErrorKind::Processing, path, "", "no node places a triangle mesh", "no-mesh");
    }
    return mesh;
}

}  // namespace

Result<PlainMesh> loadPlainMesh(const std::string& path, const LoadOptions& options) {
    const std::string ext = lowerExtension(path);
    if (ext == ".gltf" || ext == ".glb") return loadGltfMesh(path, options);
    if (ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl" || ext == ".stla" || ext == ".stlb") {
        return loadOpenMeshFile(path);
    }
    return makeError(ErrorKind::Unsupported, path, "",
                     "unknown mesh format '" + ext + "' (expected .gltf, .glb, .obj, .ply, .off or .stl)");
}

}  // namespace proxycook
