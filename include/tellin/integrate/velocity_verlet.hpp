#pragma once
// Velocity Verlet (kick-drift-kick), second order, symplectic for
// conservative forces. Velocity-dependent contact forces are evaluated with
// the half-step velocity, as in LAMMPS and MercuryDPM. This is the scheme the
// paper uses for the swimmer's translation.
#include <tellin/integrate/concepts.hpp>

namespace tellin::integrate {

struct velocity_verlet {
    static constexpr const char* name = "velocity_verlet";
    static constexpr int order = 2;
    // the velocity-dependent forces see v(t + dt/2): half a step behind
    static constexpr real force_velocity_lag = real(0.5);
    static constexpr bool predicts_velocity = false;

    template <class X, class V, class A>
    static void begin(X& x, V& v, const A& a, real dt) {
        v += real(0.5) * dt * a;
        x += dt * v;
    }
    template <class V, class A>
    static void end(V& v, const A& a, real dt) {
        v += real(0.5) * dt * a;
    }
    template <class V, class A>
    static void begin_spin(V& w, const A& alpha, real dt) {
        w += real(0.5) * dt * alpha;
    }
    template <class V, class A>
    static void end_spin(V& w, const A& alpha, real dt) {
        w += real(0.5) * dt * alpha;
    }
};

static_assert(Integrator<velocity_verlet>);

}  // namespace tellin::integrate
