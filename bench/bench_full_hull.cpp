// Full convex hull: proxycook's buildFullHull against CGAL's convex_hull_3 (Epick, into a Surface_mesh), qhull
// in-process (libqhull_r, options "qhull", i.e. qconvex's defaults) and the qconvex command on the same points
// written to a text file. Median of 5 runs each, as CPU time (this process, or the qconvex child: robust on a shared
// machine) and wall clock, and the vertex counts of all of them, which must agree for points in general position
// (exit status 1 when they do not). All peers are single-threaded, as is buildFullHull.
//
//   bench_full_hull [--runs N] [--quick]     (--quick: 1e5 cube points instead of 1e6, for smoke runs)
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <libqhull_r/libqhull_r.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "hull/hull.h"

namespace {

using proxycook::Vec3;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

struct Timing {
    double wall_ms = 0;  // medians
    double cpu_ms = 0;
    long vertices = -1;
};

double nowMs() {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// CPU time of this process plus its waited-for children (qconvex), user + system, ms.
double cpuMs() {
    double total = 0;
    for (const int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
        rusage usage{};
        getrusage(who, &usage);
        total += 1e3 * static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                 1e-3 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
    }
    return total;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// Median wall and CPU time of `runs` calls; `run` returns the vertex count.
Timing timeMedian(int runs, const std::function<long()>& run) {
    std::vector<double> wall, cpu;
    Timing t;
    for (int i = 0; i < runs; ++i) {
        const double start = nowMs(), start_cpu = cpuMs();
        t.vertices = run();
        cpu.push_back(cpuMs() - start_cpu);
        wall.push_back(nowMs() - start);
    }
    t.wall_ms = median(wall);
    t.cpu_ms = median(cpu);
    return t;
}

long runOurs(const std::vector<Vec3>& points) {
    const proxycook::Result<proxycook::ConvexHull> hull = proxycook::buildFullHull(points);
    if (!hull.ok()) {
        std::fprintf(stderr, "buildFullHull failed: %s\n", hull.error().message().c_str());
        return -1;
    }
    return static_cast<long>(hull->vertices.size());
}

long runCgal(const std::vector<Kernel::Point_3>& points) {
    CGAL::Surface_mesh<Kernel::Point_3> mesh;
    CGAL::convex_hull_3(points.begin(), points.end(), mesh);
    return static_cast<long>(mesh.number_of_vertices());
}

long runQhullLibrary(std::vector<double>& coords) {
    qhT qh_storage;
    qhT* qh = &qh_storage;
    QHULL_LIB_CHECK
    qh_zero(qh, stderr);
    char options[] = "qhull";
    const int exit_code =
        qh_new_qhull(qh, 3, static_cast<int>(coords.size() / 3), coords.data(), False, options, nullptr, stderr);
    long count = -1;
    if (exit_code == 0) {
        count = 0;
        vertexT* vertex;
        FORALLvertices { ++count; }
    }
    qh_freeqhull(qh, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(qh, &curlong, &totlong);
    return count;
}

// Runs `qconvex s TI file` and reads "Number of vertices: N" from its summary (qhull writes it to stderr).
long runQconvex(const std::string& file) {
    const std::string command = "qconvex s TI '" + file + "' 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return -1;
    std::string output;
    char buffer[4096];
    while (size_t got = std::fread(buffer, 1, sizeof buffer, pipe))
        output.append(buffer, got);
    if (pclose(pipe) != 0) return -1;
    const char* key = "Number of vertices:";
    const size_t at = output.find(key);
    return at == std::string::npos ? -1 : std::atol(output.c_str() + at + std::strlen(key));
}

void writeQhullFile(const std::string& file, const std::vector<Vec3>& points) {
    FILE* out = std::fopen(file.c_str(), "w");
    if (!out) {
        std::perror(file.c_str());
        std::exit(2);
    }
    std::fprintf(out, "3\n%zu\n", points.size());
    for (const Vec3& p : points)
        std::fprintf(out, "%.17g %.17g %.17g\n", p.x, p.y, p.z);
    std::fclose(out);
}

struct Cloud {
    std::string name;
    std::vector<Vec3> points;
};

}  // namespace

int main(int argc, char** argv) {
    int runs = 5;
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--runs") == 0 && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
        if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    }

    std::mt19937 rng(0x1ee7c0de);
    std::uniform_real_distribution<double> uniform(-1, 1);
    std::normal_distribution<double> normal(0, 1);
    std::vector<Cloud> clouds;
    {
        Cloud cube{"cube uniform", {}};
        cube.points.resize(quick ? 100000 : 1000000);
        for (Vec3& p : cube.points)
            p = {uniform(rng), uniform(rng), uniform(rng)};
        clouds.push_back(std::move(cube));
        Cloud ball{"ball uniform", {}};
        while (ball.points.size() < 1000000 / (quick ? 10 : 1)) {
            const Vec3 p{uniform(rng), uniform(rng), uniform(rng)};
            if (proxycook::dot(p, p) <= 1) ball.points.push_back(p);
        }
        clouds.push_back(std::move(ball));
        Cloud sphere{"sphere surface", {}};
        while (sphere.points.size() < 100000) {
            const Vec3 p{normal(rng), normal(rng), normal(rng)};
            const double len = proxycook::length(p);
            if (len > 1e-3) sphere.points.push_back(p / len);
        }
        clouds.push_back(std::move(sphere));
    }

    const std::string file = (std::filesystem::temp_directory_path() / "proxycook_bench_full_hull.txt").string();
    struct Row {
        std::string name;
        size_t points = 0;
        Timing ours, cgal, qhull, qconvex;
    };
    std::vector<Row> rows;
    bool agree = true;
    for (const Cloud& cloud : clouds) {
        std::vector<Kernel::Point_3> cgal_points;
        std::vector<double> coords;
        cgal_points.reserve(cloud.points.size());
        coords.reserve(3 * cloud.points.size());
        for (const Vec3& p : cloud.points) {
            cgal_points.emplace_back(p.x, p.y, p.z);
            coords.insert(coords.end(), {p.x, p.y, p.z});
        }
        writeQhullFile(file, cloud.points);
        Row row{cloud.name, cloud.points.size(), {}, {}, {}, {}};
        row.ours = timeMedian(runs, [&] { return runOurs(cloud.points); });
        row.cgal = timeMedian(runs, [&] { return runCgal(cgal_points); });
        row.qhull = timeMedian(runs, [&] { return runQhullLibrary(coords); });
        row.qconvex = timeMedian(runs, [&] { return runQconvex(file); });
        agree = agree && row.ours.vertices > 0 && row.ours.vertices == row.cgal.vertices &&
                row.ours.vertices == row.qhull.vertices && row.ours.vertices == row.qconvex.vertices;
        rows.push_back(std::move(row));
    }

    std::printf(
        "Full convex hull: median of %d runs, ms. qhull = libqhull_r in-process (\"qhull\" options);\n"
        "qconvex = the command on a text file (whole process, including parsing). Ratios > 1: proxycook faster.\n",
        runs);
    for (const bool cpu : {true, false}) {
        std::printf("\n%s\n", cpu ? "CPU time (user + system)" : "wall clock");
        std::printf("%-15s %8s | %8s %8s %8s %8s | %8s %8s %8s | %7s %7s %7s %7s\n", "cloud", "points", "ours", "cgal",
                    "qhull", "qconvex", "cgal/us", "qhull/us", "qconv/us", "V ours", "V cgal", "V qhull", "V qconv");
        for (const Row& r : rows) {
            const auto ms = [cpu](const Timing& t) { return cpu ? t.cpu_ms : t.wall_ms; };
            std::printf("%-15s %8zu | %8.1f %8.1f %8.1f %8.1f | %8.2f %8.2f %8.2f | %7ld %7ld %7ld %7ld\n",
                        r.name.c_str(), r.points, ms(r.ours), ms(r.cgal), ms(r.qhull), ms(r.qconvex),
                        ms(r.cgal) / ms(r.ours), ms(r.qhull) / ms(r.ours), ms(r.qconvex) / ms(r.ours), r.ours.vertices,
                        r.cgal.vertices, r.qhull.vertices, r.qconvex.vertices);
        }
    }
    std::filesystem::remove(file);
    std::printf("\nvertex counts %s\n", agree ? "agree" : "DISAGREE");
    return agree ? 0 : 1;
}
