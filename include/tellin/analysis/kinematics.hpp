#pragma once
// Swimmer kinematics (paper sections 3.3-3.4, figures 2a, 5a, 6, 7, 9).
//
//  - net displacement per cycle dy/L = (y(kT) - y((k-1)T)) / L, its mean and
//    cycle-to-cycle spread (sample standard deviation, the paper's error bars);
//  - retardation after each stroke (figure 6b, c): from the wing reversal at
//    t_rev (end of opening t = kT + T/2; end of closing t = (k+1)T) to the
//    first instant t* the swimmer's velocity has the sign of the new stroke
//    (closing pushes -y, opening +y):
//        dt_R = t* - t_rev,  dy_R = y(t*) - y(t_rev).
//    t* is the zero crossing of the linearly interpolated velocity samples
//    (sub-step accurate); y between samples is the cubic Hermite interpolant
//    of the y and ydot samples (exact for a velocity linear in t). If the
//    velocity already has the new sign at t_rev, dt_R = dy_R = 0.
//  - the coasting time (eq. 3.2)  T_c = m_s / (P_s L T),  P_s = rho phi0 g H0;
//    the paper uses one P_s L = 2.91 N/m for all cases (what its T_c/T values
//    imply, phi0 ~ 0.58 at H0 = 32.5 mm); hydrostatic_ps_l() gives the bed's
//    own value as the alternative.
// Time t is counted from the start of the stroke (the swimmer's series.h5).
#include <tellin/core/error.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

namespace tellin::analysis {

inline constexpr double paper_ps_l = 2.91;  // N/m

/// P_s L = rho phi0 g H0 L (N/m).
inline double hydrostatic_ps_l(double rho, double phi0, double h0, double length, double g = 9.81) {
    return rho * phi0 * g * h0 * length;
}
/// T_c = m_s / (P_s L T) (s), eq. (3.2).
inline double coasting_time(double mass, double period, double ps_l = paper_ps_l) { return mass / (ps_l * period); }
/// T_c / T.
inline double coasting_ratio(double mass, double period, double ps_l = paper_ps_l) {
    return coasting_time(mass, period, ps_l) / period;
}

struct mean_spread {
    double mean = 0, spread = 0;  // spread: sample standard deviation (0 for one value)
    std::size_t n = 0;
};
inline mean_spread summarise(const std::vector<double>& v) {
    mean_spread m;
    m.n = v.size();
    if (v.empty()) return m;
    for (double x : v) m.mean += x / double(v.size());
    if (v.size() > 1) {
        double s = 0;
        for (double x : v) s += (x - m.mean) * (x - m.mean);
        m.spread = std::sqrt(s / double(v.size() - 1));
    }
    return m;
}

/// Sampled trajectory y(t), ydot(t) (t increasing).
struct trajectory {
    const std::vector<double>& t;
    const std::vector<double>& y;
    const std::vector<double>& v;

    /// Index k with t[k] <= tt < t[k+1] (clamped to the ends).
    [[nodiscard]] std::size_t interval(double tt) const {
        if (t.size() < 2) fail("trajectory: need at least 2 samples");
        std::size_t lo = 0, hi = t.size() - 1;
        if (tt <= t[0]) return 0;
        if (tt >= t[hi]) return hi - 1;
        while (hi - lo > 1) {
            const std::size_t mid = (lo + hi) / 2;
            (t[mid] <= tt ? lo : hi) = mid;
        }
        return lo;
    }
    [[nodiscard]] double velocity(double tt) const {
        const std::size_t k = interval(tt);
        const double u = (tt - t[k]) / (t[k + 1] - t[k]);
        return v[k] + u * (v[k + 1] - v[k]);
    }
    /// Cubic Hermite interpolation of y with the sampled velocities.
    [[nodiscard]] double position(double tt) const {
        const std::size_t k = interval(tt);
        const double h = t[k + 1] - t[k], u = (tt - t[k]) / h;
        const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
        const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
        return h00 * y[k] + h10 * h * v[k] + h01 * y[k + 1] + h11 * h * v[k + 1];
    }
};

/// Net displacement of each whole cycle in units of L.
inline std::vector<double> cycle_displacements(const trajectory& tr, double period, double length) {
    std::vector<double> out;
    if (tr.t.size() < 2) return out;
    // the last sample may fall a fraction of a step short of k T
    for (int k = 1; k * period <= tr.t.back() + 1e-6 * period; ++k)
        out.push_back((tr.position(std::min(k * period, tr.t.back())) - tr.position((k - 1) * period)) / length);
    return out;
}

struct retardation {
    double t_reversal = 0;  // wing reversal
    double dt = 0;          // dt_R
    double dy = 0;          // dy_R (signed: > 0 after opening, < 0 after closing)
    bool found = false;     // false: the velocity never took the new sign in the samples
};

/// Retardation after a wing reversal at t_rev, into a stroke pushing the
/// swimmer towards sign(new_direction).
inline retardation retardation_after(const trajectory& tr, double t_rev, double new_direction) {
    retardation r;
    r.t_reversal = t_rev;
    const double s = new_direction > 0 ? 1.0 : -1.0;
    double ta = t_rev, va = tr.velocity(t_rev);
    if (s * va > 0) {
        r.found = true;
        return r;
    }
    for (std::size_t k = tr.interval(t_rev) + 1; k < tr.t.size(); ++k) {
        if (tr.t[k] <= t_rev) continue;
        const double vb = tr.v[k];
        if (s * vb > 0) {
            const double tz = ta + (tr.t[k] - ta) * va / (va - vb);  // va <= 0 < vb in the new direction
            r.dt = tz - t_rev;
            r.dy = tr.position(tz) - tr.position(t_rev);
            r.found = true;
            return r;
        }
        ta = tr.t[k];
        va = vb;
    }
    return r;
}

struct cycle_retardation {
    retardation after_opening, after_closing;  // i = o, c in the paper
};

/// Both retardations of every whole cycle in the samples (cycle k: opening
/// ends at kT + T/2, closing at (k + 1)T; the last one needs samples after it).
inline std::vector<cycle_retardation> retardations(const trajectory& tr, double period) {
    std::vector<cycle_retardation> out;
    for (int k = 0; (k + 1) * period < tr.t.back(); ++k)
        out.push_back({retardation_after(tr, (k + 0.5) * period, -1), retardation_after(tr, (k + 1) * period, +1)});
    return out;
}

}  // namespace tellin::analysis
