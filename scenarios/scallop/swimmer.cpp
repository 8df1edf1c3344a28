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

// prepare_only: make (or find) the case's prepared bed in --beds and stop,
// touching no run directory (the first job of a cluster study, sweep.py --slurm).
template <class Scene>
int run_case(const run_config& c, const preset& p, const case_identity& id, bool prepare_only, const processes& procs) {
    const geometry g = make_geometry(c, p);
    auto st = make_stroke(c, p);  // validate_case checked both (main)
    const int cycles = c.cycles;
    const auto snapshot_angles = parse_angles(c.snapshot_angles);
    snapshot_manifest want;
    for (double a : snapshot_angles) want.angles_deg.push_back(a * 180 / std::numbers::pi);
    std::sort(want.angles_deg.begin(), want.angles_deg.end());
    want.snapshot_cycles = c.snapshot_cycles;
    want.cycles = cycles;

    // Fail before the work: the time step against the smallest sphere the
    // preset's generator makes (the scene checks it again on the real bed),
    // both folders exist and are writable, and no other process works in
    // this run directory.
    Scene s;
    configure(s, c, p, g, st);
    // Every output records the configuration that made it: /parameters of
    // series.h5, of each snapshot and of run.h5 (io/parameters_io.hpp).
    const tellin::io::parameters_part described{c};  // the same in the checkpoint
    auto describe_parameters = [&](tellin::io::hdf5_file& f) {
        tellin::io::write_parameters(f, c, "{}");
        f.write_attribute(tellin::io::parameters_group, "variant", c.variant);
    };
    auto describe_case = [&](tellin::io::hdf5_file& f) {  // snapshots: also the run's identity
        describe_parameters(f);
        f.write_attribute("/", "run_identity", id.digest);
    };
    {
        const double r_min = (0.5 - 0.12 / 2) * p.diameter;  // diameters d (1 +/- 0.12), case.hpp: prepare
        const double m_min = c.density * 4.0 / 3 * std::numbers::pi * r_min * r_min * r_min;
        for (double step : {s.config.dt, c.stroke_dt})  // the bed's and, if another, the stroke's
            if (step > 0)
                tellin::enforce(tellin::assess_time_step(s.law, step, r_min, m_min, s.config.characteristic_speed,
                                                         s.config.safe_fraction),
                                s.config.allow_unsafe_dt);
    }
    const std::string out = c.out.empty() ? "runs/" + c.variant + "_" + p.name : c.out;
    const bool root = procs.root();
    if (prepare_only && !root) return 0;  // the first process prepares the bed alone
    if (root && (c.out.empty() || c.beds == run_config{}.beds))
        fs::create_directories("runs");  // the defaults live under runs/
    std::vector<std::string> dirs{c.beds};
    if (!prepare_only) dirs.push_back(out);
    for (const auto& dir : dirs) {
        if (!root) break;
        const fs::path parent = fs::absolute(dir).parent_path();
        if (!fs::is_directory(parent))
            fail("output directory '{}': its parent '{}' does not exist", dir, parent.string());
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) throw tellin::io_error(fmt::format("cannot create '{}': {}", dir, ec.message()));
    }
    // a bed that is there is only read (a shared, read-only --beds); one to prepare needs the folder writable
    if (root && !fs::exists(bed_path(c, p, id))) tellin::app::require_writable_directory(c.beds, "bed directory (--beds)");
    if (prepare_only) {
        double seconds = 0;
        const bed_record bed = obtain_bed(s, c, p, g, id, seconds);
        fmt::print("prepared bed: {} ({} particles, phi0 = {:.4f}, {:.1f} s)\n", bed_path(c, p, id), s.particles.size(),
                   bed.phi0, seconds);
        return 0;
    }
    (void)procs.from_root(true);  // the run directory exists (the first process made it)
    std::optional<tellin::app::directory_lock> lock;
    if (root) {
        tellin::app::require_writable_directory(out, "output directory");
        lock.emplace(out, ".lock", tellin::app::directory_lock::mode::fail_if_held);
    }
    const run_paths paths(out);
    const std::string tag = "scallop/" + c.variant;
    if (root) {
        finish_set_aside(out);  // a move aside that a stopped process left part-way
        remove_stale_temporaries(out);
    }
    if (root && c.fresh) set_aside(out, "--run.fresh");
    // In id order the checkpoints hold the state by id: any process count continues them.
    const bool by_id = s.config.pair_sum_order == tellin::sum_order::ids;

    auto& body = std::get<0>(s.bodies);
    std::vector<std::string> cols{"t", "theta_deg", "opening", "y", "ydot", "Fy_total"};
    for (auto& col : force_columns(body)) cols.push_back(col);
    series_store series(cols);
    run_record rec;
    bool loaded_by_id = false;  // the state came from an id-keyed checkpoint: resume() it
    auto load_checkpoint = [&](tellin::io::checkpoint_reader& r) {
        loaded_by_id = tellin::io::holds_state_by_id(r);
        if (loaded_by_id)
            tellin::io::read_checkpoint_by_id(s, r, series);
        else
            tellin::io::read_checkpoint(s, r, series);
    };
    const double dt = c.stroke_dt > 0 ? c.stroke_dt : s.config.dt;  // the stroke's (the bed is prepared at run.dt)
    // Contact probes at these angles in both strokes of every cycle, by step (scallop/probes.hpp).
    const auto probe_angles = parse_angles(c.probe_angles, "analysis.probe_angles");
    const auto probes = probe_schedule(probe_angles, st->theta_c, st->theta_o, st->period, dt, cycles, c.tail);
    // Snapshots: the same schedule at the snapshot angles, in the manifest's cycles.
    std::vector<probe_event> snapshots;
    for (const auto& e :
         probe_schedule(snapshot_angles, st->theta_c, st->theta_o, st->period, dt, cycles, 0, "output.snapshot_angles"))
        if (want.takes_snapshots_in(e.cycle)) snapshots.push_back(e);
    std::vector<double> probe_deg;
    for (const auto& e : probes)
        if (std::find(probe_deg.begin(), probe_deg.end(), e.theta_deg) == probe_deg.end())
            probe_deg.push_back(e.theta_deg);
    std::sort(probe_deg.begin(), probe_deg.end());
    // The stroke goes on for `tail` periods after the last cycle (the paper's
    // swimmer never stops), so that the last reversal's retardation is seen.
    const std::uint64_t steps = std::uint64_t(std::llround((cycles + c.tail) * st->period / dt));
    const std::uint64_t out_every = std::max<std::uint64_t>(1, std::uint64_t(c.output_interval * st->period / dt));
    const tellin::app::progress wall("total", 1, 1e30);
    bool resumed = false;

    // series.h5, whole, from the rows the checkpoint holds
    auto write_series = [&] {
        series.write(paths.series(), id.digest, id.config_toml, [&](tellin::io::hdf5_file& f) {
            describe_parameters(f);  // (series.write records the identity itself)
            tellin::io::write_scene_parameters(f, s);
        });
    };
    // An output's digest in the run record (the first process writes every output).
    auto note_output = [&](const std::string& name) {
        if (root) rec.note_output(name, tellin::io::check_file_bytes(paths.file(name), "output").digest);
    };

    // What an earlier run left here (the first process decides).
    if (!root) {
    } else if (fs::exists(paths.checkpoint())) {
        tellin::io::checkpoint_reader r(paths.checkpoint(), tag);  // verifies the checksum
        run_record old;
        try {
            old.serialize(r);
        } catch (const tellin::io_error& e) {
            throw tellin::io_error(
                fmt::format("checkpoint '{}' holds no run record of this version ({}); use "
                            "--run.fresh true to start over",
                            paths.checkpoint(), e.what()));
        }
        if (old.identity_digest != id.digest) refuse_other_run(out, "checkpoint run.h5", old.identity, id.text);
        load_checkpoint(r);
        const std::uint64_t done = s.step_count - old.step_start;
        const double cycles_done = double(done) * dt / st->period;
        if (done > steps)
            fail(
                "'{}' already holds {:.4g} cycles (tail included); stroke.cycles = {} with stroke.tail = {} asks for "
                "fewer. Use a new --out directory or --run.fresh true",
                out, cycles_done, cycles, c.tail);
        if (old.build != tellin::build_description())
            fmt::print("note: this run was written by another build ({}); continuing with {}\n", old.build,
                       tellin::build_description());
        const auto missing = missing_snapshot_cycles(old.manifest, want, cycles_done);
        std::string missing_probe;  // the first probe asked for at an instant passed without it
        for (const auto& e : probes)
            if (e.step <= done && std::find(old.probe_angles_deg.begin(), old.probe_angles_deg.end(), e.theta_deg) ==
                                      old.probe_angles_deg.end()) {
                missing_probe = e.file_name();
                break;
            }
        if (!missing.empty() || !missing_probe.empty()) {
            std::string list;
            for (auto m : missing) list += fmt::format("{}{}", list.empty() ? "" : ", ", m);
            set_aside(out,
                      !missing.empty()
                          ? fmt::format("snapshots at [{}] deg are requested in cycle(s) {}, which this run has "
                                        "already passed without them: rerunning from the prepared bed",
                                        want.angles_text(), list)
                          : fmt::format("contact probes at [{}] deg are requested at instants this run has already "
                                        "passed without them ({} first): rerunning from the prepared bed",
                                        snapshot_manifest{probe_deg, 0, 0}.angles_text(), missing_probe));
            s = Scene{};
            configure(s, c, p, g, st);
            series = series_store(cols);
            loaded_by_id = false;
        } else {
            rec = old;
            rec.manifest = want;
            rec.probe_angles_deg = probe_deg;
            resumed = true;
            // A finished run's last row lies off the output grid when the
            // steps are not a multiple of it; a longer run has no such row.
            if (done < steps && done % out_every != 0 && series.rows() > 0 &&
                std::uint64_t(std::llround(series.data[0].back() / dt)) == done)
                series.truncate(series.rows() - 1);
            // Every output the record claims is the one written, or the run
            // says which is not: series.h5 is rebuilt from the checkpoint's
            // rows; the others hold states the checkpoint no longer has.
            for (const auto& [name, digest] : rec.output_digests)
                if (const auto why = output_differs(paths.file(name), digest); !why.empty())
                    throw tellin::io_error(fmt::format(
                        "'{}' is not the output this run wrote ({}); it cannot be rebuilt from the checkpoint: "
                        "put it back, or rerun with --run.fresh true to run the case again",
                        paths.file(name), why));
            if (const auto why = series.compare_file(paths.series()); !why.empty()) {
                write_series();
                if (const auto still = series.compare_file(paths.series()); !still.empty())
                    throw tellin::io_error(fmt::format("series.h5 rewritten from the checkpoint does not read back: {}",
                                                       still));
                fmt::print("series.h5 did not match the checkpoint ({}): rewritten from the checkpoint's {} rows\n",
                           why, series.rows());
            }
            if (done < steps)
                fmt::print("resuming from {} at cycle {:.3f} of {}\n", paths.checkpoint(), cycles_done, cycles);
            else
                fmt::print("{} is finished ({} cycles); nothing to compute\n", out, cycles);
        }
    } else if (fs::exists(paths.record())) {
        const std::string old = identity_in_record(paths.record());
        if (old != id.text) refuse_other_run(out, "run.toml", old, id.text);
        // The same run that stopped before its first checkpoint, or whose
        // checkpoint was removed: start it again; keep anything else it made.
        bool only_records = true;
        for (const auto& f : run_outputs(out))
            only_records = only_records && (f.filename() == "run.toml" || f.filename() == "config.toml");
        if (only_records)
            fmt::print("{} holds this run's record but no checkpoint: starting it\n", out);
        else
            set_aside(out, "this run's record but no checkpoint run.h5 (removed?)");
    } else if (const auto foreign = run_outputs(out); !foreign.empty()) {
        throw tellin::io_error(
            fmt::format("'{}' holds files that are not a run of this version ({}{}); use another "
                        "--out directory, or --run.fresh true to move them aside",
                        out, foreign.front().filename().string(), foreign.size() > 1 ? ", ..." : ""));
    }
    resumed = procs.from_root(resumed);
    if (resumed && !root) {  // the checkpoint the first process found
        tellin::io::checkpoint_reader r(paths.checkpoint(), tag);
        rec.serialize(r);
        load_checkpoint(r);
    }
    if (!resumed) {
        // The record first: a run stopped before its first checkpoint leaves
        // a directory that says whose it is.
        if (root) write_run_record(paths, id, "preparing", 0, cycles);
        rec = {};
        rec.identity = id.text;
        rec.identity_digest = id.digest;
        rec.bed_key = id.bed_digest;
        rec.manifest = want;
        rec.probe_angles_deg = probe_deg;
        if (!root) (void)procs.from_root(true);  // the first process has prepared the bed, or found it
        const bed_record bed = obtain_bed(s, c, p, g, id, rec.preparation_wall_s);
        if (root) (void)procs.from_root(true);
        rec.phi0 = bed.phi0;
        rec.coordination = bed.coordination;
        rec.t_start = s.time;
        rec.step_start = s.step_count;
    }
    rec.build = tellin::build_description();
    s.config.dt = dt;  // the stroke's step from here on, a fresh run's (its bed made at run.dt) or a resumed one's
    if (root) tellin::io::write_text_atomic(paths.config(), id.rerun_toml);
    fmt::print(
        "bed: {} particles, phi0 = {:.4f}, Z = {:.3f} (bulk, particle-particle contacts, measured when prepared)\n",
        s.particles.local_count(), rec.phi0, rec.coordination);
#if defined(TELLIN_HAVE_MPI)
    std::unique_ptr<tellin::mpi::grid_domain<Scene>> domain;
    if (procs.split()) {  // every process holds the whole bed: each keeps its domain
        domain = std::make_unique<tellin::mpi::grid_domain<Scene>>(MPI_COMM_WORLD, tellin::parse_grid_shape(c.domains));
        domain->distribute(s);
        fmt::print("split across {} processes in a {} grid of domains (x, y, z)\n", procs.size, domain->shape_text());
    }
#endif
    const double t_start = rec.t_start;
    st->start = t_start;
    body.free = true;
    if (root && !probes.empty()) fs::create_directories(paths.file("probes"));
    s.config.record_pair_forces = true;  // the static bed's snapshot start.h5 and probe
    if (resumed) {
        tellin::enforce(s.time_step(), s.config.allow_unsafe_dt);  // keep the restored state bit-exact
        if (loaded_by_id) s.resume();  // lists and histories from the state by id; its own forces
    } else {
        s.initialize();  // the stroke starts: re-check dt against its speeds, evaluate the first forces
    }
    const std::uint64_t done0 = s.step_count - rec.step_start;
    auto cycles_done = [&] { return double(s.step_count - rec.step_start) * dt / st->period; };

    auto record = [&] {
        std::vector<double> row{s.time - t_start,
                                st->theta(s.time) * 180 / std::numbers::pi,
                                st->opening(s.time) ? 1.0 : 0.0,
                                body.s,
                                body.s_dot,
                                body.axial_force};
        append_forces(body, row);
        series.append(row);
    };
    if (!resumed) record();

    // Probes after the checkpoint's step are (re)taken; those up to it are in the record.
    std::size_t next_probe = first_to_take(probes, done0, resumed);
    const double zone_reach = 5 * p.diameter;  // zones I and II reach 5 d from a wing (paper section 3.2)
    auto take_probes = [&](std::uint64_t k) {
        for (; next_probe < probes.size() && probes[next_probe].step == k; ++next_probe) {
            const auto& e = probes[next_probe];
            with_whole(s, procs, [&](const Scene& w) {
                write_probe(w, std::get<0>(w.bodies), e, st->omega(), g.wing_length, zone_reach, s.time - t_start,
                            id.digest, paths.file(e.file_name()));
            });
            rec.probe_files.push_back(e.file_name());
            note_output(e.file_name());
        }
    };
    if (!resumed) take_probes(0);

    // Snapshots (particles, contact forces, the walls and the swimmer's parts)
    // in the last snapshot_cycles cycles, at the steps of their schedule.
    std::size_t next_snapshot = first_to_take(snapshots, done0, resumed);
    auto take_snapshots = [&](std::uint64_t k) {
        for (; next_snapshot < snapshots.size() && snapshots[next_snapshot].step == k; ++next_snapshot) {
            const auto& e = snapshots[next_snapshot];
            const std::string name =
                fmt::format("snap_c{}_{}_{:g}deg.h5", e.cycle, e.opening ? "opening" : "closing", e.theta_deg);
            with_whole(s, procs,
                       [&](const Scene& w) { tellin::io::write_snapshot(w, paths.file(name), describe_case); });
            note_output(name);
            rec.snapshot_files.push_back(name);
            rec.snapshot_times.push_back(s.time - t_start);
        }
    };
    if (!resumed) {
        // the prepared, static bed with its contact forces, the walls and the swimmer (figures 1 and 11)
        with_whole(s, procs,
                   [&](const Scene& w) { tellin::io::write_snapshot(w, paths.file("start.h5"), describe_case); });
        note_output("start.h5");
        take_snapshots(0);
    }

    s.timers = {};
    tellin::app::progress bar(c.variant + "/" + p.name, steps);
    bar.resumed_from(done0);
    const double stroke_wall_before = rec.stroke_wall_s;
    double last_ckpt = bar.elapsed();
    // The checkpoint first, then series.h5 from the same rows: a process
    // killed between the two leaves a series that the resume rewrites.
    auto save = [&](const char* status) {
        rec.stroke_wall_s = stroke_wall_before + bar.elapsed();
        if (by_id)
            tellin::io::write_checkpoint_by_id(s, paths.checkpoint(), tag, described, rec, series);  // collective
        else
            tellin::io::write_checkpoint(s, paths.checkpoint(), tag, described, rec, series);
        if (root) {
            write_series();
            write_run_record(paths, id, status, cycles_done(), cycles);
        }
        // every process waits for the first one's files: none exits (and has
        // mpirun stop the others) before they are whole
        (void)procs.from_root(true);
    };
    if (!resumed) save("running");
    // Particles lost through a wall or overlaps past any law's validity stop
    // the run (exit 4) with a summary that says so, never one of a result.
    constexpr std::uint64_t bounds_every = 100;
    std::uint64_t last_bounds_check = done0;
    auto check_bounds = [&](std::uint64_t k) {
        last_bounds_check = k;
        const std::uint64_t lost = procs.sum(s.removed_outside), kept = procs.sum(s.particles.local_count());
        const double overlap = procs.max(largest_overlap_ratio(s));
        rec.largest_overlap = std::max(rec.largest_overlap, overlap);
        const std::string why = out_of_bounds(lost, kept, overlap, c,
                                              fmt::format("step {} of {} (cycle {:.4f})", k, steps, cycles_done()));
        if (why.empty()) return;
        if (root) {
            tellin::io::write_text_atomic(
                paths.summary(), fmt::format("variant = '{}'\npreset = '{}'\nidentity_digest = '{}'\nstopped = {}\n"
                                             "build = '{}'\ncomplete = false\n",
                                             c.variant, p.name, id.digest, toml_string(why), tellin::build_description()));
            write_run_record(paths, id, "stopped: out of bounds", cycles_done(), cycles);
        }
        throw tellin::state_error(why);
    };
    // Single steps where a probe or snapshot follows and for the last step:
    // those record pair forces (they cost ~5 %). Between them the steps up to
    // the next output row run fused (scene::run: one pass over the particles
    // per step where step() makes two, with the same arithmetic; the closing
    // half kicks were 4 % of a small run).
    auto next_event = [&] {
        std::uint64_t e = steps;
        if (next_probe < probes.size()) e = std::min(e, probes[next_probe].step);
        if (next_snapshot < snapshots.size()) e = std::min(e, snapshots[next_snapshot].step);
        return e;
    };
    auto stepwise = [&](std::uint64_t k) { return k + 1 == steps || next_event() == k + 1; };
    for (std::uint64_t k = done0; k < steps;) {
        std::uint64_t n = 1;
        if (!stepwise(k)) {
            n = std::min((k / out_every + 1) * out_every, steps - 1) - k;
            // and short of the next probe's or snapshot's step, which records pair forces
            n = std::min(n, next_event() - 1 - k);
        }
        if (n == 1) {
            s.config.record_pair_forces = stepwise(k);
            s.step();
        } else {
            s.config.record_pair_forces = false;
            s.run(n);
        }
        k += n;
        if (k % out_every == 0) {
            record();
            // the bounds at output rows at least bounds_every steps apart (a pass
            // over the pairs: every row of a coarse preset's 10-step rows cost 3 %)
            if (k - last_bounds_check >= bounds_every) check_bounds(k);
        }
        take_probes(k);
        take_snapshots(k);
        bar.update(k, s.time - t_start, s.particles.local_count());
        // a signal to any process stops them all at the same step
        if (const int sig = procs.max(tellin::app::interrupt_requested()); sig && k < steps) {
            save("interrupted");
            fmt::print(
                "{}: checkpoint written at cycle {:.4f} of {} (step {} of {}); rerun the same command to "
                "continue\n",
                tellin::app::signal_name(sig), cycles_done(), cycles, k, steps);
            return tellin::app::exit_code_for(sig);
        }
        if (procs.any(bar.elapsed() - last_ckpt > c.checkpoint_interval)) {
            save("running");
            last_ckpt = bar.elapsed();
        }
    }
    if (steps % out_every != 0 && done0 < steps) record();  // the last state, so that the last cycle is complete
    if (done0 < steps) check_bounds(steps);
    const double session_wall = bar.elapsed();
    if (done0 < steps) {
        // final.h5 before the checkpoint that says "finished": a process killed
        // between the two resumes from the checkpoint before and writes it again
        if (s.pair_forces_recorded()) {
            with_whole(s, procs,
                       [&](const Scene& w) { tellin::io::write_snapshot(w, paths.file("final.h5"), describe_case); });
            note_output("final.h5");
        }
        save("finished");
    } else if (root) {
        write_run_record(paths, id, "finished", cycles_done(), cycles);
    }
    // the whole system's counts and digest (collective), then the first process alone reports
    const std::uint64_t particles = procs.sum(s.particles.local_count());
    const std::uint64_t removed_outside = procs.sum(s.removed_outside);
    const std::string digest_by_id = tellin::io::state_digest_by_id(s);
    const std::string digest = procs.split() ? digest_by_id : tellin::io::state_digest(s);
#if defined(TELLIN_HAVE_MPI)
    if (domain) {  // every process's exchanges, summed
        const auto& t = domain->sent();
        const std::uint64_t builds = procs.sum(t.ghost_builds), ghosts = procs.sum(t.ghosts_received),
                            refreshes = procs.sum(t.refreshes), refresh_bytes = procs.sum(t.refresh_bytes),
                            migrated = procs.sum(t.migrated), migrate_bytes = procs.sum(t.migrate_bytes);
        fmt::print(
            "mpi traffic ({} processes, this session): {} ghost builds, {} ghosts received, {} refreshes "
            "({:.3g} MB), {} particles migrated ({:.3g} MB), {} rebalances, {:.3g} s in exchanges on the first "
            "process\n",
            procs.size, builds, ghosts, refreshes, double(refresh_bytes) * 1e-6, migrated, double(migrate_bytes) * 1e-6,
            t.rebalances, t.seconds);
    }
#endif
    if (!root) return 0;
    if (!fs::exists(paths.file("final.h5")))
        fmt::print(
            "note: final.h5 is missing; the final step's contact forces are not in the checkpoint (rerun with "
            "--run.fresh true to make it again)\n");
    std::vector<std::string> snap_paths;
    std::vector<double> snap_times;
    for (std::size_t k = 0; k < rec.snapshot_files.size(); ++k)
        if (want.takes_snapshots_in(std::int64_t(std::floor(rec.snapshot_times[k] / st->period)))) {
            snap_paths.push_back(paths.file(rec.snapshot_files[k]));
            snap_times.push_back(rec.snapshot_times[k]);
        }
    if (!snap_paths.empty()) tellin::io::write_xdmf_series(snap_paths, snap_times, paths.file("snapshots.xdmf"));
    if (removed_outside > 0)
        fmt::print("warning: {} particles left the domain and were removed (see removed_outside in the summary)\n",
                   removed_outside);

    const auto dy = per_cycle_displacement(series.column("t"), series.column("y"), st->period, g.wing_length);
    double mean = 0, spread = 0;
    for (double v : dy) mean += v / dy.size();
    for (double v : dy) spread += (v - mean) * (v - mean) / std::max<std::size_t>(1, dy.size() - 1);
    spread = std::sqrt(spread);
    std::string dy_list;
    for (double v : dy) dy_list += fmt::format("{}{:.6g}", dy_list.empty() ? "" : ", ", v);
    const double tc_over_t = c.mass / (c.ps_l * st->period * st->period);
    const double session_steps = double(steps - done0);
    const double stroke_wall = rec.stroke_wall_s;
    auto split = [&](double t) { return session_wall > 0 && session_steps > 0 ? t / session_wall : 0.0; };
    std::string summary = fmt::format(
        "variant = '{}'\npreset = '{}'\nparticles = {}\nsteps = {}\ndt = {}\nperiod = {}\ncycles = {}\ntail = {}\n"
        "theta_c = {}\ntheta_o = {}\nmass = {}\n"
        "mu = {}\nTc_over_T = {:.4g}\nL_over_d = {:.4g}\nS_over_d = {:.4g}\nphi0 = {:.4f}\ncoordination = {:.4f}\n"
        "dy_over_L_per_cycle = [{}]\ndy_over_L_mean = {:.6g}\ndy_over_L_spread = {:.6g}\nfinal_y_over_L = {:.6g}\n"
        "wall_time_s = {:.1f}\npreparation_wall_time_s = {:.1f}\nremoved_outside = {}\nthreads = {}\n"
        "stroke_wall_time_s = {:.2f}\nwall_s_per_simulated_s = {:.2f}\nns_per_particle_step = {:.2f}\n"
        "session_steps = {}\nsplit_pairs = {:.4f}\nsplit_walls = {:.4f}\nsplit_bodies = {:.4f}\nsplit_integrate = "
        "{:.4f}\n"
        "split_neighbor = {:.4f}\nlargest_overlap = {:.4g}\nprobes = {}\nidentity_digest = '{}'\nbed_digest = '{}'\nstate_digest = '{}'\n"
        "state_digest_by_id = '{}'\nprocesses = {}\nseries_digest = '{}'\nbuild = '{}'\ncomplete = true\n{}",
        c.variant, p.name, particles, steps, dt, st->period, cycles, c.tail, c.theta_c_deg, c.theta_o_deg, c.mass,
        Scene::pp_friction::has_friction ? c.friction.friction_coefficient : 0.0, tc_over_t, g.wing_length / p.diameter,
        g.gap / p.diameter, rec.phi0, rec.coordination, dy_list, mean, spread, body.s / g.wing_length,
        rec.preparation_wall_s + stroke_wall, rec.preparation_wall_s, removed_outside, omp_get_max_threads(),
        stroke_wall, stroke_wall / (double(steps) * dt),
        steps > 0 ? 1e9 * stroke_wall / (double(steps) * double(particles)) : 0.0, steps - done0, split(s.timers.pairs),
        split(s.timers.boundaries - s.timers.bodies), split(s.timers.bodies), split(s.timers.integrate),
        split(s.timers.neighbor), rec.largest_overlap, rec.probe_files.size(), id.digest, id.bed_digest, digest, digest_by_id, procs.size,
        series.digest(), tellin::build_description(),
        id.summary_config);  // every option's effective value, from the declarations
    if (const auto lost = tellin::app::lost_streams_text(); !lost.empty())
        summary.insert(summary.find("complete = true\n"), "output_lost = " + toml_string(lost) + "\n");
    tellin::io::write_text_atomic(paths.summary(), summary);
    fmt::print("\n{}", summary);
    fmt::print("time series: {}, snapshot: {}/final.h5 (+ .xdmf for ParaView), {:.1f} s this session\n", paths.series(),
               out, wall.elapsed());
    return 0;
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
