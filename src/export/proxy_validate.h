// export: the invariants of a collision-proxy document (what `proxycook validate` checks), beside the format's
// writer and reader (export/proxy.h). Pure: a document in, its problems out; nothing is read or written.
#pragma once

#include <string>
#include <vector>

#include "export/proxy.h"

namespace proxycook {

struct ValidationProblem {
    std::string where;  // JSON pointer into the proxy file
    std::string what;
};

// The invariants every proxy file keeps: each shape passes checkHull (convex, planar faces, unit outward planes,
// closed), metricStretch is symmetric positive definite with metresPerUnit = det^(1/3), every mass is the recorded
// density (settings.density, or settings.totalMass spread over the bodies' volumeM3) × volumeM3, the mass recomputed
// from the shape mapped by metricStretch at that density equals the stored one (volumeUnits3, volumeM3, centre,
// inertia; relative 1e-9),
// principal moments ascending and consistent with the orientation, parents acyclic, disabled pairs valid; for a
// ragdoll (--bodies ragdoll) one joint per body with a parent, between the two, limits in range and covering what the
// animations showed (exactly observed + limitMargin when recorded), default limits as recorded, and the stabilised
// masses keeping each chain's total with parent/child ratios in [0.8, 1.2] and parents' moments raised as
// mass/ragdoll_stabilize.h says.
std::vector<ValidationProblem> validateProxyDocument(const ProxyDocument& document);

}  // namespace proxycook
