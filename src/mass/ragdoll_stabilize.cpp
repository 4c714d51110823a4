// Ragdoll mass stabilisation; the rules are described in ragdoll_stabilize.h.
#include "mass/ragdoll_stabilize.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace proxycook {
namespace {

constexpr double kMinRatio = 0.8;
constexpr double kMaxRatio = 1.2;
constexpr double kMaxInertiaIncrease = 2.0;

// Column k of the rotation of unit quaternion q.
Mat3 rotationMatrix(const Quat& q) {
    const double x = q.x, y = q.y, z = q.z, w = q.w;
    Mat3 r;
    r.rows[0] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)};
    r.rows[1] = {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)};
    r.rows[2] = {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)};
    return r;
}

// R diag(d) R^T, symmetrised exactly.
Mat3 fromPrincipal(const Quat& orientation, Vec3 d) {
    const Mat3 r = rotationMatrix(orientation);
    Mat3 out;
    for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k)
                s += r.rows[size_t(i)][size_t(k)] * d[k] * r.rows[size_t(j)][size_t(k)];
            out.rows[size_t(i)][size_t(j)] = s;
            out.rows[size_t(j)][size_t(i)] = s;
        }
    return out;
}

}  // namespace

Result<std::vector<StabilizedMass>> stabilizeRagdollMasses(std::span<const RagdollMass> bodies) {
    const size_t n = bodies.size();
    auto bad = [](size_t i, const std::string& what) {
        return makeError(ErrorKind::InvalidInput, "", "body " + std::to_string(i), what, "bad-mass");
    };
    for (size_t i = 0; i < n; ++i) {
        const RagdollMass& b = bodies[i];
        if (!(b.mass > 0) || !std::isfinite(b.mass)) return bad(i, "mass is not positive and finite");
        for (const auto& row : b.inertia.rows)
            for (double v : row)
                if (!std::isfinite(v)) return bad(i, "inertia has a non-finite entry");
        if (b.parent < -1 || b.parent >= int(n) || b.parent == int(i))
            return bad(i, "parent " + std::to_string(b.parent) + " is out of range");
    }
    std::vector<std::vector<int>> children(n);
    for (size_t i = 0; i < n; ++i)
        if (bodies[i].parent >= 0) children[size_t(bodies[i].parent)].push_back(int(i));
    // Every body must reach a root; a cycle never does.
    for (size_t i = 0; i < n; ++i) {
        int p = int(i);
        size_t steps = 0;
        while (p >= 0 && steps++ <= n)
            p = bodies[size_t(p)].parent;
        if (p >= 0) return bad(i, "the parent links form a cycle");
    }

    std::vector<StabilizedMass> out(n);
    for (size_t i = 0; i < n; ++i) {
        out[i].mass = bodies[i].mass;
        out[i].inertia = bodies[i].inertia;
    }
    for (size_t root = 0; root < n; ++root) {
        if (bodies[root].parent != -1) continue;
        // Breadth-first order of the chain (children in index order): parents before children.
        std::vector<int> order{int(root)};
        for (size_t next = 0; next < order.size(); ++next)
            for (int c : children[size_t(order[next])])
                order.push_back(c);
        if (order.size() == 1) continue;

        // 1. Mass ratios.
        std::vector<double> weight(n, 0.0);
        weight[root] = 1;
        double weight_sum = 1, total_mass = bodies[root].mass;
        for (size_t k = 1; k < order.size(); ++k) {
            const size_t c = size_t(order[k]), p = size_t(bodies[c].parent);
            weight[c] = weight[p] * std::clamp(bodies[c].mass / bodies[p].mass, kMinRatio, kMaxRatio);
            weight_sum += weight[c];
            total_mass += bodies[c].mass;
        }
        const double mass_per_weight = total_mass / weight_sum;
        for (int b : order) {
            StabilizedMass& s = out[size_t(b)];
            s.mass = weight[size_t(b)] * mass_per_weight;
            const double f = s.mass / bodies[size_t(b)].mass;
            for (auto& row : s.inertia.rows)
                for (double& v : row)
                    v *= f;
        }

        // 2. Inertia: principal moments after step 1, descendant sums bottom-up.
        std::vector<Vec3> moments(n);
        std::vector<Quat> axes(n);
        for (int b : order)
            diagonalizeInertia(out[size_t(b)].inertia, moments[size_t(b)], axes[size_t(b)]);
        std::vector<double> below(n, 0.0);
        for (size_t k = order.size() - 1; k > 0; --k) {
            const size_t c = size_t(order[k]), p = size_t(bodies[c].parent);
            below[p] += moments[c].z + below[c];  // z: the largest (ascending order)
        }
        for (int b : order) {
            const size_t i = size_t(b);
            if (children[i].empty() || !(below[i] > 0)) continue;
            const double minimum = std::min(kMaxInertiaIncrease * moments[i].z, below[i]);
            if (!(moments[i].x < minimum)) continue;  // every moment already at least the minimum
            const Vec3 raised{std::max(moments[i].x, minimum), std::max(moments[i].y, minimum),
                              std::max(moments[i].z, minimum)};
            out[i].inertia = fromPrincipal(axes[i], raised);
        }
    }
    for (StabilizedMass& s : out)
        diagonalizeInertia(s.inertia, s.principal_moments, s.principal_orientation);
    return out;
}

}  // namespace proxycook
