// A cook killed at any moment leaves the old output file or a complete new one, never a partial file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;

// Starts argv with stdout/stderr to /dev/null; returns the pid.
pid_t spawn(const std::vector<std::string>& argv) {
    const pid_t pid = fork();
    if (pid == 0) {
        FILE* null_out = std::freopen("/dev/null", "w", stdout);
        FILE* null_err = std::freopen("/dev/null", "w", stderr);
        (void)null_out;
        (void)null_err;
        std::vector<char*> args;
        for (const auto& a : argv)
            args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        execv(args[0], args.data());
        _exit(127);
    }
    return pid;
}

TEST(AtomicOutput, KilledCookLeavesTheOldFileOrACompleteOne) {
    const fs::path dir = makeTempDir("atomic");
    const fs::path big = dir / "big.glb";
    ProcessResult gen = runProcess({(binaryDir() / "proxycook_gen_testdata").string(), "--big", big.string(),
                                    "--vertices", "300000", "--joints", "60"});
    ASSERT_EQ(gen.exit_code, 0) << gen.err;
    const fs::path out = dir / "big.proxy.json";
    const std::string old_content = "{\"old\": true}\n";
    int killed_before_rename = 0, finished = 0;
    for (int delay_ms : {5, 40, 120, 250, 400, 700, 1000, 1500, 2500}) {
        writeFile(out, old_content);
        const pid_t pid =
            spawn({proxycookBinary().string(), "cook", big.string(), "-o", out.string(), "-q", "--jobs", "2"});
        ASSERT_GT(pid, 0);
        std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
        ::kill(pid, SIGKILL);
        int status = 0;
        ::waitpid(pid, &status, 0);
        const std::string now = readFile(out);
        if (now == old_content) {
            ++killed_before_rename;
        } else {
            // Not the old file: then it must be the whole new one.
            const nlohmann::json doc = nlohmann::json::parse(now, nullptr, false);
            ASSERT_FALSE(doc.is_discarded()) << "partial output after a kill at " << delay_ms << " ms";
            EXPECT_EQ(doc["format"], "proxycook.collision-proxy");
            EXPECT_FALSE(doc["bodies"].empty());
            ++finished;
        }
    }
    // The early kills land before the rename; whether the late ones finish depends on the machine's speed.
    EXPECT_GT(killed_before_rename, 0);
    RecordProperty("finished_before_kill", finished);
}

}  // namespace
}  // namespace proxycook::test
