// fuzz_mass: bytes -> vertices (int16 lattice or raw doubles) + triangle indices (reduced below the vertex count)
// -> computeMeshMass and analyzeMeshTopology.
//
// Invariants (abort = finding): no crash or UB; computeMeshMass Ok => volume > 0 and finite, mass = volume *
// density, inertia exactly symmetric and finite; analyzeMeshTopology's counts add up (kept + degenerate = input
// triangles, welded <= input vertices) and its welded triangles index its welded positions.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "mass/mass.h"
#include "mass/mesh_topology.h"

namespace {

using proxycook::Vec3;
using proxycook::fuzz::failInvariant;

constexpr size_t kMaxVertices = 64;
constexpr size_t kMaxTriangles = 512;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    FuzzedDataProvider in(data, size);
    const uint8_t flags = in.ConsumeIntegral<uint8_t>();
    const size_t vertex_count = 1 + in.ConsumeIntegral<uint8_t>() % kMaxVertices;
    const double density = (flags & 1) ? std::ldexp(1.0, int(in.ConsumeIntegral<uint8_t>() % 41) - 20) : 1000.0;
    const Vec3 offset = (flags & 2) ? Vec3{1e6, -2.5e5, 3e4} : Vec3{};

    std::vector<Vec3> vertices(vertex_count);
    for (Vec3& v : vertices)
        for (int axis = 0; axis < 3; ++axis) {
            if (flags & 4) {  // raw doubles, NaN and Inf included
                const uint64_t bits = in.ConsumeIntegral<uint64_t>();
                std::memcpy(&v[axis], &bits, sizeof(double));
            } else {  // a lattice: exact duplicates and closed surfaces are reachable
                v[axis] = double(in.ConsumeIntegral<int16_t>()) / 64.0 + offset[axis];
            }
        }
    std::vector<uint32_t> triangles;
    while (in.remaining_bytes() > 0 && triangles.size() < 3 * kMaxTriangles)
        triangles.push_back(uint32_t(in.ConsumeIntegral<uint8_t>() % vertex_count));
    triangles.resize(triangles.size() / 3 * 3);

    auto mass = proxycook::computeMeshMass(vertices, triangles, density);
    if (mass) {
        if (!(mass->volume > 0) || !std::isfinite(mass->volume))
            failInvariant("computeMeshMass Ok with volume " + std::to_string(mass->volume));
        if (mass->mass != mass->volume * density) failInvariant("mass is not volume * density");
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) {
                if (!std::isfinite(mass->inertia.rows[r][c])) failInvariant("inertia is not finite");
                if (mass->inertia.rows[r][c] != mass->inertia.rows[c][r]) failInvariant("inertia is not symmetric");
            }
        if (!proxycook::isFinite(mass->center_of_mass)) failInvariant("centre of mass is not finite");
    }
    // Odd index counts are the mass function's error case; the topology analysis needs whole triangles.
    const proxycook::MeshTopology topology = proxycook::analyzeMeshTopology(vertices, triangles);
    if (topology.input_vertices != vertices.size()) failInvariant("input_vertices is not the vertex count");
    if (topology.welded_vertices > vertices.size() || topology.welded_positions.size() != topology.welded_vertices)
        failInvariant("welded vertex count inconsistent");
    if (topology.triangles + topology.degenerate_triangles != triangles.size() / 3)
        failInvariant("kept + degenerate triangles != input triangles");
    if (topology.welded_triangles.size() != 3 * topology.triangles) failInvariant("welded_triangles size wrong");
    for (uint32_t i : topology.welded_triangles)
        if (i >= topology.welded_positions.size()) failInvariant("welded triangle index out of range");
    return 0;
}
