// Draco encoding of hull meshes: every point decodes within the quantisation bound (exactly for lossless), the
// triangles survive as the same vertex triples, and bad inputs fail with Usage.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "io/draco_encode.h"
#include "io/gltf_precheck.h"

namespace proxycook {
namespace {

struct Mesh {
    std::vector<float> positions;
    std::vector<uint32_t> indices;
};

// A closed convex mesh: the octahedron subdivided `levels` times and pushed onto an ellipsoid, offset from the
// origin, so the coordinates are not grid-friendly.
Mesh ellipsoid(int levels) {
    std::vector<std::array<double, 3>> v = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    std::vector<std::array<uint32_t, 3>> t = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                              {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    for (int l = 0; l < levels; ++l) {
        std::vector<std::array<uint32_t, 3>> next;
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto middle = [&](uint32_t a, uint32_t b) {
            auto key = std::minmax(a, b);
            auto it = mid.find({key.first, key.second});
            if (it != mid.end()) return it->second;
            std::array<double, 3> m;
            double len = 0;
            for (int k = 0; k < 3; ++k)
                len += (m[k] = v[a][k] + v[b][k]) * m[k];
            for (int k = 0; k < 3; ++k)
                m[k] /= std::sqrt(len);
            v.push_back(m);
            return mid[{key.first, key.second}] = uint32_t(v.size() - 1);
        };
        for (auto [a, b, c] : t) {
            uint32_t ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
            next.insert(next.end(), {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}});
        }
        t = next;
    }
    Mesh m;
    for (auto& p : v)
        m.positions.insert(m.positions.end(),
                           {float(0.3 * p[0] + 0.1), float(0.12 * p[1] - 0.7), float(0.05 * p[2] + 0.013)});
    for (auto& tri : t)
        m.indices.insert(m.indices.end(), tri.begin(), tri.end());
    return m;
}

// Maps each decoded point to its nearest original; checks the distance bound and that the triangles are the same
// vertex triples (up to rotation).
void expectSameMesh(const Mesh& in, const DracoTriangleMesh& out, double bound) {
    const size_t n = in.positions.size() / 3;
    ASSERT_EQ(out.positions.size() % 3, 0u);
    std::vector<uint32_t> original(out.positions.size() / 3);
    double worst = 0;
    for (size_t d = 0; d < original.size(); ++d) {
        double best = HUGE_VAL;
        for (size_t i = 0; i < n; ++i) {
            double dist = 0;
            for (int k = 0; k < 3; ++k)
                dist = std::max(dist, std::fabs(double(out.positions[3 * d + k]) - in.positions[3 * i + k]));
            if (dist < best) best = dist, original[d] = uint32_t(i);
        }
        worst = std::max(worst, best);
    }
    EXPECT_LE(worst, bound);
    auto canonical = [](std::array<uint32_t, 3> t) {
        std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
        return t;
    };
    std::multiset<std::array<uint32_t, 3>> want, got;
    for (size_t i = 0; i < in.indices.size(); i += 3)
        want.insert(canonical({in.indices[i], in.indices[i + 1], in.indices[i + 2]}));
    for (size_t i = 0; i < out.indices.size(); i += 3)
        got.insert(canonical({original[out.indices[i]], original[out.indices[i + 1]], original[out.indices[i + 2]]}));
    EXPECT_EQ(got, want);
    for (int k = 0; k < 3; ++k) {
        float lo = HUGE_VALF, hi = -HUGE_VALF;
        for (size_t d = 0; d < original.size(); ++d)
            lo = std::min(lo, out.positions[3 * d + k]), hi = std::max(hi, out.positions[3 * d + k]);
        EXPECT_EQ(out.min[k], lo);
        EXPECT_EQ(out.max[k], hi);
    }
}

TEST(DracoEncode, LosslessIsExact) {
    const Mesh m = ellipsoid(2);
    auto r = encodeDracoTriangles(m.positions, m.indices, 0);
    ASSERT_TRUE(r.ok()) << r.error().message();
    expectSameMesh(m, *r, 0.0);
    auto again = decodeDracoTriangles(r->bytes, r->position_attribute_id);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again->positions, r->positions);
    EXPECT_EQ(again->indices, r->indices);
}

TEST(DracoEncode, QuantisedWithinBound) {
    const Mesh m = ellipsoid(3);
    const double extent = 0.6;  // largest extent (x)
    for (int bits : {11, 16, 20, 24}) {
        auto r = encodeDracoTriangles(m.positions, m.indices, bits);
        ASSERT_TRUE(r.ok()) << r.error().message();
        // Draco's step is extent / (2^bits - 1); rounding to the grid is within half a step, plus float rounding.
        const double bound = extent / (std::ldexp(1.0, bits) - 1) * 0.5 + 1e-7;
        expectSameMesh(m, *r, bound);
        RecordProperty("bytes_" + std::to_string(bits), std::to_string(r->bytes.size()));
    }
    auto lossless = encodeDracoTriangles(m.positions, m.indices, 0);
    ASSERT_TRUE(lossless.ok());
    RecordProperty("bytes_lossless", std::to_string(lossless->bytes.size()));
    RecordProperty("bytes_raw", std::to_string(m.positions.size() * 4 + m.indices.size() * 2));
}

TEST(DracoEncode, Errors) {
    const Mesh m = ellipsoid(0);
    EXPECT_EQ(encodeDracoTriangles(m.positions, m.indices, 31).error().kind, ErrorKind::Usage);
    std::vector<uint32_t> bad = m.indices;
    bad[0] = 99;
    EXPECT_EQ(encodeDracoTriangles(m.positions, bad, 16).error().kind, ErrorKind::Usage);
    EXPECT_EQ(decodeDracoTriangles("not draco", 0).error().kind, ErrorKind::InvalidInput);
    auto r = encodeDracoTriangles(m.positions, m.indices, 16);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(decodeDracoTriangles(r->bytes, 77).error().kind, ErrorKind::InvalidInput);
    // A header that declares 2^29 faces is refused from the header (Draco would reserve gigabytes first).
    std::string huge = "DRACO" + std::string("\x02\x02\x01\x01\x00\x00\x00", 7);
    for (uint64_t v : {uint64_t(1) << 16, uint64_t(1) << 29, uint64_t(0), uint64_t(1) << 29, uint64_t(0)}) {
        if (v == 0) {
            huge.push_back('\0');
            continue;
        }
        for (; v >= 0x80; v >>= 7)
            huge.push_back(char(0x80 | (v & 0x7f)));
        huge.push_back(char(v));
    }
    auto refused = decodeDracoTriangles(huge, 0);
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().code, "decode-limit");
}

// The connectivity header read without decoding gives the counts the stream decodes to, in every layout Draco 1.5
// reads, and a stream cut anywhere inside the header is refused (never read past its end).
TEST(DracoDeclaredSize, MatchesTheDecodedMesh) {
    const Mesh m = ellipsoid(3);
    auto r = encodeDracoTriangles(m.positions, m.indices, 14);
    ASSERT_TRUE(r.ok()) << r.error().message();
    DracoDeclaredSize size;
    std::string why;
    ASSERT_TRUE(readDracoDeclaredSize(r->bytes, size, why)) << why;
    EXPECT_EQ(size.faces, r->indices.size() / 3);
    // Edgebreaker declares its encoded vertices plus one per split symbol (a few for a sphere's traversal).
    EXPECT_GE(size.points, r->positions.size() / 3);
    EXPECT_LE(size.points, r->positions.size() / 3 + 4);
    EXPECT_EQ(size.attribute_data, 0u);
    EXPECT_EQ(size.estimatedBytes(), size.faces * 32 + size.points * 12);
    // Every prefix shorter than the connectivity header (11 header bytes, the traversal byte, four varints and the
    // attribute byte) is refused; the first long enough one reads the same counts.
    size_t first = 0;
    DracoDeclaredSize prefix;
    while (first <= r->bytes.size() && !readDracoDeclaredSize(std::string_view(r->bytes).substr(0, first), prefix, why))
        ++first;
    EXPECT_GE(first, 17u);
    EXPECT_LE(first, 12u + 4 * 5 + 1);
    EXPECT_EQ(prefix.faces, size.faces);
    EXPECT_EQ(prefix.points, size.points);
}

TEST(DracoDeclaredSize, SequentialAndOldLayouts) {
    auto header = [](char major, char minor, char method) {
        return std::string("DRACO") + major + minor + '\x01' + method + std::string("\x00\x00", 2);
    };
    DracoDeclaredSize size;
    std::string why;
    // 2.2 sequential: varint faces (300 = 0xac 0x02), varint points (5).
    ASSERT_TRUE(readDracoDeclaredSize(header(2, 2, 0) + "\xac\x02\x05", size, why)) << why;
    EXPECT_EQ(size.faces, 300u);
    EXPECT_EQ(size.points, 5u);
    // 2.1 sequential: fixed little-endian u32 counts.
    ASSERT_TRUE(readDracoDeclaredSize(header(2, 1, 0) + std::string("\x00\x00\x01\x00\x07\x00\x00\x00", 8), size, why))
        << why;
    EXPECT_EQ(size.faces, 65536u);
    EXPECT_EQ(size.points, 7u);
    // 1.2 edgebreaker: traversal byte, then fixed u32 new vertices, vertices, faces, attribute byte, symbols, splits.
    std::string old = header(1, 2, 1) + '\x00';
    for (uint32_t v : {0u, 10u, 16u})
        old += std::string(reinterpret_cast<const char*>(&v), 4);
    old += '\x02';
    for (uint32_t v : {16u, 1u})
        old += std::string(reinterpret_cast<const char*>(&v), 4);
    ASSERT_TRUE(readDracoDeclaredSize(old, size, why)) << why;
    EXPECT_EQ(size.faces, 16u);
    EXPECT_EQ(size.points, 11u);
    EXPECT_EQ(size.attribute_data, 2u);
    // Refused: not Draco, a point cloud, a bitstream newer than 2.2, an unknown method.
    EXPECT_FALSE(readDracoDeclaredSize("DRACU\x02\x02\x01\x01\x00\x00", size, why));
    std::string cloud = header(2, 2, 0);
    cloud[7] = '\0';
    EXPECT_FALSE(readDracoDeclaredSize(cloud + "\x01\x01", size, why));
    EXPECT_FALSE(readDracoDeclaredSize(header(2, 3, 0) + "\x01\x01", size, why));
    EXPECT_FALSE(readDracoDeclaredSize(header(2, 2, 7) + "\x01\x01", size, why));
}

}  // namespace
}  // namespace proxycook
