// mass: stabilised mass properties for a ragdoll (issue 15), after O. Strunk, "Stop my constraints from blowing
// up!" (Havok), as Jolt's RagdollSettings::Stabilize applies it. Iterative constraint solvers converge badly when a
// light body hangs between heavy ones or a parent spins far more easily than the children it drags along; the two
// rules below trade exact mass properties for a well-conditioned chain.
//
// The rules, per chain (a root body and every body below it, i.e. one connected tree of the body hierarchy):
// 1. Mass ratios. Walking from the root (breadth first), each body gets a weight: the root 1, a child its parent's
//    weight times clamp(m_child / m_parent, 0.8, 1.2) (the ORIGINAL masses' ratio). The weights are then scaled so
//    they sum to the chain's original total mass: the chain weighs what it weighed, and every parent/child mass
//    ratio lies in [0.8, 1.2]. Each inertia tensor is scaled by its body's new/old mass (same shape, new density).
// 2. Inertia. With each body's principal moments after step 1 (I_max its largest), S(b) = the sum, over b's
//    children c, of I_max(c) + S(c) (so every descendant's largest moment counts once). A body with children gets
//    every principal moment raised to at least min(2 * I_max(b), S(b)), about its own principal axes (the axes are
//    kept; a moment already above stays). Leaves are unchanged.
// A single-body chain (a root without children) is left exactly as it was.
//
// Repeating the call: step 1 is idempotent (the ratios are already inside the bounds; equal up to rounding) and so
// is step 2 when S(b) <= 2 * I_max(b); where the 2x cap was in force a second call raises the moments again (the
// cap bounds each application, as in Jolt). Callers apply it once, to the exact mass properties.
#pragma once

#include <span>
#include <vector>

#include "common/geometry.h"
#include "common/result.h"
#include "mass/mass.h"

namespace proxycook {

struct RagdollMass {
    double mass = 0;  // kg, > 0 and finite
    Mat3 inertia;     // about the body's centre of mass, kg·units^2, symmetric positive (semi-)definite
    int parent = -1;  // index of the parent body in the same array, -1 for a root; parents need not come first
};

struct StabilizedMass {
    double mass = 0;             // kg
    Mat3 inertia;                // same frame as the input's
    Vec3 principal_moments;      // ascending (diagonalizeInertia)
    Quat principal_orientation;  // principal axes -> the input frame
};

// Errors: InvalidInput (code "bad-mass") for a mass that is not positive and finite, an inertia with a non-finite
// entry, a parent index out of range or a parent cycle (naming the body index).
Result<std::vector<StabilizedMass>> stabilizeRagdollMasses(std::span<const RagdollMass> bodies);

}  // namespace proxycook
