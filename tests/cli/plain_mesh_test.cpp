// `hull` and `mass` on plain meshes, end to end: coordinates as stored (double precision), geometry only (no side
// file is ever opened), bounded counts in bounded memory, every malformed input refused with exit 3 naming the file,
// the line and the problem, no output on failure, and the same containment report as `cook`.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_test_helpers.h"
#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// A run of proxycook with a deadline and the child's peak resident set (wait4), output through files so a child
// that blocks cannot block the test.
struct BoundedRun {
    int exit_code = -1;  // exit status, or 128 + signal
    std::string out, err;
    long max_rss_kib = 0;
    bool timed_out = false;
};

BoundedRun runBounded(const std::vector<std::string>& args, int timeout_seconds = 60) {
    const fs::path dir = makeTempDir("bounded-run");
    const std::string out_path = (dir / "out").string(), err_path = (dir / "err").string();
    std::vector<std::string> argv{proxycookBinary().string()};
    argv.insert(argv.end(), args.begin(), args.end());
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        const int in = open("/dev/null", O_RDONLY);
        const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in < 0 || out < 0 || err < 0) _exit(126);
        dup2(in, 0);
        dup2(out, 1);
        dup2(err, 2);
        std::vector<char*> raw;
        for (const std::string& a : argv)
            raw.push_back(const_cast<char*>(a.c_str()));
        raw.push_back(nullptr);
        execv(raw[0], raw.data());
        _exit(127);
    }
    BoundedRun run;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_seconds);
    int status = 0;
    rusage usage{};
    for (;;) {
        const pid_t done = wait4(pid, &status, WNOHANG, &usage);
        if (done == pid) break;
        if (std::chrono::steady_clock::now() > deadline && !run.timed_out) {
            run.timed_out = true;
            kill(pid, SIGKILL);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    run.max_rss_kib = usage.ru_maxrss;
    run.out = readFile(out_path);
    run.err = readFile(err_path);
    return run;
}

template <typename T>
void put(std::string& out, T value, bool big_endian = false) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    if (big_endian != (std::endian::native == std::endian::big)) std::reverse(bytes, bytes + sizeof(T));
    out.append(bytes, sizeof(T));
}

// The tetrahedron: (0,0,0), (1,0,0), (0,1,0), (0,0,1.000000000001), faces wound outwards.
const char* kTopText = "1.000000000001";
const double kTopZ = 1.000000000001;
const int kFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
const double kCorners[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, kTopZ}};
const char* kCornerText[4] = {"0 0 0", "1 0 0", "0 1 0", "0 0 1.000000000001"};

std::string tetObj() {
    std::string s = "mtllib tet.mtl\n";
    for (const char* c : kCornerText)
        s += std::string("v ") + c + "\n";
    for (const auto& f : kFaces)
        s += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
    return s;
}

std::string tetOff() {
    std::string s = "OFF\n4 4 6\n";
    for (const char* c : kCornerText)
        s += std::string(c) + "\n";
    for (const auto& f : kFaces)
        s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
    return s;
}

std::string tetPly(const std::string& format, const std::string& type) {
    std::string s = "ply\nformat " + format + " 1.0\nelement vertex 4\nproperty " + type + " x\nproperty " + type +
                    " y\nproperty " + type + " z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
    const bool big = format == "binary_big_endian";
    if (format == "ascii") {
        for (const char* c : kCornerText)
            s += std::string(c) + "\n";
        for (const auto& f : kFaces)
            s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
        return s;
    }
    for (const auto& c : kCorners)
        for (double v : c) {
            if (type == "double") {
                put(s, v, big);
            } else {
                put(s, float(v), big);
            }
        }
    for (const auto& f : kFaces) {
        put(s, uint8_t(3));
        for (int i : f)
            put(s, int32_t(i), big);
    }
    return s;
}

std::string tetStlAscii() {
    std::string s = "solid tet\n";
    for (const auto& f : kFaces) {
        s += "facet normal 0 0 0\nouter loop\n";
        for (int i : f)
            s += std::string("vertex ") + kCornerText[i] + "\n";
        s += "endloop\nendfacet\n";
    }
    return s + "endsolid tet\n";
}

std::string tetStlBinary(float nan_at_corner = 0, bool with_nan = false) {
    std::string s(80, ' ');
    put(s, uint32_t(4));
    int corner_number = 0;
    for (const auto& f : kFaces) {
        for (int k = 0; k < 3; ++k)
            put(s, 0.0f);
        for (int i : f) {
            for (int axis = 0; axis < 3; ++axis) {
                const bool poison = with_nan && corner_number == int(nan_at_corner) && axis == 1;
                put(s, poison ? std::nanf("") : float(kCorners[i][axis]));
            }
            ++corner_number;
        }
        put(s, uint16_t(0));
    }
    return s;
}

TEST(PlainMeshCli, CoordinatesAreReadAsTheFileStoresThem) {
    const fs::path dir = makeTempDir("plain-double");
    const double exact = kTopZ / 6;  // 0.1666666666668333...
    const std::vector<std::pair<std::string, std::string>> files{
        {"tet.obj", tetObj()},
        {"tet.off", tetOff()},
        {"tet_ascii.ply", tetPly("ascii", "float")},  // decimal text: double, whatever the declared type
        {"tet_le.ply", tetPly("binary_little_endian", "double")},
        {"tet_be.ply", tetPly("binary_big_endian", "double")},
        {"tet_ascii.stl", tetStlAscii()}};
    for (const auto& [name, bytes] : files) {
        writeFile(dir / name, bytes);
        BoundedRun mass = runBounded({"mass", (dir / name).string(), "--json"});
        ASSERT_EQ(mass.exit_code, 0) << name << "\n" << mass.err;
        const double volume = Json::parse(mass.out).at("volume").get<double>();
        EXPECT_NEAR(volume, exact, 4e-17) << name;
        EXPECT_GT(volume - 1.0 / 6, 1e-13) << name << ": read through float32 the tetrahedron has volume 1/6";

        BoundedRun hull =
            runBounded({"hull", (dir / name).string(), "-o", (dir / (name + ".hull.ply")).string(), "--json"});
        ASSERT_EQ(hull.exit_code, 0) << name << "\n" << hull.err;
        EXPECT_NEAR(Json::parse(hull.out).at("mass").at("volume").get<double>(), exact, 4e-17) << name;
    }
    // Files that store float32 give exactly the float32 tetrahedron (z rounds to 1): volume 1/6.
    writeFile(dir / "tet_float.ply", tetPly("binary_little_endian", "float"));
    writeFile(dir / "tet_binary.stl", tetStlBinary());
    for (const char* name : {"tet_float.ply", "tet_binary.stl"}) {
        BoundedRun mass = runBounded({"mass", (dir / name).string(), "--json"});
        ASSERT_EQ(mass.exit_code, 0) << name << "\n" << mass.err;
        EXPECT_EQ(Json::parse(mass.out).at("volume").get<double>(), 1.0 / 6) << name;
    }
    EXPECT_NE(std::string(kTopText), "");
}

TEST(PlainMeshCli, ObjMtllibIsNeverOpened) {
    const fs::path dir = makeTempDir("plain-mtllib");
    // The material file is a FIFO: a reader that opened it would block until the deadline.
    ASSERT_EQ(mkfifo((dir / "tet.mtl").c_str(), 0600), 0);
    writeFile(dir / "tet.obj", tetObj());
    BoundedRun mass = runBounded({"mass", (dir / "tet.obj").string()}, 20);
    EXPECT_FALSE(mass.timed_out) << "mass opened the mtllib FIFO";
    EXPECT_EQ(mass.exit_code, 0) << mass.err;
    // And with strace: no path but the input is opened in the folder, and nothing outside it (a '../' mtllib).
    writeFile(dir / "escape.obj", "mtllib ../../../../../../etc/passwd\n" + tetObj().substr(15));
    if (runProcess({"sh", "-c", "command -v strace"}).exit_code != 0) GTEST_SKIP() << "strace not installed";
    const fs::path log = dir / "strace.log";
    // LeakSanitizer cannot run under ptrace: leak checking off for the traced ASan binary (ASan and UBSan still run).
    ProcessResult traced = runProcess({"strace", "-f", "-qq", "-e", "trace=open,openat,openat2", "-o", log.string(),
                                       "-E", "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1", proxycookBinary().string(),
                                       "mass", (dir / "escape.obj").string()});
    ASSERT_EQ(traced.exit_code, 0) << traced.err;
    const std::string calls = readFile(log);
    EXPECT_TRUE(contains(calls, "escape.obj")) << calls;
    EXPECT_FALSE(contains(calls, "passwd")) << calls;
    EXPECT_FALSE(contains(calls, "tet.mtl")) << calls;
}

TEST(PlainMeshCli, InputsThatAreNotRegularFilesAreRefusedWithoutBlocking) {
    const fs::path dir = makeTempDir("plain-fifo");
    ASSERT_EQ(mkfifo((dir / "pipe.obj").c_str(), 0600), 0);
    fs::create_symlink("/dev/zero", dir / "zero.stl");
    for (const char* name : {"pipe.obj", "zero.stl"}) {
        const fs::path input = dir / name;
        const fs::path output = dir / (std::string(name) + ".out.obj");
        for (const std::vector<std::string>& args :
             {std::vector<std::string>{"mass", input.string()},
              std::vector<std::string>{"hull", input.string(), "-o", output.string()}}) {
            BoundedRun r = runBounded(args, 20);
            EXPECT_FALSE(r.timed_out) << name;
            EXPECT_EQ(r.exit_code, 2) << name << "\n" << r.err;
            EXPECT_TRUE(contains(r.err, "proxycook: error: " + input.string() + ": is not a regular file")) << r.err;
            EXPECT_LT(r.max_rss_kib, 128 * 1024) << name;
            EXPECT_FALSE(fs::exists(output)) << name;
        }
    }
}

struct BadFile {
    std::string name;
    std::string bytes;
    std::string message;  // after "FILE: "
};

std::vector<BadFile> badFiles() {
    const std::string tet_vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
    std::string stl_nan = tetStlBinary(7, true);
    std::string stl_count = tetStlBinary();
    const uint32_t huge = 4000000000u;
    std::memcpy(&stl_count[80], &huge, 4);
    std::string ply_list =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n";
    for (int i = 0; i < 9; ++i)
        put(ply_list, 0.0f);
    put(ply_list, int32_t(2000000000));
    put(ply_list, int32_t(0));
    return {
        // Counts bounded by what the file can hold (each a few dozen bytes that once allocated gigabytes).
        {"count.off", "OFF\n4000000000 1 0\n0 0 0\n",
         "line 2: declares 4000000000 vertices and 1 faces, more than the remaining 6 bytes can hold"},
        {"face.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n2000000000 0 1 2\n",
         "line 7 face 0: declares 2000000000 vertices but its line lists 3"},
        {"negative.off", "OFF\n-4 -1 0\n", "line 2: count '-4' is negative"},
        {"negative_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n",
         "line 6 face 0: vertex count '-3' is negative"},
        {"count.ply",
         "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\n"
         "end_header\n0 0 0\n",
         "header: element 'vertex' declares 4000000000 entries, more than the 6 bytes after the header can hold"},
        {"list.ply", ply_list, "face 0: list 'vertex_indices' declares 2000000000 items"},
        {"count.stl", stl_count, "header: binary STL declares 4000000000 triangles"},
        // Coordinates that are not finite numbers: refused, never dropped (dropping shifts every later index).
        {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "line 2: vertex 2: 'nan' is not a finite number"},
        {"huge.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n",
         "line 2: vertex 2: '1e999' is out of the range of a double"},
        {"garbage.obj", "v 0 0 0\nv 1 0 0\nv 0 1 zzz\nf 1 2 3\n", "line 3: vertex 3: 'zzz' is not a number"},
        {"nan.stl", stl_nan, "triangle 2: corner 1 has a coordinate that is NaN or infinite"},
        // Face indices.
        {"zero.obj", tet_vertices + "f 0 1 2\n", "line 5: face index 0 (OBJ indices start at 1)"},
        {"past.obj", tet_vertices + "f 1 2 3\nf 1 2 5\n",
         "line 6: face index 5 refers past the last vertex (the file has 4 vertices)"},
        {"relative.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n",
         "line 3: relative face index -3 reaches before the first vertex (2 vertices defined before it)"},
        {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
         "line 6 face 0: vertex index 3 is out of range (the file has 3 vertices, numbered from 0)"},
    };
}

TEST(PlainMeshCli, MalformedFilesExitThreeNamingFileAndPlaceInBoundedMemory) {
    const fs::path dir = makeTempDir("plain-bad");
    for (const BadFile& bad : badFiles()) {
        const fs::path input = dir / bad.name;
        writeFile(input, bad.bytes);
        const fs::path output = dir / (bad.name + ".hull.obj");
        writeFile(dir / "previous.obj", "previous output\n");
        for (const std::vector<std::string>& args :
             {std::vector<std::string>{"mass", input.string()},
              std::vector<std::string>{"hull", input.string(), "-o", output.string()},
              std::vector<std::string>{"hull", input.string(), "-o", (dir / "previous.obj").string()}}) {
            BoundedRun r = runBounded(args);
            EXPECT_EQ(r.exit_code, 3) << bad.name << " " << args[0] << "\n" << r.err;
            EXPECT_TRUE(contains(r.err, "proxycook: error: " + input.string() + ": " + bad.message)) << bad.name << "\n"
                                                                                                     << r.err;
            EXPECT_EQ(r.out, "") << bad.name;
            EXPECT_LT(r.max_rss_kib, 128 * 1024) << bad.name << ": refused before allocating for the declared count";
        }
        EXPECT_FALSE(fs::exists(output)) << bad.name << ": no output on failure";
        EXPECT_EQ(readFile(dir / "previous.obj"), "previous output\n") << bad.name << ": the old output is kept";
    }
}

TEST(PlainMeshCli, RelativeObjIndicesFollowTheSpec) {
    const fs::path dir = makeTempDir("plain-relative");
    // Each face given right after its own vertices, with indices counted back from the last vertex.
    writeFile(dir / "absolute.obj", tetObj());
    writeFile(dir / "relative.obj",
              "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -1 -2\nv 0 0 1.000000000001\nf -4 -3 -1\nf -4 -1 -2\nf -3 -2 -1\n");
    BoundedRun a = runBounded({"mass", (dir / "absolute.obj").string(), "--json"});
    BoundedRun r = runBounded({"mass", (dir / "relative.obj").string(), "--json"});
    ASSERT_EQ(a.exit_code, 0) << a.err;
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json ja = Json::parse(a.out), jr = Json::parse(r.out);
    EXPECT_EQ(jr.at("volume"), ja.at("volume"));
    EXPECT_EQ(jr.at("inertia"), ja.at("inertia"));
    EXPECT_EQ(jr.at("triangles"), 4);
}

TEST(PlainMeshCli, SkippedFacesAreReportedByBothCommands) {
    const fs::path dir = makeTempDir("plain-skipped");
    writeFile(dir / "tet.obj", tetObj() + "f 1 2\n");
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"mass", (dir / "tet.obj").string()},
          std::vector<std::string>{"hull", (dir / "tet.obj").string(), "-o", (dir / "hull.obj").string()}}) {
        BoundedRun r = runBounded(args);
        EXPECT_EQ(r.exit_code, 0) << args[0] << "\n" << r.err;
        EXPECT_TRUE(contains(r.err, "proxycook: warning: " + (dir / "tet.obj").string() +
                                        ": skipped 1 faces with fewer than 3 vertices (the first at line 10)"))
            << args[0] << "\n"
            << r.err;
        std::vector<std::string> quiet = args;
        quiet.push_back("--quiet");
        EXPECT_EQ(runBounded(quiet).err, "") << args[0];
    }
}

TEST(PlainMeshCli, HullReportsContainmentAtTheBuildersCheckTolerance) {
    // 400 points on an ellipsoid and a simplified hull that leaves many out: pointsOutside must be the count of
    // points farther than checkTolerance above a plane of the hull as written (what cook records for a body).
    std::string obj;
    std::vector<std::array<double, 3>> points;
    for (int i = 0; i < 400; ++i) {
        const double t = std::acos(1 - 2 * (i + 0.5) / 400), p = i * 2.399963229728653;
        points.push_back({0.3 * std::sin(t) * std::cos(p), 0.2 * std::sin(t) * std::sin(p), 0.1 * std::cos(t)});
        char line[96];
        std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", points.back()[0], points.back()[1], points.back()[2]);
        obj += line;
    }
    const fs::path dir = makeTempDir("plain-containment");
    writeFile(dir / "cloud.obj", obj);
    const fs::path out = dir / "hull.off";
    BoundedRun r = runBounded({"hull", (dir / "cloud.obj").string(), "-o", out.string(), "--hull", "simplified",
                               "--max-vertices", "10", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json j = Json::parse(r.out);
    const double tolerance = j.at("checkTolerance").get<double>();
    EXPECT_GT(tolerance, 0);
    // Read the written hull back (OFF, 17 significant digits) and count independently.
    std::istringstream off(readFile(out));
    std::string keyword;
    size_t v = 0, f = 0, e = 0;
    off >> keyword >> v >> f >> e;
    std::vector<std::array<double, 3>> hv(v);
    for (auto& p : hv)
        off >> p[0] >> p[1] >> p[2];
    // The planes recomputed from the written polygons differ from the hull's own by rounding of the merge (below
    // 1e-9 here): points within `slack` of the tolerance may count either way.
    const double slack = 1e-8;
    int surely_outside = 0, maybe_outside = 0;
    double worst = 0;
    std::vector<std::vector<size_t>> faces(f);
    for (auto& face : faces) {
        size_t n = 0;
        off >> n;
        face.resize(n);
        for (size_t& i : face)
            off >> i;
    }
    for (const auto& p : points) {
        double above = -1e300;
        for (const auto& face : faces) {
            // Newell normal of the polygon, unit, through its first vertex.
            double n[3] = {0, 0, 0};
            for (size_t k = 0; k < face.size(); ++k) {
                const auto& a = hv[face[k]];
                const auto& b = hv[face[(k + 1) % face.size()]];
                n[0] += (a[1] - b[1]) * (a[2] + b[2]);
                n[1] += (a[2] - b[2]) * (a[0] + b[0]);
                n[2] += (a[0] - b[0]) * (a[1] + b[1]);
            }
            const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            const auto& o = hv[face[0]];
            above = std::max(above, (n[0] * (p[0] - o[0]) + n[1] * (p[1] - o[1]) + n[2] * (p[2] - o[2])) / len);
        }
        surely_outside += above > tolerance + slack ? 1 : 0;
        maybe_outside += above > tolerance - slack ? 1 : 0;
        worst = std::max(worst, above);
    }
    EXPECT_GT(surely_outside, 0) << "a 10-vertex hull inside the cloud leaves points out";
    EXPECT_GE(j.at("pointsOutside").get<int>(), surely_outside);
    EXPECT_LE(j.at("pointsOutside").get<int>(), maybe_outside);
    EXPECT_NEAR(j.at("maxOutsideDistance").get<double>(), worst, slack);
}

}  // namespace
}  // namespace proxycook::test
