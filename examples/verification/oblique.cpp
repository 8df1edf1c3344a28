// Oblique impacts with friction (docs/verification/oblique.md).
//
// A sphere (d = 1 mm, rho = 1050 kg/m^3, E = 1 MPa, nu = 0.34, paper
// table 1) hits a wall at a constant speed and incidence angles 0..89 deg,
// elastic (A_gamma = 0, so gamma_n = gamma_t = 0, eqs. 2.2 and 2.5), with
// the engine's Mindlin-Coulomb friction (eqs. 2.3-2.4, k_t/k_n as the law
// has it). Each impact runs in a real tellin scene (probe/collision.hpp,
// velocity Verlet, dt = t_c / 400 at the normal speed) and is compared with
// oblique_theory.hpp: gross sliding (Maw, Barber & Fawcett 1976), the
// rigid-body Coulomb theory, and a separate integration of the engine's own
// law for the stick-slip range.
//
// Cases: mu = 0.4 at 0.01 m/s (the main case) and 0.1 m/s (the speed of the
// time-step floor; the overlap, hence the lever-arm effect R - xi, is about
// 6 times larger), and mu = 0.1 at 0.01 m/s (gross sliding from 35 deg).
//
//   oblique --out docs/verification/oblique.csv
#include <tellin/app/main.hpp>
#include <tellin/app/options.hpp>
#include <tellin/integrate/velocity_verlet.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>

#include <cstdio>
#include <limits>
#include <string>

#include "oblique_theory.hpp"
#include "probe/collision.hpp"

using namespace tellin;

namespace {

using wall_scene = scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>,
                         integrate::velocity_verlet, field::no_field>;

/// One elastic oblique impact on the wall in a scene.
probe::collision_result impact(real speed, real angle_deg, real mu, real steps_per_collision) {
    wall_scene s;
    s.law = plugins::hertz_viscoelastic({.dissipation = 0});
    s.friction_pw = s.friction_pp = plugins::mindlin_coulomb({.friction_coefficient = mu});
    probe::collision_setup c;  // d = 1 mm, rho = 1050, wall
    c.speed = speed;
    c.angle_deg = angle_deg;
    c.dt = probe::collision_time(s.law, c) / steps_per_collision;
    // At small normal speeds dt is above 0.1 t_c(0.1 m/s), the engine's bed floor;
    // this isolated impact is resolved by steps_per_collision instead.
    s.config.allow_unsafe_dt = true;
    return probe::simulate(s, c);
}

}  // namespace

int main(int argc, char** argv) {
    std::string out = "docs/verification/oblique.csv";
    double steps = 400;
    app::options opt("oblique", "Oblique elastic sphere-wall impacts with Mindlin-Coulomb friction vs theory");
    opt.add("out", out, "CSV file to write");
    opt.add("steps-per-collision", steps, "steps per Hertz collision time at the normal speed", 10, 1e6);
    return tellin::app::guarded_main("oblique", [&] {
        if (!opt.parse(argc, argv)) return 0;
        std::FILE* f = std::fopen(out.c_str(), "w");
        if (!f) throw io_error(fmt::format("cannot write {}", out));
        std::fprintf(f, "mu,speed,angle,psi1,en,vt_ratio,spin_norm,vs_ratio,psi2,rebound_angle_deg,contact_steps,"
                        "max_overlap_over_R,gross_vt_ratio,gross_spin_norm,rigid_vt_ratio,rigid_spin_norm,"
                        "ode_vt_ratio,ode_spin_norm,ode_vs_ratio,ode_psi2\n");
        const real nan = std::numeric_limits<real>::quiet_NaN();
        const struct {
            real mu, speed;
        } cases[] = {{0.4, 0.01}, {0.4, 0.1}, {0.1, 0.01}};
        for (const auto& cs : cases) {
            for (int a = 0; a <= 89; ++a) {
                const real R = 0.5e-3;
                const auto r = impact(cs.speed, a, cs.mu, steps);
                const bool oblique = a > 0;  // the tangential ratios are undefined head-on
                const real vt = oblique ? r.vt_out / r.vt_in : nan;
                const real w = oblique ? r.spin_out * R / r.vt_in : nan;
                const real vs = oblique ? r.vs_out / r.vs_in : nan;
                const auto g = oblique ? oblique::gross_sliding(a, cs.mu) : oblique::rebound{nan, nan, nan};
                const auto rb = oblique ? oblique::rigid_body(a, cs.mu) : oblique::rebound{nan, nan, nan};
                const auto od = oblique ? oblique::contact_ode(cs.speed, a, cs.mu) : oblique::rebound{nan, nan, nan};
                const real vn = -r.vn_in;
                std::fprintf(f, "%g,%g,%d,%.6g,%.9f,%.9g,%.9g,%.9g,%.6g,%.6g,%llu,%.4e,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g\n",
                             cs.mu, cs.speed, a, oblique::psi1(a, cs.mu), r.restitution_normal, vt, w, vs,
                             oblique::psi2(r.vs_out / vn, cs.mu), r.rebound_angle_deg,
                             static_cast<unsigned long long>(r.steps), r.max_overlap / R, g.vt_ratio, g.spin_norm,
                             rb.vt_ratio, rb.spin_norm, od.vt_ratio, od.spin_norm, od.vs_ratio,
                             oblique ? oblique::psi2(od.vs_ratio * std::tan(a * probe::pi / 180), cs.mu) : nan);
                if (a % 10 == 0 || a == 89)
                    fmt::print("mu = {} v = {} m/s theta = {:>2} deg: v_t'/v_t = {:.6f} (gross {:.6f}, ode {:.6f}), "
                               "omega' R/v_t = {:.6f} (gross {:.6f}, ode {:.6f})\n",
                               cs.mu, cs.speed, a, vt, g.vt_ratio, od.vt_ratio, w, g.spin_norm, od.spin_norm);
            }
        }
        std::fclose(f);

        // Convergence in dt where the scene and the ODE differ most (the
        // stick-slip switches make it first order): mu = 0.4, 0.01 m/s.
        const std::string stem = out.ends_with(".csv") ? out.substr(0, out.size() - 4) : out;
        std::FILE* g = std::fopen((stem + "_convergence.csv").c_str(), "w");
        if (!g) throw io_error(fmt::format("cannot write {}_convergence.csv", stem));
        std::fprintf(g, "mu,speed,angle,steps_per_collision,vt_ratio,spin_norm,ode_vt_ratio,ode_spin_norm\n");
        for (real a : {1.0, 10.0})
            for (real n : {100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0, 6400.0}) {
                const auto r = impact(0.01, a, 0.4, n);
                const auto od = oblique::contact_ode(0.01, a, 0.4);
                std::fprintf(g, "0.4,0.01,%g,%g,%.9g,%.9g,%.9g,%.9g\n", a, n, r.vt_out / r.vt_in,
                             r.spin_out * 0.5e-3 / r.vt_in, od.vt_ratio, od.spin_norm);
            }
        std::fclose(g);
        fmt::print("wrote {} and {}_convergence.csv\n", out, stem);
        return 0;
    });
}
