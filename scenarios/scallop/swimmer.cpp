// tellin-swimmer: one case of the scallop study.
//
//   tellin-swimmer --preset tiny                       # the base case, embedded defaults
//   tellin-swimmer --variant rods --preset small --out runs/rods_small
//   tellin-swimmer --config case.toml --swimmer.mass 2.38e-3 --stroke.period 0.05
//
// Protocol (paper section 2): insert particles above the swimmer (wings
// closed), settle under gravity, lower a deletion plane to the free surface
// H, equilibrate (mean kinetic energy per particle below ke_threshold x
// m g d), checkpoint the prepared bed, then run the cycles. A prepared bed
// is reused by every case with the same geometry, friction and preset.
#include <tellin/app/options.hpp>
#include <tellin/app/progress.hpp>
#include <tellin/io/checkpoint.hpp>
#include <tellin/io/snapshot.hpp>
#include <tellin/io/time_series.hpp>
#include <tellin/particles/insertion.hpp>

#include <filesystem>
#include <fstream>

#include "scallop/presets.hpp"
#include "scallop/scenes.hpp"

namespace fs = std::filesystem;
using namespace scallop;

namespace {

struct run_config {
    std::string variant = "base";
    std::string preset_name = "tiny";
    std::string out;   // default runs/<variant>_<preset>
    std::string beds = "runs/beds";
    double mass = 0.60e-3;       // m_s (kg)
    double period = 0;           // T (s), 0 = preset
    int cycles = 0;              // 0 = preset
    double theta_c_deg = 20, theta_o_deg = 80;
    double gap = 11e-3;          // S (m)
    double mu = 0.4;             // particle-particle and particle-swimmer (frictional variants)
    double wall_mu = 0.4;
    double youngs = 1e6, poisson = 0.34, dissipation = 1.63e-5, density = 1050;
    double dt = 0;               // 0 = preset
    double rod_diameter = 2e-3;
    double ke_threshold = 1e-5;  // equilibrium: mean KE per particle < this x m g d
    double output_interval = 0.002;  // in units of T
    double checkpoint_interval = 120;  // s of wall time
    std::int64_t seed = 1;
    bool resume = true;
    double ps_l = 2.91;          // P_s L (N/m), one value for all cases as in the paper
};

template <class Scene>
void configure(Scene& s, const run_config& c, const preset& p, const geometry& g, std::shared_ptr<const stroke> st) {
    s.law = law({.youngs_modulus = c.youngs, .poisson_ratio = c.poisson, .dissipation = c.dissipation});
    if constexpr (Scene::pp_friction::has_friction) s.friction_pp = frictional({.friction_coefficient = c.mu});
    if constexpr (Scene::pb_friction::has_friction) s.friction_pb = frictional({.friction_coefficient = c.mu});
    s.friction_pw = frictional({.friction_coefficient = c.wall_mu});
    s.config.dt = c.dt > 0 ? c.dt : p.dt;
    s.config.skin = 0.15 * p.diameter;
    const double half_w = g.width / 2;
    const aabb container{vec3(-half_w, -half_w, 0), vec3(half_w, half_w, 2.6 * g.height)};
    s.config.domain = {container.lo - vec3::Constant(p.diameter), container.hi + vec3::Constant(p.diameter)};
    s.walls = boundary::box_container(container);
    s.config.characteristic_speed = st->omega() * g.wing_length;
    build_swimmer(s, g, st, c.mass);
}

template <class Scene>
double mean_ke_ratio(const Scene& s, double d) {
    if (s.particles.local_count() == 0) return 0;
    double m = 0;
    for (auto mi : s.particles.mass) m += mi;
    m /= s.particles.local_count();
    return s.kinetic_energy() / s.particles.local_count() / (m * 9.81 * d);
}

template <class Scene>
void settle(Scene& s, double d, double threshold, double t_max, const char* label) {
    const std::uint64_t chunk = 500, total = std::uint64_t(t_max / s.config.dt);
    tellin::app::progress bar(label, total);
    for (std::uint64_t k = 0; k < total; k += chunk) {
        s.run(chunk);
        bar.update(k + chunk, s.time, s.particles.size());
        if (k * s.config.dt > 0.05 && mean_ke_ratio(s, d) < threshold) break;
    }
    fmt::print("{}: t = {:.3f} s, mean KE / (m g d) = {:.2e}, list entries {}, contacts {}, rebuilds {}\n", label, s.time,
               mean_ke_ratio(s, d), s.neighbor_list().size(), s.pair_contact_count(), s.neighbor_list().builds());
}

/// Insert, settle, cut the surface with a deletion plane, equilibrate.
template <class Scene>
void prepare(Scene& s, const run_config& c, const preset& p, const geometry& g) {
    polydisperse_spheres gen({.mean_diameter = p.diameter, .half_width = 0.12 * p.diameter, .density = c.density,
                              .seed = std::uint64_t(c.seed)});
    const double half_w = g.width / 2;
    const double v_mean = M_PI / 6 * std::pow(p.diameter, 3) * (1 + 0.12 * 0.12);  // <d^3> for uniform d
    const std::size_t target = std::size_t(1.12 * 0.62 * g.width * g.width * g.height / v_mean);
    const double fill = std::min(2.5 * g.height, target * v_mean / (0.30 * g.width * g.width));
    s.initialize();  // places the swimmer with the wings closed
    auto clear_of_swimmer = [&](const vec3& x, double r) {
        bool clear = true;
        std::apply([&](const auto&... part) {
            ((clear = clear && part.shape.closest(part.rotation.transpose() * (x - part.origin)).distance > r), ...);
        }, std::get<0>(s.bodies).parts);
        return clear;
    };
    const auto rep = insert_random(s.particles, gen, {vec3(-half_w, -half_w, 0), vec3(half_w, half_w, fill)}, target,
                                   clear_of_swimmer);
    fmt::print("inserted {} particles in z < {:.1f} mm ({} found no room)\n", rep.inserted, fill * 1e3, rep.failed);
    s.particles_changed();
    settle(s, p.diameter, 10 * c.ke_threshold, p.settle_max, "settle");
    deletion_plane plane;
    for (auto i = 0u; i < s.particles.size(); ++i) plane.height = std::max(plane.height, s.particles.x[i].z() + s.particles.radius[i]);
    plane.stop_height = g.height;
    plane.speed = 0.1;
    while (!plane.done()) {
        s.step();
        plane.advance(s, s.config.dt);
    }
    fmt::print("deletion plane removed {} particles; {} remain\n", plane.deleted, s.particles.size());
    settle(s, p.diameter, c.ke_threshold, p.settle_max / 2, "equilibrate");
}

struct bed_stats {
    double phi = 0, z_mean = 0;
};

template <class Scene>
bed_stats measure_bed(const Scene& s, const geometry& g) {
    // packing fraction in a central box clear of walls, free surface and swimmer zone
    double vol = 0;
    const double hw = g.width / 2 - 5e-3, z0 = 5e-3, z1 = g.height - 5e-3;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
        const vec3& x = s.particles.x[i];
        if (std::abs(x.x()) < hw && std::abs(x.y()) < hw && x.z() > z0 && x.z() < z1 &&
            !(std::abs(x.y()) < 20e-3 && std::abs(x.z() - g.hub_z()) < 12e-3))
            vol += 4.0 / 3 * M_PI * std::pow(s.particles.radius[i], 3);
    }
    const double box = (2 * hw) * (2 * hw) * (z1 - z0) - 40e-3 * 24e-3 * 2 * hw;
    return {vol / box, 0};
}

template <class Scene>
int run_case(const run_config& c, const preset& p) {
    geometry g;
    g.width = p.width;
    g.height = p.height;
    g.depth = p.depth;
    g.gap = c.gap;
    g.rod_diameter = c.rod_diameter;
    auto st = std::make_shared<stroke>();
    st->theta_c = c.theta_c_deg * M_PI / 180;
    st->theta_o = c.theta_o_deg * M_PI / 180;
    st->period = c.period > 0 ? c.period : p.period;
    st->start = 1e300;  // wings held closed until the run starts
    const int cycles = c.cycles > 0 ? c.cycles : p.cycles;
    if (!(st->theta_o > st->theta_c)) fail("stroke.theta_o = {} deg must exceed stroke.theta_c = {} deg", c.theta_o_deg, c.theta_c_deg);
    const double reach = std::max(g.gap / 2 + g.wing_length * std::sin(st->theta_o), g.wing_length);
    if (!(reach + p.diameter < g.width / 2))
        fail("container width {} m is too small for the swimmer (wings reach |x| = {} m)", g.width, reach);
    if (!(g.depth + g.wing_length / 2 < g.height && g.depth > g.wing_length / 2))
        fail("swimmer depth {} m puts the wings outside the bed of height {} m", g.depth, g.height);

    const std::string out = c.out.empty() ? "runs/" + c.variant + "_" + p.name : c.out;
    if (c.out.empty() || c.beds == run_config{}.beds) fs::create_directories("runs");  // the defaults live under runs/
    for (const auto& dir : {out, c.beds}) {
        const fs::path parent = fs::absolute(dir).parent_path();
        if (!fs::is_directory(parent)) fail("output directory '{}': its parent '{}' does not exist", dir, parent.string());
        fs::create_directories(dir);
    }
    const std::string friction_tag = Scene::pp_friction::has_friction ? fmt::format("mu{}", c.mu) : "mu0";
    const std::string bed_key = fmt::format("{}_S{}_{}_{}_seed{}", c.variant == "frictionless" ? "base" : c.variant,
                                            c.gap * 1e3, friction_tag, p.name, c.seed);
    const std::string bed_path = c.beds + "/" + bed_key + ".h5";
    const std::string run_ckpt = out + "/run.h5";
    const std::string tag = "scallop/" + c.variant;

    Scene s;
    configure(s, c, p, g, st);
    double t_start = 0;
    bool resumed = false;
    const tellin::app::progress wall("total", 1, 1e9);
    if (c.resume && fs::exists(run_ckpt) && fs::exists(out + "/run_meta.toml")) {
        tellin::io::read_checkpoint(s, run_ckpt, tag + "/" + bed_key);
        t_start = toml::parse_file(out + "/run_meta.toml")["t_start"].value_or(0.0);
        resumed = true;
        fmt::print("resuming from {} at t = {:.4f} s\n", run_ckpt, s.time - t_start);
    } else if (fs::exists(bed_path)) {
        tellin::io::read_checkpoint(s, bed_path, "bed/" + bed_key);
        fmt::print("reusing prepared bed {}\n", bed_path);
        t_start = s.time;
    } else {
        prepare(s, c, p, g);
        tellin::io::write_checkpoint(s, bed_path, "bed/" + bed_key);
        fmt::print("prepared bed written to {}\n", bed_path);
        t_start = s.time;
    }
    const auto bed = measure_bed(s, g);
    st->start = t_start;
    auto& body = std::get<0>(s.bodies);
    body.free = true;
    if (!resumed) {
        std::ofstream meta(out + "/run_meta.toml");
        meta << fmt::format("t_start = {:.17g}\n", t_start);
    }
    s.initialize();  // re-checks dt against the stroke's speeds
    const double dt = s.config.dt;
    const std::uint64_t steps = std::uint64_t(std::llround(cycles * st->period / dt));
    const std::uint64_t done0 = std::uint64_t(std::llround((s.time - t_start) / dt));
    const std::uint64_t out_every = std::max<std::uint64_t>(1, std::uint64_t(c.output_interval * st->period / dt));

    // columns: per wing the y-force of the particles on each face
    std::vector<std::string> cols{"t", "theta_deg", "opening", "y", "ydot", "Fy_total"};
    std::apply([&](const auto&... part) {
        ((
             [&] {
                 using P = std::decay_t<decltype(part)>;
                 if constexpr (std::is_same_v<P, wing>) {
                     for (const char* f : {"inner", "outer", "hub", "tip", "edges"}) cols.push_back("Fy_" + part.name + "_" + f);
                 } else {
                     cols.push_back("Fy_" + part.name);
                 }
             }()),
         ...);
    }, body.parts);
    tellin::io::time_series ts(out + "/series.h5", cols, resumed ? std::optional<double>(s.time - t_start) : std::nullopt);
    auto record = [&] {
        std::vector<double> row{s.time - t_start, st->theta(s.time) * 180 / M_PI, st->opening(s.time) ? 1.0 : 0.0,
                                body.s, body.s_dot, body.axial_force};
        std::apply([&](const auto&... part) {
            ((
                 [&] {
                     using P = std::decay_t<decltype(part)>;
                     if constexpr (std::is_same_v<P, wing>) {
                         const bool right = part.name == "right_wing";
                         const auto& f = part.faces;  // +x, -x, +y(tip), -y(hub), +z, -z
                         row.push_back(f[right ? 1 : 0].force.y());
                         row.push_back(f[right ? 0 : 1].force.y());
                         row.push_back(f[3].force.y());
                         row.push_back(f[2].force.y());
                         row.push_back(f[4].force.y() + f[5].force.y());
                     } else {
                         row.push_back(part.total().force.y());
                     }
                 }()),
             ...);
        }, body.parts);
        ts.append(row);
    };
    if (!resumed) record();
    tellin::app::progress bar(c.variant + "/" + p.name, steps);
    double last_ckpt = bar.elapsed();
    for (std::uint64_t k = done0; k < steps; ++k) {
        s.step();
        if ((k + 1) % out_every == 0) record();
        bar.update(k + 1, s.time - t_start, s.particles.size());
        if (bar.elapsed() - last_ckpt > c.checkpoint_interval) {
            ts.flush();
            tellin::io::write_checkpoint(s, run_ckpt, tag + "/" + bed_key);
            last_ckpt = bar.elapsed();
        }
    }
    ts.flush();
    tellin::io::write_checkpoint(s, run_ckpt, tag + "/" + bed_key);
    tellin::io::write_snapshot(s, out + "/final.h5");

    // per-cycle net displacement from the recorded series
    const double tc_over_t = c.mass / (c.ps_l * st->period * st->period);
    const double wall_s = wall.elapsed();
    std::string summary = fmt::format(
        "variant = '{}'\npreset = '{}'\nparticles = {}\nsteps = {}\ndt = {}\nperiod = {}\ncycles = {}\nmass = {}\n"
        "Tc_over_T = {:.4g}\nL_over_d = {:.4g}\nS_over_d = {:.4g}\nphi0 = {:.4f}\nwall_time_s = {:.1f}\n"
        "final_y_over_L = {:.6g}\nremoved_outside = {}\n",
        c.variant, p.name, s.particles.size(), steps, dt, st->period, cycles, c.mass, tc_over_t,
        g.wing_length / p.diameter, g.gap / p.diameter, bed.phi, wall_s, body.s / g.wing_length, s.removed_outside);
    std::ofstream(out + "/summary.toml") << summary;
    fmt::print("\n{}", summary);
    fmt::print("time series: {}/series.h5, snapshot: {}/final.h5 (+ .xdmf for ParaView)\n", out, out);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    run_config c;
    tellin::app::options opt("tellin-swimmer", "Scallop-like swimmer in a granular bed (Nazemi & Xiao, J. Fluid Mech.)");
    opt.add("variant", c.variant, "scene: base, frictionless, one_wing, mid_body, rods");
    opt.add("preset", c.preset_name, "tiny, small, medium, full (see scenarios/scallop/presets.hpp)");
    opt.add("out", c.out, "output directory (default runs/<variant>_<preset>)");
    opt.add("beds", c.beds, "directory of prepared beds (reused across cases)");
    opt.add("swimmer.mass", c.mass, "swimmer mass m_s (kg)", 1e-9, 1e3);
    opt.add("swimmer.gap", c.gap, "hub gap S (m)", 0, 0.1);
    opt.add("swimmer.rod_diameter", c.rod_diameter, "mounting rod diameter (m), rods variant", 1e-5, 0.02);
    opt.add("stroke.period", c.period, "period T (s), 0 = preset", 0, 100);
    opt.add("stroke.cycles", c.cycles, "number of cycles, 0 = preset", 0, 1000);
    opt.add("stroke.theta_c", c.theta_c_deg, "closed angle (deg)", 0, 90);
    opt.add("stroke.theta_o", c.theta_o_deg, "open angle (deg)", 0, 90);
    opt.add("contact.mu", c.mu, "particle-particle / particle-swimmer friction (frictional variants)", 0, 10);
    opt.add("contact.wall_mu", c.wall_mu, "container wall friction", 0, 10);
    opt.add("contact.youngs_modulus", c.youngs, "E (Pa)", 1e3, 1e12);
    opt.add("contact.poisson_ratio", c.poisson, "nu", 0, 0.5);
    opt.add("contact.dissipation", c.dissipation, "A_gamma (s)", 0, 1);
    opt.add("particles.density", c.density, "rho (kg/m^3)", 1, 1e5);
    opt.add("particles.seed", c.seed, "random seed of the bed", 0, 1e15);
    opt.add("run.dt", c.dt, "time step (s), 0 = preset", 0, 1);
    opt.add("run.ke_threshold", c.ke_threshold, "equilibrium criterion: mean KE / (m g d)", 1e-12, 1);
    opt.add("run.output_interval", c.output_interval, "time-series interval in units of T", 1e-6, 1);
    opt.add("run.checkpoint_interval", c.checkpoint_interval, "wall seconds between checkpoints", 1, 1e6);
    opt.add("run.resume", c.resume, "resume from <out>/run.h5 if present");
    opt.add("analysis.ps_l", c.ps_l, "P_s L (N/m) for T_c/T", 1e-6, 1e6);
    try {
        if (!opt.parse(argc, argv)) return 0;
        const preset p = find_preset(c.preset_name);
        if (c.variant == "base") return run_case<base_swimmer>(c, p);
        if (c.variant == "frictionless") return run_case<frictionless_swimmer>(c, p);
        if (c.variant == "one_wing") return run_case<one_wing_swimmer>(c, p);
        if (c.variant == "mid_body") return run_case<mid_body_swimmer>(c, p);
        if (c.variant == "rods") return run_case<rod_swimmer>(c, p);
        tellin::fail("unknown variant '{}' (valid: base, frictionless, one_wing, mid_body, rods)", c.variant);
    } catch (const tellin::input_error& e) {
        fmt::print(stderr, "tellin-swimmer: error: {}\n", e.what());
        return 2;
    } catch (const tellin::io_error& e) {
        fmt::print(stderr, "tellin-swimmer: I/O error: {}\n", e.what());
        return 3;
    } catch (const std::exception& e) {
        fmt::print(stderr, "tellin-swimmer: {}\n", e.what());
        return 1;
    }
}
