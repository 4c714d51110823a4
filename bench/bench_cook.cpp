// Whole-process cook benchmark: wall time, CPU time and peak memory (ru_maxrss) of `proxycook cook` on CesiumMan
// (from the corpus) and on a generated 1M-vertex, 100-joint character, for each output kind, median of N runs; then
// the peer row: bench/cook_numpy.py (numpy + scipy doing the same job, see its header) on the same 1M-vertex file
// beside `proxycook cook --assign dominant --coverage never` (the same job), and the ratios.
//   bench_cook [--runs N] [--corpus DIR]
// The peer's python is $PROXYCOOK_BENCH_PYTHON, else python3 if it imports numpy and scipy (else the row says so).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Sample {
    double seconds = 0;
    double cpu_seconds = 0;  // user + system of the child
    double peak_mb = 0;
    int exit_code = -1;
};

Sample runOnce(const std::vector<std::string>& argv) {
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
        FILE* out = std::freopen("/dev/null", "w", stdout);
        FILE* err = std::freopen("/dev/null", "w", stderr);
        (void)out;
        (void)err;
        std::vector<char*> args;
        for (const auto& a : argv)
            args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        execv(args[0], args.data());
        _exit(127);
    }
    int status = 0;
    rusage usage{};
    wait4(pid, &status, 0, &usage);
    Sample s;
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    s.peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
    s.cpu_seconds = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                    1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
    s.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return s;
}

Sample median(const std::vector<std::string>& argv, int runs) {
    std::vector<Sample> samples;
    for (int i = 0; i < runs; ++i)
        samples.push_back(runOnce(argv));
    std::sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.seconds < b.seconds; });
    Sample m = samples[samples.size() / 2];
    for (const Sample& s : samples)
        m.peak_mb = std::max(m.peak_mb, s.peak_mb);
    for (const Sample& s : samples) {
        if (s.exit_code != 0) m.exit_code = s.exit_code;
    }
    return m;
}

}  // namespace

int main(int argc, char** argv) {
    int runs = 3;
    fs::path corpus = fs::path(PROXYCOOK_SOURCE_DIR) / ".." / "shared" / "corpus";
    if (const char* env = std::getenv("PROXYCOOK_CORPUS")) corpus = env;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string flag = argv[i];
        if (flag == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
        if (flag == "--corpus") corpus = argv[i + 1];
    }
    const std::string proxycook = PROXYCOOK_BINARY;
    const std::string generator = PROXYCOOK_GENERATOR;
    const fs::path work = fs::temp_directory_path() / ("proxycook-bench-cook-" + std::to_string(getpid()));
    fs::create_directories(work);
    const fs::path big = work / "big_1M_100.glb";
    std::printf("generating the 1M-vertex, 100-joint character...\n");
    if (runOnce({generator, "--big", big.string(), "--vertices", "1000000", "--joints", "100"}).exit_code != 0) {
        std::fprintf(stderr, "bench_cook: the generator failed\n");
        return 1;
    }
    struct Case {
        std::string label;
        fs::path input;
        std::vector<std::string> options;
    };
    std::vector<Case> cases;
    const fs::path cesium = corpus / "CesiumMan/glTF-Binary/CesiumMan.glb";
    if (fs::exists(cesium)) {
        cases.push_back({"CesiumMan full", cesium, {}});
        cases.push_back({"CesiumMan simplified 32", cesium, {"--hull", "simplified", "--max-vertices", "32"}});
        cases.push_back({"CesiumMan planes 16", cesium, {"--hull", "planes", "--max-planes", "16"}});
    } else {
        std::printf("(corpus not found at %s: CesiumMan rows skipped)\n", corpus.string().c_str());
    }
    cases.push_back({"1M vertices / 100 joints, full, --jobs 1", big, {"--jobs", "1"}});
    cases.push_back({"1M vertices / 100 joints, full, --jobs 2", big, {"--jobs", "2"}});
    cases.push_back({"1M vertices / 100 joints, simplified 32", big, {"--hull", "simplified", "--max-vertices", "32"}});

    std::printf("\n%-44s %-6s %10s %10s %10s %6s\n", "case", "output", "wall s", "cpu s", "peak MB", "exit");
    for (const Case& c : cases) {
        for (const char* ext : {".json", ".glb"}) {
            std::vector<std::string> args{
                proxycook, "cook", c.input.string(), "-o", (work / (std::string("out") + ext)).string(), "-q"};
            args.insert(args.end(), c.options.begin(), c.options.end());
            const Sample s = median(args, runs);
            std::printf("%-44s %-6s %10.3f %10.3f %10.1f %6d\n", c.label.c_str(), ext, s.seconds, s.cpu_seconds,
                        s.peak_mb, s.exit_code);
        }
    }

    // The peer: the same job in numpy + scipy, runs alternating with proxycook's.
    std::string python = "python3";
    if (const char* env = std::getenv("PROXYCOOK_BENCH_PYTHON")) python = env;
    const std::string script = std::string(PROXYCOOK_SOURCE_DIR) + "/bench/cook_numpy.py";
    if (runOnce({"/usr/bin/env", python, "-c", "import numpy, scipy"}).exit_code != 0) {
        std::printf("\n(no numpy + scipy in %s: set PROXYCOOK_BENCH_PYTHON; peer row skipped)\n", python.c_str());
    } else {
        const std::vector<std::string> peer{"/usr/bin/env", python, script, big.string(),
                                            (work / "peer.json").string()};
        std::printf("\n%-44s %10s %10s %10s %10s\n", "1M vertices / 100 joints, same job", "wall s", "cpu s", "peak MB",
                    "exit");
        for (const char* jobs : {"1", "2"}) {
            const std::vector<std::string> ours{
                proxycook,    "cook",  big.string(), "-o", (work / "ours.json").string(), "-q", "--assign", "dominant",
                "--coverage", "never", "--jobs",     jobs};
            std::vector<Sample> a, b;
            for (int i = 0; i < runs; ++i) {
                a.push_back(runOnce(ours));
                b.push_back(runOnce(peer));
            }
            auto mid = [](std::vector<Sample> v, double Sample::*field) {
                std::sort(v.begin(), v.end(), [&](const Sample& x, const Sample& y) { return x.*field < y.*field; });
                return v[v.size() / 2].*field;
            };
            const double aw = mid(a, &Sample::seconds), ac = mid(a, &Sample::cpu_seconds),
                         am = mid(a, &Sample::peak_mb);
            const double bw = mid(b, &Sample::seconds), bc = mid(b, &Sample::cpu_seconds),
                         bm = mid(b, &Sample::peak_mb);
            std::printf("%-44s %10.3f %10.3f %10.1f %10d\n", ("proxycook --jobs " + std::string(jobs)).c_str(), aw, ac,
                        am, a.back().exit_code);
            std::printf("%-44s %10.3f %10.3f %10.1f %10d\n", "bench/cook_numpy.py", bw, bc, bm, b.back().exit_code);
            std::printf("%-44s %10.2f %10.2f %10.2f\n", "ratio (ours / peer)", aw / bw, ac / bc, am / bm);
        }
    }
    fs::remove_all(work);
    return 0;
}
