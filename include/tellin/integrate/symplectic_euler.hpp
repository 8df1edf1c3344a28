#pragma once
// Semi-implicit (symplectic) Euler: v += a dt, then x += v dt, forces at the
// new x with the new v. Note: this is kick-drift leapfrog, so its positions
// are those of velocity Verlet started from v(0) + a(0) dt/2: the stored
// velocity is the half-step one, and the trajectory error against a given
// v(0) is first order (tests/unit/test_bodies.cpp). Kept as the simplest
// comparison point; velocity_verlet_predictor is the scheme that differs in
// accuracy for damped contacts.
#include <tellin/integrate/concepts.hpp>

namespace tellin::integrate {

struct symplectic_euler {
    static constexpr const char* name = "symplectic_euler";
    static constexpr int order = 1;
    // forces are evaluated with the velocity of their own time
    static constexpr real force_velocity_lag = real(0);
    static constexpr bool predicts_velocity = false;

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
