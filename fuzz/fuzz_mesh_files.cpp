// fuzz_mesh_files: byte 0 picks the format (OBJ, OFF, PLY, STL by its value mod 4), the rest is the file's bytes ->
// parsePlainMesh (no file is written: the readers work on bytes) -> analyzeMeshTopology on what it returns.
//
// Invariants (abort = finding): no crash, UB, leak or out-of-memory; an Ok mesh has finite vertices, whole triangles
// whose indices are in range, and sizes linear in the input (vertices <= bytes, indices <= 3 x bytes + 3: what the
// count checks promise, so no count makes the readers allocate more than the file can hold); an STL mesh's vertices
// are distinct (the reader welded them); an error has a kind the header documents (InvalidInput or Unsupported),
// names the file and says what is wrong.
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "io/mesh_files.h"
#include "mass/mesh_topology.h"

namespace {

using proxycook::fuzz::failInvariant;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0) return 0;
    const auto format = static_cast<proxycook::PlainMeshFormat>(data[0] % 4);
    const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    auto mesh = proxycook::parsePlainMesh(bytes, format, "input");
    if (!mesh) {
        const proxycook::Error& error = mesh.error();
        if (error.kind != proxycook::ErrorKind::InvalidInput && error.kind != proxycook::ErrorKind::Unsupported)
            failInvariant("undocumented error kind: " + error.message());
        if (error.file != "input" || error.what.empty()) failInvariant("error without file or problem");
        return 0;
    }
    if (mesh->triangles.size() % 3 != 0) failInvariant("a partial triangle");
    if (mesh->vertices.size() > bytes.size()) failInvariant("more vertices than bytes");
    if (mesh->triangles.size() > 3 * bytes.size() + 3) failInvariant("more triangle corners than 3 per byte");
    for (const proxycook::Vec3& v : mesh->vertices)
        if (!proxycook::isFinite(v)) failInvariant("a vertex that is not finite");
    for (uint32_t i : mesh->triangles)
        if (i >= mesh->vertices.size()) failInvariant("a triangle index out of range");
    const proxycook::MeshTopology topology =
        proxycook::analyzeMeshTopology(mesh->vertices, mesh->triangles, mesh->vertices_distinct);
    if (mesh->vertices_distinct) {
        const proxycook::MeshTopology welded = proxycook::analyzeMeshTopology(mesh->vertices, mesh->triangles);
        if (welded.welded_vertices != mesh->vertices.size()) failInvariant("an STL mesh with duplicate vertices");
        if (welded.boundary_edges != topology.boundary_edges ||
            welded.inconsistent_edges != topology.inconsistent_edges ||
            welded.non_manifold_edges != topology.non_manifold_edges)
            failInvariant("the distinct-vertices shortcut changed the edge counts");
    }
    if (topology.triangles + topology.degenerate_triangles != mesh->triangles.size() / 3)
        failInvariant("kept + degenerate triangles != triangles");
    return 0;
}
