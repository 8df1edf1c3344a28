// Work-precision study at contact level (docs/verification/work_precision.md).
//
// For each integrator policy (velocity_verlet, symplectic_euler, velocity_verlet_predictor) and time
// steps dt = t_c / N, N from 10 to 400 (17 values, log-spaced), a
// viscoelastic Hertz sphere-sphere impact (eqs. 2.1-2.2, paper table 1:
// d = 1 mm, rho = 1050 kg/m^3, E = 1 MPa, nu = 0.34, A_gamma = 1.63e-5 s) at
// 0.4, 4, 40 and 400 mm/s is run in a real frictionless tellin scene
// (probe/collision.hpp) and compared with a converged reference:
// tellin::simulate_head_on (classical RK4 on the contact ODE) at t_c / 100000.
// The reference is cross-checked against both scene integrators at
// t_c / 20000 (written to <out>_reference.csv). A control series with the
// elastic law (A_gamma = 0) at 4 mm/s is compared with the analytic Hertz
// solution, to separate the schemes' order for conservative forces from the
// effect of the velocity-dependent force of eq. (2.2); <out>_mechanism.csv
// holds a 1-D check of that effect outside the engine (leapfrog_1d).
//
// t_c is the law's collision time (the elastic Hertz duration at the impact
// speed, hertz_viscoelastic::collision_time); N is "steps per collision".
//
// Cost: the wall time of the scene steps one collision takes (from before
// the first step to one step after the contact ends; set-up and list build
// excluded, as they are amortised in a bed), measured on batches of copies of
// the prepared scene: per-collision time = batch time / batch size, and the
// median over --repeats batches is reported (the machine is shared).
//
//   work_precision --out docs/verification/work_precision.csv
#include <tellin/app/main.hpp>
#include <tellin/app/options.hpp>
#include <tellin/contact/restitution.hpp>
#include <tellin/integrate/symplectic_euler.hpp>
#include <tellin/integrate/velocity_verlet_predictor.hpp>
#include <tellin/integrate/velocity_verlet.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "probe/collision.hpp"

using namespace tellin;

namespace {

struct study_config {
    std::string out = "docs/verification/work_precision.csv";
    std::int64_t repeats = 9;        // timing batches, median taken
    double min_batch_time = 5e-3;    // s per batch
    std::int64_t reference_steps = 100000;
};

struct reference {
    real restitution, duration, max_overlap;
};

probe::collision_setup pair_at(real speed) {
    probe::collision_setup c;
    c.wall = false;
    c.radius1 = c.radius2 = 0.5e-3;  // d = 1 mm
    c.density = 1050;
    c.speed = speed;
    return c;
}

template <class Int>
using pair_scene = scene<contact_model<plugins::hertz_viscoelastic>, Int, field::no_field>;

/// A placed (not yet stepped) scene for one speed and N.
template <class Int>
pair_scene<Int> prepared(const plugins::hertz_viscoelastic& law, const probe::collision_setup& c) {
    pair_scene<Int> s;
    s.law = law;
    s.config.allow_unsafe_dt = true;  // the sweep reaches 0.1 t_c at the impact speed on purpose
    probe::place(s, c);
    return s;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Median wall time of `steps` scene steps from the prepared state.
template <class Scene>
double time_collision(const Scene& ready, std::uint64_t steps, const study_config& cfg) {
    // Calibrate the batch size from one run.
    Scene probe_copy = ready;
    auto t0 = std::chrono::steady_clock::now();
    probe_copy.run(steps);
    const double one = std::max(seconds_since(t0), 1e-7);
    const std::size_t batch = std::clamp<std::size_t>(std::size_t(cfg.min_batch_time / one) + 1, 3, 20000);
    std::vector<double> per;
    for (std::int64_t r = 0; r < cfg.repeats; ++r) {
        std::vector<Scene> copies(batch, ready);
        t0 = std::chrono::steady_clock::now();
        for (auto& s : copies) s.run(steps);
        per.push_back(seconds_since(t0) / double(batch));
    }
    std::nth_element(per.begin(), per.begin() + per.size() / 2, per.end());
    return per[per.size() / 2];
}

template <class Int>
void sweep(const study_config& cfg, const char* series, const plugins::hertz_viscoelastic& law,
           const std::vector<real>& speeds, const std::vector<reference>& refs, const std::vector<real>& ns,
           std::FILE* out) {
    for (std::size_t iv = 0; iv < speeds.size(); ++iv) {
        const real v = speeds[iv];
        const reference& ref = refs[iv];
        for (real n : ns) {
            probe::collision_setup c = pair_at(v);
            const real tc = probe::collision_time(law, c);
            c.dt = tc / n;
            auto s = prepared<Int>(law, c);
            s.initialize();
            const auto ready = s;  // the state the timing starts from
            const probe::collision_result r = probe::measure(s, c);
            const double wall = time_collision(ready, r.total_steps, cfg);
            const real ee = r.restitution_normal / ref.restitution - 1;
            const real et = r.contact_duration / ref.duration - 1;
            const real ex = r.max_overlap / ref.max_overlap - 1;
            std::fprintf(out, "%s,%s,%.6g,%.6g,%.6g,%.9e,%.9e,%.12g,%.12g,%.12g,%.6e,%.6e,%.6e,%.6e,%llu,%llu\n", series, Int::name, law.params.dissipation, v,
                         double(n), c.dt, tc, r.restitution_normal, r.contact_duration, r.max_overlap, ee, et, ex, wall,
                         static_cast<unsigned long long>(r.steps), static_cast<unsigned long long>(r.total_steps));
            std::fflush(out);
            fmt::print("{:>14} {:>16} v = {:>6.1f} mm/s  N = {:>6.1f}  err e {:+.2e}  t {:+.2e}  xi {:+.2e}  {:.2f} us/collision\n",
                       series, Int::name, v * 1e3, n, ee, et, ex, wall * 1e6);
        }
    }
}

/// Relative deviation of one scene integrator at t_c / 20000 from the reference.
template <class Int>
std::array<real, 3> fine_check(real v, const reference& ref) {
    probe::collision_setup c = pair_at(v);
    const plugins::hertz_viscoelastic law{};  // paper parameters (table 1)
    c.dt = probe::collision_time(law, c) / 20000;
    auto s = prepared<Int>(law, c);
    const auto r = probe::measure(s, c);
    return {r.restitution_normal / ref.restitution - 1, r.contact_duration / ref.duration - 1,
            r.max_overlap / ref.max_overlap - 1};
}

/// The mechanism behind the observed first order, outside the engine: the
/// 1-D contact ODE m xi'' = -F_n(xi, xi') of eqs. (2.1)-(2.2) with the
/// kick-drift-kick scheme both tellin integrators reduce to (same
/// positions), the force evaluated at x_{n+1} with
///   half:      the half-step velocity u_{n+1/2} (what the scene does), or
///   predicted: u_{n+1/2} + a_n dt/2, a first-order prediction of u_{n+1}.
/// Same entry phase, crossings and peak refinement as probe::measure.
reference leapfrog_1d(const plugins::hertz_viscoelastic& law, real r_eff, real m_eff, real v, real n, bool predicted) {
    const real tc = law.collision_time(r_eff, m_eff, v), h = tc / n;
    real x = -0.3 * h * v, u = v, a = 0, t = 0, prev = x, t_start = -1;
    std::vector<real> xs;
    for (int k = 0; k < int(100 * n); ++k) {
        u += 0.5 * h * a;
        x += h * u;
        t += h;
        const real uu = predicted ? u + 0.5 * h * a : u;
        a = x > 0 ? -law.normal(x, uu, r_eff, m_eff).total / m_eff : 0;
        u += 0.5 * h * a;
        if (t_start < 0 && x > 0 && prev <= 0) t_start = t - h + h * (-prev) / (x - prev);
        if (t_start >= 0 && x > 0) xs.push_back(x);
        if (t_start >= 0 && x <= 0) {
            const real t_end = t - h + h * prev / (prev - x);
            return {-u / v, t_end - t_start, probe::detail::refined_peak(xs)};  // xi' < 0 after; free flight (a = 0)
        }
        prev = x;
    }
    throw error("leapfrog_1d: contact did not end");
}

}  // namespace

int main(int argc, char** argv) {
    study_config cfg;
    app::options opt("work_precision", "Contact-level work-precision study of the integrators (viscoelastic Hertz)");
    opt.add("out", cfg.out, "CSV file to write (a second file <out minus .csv>_reference.csv holds the references)");
    opt.add("repeats", cfg.repeats, "timing batches per point (median)", 1, 1000);
    opt.add("min-batch-time", cfg.min_batch_time, "seconds per timing batch", 1e-5, 10);
    opt.add("reference-steps", cfg.reference_steps, "RK4 steps per collision time of the reference", 1000, 1e7);
    return tellin::app::guarded_main("work_precision", [&] {
        if (!opt.parse(argc, argv)) return 0;
        const std::vector<real> speeds{0.4e-3, 4e-3, 40e-3, 400e-3};
        std::vector<real> ns;
        for (int k = 0; k <= 16; ++k) ns.push_back(10 * std::pow(40.0, k / 16.0));  // 10 ... 400

        const plugins::hertz_viscoelastic law{};
        std::vector<reference> refs;
        const std::string stem = cfg.out.size() > 4 && cfg.out.ends_with(".csv") ? cfg.out.substr(0, cfg.out.size() - 4)
                                                                                : cfg.out;
        std::FILE* rf = std::fopen((stem + "_reference.csv").c_str(), "w");
        if (!rf) throw io_error(fmt::format("cannot write {}_reference.csv", stem));
        std::fprintf(rf, "speed,t_c,restitution,duration,max_overlap,max_force,"
                         "vv20000_err_e,vv20000_err_duration,vv20000_err_overlap,"
                         "se20000_err_e,se20000_err_duration,se20000_err_overlap\n");
        for (real v : speeds) {
            const auto c = pair_at(v);
            const auto e = probe::effective(c);
            const impact_result h = simulate_head_on(law, e.r_eff, e.m_eff, v, int(cfg.reference_steps));
            refs.push_back({h.restitution, h.duration, h.max_overlap});
            const auto vv = fine_check<integrate::velocity_verlet>(v, refs.back());
            const auto se = fine_check<integrate::symplectic_euler>(v, refs.back());
            std::fprintf(rf, "%.6g,%.9e,%.12g,%.12g,%.12g,%.12g,%.3e,%.3e,%.3e,%.3e,%.3e,%.3e\n", v,
                         probe::collision_time(law, c), h.restitution, h.duration, h.max_overlap, h.max_force, vv[0],
                         vv[1], vv[2], se[0], se[1], se[2]);
            fmt::print("reference v = {:.1f} mm/s: e = {:.9f}, duration = {:.6e} s, max overlap = {:.6e} m; "
                       "t_c/20000 deviations VV {:+.1e} {:+.1e} {:+.1e}, SE {:+.1e} {:+.1e} {:+.1e}\n",
                       v * 1e3, h.restitution, h.duration, h.max_overlap, vv[0], vv[1], vv[2], se[0], se[1], se[2]);
        }
        std::fclose(rf);

        // Mechanism check at 40 mm/s (see leapfrog_1d).
        std::FILE* mf = std::fopen((stem + "_mechanism.csv").c_str(), "w");
        if (!mf) throw io_error(fmt::format("cannot write {}_mechanism.csv", stem));
        std::fprintf(mf, "variant,speed,steps_per_collision,err_restitution,err_duration,err_overlap\n");
        {
            const auto c = pair_at(40e-3);
            const auto e = probe::effective(c);
            const reference& ref = refs[2];
            for (bool pred : {false, true})
                for (real n : {10.0, 20.0, 40.0, 100.0, 200.0, 400.0}) {
                    const reference r = leapfrog_1d(law, e.r_eff, e.m_eff, c.speed, n, pred);
                    std::fprintf(mf, "%s,%.6g,%.6g,%.6e,%.6e,%.6e\n", pred ? "predicted" : "half", c.speed, n,
                                 r.restitution / ref.restitution - 1, r.duration / ref.duration - 1,
                                 r.max_overlap / ref.max_overlap - 1);
                }
        }
        std::fclose(mf);

        std::FILE* out = std::fopen(cfg.out.c_str(), "w");
        if (!out) throw io_error(fmt::format("cannot write {}", cfg.out));
        std::fprintf(out, "series,integrator,A_gamma,speed,steps_per_collision,dt,t_c,restitution,duration,max_overlap,"
                          "err_restitution,err_duration,err_overlap,wall_time_s,contact_steps,total_steps\n");
        const auto t0 = std::chrono::steady_clock::now();
        sweep<integrate::velocity_verlet>(cfg, "viscoelastic", law, speeds, refs, ns, out);
        sweep<integrate::symplectic_euler>(cfg, "viscoelastic", law, speeds, refs, ns, out);
        sweep<integrate::velocity_verlet_predictor>(cfg, "viscoelastic", law, speeds, refs, ns, out);
        // Control: the elastic law (A_gamma = 0) against the analytic Hertz
        // solution (e = 1, t_c and xi_max of hertz_viscoelastic, whose
        // constant 2 sqrt(pi) Gamma(7/5) / Gamma(9/10) is exact), at 4 mm/s.
        // It separates the integrators' order for conservative forces from
        // the effect of the velocity-dependent term of eq. (2.2).
        const plugins::hertz_viscoelastic elastic({.dissipation = 0});
        const auto c4 = pair_at(4e-3);
        const auto e4 = probe::effective(c4);
        const std::vector<reference> exact{
            {1.0, elastic.collision_time(e4.r_eff, e4.m_eff, 4e-3), elastic.max_overlap(e4.r_eff, e4.m_eff, 4e-3)}};
        sweep<integrate::velocity_verlet>(cfg, "elastic", elastic, {4e-3}, exact, ns, out);
        sweep<integrate::symplectic_euler>(cfg, "elastic", elastic, {4e-3}, exact, ns, out);
        sweep<integrate::velocity_verlet_predictor>(cfg, "elastic", elastic, {4e-3}, exact, ns, out);
        std::fclose(out);
        fmt::print("wrote {} and {}_reference.csv ({:.1f} s)\n", cfg.out, stem, seconds_since(t0));
        return 0;
    });
}
