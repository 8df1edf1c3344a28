// In-situ analysis of a scallop swimmer run (issue 6 part B, docs/analysis):
// runs one case (default: the base case at the `tiny` preset, bed reused from
// runs/beds like tellin-swimmer) and, at a set of wing angles in both
// strokes, evaluates on the live scene
//   N_c (|F| > F_c) and N_ROI in the moving region of interest,
//   Z in zones I (tip side) and II (hub side), split at r_g,
//   F_y on the inner/outer/hub/tip faces of the right wing;
// then, from the sampled y(t), ydot(t): dy/L per cycle, dt_R and dy_R after
// each stroke, dN_c (eq. 3.1) and T_c/T (eq. 3.2).
//
//   OMP_NUM_THREADS=1 build/examples/analysis/swimmer_analysis            # base, tiny
//   swimmer_analysis --preset ci --stroke.cycles 1 --analysis.angles 20,50,80
#include <tellin/analysis/contact_snapshot.hpp>
#include <tellin/analysis/face_forces.hpp>
#include <tellin/analysis/kinematics.hpp>
#include <tellin/analysis/phase_average.hpp>
#include <tellin/analysis/strong_contacts.hpp>
#include <tellin/analysis/zones.hpp>
#include <tellin/app/main.hpp>
#include <tellin/io/checkpoint.hpp>

#include <filesystem>
#include <numbers>

#include "scallop/case.hpp"
#include "scallop/prepared_bed.hpp"

namespace fs = std::filesystem;
namespace an = tellin::analysis;
using namespace scallop;

namespace {

template <class Scene>
int run(const run_config& c, const preset& p, const case_identity& id, const std::string& angle_list, double q) {
    const geometry g = make_geometry(c, p);
    auto st = make_stroke(c, p);
    validate_case(c, p, g, *st);
    const int cycles = c.cycles;
    Scene s;
    configure(s, c, p, g, st);
    // the same prepared beds as tellin-swimmer (scallop/prepared_bed.hpp)
    fs::create_directories(c.beds);
    tellin::app::require_writable_directory(c.beds, "bed directory (--beds)");
    double preparation_wall = 0;
    const bed_record bed_rec = obtain_bed(s, c, p, g, id, preparation_wall);
    const bed_stats bed{bed_rec.phi0, bed_rec.coordination};
    const double t0 = s.time, dt = s.config.dt, T = st->period, L = g.wing_length, omega = st->omega();
    st->start = t0;
    auto& body = std::get<0>(s.bodies);
    body.free = true;
    s.config.record_pair_forces = true;  // contact forces at every event (take_contacts)
    s.initialize();

    const auto events = an::angle_schedule(st->theta_c, st->theta_o, T, 0, cycles, parse_angles(angle_list));
    const double reach = 5 * p.diameter;
    double f_c = 0;
    std::vector<an::strong_count> closed(cycles), open(cycles);
    std::vector<an::strong_count> closed_q(cycles), open_q(cycles);
    std::vector<double> ts{0}, ys{body.s}, vs{body.s_dot};

    fmt::print("{} particles, phi0 = {:.3f}, d = {} mm, dt = {} s, T = {} s, {} cycles, ROI 55 x 40 x 25 mm, zones 5d = {} mm\n",
               s.particles.size(), bed.phi, p.diameter * 1e3, dt, T, cycles, reach * 1e3);
    fmt::print("{:>5} {:>8} {:>7} {:>6} {:>5} {:>6} {:>7} {:>6} {:>6} {:>4} {:>6} {:>4} {:>9} {:>9} {:>9} {:>9}\n", "cycle",
               "stroke", "theta", "t/T", "N_c", "N_ROI", "N_c(q)", "r_g/L", "Z_I", "n_I", "Z_II", "n_II", "Fy_in",
               "Fy_out", "Fy_hub", "Fy_tip");
    // a quarter period past the last cycle, so the retardation after its closing stroke is seen
    const std::uint64_t steps = std::uint64_t(std::llround((cycles + 0.25) * T / dt));
    std::size_t next = 0;
    for (std::uint64_t k = 0;; ++k) {
        while (next < events.size() && s.time - t0 >= events[next].time - dt / 2) {
            const auto& e = events[next++];
            const auto contacts = an::take_contacts(s);
            if (f_c == 0) {  // the paper's recipe: top 0.1 % of the system at theta_c, fixed for the run
                f_c = an::reference_threshold(contacts);
                fmt::print("F_c = {:.4f} mN (top 0.1 % of {} contacts at theta = {:.0f} deg), <F> = {:.4f} mN\n", f_c * 1e3,
                           contacts.pair_count(), e.theta * 180 / std::numbers::pi, an::mean_force(contacts.force) * 1e3);
            }
            const auto roi = an::roi_around(body);
            const auto n = an::count_strong(contacts, roi, f_c);
            const auto nq = an::count_strong(contacts, roi, an::snapshot_threshold(contacts, {an::threshold_rule::quantile, q}));
            const double r_g = an::gyration_distance(body.s_dot, e.theta, omega);
            const auto z = an::coordination_in_zones(contacts, an::wing_frames(body), r_g, reach);
            const auto f = an::wing_face_fy(std::get<0>(body.parts));
            const bool closed_state = !e.opening && std::abs(e.theta - st->theta_c) < 1e-9;
            const bool open_state = e.opening && std::abs(e.theta - st->theta_o) < 1e-9;
            if (closed_state) closed[e.cycle] = n, closed_q[e.cycle] = nq;
            if (open_state) open[e.cycle] = n, open_q[e.cycle] = nq;
            fmt::print("{:>5} {:>8} {:>7.1f} {:>6.3f} {:>5} {:>6} {:>7} {:>6.3f} {:>6.2f} {:>4} {:>6.2f} {:>4} {:>9.2e} {:>9.2e} {:>9.2e} {:>9.2e}\n",
                       e.cycle, e.opening ? "opening" : "closing", e.theta * 180 / std::numbers::pi, (s.time - t0) / T, n.strong, n.total,
                       nq.strong, r_g / L, z.z_tip, z.n_tip, z.z_hub, z.n_hub, f[an::inner], f[an::outer], f[an::hub_end],
                       f[an::tip_end]);
        }
        if (k >= steps) break;
        s.step();
        ts.push_back(s.time - t0);
        ys.push_back(body.s);
        vs.push_back(body.s_dot);
    }

    const an::trajectory tr{ts, ys, vs};
    const auto dy = an::cycle_displacements(tr, T, L);
    const auto m = an::summarise(dy);
    std::string list;
    for (double v : dy) list += fmt::format("{}{:+.4f}", list.empty() ? "" : ", ", v);
    fmt::print("\ndy/L per cycle: [{}], mean {:+.4f} +/- {:.4f} (spread over {} cycles)\n", list, m.mean, m.spread, m.n);
    const auto ret = an::retardations(tr, T);
    for (std::size_t k = 0; k < ret.size(); ++k) {
        const auto& o = ret[k].after_opening;
        const auto& cl = ret[k].after_closing;
        fmt::print("cycle {}: after opening dt_R/T = {:.4f}, dy_R/L = {:+.4f}{} | after closing dt_R/T = {:.4f}, dy_R/L = {:+.4f}{}\n",
                   k, o.dt / T, o.dy / L, o.found ? "" : " (no reversal)", cl.dt / T, cl.dy / L, cl.found ? "" : " (no reversal)");
    }
    const auto d = an::mean_delta_strong(closed, open);
    const auto dq = an::mean_delta_strong(closed_q, open_q);
    fmt::print("dN_c = N_c(theta_c) - N_c(theta_o) (eq. 3.1), mean over cycles: {:+.1f} (fixed F_c), {:+.1f} (per-snapshot q = {}); "
               "d(N_c/N_ROI) = {:+.5f}\n", d.delta_nc, dq.delta_nc, q, d.delta_fraction);
    fmt::print("T_c/T = {:.3e} (P_s L = {} N/m, eq. 3.2); with this bed's phi0 and H0: {:.3e}\n",
               an::coasting_ratio(c.mass, T, c.ps_l), c.ps_l,
               an::coasting_ratio(c.mass, T, an::hydrostatic_ps_l(c.density, bed.phi, g.depth, L)));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    run_config c;
    std::string angles = "20,29,40,50,60,71,80";
    double q = 1e-3;
    tellin::app::options opt("swimmer_analysis", "In-situ contact and kinematics analysis of one scallop case");
    add_options(opt, c);
    opt.add("analysis.angles", angles, "wing angles (deg) evaluated in both strokes; include theta_c and theta_o for dN_c");
    opt.add("analysis.quantile", q, "per-snapshot threshold S^-1(q) shown next to the fixed F_c", 1e-6, 1);
    opt.role(tellin::app::key_role::output, {"analysis.angles", "analysis.quantile"});
    return tellin::app::guarded_main("swimmer_analysis", [&] {
        if (!opt.parse(argc, argv)) return 0;
        const preset p = find_preset(c.preset_name);
        resolve_defaults(c, p);
        const case_identity id = identify(opt);
        if (c.variant == "base") return run<base_swimmer>(c, p, id, angles, q);
        if (c.variant == "frictionless") return run<frictionless_swimmer>(c, p, id, angles, q);
        if (c.variant == "one_wing") return run<one_wing_swimmer>(c, p, id, angles, q);
        if (c.variant == "mid_body") return run<mid_body_swimmer>(c, p, id, angles, q);
        if (c.variant == "rods") return run<rod_swimmer>(c, p, id, angles, q);
        tellin::fail("swimmer_analysis: variant '{}' (valid: base, frictionless, one_wing, mid_body, rods)", c.variant);
    });
}
