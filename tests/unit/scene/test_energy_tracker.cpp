// scene/energy_tracker.hpp alone (no scene): the velocities of the force's
// time for a lagging and a predicting integrator, and the sums into the
// budget.
#include <doctest/doctest.h>
#include <tellin/integrate/symplectic_euler.hpp>
#include <tellin/integrate/velocity_verlet.hpp>
#include <tellin/integrate/velocity_verlet_predictor.hpp>
#include <tellin/particles/store.hpp>
#include <tellin/scene/energy_tracker.hpp>

#include <array>
#include <vector>

#include "support.hpp"

using namespace tellin;

namespace {

// One particle in the state velocity Verlet leaves at an evaluation: x(t + dt)
// and the half-step velocity v(t + dt/2) = v(t) + a(t) dt/2 in the store,
// the last evaluation's force f(t) in P.f.
particle_store<true> half_stepped(const vec3& v_t, const vec3& f_t, const vec3& w_t, const vec3& t_t, real dt) {
    particle_store<true> P;
    P.add(vec3::Zero(), v_t, 0.5e-3, test::rho);
    P.f[0] = f_t;
    P.rot.t[0] = t_t;
    P.rot.w[0] = w_t;
    integrate::velocity_verlet::begin_spin(P.rot.w[0], vec3(t_t * P.rot.inv_inertia[0]), dt);
    vec3 x = P.x[0];
    integrate::velocity_verlet::begin(x, P.v[0], vec3(f_t * P.inv_mass[0]), dt);
    return P;
}

}  // namespace

TEST_CASE("energy_tracker: velocity Verlet's powers use v(t + dt/2) + a(t) dt/2, not the half-step velocity") {
    const real dt = 1e-5;
    const vec3 v_t(0.1, -0.2, 0.05), f_t(1e-4, 3e-4, -2e-4), w_t(3, 0, -1), t_t(1e-8, -2e-8, 0);
    auto P = half_stepped(v_t, f_t, w_t, t_t, dt);
    energy_tracker<integrate::velocity_verlet, true> tracker;
    static_assert(decltype(tracker)::lag == real(0.5));
    tracker.begin_evaluation(P);
    P.f[0] = vec3(9, 9, 9);  // the new evaluation overwrites the loads
    P.rot.t[0] = vec3(9, 9, 9);
    // the force's time is t + dt: the full step's kick with a(t), as if the force were constant
    const vec3 v_expected = v_t + dt * f_t * P.inv_mass[0];
    const vec3 w_expected = w_t + dt * t_t * P.rot.inv_inertia[0];
    CHECK((tracker.velocity(P, P.v.data(), 0, dt) - v_expected).norm() < 1e-15 * v_expected.norm());
    CHECK((tracker.spin(P, P.rot.w.data(), 0, dt) - w_expected).norm() < 1e-14 * w_expected.norm());
    // the velocity the contact laws saw lags by half a kick
    CHECK((P.v[0] - v_expected).norm() > 1e-3 * (dt * f_t * P.inv_mass[0]).norm());
}

TEST_CASE("energy_tracker: schemes without lag sample the velocities their forces see") {
    const real dt = 1e-5;
    auto P = half_stepped(vec3(0.1, 0, 0), vec3(1e-4, 0, 0), vec3(1, 2, 3), vec3(0, 0, 1e-8), dt);
    const std::vector<vec3> seen_v{vec3(7, 8, 9)}, seen_w{vec3(-1, -2, -3)};
    energy_tracker<integrate::velocity_verlet_predictor, true> predictor;
    predictor.begin_evaluation(P);
    CHECK(predictor.velocity(P, seen_v.data(), 0, dt) == seen_v[0]);
    CHECK(predictor.spin(P, seen_w.data(), 0, dt) == seen_w[0]);
    energy_tracker<integrate::symplectic_euler, false> euler;
    particle_store<false> Q;
    Q.add(vec3::Zero(), vec3(0.3, 0, 0), 0.5e-3, test::rho);
    euler.begin_evaluation(Q);
    CHECK(euler.velocity(Q, seen_v.data(), 0, dt) == seen_v[0]);
    CHECK(euler.spin(Q, nullptr, 0, dt) == vec3::Zero());  // no rotation: no spin is read
}

TEST_CASE("energy_tracker: an evaluation's terms reach the budget, the stored tangential energy as a state") {
    energy_tracker<integrate::velocity_verlet, false> tracker;
    tracker.reset_pair_terms(3);
    *tracker.pair_terms_at(0) = {1, 2, 3};
    *tracker.pair_terms_at(1) = {10, 20, 30};  // a pair another process counts
    *tracker.pair_terms_at(2) = {100, 200, 300};
    std::array<real, 4> sums{};
    tracker.add_pair_terms(sums, [](std::size_t k) { return k != 1; });
    const std::vector<std::array<real, 4>> wall{{0.5, 0.25, 4, -1}};
    decltype(tracker)::add_boundary_terms(sums, wall);
    CHECK(sums == std::array<real, 4>{101.5, 202.25, 307, -1});
    energy_budget budget;
    decltype(tracker)::add_evaluation(budget, sums);
    CHECK(budget.dissipated_normal == 101.5);
    CHECK(budget.tangential_stored == 307);
    CHECK(budget.dissipated_tangential == 202.25 - 307);  // the work went into the springs first
    CHECK(budget.prescribed_work == -1);
    // a second evaluation whose springs give back 7: that much less is dissipated
    decltype(tracker)::add_evaluation(budget, {0, 0, 300, 0});
    CHECK(budget.tangential_stored == 300);
    CHECK(budget.dissipated_tangential == 202.25 - 307 + 7);
    // the terms are zeroed for the next pass
    tracker.reset_pair_terms(1);
    std::array<real, 4> again{};
    tracker.add_pair_terms(again, [](std::size_t) { return true; });
    CHECK(again == std::array<real, 4>{});
}
