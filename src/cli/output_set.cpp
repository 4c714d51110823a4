// Output planning and the committed write of an output set (see output_set.h).
#include "cli/output_set.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "common/input_file.h"
#include "io/gltf_container.h"

namespace proxycook::cli {

namespace {

namespace fs = std::filesystem;

// --- temporary files removed on signals ----------------------------------------------------------------------
// A fixed table the handler can walk without allocating: a slot holds a NUL-terminated path while in use.
constexpr int kTempSlots = 256;
constexpr size_t kTempPathMax = 4096;
char g_temp_paths[kTempSlots][kTempPathMax];
volatile sig_atomic_t g_temp_used[kTempSlots];
std::mutex g_temp_mutex;

int registerTemp(const std::string& path) {
    if (path.size() >= kTempPathMax) return -1;
    std::lock_guard<std::mutex> lock(g_temp_mutex);
    for (int i = 0; i < kTempSlots; ++i)
        if (!g_temp_used[i]) {
            std::memcpy(g_temp_paths[i], path.c_str(), path.size() + 1);
            g_temp_used[i] = 1;
            return i;
        }
    return -1;
}

void releaseTemp(int slot) {
    if (slot < 0) return;
    std::lock_guard<std::mutex> lock(g_temp_mutex);
    g_temp_used[slot] = 0;
}

// Commits in progress (any thread): a signal arriving then is held until the last one has renamed its set, so a
// signal delivered to another thread of a batch cannot split a set either.
std::atomic<int> g_committing{0};
volatile sig_atomic_t g_pending_signal = 0;
static_assert(std::atomic<int>::is_always_lock_free, "used from a signal handler");

void removeTempsAndRaise(int sig) {
    for (int i = 0; i < kTempSlots; ++i)
        if (g_temp_used[i]) ::unlink(g_temp_paths[i]);
    ::signal(sig, SIG_DFL);
    ::raise(sig);
}

// Holds INT/TERM/HUP (in every thread) while alive; a signal that came meanwhile is acted on at the end.
struct HoldSignals {
    HoldSignals() { ++g_committing; }
    ~HoldSignals() {
        if (--g_committing == 0 && g_pending_signal != 0) removeTempsAndRaise(g_pending_signal);
    }
    HoldSignals(const HoldSignals&) = delete;
    HoldSignals& operator=(const HoldSignals&) = delete;
};

extern "C" void removeTempsAndDie(int sig) {
    if (g_committing.load() > 0) {
        g_pending_signal = sig;
        return;
    }
    removeTempsAndRaise(sig);
}

// One temporary file beside its target.
struct TempFile {
    std::string target;
    std::string path;
    int slot = -1;
    bool live = false;

    void discard() {
        if (live) ::unlink(path.c_str());
        live = false;
        releaseTemp(slot);
        slot = -1;
    }
};

Status writeTemp(const std::string& target_path, const std::string& bytes, TempFile& temp) {
    const fs::path target(target_path);
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    temp.target = target_path;
    temp.path = (folder / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
    // Hold the cleanup signals between creating the file and registering it, so none is left behind.
    int fd = -1, err = 0;
    {
        HoldSignals hold;
        fd = ::mkstemp(temp.path.data());
        err = errno;
        if (fd >= 0) {
            temp.live = true;
            temp.slot = registerTemp(temp.path);
        }
    }
    if (fd < 0)
        return makeError(ErrorKind::Io, target_path, "",
                         std::string("cannot create a file in its folder: ") + std::strerror(err));
    auto failWith = [&](const char* what) -> Status {
        const std::string reason = std::strerror(errno);
        ::close(fd);
        temp.discard();
        return makeError(ErrorKind::Io, target_path, "", std::string(what) + ": " + reason);
    };
    size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0) {
            if (errno == EINTR) continue;
            return failWith("cannot write");
        }
        written += static_cast<size_t>(n);
    }
    // The same permissions a plain create would give (mkstemp makes 0600).
    const mode_t mask = ::umask(0);
    ::umask(mask);
    if (::fchmod(fd, 0666 & ~mask) != 0) return failWith("cannot set permissions");
    if (::fsync(fd) != 0) return failWith("cannot flush");
    if (::close(fd) != 0) {
        const std::string reason = std::strerror(errno);
        temp.discard();
        return makeError(ErrorKind::Io, target_path, "", "cannot close: " + reason);
    }
    return Ok{};
}

// --- planning ----------------------------------------------------------------------------------------------

// The same path (after resolving symlinks in what exists) is the same file, whatever is renamed onto it meanwhile;
// otherwise two existing paths are the same file when they are one inode (hard links, bind mounts). The path test
// comes first: comparing two stat() results of one path races with a concurrent cook renaming a new file onto it
// (the inodes differ), which made a rewritten side file look stale and get unlinked.
bool sameFile(const std::string& a, const std::string& b) {
    std::error_code ec1, ec2;
    const fs::path ca = fs::weakly_canonical(fs::absolute(a, ec1), ec1);
    const fs::path cb = fs::weakly_canonical(fs::absolute(b, ec2), ec2);
    if (ec1 || ec2) {
        if (fs::absolute(a).lexically_normal() == fs::absolute(b).lexically_normal()) return true;
    } else if (ca == cb) {
        return true;
    }
    struct stat sa {
    }, sb{};
    return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
           sa.st_ino == sb.st_ino;
}

Error refuse(const std::string& path, const std::string& what) {
    return makeError(ErrorKind::Usage, path, "", what, "output-refused");
}

bool endsWithCi(const std::string& s, const std::string& suffix) {
    if (s.size() < suffix.size()) return false;
    for (size_t i = 0; i < suffix.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i]) return false;
    return true;
}

constexpr uint64_t kRecogniseCap = uint64_t(1) << 30;  // existing outputs are read at most this far to recognise them

// What an existing output says of itself: whether its generator names proxycook (a collision-proxy file's root
// "generator", a glTF's "asset.generator"), and the "uri" of each of its "buffers".
struct ExistingOutput {
    bool ours = false;
    std::vector<std::string> buffer_uris;
};

// Reads what ExistingOutput needs as the parser goes, without building the document, and stops as soon as it is
// known: a proxycook proxy file names its generator in its first lines, a glTF in "asset", which writers put first.
// A file that is not a JSON object, or breaks before the answer is known, is not ours.
class RecogniseSax : public nlohmann::json_sax<nlohmann::json> {
public:
    explicit RecogniseSax(bool need_buffers) : need_buffers_(need_buffers) {}
    ExistingOutput result;
    bool stopped = false;  // stopped on purpose, with the answer

    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    bool binary(binary_t&) override { return value(); }
    bool string(string_t& text) override {
        const size_t depth = stack_.size();
        const bool names_us = text.find("proxycook") != std::string::npos;
        if (depth == 1 && key_[0] == "generator" && names_us) found_generator_ = true;
        if (depth == 2 && key_[0] == "asset" && stack_[1] == '{' && key_[1] == "generator" && names_us)
            found_generator_ = true;
        if (depth == 3 && key_[0] == "buffers" && stack_[1] == '[' && stack_[2] == '{' && key_[2] == "uri")
            result.buffer_uris.push_back(text);
        return value();
    }
    bool start_object(std::size_t) override { return open('{'); }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override { return open('['); }
    bool end_array() override { return close(); }
    bool key(string_t& name) override {
        if (stack_.size() <= 3) key_[stack_.size() - 1] = name;
        return true;
    }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
        failed_ = true;  // malformed (or trailing bytes after the root): as the whole-document parse refused it
        return false;
    }
    bool finished() const { return !stopped && !failed_ && stack_.empty() && root_seen_; }
    bool answer() const { return found_generator_; }

private:
    bool open(char type) {
        if (stack_.empty()) {
            if (type != '{' || root_seen_) return false;  // the root must be an object
            root_seen_ = true;
        }
        stack_.push_back(type);
        if (stack_.size() <= 3) key_[stack_.size() - 1].clear();
        return true;
    }
    bool close() {
        const bool closing_buffers = stack_.size() == 2 && key_[0] == "buffers";
        stack_.pop_back();
        if (closing_buffers) buffers_done_ = true;
        return value();
    }
    // After each value: stop once the answer cannot change.
    bool value() {
        if (found_generator_ && (!need_buffers_ || buffers_done_)) {
            stopped = true;
            return false;
        }
        return true;
    }
    bool need_buffers_;
    bool root_seen_ = false, found_generator_ = false, buffers_done_ = false, failed_ = false;
    std::string stack_;               // '{' or '[' per open container
    std::array<std::string, 3> key_;  // the current key at depths 1-3
};

// An existing glTF/GLB or proxy file, read only as far as needed (need_buffers: its buffers' URIs too). Not ours
// when it cannot be read as one.
ExistingOutput existingOutput(const std::string& path, bool need_buffers) {
    InputFileOptions options;
    options.max_bytes = kRecogniseCap;
    auto bytes = readInputFile(path, options);
    if (!bytes) return {};
    auto parts = gltf_container::splitGlb(*bytes, path);
    if (!parts) return {};
    RecogniseSax sax(need_buffers);
    nlohmann::json::sax_parse(parts->json.begin(), parts->json.end(), &sax);
    if (!sax.stopped && !sax.finished()) return {};  // malformed before the answer was known
    if (!sax.answer()) return {};
    sax.result.ours = true;
    return sax.result;
}

// Why an existing output is not one proxycook wrote (empty when it is, or when it does not exist).
std::string notOurs(const PlannedOutput& out) {
    struct stat info {};
    if (::lstat(out.path.c_str(), &info) != 0) return {};  // does not exist: nothing to protect
    if (S_ISLNK(info.st_mode) && ::stat(out.path.c_str(), &info) != 0) return {};
    if (S_ISDIR(info.st_mode)) return "is a directory";
    if (!S_ISREG(info.st_mode)) return "exists and is not a regular file (a device, pipe or socket)";
    switch (out.role) {
        case OutputRole::Main:
            if (!existingOutput(out.path, false).ours)
                return "exists and was not written by proxycook (its generator does not name proxycook)";
            return {};
        case OutputRole::Side: {
            const ExistingOutput main = existingOutput(out.main_path, true);
            const std::string uri = gltf_container::pathToUri(fs::path(out.path).filename());
            if (main.ours && std::find(main.buffer_uris.begin(), main.buffer_uris.end(), uri) != main.buffer_uris.end())
                return {};
            return "exists and is not a buffer of a proxycook output " + out.main_path + " (proxycook would write " +
                   "its data there)";
        }
        case OutputRole::Report: {
            InputFileOptions options;
            options.max_bytes = kRecogniseCap;
            auto bytes = readInputFile(out.path, options);
            if (!bytes || bytes->find("<meta name=\"generator\" content=\"proxycook") == std::string::npos)
                return "exists and is not a proxycook report";
            return {};
        }
        case OutputRole::Depfile: {
            InputFileOptions options;
            options.max_bytes = kRecogniseCap;
            auto bytes = readInputFile(out.path, options);
            if (!bytes) return "exists and cannot be read";
            if (bytes->empty()) return {};
            const std::string first = bytes->substr(0, bytes->find('\n'));
            if (bytes->find('\0') != std::string::npos || first.find(':') == std::string::npos ||
                first.front() == '{' || first.front() == '[')
                return "exists and is not a depfile (Makefile syntax, 'TARGET: FILES')";
            return {};
        }
    }
    return {};
}

const char* roleName(OutputRole role) {
    switch (role) {
        case OutputRole::Main:
            return "output";
        case OutputRole::Side:
            return "buffer file of the output";
        case OutputRole::Report:
            return "--report";
        case OutputRole::Depfile:
            return "--depfile";
    }
    return "output";
}

// Holds flock on a set of folders, released on destruction.
struct FolderLocks {
    std::vector<int> fds;
    ~FolderLocks() {
        for (int fd : fds) {
            ::flock(fd, LOCK_UN);
            ::close(fd);
        }
    }
};

}  // namespace

std::vector<std::string> gltfSideFiles(const std::string& output) {
    if (!endsWithCi(output, ".gltf")) return {};
    const fs::path path(output);
    const std::string stem = path.stem().string();
    return {(path.parent_path() / (stem + ".physics.bin")).string(), (path.parent_path() / (stem + ".bin")).string()};
}

std::vector<std::string> staleSideFiles(const std::string& main, const std::vector<OutputFile>& new_files) {
    std::vector<std::string> stale;
    // Only a .gltf output has side files: for any other the old output is not read (parsing all of an old JSON
    // proxy for its buffer list cost a tenth of a small cook).
    const std::vector<std::string> sides = gltfSideFiles(main);
    if (sides.empty()) return stale;
    const ExistingOutput old = existingOutput(main, true);
    if (!old.ours) return stale;
    for (const std::string& side : sides) {
        const std::string uri = gltf_container::pathToUri(fs::path(side).filename());
        const bool referenced = std::find(old.buffer_uris.begin(), old.buffer_uris.end(), uri) != old.buffer_uris.end();
        const bool rewritten = std::any_of(new_files.begin(), new_files.end(),
                                           [&](const OutputFile& f) { return sameFile(f.path, side); });
        if (referenced && !rewritten) stale.push_back(side);
    }
    return stale;
}

Status checkOutputPlan(const std::vector<PlannedOutput>& outputs, const std::vector<std::string>& inputs) {
    for (size_t i = 0; i < outputs.size(); ++i) {
        const PlannedOutput& out = outputs[i];
        for (const std::string& input : inputs)
            if (sameFile(out.path, input))
                return refuse(out.path, std::string("the ") + roleName(out.role) + " is also an input (" + input +
                                            "); refusing to overwrite what the cook reads");
        for (size_t j = 0; j < i; ++j)
            if (sameFile(out.path, outputs[j].path))
                return refuse(out.path, std::string("the ") + roleName(out.role) + " is also the " +
                                            roleName(outputs[j].role) + " " + outputs[j].path +
                                            "; every output needs its own file");
    }
    for (const PlannedOutput& out : outputs)
        if (std::string why = notOurs(out); !why.empty())
            return refuse(out.path, std::string("refusing to overwrite the ") + roleName(out.role) + ": it " + why +
                                        "; remove it or choose another name");
    return Ok{};
}

Status commitOutputSet(const std::vector<OutputFile>& files) {
    std::vector<TempFile> temps(files.size());
    auto discardAll = [&] {
        for (TempFile& t : temps)
            t.discard();
    };
    for (size_t i = 0; i < files.size(); ++i)
        if (Status s = writeTemp(files[i].path, files[i].bytes, temps[i]); !s) {
            discardAll();
            return s;
        }
    // The commit: no catchable signal between the first and the last rename (held, in every thread, until the last
    // commit in progress ends), and no other proxycook run renaming into the same folders meanwhile.
    Status result = Ok{};
    {
        HoldSignals hold;
        std::set<std::string> folders;
        for (const OutputFile& f : files) {
            const fs::path p(f.path);
            std::error_code ec;
            folders.insert(
                fs::weakly_canonical(fs::absolute(p.has_parent_path() ? p.parent_path() : fs::path("."), ec), ec)
                    .string());
        }
        FolderLocks locks;
        for (const std::string& folder : folders) {  // sorted: two runs take the locks in one order
            const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
            if (fd < 0) continue;
            while (::flock(fd, LOCK_EX) != 0 && errno == EINTR) {
            }
            locks.fds.push_back(fd);
        }
        for (size_t i = 0; i < files.size(); ++i) {
            if (::rename(temps[i].path.c_str(), files[i].path.c_str()) != 0) {
                const std::string reason = std::strerror(errno);
                result = makeError(ErrorKind::Io, files[i].path, "",
                                   "cannot rename the finished file into place: " + reason);
                break;
            }
            temps[i].live = false;
            temps[i].discard();
        }
    }
    discardAll();
    return result;
}

void installTempFileCleanup() {
    struct sigaction action {};
    action.sa_handler = removeTempsAndDie;
    sigemptyset(&action.sa_mask);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction previous {};
        // A signal ignored by the parent (nohup) stays ignored.
        if (::sigaction(sig, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN) continue;
        ::sigaction(sig, &action, nullptr);
    }
    ::signal(SIGXFSZ, SIG_IGN);  // a file-size limit makes write() fail with EFBIG: reported, temporaries removed
}

}  // namespace proxycook::cli
