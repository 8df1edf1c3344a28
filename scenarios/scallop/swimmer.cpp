// tellin-swimmer: one case of the scallop study.
//
//   tellin-swimmer --preset tiny                       # the base case, embedded defaults
//   tellin-swimmer --variant rods --preset small --out runs/rods_small
//   tellin-swimmer --config case.toml --swimmer.mass 2.38e-3 --stroke.period 0.05
//
// Protocol (paper section 2): insert particles above the swimmer (wings
// closed), settle under gravity, lower a deletion plane to the free surface
// H, equilibrate (mean kinetic energy per particle below run.ke_threshold x
// m g d), checkpoint the prepared bed, then run the cycles. A prepared bed
// is reused by every case with the same geometry, friction and preset.
#include <tellin/app/main.hpp>
#include <tellin/io/checkpoint.hpp>
#include <tellin/io/snapshot.hpp>
#include <tellin/io/time_series.hpp>

#include <filesystem>
#include <fstream>

#include "scallop/case.hpp"

namespace fs = std::filesystem;
using namespace scallop;

namespace {

/// Column names and values of the time series: per wing the y-force of the
/// particles on each face (inner, outer, hub end, tip end, top+bottom edges),
/// per other part its total y-force.
template <class Body>
std::vector<std::string> force_columns(const Body& body) {
    std::vector<std::string> cols;
    std::apply([&](const auto&... part) {
        ((
             [&] {
                 if constexpr (std::is_same_v<std::decay_t<decltype(part)>, wing>) {
                     for (const char* f : {"inner", "outer", "hub", "tip", "edges"}) cols.push_back("Fy_" + part.name + "_" + f);
                 } else {
                     cols.push_back("Fy_" + part.name);
                 }
             }()),
         ...);
    }, body.parts);
    return cols;
}

template <class Body>
void append_forces(const Body& body, std::vector<double>& row) {
    std::apply([&](const auto&... part) {
        ((
             [&] {
                 if constexpr (std::is_same_v<std::decay_t<decltype(part)>, wing>) {
                     // plate faces: +x, -x, +y (tip), -y (hub), +z, -z; see scenes.hpp
                     const bool right = part.name == "right_wing";
                     const auto& f = part.faces;
                     row.push_back(f[right ? 1 : 0].force.y());  // inner
                     row.push_back(f[right ? 0 : 1].force.y());  // outer
                     row.push_back(f[3].force.y());
                     row.push_back(f[2].force.y());
                     row.push_back(f[4].force.y() + f[5].force.y());
                 } else {
                     row.push_back(part.total().force.y());
                 }
             }()),
         ...);
    }, body.parts);
}

template <class Scene>
int run_case(const run_config& c, const preset& p) {
    const geometry g = make_geometry(c, p);
    auto st = make_stroke(c, p);
    validate_case(c, p, g, *st);
    const int cycles = c.cycles > 0 ? c.cycles : p.cycles;
    const auto snapshot_angles = parse_angles(c.snapshot_angles);

    const std::string out = c.out.empty() ? "runs/" + c.variant + "_" + p.name : c.out;
    if (c.out.empty() || c.beds == run_config{}.beds) fs::create_directories("runs");  // the defaults live under runs/
    for (const auto& dir : {out, c.beds}) {
        const fs::path parent = fs::absolute(dir).parent_path();
        if (!fs::is_directory(parent)) fail("output directory '{}': its parent '{}' does not exist", dir, parent.string());
        fs::create_directories(dir);
    }
    const std::string friction_tag = Scene::pp_friction::has_friction ? fmt::format("mu{}", c.mu) : "mu0";
    // Everything the prepared bed depends on (not the stroke, mass or period:
    // the mass/period sweep reuses one bed per geometry and friction).
    const std::string bed_key =
        fmt::format("{}_S{}_{}_wmu{}_E{}_A{}_rho{}_rod{}_{}_seed{}", c.variant == "frictionless" ? "base" : c.variant,
                    c.gap * 1e3, friction_tag, c.wall_mu, c.youngs, c.dissipation, c.density,
                    c.variant == "rods" ? c.rod_diameter * 1e3 : 0.0, p.name, c.seed);
    const std::string bed_path = c.beds + "/" + bed_key + ".h5";
    const std::string run_ckpt = out + "/run.h5";
    const std::string tag = "scallop/" + c.variant + "/" + bed_key;

    Scene s;
    configure(s, c, p, g, st);
    double t_start = 0;
    bool resumed = false;
    const tellin::app::progress wall("total", 1, 1e30);
    double prep_wall = 0;
    if (c.resume && fs::exists(run_ckpt) && fs::exists(out + "/run_meta.toml")) {
        tellin::io::read_checkpoint(s, run_ckpt, tag);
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
        prep_wall = wall.elapsed();
        fmt::print("prepared bed written to {} ({:.1f} s)\n", bed_path, prep_wall);
        t_start = s.time;
    }
    const auto bed = measure_bed(s, g, p.diameter);
    fmt::print("bed: {} particles, phi0 = {:.4f}, Z = {:.3f} (bulk, particle-particle contacts)\n", s.particles.size(),
               bed.phi, bed.coordination);
    st->start = t_start;
    auto& body = std::get<0>(s.bodies);
    body.free = true;
    if (!resumed) std::ofstream(out + "/run_meta.toml") << fmt::format("t_start = {:.17g}\n", t_start);
    if (resumed) tellin::enforce(s.time_step(), s.config.allow_unsafe_dt);  // keep the restored state bit-exact
    else s.initialize();  // the stroke starts: re-check dt against its speeds, evaluate the first forces
    const double dt = s.config.dt;
    const std::uint64_t steps = std::uint64_t(std::llround(cycles * st->period / dt));
    const std::uint64_t done0 = std::uint64_t(std::llround((s.time - t_start) / dt));
    const std::uint64_t out_every = std::max<std::uint64_t>(1, std::uint64_t(c.output_interval * st->period / dt));

    std::vector<std::string> cols{"t", "theta_deg", "opening", "y", "ydot", "Fy_total"};
    for (auto& col : force_columns(body)) cols.push_back(col);
    tellin::io::time_series ts(out + "/series.h5", cols, resumed ? std::optional<double>(s.time - t_start) : std::nullopt);
    auto record = [&] {
        std::vector<double> row{s.time - t_start, st->theta(s.time) * 180 / M_PI, st->opening(s.time) ? 1.0 : 0.0,
                                body.s, body.s_dot, body.axial_force};
        append_forces(body, row);
        ts.append(row);
    };
    if (!resumed) record();

    std::vector<std::string> snapshot_files;
    std::vector<double> snapshot_times;
    // Snapshots (and their contact forces) come from the last snapshot_cycles cycles.
    auto snapshot_cycle = [&](double t) {
        return !snapshot_angles.empty() && int(std::floor((t - t_start) / st->period)) >= cycles - c.snapshot_cycles;
    };
    auto maybe_snapshot = [&](double t_prev) {
        if (!snapshot_cycle(s.time)) return;
        const int cycle = int(std::floor((s.time - t_start) / st->period));
        const double a = st->theta(t_prev), b = st->theta(s.time);
        for (double target : snapshot_angles) {
            const bool open_hit = st->opening(s.time) && a < target && target <= b;
            const bool close_hit = !st->opening(s.time) && a > target && target >= b;
            if (!open_hit && !close_hit) continue;
            const std::string name = fmt::format("snap_c{}_{}_{:.0f}deg.h5", cycle, open_hit ? "opening" : "closing",
                                                 target * 180 / M_PI);
            tellin::io::write_snapshot(s, out + "/" + name);
            snapshot_files.push_back(out + "/" + name);
            snapshot_times.push_back(s.time - t_start);
        }
    };

    s.timers = {};
    tellin::app::progress bar(c.variant + "/" + p.name, steps);
    double last_ckpt = bar.elapsed();
    // Step by step where a snapshot may follow a step (the snapshot cycles)
    // and for the last step: those record pair forces (they cost ~5 %).
    // Between them the steps up to the next record run fused (scene::run:
    // one pass over the particles per step where step() makes two, with the
    // same arithmetic; the closing half kicks were 4 % of a small run).
    auto stepwise = [&](std::uint64_t k) { return k + 1 == steps || snapshot_cycle(s.time + dt); };
    for (std::uint64_t k = done0; k < steps;) {
        const double t_prev = s.time;
        std::uint64_t n = 1;
        if (!stepwise(k)) {
            n = std::min((k / out_every + 1) * out_every, steps - 1) - k;
            // stop short of the snapshot cycles, with two steps' margin for the round-off of the time
            while (n > 1 && snapshot_cycle(s.time + double(n + 2) * dt)) --n;
        }
        if (n == 1) {
            s.config.record_pair_forces = stepwise(k);
            s.step();
        } else {
            s.config.record_pair_forces = false;
            s.run(n);
        }
        k += n;
        if (k % out_every == 0) record();
        if (n == 1) maybe_snapshot(t_prev);  // a fused run ends before any snapshot cycle
        bar.update(k, s.time - t_start, s.particles.size());
        if (bar.elapsed() - last_ckpt > c.checkpoint_interval) {
            ts.flush();
            tellin::io::write_checkpoint(s, run_ckpt, tag);
            last_ckpt = bar.elapsed();
        }
    }
    if (steps % out_every != 0 && done0 < steps) record();  // the last state, so that the last cycle is complete
    const double stroke_wall = bar.elapsed();  // this session's stroke loop (after a resume: the remaining part)
    const double simulated = double(steps - done0) * dt;
    ts.flush();
    tellin::io::write_checkpoint(s, run_ckpt, tag);
    if (s.pair_forces_recorded()) tellin::io::write_snapshot(s, out + "/final.h5");
    else fmt::print("final.h5 kept: the stroke was already complete when this run resumed\n");  // no step ran
    if (!snapshot_files.empty()) tellin::io::write_xdmf_series(snapshot_files, snapshot_times, out + "/snapshots.xdmf");

    const auto dy = per_cycle_displacement(ts.column("t"), ts.column("y"), st->period, g.wing_length);
    double mean = 0, spread = 0;
    for (double v : dy) mean += v / dy.size();
    for (double v : dy) spread += (v - mean) * (v - mean) / std::max<std::size_t>(1, dy.size() - 1);
    spread = std::sqrt(spread);
    std::string dy_list;
    for (double v : dy) dy_list += fmt::format("{}{:.6g}", dy_list.empty() ? "" : ", ", v);
    const double tc_over_t = c.mass / (c.ps_l * st->period * st->period);
    std::string summary = fmt::format(
        "variant = '{}'\npreset = '{}'\nparticles = {}\nsteps = {}\ndt = {}\nperiod = {}\ncycles = {}\nmass = {}\n"
        "mu = {}\nTc_over_T = {:.4g}\nL_over_d = {:.4g}\nS_over_d = {:.4g}\nphi0 = {:.4f}\ncoordination = {:.4f}\n"
        "dy_over_L_per_cycle = [{}]\ndy_over_L_mean = {:.6g}\ndy_over_L_spread = {:.6g}\nfinal_y_over_L = {:.6g}\n"
        "wall_time_s = {:.1f}\npreparation_wall_time_s = {:.1f}\nremoved_outside = {}\nthreads = {}\n"
        "stroke_wall_time_s = {:.2f}\nwall_s_per_simulated_s = {:.2f}\nns_per_particle_step = {:.2f}\n"
        "split_pairs = {:.4f}\nsplit_walls = {:.4f}\nsplit_bodies = {:.4f}\nsplit_integrate = {:.4f}\nsplit_neighbor = {:.4f}\n",
        c.variant, p.name, s.particles.size(), steps, dt, st->period, cycles, c.mass,
        Scene::pp_friction::has_friction ? c.mu : 0.0, tc_over_t, g.wing_length / p.diameter, g.gap / p.diameter, bed.phi,
        bed.coordination, dy_list, mean, spread, body.s / g.wing_length, wall.elapsed(), prep_wall, s.removed_outside,
        omp_get_max_threads(), stroke_wall, simulated > 0 ? stroke_wall / simulated : 0.0,
        steps > done0 ? 1e9 * stroke_wall / (double(steps - done0) * double(s.particles.size())) : 0.0,
        s.timers.pairs / stroke_wall, (s.timers.boundaries - s.timers.bodies) / stroke_wall, s.timers.bodies / stroke_wall,
        s.timers.integrate / stroke_wall, s.timers.neighbor / stroke_wall);
    std::ofstream(out + "/summary.toml") << summary;
    fmt::print("\n{}", summary);
    fmt::print("time series: {}/series.h5, snapshot: {}/final.h5 (+ .xdmf for ParaView)\n", out, out);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    run_config c;
    tellin::app::options opt("tellin-swimmer", "Scallop-like swimmer in a granular bed (Nazemi & Xiao, J. Fluid Mech.)");
    add_options(opt, c);
    return tellin::app::guarded_main("tellin-swimmer", [&] {
        if (!opt.parse(argc, argv)) return 0;
        const preset p = find_preset(c.preset_name);
        if (c.variant == "base") return run_case<base_swimmer>(c, p);
        if (c.variant == "frictionless") return run_case<frictionless_swimmer>(c, p);
        if (c.variant == "one_wing") return run_case<one_wing_swimmer>(c, p);
        if (c.variant == "mid_body") return run_case<mid_body_swimmer>(c, p);
        if (c.variant == "rods") return run_case<rod_swimmer>(c, p);
        tellin::fail("unknown variant '{}' (valid: base, frictionless, one_wing, mid_body, rods)", c.variant);
    });
}
