#pragma once
// Contact probes: a compact record of the contact network at chosen wing
// angles, in both strokes of every cycle, taken in situ by tellin-swimmer
// (--analysis.probe_angles). A probe is what the strong-contact, force-
// distribution and zone figures need (paper section 3.2, figures 4, 5b, 7c,
// 9b, 11, 12) at a fraction of a snapshot's size:
//
//   every particle-particle contact force |F_n + F_t| and whether its
//   contact point lies in the region of interest (ROI, 55 x 40 x 25 mm
//   around the swimmer), so that N_c, N_ROI and dN_c (eq. 3.1) follow for
//   any threshold afterwards (F_c fixed per medium, k <F>, S^-1(q));
//   Z in zones I and II (split at the gyration distance r_g);
//   the mobilised mass and momentum (|v| > 0.33 omega L, figure 8);
//   the swimmer's position and velocity.
//
// The schedule is in steps from the stroke start, computed once (an event at
// time t is taken after step round(t / dt)), so a resumed run takes exactly
// the probes it would have taken: every probe is its own file, written whole
// (temporary file, then rename) when taken; a probe taken after the last
// checkpoint is taken again, identically, by the resume.
//
// theta_c is reached at the end of each closing stroke (the fully closed
// state of cycle k, "closing" in cycle k) and at the start of the opening
// stroke of cycle k + 1: the same instant, probed once. The start of cycle 0
// is the prepared, static bed ("static").
#include <tellin/analysis/contact_snapshot.hpp>
#include <tellin/analysis/mobilised.hpp>
#include <tellin/analysis/phase_average.hpp>
#include <tellin/analysis/strong_contacts.hpp>
#include <tellin/analysis/zones.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/io/text_file.hpp>

#include <fmt/core.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

namespace scallop {

inline constexpr const char* probe_format_name = "tellin-probe";
inline constexpr int probe_format_version = 1;

struct probe_event {
    std::uint64_t step = 0;  // steps from the stroke start
    int cycle = 0;
    bool opening = true;
    double theta_deg = 0;
    bool is_static = false;  // the prepared bed at the stroke start

    [[nodiscard]] std::string file_name() const {
        if (is_static) return "probes/static.h5";
        return fmt::format("probes/c{:03d}_{}_{:g}deg.h5", cycle, opening ? "opening" : "closing", theta_deg);
    }
};

/// Every probe of a run of `cycles` cycles and a tail of `tail` periods, at
/// the wing angles `angles_rad` (each in [theta_c, theta_o]; errors name
/// `key`), sorted by step. Snapshots use the same schedule.
inline std::vector<probe_event> probe_schedule(const std::vector<double>& angles_rad, double theta_c, double theta_o,
                                               double period, double dt, int cycles, double tail,
                                               const char* key = "analysis.probe_angles") {
    std::vector<probe_event> out;
    if (angles_rad.empty()) return out;
    for (double a : angles_rad)
        if (a < theta_c - 1e-9 || a > theta_o + 1e-9)
            tellin::fail("{}: {:g} deg is outside the stroke [theta_c, theta_o] = [{:g}, {:g}] deg", key, a * 180 / std::numbers::pi, theta_c * 180 / std::numbers::pi, theta_o * 180 / std::numbers::pi);
    const double end = (cycles + tail) * period;
    for (const auto& e : tellin::analysis::angle_schedule(theta_c, theta_o, period, 0, cycles + 1, angles_rad)) {
        if (e.time > end + dt / 2) continue;
        const bool at_closed = std::abs(e.theta - theta_c) < 1e-9;
        if (e.opening && at_closed && e.cycle > 0) continue;  // = the end of the previous closing stroke
        probe_event p;
        p.step = std::uint64_t(std::llround(e.time / dt));
        p.cycle = e.cycle;
        p.opening = e.opening;
        p.theta_deg = std::round(e.theta * 180 / std::numbers::pi * 1e6) / 1e6;
        p.is_static = e.opening && at_closed && e.cycle == 0;
        out.push_back(p);
    }
    return out;
}

/// The first event of a schedule still to take: a fresh run takes all of
/// them (the stroke start's too); a run resumed at step `done` has taken
/// those up to it, before that checkpoint was written.
inline std::size_t first_to_take(const std::vector<probe_event>& events, std::uint64_t done, bool resumed) {
    std::size_t k = 0;
    while (k < events.size() && (resumed ? events[k].step <= done : events[k].step < done)) ++k;
    return k;
}

/// Take the probe `e` of the live scene (whose last step recorded its pair
/// forces) into `path`. reach: the zones' distance from a wing (5 d).
template <class Scene, class Body>
void write_probe(const Scene& s, const Body& body, const probe_event& e, double omega, double wing_length, double reach,
                 double t_from_start, const std::string& identity_digest, const std::string& path) {
    namespace an = tellin::analysis;
    const auto contacts = an::take_contacts(s);
    const auto roi = an::roi_around(body);
    std::vector<double> force(contacts.force);
    std::vector<std::uint8_t> in_roi(contacts.pair_count());
    for (std::size_t k = 0; k < contacts.pair_count(); ++k) in_roi[k] = roi.contains(contacts.point[k]) ? 1 : 0;
    const double theta = e.theta_deg * std::numbers::pi / 180;
    const double r_g = an::gyration_distance(body.s_dot, theta, omega);
    const auto z = an::coordination_in_zones(contacts, an::wing_frames(body), r_g, reach);
    const auto mob = an::mobilised(s.particles, omega, wing_length);

    tellin::io::detail::atomic_output out(path);
    {
        auto f = tellin::io::hdf5_file::create_in_memory(out.temp_path());
        f.write_attribute("/", "format", std::string(probe_format_name));
        f.write_attribute("/", "format_version", probe_format_version);
        f.write_attribute("/", "run_identity", identity_digest);
        f.write_scalar("time", t_from_start);
        f.write_scalar("step", std::uint64_t(e.step));
        f.write_scalar("cycle", std::int64_t(e.cycle));
        f.write_scalar("opening", std::int64_t(e.opening ? 1 : 0));
        f.write_scalar("static", std::int64_t(e.is_static ? 1 : 0));
        f.write_scalar("theta_deg", e.theta_deg);
        f.write_scalar("y", double(body.s));
        f.write_scalar("ydot", double(body.s_dot));
        f.write_scalar("particles", std::uint64_t(contacts.particle_count()));
        f.write("roi/centre", std::vector<double>{roi.centre.x(), roi.centre.y(), roi.centre.z()});
        f.write("roi/size", std::vector<double>{roi.size.x(), roi.size.y(), roi.size.z()});
        f.write("contacts/force", force);
        f.write("contacts/in_roi", in_roi);
        f.write_scalar("zones/r_g", r_g);
        f.write_scalar("zones/reach", reach);
        f.write_scalar("zones/z_tip", z.z_tip);
        f.write_scalar("zones/n_tip", std::uint64_t(z.n_tip));
        f.write_scalar("zones/z_hub", z.z_hub);
        f.write_scalar("zones/n_hub", std::uint64_t(z.n_hub));
        f.write_scalar("mobilised/threshold_speed", double(mob.threshold));
        f.write_scalar("mobilised/count", std::uint64_t(mob.count));
        f.write_scalar("mobilised/mass", double(mob.mass));
        f.write_scalar("mobilised/momentum", double(mob.momentum));
        f.close();
    }
    out.commit(/*durable=*/false);
}

}  // namespace scallop
