#pragma once
// Semi-implicit (symplectic) Euler: v += a dt, then x += v dt. First order
// and the cheapest scheme; kept as the comparison point for the
// accuracy-against-cost study.
#include <tellin/integrate/concepts.hpp>

namespace tellin::integrate {

struct symplectic_euler {
    static constexpr const char* name = "symplectic_euler";
    static constexpr int order = 1;

    template <class X, class V, class A>
    static void begin(X& x, V& v, const A& a, real dt) {
        v += dt * a;
        x += dt * v;
    }
    template <class V, class A>
    static void end(V&, const A&, real) {}
    template <class V, class A>
    static void begin_spin(V& w, const A& alpha, real dt) {
        w += dt * alpha;
    }
    template <class V, class A>
    static void end_spin(V&, const A&, real) {}
};

static_assert(Integrator<symplectic_euler>);

}  // namespace tellin::integrate
