// tellin-probe: one collision in a real tellin scene, and what came out.
//
//   tellin-probe                                   # paper parameters: d = 1 mm sphere on a wall at 4 mm/s
//   tellin-probe --radius2 0.5e-3 --json           # sphere-sphere, one JSON object
//   tellin-probe --contact.dissipation 0 --angle 60 --contact.mu 0.4 --speed 0.01
//   tellin-probe --law linear_spring_dashpot --contact.stiffness 100 --restitution 0.7
//   tellin-probe --restitution 0.7 --at-speed 0.004   # A_gamma from e (Hertz), as the paper's text intends
//
// The law / friction / integrator flags select one of the compile-time scene
// types below (2 x 2 x 2 instantiations); the collision itself is set up and
// measured by probe/collision.hpp, shared with the verification studies.
//
// Defaults are the paper's table 1: E = 1 MPa, nu = 0.34, A_gamma = 1.63e-5 s,
// rho = 1050 kg/m^3, d = 1 mm, mu = 0.4; speed 4 mm/s (the paper's
// characteristic speed of the restitution, section 2); a wall.
//
// Exit codes: 0 ok, 2 bad input (unknown flag, non-physical value, unsafe
// time step), 1 anything else (e.g. the contact never ended).
#include <tellin/app/main.hpp>
#include <tellin/app/options.hpp>
#include <tellin/app/parameters.hpp>
#include <tellin/contact/restitution.hpp>
#include <tellin/integrate/symplectic_euler.hpp>
#include <tellin/integrate/velocity_verlet_predictor.hpp>
#include <tellin/integrate/velocity_verlet.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/linear_spring_dashpot.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>

#include <cmath>
#include <string>

#include "probe/collision.hpp"

using namespace tellin;

namespace {

// Sentinels for "not given" where the flag has no default value of its own.
constexpr double unset = -1;
constexpr double max_steps_per_collision = 1e7;

struct probe_config {
    std::string law = "hertz_viscoelastic";
    std::string friction = "mindlin_coulomb";
    std::string integrator = "velocity_verlet";
    std::string radius2 = "wall";
    plugins::hertz_viscoelastic::parameters hertz{};              // contact.youngs_modulus, ...
    plugins::linear_spring_dashpot::parameters spring_dashpot{};  // contact.stiffness, contact.kt_over_kn
    plugins::mindlin_coulomb::parameters coulomb{};               // contact.mu
    double restitution = unset;   // Hertz: converted to A_gamma; linear_spring_dashpot: its e (default 0.7)
    double at_speed = 0;          // m/s, speed at which --restitution holds (Hertz); 0 = the normal impact speed
    double density = 1050;
    double radius1 = 0.5e-3;
    double speed = 0.004;
    double angle = 0;             // deg from the normal
    double spin = 0;              // rad/s about n x t
    double dt = unset;            // s; unset = collision time / steps_per_collision
    std::int64_t steps_per_collision = 200;
    bool allow_unsafe_dt = false;
    bool json = false;
};

void add_options(app::options& opt, probe_config& c) {
    opt.add("law", c.law, "normal contact law: hertz_viscoelastic (eqs 2.1-2.2) | linear_spring_dashpot");
    opt.add("friction", c.friction, "friction: mindlin_coulomb (eqs 2.3-2.5) | frictionless");
    opt.add("integrator", c.integrator, "velocity_verlet | symplectic_euler | velocity_verlet_predictor");
    // the plugins' own declarations (help, unit, range); the probe's restitution is its own key below
    app::add_parameters(opt, c.hertz, "contact.{}");
    app::add_parameters(opt, c.spring_dashpot, "contact.{}", {"stiffness", "kt_over_kn"});
    app::add_parameters(opt, c.coulomb, "contact.{}");
    opt.alias("E", "contact.youngs_modulus");
    opt.alias("nu", "contact.poisson_ratio");
    opt.alias("A", "contact.dissipation");
    opt.alias("stiffness", "contact.stiffness");
    opt.alias("mu", "contact.mu");
    opt.add("restitution", c.restitution,
            "restitution e in (0, 1]: Hertz -> A_gamma via dissipation_for_restitution at --at-speed (overrides --A); "
            "linear_spring_dashpot -> its e (default 0.7). -1 = not given");
    opt.add("at-speed", c.at_speed, "impact speed (m/s) at which --restitution holds (Hertz); 0 = the normal impact speed");
    opt.add("rho", c.density, "particle density (kg/m^3), > 0");
    opt.add("radius1", c.radius1, "radius of sphere 1 (m), > 0");
    opt.add("radius2", c.radius2, "radius of sphere 2 (m), > 0, or 'wall'");
    opt.add("speed", c.speed, "impact speed |v| of sphere 1 (m/s), > 0");
    opt.add("angle", c.angle, "incidence angle from the normal (deg), [0, 90); 0 = head-on");
    opt.add("spin", c.spin, "initial angular velocity of sphere 1 about n x t (rad/s; > 0 = forward rolling)");
    opt.add("dt", c.dt, "time step (s), > 0; -1 = collision time / steps-per-collision");
    // The probe keeps the overlap and force of every step in contact (16 bytes
    // a step): 1e7 steps is 160 MB and minutes of run time.
    opt.add("steps-per-collision", c.steps_per_collision, "steps per law collision time, when --dt is not given", 1,
            max_steps_per_collision);
    opt.add("allow-unsafe-dt", c.allow_unsafe_dt, "accept a dt above the engine's limit (0.1 t_c at >= 0.1 m/s)");
    opt.cli().add_flag("--json", c.json, "print one JSON object instead of text");
}

/// Non-physical values are errors that name the value (input_error -> exit 2).
void validate(const probe_config& c, app::options& opt) {
    require_positive("rho", c.density);
    require_positive("radius1", c.radius1);
    require_positive("speed", c.speed);
    if (!(c.angle >= 0 && c.angle < 90)) fail("angle = {} deg must be in [0, 90)", c.angle);
    if (!std::isfinite(c.spin)) fail("spin = {} rad/s is not finite", c.spin);
    require_non_negative("at-speed", c.at_speed);
    // --dt and --restitution have sentinel defaults (-1 = not given); given
    // explicitly, even as -1, they must be physical.
    auto& cli = opt.cli();
    if (cli.count("--dt") > 0 || c.dt != unset) require_positive("dt", c.dt);
    if (cli.count("--restitution") > 0 || c.restitution != unset)
        if (!(c.restitution > 0 && c.restitution <= 1)) fail("restitution = {} must be in (0, 1]", c.restitution);
}

probe::collision_setup make_setup(const probe_config& c) {
    probe::collision_setup s;
    s.radius1 = c.radius1;
    s.density = c.density;
    s.speed = c.speed;
    s.angle_deg = c.angle;
    s.spin = c.spin;
    if (c.radius2 == "wall") {
        s.wall = true;
    } else {
        std::size_t used = 0;
        double r = 0;
        try {
            r = std::stod(c.radius2, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != c.radius2.size()) fail("radius2 = '{}' is neither a number nor 'wall'", c.radius2);
        require_positive("radius2", r);
        s.wall = false;
        s.radius2 = r;
    }
    return s;
}

plugins::hertz_viscoelastic make_law(const probe_config& c, const probe::collision_setup& s, plugins::hertz_viscoelastic) {
    plugins::hertz_viscoelastic::parameters p = c.hertz;
    if (c.restitution != unset) {
        const auto e = probe::effective(s);
        const real v = c.at_speed > 0 ? c.at_speed : probe::normal_speed(s);
        p.dissipation = dissipation_for_restitution(c.restitution, v, e.r_eff, e.m_eff, p);
    }
    return plugins::hertz_viscoelastic(p);
}
plugins::linear_spring_dashpot make_law(const probe_config& c, const probe::collision_setup&, plugins::linear_spring_dashpot) {
    plugins::linear_spring_dashpot::parameters p = c.spring_dashpot;
    if (c.restitution != unset) p.restitution = c.restitution;
    return plugins::linear_spring_dashpot(p);
}

std::string json_number(double x) { return std::isfinite(x) ? fmt::format("{:.17g}", x) : "null"; }

std::string law_summary(const plugins::hertz_viscoelastic& l) {
    return fmt::format("E = {:g} Pa, nu = {:g}, A_gamma = {:.6g} s", l.params.youngs_modulus, l.params.poisson_ratio,
                       l.params.dissipation);
}
std::string law_summary(const plugins::linear_spring_dashpot& l) {
    return fmt::format("k_n = {:g} N/m, e = {:g}, k_t/k_n = {:g}", l.params.stiffness, l.params.restitution,
                       l.params.kt_over_kn);
}

template <class Law, class Friction, class Int>
int run(const probe_config& c) {
    using scene_t = scene<contact_model<Law, Friction>, Int, field::no_field>;
    scene_t s;
    probe::collision_setup setup = make_setup(c);
    s.law = make_law(c, setup, Law{});
    if constexpr (Friction::has_friction) {
        s.friction_pp = s.friction_pw = plugins::mindlin_coulomb(c.coulomb);
    }
    const real tc = probe::collision_time(s.law, setup);
    if (!(std::isfinite(tc) && tc > 0))
        fail("speed = {} m/s (normal {} m/s) gives a collision time of {} s with this law: not a finite positive time; "
             "choose a physical speed",
             c.speed, probe::normal_speed(setup), tc);
    setup.dt = c.dt != unset ? c.dt : tc / real(c.steps_per_collision);
    if (!(std::isfinite(setup.dt) && setup.dt > 0))
        fail("time step {} s (collision time {} s / {} steps) is not a finite positive time", setup.dt, tc,
             c.steps_per_collision);
    if (tc / setup.dt > max_steps_per_collision)
        fail("dt = {} s resolves the collision time {} s in {:.3g} steps; at most {:g} (each is stored)", setup.dt, tc,
             tc / setup.dt, max_steps_per_collision);
    s.config.allow_unsafe_dt = c.allow_unsafe_dt;
    const probe::collision_result r = probe::simulate(s, setup);

    if (c.json) {
        fmt::print("{{\"restitution_normal\": {}, \"restitution_tangential\": {}, \"rebound_angle_deg\": {}, "
                   "\"rebound_angular_velocity\": {}, \"contact_duration\": {}, \"max_overlap\": {}, "
                   "\"max_normal_force\": {}, \"steps\": {}}}\n",
                   json_number(r.restitution_normal), json_number(r.restitution_tangential),
                   json_number(r.rebound_angle_deg), json_number(r.rebound_angular_velocity),
                   json_number(r.contact_duration), json_number(r.max_overlap), json_number(r.max_normal_force),
                   r.steps);
        return 0;
    }
    const std::string partner = setup.wall ? "a wall" : fmt::format("a sphere of radius {:g} m at rest", setup.radius2);
    fmt::print("tellin-probe: {} + {}, {}\n", Law::name, Friction::name, Int::name);
    fmt::print("  law: {}{}\n", law_summary(s.law),
               Friction::has_friction ? fmt::format(", mu = {:g}", c.coulomb.friction_coefficient) : std::string());
    fmt::print("  sphere of radius {:g} m (rho = {:g} kg/m^3) on {}\n", setup.radius1, setup.density, partner);
    fmt::print("  impact: {:g} m/s at {:g} deg from the normal, spin {:g} rad/s\n", setup.speed, setup.angle_deg,
               setup.spin);
    fmt::print("  dt = {:.6g} s = t_c / {:.6g} (t_c = {:.6g} s at the normal speed {:.6g} m/s)\n\n", setup.dt,
               tc / setup.dt, tc, probe::normal_speed(setup));
    auto line = [](const char* k, double v, const char* unit) { fmt::print("  {:<26} {:>14.8g} {}\n", k, v, unit); };
    line("restitution_normal", r.restitution_normal, "");
    line("restitution_tangential", r.restitution_tangential, "(contact point, post/pre, signed)");
    line("rebound_angle_deg", r.rebound_angle_deg, "deg (relative centre velocity)");
    line("rebound_angular_velocity", r.rebound_angular_velocity, "rad/s (sphere 1, about n x t)");
    line("contact_duration", r.contact_duration, "s");
    line("max_overlap", r.max_overlap, "m");
    line("max_normal_force", r.max_normal_force, "N");
    fmt::print("  {:<26} {:>14} (in contact; {} run)\n", "steps", r.steps, r.total_steps);
    fmt::print("  {:<26} {:>14.8g} (centre tangential velocity, post/pre)\n", "v_t'/v_t",
               r.vt_in != 0 ? r.vt_out / r.vt_in : std::nan(""));
    return 0;
}

template <class Law, class Friction>
int pick_integrator(const probe_config& c) {
    if (c.integrator == "velocity_verlet") return run<Law, Friction, integrate::velocity_verlet>(c);
    if (c.integrator == "symplectic_euler") return run<Law, Friction, integrate::symplectic_euler>(c);
    if (c.integrator == "velocity_verlet_predictor") return run<Law, Friction, integrate::velocity_verlet_predictor>(c);
    fail("integrator = '{}' is unknown (valid: velocity_verlet, symplectic_euler, velocity_verlet_predictor)", c.integrator);
}
template <class Law>
int pick_friction(const probe_config& c) {
    if (c.friction == "mindlin_coulomb") return pick_integrator<Law, plugins::mindlin_coulomb>(c);
    if (c.friction == "frictionless") return pick_integrator<Law, friction::frictionless>(c);
    fail("friction = '{}' is unknown (valid: mindlin_coulomb, frictionless)", c.friction);
}
int dispatch(const probe_config& c) {
    if (c.law == "hertz_viscoelastic") return pick_friction<plugins::hertz_viscoelastic>(c);
    if (c.law == "linear_spring_dashpot") return pick_friction<plugins::linear_spring_dashpot>(c);
    fail("law = '{}' is unknown (valid: hertz_viscoelastic, linear_spring_dashpot)", c.law);
}

}  // namespace

int main(int argc, char** argv) {
    probe_config c;
    app::options opt("tellin-probe", "One collision in a tellin scene: restitution, contact duration, overlap, force");
    add_options(opt, c);
    return tellin::app::guarded_main("tellin-probe", [&] {
        if (!opt.parse(argc, argv)) return 0;
        validate(c, opt);
        return dispatch(c);
    });
}
