#pragma once
// Independent answers for the oblique impact of an elastic sphere on a wall
// with Coulomb friction (used by examples/verification/oblique.cpp and
// tests/verification/test_oblique.cpp; docs/verification/oblique.md).
//
// Notation: incidence angle theta from the normal, incident centre velocity
// v_n = v cos(theta) (towards the wall), v_t = v sin(theta); omega is the
// spin about n x t (> 0 = forward rolling), V_s = v_t - R omega the
// tangential velocity of the contact point; primes are rebound values.
// Solid sphere: I = (2/5) m R^2, so an impulse J_t along -t changes
// v_t by -J_t/m, omega by +(5/2) J_t/(m R) and V_s by -(7/2) J_t/m.
//
// 1. Gross sliding (Maw, Barber & Fawcett 1976; Thornton et al. 2011):
//    the contact slides throughout, J_t = mu J_n = mu (1 + e_n) m v_n, so
//        v_t'/v_t = 1 - (1 + e_n) mu / tan(theta),
//        omega'   = (5/2) (v_t - v_t') / R.
//    It holds while V_s' >= 0, i.e. tan(theta) >= (7/2) mu (1 + e_n)
//    (70.3 deg for mu = 0.4, e_n = 1); with tangential compliance the
//    sphere may also slide throughout a little below that (see oblique.md).
// 2. Rigid-body Coulomb theory below that angle (no tangential
//    compliance): the contact point stops, V_s' = 0 (rolling), so
//        v_t'/v_t = 5/7,  omega' R / v_t = 5/7.
// 3. Normalised angles (Maw et al.; Thornton, Cummins & Cleary 2011) with
//    the engine's own tangential-to-normal stiffness ratio in place of
//    Mindlin's 2 (1 - nu) / (2 - nu):
//        kappa = k_t / k_n = (4/3) E* sqrt(R xi) / (E* sqrt(R xi)) = 4/3
//    (eq. 2.4 over the tangent stiffness dF_n/dxi of eq. 2.1), and
//        psi1 = kappa tan(theta) / (mu (1 + e_n)),
//        psi2 = kappa V_s' / (mu (1 + e_n) v_n).
//    Gross sliding is psi2 = psi1 - (7/2) kappa.
// 4. For the stick-slip range, where no closed form for this law is
//    derived here, contact_ode() integrates the engine's law written out
//    from the paper's equations, in one dimension along t, with classical
//    RK4 at t_c/20000 and the Coulomb cap as a projection of the spring:
//        F_n   = max(F_el, 0),  F_el = (2/3) E* sqrt(R) xi^{3/2}           (2.1)
//        F_t   = -k_t delta,    k_t = (4/3) E* sqrt(R xi)                   (2.4)
//        |F_t| <= mu F_n  <=>  |delta| <= mu F_n / k_t = mu xi / 2          (2.3)
//        d delta/dt = V_s,  V_s = v_t - (R - xi) omega
//        m dv_t/dt = F_t,   I d omega/dt = -(R - xi) F_t
//    (A_gamma = 0, so gamma_t = gamma_n = 0, eq. 2.5). The arm R - xi is the
//    engine's (contact point on the wall). This checks the scene's
//    implementation (history, truncation, torque, rotation coupling), not
//    the law itself.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace oblique {

inline constexpr double pi = std::numbers::pi;
inline constexpr double kappa_engine = 4.0 / 3.0;  // k_t / (dF_n/dxi) of eqs. (2.4), (2.1)
inline double kappa_mindlin(double nu) { return 2 * (1 - nu) / (2 - nu); }

struct rebound {
    double vt_ratio;    // v_t' / v_t
    double spin_norm;   // omega' R / v_t
    double vs_ratio;    // V_s' / V_s (= v_t'/v_t - spin_norm without initial spin)
    double en = 1;      // -v_n'/v_n
};

/// 1. Gross sliding throughout (valid for tan(theta) >= 3.5 mu (1 + e_n)).
inline rebound gross_sliding(double theta_deg, double mu, double en = 1) {
    const double th = theta_deg * pi / 180;
    const double vt = 1 - (1 + en) * mu / std::tan(th);
    const double w = 2.5 * (1 - vt);
    return {vt, w, vt - w, en};
}

/// Whether the rigid-body theory predicts sliding throughout.
inline bool slides_throughout(double theta_deg, double mu, double en = 1) {
    return std::tan(theta_deg * pi / 180) >= 3.5 * mu * (1 + en);
}

/// 1 + 2: the rigid-body Coulomb theory (rolling at the end below the threshold).
inline rebound rigid_body(double theta_deg, double mu, double en = 1) {
    if (slides_throughout(theta_deg, mu, en)) return gross_sliding(theta_deg, mu, en);
    return {5.0 / 7.0, 5.0 / 7.0, 0, en};
}

/// 3. Normalised incidence angle psi1 for a stiffness ratio kappa.
inline double psi1(double theta_deg, double mu, double kappa = kappa_engine, double en = 1) {
    return kappa * std::tan(theta_deg * pi / 180) / (mu * (1 + en));
}
/// psi2 from V_s'/v_n.
inline double psi2(double vs_out_over_vn, double mu, double kappa = kappa_engine, double en = 1) {
    return kappa * vs_out_over_vn / (mu * (1 + en));
}

/// 4. The engine's elastic law integrated in 1-D (see the header comment).
struct ode_parameters {
    double youngs = 1e6, poisson = 0.34, density = 1050, radius = 0.5e-3;
    double steps_per_collision = 20000;
};

inline rebound contact_ode(double speed, double theta_deg, double mu, const ode_parameters& p = {}) {
    const double R = p.radius, m = p.density * 4.0 / 3.0 * pi * R * R * R, I = 0.4 * m * R * R;
    const double es = p.youngs / (1 - p.poisson * p.poisson);
    const double th = theta_deg * pi / 180;
    const double vn = speed * std::cos(th), vt0 = speed * std::sin(th);
    // Hertz collision time at vn (exact constant 2 sqrt(pi) Gamma(7/5)/Gamma(9/10)), for the step only
    const double k = 2.0 / 3.0 * es * std::sqrt(R);
    const double xi_max = std::pow(5 * m * vn * vn / (4 * k), 0.4);
    const double tc = 2 * std::sqrt(pi) * std::tgamma(1.4) / std::tgamma(0.9) * xi_max / vn;
    const double h = tc / p.steps_per_collision;

    struct state {
        double xi, u, vt, w, delta;  // overlap, d xi/dt, centre tangential velocity, spin, spring
    };
    auto cap = [&](double xi) { return xi > 0 ? mu * xi / 2 : 0.0; };  // mu F_n / k_t
    auto deriv = [&](const state& s) {
        const double x = std::max(s.xi, 0.0);
        const double fn = k * x * std::sqrt(x);
        const double kt = 4.0 / 3.0 * es * std::sqrt(R * x);
        const double ft = std::clamp(-kt * s.delta, -mu * fn, mu * fn);
        const double arm = R - x;
        return state{s.u, -fn / m, ft / m, -arm * ft / I, s.vt - arm * s.w};
    };
    auto axpy = [](const state& a, double c, const state& b) {
        return state{a.xi + c * b.xi, a.u + c * b.u, a.vt + c * b.vt, a.w + c * b.w, a.delta + c * b.delta};
    };
    state s{0, vn, vt0, 0, 0};
    for (long it = 0; it < long(100 * p.steps_per_collision); ++it) {
        const state k1 = deriv(s), k2 = deriv(axpy(s, h / 2, k1)), k3 = deriv(axpy(s, h / 2, k2)),
                    k4 = deriv(axpy(s, h, k3));
        state n = s;
        n.xi += h / 6 * (k1.xi + 2 * k2.xi + 2 * k3.xi + k4.xi);
        n.u += h / 6 * (k1.u + 2 * k2.u + 2 * k3.u + k4.u);
        n.vt += h / 6 * (k1.vt + 2 * k2.vt + 2 * k3.vt + k4.vt);
        n.w += h / 6 * (k1.w + 2 * k2.w + 2 * k3.w + k4.w);
        n.delta += h / 6 * (k1.delta + 2 * k2.delta + 2 * k3.delta + k4.delta);
        n.delta = std::clamp(n.delta, -cap(n.xi), cap(n.xi));  // Coulomb cap, eq. (2.3)
        if (n.xi <= 0 && it > 0) {
            const double f = s.xi / (s.xi - n.xi);  // linear crossing, as in the scene measurement
            const double vt = s.vt + f * (n.vt - s.vt), w = s.w + f * (n.w - s.w), u = s.u + f * (n.u - s.u);
            return {vt / vt0, w * R / vt0, (vt - R * w) / vt0, -u / vn};
        }
        s = n;
    }
    throw std::runtime_error("oblique::contact_ode: the contact did not end");
}

}  // namespace oblique
