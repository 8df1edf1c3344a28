// integrate/: each scheme converges at its stated order; the predictor keeps second order with damping.
#include <doctest/doctest.h>
#include <tellin/integrate/symplectic_euler.hpp>
#include <tellin/integrate/velocity_verlet_predictor.hpp>
#include <tellin/scene/scene.hpp>

#include "support.hpp"

using namespace tellin;

namespace {
// A sphere oscillating on a wall under gravity, always in contact (elastic
// Hertz, smooth force): its height after 3 ms, a smooth function of dt.
template <class Integrator>
real height_after(real dt, real dissipation = 0) {
    scene<contact_model<plugins::hertz_viscoelastic>, Integrator, field::gravity> s;
    s.law = plugins::hertz_viscoelastic({.dissipation = dissipation});
    const real r = 0.5e-3;
    s.config.domain = test::big_domain();
    s.walls = {boundary::plane(vec3::Zero(), vec3::UnitZ(), "floor")};
    s.particles.add(vec3(0, 0, r - 1e-6), vec3(0, 0, 1e-3), r, test::rho);
    s.config.dt = dt;
    s.run(std::uint64_t(std::llround(3e-3 / dt)));
    return s.particles.x[0].z();
}
}  // namespace

TEST_CASE_TEMPLATE("integrators converge at their stated order", I, integrate::velocity_verlet,
                   integrate::symplectic_euler, integrate::velocity_verlet_predictor) {
    const real dt = 2e-6;
    const real ref = height_after<I>(dt / 64);
    const real e1 = std::abs(height_after<I>(dt) - ref), e2 = std::abs(height_after<I>(dt / 2) - ref),
               e3 = std::abs(height_after<I>(dt / 4) - ref);
    const real order = 0.5 * std::log2(e1 / e3);
    MESSAGE(std::string(I::name) << ": height error " << e1 << " / " << e2 << " / " << e3
                                 << " at dt = 2, 1, 0.5 us; observed order " << order);
    CHECK(order > I::order - 0.3);
    CHECK(order < I::order + 0.3);
}

TEST_CASE("damped contact (eq. 2.2): velocity Verlet drops to first order, the predictor keeps second") {
    const real dt = 2e-6, a = 1.63e-5 * 10;  // strong damping makes the lag visible
    auto order_of = [&](auto tag) {
        using I = decltype(tag);
        const real ref = height_after<I>(dt / 64, a);
        const real e1 = std::abs(height_after<I>(dt, a) - ref), e3 = std::abs(height_after<I>(dt / 4, a) - ref);
        return 0.5 * std::log2(e1 / e3);
    };
    const real vv = order_of(integrate::velocity_verlet{}), pred = order_of(integrate::velocity_verlet_predictor{});
    MESSAGE("damped sphere on a wall: observed order velocity_verlet " << vv << ", velocity_verlet_predictor " << pred);
    CHECK(vv < 1.6);
    CHECK(pred > 1.8);
    CHECK(pred > vv + 0.4);
}
