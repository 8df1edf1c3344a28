#pragma once
// Restitution of an isolated head-on impact under any ContactLaw, and the
// inverse for the Hertz viscoelastic law: A_gamma from a restitution
// coefficient at a given impact speed.
//
// The impact ODE m xi'' = -F_n(xi, xi'), xi(0) = 0, xi'(0) = v, is integrated
// with classical RK4 in time steps of t_c / steps; the contact ends when xi
// returns to 0 (the crossing is located by linear interpolation) and
// e = -xi'(end) / v. With the attractive-force clamp the sphere may leave the
// contact force-free before xi = 0; the ODE then coasts at constant speed,
// which is exactly what the clamp implies.
//
// Note (paper table 1): with eqs. (2.1)-(2.2), A_gamma = 1.63e-5 s gives
// e = 0.849 (sphere-sphere, d = 1 mm) and 0.867 (sphere-wall) at 4 mm/s, not
// the 0.7 the paper's text states; tellin uses the table's A_gamma.
#include <tellin/contact/concepts.hpp>
#include <tellin/core/error.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>

#include <cmath>

namespace tellin {

struct impact_result {
    real restitution = 0;
    real duration = 0;
    real max_overlap = 0;
    real max_force = 0;
};

template <ContactLaw Law>
impact_result simulate_head_on(const Law& law, real r_eff, real m_eff, real v, int steps = 20000) {
    require_positive("impact speed", v);
    const real tc = law.collision_time(r_eff, m_eff, v);
    const real h = tc / steps;
    auto acc = [&](real xi, real u) { return xi > 0 ? -law.normal(xi, u, r_eff, m_eff).total / m_eff : real(0); };
    real xi = 0, u = v, t = 0;
    impact_result out;
    for (int it = 0; it < 100 * steps; ++it) {
        const real k1x = u, k1u = acc(xi, u);
        const real k2x = u + h / 2 * k1u, k2u = acc(xi + h / 2 * k1x, u + h / 2 * k1u);
        const real k3x = u + h / 2 * k2u, k3u = acc(xi + h / 2 * k2x, u + h / 2 * k2u);
        const real k4x = u + h * k3u, k4u = acc(xi + h * k3x, u + h * k3u);
        const real xn = xi + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        const real un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
        if (xn <= 0 && it > 0) {
            const real frac = xi / (xi - xn);
            out.duration = t + frac * h;
            out.restitution = -(u + frac * (un - u)) / v;
            return out;
        }
        xi = xn;
        u = un;
        t += h;
        out.max_overlap = std::max(out.max_overlap, xi);
        out.max_force = std::max(out.max_force, law.normal(xi, u, r_eff, m_eff).total);
    }
    throw error("simulate_head_on: contact did not end within 100 collision times");
}

/// A_gamma (s) that gives restitution e at impact speed v for the Hertz
/// viscoelastic law with the given E, nu (bisection on the monotone e(A)).
inline real dissipation_for_restitution(real e, real v, real r_eff, real m_eff,
                                        plugins::hertz_viscoelastic::parameters p = {}) {
    require_range("restitution", e, 1e-3, 1.0);
    real lo = 0, hi = 1e-6;
    auto rest = [&](real a) {
        p.dissipation = a;
        return simulate_head_on(plugins::hertz_viscoelastic(p), r_eff, m_eff, v, 4000).restitution;
    };
    while (rest(hi) > e) {
        hi *= 2;
        if (hi > 1) fail("no A_gamma below 1 s gives restitution {} at {} m/s", e, v);
    }
    for (int it = 0; it < 60; ++it) {
        const real mid = 0.5 * (lo + hi);
        (rest(mid) > e ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace tellin
