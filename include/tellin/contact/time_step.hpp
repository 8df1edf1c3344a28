#pragma once
// Time-step check.
//
// The binding time scale of a soft-sphere DEM step is the collision time of
// the smallest, lightest contact at the fastest relative speed in the scene
// (Hertz: t_c ~ v^{-1/5}, so slow contacts last longer). tellin takes
//
//     limit = safe_fraction * min(t_c(pair of smallest spheres), t_c(smallest sphere on a wall))
//
// with safe_fraction = 0.1 by default (ten or more steps per collision, the
// range swept by the work-precision study), at the characteristic speed
// v = max(impact speed given, fastest particle, fastest boundary or body
// point, v_floor = 0.1 m/s ~ sqrt(g d) for a settled millimetre bed).
// A second bound comes from the explicit viscous term (see viscous_limit).
// The Rayleigh time is reported but not enforced: the paper's own setting,
// dt = 1e-5 s at E = 1 MPa, is about 0.13 t_R for the smallest spheres, so a
// 0.1 t_R rule would wrongly refuse it, while at its fastest (omega L = 0.63
// m/s, T = 0.05 s) it is about 0.06 t_c.
#include <tellin/contact/concepts.hpp>
#include <tellin/core/error.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace tellin {

struct time_step_report {
    real dt = 0;
    real speed = 0;           // characteristic speed used (m/s)
    real collision_time = 0;  // smallest Hertz / law collision time (s)
    real rayleigh_time = std::numeric_limits<real>::quiet_NaN();
    real safe_fraction = 0.1;
    // The viscous term (eq. 2.2) is integrated explicitly: the update of the
    // relative velocity is stable only for gamma_n dt / m_eff < 2. tellin
    // keeps dt <= 0.5 m_eff / gamma_n(xi_max), a factor 4 inside. It binds
    // for stiff materials: gamma_n / k_lin = A_gamma is fixed while t_c
    // shrinks as E^{-2/5} (E = 1 GPa with table 1's A_gamma).
    real viscous_limit = std::numeric_limits<real>::infinity();
    [[nodiscard]] real limit() const { return std::min(safe_fraction * collision_time, viscous_limit); }
    [[nodiscard]] bool safe() const { return dt <= limit(); }
    [[nodiscard]] bool viscous_bound() const { return viscous_limit < safe_fraction * collision_time; }
};

/// Rayleigh time pi r sqrt(rho/G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)).
inline real rayleigh_time(real youngs, real poisson, real density, real radius) {
    const real shear = youngs / (2 * (1 + poisson));
    return std::numbers::pi * radius * std::sqrt(density / shear) / (real(0.1631) * poisson + real(0.8766));
}

inline constexpr real default_speed_floor = 0.1;  // m/s, ~ sqrt(g d) for d = 1 mm

template <ContactLaw Law>
time_step_report assess_time_step(const Law& law, real dt, real r_min, real m_min, real speed,
                                  real safe_fraction = 0.1) {
    time_step_report rep;
    rep.dt = dt;
    rep.speed = std::max(speed, default_speed_floor);
    rep.safe_fraction = safe_fraction;
    const real pair = law.collision_time(r_min / 2, m_min / 2, rep.speed);
    const real wall = law.collision_time(r_min, m_min, rep.speed);
    rep.collision_time = std::min(pair, wall);
    for (const auto& pm : {std::pair{r_min / 2, m_min / 2}, std::pair{r_min, m_min}}) {
        const real r = pm.first, m = pm.second;  // not a structured binding: clang 14 cannot use one in `requires`
        // deepest overlap of the impact: the law's own formula, else the
        // elastic estimate v t_c / pi (exact for a linear spring)
        real xi = rep.speed * law.collision_time(r, m, rep.speed) / std::numbers::pi;
        if constexpr (requires { law.max_overlap(r, m, rep.speed); }) xi = law.max_overlap(r, m, rep.speed);
        const real gamma = law.normal(xi, 0, r, m).damping;
        if (gamma > 0) rep.viscous_limit = std::min(rep.viscous_limit, real(0.5) * m / gamma);
    }
    if constexpr (requires {
                      law.params.youngs_modulus;
                      law.params.poisson_ratio;
                  }) {
        const real rho = m_min / (real(4.0 / 3.0) * std::numbers::pi * r_min * r_min * r_min);
        rep.rayleigh_time = rayleigh_time(law.params.youngs_modulus, law.params.poisson_ratio, rho, r_min);
    }
    return rep;
}

/// Throw unless dt is within the safe fraction (or `allow_unsafe`).
inline void enforce(const time_step_report& rep, bool allow_unsafe = false) {
    if (!(rep.dt > 0)) fail("time step dt = {} s must be > 0", rep.dt);
    if (!rep.safe() && !allow_unsafe) {
        if (rep.viscous_bound())
            fail(
                "time step {:.3e} s exceeds the viscous stability limit {:.3e} s (0.5 m_eff / gamma_n at the deepest "
                "overlap, {:.3g} m/s; collision time {:.3e} s); use a smaller dt or override explicitly",
                rep.dt, rep.limit(), rep.speed, rep.collision_time);
        fail(
            "time step {:.3e} s exceeds {} x collision time ({:.3e} s at {:.3g} m/s), i.e. the limit {:.3e} s "
            "(Rayleigh time {:.3e} s); use a smaller dt or override explicitly",
            rep.dt, rep.safe_fraction, rep.collision_time, rep.speed, rep.limit(), rep.rayleigh_time);
    }
}

}  // namespace tellin
