// The malformed-input suite: every case of tests/bad/cases.json is cooked and must fail cleanly — the exact exit
// code, one "proxycook: error: " message naming the file and the offending object, no output file left behind, and a
// peak resident set under 256 MB (a 2^31 count must be refused before anything is allocated). The case files are
// generated (tools/gen-bad); the first test checks the committed ones are exactly what the generator writes.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;

constexpr long kMaxRssKib = 256 * 1024;  // the bound on peak memory per cook, KiB (ru_maxrss units)
constexpr int kTimeoutSeconds = 120;     // a cook of a few-kB file that runs longer is hanging
constexpr size_t kMinCases = 45;

fs::path badDir() { return sourceDir() / "tests" / "bad"; }

// A child's result with its peak resident set from wait4(): runProcess cannot report rusage.
struct MeasuredRun {
    int exit_code = -1;  // exit status, or 128 + signal
    std::string out;
    std::string err;
    long max_rss_kib = 0;  // ru_maxrss: peak resident set of the child, KiB (includes the forked test process's
                           // pages at fork time, a few MB, so the bound is slightly conservative)
    bool timed_out = false;
};

MeasuredRun runMeasured(const std::vector<std::string>& argv) {
    int out_pipe[2], err_pipe[2];
    if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        const int null_fd = open("/dev/null", O_RDONLY);
        if (null_fd >= 0) dup2(null_fd, 0);
        dup2(out_pipe[1], 1);
        dup2(err_pipe[1], 2);
        std::vector<char*> args;
        for (const std::string& a : argv)
            args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        execv(args[0], args.data());
        _exit(127);
    }
    close(out_pipe[1]);
    close(err_pipe[1]);
    MeasuredRun run;
    pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
    std::string* sinks[2] = {&run.out, &run.err};
    int open_count = 2;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kTimeoutSeconds);
    char buffer[65536];
    while (open_count > 0) {
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0 && !run.timed_out) {
            run.timed_out = true;
            kill(pid, SIGKILL);  // the pipes close when it dies
        }
        const int ready = poll(fds, 2, run.timed_out ? -1 : int(std::max<long long>(left.count(), 1)));
        if (ready < 0) {
            if (errno == EINTR) continue;
            break;
        }
        for (int i = 0; i < 2; ++i) {
            if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            const ssize_t n = read(fds[i].fd, buffer, sizeof buffer);
            if (n > 0) {
                sinks[i]->append(buffer, size_t(n));
            } else if (n == 0 || errno != EINTR) {
                close(fds[i].fd);
                fds[i].fd = -1;
                --open_count;
            }
        }
    }
    int status = 0;
    rusage usage{};
    while (wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
    }
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    run.max_rss_kib = usage.ru_maxrss;
    return run;
}

struct ManifestCase {
    std::string file;
    int exit_code = 0;
    std::vector<std::string> expect;
    std::vector<std::string> args;
    std::string description;
};

// How gtest and ctest show a case: by its file, not its bytes.
void PrintTo(const ManifestCase& c, std::ostream* os) { *os << c.file; }

struct Manifest {
    std::vector<ManifestCase> controls;
    std::vector<ManifestCase> cases;
    std::string problem;  // why it could not be read, empty when it was
};

Manifest readManifest() {
    Manifest manifest;
    try {
        const nlohmann::json root = nlohmann::json::parse(readFile(badDir() / "cases.json"));
        for (const char* list : {"controls", "cases"}) {
            for (const nlohmann::json& entry : root.at(list)) {
                ManifestCase c;
                c.file = entry.at("file").get<std::string>();
                c.exit_code = entry.at("exit").get<int>();
                c.expect = entry.value("expect", std::vector<std::string>{});
                c.args = entry.value("args", std::vector<std::string>{});
                c.description = entry.value("description", std::string());
                (std::string(list) == "controls" ? manifest.controls : manifest.cases).push_back(c);
            }
        }
    } catch (const std::exception& e) {
        manifest = Manifest{};
        manifest.problem = e.what();
    }
    return manifest;
}

const Manifest& manifest() {
    static const Manifest m = readManifest();
    return m;
}

std::string caseName(const testing::TestParamInfo<ManifestCase>& info) {
    std::string name = info.param.file;
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

// Every file under `dir` by '/'-separated relative path, except what the generator does not write (this test and
// the README).
std::map<std::string, std::string> readTree(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
        if (!entry.is_regular_file()) continue;
        const std::string relative = fs::relative(entry.path(), dir).generic_string();
        if (relative == "README.md" || entry.path().extension() == ".cpp") continue;
        files[relative] = readFile(entry.path());
    }
    return files;
}

std::vector<std::string> cookCommand(const ManifestCase& c, const fs::path& output) {
    std::vector<std::string> argv{proxycookBinary().string(), "cook", (badDir() / c.file).string(), "-o",
                                  output.string()};
    for (const std::string& arg : c.args)
        argv.push_back(arg == "{tests/bad}" ? badDir().string() : arg);
    return argv;
}

TEST(BadInputSuite, CommittedFilesAreExactlyWhatTheGeneratorWrites) {
    const fs::path generator = binaryDir() / "proxycook_gen_bad";
    ASSERT_TRUE(fs::exists(generator)) << generator << " is not built";
    const fs::path out = makeTempDir("gen-bad");
    const ProcessResult r = runProcess({generator.string(), out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto generated = readTree(out);
    const auto committed = readTree(badDir());
    for (const auto& [path, bytes] : generated) {
        auto it = committed.find(path);
        if (it == committed.end())
            ADD_FAILURE() << "tests/bad/" << path << " is generated but not committed: run tools/gen-bad";
        else
            EXPECT_TRUE(it->second == bytes) << "tests/bad/" << path << " differs from the generator's output (" << out
                                             << "/" << path << "): run tools/gen-bad and review the diff";
    }
    for (const auto& [path, bytes] : committed)
        EXPECT_TRUE(generated.count(path))
            << "tests/bad/" << path << " is not written by the generator: a stale case? run tools/gen-bad";
    EXPECT_GE(generated.size(), kMinCases + 1);
}

TEST(BadInputSuite, ManifestListsEnoughCasesOfEveryFailureClass) {
    const Manifest& m = manifest();
    ASSERT_TRUE(m.problem.empty()) << "tests/bad/cases.json: " << m.problem;
    EXPECT_GE(m.cases.size(), kMinCases);
    EXPECT_FALSE(m.controls.empty());
    std::map<int, int> per_code;
    for (const ManifestCase& c : m.cases) {
        ++per_code[c.exit_code];
        EXPECT_TRUE(c.exit_code >= 2 && c.exit_code <= 5) << c.file << ": exit " << c.exit_code;
        EXPECT_FALSE(c.expect.empty()) << c.file << " names no offending object";
        EXPECT_TRUE(fs::exists(badDir() / c.file)) << c.file;
    }
    for (int code : {3, 4, 5})
        EXPECT_GT(per_code[code], 0) << "no case expects exit " << code;
    for (const ManifestCase& c : m.controls)
        EXPECT_EQ(c.exit_code, 0) << c.file;
}

class BadInputControl : public testing::TestWithParam<ManifestCase> {};

// The unbroken model in each container cooks, and so do the escape/ cases once --allow-path admits their buffer's
// folder: every case fails for the one thing it changes.
TEST_P(BadInputControl, Cooks) {
    const ManifestCase& c = GetParam();
    const fs::path dir = makeTempDir("bad-control");
    const fs::path output = dir / "out.json";
    const MeasuredRun run = runMeasured(cookCommand(c, output));
    ASSERT_FALSE(run.timed_out) << c.file << " did not finish within " << kTimeoutSeconds << " s";
    EXPECT_EQ(run.exit_code, 0) << c.file << "\n" << run.err;
    EXPECT_TRUE(fs::exists(output)) << c.file;
    EXPECT_LT(run.max_rss_kib, kMaxRssKib) << c.file;
}

class BadInputCase : public testing::TestWithParam<ManifestCase> {};

TEST_P(BadInputCase, FailsCleanly) {
    const ManifestCase& c = GetParam();
    const std::string input = (badDir() / c.file).string();
    const fs::path dir = makeTempDir("bad-case");
    const fs::path output = dir / "out.json";
    const MeasuredRun run = runMeasured(cookCommand(c, output));
    RecordProperty("max_rss_kib", std::to_string(run.max_rss_kib));
    const std::string context = c.file + " (" + c.description + ")\nstderr: " + run.err;
    ASSERT_FALSE(run.timed_out) << context << "\ndid not finish within " << kTimeoutSeconds << " s";
    EXPECT_EQ(run.exit_code, c.exit_code) << context;
    EXPECT_EQ(run.err.rfind("proxycook: error: ", 0), 0u) << context;
    // The expected words must be in the message proper, not only in the file's name ("empty.glb").
    std::string message = run.err;
    if (const size_t at = message.find(input); at != std::string::npos) {
        message.erase(at, input.size());
    } else {
        ADD_FAILURE() << context << "\nthe message does not name " << input;
    }
    for (const std::string& s : c.expect)
        EXPECT_NE(message.find(s), std::string::npos) << context << "\nthe message lacks '" << s << "'";
    EXPECT_FALSE(fs::exists(output)) << context << "\na failed cook left " << output;
    EXPECT_TRUE(fs::is_empty(dir)) << context << "\na failed cook left a file in " << dir;
    EXPECT_GT(run.max_rss_kib, 0) << context << "\nwait4 reported no peak resident set";
    EXPECT_LT(run.max_rss_kib, kMaxRssKib) << context << "\npeak resident set " << run.max_rss_kib << " KiB";
}

INSTANTIATE_TEST_SUITE_P(Controls, BadInputControl, testing::ValuesIn(manifest().controls), caseName);
INSTANTIATE_TEST_SUITE_P(Cases, BadInputCase, testing::ValuesIn(manifest().cases), caseName);

}  // namespace
}  // namespace proxycook::test
