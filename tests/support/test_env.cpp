#include "support/test_env.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace proxycook::test {

namespace fs = std::filesystem;

fs::path corpusDir() {
    const char* env = std::getenv("PROXYCOOK_CORPUS");
    fs::path dir = env && *env ? fs::path(env) : fs::path(PROXYCOOK_DEFAULT_CORPUS_DIR);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return {};
    return fs::weakly_canonical(dir, ec);
}

fs::path specsDir() {
    const char* env = std::getenv("PROXYCOOK_SPECS");
    fs::path dir = env && *env ? fs::path(env) : fs::path(PROXYCOOK_DEFAULT_SPECS_DIR);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return {};
    return fs::weakly_canonical(dir, ec);
}

fs::path sourceDir() { return fs::path(PROXYCOOK_SOURCE_DIR); }
fs::path testdataDir() { return sourceDir() / "testdata"; }
fs::path binaryDir() { return fs::path(PROXYCOOK_BINARY_DIR); }
fs::path proxycookBinary() { return fs::path(PROXYCOOK_BINARY); }

fs::path nodeModulesDir() {
    std::error_code ec;
    fs::path dir(PROXYCOOK_NODE_MODULES);
    return fs::is_directory(dir, ec) ? dir : fs::path();
}

fs::path makeTempDir(const std::string& label) {
    static std::atomic<int> counter{0};
    fs::path dir =
        binaryDir() / "test-tmp" / (label + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

ProcessResult runProcess(const std::vector<std::string>& argv, const std::string& stdin_text) {
    if (argv.empty()) throw std::invalid_argument("runProcess: empty argv");
    int in_pipe[2], out_pipe[2], err_pipe[2];
    if (pipe(in_pipe) || pipe(out_pipe) || pipe(err_pipe)) throw std::runtime_error("pipe failed");
    pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        dup2(in_pipe[0], 0);
        dup2(out_pipe[1], 1);
        dup2(err_pipe[1], 2);
        for (int fd : {in_pipe[0], in_pipe[1], out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]})
            close(fd);
        std::vector<char*> args;
        for (const auto& a : argv)
            args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        execvp(args[0], args.data());
        _exit(127);
    }
    close(in_pipe[0]);
    close(out_pipe[1]);
    close(err_pipe[1]);
    // Write stdin fully first (small inputs only), then drain both outputs with poll.
    size_t written = 0;
    while (written < stdin_text.size()) {
        ssize_t n = write(in_pipe[1], stdin_text.data() + written, stdin_text.size() - written);
        if (n <= 0) break;
        written += static_cast<size_t>(n);
    }
    close(in_pipe[1]);
    ProcessResult result;
    pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
    std::string* sinks[2] = {&result.out, &result.err};
    int open_count = 2;
    char buffer[65536];
    while (open_count > 0) {
        if (poll(fds, 2, -1) < 0) {
            if (errno == EINTR) continue;
            break;
        }
        for (int i = 0; i < 2; ++i) {
            if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            ssize_t n = read(fds[i].fd, buffer, sizeof buffer);
            if (n > 0) {
                sinks[i]->append(buffer, static_cast<size_t>(n));
            } else {
                close(fds[i].fd);
                fds[i].fd = -1;
                --open_count;
            }
        }
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return result;
}

ProcessResult runProxycook(const std::vector<std::string>& args) {
    std::vector<std::string> argv{proxycookBinary().string()};
    argv.insert(argv.end(), args.begin(), args.end());
    return runProcess(argv);
}

std::optional<ProcessResult> runPhysicsSchemaCheck(const fs::path& file) {
    const fs::path specs = specsDir();
    if (specs.empty()) {
        static std::atomic<bool> said{false};
        if (!said.exchange(true))
            std::fprintf(stderr,
                         "note: specs folder not found (set PROXYCOOK_SPECS or the CMake cache entry "
                         "PROXYCOOK_SPECS_DIR); skipping the KHR physics schema checks\n");
        return std::nullopt;
    }
    return runProcess(
        {"node", (sourceDir() / "tools/validate-physics.mjs").string(), file.string(), "--specs", specs.string()});
}

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path.string());
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void writeFile(const fs::path& path, const std::string& bytes) {
    fs::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary);
    out << bytes;
    if (!out) throw std::runtime_error("cannot write " + path.string());
}

bool sanitizerBuild() {
#ifdef PROXYCOOK_SANITIZED_TESTS
    return true;
#else
    return false;
#endif
}

}  // namespace proxycook::test
