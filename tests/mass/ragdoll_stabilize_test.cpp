// Ragdoll mass stabilisation: chain masses kept, parent/child ratios bounded, parent moments raised.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mass/ragdoll_stabilize.h"

namespace proxycook {
namespace {

Mat3 diagonal(double a, double b, double c) { return Mat3{{{{a, 0, 0}, {0, b, 0}, {0, 0, c}}}}; }

// A random symmetric positive-definite tensor: R diag R^T with moments in [lo, hi] satisfying the triangle rule.
Mat3 randomInertia(std::mt19937_64& rng, double scale) {
    std::uniform_real_distribution<double> u(0.2, 1.0);
    const double a = u(rng) * scale, b = u(rng) * scale;
    const double c = std::min(a + b, std::max(std::fabs(a - b), u(rng) * scale));
    std::normal_distribution<double> n(0, 1);
    Quat q{n(rng), n(rng), n(rng), n(rng)};
    const double len = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    q = {q.x / len, q.y / len, q.z / len, q.w / len};
    const double x = q.x, y = q.y, z = q.z, w = q.w;
    const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                            {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                            {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    const double d[3] = {a, b, c};
    Mat3 m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k)
                s += r[i][k] * d[k] * r[j][k];
            m.rows[size_t(i)][size_t(j)] = s;
        }
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
            m.rows[size_t(j)][size_t(i)] = m.rows[size_t(i)][size_t(j)];
    return m;
}

// A humanoid-like tree: 0 pelvis; 1 spine -> 2 chest -> 3 head; 4,5 arms under 2; 6,7 legs under 0; 8,9 hands.
// Parents deliberately listed after some children (index order is not topological).
std::vector<RagdollMass> humanoid(std::mt19937_64& rng) {
    const std::vector<int> parents{-1, 0, 1, 2, 2, 2, 0, 0, 4, 5};
    std::vector<RagdollMass> out;
    std::uniform_real_distribution<double> m(0.1, 20.0);
    for (int p : parents) {
        RagdollMass b;
        b.mass = m(rng);
        b.inertia = randomInertia(rng, b.mass * 0.05);
        b.parent = p;
        out.push_back(b);
    }
    return out;
}

std::vector<RagdollMass> asInput(const std::vector<RagdollMass>& original, const std::vector<StabilizedMass>& s) {
    std::vector<RagdollMass> out = original;
    for (size_t i = 0; i < out.size(); ++i) {
        out[i].mass = s[i].mass;
        out[i].inertia = s[i].inertia;
    }
    return out;
}

Vec3 momentsOf(const Mat3& m) {
    Vec3 moments;
    Quat q;
    diagonalizeInertia(m, moments, q);
    return moments;
}

TEST(RagdollStabilize, MassKeptRatiosBoundedMomentsRaised) {
    for (uint64_t seed = 1; seed <= 50; ++seed) {
        SCOPED_TRACE(seed);
        std::mt19937_64 rng(seed);
        std::vector<RagdollMass> bodies = humanoid(rng);
        // A second, separate chain (two bodies) and a lone root.
        bodies.push_back({3.0, diagonal(0.1, 0.2, 0.25), -1});
        bodies.push_back({0.2, diagonal(0.01, 0.01, 0.015), int(bodies.size()) - 1});
        bodies.push_back({7.0, diagonal(1, 2, 2.5), -1});
        auto r = stabilizeRagdollMasses(bodies);
        ASSERT_TRUE(r.ok()) << r.error().message();
        ASSERT_EQ(r->size(), bodies.size());
        // Mass per chain kept: chain roots 0 (bodies 0..9), 10 (10, 11), 12 alone.
        auto chainMass = [&](auto getter, size_t begin, size_t end) {
            double s = 0;
            for (size_t i = begin; i < end; ++i)
                s += getter(i);
            return s;
        };
        const auto before = [&](size_t i) { return bodies[i].mass; };
        const auto after = [&](size_t i) { return (*r)[i].mass; };
        EXPECT_NEAR(chainMass(after, 0, 10), chainMass(before, 0, 10), 1e-12 * chainMass(before, 0, 10));
        EXPECT_NEAR(chainMass(after, 10, 12), chainMass(before, 10, 12), 1e-12);
        // The lone root is untouched.
        EXPECT_EQ((*r)[12].mass, 7.0);
        EXPECT_EQ((*r)[12].inertia, bodies[12].inertia);
        // Every parent/child ratio within [0.8, 1.2].
        for (size_t i = 0; i < bodies.size(); ++i) {
            if (bodies[i].parent < 0) continue;
            const double ratio = (*r)[i].mass / (*r)[size_t(bodies[i].parent)].mass;
            EXPECT_GE(ratio, 0.8 - 1e-12);
            EXPECT_LE(ratio, 1.2 + 1e-12);
        }
        // Leaves keep their inertia shape (scaled by the mass change); parents' moments are at least
        // min(2 x own largest, sum of the descendants' largest), all after the mass rescale.
        std::vector<Vec3> scaled(bodies.size());
        for (size_t i = 0; i < bodies.size(); ++i) {
            Mat3 m = bodies[i].inertia;
            for (auto& row : m.rows)
                for (double& v : row)
                    v *= (*r)[i].mass / bodies[i].mass;
            scaled[i] = momentsOf(m);
        }
        std::vector<double> descendant_sum(bodies.size(), 0.0);
        for (size_t i = 0; i < bodies.size(); ++i)
            for (int p = bodies[i].parent; p >= 0; p = bodies[size_t(p)].parent)
                descendant_sum[size_t(p)] += scaled[i].z;
        for (size_t i = 0; i < bodies.size(); ++i) {
            const Vec3 m = (*r)[i].principal_moments;
            EXPECT_LE(m.x, m.y);
            EXPECT_LE(m.y, m.z);
            if (descendant_sum[i] == 0) {  // a leaf (or the lone root): moments only scaled
                for (int k = 0; k < 3; ++k)
                    EXPECT_NEAR(m[k], scaled[i][k], 1e-9 * scaled[i].z);
                continue;
            }
            const double minimum = std::min(2 * scaled[i].z, descendant_sum[i]);
            for (int k = 0; k < 3; ++k) {
                EXPECT_GE(m[k], minimum * (1 - 1e-9));
                EXPECT_GE(m[k], scaled[i][k] * (1 - 1e-9));                     // never lowered
                EXPECT_LE(m[k], std::max(scaled[i][k], minimum) * (1 + 1e-9));  // raised no further
            }
        }
        // Symmetric output.
        for (const StabilizedMass& s : *r)
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    EXPECT_EQ(s.inertia.rows[size_t(a)][size_t(b)], s.inertia.rows[size_t(b)][size_t(a)]);
    }
}

TEST(RagdollStabilize, KnownTwoBodyChain) {
    // Parent 10 kg, child 2 kg: ratio 0.2 clamps to 0.8; weights 1 and 0.8 share the 12 kg.
    const std::vector<RagdollMass> bodies{{10, diagonal(1, 1, 1), -1}, {2, diagonal(0.3, 0.3, 0.3), 0}};
    auto r = stabilizeRagdollMasses(bodies);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR((*r)[0].mass, 12 / 1.8, 1e-12);
    EXPECT_NEAR((*r)[1].mass, 12 * 0.8 / 1.8, 1e-12);
    // Inertia scaled with the mass.
    EXPECT_NEAR((*r)[1].inertia.rows[0][0], 0.3 * (12 * 0.8 / 1.8) / 2, 1e-12);
    // Parent: own largest 1 * (12/1.8)/10 = 0.6667; child's largest 0.3 * 2.4 = 1.44 -> raised to min(1.333, 1.44).
    const double own = 1 * (12 / 1.8) / 10;
    const double child = 0.3 * (12 * 0.8 / 1.8) / 2;
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR((*r)[0].principal_moments[k], std::min(2 * own, child) > own ? std::min(2 * own, child) : own,
                    1e-12);
}

TEST(RagdollStabilize, RepeatingIsIdempotentWhereTheCapIsNotInForce) {
    for (uint64_t seed = 1; seed <= 20; ++seed) {
        SCOPED_TRACE(seed);
        std::mt19937_64 rng(seed);
        // Similar masses and inertias so that every descendant sum stays below twice the parent's own moment.
        std::vector<RagdollMass> bodies{{5, diagonal(1, 1.2, 1.5), -1},
                                        {5.5, diagonal(0.5, 0.6, 0.7), 0},
                                        {4.8, diagonal(0.4, 0.5, 0.6), 0},
                                        {4.5, diagonal(0.3, 0.3, 0.4), 1}};
        std::uniform_real_distribution<double> jitter(0.95, 1.05);
        for (RagdollMass& b : bodies)
            b.mass *= jitter(rng);
        auto once = stabilizeRagdollMasses(bodies);
        ASSERT_TRUE(once.ok());
        auto twice = stabilizeRagdollMasses(asInput(bodies, *once));
        ASSERT_TRUE(twice.ok());
        for (size_t i = 0; i < bodies.size(); ++i) {
            EXPECT_NEAR((*twice)[i].mass, (*once)[i].mass, 1e-12 * (*once)[i].mass);
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    EXPECT_NEAR((*twice)[i].inertia.rows[size_t(a)][size_t(b)],
                                (*once)[i].inertia.rows[size_t(a)][size_t(b)], 1e-12);
        }
    }
}

TEST(RagdollStabilize, MassRuleIsIdempotentAlways) {
    for (uint64_t seed = 1; seed <= 20; ++seed) {
        std::mt19937_64 rng(seed);
        const std::vector<RagdollMass> bodies = humanoid(rng);
        auto once = stabilizeRagdollMasses(bodies);
        ASSERT_TRUE(once.ok());
        auto twice = stabilizeRagdollMasses(asInput(bodies, *once));
        ASSERT_TRUE(twice.ok());
        for (size_t i = 0; i < bodies.size(); ++i)
            EXPECT_NEAR((*twice)[i].mass, (*once)[i].mass, 1e-12 * (*once)[i].mass);
    }
}

TEST(RagdollStabilize, ErrorsNameTheBody) {
    auto r = stabilizeRagdollMasses(std::vector<RagdollMass>{{1, diagonal(1, 1, 1), -1}, {0, diagonal(1, 1, 1), 0}});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, "bad-mass");
    EXPECT_EQ(r.error().where, "body 1");
    r = stabilizeRagdollMasses(std::vector<RagdollMass>{{1, diagonal(1, 1, 1), 5}});
    EXPECT_EQ(r.error().code, "bad-mass");
    r = stabilizeRagdollMasses(std::vector<RagdollMass>{{1, diagonal(1, 1, 1), 1}, {1, diagonal(1, 1, 1), 0}});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().what.find("cycle"), std::string::npos);
    Mat3 nan_inertia = diagonal(1, 1, 1);
    nan_inertia.rows[0][1] = std::nan("");
    r = stabilizeRagdollMasses(std::vector<RagdollMass>{{1, nan_inertia, -1}});
    EXPECT_EQ(r.error().code, "bad-mass");
    EXPECT_TRUE(stabilizeRagdollMasses(std::vector<RagdollMass>{}).ok());
}

}  // namespace
}  // namespace proxycook
