#pragma once
// A granular bed prepared by the usual protocol, for any scene: particles
// inserted (by the caller's insert step), settled until the mean kinetic
// energy per particle falls below a fraction of m g d, cut by a deletion
// plane lowered to a height H (particles above it removed), and equilibrated
// to a tighter criterion. The scallop study's beds (paper section 2) are
// made this way; so can any scene's with walls below and gravity.
//
// The protocol is resumable: where it stands (preparation_state: the phase
// and its counters) is saved with the scene by the caller's checkpoint
// (preparation_checkpoints) every interval of wall time and when a signal
// arrives, and prepare_bed() goes on from a state read back from such a
// checkpoint to the same bed, bit for bit, as in one go.
//
//   tellin::bed_protocol protocol{.diameter = d, .settle_threshold = 1e-3, .settle_max = 1.0,
//                                 .cut_height = H, .equilibrate_threshold = 1e-4, .equilibrate_max = 0.5};
//   tellin::preparation_state st;
//   tellin::prepare_bed(s, protocol, [&](auto& s) { /* add particles */ }, st, {});
#include <tellin/app/interrupt.hpp>
#include <tellin/app/progress.hpp>
#include <tellin/core/types.hpp>
#include <tellin/particles/insertion.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

namespace tellin {

/// The protocol's numbers. The kinetic-energy criteria are the mean kinetic
/// energy per particle over m g d (m the mean mass, d `diameter`).
struct bed_protocol {
    real diameter = 1e-3;               // m, the d of m g d
    real settle_threshold = 1e-3;       // mean KE / (m g d) that ends the settling
    real settle_max = 1;                // s, the settling's longest duration
    real cut_height = 0;                // m, H: where the deletion plane stops
    real plane_speed = 0.1;             // m/s, how fast it is lowered
    real equilibrate_threshold = 1e-4;  // mean KE / (m g d) that ends the equilibration
    real equilibrate_max = 0.5;         // s, its longest duration
    real min_settle_time = 0.05;        // s, no criterion is tested earlier in a phase
    std::uint64_t check_every = 500;    // steps between two tests of the criterion (and safe points)
};

/// Where a bed preparation stands: the protocol's phases and the counters of
/// the phase being run, kept in the preparation's checkpoint, so that a
/// preparation stopped by a signal or a crash goes on from its last
/// checkpoint to the same bed, bit for bit.
struct preparation_state {
    enum phase_t : int { insert = 0, settle = 1, lower = 2, equilibrate = 3, done = 4 };
    int phase = insert;
    std::uint64_t steps = 0;    // steps done in the settle or equilibrate phase
    double plane_height = 0;    // the deletion plane's height (lower)
    std::uint64_t deleted = 0;  // particles it has removed so far
    double wall_s = 0;          // wall time of the preparation's earlier processes
    std::string parameters;     // the bed's parameters, checked when it goes on
    static constexpr const char* phase_names[] = {"insertion", "settling", "deletion plane", "equilibration", "done"};
    [[nodiscard]] const char* phase_name() const { return phase_names[std::clamp(phase, 0, int(done))]; }
    template <class Archive>
    void serialize(Archive& ar) {
        ar.text("preparation/parameters", parameters);
        ar.value("preparation/phase", phase);
        ar.value("preparation/steps", steps);
        ar.value("preparation/plane_height", plane_height);
        ar.value("preparation/deleted", deleted);
        ar.value("preparation/wall_s", wall_s);
    }
};

/// Called by prepare_bed() between steps: `checkpoint(state)` writes the
/// preparation's checkpoint (empty: none is written); every `interval_s` of
/// wall time, and when a signal came (then prepare_bed() stops with
/// app::interrupted, saying where it stood).
struct preparation_checkpoints {
    std::function<void(preparation_state)> checkpoint;  // by value: the archive writes through a non-const part
    double interval_s = 120;
    std::string where;  // the checkpoint's path, for the messages
};

/// The mean kinetic energy per particle over m g d (m the particles' mean mass).
template <class Scene>
double mean_ke_ratio(const Scene& s, double d) {
    if (s.particles.local_count() == 0) return 0;
    double m = 0;
    for (auto mi : s.particles.mass) m += mi;
    m /= s.particles.local_count();
    return s.kinetic_energy() / s.particles.local_count() / (m * 9.81 * d);
}

namespace detail {
class preparation_clock {
public:
    preparation_clock(preparation_state& st, const preparation_checkpoints& ck) : st_(st), ck_(ck) {}
    /// A point where the scene's state is whole: stop here if a signal
    /// came, checkpointing first, or checkpoint if the interval has passed.
    void safe_point(double sim_time) {
        if (const int sig = app::interrupt_requested()) {
            if (!ck_.checkpoint) app::throw_if_interrupted("the bed preparation");
            save();
            throw app::interrupted(
                sig,
                fmt::format("{} received during the bed preparation; its checkpoint {} was written ({}, t = {:.4f} s); "
                            "rerun the same command to continue",
                            app::signal_name(sig), ck_.where, st_.phase_name(), sim_time));
        }
        if (ck_.checkpoint && wall_.elapsed() - last_ > ck_.interval_s) {
            save();
            last_ = wall_.elapsed();
        }
    }
    [[nodiscard]] double wall_s() const { return st_.wall_s + wall_.elapsed(); }

private:
    void save() {
        preparation_state now = st_;
        now.wall_s = wall_s();
        ck_.checkpoint(std::move(now));
    }
    preparation_state& st_;
    const preparation_checkpoints& ck_;
    app::progress wall_{"prepare", 1, 1e30};
    double last_ = 0;
};

/// Run until the mean kinetic energy per particle is below threshold x m g d
/// (after at least min_time), or for t_max; `done` counts the steps run so
/// far (a preparation that goes on from a checkpoint starts from its count).
template <class Scene>
void settle(Scene& s, double d, double threshold, double t_max, double min_time, std::uint64_t chunk, const char* label,
            bool quiet, std::uint64_t& done, preparation_clock& clock) {
    const std::uint64_t total = std::uint64_t(t_max / s.config.dt);
    app::progress bar(label, total, quiet ? 1e30 : 5.0);
    bar.resumed_from(done);
    while (done < total) {
        clock.safe_point(s.time);
        s.run(chunk);
        const bool quiet_now = done * s.config.dt > min_time && mean_ke_ratio(s, d) < threshold;
        done += chunk;
        bar.update(done, s.time, s.particles.size());
        if (quiet_now) break;
    }
    if (!quiet)
        fmt::print("{}: t = {:.3f} s, mean KE / (m g d) = {:.2e}, contacts {}, list rebuilds {}\n", label, s.time,
                   mean_ke_ratio(s, d), s.pair_contact_count(), s.neighbor_list().builds());
}

/// Lower a deletion plane from st.plane_height to the protocol's cut height,
/// removing the particles above it (particles/insertion.hpp).
template <class Scene>
void lower_plane(Scene& s, const bed_protocol& protocol, preparation_state& st, bool quiet, preparation_clock& clock) {
    deletion_plane plane;
    plane.height = st.plane_height;
    plane.deleted = st.deleted;
    plane.stop_height = protocol.cut_height;
    plane.speed = protocol.plane_speed;
    // the steps until the plane reaches H, from here (a preparation that goes on counts the rest)
    const auto left = std::uint64_t(std::ceil((plane.height - plane.stop_height) / (plane.speed * s.config.dt)));
    app::progress bar("deletion plane", left, quiet ? 1e30 : 5.0);
    for (std::uint64_t k = 0; !plane.done(); ++k) {
        if (s.step_count % protocol.check_every == 0) {
            st.plane_height = plane.height, st.deleted = plane.deleted;
            clock.safe_point(s.time);
            bar.update(k, s.time, s.particles.size());
        }
        s.step();
        plane.advance(s, s.config.dt);
    }
    if (!quiet) fmt::print("deletion plane removed {} particles; {} remain\n", plane.deleted, s.particles.size());
    st.plane_height = plane.height, st.deleted = plane.deleted;
}
}  // namespace detail

/// The protocol on scene `s`: insert(s) adds the particles (then the scene
/// is told they changed), settle, lower the deletion plane from the top of
/// the settled bed to protocol.cut_height, equilibrate. It goes on from `st`
/// (a state read from the preparation's checkpoint with the scene, or a new
/// one) and checkpoints through `ck`; it returns the wall time of the whole
/// preparation, over all its processes.
template <class Scene, class Insert>
double prepare_bed(Scene& s, const bed_protocol& protocol, Insert&& insert, preparation_state& st,
                   const preparation_checkpoints& ck, bool quiet = false) {
    detail::preparation_clock clock(st, ck);
    const double d = protocol.diameter;
    if (st.phase == preparation_state::insert) {
        insert(s);
        s.particles_changed();
        st = {.phase = preparation_state::settle, .parameters = st.parameters};
    } else if (!quiet) {
        const std::string where = st.phase == preparation_state::lower
                                      ? fmt::format("plane at {:.2f} mm, {} removed", st.plane_height * 1e3, st.deleted)
                                      : fmt::format("step {} of the phase", st.steps);
        fmt::print("bed preparation goes on from its checkpoint: {} ({}), t = {:.4f} s, {} particles\n",
                   st.phase_name(), where, s.time, s.particles.size());
    }
    if (st.phase == preparation_state::settle) {
        detail::settle(s, d, protocol.settle_threshold, protocol.settle_max, protocol.min_settle_time,
                       protocol.check_every, "settle", quiet, st.steps, clock);
        st.phase = preparation_state::lower, st.steps = 0;
        st.plane_height = 0;
        for (std::size_t i = 0; i < s.particles.size(); ++i)
            st.plane_height = std::max(st.plane_height, s.particles.x[i].z() + s.particles.radius[i]);
    }
    if (st.phase == preparation_state::lower) {
        detail::lower_plane(s, protocol, st, quiet, clock);
        st.phase = preparation_state::equilibrate, st.steps = 0;
    }
    if (st.phase == preparation_state::equilibrate) {
        detail::settle(s, d, protocol.equilibrate_threshold, protocol.equilibrate_max, protocol.min_settle_time,
                       protocol.check_every, "equilibrate", quiet, st.steps, clock);
        st.phase = preparation_state::done;
    }
    return clock.wall_s();
}

}  // namespace tellin
