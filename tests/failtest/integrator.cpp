// A scene's second argument must be an Integrator: a type with the right
// name but no spin update is refused.
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/scene/scene.hpp>

struct euler_without_spins {
    static constexpr const char* name = "euler";
    static constexpr int order = 1;
    static constexpr tellin::real force_velocity_lag = 0;
    static constexpr bool predicts_velocity = false;
    template <class X, class V, class A>
    static void begin(X& x, V& v, const A& a, tellin::real dt) { x += dt * v; v += dt * a; }
    template <class V, class A>
    static void end(V&, const A&, tellin::real) {}
#ifndef TELLIN_FAILTEST_ERROR
    template <class V, class A>
    static void begin_spin(V& w, const A& a, tellin::real dt) { w += dt * a; }
    template <class V, class A>
    static void end_spin(V&, const A&, tellin::real) {}
#endif
};
using bed = tellin::scene<tellin::contact_model<tellin::plugins::hertz_viscoelastic>, euler_without_spins>;
static_assert(sizeof(bed) > 0);
int main() {}
