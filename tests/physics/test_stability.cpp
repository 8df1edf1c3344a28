// Numerical stability on stiff and extreme cases (issue "Verification",
// items 3-4): the time-step check's proposal is stable, twice its limit is
// refused, and extreme speeds and overlaps stay bounded.
#include <doctest/doctest.h>
#include <tellin/particles/insertion.hpp>
#include <tellin/scene/scene.hpp>

#include "support.hpp"

using namespace tellin;

namespace {
using frictional_bed = scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>>;

/// 300 spheres inserted loosely in a 6 mm box, to settle under gravity; dt = the check's proposal.
void settled_bed(frictional_bed& s, real youngs) {
    s.law = plugins::hertz_viscoelastic({.youngs_modulus = youngs});
    const aabb box{vec3::Zero(), vec3(6e-3, 6e-3, 12e-3)};
    s.config.domain = {vec3::Constant(-1e-3), vec3(7e-3, 7e-3, 14e-3)};
    s.walls = boundary::box_container(box);
    polydisperse_spheres gen({.seed = 21});
    insert_random(s.particles, gen, box, 300);
    s.config.dt = 1;  // replaced by the proposal below
    s.config.dt = s.time_step().limit();
}

real mechanical_energy(const frictional_bed& s) { return s.kinetic_energy() + s.potential_energy() + s.elastic_energy(); }

/// Run for `duration` s; false on a non-finite state or an energy rise.
bool stays_stable(frictional_bed& s, real duration, real& worst_rise) {
    const std::uint64_t steps = std::uint64_t(duration / s.config.dt);
    real e_prev = mechanical_energy(s);
    const real scale = std::abs(s.potential_energy()) + 1e-30;
    worst_rise = 0;
    try {
        for (std::uint64_t k = 0; k < steps; k += 200) {
            s.run(200);
            const real e = mechanical_energy(s);
            if (!std::isfinite(e)) return false;
            worst_rise = std::max(worst_rise, (e - e_prev) / scale);
            e_prev = std::min(e_prev, e);
        }
    } catch (const tellin::error&) {
        return false;  // non-finite state detected by the engine
    }
    return s.removed_outside == 0 && worst_rise < 1e-6;
}
}  // namespace

TEST_CASE("stiff beds settling: E x 10, 100, 1000 stable at the proposed step, 2x the limit refused") {
    for (real factor : {10.0, 100.0, 1000.0}) {
        frictional_bed s;
        settled_bed(s, 1e6 * factor);
        const real dt = s.config.dt;
        real rise = 0;
        s.initialize();
        const bool stable = stays_stable(s, 0.06, rise);
        MESSAGE("E = " << factor << " MPa: proposed dt = " << dt << " s, stable " << stable << ", worst energy rise "
                       << rise << " (of |PE|), KE at end " << s.kinetic_energy() << " J");
        CHECK(stable);
        frictional_bed t;
        settled_bed(t, 1e6 * factor);
        t.config.dt = 2 * t.time_step().limit();
        CHECK_THROWS_WITH_AS(t.initialize(), doctest::Contains("exceeds"), input_error);
    }
}

TEST_CASE("largest stable step: how far beyond the check's limit a bed settling under gravity survives") {
    // Informative: the check's limit against the step at which the bed first
    // goes unstable (energy rise or NaN), for each stiffness.
    for (real factor : {1.0, 10.0, 100.0, 1000.0}) {
        real largest = 0;
        for (real mult : {1.0, 1.5, 2.0, 3.0, 4.0, 8.0}) {
            frictional_bed s;
            settled_bed(s, 1e6 * factor);
            s.run(0);
            s.config.dt *= mult;
            s.config.allow_unsafe_dt = true;
            real rise = 0;
            s.initialize();
            if (!stays_stable(s, 0.02, rise)) break;
            largest = mult;
        }
        MESSAGE("E = " << factor << " MPa: bed settling under gravity stable up to " << largest << " x the check's limit (tested 1, 1.5, 2, 3, 4, 8)");
        CHECK(largest >= 1);
    }
}

TEST_CASE("impact at 1 m/s stays bounded") {
    scene<contact_model<plugins::hertz_viscoelastic>, integrate::velocity_verlet, field::no_field> s;
    const real r = 0.5e-3, v = 1.0;
    s.config.domain = test::big_domain();
    s.particles.add(vec3(-r - 1e-6, 0, 0), vec3(v / 2, 0, 0), r, test::rho);
    s.particles.add(vec3(r + 1e-6, 0, 0), vec3(-v / 2, 0, 0), r, test::rho);
    s.config.characteristic_speed = v;
    s.config.dt = s.time_step().limit();
    real max_overlap = 0;
    for (int k = 0; k < 400; ++k) {
        s.step();
        max_overlap = std::max(max_overlap, 2 * r - (s.particles.x[0] - s.particles.x[1]).norm());
    }
    const real e = (s.particles.v[1].x() - s.particles.v[0].x()) / v;
    MESSAGE("1 m/s, dt = " << s.config.dt << " s: e = " << e << ", max overlap " << max_overlap / r << " R");
    CHECK(e > 0);
    CHECK(e < 1);
    CHECK(max_overlap < 0.25 * r);
}

TEST_CASE("spheres inserted with 10 % overlaps: bounded repulsion, no explosion") {
    scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>> s;
    const aabb box{vec3::Zero(), vec3::Constant(6e-3)};
    s.config.domain = {vec3::Constant(-1e-3), vec3(7e-3, 7e-3, 20e-3)};
    s.walls = boundary::box_container(box);
    // a simple-cubic block whose neighbours overlap by 10 % of the radius
    const real r = 0.5e-3, spacing = 2 * r - 0.1 * r;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
            for (int k = 0; k < 5; ++k) s.particles.add(vec3(1e-3 + i * spacing, 1e-3 + j * spacing, r + k * spacing), vec3::Zero(), r, test::rho);
    s.initialize();
    // energy bound: no particle can gain more than the stored elastic energy plus the fall
    const real e0 = s.elastic_energy() + s.potential_energy() - s.potential_energy() * 0;  // stored at t = 0
    const real v_bound = std::sqrt(2 * (s.elastic_energy() + test::sphere_mass(r) * 9.81 * 6e-3) / test::sphere_mass(r));
    real v_max = 0;
    for (int k = 0; k < 2000; ++k) {
        s.step();
        for (const auto& v : s.particles.v) v_max = std::max(v_max, v.norm());
    }
    MESSAGE("stored elastic energy " << e0 << " J; max speed " << v_max << " m/s (bound " << v_bound << " m/s)");
    CHECK(std::isfinite(v_max));
    CHECK(v_max < v_bound);
    CHECK(s.removed_outside == 0);
}
