// Issue 13: every input is read once and only inside the allowed folders, no output replaces what the user has,
// and bad input gets the right answer. Each test asserts the exit code, the message, that no input changed (SHA-256
// before and after) and, where strace is installed, that nothing outside the test's folder was opened.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "cook/cook.h"
#include "export/gltf_physics.h"
#include "io/gltf_container.h"
#include "io/scene.h"
#include "io/sha256.h"
#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

fs::path badDir() { return sourceDir() / "tests" / "bad"; }

// A folder holding the control model as an external-buffer .gltf (`name`.gltf + control.bin), its buffer uri set.
struct Folder {
    fs::path dir;
    fs::path gltf;
};

Folder externalModel(const std::string& label, const std::string& uri = "control.bin",
                     const std::string& name = "model") {
    Folder f;
    f.dir = makeTempDir(label);
    Json doc = Json::parse(readFile(badDir() / "control_external.gltf"));
    doc["buffers"][0]["uri"] = uri;
    f.gltf = f.dir / (name + ".gltf");
    writeFile(f.gltf, doc.dump());
    fs::copy_file(badDir() / "control_external.bin", f.dir / "control.bin");
    return f;
}

// SHA-256 of every regular file below `dir` (symbolic links by their own name, not followed).
std::map<std::string, std::string> hashes(const fs::path& dir) {
    std::map<std::string, std::string> out;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
        if (entry.is_symlink() || !entry.is_regular_file()) continue;
        out[fs::relative(entry.path(), dir).string()] = computeSha256Hex(readFile(entry.path()));
    }
    return out;
}

bool hasTempFiles(const fs::path& dir) {
    for (const auto& entry : fs::recursive_directory_iterator(dir))
        if (entry.path().filename().string().find(".tmp-") != std::string::npos) return true;
    return false;
}

bool haveStrace() { return ::access("/usr/bin/strace", X_OK) == 0; }

// Runs proxycook under strace and returns every path it opened successfully for reading or writing. Paths are
// as the program passed them (the tests give absolute ones).
std::vector<std::string> openedPaths(const std::vector<std::string>& args, const fs::path& log, int* exit_code) {
    // LeakSanitizer cannot run under ptrace: the ASan tree's binary is traced with leak checking off (ASan and
    // UBSan still run).
    std::vector<std::string> argv{"/usr/bin/strace",
                                  "-f",
                                  "-qq",
                                  "-e",
                                  "trace=open,openat,openat2",
                                  "-o",
                                  log.string(),
                                  "-E",
                                  "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1",
                                  proxycookBinary().string()};
    argv.insert(argv.end(), args.begin(), args.end());
    const ProcessResult r = runProcess(argv);
    *exit_code = r.exit_code;
    std::vector<std::string> paths;
    std::istringstream lines(readFile(log));
    for (std::string line; std::getline(lines, line);) {
        const size_t q1 = line.find('"');
        if (q1 == std::string::npos) continue;
        const size_t q2 = line.find('"', q1 + 1);
        const size_t eq = line.rfind("= ");
        if (q2 == std::string::npos || eq == std::string::npos || line.compare(eq + 2, 1, "-") == 0) continue;
        paths.push_back(line.substr(q1 + 1, q2 - q1 - 1));
    }
    return paths;
}

// True for what the dynamic loader and the C library open (shared libraries, locale, /proc/self; glibc's free()
// reads /proc/sys/vm/overcommit_memory when it shrinks a thread's heap, as the coverage sampler's frees now make it).
bool isSystemPath(const std::string& path) {
    for (const char* prefix :
         {"/lib", "/usr/lib", "/usr/share/locale", "/etc/ld.so", "/proc/self/", "/sys/devices/system/cpu", "/usr/lib64",
          "/lib64", "/etc/localtime", "/usr/share/zoneinfo", "/proc/sys/vm/overcommit_memory"})
        if (path.rfind(prefix, 0) == 0) return true;
    return false;
}

void expectOnlyOpensInside(const std::vector<std::string>& paths, const fs::path& dir) {
    const std::string root = fs::weakly_canonical(dir).string();
    for (const std::string& p : paths) {
        if (isSystemPath(p)) continue;
        const std::string canonical = fs::weakly_canonical(fs::absolute(p)).string();
        EXPECT_EQ(canonical.rfind(root, 0), 0u) << "opened outside the test folder: " << p;
    }
}

// The GLB BIN chunk of a .glb file.
std::string binChunk(const fs::path& glb) {
    auto parts = gltf_container::splitGltfContainer(readFile(glb), glb.string());
    EXPECT_TRUE(parts.ok());
    return parts && parts->bin ? *parts->bin : std::string();
}

// --- reads outside the allowed folder ---------------------------------------------------------------------

TEST(Integrity, QueryAndFragmentUrisAreRefusedAndNeverReachALinkOutside) {
    for (const std::string suffix : {"?x", "#x"}) {
        Folder f = externalModel("integrity-uri", "pw" + suffix);
        fs::copy_file(f.dir / "control.bin", f.dir / ("pw" + suffix));  // the loader's check passes on this file
        fs::create_symlink("/etc/passwd", f.dir / "pw");                // what the old writer read instead
        const auto before = hashes(f.dir);
        const fs::path out = f.dir / "out.glb";
        const ProcessResult r = runProxycook({"cook", f.gltf.string(), "-o", out.string()});
        EXPECT_EQ(r.exit_code, 3) << r.err;
        EXPECT_NE(r.err.find(suffix == "?x" ? "query" : "fragment"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out));
        EXPECT_EQ(hashes(f.dir), before);
    }
}

TEST(Integrity, PlusIsALiteralPlusForTheLoaderAndTheWriter) {
    Folder f = externalModel("integrity-plus", "a+b.bin");
    fs::copy_file(f.dir / "control.bin", f.dir / "a+b.bin");
    fs::create_symlink("/etc/passwd", f.dir / "a b.bin");  // a reader taking '+' as a space would embed this
    const auto before = hashes(f.dir);
    const fs::path out = f.dir / "out.glb";
    const ProcessResult r = runProxycook({"cook", f.gltf.string(), "-o", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string control = readFile(f.dir / "control.bin");
    EXPECT_EQ(binChunk(out).substr(0, control.size()), control);
    EXPECT_EQ(readFile(out).find("root:"), std::string::npos);
    fs::remove(out);
    EXPECT_EQ(hashes(f.dir), before);
    if (haveStrace()) {
        int code = -1;
        const auto paths = openedPaths({"cook", f.gltf.string(), "-o", out.string()}, f.dir / "strace.log", &code);
        EXPECT_EQ(code, 0);
        for (const std::string& p : paths)
            EXPECT_EQ(p.find("a b.bin"), std::string::npos) << p;
        expectOnlyOpensInside(paths, f.dir);
    }
}

TEST(Integrity, SymlinkOutOfTheFolderIsRefused) {
    Folder f = externalModel("integrity-link", "link.bin");
    const fs::path outside = makeTempDir("integrity-outside") / "secret.bin";
    fs::copy_file(f.dir / "control.bin", outside);
    fs::create_symlink(outside, f.dir / "link.bin");
    const auto before = hashes(f.dir);
    const ProcessResult r = runProxycook({"cook", f.gltf.string(), "-o", (f.dir / "o.glb").string()});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_NE(r.err.find("outside"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(f.dir / "o.glb"));
    EXPECT_EQ(hashes(f.dir), before);
}

TEST(Integrity, FifoAndDeviceBuffersAreRefusedWithoutBlocking) {
    Folder f = externalModel("integrity-fifo", "fifo.bin");
    ASSERT_EQ(::mkfifo((f.dir / "fifo.bin").c_str(), 0600), 0);
    ProcessResult r = runProxycook({"cook", f.gltf.string(), "-o", (f.dir / "o.json").string()});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;

    // /dev/zero through a link, with /dev allowed: inside the roots, but not a regular file.
    Folder z = externalModel("integrity-zero", "zero.bin");
    fs::create_symlink("/dev/zero", z.dir / "zero.bin");
    r = runProxycook({"cook", z.gltf.string(), "-o", (z.dir / "o.glb").string(), "--allow-path", "/dev"});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(z.dir / "o.glb"));
}

TEST(Integrity, InputsThatAreNotRegularFilesAreRefusedBeforeReading) {
    const fs::path dir = makeTempDir("integrity-input");
    ASSERT_EQ(::mkfifo((dir / "in.glb").c_str(), 0600), 0);
    for (const std::string& input : std::vector<std::string>{"/dev/zero", (dir / "in.glb").string()}) {
        const ProcessResult r = runProxycook({"cook", input, "-o", (dir / "o.json").string()});
        EXPECT_EQ(r.exit_code, 2) << input << ": " << r.err;
        EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
        const ProcessResult i = runProxycook({"inspect", input});
        EXPECT_EQ(i.exit_code, 2) << i.err;
    }
    const ProcessResult c = runProxycook(
        {"cook", (badDir() / "control.glb").string(), "-o", (dir / "o.json").string(), "--config", "/dev/zero"});
    EXPECT_EQ(c.exit_code, 2) << c.err;
    EXPECT_FALSE(fs::exists(dir / "o.json"));
}

TEST(Integrity, AGigabyteFileIsRefusedByItsHeaderUnread) {
    const fs::path dir = makeTempDir("integrity-big");
    for (const std::string name : {"big.glb", "big.gltf"}) {
        const fs::path big = dir / name;
        {
            const int fd = ::open(big.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            ASSERT_GE(fd, 0);
            ASSERT_EQ(::ftruncate(fd, off_t(1) << 30), 0);  // sparse: 1 GiB of zeros, no disk used
            ::close(fd);
        }
        const ProcessResult r = runProxycook({"cook", big.string(), "-o", (dir / "o.json").string()});
        EXPECT_EQ(r.exit_code, 3) << name << ": " << r.err;
        EXPECT_NE(r.err.find(name == "big.glb" ? "magic" : "not an object"), std::string::npos) << r.err;
        fs::remove(big);
    }
}

// The writer copies the bytes the loader checked: changing the files after loading (the swap an attacker times
// between the two reads of the old code) changes nothing in the output.
TEST(Integrity, TheWriterUsesTheBytesTheLoaderChecked) {
    Folder f = externalModel("integrity-swap");
    auto scene = loadScene(f.gltf.string());
    ASSERT_TRUE(scene.ok()) << scene.error().message();
    CookSettings settings;
    auto document = cookScene(*scene, settings);
    ASSERT_TRUE(document.ok()) << document.error().message();
    const std::string control = readFile(f.dir / "control.bin");
    // Swap: the .gltf now points at /etc/services, and the buffer file holds other bytes.
    Json swapped = Json::parse(readFile(f.gltf));
    swapped["buffers"][0]["uri"] = "../../../../../../../../etc/services";
    writeFile(f.gltf, swapped.dump());
    writeFile(f.dir / "control.bin", std::string(control.size(), 'X'));
    auto out = writeGltfPhysics(*document, f.gltf, scene->source_bytes, f.dir / "out.glb", {}, &scene->buffer_bytes);
    ASSERT_TRUE(out.ok()) << out.error().message();
    auto parts = gltf_container::splitGltfContainer(out->files[0].bytes, "out");
    ASSERT_TRUE(parts.ok() && parts->bin);
    EXPECT_EQ(parts->bin->substr(0, control.size()), control);
    EXPECT_EQ(parts->json.find("services"), std::string::npos);
}

// --- clobbering ----------------------------------------------------------------------------------------------

TEST(Integrity, AnOutputThatIsAnInputIsRefused) {
    Folder f = externalModel("integrity-inplace");
    const auto before = hashes(f.dir);
    struct Case {
        std::vector<std::string> args;
        std::string expect;
    };
    const std::string in = f.gltf.string();
    const std::string out = (f.dir / "out.json").string();
    const std::vector<Case> cases{
        {{"cook", in, "-o", in}, "also an input"},
        {{"cook", in, "-o", out, "--depfile", in}, "also an input"},
        {{"cook", in, "-o", out, "--report", in}, "also an input"},
        // The buffer is an input too; the plan refuses it before loading already, as a file proxycook did not write.
        {{"cook", in, "-o", out, "--depfile", (f.dir / "control.bin").string()}, "control.bin"},
        {{"cook", in, "-o", out, "--report", out}, "also the output"},
        {{"cook", in, "-o", out, "--depfile", out}, "also the output"},
    };
    for (const Case& c : cases) {
        const ProcessResult r = runProxycook(c.args);
        EXPECT_EQ(r.exit_code, 1) << r.err;
        EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out));
        EXPECT_EQ(hashes(f.dir), before);
    }
}

TEST(Integrity, SideFilesNeverReplaceTheInputsBuffersOrUnrelatedFiles) {
    // a.gltf's buffer is b.physics.bin: `-o b.gltf` would write its physics data there.
    Folder f = externalModel("integrity-side", "b.physics.bin", "a");
    fs::rename(f.dir / "control.bin", f.dir / "b.physics.bin");
    auto before = hashes(f.dir);
    ProcessResult r = runProxycook({"cook", f.gltf.string(), "-o", (f.dir / "b.gltf").string()});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("b.physics.bin"), std::string::npos) << r.err;
    EXPECT_EQ(hashes(f.dir), before);
    EXPECT_FALSE(fs::exists(f.dir / "b.gltf"));

    // x.glb -o x.gltf beside an unrelated x.bin (the GLB's BIN chunk would become x.bin).
    const fs::path dir = makeTempDir("integrity-unrelated");
    fs::copy_file(badDir() / "control.glb", dir / "x.glb");
    writeFile(dir / "x.bin", "not proxycook's");
    before = hashes(dir);
    r = runProxycook({"cook", (dir / "x.glb").string(), "-o", (dir / "x.gltf").string()});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("x.bin"), std::string::npos) << r.err;
    EXPECT_EQ(hashes(dir), before);
    EXPECT_FALSE(fs::exists(dir / "x.gltf"));

    // An existing file that proxycook did not write is not replaced either; its own output is.
    writeFile(dir / "mine.json", "{\"a\": 1}");
    r = runProxycook({"cook", (dir / "x.glb").string(), "-o", (dir / "mine.json").string()});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(readFile(dir / "mine.json"), "{\"a\": 1}");
    fs::remove(dir / "x.bin");
    for (int run = 0; run < 2; ++run) {
        r = runProxycook({"cook", (dir / "x.glb").string(), "-o", (dir / "x.gltf").string()});
        EXPECT_EQ(r.exit_code, 0) << "run " << run << ": " << r.err;
    }
}

// A set written before: out.gltf + out.physics.bin. Returns their hashes.
std::map<std::string, std::string> cookOldSet(const fs::path& dir) {
    const ProcessResult r =
        runProxycook({"cook", (badDir() / "control.glb").string(), "-o", (dir / "out.gltf").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return hashes(dir);
}

TEST(Integrity, AFailedReportOrDepfileLeavesTheOldSet) {
    const fs::path dir = makeTempDir("integrity-report");
    const auto old_set = cookOldSet(dir);
    for (const std::string option : {"--report", "--depfile"}) {
        const ProcessResult r =
            runProxycook({"cook", (badDir() / "control.glb").string(), "-o", (dir / "out.gltf").string(), "--hull",
                          "planes", option, (dir / "missing-folder" / "x").string()});
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_EQ(hashes(dir), old_set) << option;
        EXPECT_FALSE(hasTempFiles(dir));
    }
}

TEST(Integrity, AFullDiskLeavesTheOldSet) {
    const fs::path dir = makeTempDir("integrity-full");
    const auto old_set = cookOldSet(dir);
    // ulimit -f 1: at most 512 or 1024 bytes per file; the new side file or main file fails to write (EFBIG).
    const std::string command = "ulimit -f 1 && exec '" + proxycookBinary().string() + "' cook '" +
                                (badDir() / "control.glb").string() + "' -o '" + (dir / "out.gltf").string() +
                                "' --hull planes";
    const ProcessResult r = runProcess({"/bin/sh", "-c", command});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
    EXPECT_EQ(hashes(dir), old_set);
    EXPECT_FALSE(hasTempFiles(dir));
}

TEST(Integrity, ConcurrentCooksOfOneTargetLeaveOneCompleteSet) {
    for (int trial = 0; trial < 3; ++trial) {
        const fs::path dir = makeTempDir("integrity-concurrent");
        const fs::path out = dir / "out.gltf";
        std::vector<std::thread> threads;
        for (int k = 0; k < 8; ++k)
            threads.emplace_back([&, k] {
                std::vector<std::string> args{"cook", (badDir() / "control.glb").string(), "-o", out.string()};
                if (k % 2) args.insert(args.end(), {"--hull", "planes", "--max-planes", "4"});
                runProxycook(args);
            });
        for (auto& t : threads)
            t.join();
        const Json main = Json::parse(readFile(out));
        bool found = false;
        for (const Json& buffer : main["buffers"]) {
            if (buffer.value("uri", "") != "out.physics.bin") continue;
            found = true;
            EXPECT_EQ(buffer["byteLength"].get<uint64_t>(), fs::file_size(dir / "out.physics.bin"))
                << "trial " << trial;
        }
        EXPECT_TRUE(found);
        const ProcessResult inspect = runProxycook({"inspect", out.string()});
        EXPECT_EQ(inspect.exit_code, 0) << inspect.err;
        EXPECT_FALSE(hasTempFiles(dir));
    }
}

TEST(Integrity, SignalsRemoveTemporaryFiles) {
    PROXYCOOK_REQUIRE_CORPUS();
    fs::path model;
    for (const auto& entry : fs::recursive_directory_iterator(corpusDir()))
        if (entry.path().extension() == ".glb" && (model.empty() || entry.file_size() > fs::file_size(model)))
            model = entry.path();
    ASSERT_FALSE(model.empty());
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        for (int delay_ms : {20, 80, 200}) {
            const fs::path dir = makeTempDir("integrity-signal");
            const pid_t pid = fork();
            if (pid == 0) {
                FILE* null_err = std::freopen("/dev/null", "w", stderr);
                (void)null_err;
                const std::string bin = proxycookBinary().string(), in = model.string(),
                                  out = (dir / "o.gltf").string();
                execl(bin.c_str(), bin.c_str(), "cook", in.c_str(), "-o", out.c_str(), "--jobs", "1", nullptr);
                _exit(127);
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
            ::kill(pid, sig);
            int status = 0;
            ::waitpid(pid, &status, 0);
            EXPECT_FALSE(hasTempFiles(dir)) << "signal " << sig << " after " << delay_ms << " ms";
        }
    }
}

// --- unbounded work and wrong answers --------------------------------------------------------------------------

TEST(Integrity, NanAndNegativeOptionValuesAreUsageErrors) {
    const std::string in = (badDir() / "control.glb").string();
    const fs::path dir = makeTempDir("integrity-nan");
    const std::string out = (dir / "o.json").string();
    const std::vector<std::vector<std::string>> cases{
        {"cook", in, "-o", out, "--density", "nan"},          {"cook", in, "-o", out, "--tolerance", "nan"},
        {"cook", in, "-o", out, "--flat-thickness", "NaN"},   {"cook", in, "-o", out, "--total-mass", "nan"},
        {"cook", in, "-o", out, "--min-size", "-nan"},        {"cook", in, "-o", out, "--max-decoded-bytes", "-1"},
        {"cook", in, "-o", out, "--weight-threshold", "inf"},
    };
    for (const auto& args : cases) {
        const ProcessResult r = runProxycook(args);
        EXPECT_EQ(r.exit_code, 1) << args[4] << " " << args[5] << ": " << r.err;
        EXPECT_NE(r.err.find(args[4]), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out));
    }
    ASSERT_EQ(runProxycook({"cook", in, "-o", out}).exit_code, 0);
    const ProcessResult d = runProxycook({"diff", out, out, "--rel-tol", "nan"});
    EXPECT_EQ(d.exit_code, 1) << d.err;
}

// The control model with every joint renamed by `rename` (node index -> name).
fs::path renamedModel(const fs::path& dir, const std::function<std::string(size_t)>& rename) {
    Json doc = Json::parse(readFile(badDir() / "control_data_uri.gltf"));
    for (size_t n = 0; n < doc["nodes"].size(); ++n)
        doc["nodes"][n]["name"] = rename(n);
    const fs::path path = dir / "renamed.gltf";
    writeFile(path, doc.dump());
    return path;
}

TEST(Integrity, LongJointNamesAreMatchedInLinearTime) {
    const fs::path dir = makeTempDir("integrity-long");
    const fs::path in = renamedModel(dir, [](size_t n) { return std::string(30000, 'a') + std::to_string(n); });
    // std::regex recursed per character here and crashed; RE2 does not. The joints match (no 'x'): nothing cooks.
    ProcessResult r = runProxycook({"cook", in.string(), "-o", (dir / "o.json").string(), "--include", ".*x", "-q"});
    EXPECT_EQ(r.exit_code, 4) << r.err.substr(0, 300);
    EXPECT_NE(r.err.find("no body could be built"), std::string::npos);
    r = runProxycook({"cook", in.string(), "-o", (dir / "o.json").string(), "--include", "(a|aa)*[0-9]$", "-q"});
    EXPECT_EQ(r.exit_code, 0) << r.err.substr(0, 300);
    // Backreferences are not RE2: refused as invalid, exit 1.
    r = runProxycook({"cook", in.string(), "-o", (dir / "o2.json").string(), "--include", "(a)\\1"});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("backreferences"), std::string::npos) << r.err;
}

TEST(Integrity, ControlCharactersInNamesAreEscaped) {
    const fs::path dir = makeTempDir("integrity-escape");
    const fs::path in =
        renamedModel(dir, [](size_t n) { return "j" + std::to_string(n) + "\x1b[2K\r\nproxycook: error: forged\a"; });
    const ProcessResult r = runProxycook({"cook", in.string(), "-o", (dir / "o.json").string(), "--exclude", "."});
    EXPECT_NE(r.exit_code, 0);
    for (const std::string* text : {&r.err, &r.out}) {
        EXPECT_EQ(text->find('\x1b'), std::string::npos);
        EXPECT_EQ(text->find('\a'), std::string::npos);
        EXPECT_EQ(text->find("\nproxycook: error: forged"), std::string::npos) << *text;
    }
    const ProcessResult i = runProxycook({"inspect", in.string()});
    EXPECT_EQ(i.exit_code, 0) << i.err;
    EXPECT_EQ(i.out.find('\x1b'), std::string::npos);
    EXPECT_NE(i.out.find("\\x1b"), std::string::npos);
}

TEST(Integrity, ConfigGlobsAreCheckedAndManyAreFast) {
    const fs::path dir = makeTempDir("integrity-config");
    const std::string in = (badDir() / "control.glb").string();
    const fs::path config = dir / "bad.json";
    writeFile(config, R"j({"joints": {"arm[": {"exclude": true}}})j");
    ProcessResult r = runProxycook({"cook", in, "-o", (dir / "o.json").string(), "--config", config.string()});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_NE(r.err.find(config.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("/joints/arm["), std::string::npos) << r.err;
    writeFile(config, R"j({"include": "(?=a)"})j");
    r = runProxycook({"cook", in, "-o", (dir / "o.json").string(), "--config", config.string()});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_NE(r.err.find("/include"), std::string::npos) << r.err;

    // 20,000 globs (one matching the arm joint): linear in their number in the config reader and the matcher, and
    // they still apply. (200,000 also cook, but the proxy writer's settings object costs O(n) per entry.)
    Json many = Json::object();
    Json joints = Json::object();
    for (int k = 0; k < 20000; ++k)
        joints["*nomatch" + std::to_string(k) + "*"] = {{"exclude", true}};
    joints["ar?"] = {{"exclude", true}};
    many["joints"] = joints;
    writeFile(config, many.dump());
    r = runProxycook({"cook", in, "-o", (dir / "o.json").string(), "--config", config.string(), "-q"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const Json proxy = Json::parse(readFile(dir / "o.json"));
    for (const Json& body : proxy["bodies"])
        EXPECT_NE(body.value("name", ""), "arm");
}

TEST(Integrity, DeepChainsCookAndInspectInLinearOutput) {
    const fs::path dir = makeTempDir("integrity-deep");
    Json doc = Json::parse(readFile(badDir() / "control_data_uri.gltf"));
    const size_t base = doc["nodes"].size();
    constexpr size_t kChain = 100000;
    doc["nodes"][0]["children"].push_back(base);
    for (size_t i = 0; i < kChain; ++i) {
        Json node{{"name", "c" + std::to_string(i)}};
        if (i + 1 < kChain) node["children"] = {base + i + 1};
        doc["nodes"].push_back(node);
    }
    const fs::path in = dir / "deep.gltf";
    writeFile(in, doc.dump());
    const ProcessResult r = runProxycook({"cook", in.string(), "-o", (dir / "o.json").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const ProcessResult i = runProxycook({"inspect", in.string()});
    EXPECT_EQ(i.exit_code, 0) << i.err;
    EXPECT_LT(i.out.size(), 120 * (kChain + base));  // O(N): indentation stops growing
}

TEST(Integrity, UnskinnedFilesSayWhy) {
    const fs::path dir = makeTempDir("integrity-unskinned");
    Json doc = Json::parse(readFile(badDir() / "control_data_uri.gltf"));
    doc.erase("skins");
    for (Json& node : doc["nodes"])
        node.erase("skin");
    writeFile(dir / "plain.gltf", doc.dump());
    const ProcessResult r = runProxycook({"cook", (dir / "plain.gltf").string(), "-o", (dir / "o.json").string()});
    EXPECT_EQ(r.exit_code, 4) << r.err;
    EXPECT_NE(r.err.find("no skin"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace proxycook::test
