#include "support/test_env.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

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

namespace {

// ---- The judges' verdict cache ------------------------------------------------------------------------------------
// The outside judges (node tools/*.mjs: gltf-validator, ajv, Jolt) are pure functions of their script, their
// arguments and the bytes they read. tools/test runs the whole suite twice, Release then ASan + UBSan, and the
// sanitizer tree's binary must write the same bytes as the Release one (CrossBuild tests), so most judge runs of the
// second pass repeat one of the first on identical bytes. With PROXYCOOK_JUDGE_CACHE=DIR (tools/test sets it, one
// fresh folder per run, in which only the build trees change) a judge's result is stored under a SHA-256 of everything
// it can read: every tools/*.mjs script, package-lock.json, stdin, each argument, and for an argument naming a regular
// file the names and bytes of every file in that file's folder and below (a .gltf's buffers and images, a schema's
// siblings). Any difference is a miss and the judge runs. Only verdicts are stored (exit 0: accepted, 1: the judge
// found errors); a usage or I/O failure, a crash or a timeout always runs again. Paths in the judge's output are stored
// as placeholders and restored to this run's paths.

constexpr uint64_t kJudgeCacheMaxBytes = uint64_t(512) << 20;  // hashing more than this is not worth a hit

struct Sha256 {
    EVP_MD_CTX* ctx = EVP_MD_CTX_new();
    Sha256() { EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr); }
    ~Sha256() { EVP_MD_CTX_free(ctx); }
    Sha256(const Sha256&) = delete;
    Sha256& operator=(const Sha256&) = delete;
    void add(std::string_view bytes) { EVP_DigestUpdate(ctx, bytes.data(), bytes.size()); }
    void addField(std::string_view bytes) {  // length-prefixed, so fields cannot run into each other
        add(std::to_string(bytes.size()) + ":");
        add(bytes);
    }
    std::string hex() {
        unsigned char digest[EVP_MAX_MD_SIZE];
        unsigned int size = 0;
        EVP_DigestFinal_ex(ctx, digest, &size);
        static const char* digits = "0123456789abcdef";
        std::string out;
        for (unsigned int i = 0; i < size; ++i) {
            out += digits[digest[i] >> 4];
            out += digits[digest[i] & 15];
        }
        return out;
    }
};

bool isJudge(const std::vector<std::string>& argv) {
    if (argv.size() < 2 || argv[0] != "node") return false;
    const fs::path script(argv[1]);
    return script.extension() == ".mjs" && script.parent_path() == sourceDir() / "tools";
}

// Adds the names and bytes of the regular files under `dir` (sorted, recursively); false when it is too much.
bool addFolder(Sha256& hash, const fs::path& dir, uint64_t& budget) {
    std::error_code ec;
    std::map<std::string, fs::path> files;
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
        if (it->is_regular_file(ec)) files.emplace(fs::relative(it->path(), dir, ec).generic_string(), it->path());
        if (files.size() > 4000) return false;
    }
    if (ec) return false;
    for (const auto& [name, path] : files) {
        const uint64_t size = fs::file_size(path, ec);
        if (ec || size > budget) return false;
        budget -= size;
        hash.addField(name);
        hash.addField(readFile(path));
    }
    return true;
}

bool isInside(const fs::path& path, const fs::path& folder) {
    std::error_code ec;
    const std::string p = fs::weakly_canonical(path, ec).string(), f = fs::weakly_canonical(folder, ec).string();
    return p.size() >= f.size() && p.compare(0, f.size(), f) == 0 && (p.size() == f.size() || p[f.size()] == '/');
}

// The cache key of a judge run, or "" when it must not be cached (an argument naming a folder or a missing path).
std::string judgeKey(const std::vector<std::string>& argv, const std::string& stdin_text) {
    // The judges themselves: every tools/*.mjs (the scripts and what they import) and package-lock.json. They do not
    // change during a run, so they are hashed once per process, not once per judge call.
    static const std::string judges = [] {
        Sha256 scripts;
        std::error_code ec;
        std::map<std::string, fs::path> files;
        for (const auto& entry : fs::directory_iterator(sourceDir() / "tools", ec))
            if (entry.path().extension() == ".mjs") files.emplace(entry.path().filename().string(), entry.path());
        for (const auto& [name, path] : files) {
            scripts.addField(name);
            scripts.addField(readFile(path));
        }
        const fs::path lock = sourceDir() / "package-lock.json";
        scripts.addField(fs::is_regular_file(lock, ec) ? readFile(lock) : "");
        return scripts.hex();
    }();
    Sha256 hash;
    hash.addField("proxycook judge cache v1");
    hash.addField(judges);
    uint64_t budget = kJudgeCacheMaxBytes;
    std::error_code ec;
    hash.addField(fs::path(argv[1]).filename().string());  // which judge
    hash.addField(stdin_text);
    for (size_t i = 2; i < argv.size(); ++i) {
        const std::string& arg = argv[i];
        if (fs::is_regular_file(arg, ec)) {
            hash.addField("file");
            hash.addField(fs::path(arg).filename().string());
            if (!addFolder(hash, fs::absolute(arg).parent_path(), budget)) return "";
        } else if (fs::is_directory(arg, ec) && !isInside(fs::absolute(arg), binaryDir())) {
            // A folder outside the build trees (--specs): during one tools/test run only the build trees change,
            // and the cache lives for one run, so its path names its contents.
            hash.addField("folder");
            hash.addField(fs::weakly_canonical(arg, ec).string());
        } else if (arg.find('/') != std::string::npos || fs::exists(arg, ec)) {
            return "";  // a folder of the build tree or a path that does not exist: what the judge reads is unknown
        } else {
            hash.addField("arg");
            hash.addField(arg);
        }
    }
    return hash.hex();
}

// The run's own paths in a judge's output <-> placeholders, longest first.
std::vector<std::pair<std::string, std::string>> judgePaths(const std::vector<std::string>& argv) {
    std::vector<std::pair<std::string, std::string>> paths;
    for (size_t i = 2; i < argv.size(); ++i) {
        if (argv[i].find('/') == std::string::npos) continue;
        paths.emplace_back(fs::absolute(argv[i]).string(), "\001ABS" + std::to_string(i) + "\001");
        paths.emplace_back(argv[i], "\001ARG" + std::to_string(i) + "\001");
    }
    paths.emplace_back(binaryDir().string(), "\001BIN\001");
    std::stable_sort(paths.begin(), paths.end(),
                     [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
    return paths;
}

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
    if (from.empty()) return text;
    for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    return text;
}

// ---- The judge server ----------------------------------------------------------------------------------------------
// Starting node, loading gltf-validator / ajv and compiling the schemas cost 0.5-1 s of CPU per judge call, the
// judging itself tens of milliseconds. With PROXYCOOK_JUDGE_SERVER=SOCKET (tools/test starts tools/judge-server.mjs
// on build/judge-server.sock) the validators it serves run in that one long-lived node process instead, which
// returns exactly what the command prints and its exit code. Anything else (another judge, no server, a refused or
// malformed answer, a judge that crashed) runs the command as before.

bool isServedJudge(const std::vector<std::string>& argv) {
    if (!isJudge(argv)) return false;
    const std::string name = fs::path(argv[1]).filename().string();
    return name == "validate-gltf.mjs" || name == "validate-json.mjs" || name == "validate-physics.mjs";
}

// Writes all of `bytes`; false on any error (MSG_NOSIGNAL: a server gone away is an error, not SIGPIPE).
bool sendAll(int fd, const std::string& bytes) {
    size_t sent = 0;
    while (sent < bytes.size()) {
        const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        sent += static_cast<size_t>(n);
    }
    return true;
}

ProcessResult runProcessUncached(const std::vector<std::string>& argv, const std::string& stdin_text);

// The judge server when PROXYCOOK_JUDGE_SERVER is set and answers, else a spawned process.
ProcessResult runServedOrSpawned(const std::vector<std::string>& argv, const std::string& stdin_text) {
    const char* server = std::getenv("PROXYCOOK_JUDGE_SERVER");
    if (server && *server)
        if (auto served = askJudgeServer(server, argv, stdin_text)) return *std::move(served);
    return runProcessUncached(argv, stdin_text);
}

}  // namespace

std::optional<ProcessResult> askJudgeServer(const fs::path& socket_path, const std::vector<std::string>& argv,
                                            const std::string& stdin_text) {
    if (!isServedJudge(argv)) return std::nullopt;
    std::string request;
    try {
        nlohmann::json args = nlohmann::json::array();
        for (size_t i = 2; i < argv.size(); ++i)
            args.push_back(argv[i]);
        const nlohmann::json body = {{"script", fs::path(argv[1]).filename().string()},
                                     {"args", args},
                                     {"stdin", stdin_text},
                                     {"cwd", fs::current_path().string()},
                                     {"dir", fs::path(argv[1]).parent_path().string()}};
        request = body.dump() + "\n";
    } catch (const std::exception&) {
        return std::nullopt;  // bytes that are not UTF-8 (JSON cannot carry them), or no current directory
    }
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    const std::string path = socket_path.string();
    if (path.size() >= sizeof address.sun_path) return std::nullopt;
    std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return std::nullopt;
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) return std::nullopt;
    if (!sendAll(fd, request)) return std::nullopt;
    // The answer is one JSON line, then the server closes: read to EOF (a validator's full report can be MBs).
    std::string answer;
    char buffer[65536];
    for (;;) {
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return std::nullopt;
        if (n == 0) break;
        answer.append(buffer, static_cast<size_t>(n));
    }
    const nlohmann::json reply = nlohmann::json::parse(answer, nullptr, /*allow_exceptions=*/false);
    if (!reply.is_object() || !reply.contains("status") || !reply["status"].is_number_integer() ||
        !reply.contains("out") || !reply["out"].is_string() || !reply.contains("err") || !reply["err"].is_string())
        return std::nullopt;
    // status < 0: not served; "crashed": the judge threw, and only the command itself shows what it then does.
    if (reply["status"].get<int>() < 0 || (reply.contains("crashed") && reply["crashed"] != false)) return std::nullopt;
    ProcessResult result;
    result.exit_code = reply["status"].get<int>();
    result.out = reply["out"].get<std::string>();
    result.err = reply["err"].get<std::string>();
    return result;
}

ProcessResult spawnProcess(const std::vector<std::string>& argv, const std::string& stdin_text) {
    return runProcessUncached(argv, stdin_text);
}

ProcessResult runProcess(const std::vector<std::string>& argv, const std::string& stdin_text) {
    const char* cache_env = std::getenv("PROXYCOOK_JUDGE_CACHE");
    if (!cache_env || !*cache_env || !isJudge(argv)) return runServedOrSpawned(argv, stdin_text);
    const std::string key = judgeKey(argv, stdin_text);
    if (key.empty()) return runServedOrSpawned(argv, stdin_text);
    const fs::path entry = fs::path(cache_env) / key;
    const auto paths = judgePaths(argv);
    std::error_code ec;
    if (fs::is_regular_file(entry / "out", ec) && fs::is_regular_file(entry / "err", ec) &&
        fs::is_regular_file(entry / "status", ec)) {
        ProcessResult hit;
        hit.exit_code = std::stoi(readFile(entry / "status"));
        hit.out = readFile(entry / "out");
        hit.err = readFile(entry / "err");
        for (auto it = paths.rbegin(); it != paths.rend(); ++it) {
            hit.out = replaceAll(hit.out, it->second, it->first);
            hit.err = replaceAll(hit.err, it->second, it->first);
        }
        return hit;
    }
    ProcessResult result = runServedOrSpawned(argv, stdin_text);
    if (result.exit_code != 0 && result.exit_code != 1) return result;
    std::string out = result.out, err = result.err;
    for (const auto& [path, placeholder] : paths) {
        out = replaceAll(out, path, placeholder);
        err = replaceAll(err, path, placeholder);
    }
    // Written under a unique name and renamed into place, so a concurrent test never reads half an entry.
    const fs::path staging = fs::path(cache_env) / (key + ".tmp" + std::to_string(::getpid()));
    fs::create_directories(staging, ec);
    writeFile(staging / "out", out);
    writeFile(staging / "err", err);
    writeFile(staging / "status", std::to_string(result.exit_code));
    fs::rename(staging, entry, ec);
    if (ec) fs::remove_all(staging, ec);
    return result;
}

namespace {

ProcessResult runProcessUncached(const std::vector<std::string>& argv, const std::string& stdin_text) {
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

}  // namespace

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
