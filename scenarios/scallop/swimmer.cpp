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
// is reused by every case whose bed-shaping parameters are the same (its
// file name carries their digest); a preparation stopped part-way goes on
// from its own checkpoint (prepared_bed.hpp).
//
// The run directory never reports what it did not compute
// (scenarios/scallop/run_directory.hpp): a rerun continues only a run of the
// same identity, a finished one asked for more cycles continues from its
// last checkpoint, anything else is refused with the differing keys or
// (--run.fresh true) moved aside. SIGTERM / SIGINT write a checkpoint and
// exit with 143 / 130. Every output is written whole (temporary file, then
// rename); checkpoints and beds carry a checksum that is verified on load.
//
// Under mpirun (a build with MPI) the bed is split in a grid of domains
// across the processes (mpi/grid_domain.hpp, run.domains) and the pair loads are added in id order
// (run.sum_order = ids, set when more than one process runs): the state
// after every step is the one process's of the same run with
// --run.sum_order ids, bit for bit. The first process prepares the bed and
// writes every output; snapshots and probes see the whole system
// (scene/whole_output.hpp); checkpoints in id order hold the state by id
// (scene/id_keyed_state.hpp), so a run stopped on K processes continues on
// any other number. An error on any process stops them all.
#include <tellin/app/directory_lock.hpp>
#include <tellin/app/interrupt.hpp>
#include <tellin/app/launcher.hpp>
#include <tellin/app/main.hpp>
#include <tellin/core/build_info.hpp>
#include <tellin/io/checkpoint.hpp>
#include <tellin/io/parameters_io.hpp>
#include <tellin/io/snapshot.hpp>
#include <tellin/io/text_file.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>

#if defined(TELLIN_HAVE_MPI)
#include <tellin/mpi/grid_domain.hpp>
#endif

#include "scallop/case.hpp"
#include "scallop/prepared_bed.hpp"
#include "scallop/probes.hpp"
#include "scallop/run_directory.hpp"
#include "scallop/run_record.hpp"

using namespace scallop;

namespace {

/// Column names and values of the time series: per wing the y-force of the
/// particles on each face (inner, outer, hub end, tip end, top+bottom edges),
/// per other part its total y-force.
template <class Body>
std::vector<std::string> force_columns(const Body& body) {
    std::vector<std::string> cols;
    std::apply(
        [&](const auto&... part) {
            (([&] {
                 if constexpr (std::is_same_v<std::decay_t<decltype(part)>, wing>) {
                     for (const char* f : {"inner", "outer", "hub", "tip", "edges"})
                         cols.push_back("Fy_" + part.name + "_" + f);
                 } else {
                     cols.push_back("Fy_" + part.name);
                 }
             }()),
             ...);
        },
        body.parts);
    return cols;
}

template <class Body>
void append_forces(const Body& body, std::vector<double>& row) {
    std::apply(
        [&](const auto&... part) {
            (([&] {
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
        },
        body.parts);
}

/// This run's processes: one, or mpirun's. The collectives below are no-ops
/// on one process.
struct processes {
    int rank = 0, size = 1;
    [[nodiscard]] bool root() const { return rank == 0; }
    [[nodiscard]] bool split() const { return size > 1; }
    /// The first process's value, on every process (it also waits for it).
    [[nodiscard]] bool from_root(bool v) const {
#if defined(TELLIN_HAVE_MPI)
        if (split()) {
            int x = v ? 1 : 0;
            MPI_Bcast(&x, 1, MPI_INT, 0, MPI_COMM_WORLD);
            return x != 0;
        }
#endif
        return v;
    }
#if defined(TELLIN_HAVE_MPI)
    [[nodiscard]] bool any(bool v) const { return split() ? reduced(int(v), MPI_INT, MPI_LOR) != 0 : v; }
    [[nodiscard]] int max(int v) const { return split() ? reduced(v, MPI_INT, MPI_MAX) : v; }
    [[nodiscard]] double max(double v) const { return split() ? reduced(v, MPI_DOUBLE, MPI_MAX) : v; }
    [[nodiscard]] std::uint64_t sum(std::uint64_t v) const { return split() ? reduced(v, MPI_UINT64_T, MPI_SUM) : v; }

private:
    template <class T>
    [[nodiscard]] static T reduced(T v, MPI_Datatype type, MPI_Op op) {
        T out{};
        MPI_Allreduce(&v, &out, 1, type, op, MPI_COMM_WORLD);
        return out;
    }
#else
    [[nodiscard]] bool any(bool v) const { return v; }
    [[nodiscard]] int max(int v) const { return v; }
    [[nodiscard]] double max(double v) const { return v; }
    [[nodiscard]] std::uint64_t sum(std::uint64_t v) const { return v; }
#endif
};

/// f(scene) with the whole system: the scene itself on one process, its
/// gathered copy on the first of several (collective; the others do nothing).
template <class Scene, class F>
void with_whole(Scene& s, const processes& procs, F&& f) {
    if (!procs.split()) {
        f(s);
        return;
    }
    if (auto whole = s.whole_for_output()) f(*whole);
}

/// One case of the study, run in a run directory that never lies: the
/// driver's steps, each a function (run_case calls them in order).
///   prepare          the scene configured, the time step checked against the
///                    preset's smallest sphere, the folders made (constructor)
///   prepare_bed_only a cluster study's first job: the prepared bed alone
///   open_directory   the run directory locked, tidied, set aside on --run.fresh
///   resume_or_start  what an earlier run left: its checkpoint resumed, or a
///                    fresh start from the prepared bed
///   begin_stroke     the split across processes, the first forces, the
///                    start's outputs
///   run_steps        the stroke, with its output rows, probes, snapshots,
///                    bounds checks and checkpoints (the schedule: schedule())
///   finish, report   final.h5, the finished checkpoint, the summary
template <class Scene>
class case_run {
public:
    case_run(const run_config& c, const preset& p, const case_identity& id, const processes& procs)
        : c_(c),
          p_(p),
          id_(id),
          procs_(procs),
          g_(make_geometry(c, p)),
          st_(make_stroke(c, p)),  // validate_case checked both (main)
          snapshot_angles_(parse_angles(c.snapshot_angles)),
          described_{c},  // the same in the checkpoint
          out_(c.out.empty() ? "runs/" + c.variant + "_" + p.name : c.out),
          root_(procs.root()),
          paths_(out_),
          tag_("scallop/" + c.variant) {
        for (double a : snapshot_angles_) want_.angles_deg.push_back(a * 180 / std::numbers::pi);
        std::sort(want_.angles_deg.begin(), want_.angles_deg.end());
        want_.snapshot_cycles = c.snapshot_cycles;
        want_.cycles = c.cycles;
        configure(s_, c, p, g_, st_);
        check_time_step();
    }

    /// Make (or find) the case's prepared bed in --beds and stop, touching
    /// no run directory (the first job of a cluster study, sweep.py --slurm).
    int prepare_bed_only() {
        if (!root_) return 0;  // the first process prepares the bed alone
        make_directories(false);
        double seconds = 0;
        const bed_record bed = obtain_bed(s_, c_, p_, g_, id_, seconds);
        fmt::print("prepared bed: {} ({} particles, phi0 = {:.4f}, {:.1f} s)\n", bed_path(c_, p_, id_),
                   s_.particles.size(), bed.phi0, seconds);
        return 0;
    }

    void open_directory() {
        if (root_) make_directories(true);
        (void)procs_.from_root(true);  // the run directory exists (the first process made it)
        if (root_) {
            tellin::app::require_writable_directory(out_, "output directory");
            lock_.emplace(out_, ".lock", tellin::app::directory_lock::mode::fail_if_held);
            finish_set_aside(out_);  // a move aside that a stopped process left part-way
            remove_stale_temporaries(out_);
            if (c_.fresh) set_aside(out_, "--run.fresh");
        }
        // In id order the checkpoints hold the state by id: any process count continues them.
        by_id_ = s_.config.pair_sum_order == tellin::sum_order::ids;
        cols_ = {"t", "theta_deg", "opening", "y", "ydot", "Fy_total"};
        for (auto& col : force_columns(body())) cols_.push_back(col);
        series_ = series_store(cols_);
        schedule();
    }

    void resume_or_start() {
        // What an earlier run left here (the first process decides).
        if (root_) {
            if (fs::exists(paths_.checkpoint()))
                resume_checkpoint();
            else if (fs::exists(paths_.record()))
                restart_recorded_run();
            else if (const auto foreign = run_outputs(out_); !foreign.empty())
                throw tellin::io_error(
                    fmt::format("'{}' holds files that are not a run of this version ({}{}); use another "
                                "--out directory, or --run.fresh true to move them aside",
                                out_, foreign.front().filename().string(), foreign.size() > 1 ? ", ..." : ""));
        }
        resumed_ = procs_.from_root(resumed_);
        if (resumed_ && !root_) {  // the checkpoint the first process found
            tellin::io::checkpoint_reader r(paths_.checkpoint(), tag_);
            rec_.serialize(r);
            load_checkpoint(r);
        }
        if (!resumed_) start_from_bed();
        rec_.build = tellin::build_description();
        s_.config.dt = dt_;  // the stroke's step from here on, a fresh run's (its bed made at run.dt) or a resumed one's
        if (root_) tellin::io::write_text_atomic(paths_.config(), id_.rerun_toml);
        fmt::print(
            "bed: {} particles, phi0 = {:.4f}, Z = {:.3f} (bulk, particle-particle contacts, measured when prepared)\n",
            s_.particles.local_count(), rec_.phi0, rec_.coordination);
    }

    void begin_stroke() {
#if defined(TELLIN_HAVE_MPI)
        if (procs_.split()) {  // every process holds the whole bed: each keeps its domain
            domain_ = std::make_unique<tellin::mpi::grid_domain<Scene>>(MPI_COMM_WORLD,
                                                                         tellin::parse_grid_shape(c_.domains));
            domain_->distribute(s_);
            fmt::print("split across {} processes in a {} grid of domains (x, y, z)\n", procs_.size,
                       domain_->shape_text());
        }
#endif
        t_start_ = rec_.t_start;
        st_->start = t_start_;
        body().free = true;
        if (root_ && !probes_.empty()) fs::create_directories(paths_.file("probes"));
        s_.config.record_pair_forces = true;  // the static bed's snapshot start.h5 and probe
        if (resumed_) {
            tellin::enforce(s_.time_step(), s_.config.allow_unsafe_dt);  // keep the restored state bit-exact
            if (loaded_by_id_) s_.resume();  // lists and histories from the state by id; its own forces
        } else {
            s_.initialize();  // the stroke starts: re-check dt against its speeds, evaluate the first forces
        }
        done0_ = s_.step_count - rec_.step_start;
        last_bounds_check_ = done0_;
        // Probes and snapshots after the checkpoint's step are (re)taken; those up to it are in the record.
        next_probe_ = first_to_take(probes_, done0_, resumed_);
        next_snapshot_ = first_to_take(snapshots_, done0_, resumed_);
        if (!resumed_) {
            record_row();
            take_probes(0);
            // the prepared, static bed with its contact forces, the walls and the swimmer (figures 1 and 11)
            write_snapshot("start.h5");
            take_snapshots(0);
        }
        s_.timers = {};
        bar_.emplace(c_.variant + "/" + p_.name, steps_);
        bar_->resumed_from(done0_);
        stroke_wall_before_ = rec_.stroke_wall_s;
        last_checkpoint_ = bar_->elapsed();
        if (!resumed_) save("running");
    }

    /// The stroke's steps: 0 when they are done, else the exit code of the
    /// signal that stopped them (the checkpoint written).
    int run_steps() {
        for (std::uint64_t k = done0_; k < steps_;) {
            const std::uint64_t n = steps_at(k);
            if (n == 1) {
                s_.config.record_pair_forces = stepwise(k);
                s_.step();
            } else {
                s_.config.record_pair_forces = false;
                s_.run(n);
            }
            k += n;
            if (k % out_every_ == 0) {
                record_row();
                // the bounds at output rows at least bounds_every steps apart (a pass
                // over the pairs: every row of a coarse preset's 10-step rows cost 3 %)
                if (k - last_bounds_check_ >= bounds_every) check_bounds(k);
            }
            take_probes(k);
            take_snapshots(k);
            bar_->update(k, s_.time - t_start_, s_.particles.local_count());
            // a signal to any process stops them all at the same step
            if (const int sig = procs_.max(tellin::app::interrupt_requested()); sig && k < steps_) {
                save("interrupted");
                fmt::print(
                    "{}: checkpoint written at cycle {:.4f} of {} (step {} of {}); rerun the same command to "
                    "continue\n",
                    tellin::app::signal_name(sig), cycles_done(), c_.cycles, k, steps_);
                return tellin::app::exit_code_for(sig);
            }
            if (procs_.any(bar_->elapsed() - last_checkpoint_ > c_.checkpoint_interval)) {
                save("running");
                last_checkpoint_ = bar_->elapsed();
            }
        }
        return 0;
    }

    void finish() {
        if (steps_ % out_every_ != 0 && done0_ < steps_) record_row();  // the last state: the last cycle is complete
        if (done0_ < steps_) check_bounds(steps_);
        run_wall_ = bar_->elapsed();
        if (done0_ < steps_) {
            // final.h5 before the checkpoint that says "finished": a process killed
            // between the two resumes from the checkpoint before and writes it again
            if (s_.pair_forces_recorded()) write_snapshot("final.h5");
            save("finished");
        } else if (root_) {
            write_run_record(paths_, id_, "finished", cycles_done(), c_.cycles);
        }
    }

    /// The whole system's counts and digests (collective), then the first
    /// process alone writes the summary.
    int report() {
        const std::uint64_t particles = procs_.sum(s_.particles.local_count());
        const std::uint64_t removed_outside = procs_.sum(s_.removed_outside);
        const std::string digest_by_id = tellin::io::state_digest_by_id(s_);
        const std::string digest = procs_.split() ? digest_by_id : tellin::io::state_digest(s_);
        report_traffic();
        if (!root_) return 0;
        if (!fs::exists(paths_.file("final.h5")))
            fmt::print(
                "note: final.h5 is missing; the final step's contact forces are not in the checkpoint (rerun with "
                "--run.fresh true to make it again)\n");
        write_snapshot_series();
        if (removed_outside > 0)
            fmt::print("warning: {} particles left the domain and were removed (see removed_outside in the summary)\n",
                       removed_outside);
        std::string summary = summary_text(particles, removed_outside, digest, digest_by_id);
        if (const auto lost = tellin::app::lost_streams_text(); !lost.empty())
            summary.insert(summary.find("complete = true\n"), "output_lost = " + toml_string(lost) + "\n");
        tellin::io::write_text_atomic(paths_.summary(), summary);
        fmt::print("\n{}", summary);
        fmt::print("time series: {}, snapshot: {}/final.h5 (+ .xdmf for ParaView), {:.1f} s this session\n",
                   paths_.series(), out_, wall_.elapsed());
        return 0;
    }

private:
    // Particles lost through a wall or overlaps past any law's validity stop
    // the run (exit 4) with a summary that says so, never one of a result.
    static constexpr std::uint64_t bounds_every = 100;

    [[nodiscard]] auto& body() { return std::get<0>(s_.bodies); }
    [[nodiscard]] double cycles_done() const { return double(s_.step_count - rec_.step_start) * dt_ / st_->period; }

    // Fail before the work: the time step against the smallest sphere the
    // preset's generator makes (the scene checks it again on the real bed).
    void check_time_step() const {
        const double r_min = (0.5 - 0.12 / 2) * p_.diameter;  // diameters d (1 +/- 0.12), case.hpp: prepare
        const double m_min = c_.density * 4.0 / 3 * std::numbers::pi * r_min * r_min * r_min;
        for (double step : {s_.config.dt, c_.stroke_dt})  // the bed's and, if another, the stroke's
            if (step > 0)
                tellin::enforce(tellin::assess_time_step(s_.law, step, r_min, m_min, s_.config.characteristic_speed,
                                                         s_.config.safe_fraction),
                                s_.config.allow_unsafe_dt);
    }

    // Both folders exist and are writable (the first process's work).
    void make_directories(bool with_run_directory) const {
        if (c_.out.empty() || c_.beds == run_config{}.beds) fs::create_directories("runs");  // the defaults live there
        std::vector<std::string> dirs{c_.beds};
        if (with_run_directory) dirs.push_back(out_);
        for (const auto& dir : dirs) {
            const fs::path parent = fs::absolute(dir).parent_path();
            if (!fs::is_directory(parent))
                fail("output directory '{}': its parent '{}' does not exist", dir, parent.string());
            std::error_code ec;
            fs::create_directories(dir, ec);
            if (ec) throw tellin::io_error(fmt::format("cannot create '{}': {}", dir, ec.message()));
        }
        // a bed that is there is only read (a shared, read-only --beds); one to prepare needs the folder writable
        if (!fs::exists(bed_path(c_, p_, id_)))
            tellin::app::require_writable_directory(c_.beds, "bed directory (--beds)");
    }

    // The step count, the output rows' interval and the steps of the probes
    // (both strokes of every cycle, at the probe angles; scallop/probes.hpp)
    // and of the snapshots (the snapshot angles, in the manifest's cycles).
    void schedule() {
        dt_ = c_.stroke_dt > 0 ? c_.stroke_dt : s_.config.dt;  // the stroke's (the bed is prepared at run.dt)
        const auto probe_angles = parse_angles(c_.probe_angles, "analysis.probe_angles");
        probes_ = probe_schedule(probe_angles, st_->theta_c, st_->theta_o, st_->period, dt_, c_.cycles, c_.tail);
        for (const auto& e : probe_schedule(snapshot_angles_, st_->theta_c, st_->theta_o, st_->period, dt_, c_.cycles,
                                            0, "output.snapshot_angles"))
            if (want_.takes_snapshots_in(e.cycle)) snapshots_.push_back(e);
        for (const auto& e : probes_)
            if (std::find(probe_deg_.begin(), probe_deg_.end(), e.theta_deg) == probe_deg_.end())
                probe_deg_.push_back(e.theta_deg);
        std::sort(probe_deg_.begin(), probe_deg_.end());
        // The stroke goes on for `tail` periods after the last cycle (the paper's
        // swimmer never stops), so that the last reversal's retardation is seen.
        steps_ = std::uint64_t(std::llround((c_.cycles + c_.tail) * st_->period / dt_));
        out_every_ = std::max<std::uint64_t>(1, std::uint64_t(c_.output_interval * st_->period / dt_));
    }

    void load_checkpoint(tellin::io::checkpoint_reader& r) {
        loaded_by_id_ = tellin::io::holds_state_by_id(r);
        if (loaded_by_id_)
            tellin::io::read_checkpoint_by_id(s_, r, series_);
        else
            tellin::io::read_checkpoint(s_, r, series_);
    }

    // The checkpoint of this run (or another's: refused): resumed, or set
    // aside when it passed instants at which outputs are now asked for.
    void resume_checkpoint() {
        tellin::io::checkpoint_reader r(paths_.checkpoint(), tag_);  // verifies the checksum
        run_record old;
        try {
            old.serialize(r);
        } catch (const tellin::io_error& e) {
            throw tellin::io_error(
                fmt::format("checkpoint '{}' holds no run record of this version ({}); use "
                            "--run.fresh true to start over",
                            paths_.checkpoint(), e.what()));
        }
        if (old.identity_digest != id_.digest) refuse_other_run(out_, "checkpoint run.h5", old.identity, id_.text);
        load_checkpoint(r);
        const std::uint64_t done = s_.step_count - old.step_start;
        const double cycles_in = double(done) * dt_ / st_->period;
        if (done > steps_)
            fail(
                "'{}' already holds {:.4g} cycles (tail included); stroke.cycles = {} with stroke.tail = {} asks for "
                "fewer. Use a new --out directory or --run.fresh true",
                out_, cycles_in, c_.cycles, c_.tail);
        if (old.build != tellin::build_description())
            fmt::print("note: this run was written by another build ({}); continuing with {}\n", old.build,
                       tellin::build_description());
        if (const std::string why = passed_without_outputs(old, done, cycles_in); !why.empty()) {
            set_aside(out_, why);
            s_ = Scene{};
            configure(s_, c_, p_, g_, st_);
            series_ = series_store(cols_);
            loaded_by_id_ = false;
            return;
        }
        rec_ = old;
        rec_.manifest = want_;
        rec_.probe_angles_deg = probe_deg_;
        resumed_ = true;
        // A finished run's last row lies off the output grid when the
        // steps are not a multiple of it; a longer run has no such row.
        if (done < steps_ && done % out_every_ != 0 && series_.rows() > 0 &&
            std::uint64_t(std::llround(series_.data[0].back() / dt_)) == done)
            series_.truncate(series_.rows() - 1);
        check_outputs();
        if (done < steps_)
            fmt::print("resuming from {} at cycle {:.3f} of {}\n", paths_.checkpoint(), cycles_in, c_.cycles);
        else
            fmt::print("{} is finished ({} cycles); nothing to compute\n", out_, c_.cycles);
    }

    // Why the run in the checkpoint (`done` steps in) cannot go on: snapshots
    // or probes asked for at instants it passed without them ("" if it can).
    [[nodiscard]] std::string passed_without_outputs(const run_record& old, std::uint64_t done,
                                                     double cycles_in) const {
        const auto missing = missing_snapshot_cycles(old.manifest, want_, cycles_in);
        std::string missing_probe;  // the first probe asked for at an instant passed without it
        for (const auto& e : probes_)
            if (e.step <= done && std::find(old.probe_angles_deg.begin(), old.probe_angles_deg.end(), e.theta_deg) ==
                                      old.probe_angles_deg.end()) {
                missing_probe = e.file_name();
                break;
            }
        if (!missing.empty()) {
            std::string list;
            for (auto m : missing) list += fmt::format("{}{}", list.empty() ? "" : ", ", m);
            return fmt::format(
                "snapshots at [{}] deg are requested in cycle(s) {}, which this run has already passed without "
                "them: rerunning from the prepared bed",
                want_.angles_text(), list);
        }
        if (!missing_probe.empty())
            return fmt::format(
                "contact probes at [{}] deg are requested at instants this run has already passed without them ({} "
                "first): rerunning from the prepared bed",
                snapshot_manifest{probe_deg_, 0, 0}.angles_text(), missing_probe);
        return "";
    }

    // Every output the record claims is the one written, or the run says
    // which is not: series.h5 is rebuilt from the checkpoint's rows; the
    // others hold states the checkpoint no longer has.
    void check_outputs() {
        for (const auto& [name, digest] : rec_.output_digests)
            if (const auto why = output_differs(paths_.file(name), digest); !why.empty())
                throw tellin::io_error(fmt::format(
                    "'{}' is not the output this run wrote ({}); it cannot be rebuilt from the checkpoint: "
                    "put it back, or rerun with --run.fresh true to run the case again",
                    paths_.file(name), why));
        if (const auto why = series_.compare_file(paths_.series()); !why.empty()) {
            write_series();
            if (const auto still = series_.compare_file(paths_.series()); !still.empty())
                throw tellin::io_error(
                    fmt::format("series.h5 rewritten from the checkpoint does not read back: {}", still));
            fmt::print("series.h5 did not match the checkpoint ({}): rewritten from the checkpoint's {} rows\n", why,
                       series_.rows());
        }
    }

    // The same run that stopped before its first checkpoint, or whose
    // checkpoint was removed: start it again; keep anything else it made.
    void restart_recorded_run() const {
        const std::string old = identity_in_record(paths_.record());
        if (old != id_.text) refuse_other_run(out_, "run.toml", old, id_.text);
        bool only_records = true;
        for (const auto& f : run_outputs(out_))
            only_records = only_records && (f.filename() == "run.toml" || f.filename() == "config.toml");
        if (only_records)
            fmt::print("{} holds this run's record but no checkpoint: starting it\n", out_);
        else
            set_aside(out_, "this run's record but no checkpoint run.h5 (removed?)");
    }

    void start_from_bed() {
        // The record first: a run stopped before its first checkpoint leaves
        // a directory that says whose it is.
        if (root_) write_run_record(paths_, id_, "preparing", 0, c_.cycles);
        rec_ = {};
        rec_.identity = id_.text;
        rec_.identity_digest = id_.digest;
        rec_.bed_key = id_.bed_digest;
        rec_.manifest = want_;
        rec_.probe_angles_deg = probe_deg_;
        if (!root_) (void)procs_.from_root(true);  // the first process has prepared the bed, or found it
        const bed_record bed = obtain_bed(s_, c_, p_, g_, id_, rec_.preparation_wall_s);
        if (root_) (void)procs_.from_root(true);
        rec_.phi0 = bed.phi0;
        rec_.coordination = bed.coordination;
        rec_.t_start = s_.time;
        rec_.step_start = s_.step_count;
    }

    // Every output records the configuration that made it: /parameters of
    // series.h5, of each snapshot and of run.h5 (io/parameters_io.hpp).
    void describe_parameters(tellin::io::hdf5_file& f) const {
        tellin::io::write_parameters(f, c_, "{}");
        f.write_attribute(tellin::io::parameters_group, "variant", c_.variant);
    }
    // series.h5, whole, from the rows the checkpoint holds
    void write_series() {
        series_.write(paths_.series(), id_.digest, id_.config_toml, [&](tellin::io::hdf5_file& f) {
            describe_parameters(f);  // (series.write records the identity itself)
            tellin::io::write_scene_parameters(f, s_);
        });
    }
    // An output's digest in the run record (the first process writes every output).
    void note_output(const std::string& name) {
        if (root_) rec_.note_output(name, tellin::io::check_file_bytes(paths_.file(name), "output").digest);
    }
    // A snapshot of the whole system (particles, contact forces, walls, the
    // swimmer's parts), with the run's identity.
    void write_snapshot(const std::string& name) {
        auto describe_case = [&](tellin::io::hdf5_file& f) {
            describe_parameters(f);
            f.write_attribute("/", "run_identity", id_.digest);
        };
        with_whole(s_, procs_,
                   [&](const Scene& w) { tellin::io::write_snapshot(w, paths_.file(name), describe_case); });
        note_output(name);
    }

    void record_row() {
        auto& b = body();
        std::vector<double> row{s_.time - t_start_, st_->theta(s_.time) * 180 / std::numbers::pi,
                                st_->opening(s_.time) ? 1.0 : 0.0, b.s, b.s_dot, b.axial_force};
        append_forces(b, row);
        series_.append(row);
    }
    void take_probes(std::uint64_t k) {
        const double zone_reach = 5 * p_.diameter;  // zones I and II reach 5 d from a wing (paper section 3.2)
        for (; next_probe_ < probes_.size() && probes_[next_probe_].step == k; ++next_probe_) {
            const auto& e = probes_[next_probe_];
            with_whole(s_, procs_, [&](const Scene& w) {
                write_probe(w, std::get<0>(w.bodies), e, st_->omega(), g_.wing_length, zone_reach, s_.time - t_start_,
                            id_.digest, paths_.file(e.file_name()));
            });
            rec_.probe_files.push_back(e.file_name());
            note_output(e.file_name());
        }
    }
    // Snapshots in the last snapshot_cycles cycles, at the steps of their schedule.
    void take_snapshots(std::uint64_t k) {
        for (; next_snapshot_ < snapshots_.size() && snapshots_[next_snapshot_].step == k; ++next_snapshot_) {
            const auto& e = snapshots_[next_snapshot_];
            const std::string name =
                fmt::format("snap_c{}_{}_{:g}deg.h5", e.cycle, e.opening ? "opening" : "closing", e.theta_deg);
            write_snapshot(name);
            rec_.snapshot_files.push_back(name);
            rec_.snapshot_times.push_back(s_.time - t_start_);
        }
    }

    // The checkpoint first, then series.h5 from the same rows: a process
    // killed between the two leaves a series that the resume rewrites.
    void save(const char* status) {
        rec_.stroke_wall_s = stroke_wall_before_ + bar_->elapsed();
        if (by_id_)
            tellin::io::write_checkpoint_by_id(s_, paths_.checkpoint(), tag_, described_, rec_, series_);  // collective
        else
            tellin::io::write_checkpoint(s_, paths_.checkpoint(), tag_, described_, rec_, series_);
        if (root_) {
            write_series();
            write_run_record(paths_, id_, status, cycles_done(), c_.cycles);
        }
        // every process waits for the first one's files: none exits (and has
        // mpirun stop the others) before they are whole
        (void)procs_.from_root(true);
    }

    void check_bounds(std::uint64_t k) {
        last_bounds_check_ = k;
        const std::uint64_t lost = procs_.sum(s_.removed_outside), kept = procs_.sum(s_.particles.local_count());
        const double overlap = procs_.max(largest_overlap_ratio(s_));
        rec_.largest_overlap = std::max(rec_.largest_overlap, overlap);
        const std::string why = out_of_bounds(lost, kept, overlap, c_,
                                              fmt::format("step {} of {} (cycle {:.4f})", k, steps_, cycles_done()));
        if (why.empty()) return;
        if (root_) {
            tellin::io::write_text_atomic(
                paths_.summary(),
                fmt::format("variant = '{}'\npreset = '{}'\nidentity_digest = '{}'\nstopped = {}\n"
                            "build = '{}'\ncomplete = false\n",
                            c_.variant, p_.name, id_.digest, toml_string(why), tellin::build_description()));
            write_run_record(paths_, id_, "stopped: out of bounds", cycles_done(), c_.cycles);
        }
        throw tellin::state_error(why);
    }

    // Single steps where a probe or snapshot follows and for the last step:
    // those record pair forces (they cost ~5 %). Between them the steps up to
    // the next output row run fused (scene::run: one pass over the particles
    // per step where step() makes two, with the same arithmetic; the closing
    // half kicks were 4 % of a small run).
    [[nodiscard]] std::uint64_t next_event() const {
        std::uint64_t e = steps_;
        if (next_probe_ < probes_.size()) e = std::min(e, probes_[next_probe_].step);
        if (next_snapshot_ < snapshots_.size()) e = std::min(e, snapshots_[next_snapshot_].step);
        return e;
    }
    [[nodiscard]] bool stepwise(std::uint64_t k) const { return k + 1 == steps_ || next_event() == k + 1; }
    // How many steps to run from step k in one go.
    [[nodiscard]] std::uint64_t steps_at(std::uint64_t k) const {
        if (stepwise(k)) return 1;
        const std::uint64_t n = std::min((k / out_every_ + 1) * out_every_, steps_ - 1) - k;
        return std::min(n, next_event() - 1 - k);  // short of the next probe's or snapshot's step
    }

    void report_traffic() const {
#if defined(TELLIN_HAVE_MPI)
        if (!domain_) return;  // every process's exchanges, summed
        const auto& t = domain_->sent();
        const std::uint64_t builds = procs_.sum(t.ghost_builds), ghosts = procs_.sum(t.ghosts_received),
                            refreshes = procs_.sum(t.refreshes), refresh_bytes = procs_.sum(t.refresh_bytes),
                            migrated = procs_.sum(t.migrated), migrate_bytes = procs_.sum(t.migrate_bytes);
        fmt::print(
            "mpi traffic ({} processes, this session): {} ghost builds, {} ghosts received, {} refreshes "
            "({:.3g} MB), {} particles migrated ({:.3g} MB), {} rebalances, {:.3g} s in exchanges on the first "
            "process\n",
            procs_.size, builds, ghosts, refreshes, double(refresh_bytes) * 1e-6, migrated,
            double(migrate_bytes) * 1e-6, t.rebalances, t.seconds);
#endif
    }

    // snapshots.xdmf: the snapshots of the manifest's cycles, for ParaView
    void write_snapshot_series() const {
        std::vector<std::string> snap_paths;
        std::vector<double> snap_times;
        for (std::size_t k = 0; k < rec_.snapshot_files.size(); ++k)
            if (want_.takes_snapshots_in(std::int64_t(std::floor(rec_.snapshot_times[k] / st_->period)))) {
                snap_paths.push_back(paths_.file(rec_.snapshot_files[k]));
                snap_times.push_back(rec_.snapshot_times[k]);
            }
        if (!snap_paths.empty()) tellin::io::write_xdmf_series(snap_paths, snap_times, paths_.file("snapshots.xdmf"));
    }

    [[nodiscard]] std::string summary_text(std::uint64_t particles, std::uint64_t removed_outside,
                                           const std::string& digest, const std::string& digest_by_id) {
        const auto dy = per_cycle_displacement(series_.column("t"), series_.column("y"), st_->period, g_.wing_length);
        double mean = 0, spread = 0;
        for (double v : dy) mean += v / dy.size();
        for (double v : dy) spread += (v - mean) * (v - mean) / std::max<std::size_t>(1, dy.size() - 1);
        spread = std::sqrt(spread);
        std::string dy_list;
        for (double v : dy) dy_list += fmt::format("{}{:.6g}", dy_list.empty() ? "" : ", ", v);
        const double tc_over_t = c_.mass / (c_.ps_l * st_->period * st_->period);
        const double session_steps = double(steps_ - done0_);
        const double stroke_wall = rec_.stroke_wall_s;
        auto split = [&](double t) { return run_wall_ > 0 && session_steps > 0 ? t / run_wall_ : 0.0; };
        const auto& T = s_.timers;
        return fmt::format(
            "variant = '{}'\npreset = '{}'\nparticles = {}\nsteps = {}\ndt = {}\nperiod = {}\ncycles = {}\ntail = {}\n"
            "theta_c = {}\ntheta_o = {}\nmass = {}\n"
            "mu = {}\nTc_over_T = {:.4g}\nL_over_d = {:.4g}\nS_over_d = {:.4g}\nphi0 = {:.4f}\ncoordination = {:.4f}\n"
            "dy_over_L_per_cycle = [{}]\ndy_over_L_mean = {:.6g}\ndy_over_L_spread = {:.6g}\nfinal_y_over_L = {:.6g}\n"
            "wall_time_s = {:.1f}\npreparation_wall_time_s = {:.1f}\nremoved_outside = {}\nthreads = {}\n"
            "stroke_wall_time_s = {:.2f}\nwall_s_per_simulated_s = {:.2f}\nns_per_particle_step = {:.2f}\n"
            "session_steps = {}\nsplit_pairs = {:.4f}\nsplit_walls = {:.4f}\nsplit_bodies = {:.4f}\nsplit_integrate = "
            "{:.4f}\n"
            "split_neighbor = {:.4f}\nlargest_overlap = {:.4g}\nprobes = {}\nidentity_digest = '{}'\nbed_digest = "
            "'{}'\nstate_digest = '{}'\n"
            "state_digest_by_id = '{}'\nprocesses = {}\nseries_digest = '{}'\nbuild = '{}'\ncomplete = true\n{}",
            c_.variant, p_.name, particles, steps_, dt_, st_->period, c_.cycles, c_.tail, c_.theta_c_deg,
            c_.theta_o_deg, c_.mass, Scene::pp_friction::has_friction ? c_.friction.friction_coefficient : 0.0,
            tc_over_t, g_.wing_length / p_.diameter, g_.gap / p_.diameter, rec_.phi0, rec_.coordination, dy_list, mean,
            spread, body().s / g_.wing_length, rec_.preparation_wall_s + stroke_wall, rec_.preparation_wall_s,
            removed_outside, omp_get_max_threads(), stroke_wall, stroke_wall / (double(steps_) * dt_),
            steps_ > 0 ? 1e9 * stroke_wall / (double(steps_) * double(particles)) : 0.0, steps_ - done0_,
            split(T.pairs), split(T.boundaries - T.bodies), split(T.bodies), split(T.integrate), split(T.neighbor),
            rec_.largest_overlap, rec_.probe_files.size(), id_.digest, id_.bed_digest, digest, digest_by_id,
            procs_.size, series_.digest(), tellin::build_description(),
            id_.summary_config);  // every option's effective value, from the declarations
    }

    const run_config& c_;
    const preset& p_;
    const case_identity& id_;
    const processes& procs_;
    const geometry g_;
    std::shared_ptr<stroke> st_;
    const std::vector<double> snapshot_angles_;
    snapshot_manifest want_;
    Scene s_;
    const tellin::io::parameters_part<run_config> described_;
    const std::string out_;
    const bool root_;
    const run_paths paths_;
    const std::string tag_;
    const tellin::app::progress wall_{"total", 1, 1e30};
    std::optional<tellin::app::directory_lock> lock_;
    bool by_id_ = false;
    std::vector<std::string> cols_;
    series_store series_;
    run_record rec_;
    bool loaded_by_id_ = false;  // the state came from an id-keyed checkpoint: resume() it
    bool resumed_ = false;
    double dt_ = 0;
    std::vector<probe_event> probes_, snapshots_;
    std::vector<double> probe_deg_;
    std::uint64_t steps_ = 0, out_every_ = 1, done0_ = 0, last_bounds_check_ = 0;
    std::size_t next_probe_ = 0, next_snapshot_ = 0;
    double t_start_ = 0, stroke_wall_before_ = 0, last_checkpoint_ = 0, run_wall_ = 0;
    std::optional<tellin::app::progress> bar_;
#if defined(TELLIN_HAVE_MPI)
    std::unique_ptr<tellin::mpi::grid_domain<Scene>> domain_;
#endif
};

template <class Scene>
int run_case(const run_config& c, const preset& p, const case_identity& id, bool prepare_only, const processes& procs) {
    case_run<Scene> run(c, p, id, procs);
    if (prepare_only) return run.prepare_bed_only();
    run.open_directory();
    run.resume_or_start();
    run.begin_stroke();
    if (const int stopped = run.run_steps(); stopped != 0) return stopped;
    run.finish();
    return run.report();
}

}  // namespace

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // logs show each line as it happens
    run_config c;
    tellin::app::options opt("tellin-swimmer",
                             "Scallop-like swimmer in a granular bed (Nazemi & Xiao, J. Fluid Mech.)");
    add_options(opt, c);
    bool print_identity = false, prepare_only = false;
    opt.cli().add_flag("--print-identity", print_identity,
                       "print the run's identity (digest and keys) and its prepared bed's file, and exit (a case the "
                       "checks refuse has neither: exit 2)");
    opt.cli().add_flag("--prepare-only", prepare_only,
                       "make (or find) the case's prepared bed in --beds and exit, without a run directory");
    processes procs;
#if defined(TELLIN_HAVE_MPI)
    // MPI only under a launcher: a run of its own stays the plain one-process program
    std::optional<tellin::mpi::session> mpi_session;
    if (tellin::app::launched_processes() > 0) {
        mpi_session.emplace(argc, argv);
        procs = {tellin::mpi::session::rank(), tellin::mpi::session::size()};
        if (!procs.root()) (void)std::freopen("/dev/null", "w", stdout);  // one process reports; errors reach stderr
    }
#else
    if (!tellin::app::alone_or_say("tellin-swimmer")) return 2;  // each would run the whole case into one directory
#endif
    const int rc = tellin::app::guarded_main("tellin-swimmer", [&] {
        tellin::app::install_interrupt_handlers();
        if (!opt.parse(argc, argv)) return 0;
        const preset p = find_preset(c.preset_name);
        resolve_defaults(c, p);
        if (procs.split() && c.sum_order != "ids") {
            // a split adds the pair loads in id order; so does the same run on one
            // process with --run.sum_order ids, which has this identity
            if (c.sum_order != run_config{}.sum_order)
                fail(
                    "run.sum_order = '{}': a run split across {} processes adds the pair loads in id order "
                    "(run.sum_order = ids)",
                    c.sum_order, procs.size);
            c.sum_order = "ids";
        }
        if (procs.split()) tellin::check_grid_count(procs.size, tellin::parse_grid_shape(c.domains));  // before the bed
        // before the identity: a case the container cannot hold has none (and no bed)
        validate_case(c, p, make_geometry(c, p), *make_stroke(c, p));
        const case_identity id = identify(opt);
        if (print_identity) {
            fmt::print("identity_digest = '{}'\nbed = '{}'\n{}", id.digest, bed_path(c, p, id), id.text);
            return 0;
        }
        return with_variant(c.variant, [&]<class Scene>() { return run_case<Scene>(c, p, id, prepare_only, procs); });
    });
#if defined(TELLIN_HAVE_MPI)
    // the others wait in a collective for this process: stop them all
    // (an interrupted run has checkpointed on every process: 130 / 143 stay)
    if (procs.split() && rc != 0 && rc != 130 && rc != 143) MPI_Abort(MPI_COMM_WORLD, rc);
#endif
    return rc;
}
