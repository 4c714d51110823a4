#include "export/mesh_writer.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <sstream>

namespace proxycook {

namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

template <typename Mesh>
Result<std::string> writeMesh(const ConvexHull& hull, const std::string& extension, bool fan) {
    Mesh mesh;
    std::vector<typename Mesh::VertexHandle> handles;
    handles.reserve(hull.vertices.size());
    for (const Vec3& v : hull.vertices)
        handles.push_back(mesh.add_vertex(OpenMesh::Vec3d(v.x, v.y, v.z)));
    for (const std::vector<int>& face : hull.faces) {
        if (fan) {
            for (size_t k = 1; k + 1 < face.size(); ++k) {
                mesh.add_face(handles[static_cast<size_t>(face[0])], handles[static_cast<size_t>(face[k])],
                              handles[static_cast<size_t>(face[k + 1])]);
            }
        } else {
            std::vector<typename Mesh::VertexHandle> polygon;
            for (int v : face)
                polygon.push_back(handles[static_cast<size_t>(v)]);
            mesh.add_face(polygon);
        }
    }
    omerr().disable();
    omlog().disable();
    std::ostringstream out;
    if (!OpenMesh::IO::write_mesh(mesh, out, extension, OpenMesh::IO::Options::Default, 17)) {
        return makeError(ErrorKind::Processing, "", "", "the " + extension + " writer failed");
    }
    return out.str();
}

}  // namespace

Result<std::string> renderHullMesh(const ConvexHull& hull, const std::string& extension) {
    if (extension == ".stl") return writeMesh<TriMesh>(hull, extension, true);
    if (extension == ".obj" || extension == ".ply" || extension == ".off") {
        return writeMesh<PolyMesh>(hull, extension, false);
    }
    return makeError(ErrorKind::Usage, "", "",
                     "unknown mesh output format '" + extension + "' (expected .obj, .ply, .off or .stl)");
}

}  // namespace proxycook
