// Budgeted hulls: proxycook's greedy simplified hull against Melax's HullLibrary (Bullet LinearMath, the talk's own
// algorithm) and Bullet's btShapeHull, and the plane-budget hull against the bounding box and the full hull.
//
//   1. Quality: the fraction of the full hull's volume kept at N = 8, 16, 32, 64 vertices, on random clouds.
//   2. Speed: N = 64 on 1e5 cube points and 2e4 sphere points (median CPU time of our runs vs one HullLibrary run).
//   3. Plane hulls at N = 8, 12, 16, 32 planes: volume excess over the full hull, next to the bounding box's
//      (6 planes) and the full hull's plane count.
// btShapeHull is not budgeted: it takes the support points of the shape in 42 fixed directions and runs HullLibrary
// on them, so it is listed at its own vertex count next to ours at that count. It lives in BulletCollision, which
// this benchmark loads at run time (dlopen of libBulletCollision-float64) rather than linking; if that fails its
// column says n/a. Volumes are signed-tetrahedron sums of each result's full hull (so every peer is measured alike).
//
//   bench_simplified [--quick]      (--quick: smaller clouds, for smoke runs)
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btShapeHull.h>
#include <LinearMath/btConvexHull.h>
#include <dlfcn.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "hull/hull.h"

namespace {

using proxycook::ConvexHull;
using proxycook::Vec3;

double cpuMs() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return 1e3 * static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
           1e-3 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

using Cloud = std::vector<Vec3>;

Cloud makeCloud(const std::string& kind, int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uni(-1, 1);
    std::normal_distribution<double> gauss(0, 1);
    Cloud c;
    while (static_cast<int>(c.size()) < n) {
        if (kind == "cube") {
            c.push_back({uni(rng), uni(rng), uni(rng)});
        } else if (kind == "ball") {
            const Vec3 p{uni(rng), uni(rng), uni(rng)};
            if (proxycook::dot(p, p) <= 1) c.push_back(p);
        } else if (kind == "sphere") {
            const Vec3 p{gauss(rng), gauss(rng), gauss(rng)};
            c.push_back(p / proxycook::length(p));
        } else {
            c.push_back({gauss(rng), 0.5 * gauss(rng), 2 * gauss(rng)});
        }
    }
    return c;
}

double volumeOf(const ConvexHull& hull) {
    if (hull.vertices.empty()) return 0;
    const Vec3 o = hull.vertices[0];
    double v = 0;
    for (const auto& f : hull.faces)
        for (size_t k = 1; k + 1 < f.size(); ++k)
            v += proxycook::dot(hull.vertices[f[0]] - o,
                                proxycook::cross(hull.vertices[f[k]] - o, hull.vertices[f[k + 1]] - o)) /
                 6;
    return v;
}

// Volume of the hull of a vertex list (peers' outputs), through our exact full hull.
double hullVolume(const Cloud& vertices) {
    const auto hull = proxycook::buildFullHull(vertices);
    return hull ? volumeOf(*hull) : 0.0;
}

std::vector<btVector3> toBullet(const Cloud& points) {
    std::vector<btVector3> v;
    v.reserve(points.size());
    for (const Vec3& p : points)
        v.emplace_back(p.x, p.y, p.z);
    return v;
}

// Melax's HullLibrary with a vertex limit; returns its output vertices.
Cloud runHullLibrary(const std::vector<btVector3>& points, int max_vertices) {
    HullDesc desc(QF_TRIANGLES, static_cast<unsigned>(points.size()), points.data());
    desc.mMaxVertices = static_cast<unsigned>(max_vertices);
    HullLibrary library;
    HullResult result;
    Cloud out;
    if (library.CreateConvexHull(desc, result) == QE_OK) {
        for (unsigned i = 0; i < result.mNumOutputVertices; ++i) {
            const btVector3& v = result.m_OutputVertices[i];
            out.push_back({v.x(), v.y(), v.z()});
        }
    }
    library.ReleaseResult(result);
    return out;
}

// btShapeHull through dlopen: the constructors and buildHull are plain (non-virtual) member functions, called with
// `this` first (Itanium C++ ABI); setMargin is virtual, so the library's vtable serves it.
struct ShapeHullApi {
    void (*convex_hull_shape_ctor)(void*, const double*, int, int) = nullptr;
    void (*shape_hull_ctor)(void*, const void*) = nullptr;
    bool (*build_hull)(void*, double, int) = nullptr;
    int (*num_vertices)(const void*) = nullptr;
    bool ok() const { return convex_hull_shape_ctor && shape_hull_ctor && build_hull && num_vertices; }
};

ShapeHullApi loadShapeHull() {
    ShapeHullApi api;
    void* lib = dlopen("libBulletCollision-float64.so.3.24", RTLD_NOW | RTLD_GLOBAL);
    if (!lib) return api;
    api.convex_hull_shape_ctor =
        reinterpret_cast<void (*)(void*, const double*, int, int)>(dlsym(lib, "_ZN17btConvexHullShapeC1EPKdii"));
    api.shape_hull_ctor =
        reinterpret_cast<void (*)(void*, const void*)>(dlsym(lib, "_ZN11btShapeHullC1EPK13btConvexShape"));
    api.build_hull = reinterpret_cast<bool (*)(void*, double, int)>(dlsym(lib, "_ZN11btShapeHull9buildHullEdi"));
    api.num_vertices = reinterpret_cast<int (*)(const void*)>(dlsym(lib, "_ZNK11btShapeHull11numVerticesEv"));
    return api;
}

// Storage for the library-constructed objects (constructed in place by the library's constructors).
struct alignas(16) ShapeStorage {
    unsigned char bytes[sizeof(btConvexHullShape) + sizeof(btShapeHull) + 64];
};

Cloud runShapeHull(const ShapeHullApi& api, const std::vector<btVector3>& points) {
    Cloud out;
    if (!api.ok()) return out;
    static std::vector<ShapeStorage> keep(16);  // never destroyed: the benchmark builds four of these
    static size_t used = 0;
    if (used + 2 > keep.size()) return out;
    void* shape = keep[used++].bytes;
    void* hull = keep[used++].bytes;
    api.convex_hull_shape_ctor(shape, reinterpret_cast<const double*>(points.data()), static_cast<int>(points.size()),
                               static_cast<int>(sizeof(btVector3)));
    // The default collision margin (0.04) would push every support point outward: measure the bare hull.
    static_cast<btConvexHullShape*>(shape)->setMargin(0);
    api.shape_hull_ctor(hull, static_cast<const btConvexShape*>(static_cast<btConvexHullShape*>(shape)));
    if (!api.build_hull(hull, 0.0, 0)) return out;
    const auto* shape_hull = static_cast<const btShapeHull*>(hull);
    const int count = api.num_vertices(hull);
    for (int i = 0; i < count; ++i) {
        const btVector3& v = shape_hull->getVertexPointer()[i];
        out.push_back({v.x(), v.y(), v.z()});
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
    const int quality_points = quick ? 3000 : 10000;
    const std::vector<std::string> kinds{"cube", "ball", "sphere", "gaussian"};
    const ShapeHullApi shape_api = loadShapeHull();

    std::printf("## Quality: %% of the full hull's volume kept (%d points per cloud)\n\n", quality_points);
    std::printf("| cloud | full V | N | ours V | ours %% | HullLibrary V | HullLibrary %% |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    std::vector<std::string> shape_rows;
    for (const std::string& kind : kinds) {
        const Cloud cloud = makeCloud(kind, quality_points, 0x1ee7c0de);
        const auto full = proxycook::buildFullHull(cloud);
        const double full_volume = volumeOf(*full);
        const auto bt = toBullet(cloud);
        for (int n : {8, 16, 32, 64}) {
            const auto ours = proxycook::buildSimplifiedHull(cloud, n, 0);
            const Cloud melax = runHullLibrary(bt, n);
            std::printf("| %s | %zu | %d | %zu | %.2f | %zu | %.2f |\n", kind.c_str(), full->vertices.size(), n,
                        ours->vertices.size(), 100 * volumeOf(*ours) / full_volume, melax.size(),
                        100 * hullVolume(melax) / full_volume);
        }
        const Cloud shape = runShapeHull(shape_api, bt);
        char row[256];
        if (shape.empty()) {
            std::snprintf(row, sizeof row, "| %s | n/a | n/a | n/a |", kind.c_str());
        } else {
            const Cloud shape_vertices = [&] {
                const auto h = proxycook::buildFullHull(shape);
                return h ? h->vertices : Cloud{};
            }();
            const int count = static_cast<int>(shape_vertices.size());
            const auto ours = proxycook::buildSimplifiedHull(cloud, std::max(count, 4), 0);
            std::snprintf(row, sizeof row, "| %s | %d | %.2f | %.2f |", kind.c_str(), count,
                          100 * hullVolume(shape) / full_volume, 100 * volumeOf(*ours) / full_volume);
        }
        shape_rows.push_back(row);
    }
    std::printf("\n## btShapeHull (42 fixed directions, margin 0) vs ours at the same vertex count\n\n");
    std::printf("| cloud | vertices | btShapeHull %% | ours %% |\n|---|---|---|---|\n");
    for (const std::string& r : shape_rows)
        std::printf("%s\n", r.c_str());

    std::printf("\n## Speed: N = 64 (CPU ms; ours median of 5, HullLibrary one run)\n\n");
    std::printf("| cloud | points | ours ms | HullLibrary ms | speed-up | ours %% | HullLibrary %% |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    for (const auto& [kind, n] :
         std::vector<std::pair<std::string, int>>{{"cube", quick ? 20000 : 100000}, {"sphere", quick ? 5000 : 20000}}) {
        const Cloud cloud = makeCloud(kind, n, 0xbe7c0de);
        std::vector<double> times;
        double ours_volume = 0;
        for (int run = 0; run < 5; ++run) {
            const double t0 = cpuMs();
            const auto hull = proxycook::buildSimplifiedHull(cloud, 64, 0);
            times.push_back(cpuMs() - t0);
            ours_volume = volumeOf(*hull);
        }
        const auto bt = toBullet(cloud);
        const double t0 = cpuMs();
        const Cloud melax = runHullLibrary(bt, 64);
        const double melax_ms = cpuMs() - t0;
        const double full_volume = volumeOf(*proxycook::buildFullHull(cloud));
        const double ours_ms = median(times);
        std::printf("| %s | %d | %.2f | %.0f | %.0fx | %.2f | %.2f |\n", kind.c_str(), n, ours_ms, melax_ms,
                    melax_ms / std::max(ours_ms, 1e-3), 100 * ours_volume / full_volume,
                    100 * hullVolume(melax) / full_volume);
    }

    std::printf("\n## Plane hulls: volume excess over the full hull (%% of its volume; %d points)\n\n", quality_points);
    std::printf("| cloud | full planes | box (6) | N=8 | N=12 | N=16 | N=32 |\n|---|---|---|---|---|---|---|\n");
    for (const std::string& kind : kinds) {
        const Cloud cloud = makeCloud(kind, quality_points, 0x1ee7c0de);
        const auto full = proxycook::buildFullHull(cloud);
        const double full_volume = volumeOf(*full);
        proxycook::Aabb box;
        for (const Vec3& p : cloud)
            box.add(p);
        const Vec3 e = box.extent();
        std::printf("| %s | %zu | %.1f |", kind.c_str(), full->planes.size(),
                    100 * (e.x * e.y * e.z / full_volume - 1));
        for (int n : {8, 12, 16, 32}) {
            const auto hull = proxycook::buildPlaneHull(cloud, n, 0);
            if (!hull) {
                std::printf(" %s |", hull.error().code.c_str());
                continue;
            }
            const auto c = proxycook::measureContainment(*hull, cloud, 1e-9 * box.diagonal());
            std::printf(" %.1f (%zu planes, %zu v%s) |", 100 * (volumeOf(*hull) / full_volume - 1), hull->planes.size(),
                        hull->vertices.size(), c.points_outside ? ", POINTS OUTSIDE" : "");
        }
        std::printf("\n");
    }
    return 0;
}
