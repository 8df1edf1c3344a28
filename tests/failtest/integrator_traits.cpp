// An integrator must say what its forces see: a copy of velocity Verlet
// without force_velocity_lag is refused (the energy budget would otherwise
// undo a lag it does not know; integrate/concepts.hpp).
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/scene/scene.hpp>

struct verlet_copy {
    static constexpr const char* name = "verlet_copy";
    static constexpr int order = 2;
#ifndef TELLIN_FAILTEST_ERROR
    static constexpr tellin::real force_velocity_lag = 0.5;
#endif
    static constexpr bool predicts_velocity = false;
    template <class X, class V, class A>
    static void begin(X& x, V& v, const A& a, tellin::real dt) {
        tellin::integrate::velocity_verlet::begin(x, v, a, dt);
    }
    template <class V, class A>
    static void end(V& v, const A& a, tellin::real dt) {
        tellin::integrate::velocity_verlet::end(v, a, dt);
    }
    template <class V, class A>
    static void begin_spin(V& w, const A& a, tellin::real dt) {
        tellin::integrate::velocity_verlet::begin_spin(w, a, dt);
    }
    template <class V, class A>
    static void end_spin(V& w, const A& a, tellin::real dt) {
        tellin::integrate::velocity_verlet::end_spin(w, a, dt);
    }
};
using bed = tellin::scene<tellin::contact_model<tellin::plugins::hertz_viscoelastic>, verlet_copy>;
static_assert(sizeof(bed) > 0);
int main() {}
