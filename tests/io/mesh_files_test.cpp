// The plain-mesh readers (OBJ, OFF, PLY, STL) on bytes: exact coordinates, fanning, skipped statements, and every
// refusal with its kind, code and place.
#include "io/mesh_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace proxycook {
namespace {

// 1.000000000001 as decimal text parses to this double; as float32 it would be exactly 1.
const double kZ = 1.000000000001;

Result<PlainMesh> parse(const std::string& bytes, PlainMeshFormat format) {
    return parsePlainMesh(bytes, format, "mesh");
}

bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

// Expects a refusal of `kind` whose message names `where` and says `what`.
void expectRefused(const std::string& bytes, PlainMeshFormat format, ErrorKind kind, const std::string& where,
                   const std::string& what, const std::string& code = {}) {
    auto mesh = parse(bytes, format);
    ASSERT_FALSE(mesh) << bytes.substr(0, 200);
    const Error& error = mesh.error();
    EXPECT_EQ(error.kind, kind) << error.message();
    EXPECT_EQ(error.file, "mesh");
    EXPECT_TRUE(contains(error.where, where)) << "where '" << error.where << "', expected '" << where << "'";
    EXPECT_TRUE(contains(error.what, what)) << "what '" << error.what << "', expected '" << what << "'";
    if (!code.empty()) {
        EXPECT_EQ(error.code, code) << error.message();
    }
}

// Little/big-endian binary writers for building PLY and STL files.
template <typename T>
void put(std::string& out, T value, bool big_endian = false) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    if (big_endian != (std::endian::native == std::endian::big)) std::reverse(bytes, bytes + sizeof(T));
    out.append(bytes, sizeof(T));
}

const double kTet[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, kZ}};
const int kTetFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

std::string tetPly(const std::string& format, const std::string& type, bool big_endian) {
    std::string out = "ply\nformat " + format + " 1.0\ncomment a tetrahedron\nelement vertex 4\nproperty " + type +
                      " x\nproperty " + type + " y\nproperty " + type +
                      " z\nproperty uchar red\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& v : kTet) {
        for (double c : v) {
            if (type == "double") {
                put(out, c, big_endian);
            } else {
                put(out, static_cast<float>(c), big_endian);
            }
        }
        put(out, uint8_t(200));
    }
    for (const auto& f : kTetFaces) {
        put(out, uint8_t(3));
        for (int i : f)
            put(out, int32_t(i), big_endian);
    }
    return out;
}

TEST(PlainMeshFiles, DecimalTextIsReadAsDouble) {
    const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1.000000000001\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    const std::string off = "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1.000000000001\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    const std::string ply =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1.000000000001\n"
        "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    const std::string stl =
        "solid tet\nfacet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n"
        "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1.000000000001\nendloop\nendfacet\n"
        "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1.000000000001\nvertex 0 1 0\nendloop\nendfacet\n"
        "facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1.000000000001\nendloop\nendfacet\n"
        "endsolid tet\n";
    const std::pair<std::string, PlainMeshFormat> cases[] = {{obj, PlainMeshFormat::Obj},
                                                             {off, PlainMeshFormat::Off},
                                                             {ply, PlainMeshFormat::Ply},
                                                             {stl, PlainMeshFormat::Stl}};
    for (const auto& [bytes, format] : cases) {
        auto mesh = parse(bytes, format);
        ASSERT_TRUE(mesh) << mesh.error().message();
        ASSERT_EQ(mesh->vertices.size(), 4u);
        ASSERT_EQ(mesh->triangles.size(), 12u);
        double top = 0;
        for (const Vec3& v : mesh->vertices)
            top = std::max(top, v.z);
        EXPECT_EQ(top, kZ) << "decimal text must not be rounded to float32 (" << static_cast<int>(format) << ")";
    }
}

TEST(PlainMeshFiles, BinaryPlyKeepsItsStoredPrecisionInBothByteOrders) {
    for (const bool big : {false, true}) {
        const std::string format = big ? "binary_big_endian" : "binary_little_endian";
        auto doubles = parse(tetPly(format, "double", big), PlainMeshFormat::Ply);
        ASSERT_TRUE(doubles) << doubles.error().message();
        ASSERT_EQ(doubles->vertices.size(), 4u);
        EXPECT_EQ(doubles->vertices[3].z, kZ) << format;
        EXPECT_EQ(doubles->triangles, (std::vector<uint32_t>{0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3})) << format;

        auto floats = parse(tetPly(format, "float", big), PlainMeshFormat::Ply);
        ASSERT_TRUE(floats) << floats.error().message();
        EXPECT_EQ(floats->vertices[3].z, static_cast<double>(static_cast<float>(kZ))) << format;
        EXPECT_EQ(floats->vertices[1].x, 1.0);
    }
}

TEST(PlainMeshFiles, BinaryStlWeldsExactlyInOrderOfFirstAppearance) {
    // Two triangles sharing an edge; the shared corners are written once as +0, once as -0 (equal: they weld).
    std::string stl(80, ' ');
    put(stl, uint32_t(2));
    const float tris[2][3][3] = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{1, 0, -0.0f}, {1, 1, 0}, {-0.0f, 1, 0}}};
    for (const auto& tri : tris) {
        for (int k = 0; k < 3; ++k)
            put(stl, 0.0f);  // normal
        for (const auto& corner : tri)
            for (float c : corner)
                put(stl, c);
        put(stl, uint16_t(0));
    }
    auto mesh = parse(stl, PlainMeshFormat::Stl);
    ASSERT_TRUE(mesh) << mesh.error().message();
    EXPECT_TRUE(mesh->vertices_distinct);
    ASSERT_EQ(mesh->vertices.size(), 4u);
    EXPECT_EQ(mesh->triangles, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));
    EXPECT_EQ(mesh->vertices[3].x, 1.0);
    EXPECT_EQ(mesh->vertices[3].y, 1.0);

    // A NaN corner is refused, naming the triangle.
    std::string bad = stl;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&bad[84 + 50 + 12 + 12 * 2 + 4], &nan, 4);
    expectRefused(bad, PlainMeshFormat::Stl, ErrorKind::InvalidInput, "triangle 1", "NaN or infinite", "non-finite");
    // A count that does not match the size.
    std::string short_file = stl.substr(0, stl.size() - 1);
    expectRefused(short_file, PlainMeshFormat::Stl, ErrorKind::InvalidInput, "header",
                  "declares 2 triangles, which take 184 bytes, but the file has 183", "count");
    std::string huge = stl;
    const uint32_t count = 4000000000u;
    std::memcpy(&huge[80], &count, 4);
    expectRefused(huge, PlainMeshFormat::Stl, ErrorKind::InvalidInput, "header", "declares 4000000000 triangles",
                  "count");
}

// The binary STL reader's weld (a memo of recent corners in front of the hash welder) against a plain reference:
// distinct values numbered in order of first appearance, -0 equal to +0. A grid surface large enough for the memo to
// evict and collide, in file order, shuffled, and with some zeros written as -0.
TEST(PlainMeshFiles, BinaryStlWeldEqualsAReferenceWeldInAnyTriangleOrder) {
    const int nu = 150, nv = 90;  // 27,000 triangles, 13,500 grid corners: more than the memo's 16,384 slots hold
    auto grid = [&](int i, int j) {
        // Some coordinates are exactly zero (i or j == 0), so -0 and +0 both occur below.
        return std::array<float, 3>{static_cast<float>(i % nu) * 0.37f, static_cast<float>(j % nv) * 0.11f,
                                    static_cast<float>((i * 7 + j * 3) % 5) * 0.5f};
    };
    std::vector<std::array<std::array<float, 3>, 3>> tris;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            tris.push_back({grid(i, j), grid(i + 1, j), grid(i + 1, j + 1)});
            tris.push_back({grid(i, j), grid(i + 1, j + 1), grid(i, j + 1)});
        }
    std::mt19937 random(12345);
    for (int variant = 0; variant < 3; ++variant) {
        std::vector<std::array<std::array<float, 3>, 3>> order = tris;
        if (variant >= 1) std::shuffle(order.begin(), order.end(), random);
        if (variant == 2) {
            // Every third zero coordinate written as -0: it welds with +0, keeping the first one's sign.
            int k = 0;
            for (auto& tri : order)
                for (auto& corner : tri)
                    for (float& c : corner)
                        if (c == 0 && ++k % 3 == 0) c = -0.0f;
        }
        std::string stl(80, ' ');
        put(stl, static_cast<uint32_t>(order.size()));
        for (const auto& tri : order) {
            for (int k = 0; k < 3; ++k)
                put(stl, 0.0f);
            for (const auto& corner : tri)
                for (float c : corner)
                    put(stl, c);
            put(stl, uint16_t(0));
        }
        // Reference: a std::map from the (zero-normalised) values to the first number given.
        std::map<std::array<double, 3>, uint32_t> numbers;
        std::vector<Vec3> want_vertices;
        std::vector<uint32_t> want_triangles;
        for (const auto& tri : order)
            for (const auto& corner : tri) {
                const std::array<double, 3> key{corner[0] + 0.0, corner[1] + 0.0, corner[2] + 0.0};
                auto [it, added] = numbers.emplace(key, static_cast<uint32_t>(want_vertices.size()));
                if (added) want_vertices.push_back({corner[0], corner[1], corner[2]});
                want_triangles.push_back(it->second);
            }
        auto mesh = parse(stl, PlainMeshFormat::Stl);
        ASSERT_TRUE(mesh) << mesh.error().message();
        EXPECT_EQ(mesh->triangles, want_triangles) << "variant " << variant;
        ASSERT_EQ(mesh->vertices.size(), want_vertices.size()) << "variant " << variant;
        for (size_t v = 0; v < want_vertices.size(); ++v) {
            // Bit for bit, so the sign of a zero (the first appearance's) is checked too.
            for (int a = 0; a < 3; ++a)
                ASSERT_EQ(std::bit_cast<uint64_t>(mesh->vertices[v][a]), std::bit_cast<uint64_t>(want_vertices[v][a]))
                    << "variant " << variant << " vertex " << v;
        }
    }
}

TEST(PlainMeshFiles, ObjSyntaxTheReaderAccepts) {
    const std::string obj =
        "# comment\nmtllib ../../../../etc/passwd\no thing\nv 0 0 0 1\nv 1 0 0 0.5 0.5 0.5\nv +1 1 0\n"
        "v 0 1 0 # trailing comment\nv 0.5 0.5 \\\n  1\nvt 0 0\nvn 0 0 1\nusemtl red\ns off\ng a b\n"
        "f 1/1/1 2//1 3/1 4\nf -5 -4 -1\nl 1 2\np 3\nf 1 2\n";
    auto mesh = parse(obj, PlainMeshFormat::Obj);
    ASSERT_TRUE(mesh) << mesh.error().message();
    ASSERT_EQ(mesh->vertices.size(), 5u);
    EXPECT_EQ(mesh->vertices[4].z, 1.0) << "a line continued with a backslash";
    // The quad fans from its first corner; -5 -4 -1 are vertices 1, 2, 5 (counted back from the 5th).
    EXPECT_EQ(mesh->triangles, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 1, 4}));
    ASSERT_EQ(mesh->warnings.size(), 1u);
    EXPECT_EQ(mesh->warnings[0].code, "faces-skipped");
    EXPECT_TRUE(contains(mesh->warnings[0].message, "line 19")) << mesh->warnings[0].message;
}

TEST(PlainMeshFiles, ObjRefusals) {
    const auto obj = PlainMeshFormat::Obj;
    const ErrorKind bad = ErrorKind::InvalidInput;
    expectRefused("v 0 0 0\nv nan 0 0\n", obj, bad, "line 2", "vertex 2: 'nan' is not a finite number", "non-finite");
    expectRefused("v 0 0 0\nv 0 inf 0\n", obj, bad, "line 2", "'inf' is not a finite number", "non-finite");
    expectRefused("v 0 0 0\n\nv 0 0 1e999\n", obj, bad, "line 3", "'1e999' is out of the range of a double");
    expectRefused("v 0 0 zero\n", obj, bad, "line 1", "'zero' is not a number");
    expectRefused("v 0 0 1.5x\n", obj, bad, "line 1", "'1.5x' is not a number");
    expectRefused("v 0 0\n", obj, bad, "line 1", "vertex 1 has 2 numbers");
    expectRefused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", obj, bad, "line 4", "face index 0", "bad-index");
    expectRefused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\nf 1 2 4\n", obj, bad, "line 5",
                  "face index 9 refers past the last vertex (the file has 3 vertices)", "bad-index");
    expectRefused("v 0 0 0\nf -1 -2 -3\nv 1 0 0\nv 0 1 0\n", obj, bad, "line 2",
                  "relative face index -2 reaches before the first vertex (1 vertices defined before it)", "bad-index");
    expectRefused("v 0 0 0\nf 1 x 1\n", obj, bad, "line 2", "face corner 'x' is not a vertex index", "bad-index");
    expectRefused("v 0 0 0\nf 1 -9223372036854775808 1\n", obj, bad, "line 2", "reaches before the first vertex");
    expectRefused("v 0 0 0\nf 1 99999999999999999999 1\n", obj, bad, "line 2", "is not a vertex index");
    // A byte order mark does not hide the first vertex.
    auto bom = parse("\xEF\xBB\xBFv 1 2 3\nv 0 0 0\nv 0 1 0\nf 1 2 3\n", obj);
    ASSERT_TRUE(bom) << bom.error().message();
    ASSERT_EQ(bom->vertices.size(), 3u);
    EXPECT_EQ(bom->vertices[0].z, 3.0);
    // Tiny numbers are not errors: they round to the nearest double.
    auto tiny = parse("v 1e-400 0 0\n", obj);
    ASSERT_TRUE(tiny) << tiny.error().message();
    EXPECT_EQ(tiny->vertices[0].x, 0.0);
    // A control byte in a token is escaped in the message.
    auto escaped = parse("v 0 0 \x1b[31m\n", obj);
    ASSERT_FALSE(escaped);
    EXPECT_TRUE(contains(escaped.error().what, "'\\x1b[31m'")) << escaped.error().what;
}

TEST(PlainMeshFiles, OffVariantsAndRefusals) {
    // Counts on the keyword line, comments, colours after vertices and faces, a quad fanned.
    auto coff = parse(
        "COFF 4 1 0 # counts here\n0 0 0 255 0 0 255\n# a comment line\n1 0 0 0 0 0 1\n"
        "1 1 0 1 1 1 1\n0 1 0 1 1 1 1\n4 0 1 2 3 0.5 0.5 0.5\n",
        PlainMeshFormat::Off);
    ASSERT_TRUE(coff) << coff.error().message();
    EXPECT_EQ(coff->vertices.size(), 4u);
    EXPECT_EQ(coff->triangles, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    auto headerless = parse("3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", PlainMeshFormat::Off);
    ASSERT_TRUE(headerless) << headerless.error().message();
    EXPECT_EQ(headerless->triangles.size(), 3u);

    const auto off = PlainMeshFormat::Off;
    const ErrorKind bad = ErrorKind::InvalidInput;
    expectRefused("OFF\n4000000000 1 0\n0 0 0\n", off, bad, "line 2",
                  "declares 4000000000 vertices and 1 faces, more than the remaining", "count");
    expectRefused("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n2000000000 0 1 2\n", off, bad, "line 7 face 0",
                  "declares 2000000000 vertices but its line lists 3", "count");
    expectRefused("OFF\n-4 1 0\n", off, bad, "line 2", "count '-4' is negative", "count");
    expectRefused("OFF\n4 -1 0\n", off, bad, "line 2", "count '-1' is negative", "count");
    expectRefused("OFF\n99999999999999999999999 1 0\n", off, bad, "line 2", "is too large", "count");
    expectRefused("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", off, bad, "face 0", "vertex count '-3' is negative");
    expectRefused("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", off, bad, "line 4 vertex 1", "not a finite number");
    expectRefused("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", off, bad, "face 0", "vertex index 3 is out of range");
    expectRefused("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", off, bad, "face 0", "vertex index -1 is out of range");
    expectRefused("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0 \n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n3 0 1 2\n", off, bad, "face 1",
                  "the file ends after 1 of 2 faces", "truncated");
    // Binary OFF: big-endian counts, float32 coordinates (a colour per vertex with COFF), faces with colours.
    std::string binary = "COFF BINARY\n";
    for (int32_t c : {4, 2, 0})
        put(binary, c, true);
    for (const auto& v : kTet) {
        for (double c : v)
            put(binary, float(c), true);
        for (int k = 0; k < 4; ++k)
            put(binary, 0.5f, true);
    }
    for (const auto& f : {std::vector<int32_t>{0, 2, 1}, std::vector<int32_t>{0, 1, 3, 2}}) {
        put(binary, int32_t(f.size()), true);
        for (int32_t i : f)
            put(binary, i, true);
        put(binary, int32_t(3), true);
        for (int k = 0; k < 3; ++k)
            put(binary, 1.0f, true);
    }
    auto binary_mesh = parse(binary, off);
    ASSERT_TRUE(binary_mesh) << binary_mesh.error().message();
    ASSERT_EQ(binary_mesh->vertices.size(), 4u);
    EXPECT_EQ(binary_mesh->vertices[3].z, double(float(kZ)));
    EXPECT_EQ(binary_mesh->triangles, (std::vector<uint32_t>{0, 2, 1, 0, 1, 3, 0, 3, 2}));
    expectRefused("OFF BINARY\n", off, bad, "header", "ends inside the binary counts", "truncated");
    std::string huge = "OFF BINARY\n";
    for (int32_t c : {2000000000, 1, 0})
        put(huge, c, true);
    expectRefused(huge, off, bad, "header", "declares 2000000000 vertices and 1 faces", "count");
    std::string bad_index = binary;
    const size_t last_face_index = binary.size() - 4 * 3 - 4 - 4;  // the face's 4th index, before its colour
    std::string index_bytes;
    put(index_bytes, int32_t(7), true);
    bad_index.replace(last_face_index, 4, index_bytes);
    expectRefused(bad_index, off, bad, "face 1", "vertex index 7 is out of range", "bad-index");
    expectRefused("4OFF\n", off, ErrorKind::Unsupported, "line 1", "4D", "unsupported");
    expectRefused("", off, bad, "", "empty", "truncated");
}

TEST(PlainMeshFiles, PlySkipsWhatIsNotGeometryAndRefusesBadCounts) {
    // An extra element before the vertices, a list in the vertex element, double coordinates, a uint index list.
    std::string ply =
        "ply\r\nformat binary_little_endian 1.0\r\nobj_info made by hand\r\nelement camera 1\r\nproperty float f\r\n"
        "element vertex 3\r\nproperty list uchar float extra\r\nproperty double z\r\nproperty double y\r\n"
        "property double x\r\nelement face 1\r\nproperty uchar flags\r\nproperty list ushort uint vertex_index\r\n"
        "element empty 1000000000000\r\nend_header\r\n";
    put(ply, 1.5f);
    for (int i = 0; i < 3; ++i) {
        put(ply, uint8_t(2));
        put(ply, 7.0f);
        put(ply, 8.0f);
        put(ply, 0.25 * i);  // z
        put(ply, 0.5 * i);   // y
        put(ply, 1.0 * i);   // x
    }
    put(ply, uint8_t(1));
    put(ply, uint16_t(3));
    for (uint32_t i : {2u, 1u, 0u})
        put(ply, i);
    auto mesh = parse(ply, PlainMeshFormat::Ply);
    ASSERT_TRUE(mesh) << mesh.error().message();
    ASSERT_EQ(mesh->vertices.size(), 3u);
    EXPECT_EQ(mesh->vertices[2].x, 2.0);
    EXPECT_EQ(mesh->vertices[2].y, 1.0);
    EXPECT_EQ(mesh->vertices[2].z, 0.5);
    EXPECT_EQ(mesh->triangles, (std::vector<uint32_t>{2, 1, 0}));

    const auto f = PlainMeshFormat::Ply;
    const ErrorKind bad = ErrorKind::InvalidInput;
    const std::string head = "ply\nformat ascii 1.0\nelement vertex ";
    const std::string props = "\nproperty float x\nproperty float y\nproperty float z\n";
    expectRefused(head + "5000000000" + props + "end_header\n0 0 0\n", f, bad, "header", "declares 5000000000 vertices",
                  "count");
    expectRefused(head + "4000000000" + props + "end_header\n0 0 0\n", f, bad, "header",
                  "element 'vertex' declares 4000000000 entries", "count");
    expectRefused(head + "1000000" + props + "end_header\n0 0 0\n", f, bad, "header",
                  "element 'vertex' declares 1000000 entries, more than the 6 bytes after the header can hold",
                  "count");
    expectRefused(head + "-3" + props + "end_header\n", f, bad, "header line 3", "count '-3' is negative", "count");
    expectRefused(head + "3" + props +
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                      "200 0 1 2\n",
                  f, bad, "line 13 face 0", "list 'vertex_indices' declares 200 items", "count");
    expectRefused(head + "3" + props +
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                      "3 0 1 3\n",
                  f, bad, "line 13 face 0", "vertex index 3 is out of range", "bad-index");
    expectRefused(head + "3" + props +
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                      "3 0 -1 2\n",
                  f, bad, "line 13 face 0", "vertex index -1 is out of range", "bad-index");
    expectRefused(head + "2" + props + "end_header\n0 0 0\n1 nan 0\n", f, bad, "line 9 vertex 1",
                  "'nan' is not a finite number", "non-finite");
    expectRefused(head + "2" + props + "end_header\n0 0 0\n1 0         \n", f, bad, "vertex 1", "the data ends inside",
                  "truncated");
    expectRefused(head + "2" + props + "\n", f, bad, "header", "no end_header", "truncated");
    expectRefused("ply\nformat ascii 2.0\n", f, ErrorKind::Unsupported, "header line 2", "PLY version", "unsupported");
    expectRefused(head + "1\nproperty int128 x\nend_header\n", f, ErrorKind::Unsupported, "header line 4",
                  "property type 'int128'", "unsupported");
    expectRefused("plx\n", f, bad, "line 1", "not a PLY file");
    // A binary face list whose declared size exceeds the bytes left.
    std::string binary =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uint uint vertex_indices\nend_header\n";
    for (int i = 0; i < 9; ++i)
        put(binary, 0.0f);
    put(binary, uint32_t(2000000000));
    put(binary, uint32_t(0));
    expectRefused(binary, f, bad, "face 0", "declares 2000000000 items", "count");
    // NaN in a binary double coordinate.
    std::string nan_ply = tetPly("binary_little_endian", "double", false);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::memcpy(&nan_ply[nan_ply.find("end_header\n") + 11 + 25 + 8], &nan, 8);
    expectRefused(nan_ply, f, bad, "vertex 1", "coordinate y is NaN or infinite", "non-finite");
}

TEST(PlainMeshFiles, AsciiStlRefusals) {
    const auto f = PlainMeshFormat::Stl;
    const ErrorKind bad = ErrorKind::InvalidInput;
    const std::string facet = "facet normal nan nan nan\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n";
    // A NaN normal is not geometry (exporters write them for degenerate facets); a missing endsolid is tolerated.
    auto ok = parse("solid a\n" + facet + "endloop\nendfacet\n", f);
    ASSERT_TRUE(ok) << ok.error().message();
    EXPECT_EQ(ok->triangles.size(), 3u);
    auto bom = parse("\xEF\xBB\xBFsolid a\n" + facet + "endloop\nendfacet\nendsolid a\n", f);
    ASSERT_TRUE(bom) << bom.error().message();
    EXPECT_EQ(bom->vertices.size(), 3u);
    expectRefused("solid a\n" + facet + "vertex 1 1 1\nendloop\nendfacet\nendsolid\n", f, bad, "line 7",
                  "facet 0 has more than 3 vertices");
    expectRefused("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n", f, bad,
                  "line 7", "facet 0 has 2 vertices");
    expectRefused("solid a\n" + facet + "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 1e999 0\n", f, bad,
                  "line 11", "facet 1: '1e999' is out of the range of a double");
    expectRefused("solid a\n" + facet, f, bad, "line 6", "ends inside a facet", "truncated");
    expectRefused("solid a\nbogus\n", f, bad, "line 2", "unknown STL keyword 'bogus'");
    expectRefused("hello", f, bad, "header", "neither a binary STL", "truncated");
}

}  // namespace
}  // namespace proxycook
