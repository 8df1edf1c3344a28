#pragma once
// One case of the scallop study: its configuration, the preparation protocol
// and the measurements of a prepared bed, shared by tellin-swimmer and the
// scenario tests.
#include <tellin/app/interrupt.hpp>
#include <tellin/app/options.hpp>
#include <tellin/app/parameters.hpp>
#include <tellin/app/progress.hpp>
#include <tellin/particles/insertion.hpp>
#include <tellin/scene/bed_preparation.hpp>
#include <tellin/scene/domain_grid.hpp>

#include <boost/hana/adapt_struct.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "scallop/presets.hpp"
#include "scallop/scenes.hpp"

namespace scallop {

/// One case's configuration. Every member but the variant is declared in
/// `info` (key, help, unit, range; core/parameters.hpp), from which come the
/// flags and TOML keys (add_options), the range checks and the case's
/// /parameters datasets; the plugins' parameters are nested under their
/// own declarations (contact.youngs_modulus, contact.mu, contact.wall_mu).
struct run_config {
    std::string variant = "base";  // one of `variants` (scenes.hpp)
    std::string preset_name = "tiny";
    std::string out;  // default runs/<variant>_<preset>
    std::string beds = "runs/beds";
    double mass = 0.60e-3;
    double period = 0;  // 0 = preset
    int cycles = 0;     // 0 = preset
    double tail = 0;
    double theta_c_deg = 20, theta_o_deg = 80;
    double gap = geometry{}.gap;
    double wing_length = geometry{}.wing_length;
    double rod_diameter = geometry{}.rod_diameter;
    law::parameters contact{};               // defaults: the paper's table 1
    frictional::parameters friction{};       // particle-particle and particle-swimmer (frictional variants)
    frictional::parameters wall_friction{};  // container walls, frictional in every variant
    double density = 1050;
    std::int64_t seed = 1;
    double dt = 0;                    // 0 = preset
    double stroke_dt = 0;             // the stroke's time step; 0 = dt (the bed is prepared at dt either way)
    std::string sum_order = "tiles";  // the pair loads' order (tellin::sum_order)
    std::string domains = "auto";     // under mpirun: the grid of domains (tellin/mpi/grid_domain.hpp)
    double ke_threshold = 1e-5;
    double output_interval = 0.002;
    double checkpoint_interval = 120;
    double max_lost_fraction = 0.01;  // particles that may leave the domain, of those in it
    // The largest particle-particle overlap over the smaller radius. The
    // study's own runs (E = 1 MPa) reach 0.10 (base case) to 0.23 (2.38 g at
    // T = 0.05 s) at the coarse `ci` preset, 0.06-0.09 in `small` and `full`
    // snapshots; a state past half the radius is no packing any contact law describes.
    double max_overlap = 0.5;
    bool fresh = false;
    std::string snapshot_angles;  // e.g. "25,50,75"
    int snapshot_cycles = 1;
    std::string probe_angles;  // scallop/probes.hpp
    double ps_l = 2.91;        // one value for all cases, as in the paper

    // The role says what a change does to a run directory (core/parameters.hpp):
    // run_result keys change the run but not the prepared bed, which is made
    // with the wings closed before the stroke starts (a key wrongly left at
    // result only stops a bed from being shared, never lets a wrong one be
    // reused); ps_l only scales the reported T_c/T, and the summary is
    // rewritten from the checkpoint at every invocation.
    static constexpr auto operational = tellin::parameter_role::operational;
    static constexpr auto run_result = tellin::parameter_role::run_result;
    static constexpr auto extent = tellin::parameter_role::extent;
    static constexpr auto output = tellin::parameter_role::output;
    static constexpr std::array info{
        parameter_info{
            "preset_name", "tiny, small, medium, full (see scenarios/scallop/presets.hpp)", "", {}, "preset"},
        parameter_info{"out", "output directory (default runs/<variant>_<preset>)", "", {}, "out", operational},
        parameter_info{"beds", "directory of prepared beds (reused across cases)", "", {}, "beds", operational},
        parameter_info{"mass", "swimmer mass m_s", "kg", {1e-9, 1e4}, "swimmer.mass", run_result},
        parameter_info{"period", "period T, 0 = preset", "s", {0, 100}, "stroke.period", run_result},
        parameter_info{"cycles", "number of cycles, 0 = preset", "1", {0, 1000}, "stroke.cycles", extent},
        parameter_info{"tail",
                       "periods the stroke goes on after the last cycle (for its last retardation)",
                       "1",
                       {0, 0.99},
                       "stroke.tail",
                       extent},
        parameter_info{"theta_c_deg", "closed angle", "deg", {0, 90}, "stroke.theta_c"},
        parameter_info{"theta_o_deg", "open angle", "deg", {0, 90}, "stroke.theta_o", run_result},
        parameter_info{"gap", "hub gap S", "m", {0, 0.1}, "swimmer.gap"},
        parameter_info{"wing_length", "wing length L, hinge to tip", "m", {0, 0.1, true, false}, "swimmer.wing_length"},
        parameter_info{
            "rod_diameter", "mounting rod diameter, rods variant", "m", {1e-5, 0.02}, "swimmer.rod_diameter"},
        parameter_info{"contact", "the contact law", "", {}, "contact.{}"},
        parameter_info{"friction", "particle-particle and particle-swimmer friction", "", {}, "contact.{}"},
        parameter_info{"wall_friction", "container wall friction", "", {}, "contact.wall_{}"},
        parameter_info{"density", "particle density rho", "kg/m^3", {1, 1e5}, "particles.density"},
        parameter_info{"seed", "random seed of the bed", "1", {0, 1e15}, "particles.seed"},
        parameter_info{"dt", "time step, 0 = preset", "s", {0, 1}, "run.dt"},
        parameter_info{"stroke_dt",
                       "time step of the stroke, the bed prepared at run.dt all the same (a time-step study on one "
                       "bed); 0 = run.dt",
                       "s",
                       {0, 1},
                       "run.stroke_dt",
                       run_result},
        parameter_info{"sum_order",
                       "order of each particle's pair loads: tiles (fastest) or ids (the same bits for any order of "
                       "the particles, as a run split across processes has)",
                       "",
                       {},
                       "run.sum_order"},
        parameter_info{"domains",
                       "under mpirun: the grid of domains along x, y, z, AxBxC (0: chosen; 4x1x1: slabs along x), or "
                       "auto (the least cut area); any grid gives the same bits",
                       "",
                       {},
                       "run.domains",
                       operational},
        parameter_info{"ke_threshold", "equilibrium criterion: mean KE / (m g d)", "1", {1e-12, 1}, "run.ke_threshold"},
        parameter_info{
            "output_interval", "time-series interval in units of T", "1", {1e-6, 1}, "run.output_interval", run_result},
        parameter_info{"checkpoint_interval",
                       "wall seconds between checkpoints (0 = after every output row: for fault tests)",
                       "1",
                       {0, 1e6},
                       "run.checkpoint_interval",
                       operational},
        parameter_info{"max_lost_fraction",
                       "the most particles that may leave the domain, as a fraction of those in it (during the bed "
                       "preparation, and during the stroke); past it the run stops (exit 4, complete = false)",
                       "1",
                       {0, 1},
                       "run.max_lost_fraction",
                       operational},
        parameter_info{"max_overlap",
                       "the largest particle-particle overlap over the smaller radius a run may reach (checked at "
                       "output rows at least 100 steps apart, at the end and when the bed is prepared); past it the "
                       "run stops (exit 4, complete = false)",
                       "1",
                       {0, 1, true, false},
                       "run.max_overlap",
                       operational},
        parameter_info{"fresh",
                       "move the outputs of an earlier run in --out to <out>/replaced/N and start over",
                       "",
                       {},
                       "run.fresh",
                       operational},
        parameter_info{"snapshot_angles",
                       "wing angles (deg, comma list) for snapshots in both strokes",
                       "",
                       {},
                       "output.snapshot_angles",
                       output},
        parameter_info{
            "snapshot_cycles", "take snapshots in the last N cycles", "1", {0, 1000}, "output.snapshot_cycles", output},
        parameter_info{"probe_angles",
                       "wing angles (deg, comma list, within [theta_c, theta_o]) for contact probes in both strokes of "
                       "every cycle",
                       "",
                       {},
                       "analysis.probe_angles",
                       output},
        parameter_info{"ps_l", "P_s L for T_c/T", "N/m", {1e-6, 1e6}, "analysis.ps_l", operational},
    };
};

}  // namespace scallop

BOOST_HANA_ADAPT_STRUCT(scallop::run_config, preset_name, out, beds, mass, period, cycles, tail, theta_c_deg,
                        theta_o_deg, gap, wing_length, rod_diameter, contact, friction, wall_friction, density, seed,
                        dt, stroke_dt, sum_order, domains, ke_threshold, output_interval, checkpoint_interval,
                        max_lost_fraction, max_overlap, fresh,
                        snapshot_angles, snapshot_cycles, probe_angles, ps_l);
static_assert(tellin::is_described<scallop::run_config>);

namespace scallop {

inline void add_options(tellin::app::options& opt, run_config& c) {
    opt.add("variant", c.variant, "scene: " + variant_list());
    tellin::app::add_parameters(opt, c, "{}");  // every other key, with its role, from run_config::info
    // Keys declared after the first runs keep those runs' identities at their
    // defaults (the behaviour those runs had).
    opt.added_later({"contact.clamp_attractive", "swimmer.wing_length", "run.sum_order", "run.stroke_dt"});
}

/// The effective configuration: the preset's defaults filled in, so that the
/// identity depends on what is run, not on how it was asked for.
inline void resolve_defaults(run_config& c, const preset& p) {
    if (c.period == 0) c.period = p.period;
    if (c.dt == 0) c.dt = p.dt;
    if (c.cycles == 0) c.cycles = p.cycles;
    // particle-particle and -swimmer friction do not exist there
    if (c.variant == "frictionless") c.friction.friction_coefficient = 0;
}

inline geometry make_geometry(const run_config& c, const preset& p) {
    geometry g;
    g.width = p.width;
    g.height = p.height;
    g.depth = p.depth;
    g.gap = c.gap;
    g.wing_length = c.wing_length;
    g.rod_diameter = c.rod_diameter;
    return g;
}

/// The stroke, held closed until `start` is set.
inline std::shared_ptr<stroke> make_stroke(const run_config& c, const preset& p) {
    auto st = std::make_shared<stroke>();
    st->theta_c = c.theta_c_deg * std::numbers::pi / 180;
    st->theta_o = c.theta_o_deg * std::numbers::pi / 180;
    st->period = c.period > 0 ? c.period : p.period;
    st->start = 1e300;
    return st;
}

/// Geometric consistency of a case: clear errors naming the values.
inline void validate_case(const run_config& c, const preset& p, const geometry& g, const stroke& st) {
    (void)tellin::parse_sum_order(c.sum_order);  // a misspelling stops the case before its bed
    (void)tellin::parse_grid_shape(c.domains);
    if (!(st.theta_o > st.theta_c))
        tellin::fail("stroke.theta_o = {} deg must exceed stroke.theta_c = {} deg", c.theta_o_deg, c.theta_c_deg);
    const double reach = std::max(g.gap / 2 + g.wing_length * std::sin(st.theta_o), g.wing_length);
    if (!(reach + p.diameter < g.width / 2))
        tellin::fail("container width {} m is too small for the swimmer (wings reach |x| = {} m, plus d = {} m)",
                     g.width, reach, p.diameter);
    if (!(g.depth + g.wing_length / 2 < g.height && g.depth > g.wing_length / 2))
        tellin::fail("swimmer depth {} m puts the wings outside the bed of height {} m", g.depth, g.height);
    // Steps are counted in 64 bits and each phase must end: a time step so small
    // that a settling phase or the stroke would take more than max_steps is
    // refused before any work (run.dt = 1e-300 s once wrapped the count).
    constexpr double max_steps = 1e12;
    const double dt = c.dt > 0 ? c.dt : p.dt, stroke_dt = c.stroke_dt > 0 ? c.stroke_dt : dt;
    if (!(p.settle_max / dt <= max_steps))
        tellin::fail("run.dt = {:g} s makes a settling phase of {:g} s take {:.3g} steps; at most {:g}", dt, p.settle_max,
                     p.settle_max / dt, max_steps);
    const double stroke_steps = (c.cycles + c.tail) * st.period / stroke_dt;
    if (!(stroke_steps <= max_steps))
        tellin::fail("the stroke's time step {:g} s makes {} cycles of T = {:g} s take {:.3g} steps; at most {:g}",
                     stroke_dt, c.cycles, st.period, stroke_steps, max_steps);
}

template <class Scene>
void configure(Scene& s, const run_config& c, const preset& p, const geometry& g, std::shared_ptr<const stroke> st) {
    s.law = law(c.contact);
    if constexpr (Scene::pp_friction::has_friction) s.friction_pp = frictional(c.friction);
    if constexpr (Scene::pb_friction::has_friction) s.friction_pb = frictional(c.friction);
    s.friction_pw = frictional(c.wall_friction);
    s.config.dt = c.dt > 0 ? c.dt : p.dt;
    s.config.skin = 0.15 * p.diameter;
    s.config.pair_sum_order = tellin::parse_sum_order(c.sum_order);
    const double half_w = g.width / 2;
    const aabb container{vec3(-half_w, -half_w, 0), vec3(half_w, half_w, 2.6 * g.height)};
    s.config.domain = {container.lo - vec3::Constant(p.diameter), container.hi + vec3::Constant(p.diameter)};
    s.walls.place(container);
    s.config.characteristic_speed = st->omega() * g.wing_length;
    build_swimmer(s, g, st, c.mass);
}

/// True when a sphere at x of radius r is clear of every part of the swimmer.
template <class Scene>
bool clear_of_swimmer(const Scene& s, const vec3& x, double r) {
    bool clear = true;
    std::apply(
        [&](const auto&... part) {
            ((clear = clear && part.shape.closest(part.rotation.transpose() * (x - part.origin)).distance > r), ...);
        },
        std::get<0>(s.bodies).parts);
    return clear;
}

/// The preparation protocol of the paper (section 2), tellin's bed protocol
/// (scene/bed_preparation.hpp) with the study's numbers: insert above the
/// swimmer with the wings closed, settle, lower a deletion plane to H,
/// equilibrate. It goes on from `st` (a state read from the preparation's
/// checkpoint with the scene, or a new one) and checkpoints through `ck`; it
/// returns the wall time of the whole preparation, over all its processes.
template <class Scene>
double prepare(Scene& s, const run_config& c, const preset& p, const geometry& g, preparation_state& st,
               const preparation_checkpoints& ck, bool quiet = false) {
    const bed_protocol protocol{.diameter = p.diameter,
                                .settle_threshold = 10 * c.ke_threshold,
                                .settle_max = p.settle_max,
                                .cut_height = g.height,
                                .plane_speed = 0.1,
                                .equilibrate_threshold = c.ke_threshold,
                                .equilibrate_max = p.settle_max / 2};
    auto insert = [&](Scene& bed) {
        polydisperse_spheres gen({.mean_diameter = p.diameter,
                                  .half_width = 0.12 * p.diameter,
                                  .density = c.density,
                                  .seed = std::uint64_t(c.seed)});
        const double half_w = g.width / 2;
        const double v_mean = std::numbers::pi / 6 * std::pow(p.diameter, 3) * (1 + 0.12 * 0.12);  // <d^3>, uniform d
        const std::size_t target = std::size_t(1.12 * 0.62 * g.width * g.width * g.height / v_mean);
        const double fill = std::min(2.5 * g.height, target * v_mean / (0.30 * g.width * g.width));
        bed.initialize();  // places the swimmer with the wings closed
        const auto rep = insert_random(bed.particles, gen, {vec3(-half_w, -half_w, 0), vec3(half_w, half_w, fill)},
                                       target, [&](const vec3& x, double r) { return clear_of_swimmer(bed, x, r); });
        if (!quiet)
            fmt::print("inserted {} particles in z < {:.1f} mm ({} found no room)\n", rep.inserted, fill * 1e3,
                       rep.failed);
    };
    return prepare_bed(s, protocol, insert, st, ck, quiet);
}

/// The same in one go, without checkpoints (tests, examples).
template <class Scene>
double prepare(Scene& s, const run_config& c, const preset& p, const geometry& g, bool quiet = false) {
    preparation_state st;
    return prepare(s, c, p, g, st, preparation_checkpoints{}, quiet);
}

/// Copy the particles of a prepared bed into another scene, leaving out those
/// that would overlap its swimmer (a variant with extra parts reusing the
/// base bed, as the scenario tests do).
template <class From, class To>
std::size_t copy_bed(const From& bed, To& s, double max_overlap_fraction = 0.05) {
    s.initialize();
    std::size_t skipped = 0;
    const auto& P = bed.particles;
    for (std::size_t i = 0; i < P.size(); ++i) {
        if (!clear_of_swimmer(s, P.x[i], (1 - max_overlap_fraction) * P.radius[i])) {
            ++skipped;
            continue;
        }
        const double rho = P.mass[i] / (4.0 / 3 * std::numbers::pi * std::pow(P.radius[i], 3));
        s.particles.add(P.x[i], P.v[i], P.radius[i], rho);
    }
    s.particles_changed();
    return skipped;
}

struct bed_stats {
    double phi = 0;           // packing fraction in the bulk
    double coordination = 0;  // mean particle-particle contacts per bulk particle
};

/// Packing fraction and coordination number of the bulk: the container less
/// 2 d at the walls, floor and free surface, less a box 2 d around the
/// swimmer (wings open or closed). Spheres are counted by their centres, so
/// the estimate carries an error of order d / (region size).
template <class Scene>
bed_stats measure_bed(const Scene& s, const geometry& g, double d) {
    const double hw = g.width / 2 - 2 * d;
    const tellin::aabb region{tellin::vec3(-hw, -hw, 2 * d), tellin::vec3(hw, hw, g.height - 2 * d)};
    const double reach = g.gap / 2 + g.wing_length + 2 * d;
    const tellin::aabb swimmer{tellin::vec3(-reach, -2 * d, g.hub_z() - g.wing_length / 2 - 2 * d),
                               tellin::vec3(reach, g.wing_length + 2 * d, g.hub_z() + g.wing_length / 2 + 2 * d)};
    auto volume = [](const tellin::aabb& b) {
        const tellin::vec3 e = b.extent().cwiseMax(0.0);
        return e.x() * e.y() * e.z();
    };
    const tellin::aabb both{region.lo.cwiseMax(swimmer.lo), region.hi.cwiseMin(swimmer.hi)};
    const double bulk_volume = volume(region) - volume(both);
    const auto& P = s.particles;
    std::vector<int> contacts(P.size(), 0);
    s.for_each_touching_pair([&](std::size_t i, std::size_t j, std::size_t, const vec3&, double) {
        ++contacts[i];
        ++contacts[j];
    });
    double vol = 0, z_sum = 0, n = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
        if (!region.contains(P.x[i]) || swimmer.contains(P.x[i])) continue;
        vol += 4.0 / 3 * std::numbers::pi * std::pow(P.radius[i], 3);
        z_sum += contacts[i];
        ++n;
    }
    return {vol / bulk_volume, n > 0 ? z_sum / n : 0};
}

/// Net displacement per cycle (in units of L) from a sampled y(t), t from the stroke start.
inline std::vector<double> per_cycle_displacement(const std::vector<double>& t, const std::vector<double>& y,
                                                  double period, double length) {
    std::vector<double> out;
    auto y_at = [&](double tt) {
        for (std::size_t k = 1; k < t.size(); ++k)
            if (t[k] >= tt) return y[k - 1] + (y[k] - y[k - 1]) * (tt - t[k - 1]) / (t[k] - t[k - 1]);
        return y.back();
    };
    if (t.empty()) return out;
    // the last sample may fall a fraction of a step short of k T
    for (int k = 1; k * period <= t.back() + 1e-3 * period; ++k)
        out.push_back((y_at(k * period) - y_at((k - 1) * period)) / length);
    return out;
}

/// The largest particle-particle overlap over the smaller radius of the pair
/// (0 without contacts), a measure of how far the state is from any contact
/// law's validity: soft-sphere laws assume overlaps of a few per cent.
template <class Scene>
double largest_overlap_ratio(const Scene& s) {
    double worst = 0;
    const auto& r = s.particles.radius;
    s.for_each_touching_pair([&](std::size_t i, std::size_t j, std::size_t, const tellin::vec3&, double xi) {
        worst = std::max(worst, xi / std::min(r[i], r[j]));
    });
    return worst;
}

/// Why a state is out of the run's bounds ("" if it is within them):
/// `lost` of `lost + kept` particles left the domain, the largest overlap
/// ratio is `overlap`; `when` says where it was found.
inline std::string out_of_bounds(std::uint64_t lost, std::uint64_t kept, double overlap, const run_config& c,
                                 const std::string& when) {
    const double total = double(lost + kept);
    const double fraction = total > 0 ? double(lost) / total : 0.0;
    if (fraction > c.max_lost_fraction)
        return fmt::format(
            "{}: {} of {} particles ({:.3g} %) left the domain, more than run.max_lost_fraction = {:g} ({:.3g} %) "
            "allows; the state is not a result (a material too soft for its load, a time step too large, a wall "
            "missing?)",
            when, lost, lost + kept, 100 * fraction, c.max_lost_fraction, 100 * c.max_lost_fraction);
    if (!(overlap <= c.max_overlap))
        return fmt::format(
            "{}: the largest particle-particle overlap is {:.3g} of the smaller radius, more than run.max_overlap = "
            "{:g} allows; the state is not a result (a material too soft for its load, a time step too large?)",
            when, overlap, c.max_overlap);
    return "";
}

/// Parse "25, 50,75" into radians; errors name `key`.
inline std::vector<double> parse_angles(const std::string& text, const char* key = "output.snapshot_angles") {
    std::vector<double> out;
    std::size_t pos = 0;
    while (pos < text.size()) {
        const std::size_t next = text.find(',', pos);
        const std::string item = text.substr(pos, next == std::string::npos ? std::string::npos : next - pos);
        if (item.find_first_not_of(" \t") != std::string::npos) {
            std::size_t used = 0;
            double v = 0;
            try {
                v = std::stod(item, &used);
            } catch (const std::exception&) {
                tellin::fail("{}: '{}' is not a number", key, item);
            }
            if (item.find_first_not_of(" \t", used) != std::string::npos)
                tellin::fail("{}: '{}' is not a number", key, item);
            if (!(v >= 0 && v <= 90)) tellin::fail("{}: {} deg is out of range [0, 90]", key, v);
            out.push_back(v * std::numbers::pi / 180);
        }
        if (next == std::string::npos) break;
        pos = next + 1;
    }
    return out;
}

}  // namespace scallop
