// The one glTF container module: URI rules, GLB framing, base64, and the confined reader.
#include "io/gltf_container.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "support/test_env.h"

namespace proxycook::gltf_container {
namespace {

namespace fs = std::filesystem;

std::string pathOf(const std::string& uri) {
    std::string path, why;
    return relativeUriToPath(uri, path, why) ? path : "REFUSED: " + why;
}

TEST(GltfContainer, UriRulesAreOneSetForEveryReader) {
    EXPECT_EQ(pathOf("a.bin"), "a.bin");
    EXPECT_EQ(pathOf("sub/a%20b.bin"), "sub/a b.bin");
    EXPECT_EQ(pathOf("a+b.bin"), "a+b.bin");  // '+' is not a space
    EXPECT_EQ(pathOf("%3F%23.bin"), "?#.bin");
    for (const std::string bad : {"pw?x", "pw#x", "/etc/passwd", "%2Fetc/passwd", "file:///etc/passwd", "https://x/a",
                                  "a%zz.bin", "a%2", "a%00b", ""})
        EXPECT_EQ(pathOf(bad).rfind("REFUSED", 0), 0u) << bad;
    EXPECT_FALSE(isRelativeUri("data:application/octet-stream;base64,AAAA"));
    std::string bytes, why;
    EXPECT_TRUE(decodeDataUri("data:application/octet-stream;base64,AAECAw==", bytes));
    EXPECT_EQ(bytes, std::string("\x00\x01\x02\x03", 4));
    EXPECT_FALSE(decodeDataUri("data:text/plain,abc", bytes, &why));
    EXPECT_NE(why.find("base64"), std::string::npos);
    EXPECT_FALSE(decodeDataUri("data:;base64,AA!A", bytes, &why));
}

TEST(GltfContainer, GlbSplitIsStrictAndJoinRoundTrips) {
    const std::string glb = joinGlb("{\"asset\":{\"version\":\"2.0\"}}", std::string("\x01\x02\x03", 3));
    auto parts = splitGlb(glb, "x.glb");
    ASSERT_TRUE(parts.ok()) << parts.error().message();
    EXPECT_TRUE(parts->glb);
    ASSERT_TRUE(parts->bin);
    EXPECT_EQ(parts->bin->substr(0, 3), "\x01\x02\x03");
    // Stray bytes after the last chunk (the writer once ignored 1-7 of them): refused, with the header length.
    std::string stray = glb + std::string(4, '\0');
    const uint32_t length = uint32_t(stray.size());
    std::memcpy(stray.data() + 8, &length, 4);
    auto bad = splitGlb(stray, "x.glb");
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error().kind, ErrorKind::InvalidInput);
    // Another container version: Unsupported (exit 5), for every reader.
    std::string v1 = glb;
    v1[4] = 1;
    auto version = splitGltfContainer(v1, "x.glb");
    ASSERT_FALSE(version.ok());
    EXPECT_EQ(version.error().kind, ErrorKind::Unsupported);
}

TEST(GltfContainer, ConfinedReaderChecksTheFileItOpened) {
    const fs::path dir = test::makeTempDir("container-confined");
    const fs::path outside = test::makeTempDir("container-outside");
    test::writeFile(dir / "in.bin", "inside");
    test::writeFile(outside / "secret.bin", "secret");
    fs::create_symlink(outside / "secret.bin", dir / "link.bin");
    fs::create_directory(dir / "sub");
    const auto roots = allowedRoots((dir / "model.gltf").string(), {});
    auto ok = readConfined("in.bin", dir, roots, "model.gltf", "buffer 0");
    ASSERT_TRUE(ok.ok()) << ok.error().message();
    EXPECT_EQ(ok->bytes, "inside");
    auto link = readConfined("link.bin", dir, roots, "model.gltf", "buffer 0");
    ASSERT_FALSE(link.ok());
    EXPECT_EQ(link.error().code, "unsafe-uri");
    auto up = readConfined("sub/../../" + outside.filename().string() + "/secret.bin", dir, roots, "m", "b");
    EXPECT_FALSE(up.ok());
    ASSERT_EQ(::mkfifo((dir / "fifo.bin").c_str(), 0600), 0);
    auto fifo = readConfined("fifo.bin", dir, roots, "m", "b");  // must return, not block
    ASSERT_FALSE(fifo.ok());
    EXPECT_EQ(fifo.error().code, "not-regular-file");
    auto capped = readConfined("in.bin", dir, roots, "m", "b", 3);
    ASSERT_FALSE(capped.ok());
    EXPECT_EQ(capped.error().code, "file-too-large");
}

TEST(GltfContainer, HeaderCheckRefusesBeforeReading) {
    const fs::path dir = test::makeTempDir("container-header");
    test::writeFile(dir / "a.glb", std::string("glTF\x02\0\0\0", 8) + std::string("\xff\xff\xff\x7f", 4));
    const Status glb = checkGltfHeader((dir / "a.glb").string(), "a.glb");
    ASSERT_FALSE(glb.ok());
    EXPECT_NE(glb.error().what.find("truncated"), std::string::npos);
    test::writeFile(dir / "b.gltf", "\xEF\xBB\xBF  {\"asset\":{}}");
    EXPECT_TRUE(checkGltfHeader((dir / "b.gltf").string(), "b.gltf").ok());
    EXPECT_FALSE(checkGltfHeader("/dev/zero", "/dev/zero").ok());
}

}  // namespace
}  // namespace proxycook::gltf_container
