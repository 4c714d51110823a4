// Monte Carlo coverage of a closed mesh by convex bodies; exact ray winding number over a 2D grid. See coverage.h.
#include "mass/coverage.h"

#include <algorithm>
#include <cmath>

#include "common/parallel.h"
#include "hull/predicates.h"
#include "mass/mesh_topology.h"

namespace proxycook {
namespace {

// splitmix64 (Steele, Lea, Flood 2014): tiny, full period, and specified bit for bit, unlike std distributions.
struct SplitMix64 {
    uint64_t state;
    uint64_t next() {
        uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double unit() { return static_cast<double>(next() >> 11) * 0x1p-53; }  // [0, 1)
};

// Sign of the 2D orientation (y, z) of (a, b, p + (0, e, e^2)) for infinitesimal e > e^2 > 0 (Simulation of
// Simplicity). Never 0 when a and b project to different points.
int perturbedOrient(Vec3 a, Vec3 b, Vec3 p) {
    const int s = orient2dProjected(a, b, p, 0);
    if (s != 0) return s;
    // d/dp.y of (b.y - a.y)(p.z - a.z) - (b.z - a.z)(p.y - a.y) is -(b.z - a.z); d/dp.z is (b.y - a.y).
    if (a.z != b.z) return a.z > b.z ? 1 : -1;
    if (a.y != b.y) return b.y > a.y ? 1 : -1;
    return 0;
}

// Half-width of the 95% Wilson score interval of k successes in n > 0 trials: z/(1 + z^2/n) sqrt(p(1-p)/n +
// z^2/(4n^2)), p = k/n, z = 1.96.
double wilsonHalfWidth(size_t k, size_t n) {
    const double z = 1.96, nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
    return z / (1 + z * z / nn) * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn));
}

}  // namespace

const char* coverageStatusName(CoverageStatus status) {
    switch (status) {
        case CoverageStatus::Measured:
            return "measured";
        case CoverageStatus::OpenMesh:
            return "open-mesh";
        case CoverageStatus::EmptyInterior:
            return "empty-interior";
    }
    return "unknown";
}

MeshInsideTest::MeshInsideTest(std::span<const Vec3> vertices, std::span<const uint32_t> triangles)
    : triangles_(triangles.begin(), triangles.end()) {
    for (const Vec3& v : vertices)
        input_bounds_.add(v);
    if (!input_bounds_.empty()) {
        const Vec3 e = input_bounds_.extent();
        ray_axis_ = e.x <= e.y && e.x <= e.z ? 0 : (e.y <= e.z ? 1 : 2);
    }
    vertices_.reserve(vertices.size());
    for (const Vec3& v : vertices)
        vertices_.push_back(rotated(v));
    for (const Vec3& v : vertices_)
        bounds_.add(v);
    const size_t count = triangles_.size() / 3;
    max_x_.resize(count);
    facing_.resize(count);
    box_yz_.resize(count);
    for (size_t t = 0; t < count; ++t) {
        const Vec3 a = vertices_[triangles_[3 * t]], b = vertices_[triangles_[3 * t + 1]],
                   c = vertices_[triangles_[3 * t + 2]];
        facing_[t] = static_cast<int8_t>(orient2dProjected(a, b, c, 0));
        max_x_[t] = std::max({a.x, b.x, c.x});
        box_yz_[t] = {std::min({a.y, b.y, c.y}), std::max({a.y, b.y, c.y}), std::min({a.z, b.z, c.z}),
                      std::max({a.z, b.z, c.z})};
    }
    if (count == 0 || bounds_.empty()) return;
    const Vec3 extent = bounds_.extent();
    // About one triangle per cell and at least 128 x 128 cells (small meshes have large triangles), roughly square.
    const double cells = std::max(16384.0, static_cast<double>(count));
    if (extent.y > 0 && extent.z > 0) {
        const double aspect = extent.y / extent.z;
        cells_y_ = static_cast<int>(std::clamp(std::ceil(std::sqrt(cells * aspect)), 1.0, 2048.0));
        cells_z_ = static_cast<int>(std::clamp(std::ceil(cells / cells_y_), 1.0, 2048.0));
    }
    cell_y_ = extent.y > 0 ? extent.y / cells_y_ : 1.0;
    cell_z_ = extent.z > 0 ? extent.z / cells_z_ : 1.0;
    const size_t cell_count = static_cast<size_t>(cells_y_) * static_cast<size_t>(cells_z_);
    cell_offsets_.assign(cell_count + 1, 0);
    // Two passes (count, fill) over each triangle's (y, z) bounding box of cells. The cell index of a coordinate
    // is monotone in it, so every triangle whose closed box holds p is listed in p's cell.
    for (int pass = 0; pass < 2; ++pass) {
        std::vector<uint32_t> cursor;
        if (pass == 1) {
            for (size_t c = 0; c < cell_count; ++c)
                cell_offsets_[c + 1] += cell_offsets_[c];
            cell_triangles_.resize(cell_offsets_[cell_count]);
            cursor.assign(cell_offsets_.begin(), cell_offsets_.end() - 1);
        }
        for (size_t t = 0; t < count; ++t) {
            const std::array<double, 4>& yz = box_yz_[t];
            const int y0 = cellY(yz[0]), y1 = cellY(yz[1]);
            const int z0 = cellZ(yz[2]), z1 = cellZ(yz[3]);
            for (int z = z0; z <= z1; ++z)
                for (int y = y0; y <= y1; ++y) {
                    const size_t cell = static_cast<size_t>(z) * static_cast<size_t>(cells_y_) + static_cast<size_t>(y);
                    if (pass == 0) {
                        ++cell_offsets_[cell + 1];
                    } else {
                        cell_triangles_[cursor[cell]++] = static_cast<uint32_t>(t);
                    }
                }
        }
    }
    // Voxels: mark those some triangle's bounding box reaches (the index of a coordinate is monotone, so a voxel
    // outside a triangle's index range lies beyond its box in that axis), then take the others' centre winding.
    const size_t voxel_count = static_cast<size_t>(kVoxels) * kVoxels * kVoxels;
    voxel_winding_.assign(voxel_count, 0);
    for (size_t t = 0; t < count; ++t) {
        const Vec3 a = vertices_[triangles_[3 * t]], b = vertices_[triangles_[3 * t + 1]],
                   c = vertices_[triangles_[3 * t + 2]];
        int lo[3], hi[3];
        for (int axis = 0; axis < 3; ++axis) {
            lo[axis] = voxelAxis(std::min({a[axis], b[axis], c[axis]}), axis);
            hi[axis] = voxelAxis(std::max({a[axis], b[axis], c[axis]}), axis);
        }
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x)
                    voxel_winding_[static_cast<size_t>((z * kVoxels + y) * kVoxels + x)] = kTouched;
    }
    // Along x, an untouched voxel next to an untouched one has its winding: the segment between their centres
    // stays inside the two voxels, which no triangle's box reaches. The other runs read theirs from one line per
    // row (see lineHits): exact, since no hit triangle's x range reaches an untouched voxel's centre.
    std::vector<std::pair<double, int>> hits;
    for (int z = 0; z < kVoxels; ++z)
        for (int y = 0; y < kVoxels; ++y) {
            bool have_hits = false;
            for (int x = 0; x < kVoxels; ++x) {
                const size_t v = static_cast<size_t>((z * kVoxels + y) * kVoxels + x);
                if (voxel_winding_[v] == kTouched) continue;
                if (x > 0 && voxel_winding_[v - 1] != kTouched) {
                    voxel_winding_[v] = voxel_winding_[v - 1];
                    continue;
                }
                const int index[3] = {x, y, z};
                Vec3 centre;
                for (int axis = 0; axis < 3; ++axis)
                    centre[axis] =
                        bounds_.min[axis] + (index[axis] + 0.5) / kVoxels * (bounds_.max[axis] - bounds_.min[axis]);
                // The centre must map back to this voxel (rounding at the edges); otherwise never use the cache.
                if (voxel(centre) != static_cast<int>(v)) {
                    voxel_winding_[v] = kTouched;
                    continue;
                }
                if (!have_hits) {
                    lineHits(centre.y, centre.z, hits);
                    have_hits = true;
                }
                int winding = 0;
                for (const auto& [hit_x, facing] : hits)
                    if (hit_x > centre.x) winding += facing;
                voxel_winding_[v] = winding;
            }
        }
}

void MeshInsideTest::lineHits(double y, double z, std::vector<std::pair<double, int>>& hits) const {
    hits.clear();
    const Vec3 p{bounds_.min.x, y, z};
    if (cell_offsets_.empty() || !isFinite(p)) return;
    if (p.y < bounds_.min.y || p.y >= bounds_.max.y || p.z < bounds_.min.z || p.z >= bounds_.max.z) return;
    const size_t cell =
        static_cast<size_t>(cellZ(p.z)) * static_cast<size_t>(cells_y_) + static_cast<size_t>(cellY(p.y));
    for (uint32_t i = cell_offsets_[cell]; i < cell_offsets_[cell + 1]; ++i) {
        const uint32_t t = cell_triangles_[i];
        const int facing = lineCrosses(t, p);
        if (facing == 0) continue;
        const Vec3 a = vertices_[triangles_[3 * t]], b = vertices_[triangles_[3 * t + 1]],
                   c = vertices_[triangles_[3 * t + 2]];
        // Where the line meets the triangle's plane, clamped to the triangle's x range (the true hit lies in it).
        const Vec3 n = cross(b - a, c - a);
        const double x = a.x - (n.y * (y - a.y) + n.z * (z - a.z)) / n.x;
        hits.emplace_back(std::clamp(std::isfinite(x) ? x : a.x, std::min({a.x, b.x, c.x}), max_x_[t]), facing);
    }
}

int MeshInsideTest::voxelAxis(double c, int axis) const {
    const double lo = bounds_.min[axis], extent = bounds_.max[axis] - lo;
    if (!(extent > 0)) return 0;
    const double v = std::floor((c - lo) / extent * kVoxels);
    return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(kVoxels - 1)));
}

int MeshInsideTest::voxel(Vec3 p) const {
    if (p.x < bounds_.min.x || p.x > bounds_.max.x || p.y < bounds_.min.y || p.y > bounds_.max.y ||
        p.z < bounds_.min.z || p.z > bounds_.max.z)
        return -1;
    return (voxelAxis(p.z, 2) * kVoxels + voxelAxis(p.y, 1)) * kVoxels + voxelAxis(p.x, 0);
}

int MeshInsideTest::cellY(double y) const {
    const double c = std::floor((y - bounds_.min.y) / cell_y_);
    return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(cells_y_ - 1)));
}

int MeshInsideTest::cellZ(double z) const {
    const double c = std::floor((z - bounds_.min.z) / cell_z_);
    return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(cells_z_ - 1)));
}

std::vector<uint32_t> MeshInsideTest::candidateVoxelIndices() const {
    std::vector<uint32_t> indices;
    const Vec3 extent = bounds_.extent();
    if (voxel_winding_.empty() || !(extent.x > 0 && extent.y > 0 && extent.z > 0)) return indices;
    for (size_t v = 0; v < voxel_winding_.size(); ++v)
        if (voxel_winding_[v] != 0) indices.push_back(static_cast<uint32_t>(v));
    return indices;
}

Aabb MeshInsideTest::voxelBox(uint32_t v) const {
    const Vec3 extent = bounds_.extent();
    const auto edge = [&](int axis, int i) {
        return i == kVoxels ? bounds_.max[axis] : bounds_.min[axis] + i * (extent[axis] / kVoxels);
    };
    const int index[3] = {static_cast<int>(v % kVoxels), static_cast<int>(v / kVoxels % kVoxels),
                          static_cast<int>(v / (kVoxels * kVoxels))};
    Aabb box;
    for (int k = 0; k < 3; ++k) {
        // Back from the rotated frame: rotated axis k is input axis (ray_axis_ + k) % 3.
        const int axis = (ray_axis_ + k) % 3;
        box.min[axis] = edge(k, index[k]);
        box.max[axis] = edge(k, index[k] + 1);
    }
    return box;
}

std::vector<Aabb> MeshInsideTest::candidateVoxels() const {
    std::vector<Aabb> boxes;
    for (uint32_t v : candidateVoxelIndices())
        boxes.push_back(voxelBox(v));
    return boxes;
}

int MeshInsideTest::winding(Vec3 input) const {
    const Vec3 p = rotated(input);
    if (!voxel_winding_.empty()) {
        const int v = voxel(p);
        if (v >= 0 && voxel_winding_[static_cast<size_t>(v)] != kTouched) return voxel_winding_[static_cast<size_t>(v)];
    }
    return rayWinding(p);
}

int MeshInsideTest::lineCrosses(uint32_t t, Vec3 p) const {
    const int facing = facing_[t];  // sign of the normal's x
    if (facing == 0) return 0;      // parallel to the ray: a generic ray never hits it
    // Outside the triangle's (y, z) box the perturbed point is outside it too, except on the box's low edges,
    // where the perturbation (+e, +e^2) can move it in: only a strict reject there.
    const std::array<double, 4>& yz = box_yz_[t];
    if (p.y < yz[0] || p.y >= yz[1] || p.z < yz[2] || p.z >= yz[3]) return 0;
    const Vec3 a = vertices_[triangles_[3 * t]], b = vertices_[triangles_[3 * t + 1]],
               c = vertices_[triangles_[3 * t + 2]];
    if (perturbedOrient(a, b, p) != facing || perturbedOrient(b, c, p) != facing || perturbedOrient(c, a, p) != facing)
        return 0;
    return facing;
}

int MeshInsideTest::rayWinding(Vec3 p) const {
    if (cell_offsets_.empty() || !isFinite(p)) return 0;
    // The perturbed point is above p in y and z by infinitesimals: outside the (y, z) box only if p is.
    if (p.y < bounds_.min.y || p.y >= bounds_.max.y || p.z < bounds_.min.z || p.z >= bounds_.max.z) return 0;
    if (p.x > bounds_.max.x) return 0;
    const size_t cell =
        static_cast<size_t>(cellZ(p.z)) * static_cast<size_t>(cells_y_) + static_cast<size_t>(cellY(p.y));
    int winding = 0;
    for (uint32_t i = cell_offsets_[cell]; i < cell_offsets_[cell + 1]; ++i) {
        const uint32_t t = cell_triangles_[i];
        if (max_x_[t] < p.x) continue;  // entirely behind p
        const int facing = lineCrosses(t, p);
        if (facing == 0) continue;
        const Vec3 a = vertices_[triangles_[3 * t]], b = vertices_[triangles_[3 * t + 1]],
                   c = vertices_[triangles_[3 * t + 2]];
        // orient3d = n·(p - a) = n.x (p.x - hit.x): the hit is ahead when that has the sign opposite to n.x.
        const int side = orient3d(a, b, c, p);
        if (side != 0 && side == facing) continue;  // behind
        winding += facing;
    }
    return winding;
}

CoverageResult measureCoverage(std::span<const Vec3> vertices, std::span<const uint32_t> triangles,
                               std::span<const CoverageBody> bodies, const CoverageSettings& settings) {
    return measureCoverage(analyzeMeshTopology(vertices, triangles), bodies, settings);
}

CoverageResult measureCoverage(const MeshTopology& topology, std::span<const CoverageBody> bodies,
                               const CoverageSettings& settings) {
    CoverageResult result;
    result.boundary_edges = topology.boundary_edges;
    result.non_manifold_edges = topology.non_manifold_edges;
    result.inconsistent_edges = topology.inconsistent_edges;
    if (!topology.closed()) {
        result.status = CoverageStatus::OpenMesh;
        return result;
    }
    const MeshInsideTest mesh(topology.welded_positions, topology.welded_triangles);
    const Aabb& box = mesh.bounds();
    if (topology.welded_triangles.empty() || box.empty()) return result;
    const size_t wanted = std::max<size_t>(1, settings.samples);
    const size_t blocks = std::clamp<size_t>(settings.blocks, 1, wanted);
    const Vec3 extent = box.extent();
    const std::vector<uint32_t> candidates = mesh.candidateVoxelIndices();
    struct Block {
        SplitMix64 random{0};
        size_t samples = 0, attempts = 0, covered = 0, overlapped = 0;
        std::vector<Vec3> uncovered;
    };
    std::vector<Block> results(blocks);
    for (size_t block = 0; block < blocks; ++block) {
        // Each block has its own stream (the seed's splitmix64 sequence, entry `block`) and its own share of the
        // samples, so blocks can run in any order or in parallel and still concatenate to the same result.
        SplitMix64 seeder{settings.seed + block * 0x632BE59BD9B4E019ull};
        results[block].random = SplitMix64{seeder.next()};
    }
    // Block `block` continues its stream until it holds its share of `stage_wanted` samples (or runs out of draws).
    auto run_block = [&](size_t block, size_t stage_wanted) {
        Block& out = results[block];
        const size_t block_wanted = stage_wanted / blocks + (block < stage_wanted % blocks ? 1 : 0);
        const size_t max_attempts = block_wanted * std::max<size_t>(1, settings.max_attempts_per_sample);
        while (out.samples < block_wanted && out.attempts < max_attempts) {
            ++out.attempts;
            // Drawn in a fixed order (x, y, z) so the sequence does not depend on evaluation order.
            // A candidate voxel (all of equal volume, so the draw stays uniform over their union, which holds
            // the interior), then a point in it: far fewer rejected draws than the whole bounding box gives.
            const Aabb cell =
                candidates.empty()
                    ? box
                    : mesh.voxelBox(candidates[std::min(
                          candidates.size() - 1,
                          static_cast<size_t>(out.random.unit() * static_cast<double>(candidates.size())))]);
            const Vec3 size = candidates.empty() ? extent : cell.extent();
            const double ux = out.random.unit();
            const double uy = out.random.unit();
            const double uz = out.random.unit();
            const Vec3 p{cell.min.x + ux * size.x, cell.min.y + uy * size.y, cell.min.z + uz * size.z};
            if (!mesh.inside(p)) continue;
            ++out.samples;
            int containing = 0;
            for (const CoverageBody& body : bodies) {
                const Aabb& b = body.bounds;
                if (!b.empty() && (p.x < b.min.x || p.x > b.max.x || p.y < b.min.y || p.y > b.max.y || p.z < b.min.z ||
                                   p.z > b.max.z))
                    continue;
                bool in = true;
                for (const Plane& plane : body.planes)
                    if (plane.distance(p) > 0) {
                        in = false;
                        break;
                    }
                if (in && ++containing >= 2) break;
            }
            if (containing >= 1) ++out.covered;
            if (containing >= 2) ++out.overlapped;
            if (containing == 0 && settings.keep_uncovered_points) out.uncovered.push_back(p);
        }
    };
    // Blocks on worker threads, each writing only its own slot: the same numbers for any thread count.
    const unsigned jobs = static_cast<unsigned>(std::clamp<size_t>(settings.jobs, 1, blocks));
    auto run_stage = [&](size_t stage_wanted) {
        parallelFor(blocks, jobs, [&](size_t block) { run_block(block, stage_wanted); });
    };
    // Sequential stopping: a first stage (`first_stage` samples), then the count the fractions measured so far
    // need for their target half-widths (the Wilson half-width shrinks as 1/sqrt(n): n h_now^2 / h_target^2 for
    // the less certain fraction, +10%, rounded up to 1,000), never more than `samples`. Every stage's totals
    // depend only on the seed, so where it stops is deterministic too.
    const double covered_target = settings.target_half_width;
    const double overlap_target =
        settings.overlap_target_half_width > 0 ? settings.overlap_target_half_width : settings.target_half_width;
    size_t stage = covered_target > 0 ? std::clamp(settings.first_stage, blocks, wanted) : wanted;
    for (;;) {
        stage = std::min(stage, wanted);
        run_stage(stage);
        if (stage == wanted) break;
        size_t n = 0, covered = 0, overlapped = 0;
        for (const Block& block : results) {
            n += block.samples;
            covered += block.covered;
            overlapped += block.overlapped;
        }
        if (n < stage) {  // the draws ran out (a thin mesh): the whole budget allows the most draws
            stage = wanted;
            continue;
        }
        const auto needed = [&](size_t k, double target) {
            const double h = wilsonHalfWidth(k, n);
            return static_cast<double>(n) * (h * h) / (target * target);
        };
        const double need = std::max(needed(covered, covered_target), needed(overlapped, overlap_target));
        if (need <= static_cast<double>(n)) break;
        const double next = std::ceil(1.1 * need / 1000) * 1000;
        stage = next >= static_cast<double>(wanted) ? wanted : std::max(stage + 1, static_cast<size_t>(next));
    }
    for (Block& block : results) {
        result.samples += block.samples;
        result.attempts += block.attempts;
        result.covered += block.covered;
        result.overlapped += block.overlapped;
        result.uncovered_points.insert(result.uncovered_points.end(), block.uncovered.begin(), block.uncovered.end());
    }
    if (result.samples == 0) return result;
    result.status = CoverageStatus::Measured;
    const double n = static_cast<double>(result.samples);
    result.covered_fraction = static_cast<double>(result.covered) / n;
    result.overlap_fraction = static_cast<double>(result.overlapped) / n;
    result.covered_half_width = wilsonHalfWidth(result.covered, result.samples);
    result.overlap_half_width = wilsonHalfWidth(result.overlapped, result.samples);
    return result;
}

}  // namespace proxycook
