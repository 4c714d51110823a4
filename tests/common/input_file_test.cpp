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

TEST(InputFile, MapInputFileGivesReadInputFilesBytesMappingOnlyLargeFiles) {
    const fs::path dir = freshDir("map");
    std::string small(1000, 's');
    small[10] = '\0';
    writeText(dir / "small.bin", small);
    std::string large(static_cast<size_t>(kMapInputFileBytes) + 12345, 'L');
    for (size_t i = 0; i < large.size(); i += 4093)
        large[i] = static_cast<char>(i * 7);  // not one repeated byte: a wrong offset would show
    writeText(dir / "large.bin", large);
    writeText(dir / "empty.bin", "");

    Result<InputFileBytes> got_small = mapInputFile((dir / "small.bin").string());
    ASSERT_TRUE(got_small.ok()) << got_small.error().message();
    EXPECT_FALSE(got_small->mapped());
    EXPECT_EQ(got_small->view(), small);
    Result<InputFileBytes> got_empty = mapInputFile((dir / "empty.bin").string());
    ASSERT_TRUE(got_empty.ok());
    EXPECT_TRUE(got_empty->view().empty());
    Result<InputFileBytes> got_large = mapInputFile((dir / "large.bin").string());
    ASSERT_TRUE(got_large.ok()) << got_large.error().message();
    EXPECT_TRUE(got_large->mapped());
    EXPECT_TRUE(got_large->view() == large);
    // Moving keeps the bytes valid (the mapping moves, it is not unmapped twice).
    InputFileBytes moved = std::move(*got_large);
    EXPECT_TRUE(moved.mapped());
    EXPECT_TRUE(moved.view() == large);

    // The same checks and errors as readInputFile: the cap (before mapping), FIFOs, directories, devices, symlinks.
    Result<InputFileBytes> capped =
        mapInputFile((dir / "large.bin").string(), {.max_bytes = large.size() - 1}, "shown.bin");
    ASSERT_FALSE(capped.ok());
    EXPECT_EQ(capped.error().code, "file-too-large");
    EXPECT_EQ(capped.error().file, "shown.bin");
    ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0);
    Result<InputFileBytes> fifo = mapInputFile((dir / "pipe").string());
    ASSERT_FALSE(fifo.ok());
    EXPECT_EQ(fifo.error().code, "not-regular-file");
    Result<InputFileBytes> zero = mapInputFile("/dev/zero");
    ASSERT_FALSE(zero.ok());
    EXPECT_EQ(zero.error().code, "not-regular-file");
    Result<InputFileBytes> folder = mapInputFile(dir.string());
    ASSERT_FALSE(folder.ok());
    EXPECT_EQ(folder.error().kind, ErrorKind::Io);
    fs::create_symlink(dir / "large.bin", dir / "link.bin");
    Result<InputFileBytes> link = mapInputFile((dir / "link.bin").string(), {.refuse_symlink = true});
    ASSERT_FALSE(link.ok());
    EXPECT_EQ(link.error().code, "symlink");
    fs::remove_all(dir);
}

}  // namespace
}  // namespace proxycook
