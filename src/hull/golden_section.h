// hull (internal): the golden-section step the primitive fits (primitive_fit.cpp) and the primitive distances
// (primitive_overlap.cpp) share. Not part of the stage's interface.
#pragma once

#include <cmath>

namespace proxycook::detail {

// A bracket [a, b] of a unimodal function with its two interior golden-section points x1 < x2 and their values.
// Each step keeps the side of the better point (v1 <= v2 keeps [a, x2]) and evaluates one new point, so the width
// shrinks by 0.618 per evaluation. Failure cases: none; f must be finite for the comparisons to mean anything.
struct GoldenBracket {
    double a = 0, b = 0, x1 = 0, x2 = 0, v1 = 0, v2 = 0;

    template <typename F>
    GoldenBracket(double lo, double hi, F& f) : a(lo), b(hi) {
        x1 = b - kRatio() * (b - a);
        x2 = a + kRatio() * (b - a);
        v1 = f(x1);
        v2 = f(x2);
    }
    template <typename F>
    void step(F& f) {
        if (v1 <= v2) {
            b = x2, x2 = x1, v2 = v1;
            x1 = b - kRatio() * (b - a);
            v1 = f(x1);
        } else {
            a = x1, x1 = x2, v1 = v2;
            x2 = a + kRatio() * (b - a);
            v2 = f(x2);
        }
    }
    static double kRatio() { return 0.5 * (std::sqrt(5.0) - 1); }
};

}  // namespace proxycook::detail
