// The one input reader: regular files only (FIFOs and devices refused without blocking), a size cap before parsing,
// symlinks refused on request.
#include "common/input_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace proxycook {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / ("proxycook_input_file_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void writeText(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

TEST(InputFile, ReadsARegularFileWhole) {
    const fs::path dir = freshDir("regular");
    std::string content(200000, 'x');
    content[12345] = '\0';  // binary-safe
    writeText(dir / "a.bin", content);
    Result<std::string> got = readInputFile((dir / "a.bin").string());
    ASSERT_TRUE(got.ok()) << got.error().message();
    EXPECT_EQ(*got, content);
    fs::remove_all(dir);
}

TEST(InputFile, SizeCapIsCheckedBeforeReading) {
    const fs::path dir = freshDir("cap");
    writeText(dir / "a.bin", std::string(101, 'y'));
    Result<std::string> refused = readInputFile((dir / "a.bin").string(), {.max_bytes = 100}, "shown.bin");
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().kind, ErrorKind::InvalidInput);
    EXPECT_EQ(refused.error().code, "file-too-large");
    EXPECT_EQ(refused.error().file, "shown.bin");
    EXPECT_TRUE(readInputFile((dir / "a.bin").string(), {.max_bytes = 101}).ok());
    fs::remove_all(dir);
}

TEST(InputFile, FifoIsRefusedWithoutBlocking) {
    const fs::path dir = freshDir("fifo");
    ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0);
    Result<std::string> refused = readInputFile((dir / "pipe").string());  // would hang forever if it blocked
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().kind, ErrorKind::Io);
    EXPECT_EQ(refused.error().code, "not-regular-file");
    fs::remove_all(dir);
}

TEST(InputFile, DevicesAndDirectoriesAreRefused) {
    Result<std::string> zero = readInputFile("/dev/zero");
    ASSERT_FALSE(zero.ok());
    EXPECT_EQ(zero.error().code, "not-regular-file");
    Result<std::string> folder = readInputFile(fs::temp_directory_path().string());
    ASSERT_FALSE(folder.ok());
    EXPECT_EQ(folder.error().kind, ErrorKind::Io);
    Result<std::string> missing = readInputFile("/nonexistent/proxycook/file.glb");
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().code, "io");
}

TEST(InputFile, SymlinkRefusedOnlyOnRequest) {
    const fs::path dir = freshDir("link");
    writeText(dir / "target.txt", "hello");
    fs::create_symlink(dir / "target.txt", dir / "link.txt");
    Result<std::string> followed = readInputFile((dir / "link.txt").string());
    ASSERT_TRUE(followed.ok());
    EXPECT_EQ(*followed, "hello");
    Result<std::string> refused = readInputFile((dir / "link.txt").string(), {.refuse_symlink = true});
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().code, "symlink");
    fs::remove_all(dir);
}

}  // namespace
}  // namespace proxycook
