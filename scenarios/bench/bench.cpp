// tellin-bench: the dense-bed throughput benchmark (issue "Performance").
//
// The canonical scene of ../shared/bench/lammps: N polydisperse spheres
// (d = 1.0 mm +/- 0.12 mm, rho = 1050 kg/m^3), the paper's contact law,
// friction mu (0.4 or 0), a box of side L = floor(80 d sqrt(N/128000) /
// 1.15 mm) x 1.15 mm with frictional walls (x, y, bottom), gravity, dt = 1e-5 s.
// The bed is settled by tellin (a simple-cubic lattice of spacing 1.15 mm
// with random velocities +/- 0.05 m/s, 20000 steps, as the LAMMPS script
// does) or read from a LAMMPS data file (--lammps-data), so both codes time
// the same particles. After --warmup steps, --steps steps are timed.
//
//   tellin-bench --n 32000 --threads 2 --contact.mu 0.4
//   tellin-bench --lammps-data /tmp/lmp_bench/N32000_mu0.4.data --threads 1
//
// Prints particle-steps/s, the split of the step time, bytes per particle,
// and one machine-readable line: particle_steps_per_s=<number>.
//
// Built with MPI (TELLIN_MPI), `mpirun -np K tellin-bench ...` splits the bed
// into a grid of K domains (tellin/mpi/grid_domain.hpp: chosen from the
// bed's box, or --split-grid AxBxC, or slabs with --split-axis), in id
// order; rank 0 prints, with
// the traffic of the split. particle_digest= (--state-digest) hashes every
// particle's id, position, velocity and spin in id order, gathered from all
// ranks: the same on any rank count in id order.
#include <tellin/app/launcher.hpp>
#include <tellin/app/main.hpp>
#include <tellin/app/options.hpp>
#include <tellin/app/parameters.hpp>
#include <tellin/app/progress.hpp>
#include <tellin/friction/frictionless.hpp>
#include <tellin/io/checkpoint.hpp>
#include <tellin/io/text_file.hpp>
#include <tellin/particles/generator.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>
#include <tellin/scene/scene.hpp>
#if defined(TELLIN_HAVE_MPI)
#include <tellin/mpi/grid_domain.hpp>
#endif

#include <omp.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>

using namespace tellin;

namespace {
using frictional_bed = scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>,
                             integrate::velocity_verlet, field::gravity, boundary::box<>>;
using frictionless_bed = rebind_friction_t<frictional_bed, friction::frictionless>;

struct config {
    std::int64_t n = 32000;
    plugins::mindlin_coulomb::parameters friction{};  // contact.mu; 0 = the frictionless bed
    int threads = 0;                                  // 0 = OpenMP default
    std::int64_t steps = 2000, warmup = 500, settle = 20000;
    std::int64_t seed = 12345;
    std::string lammps_data;
    std::string table;                // append a row to this CSV
    std::string write_data;           // write the settled bed here (LAMMPS data format)
    bool state_digest = false;        // print the digest of the state after the timed steps
    bool track_energy = false;        // keep the energy budget (scene/energy.hpp) and print it
    std::string sum_order = "tiles";  // the pair loads' order (scene::settings::pair_sum_order)
    int split_axis = -1;              // under mpirun: slabs along this axis (-1: the grid of split_grid)
    std::string split_grid = "auto";  // under mpirun: the grid of domains, AxBxC or auto
    std::string checkpoint;           // write the state by id here after the timed steps, timed
    double rebalance = 1.25;          // under mpirun: move the cuts at a rebuild above this imbalance (0: never)
    [[nodiscard]] double mu() const { return friction.friction_coefficient; }
};

/// Read positions, radii (diameter / 2) and velocities of an `atom_style sphere`
/// LAMMPS data file ("Atoms # sphere": id type diameter density x y z ...).
struct lammps_bed {
    std::vector<vec3> x, v;
    std::vector<double> r;
    double box = 0;
};
lammps_bed read_lammps_data(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw io_error(fmt::format("cannot open LAMMPS data file '{}'", path));
    lammps_bed bed;
    std::string line;
    std::size_t atoms = 0;
    std::map<long, std::size_t> index;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        double a = 0, b = 0;
        std::string w1, w2;
        if (line.find("atoms") != std::string::npos && (ls >> atoms)) continue;
        if (line.find("xlo xhi") != std::string::npos) {
            std::istringstream l2(line);
            l2 >> a >> b;
            bed.box = b - a;
            continue;
        }
        if (line.rfind("Atoms", 0) == 0) {
            std::getline(in, line);  // blank
            for (std::size_t k = 0; k < atoms && std::getline(in, line); ++k) {
                std::istringstream al(line);
                long id = 0, type = 0;
                double d = 0, rho = 0, x = 0, y = 0, z = 0;
                if (!(al >> id >> type >> d >> rho >> x >> y >> z))
                    throw io_error(fmt::format("LAMMPS data file '{}': bad Atoms line '{}'", path, line));
                index[id] = bed.x.size();
                bed.x.emplace_back(x, y, z);
                bed.r.push_back(d / 2);
                bed.v.emplace_back(0, 0, 0);
            }
            continue;
        }
        if (line.rfind("Velocities", 0) == 0) {
            std::getline(in, line);
            for (std::size_t k = 0; k < atoms && std::getline(in, line); ++k) {
                std::istringstream vl(line);
                long id = 0;
                double vx = 0, vy = 0, vz = 0;
                if (vl >> id >> vx >> vy >> vz) bed.v[index.at(id)] = vec3(vx, vy, vz);
            }
        }
    }
    if (bed.x.empty() || bed.x.size() != atoms)
        throw io_error(fmt::format("LAMMPS data file '{}': found {} of {} atoms", path, bed.x.size(), atoms));
    return bed;
}

/// The settled bed as a LAMMPS `atom_style sphere` data file (the format
/// read_lammps_data reads), written whole (io::write_text_atomic: a temporary
/// file renamed over the path, which must be a regular file if it exists).
template <class Scene>
void write_lammps_data(const Scene& s, double box, double top, const std::string& path) {
    const auto& P = s.particles;
    std::string text = fmt::format("tellin-bench settled bed\n\n{} atoms\n1 atom types\n\n", P.local_count());
    text += fmt::format("0 {:.17g} xlo xhi\n0 {:.17g} ylo yhi\n0 {:.17g} zlo zhi\n\nAtoms # sphere\n\n", box, box, top);
    for (std::size_t i = 0; i < P.local_count(); ++i)
        text += fmt::format("{} 1 {:.17g} 1050 {:.17g} {:.17g} {:.17g} 0 0 0\n", i + 1, 2 * P.radius[i], P.x[i].x(),
                            P.x[i].y(), P.x[i].z());
    text += "\nVelocities\n\n";
    for (std::size_t i = 0; i < P.local_count(); ++i)
        text += fmt::format("{} {:.17g} {:.17g} {:.17g} 0 0 0\n", i + 1, P.v[i].x(), P.v[i].y(), P.v[i].z());
    io::write_text_atomic(path, text);
}

/// The CSV table, opened (and so checked writable) before any work.
std::ofstream open_table(const std::string& path, bool& fresh) {
    fresh = !std::ifstream(path).good();
    std::ofstream tab(path, std::ios::app);
    if (!tab) throw io_error(fmt::format("cannot open --table '{}' for appending: {}", path, std::strerror(errno)));
    return tab;
}

/// The particles' ids and states in id order, from every rank, hashed.
template <class Scene>
std::string particle_digest(const Scene& s, const std::function<std::vector<char>(const std::vector<char>&)>& gather) {
    struct record {
        particle_id id;
        real x[3], v[3], w[3];
    };
    std::vector<record> mine(s.particles.local_count());
    for (std::size_t i = 0; i < mine.size(); ++i) {
        mine[i].id = s.particles.id[i];
        for (int k = 0; k < 3; ++k) {
            mine[i].x[k] = s.particles.x[i][k];
            mine[i].v[k] = s.particles.v[i][k];
            mine[i].w[k] = s.particles.rot.w[i][k];
        }
    }
    std::vector<char> bytes(mine.size() * sizeof(record));
    std::memcpy(bytes.data(), mine.data(), bytes.size());
    if (gather) bytes = gather(bytes);
    std::vector<record> all(bytes.size() / sizeof(record));
    std::memcpy(all.data(), bytes.data(), all.size() * sizeof(record));
    std::sort(all.begin(), all.end(), [](const record& a, const record& b) { return a.id < b.id; });
    io::digest d;
    d.bytes(all.data(), all.size() * sizeof(record));
    return d.hex();
}

template <class Scene>
int run(const config& c) {
    bool fresh_table = false;
    std::ofstream tab;
    int rank = 0, ranks = 1;
#if defined(TELLIN_HAVE_MPI)
    rank = mpi::session::rank();
    ranks = mpi::session::size();
    std::unique_ptr<mpi::grid_domain<Scene>> domain;
#endif
    const bool main_rank = rank == 0;
    if (!c.table.empty() && main_rank) tab = open_table(c.table, fresh_table);
    if (ranks > 1 && !c.write_data.empty()) fail("--write-data needs one process: the bed is split across {}", ranks);
    Scene s;
    if constexpr (Scene::pp_friction::has_friction) s.friction_pp = plugins::mindlin_coulomb(c.friction);
    // the walls keep the default friction in the frictionless bed
    s.friction_pw = c.mu() > 0 ? plugins::mindlin_coulomb(c.friction) : plugins::mindlin_coulomb{};
    s.config.dt = 1e-5;
    s.config.skin = 1e-4;  // as the LAMMPS input (neighbor 1.0e-4 bin)
    s.config.pair_sum_order = parse_sum_order(c.sum_order);
    s.config.track_energy = c.track_energy;
    double box = 0;
    if (!c.lammps_data.empty()) {
        const auto bed = read_lammps_data(c.lammps_data);
        box = bed.box;
        for (std::size_t i = 0; i < bed.x.size(); ++i) s.particles.add(bed.x[i], bed.v[i], bed.r[i], 1050);
    } else {
        const double a = 1.15e-3;
        const int nx = int(std::floor(80e-3 * std::sqrt(c.n / 128000.0) / a));
        box = nx * a;
        rng g(std::uint64_t(c.seed));
        polydisperse_spheres gen({.seed = std::uint64_t(c.seed)});
        for (std::int64_t k = 0; k < c.n; ++k) {
            const std::int64_t ix = k % nx, iy = (k / nx) % nx, iz = k / (std::int64_t(nx) * nx);
            const vec3 x((ix + 0.5) * a, (iy + 0.5) * a, (iz + 0.5) * a);
            const vec3 v(g.uniform(-0.05, 0.05), g.uniform(-0.05, 0.05), g.uniform(-0.05, 0.05));
            s.particles.add(x, v, gen.radius(), 1050);
        }
    }
    const double top = 2 * box + 0.05;
    s.config.domain = {vec3(-1e-3, -1e-3, -1e-3), vec3(box + 1e-3, box + 1e-3, top)};
    s.walls.place({vec3::Zero(), vec3(box, box, top)});
    const std::size_t n = s.particles.size();  // every rank holds the whole bed until it is split
    std::function<std::vector<char>(const std::vector<char>&)> gather;
#if defined(TELLIN_HAVE_MPI)
    if (ranks > 1) {
        grid_shape shape = parse_grid_shape(c.split_grid);
        if (c.split_axis >= 0) {
            if (c.split_grid != "auto")
                fail("--split-axis {} and --split-grid {}: give one of them", c.split_axis, c.split_grid);
            shape = {1, 1, 1};
            shape[std::size_t(c.split_axis)] = ranks;
        }
        domain = std::make_unique<mpi::grid_domain<Scene>>(MPI_COMM_WORLD, shape);
        domain->rebalance_above(c.rebalance);
        domain->distribute(s);
        gather = [&](const std::vector<char>& b) { return domain->allgather(b); };
    }
#endif
    s.initialize();
    if (c.lammps_data.empty()) {
        app::progress bar("settle", std::uint64_t(c.settle), main_rank ? 5.0 : 1e30);
        for (std::int64_t k = 0; k < c.settle; k += 500) {
            s.run(500);
            bar.update(std::uint64_t(k + 500), s.time, n);
        }
        if (!c.write_data.empty()) write_lammps_data(s, box, top, c.write_data);
    }
    s.run(std::uint64_t(c.warmup));
    s.timers = {};
    const auto builds0 = s.neighbor_list().builds();
    const auto t0 = std::chrono::steady_clock::now();
    s.run(std::uint64_t(c.steps));
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
#if defined(TELLIN_HAVE_MPI)
    if (domain) wall = domain->max(wall);  // the slowest rank's
#endif
    const std::string digest = c.state_digest ? particle_digest(s, gather) : std::string();
    // the gathered write a split run's checkpoints make (io::write_checkpoint_by_id), timed:
    // the gather onto the first process alone, then gather and write
    double gather_s = 0, checkpoint_s = 0;
    if (!c.checkpoint.empty()) {
        auto c0 = std::chrono::steady_clock::now();
        (void)s.state_by_id();
        gather_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
        c0 = std::chrono::steady_clock::now();
        io::write_checkpoint_by_id(s, c.checkpoint);
        checkpoint_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
#if defined(TELLIN_HAVE_MPI)
        if (domain) gather_s = domain->max(gather_s), checkpoint_s = domain->max(checkpoint_s);
#endif
    }
    // collective on a split bed: the whole system's (scene/observe.hpp)
    const std::size_t contacts = s.pair_contact_count();
    // over the ranks: the busiest's ghosts, every rank's bytes per refresh
    [[maybe_unused]] double most_ghosts = 0, all_refresh_bytes = 0;
#if defined(TELLIN_HAVE_MPI)
    if (domain) {
        most_ghosts = domain->max(real(s.particles.ghost_count()));
        std::array<exact_sum, 1> b{};
        b[0] += double(domain->sent().refresh_bytes) / double(std::max<std::uint64_t>(1, domain->sent().refreshes));
        domain->sum(b);
        all_refresh_bytes = b[0].value();
    }
#endif
    std::array<double, 6> budget{};  // kinetic, elastic, potential, dissipated normal, tangential, the balance
    if (c.track_energy)
        budget = {s.kinetic_energy(),        s.elastic_energy(),           s.potential_energy(),
                  s.energy.dissipated_normal, s.energy.dissipated_tangential, s.energy_balance()};
    if (!main_rank) return 0;
    if (c.track_energy)
        fmt::print(
            "  energy (J): kinetic {:.6e}, elastic {:.6e}, potential {:.6e}, dissipated normal {:.6e}, tangential "
            "{:.6e}; balance {:.9e}\nenergy_bits={:a},{:a},{:a},{:a},{:a},{:a}\n",
            budget[0], budget[1], budget[2], budget[3], budget[4], budget[5], budget[0], budget[1], budget[2],
            budget[3], budget[4], budget[5]);
    if (!c.checkpoint.empty())
        fmt::print("checkpoint by id: {} ({:.3g} MB, {} processes): gather {:.3f} s, gather and write {:.3f} s\n",
                   c.checkpoint, double(std::filesystem::file_size(c.checkpoint)) * 1e-6, ranks, gather_s,
                   checkpoint_s);
    const double rate = double(n) * double(c.steps) / wall;
    const auto& t = s.timers;
    const double tot = t.total();
    fmt::print("tellin-bench: N = {}, mu = {}, threads = {}, box = {:.2f} mm, sum order {}, {} steps in {:.3f} s\n", n,
               c.mu(), omp_get_max_threads(), box * 1e3, to_string(s.config.pair_sum_order), c.steps, wall);
    fmt::print(
        "  split: integrate {:.1f} %, neighbour search {:.1f} % ({} rebuilds), pair forces {:.1f} %, walls and bodies "
        "{:.1f} %, other {:.1f} %\n",
        100 * t.integrate / wall, 100 * t.neighbor / wall, s.neighbor_list().builds() - builds0, 100 * t.pairs / wall,
        100 * t.boundaries / wall, 100 * (wall - tot) / wall);
    fmt::print(
        "  contacts {}, list entries {} ({:.2f} per particle, {:.1f} % across tiles), {:.0f} bytes per particle\n",
        contacts, s.neighbor_list().size(), double(s.neighbor_list().size()) / n,
        100.0 * double(s.cross_tile_entries()) / double(std::max<std::size_t>(1, s.neighbor_list().size())),
        s.bytes_per_particle());
    fmt::print("particle_steps_per_s={:.6g}\n", rate);
    // the whole dynamic state (io::state_digest): a change of the engine that
    // should not change any result must leave it as it was, on any thread count
    if (c.state_digest) {
        fmt::print("particle_digest={}\n", digest);
        if (ranks == 1) fmt::print("state_digest={}\n", io::state_digest(s));  // the store's whole state, in its order
    }
#if defined(TELLIN_HAVE_MPI)
    if (domain) {
        const auto& t = domain->sent();
        fmt::print(
            "  split: {} ranks in a {} grid of domains, rank 0 holds {} particles and {} ghosts; its traffic: {} ghost "
            "builds ({:.0f} ghosts, {:.0f} bytes each), {} refreshes ({:.0f} bytes each), {} migrated "
            "particles ({} bytes), {} rebalances, {:.3f} s in exchanges\n",
            ranks, domain->shape_text(), s.particles.local_count(), s.particles.ghost_count(), t.ghost_builds,
            double(t.ghosts_received) / double(std::max<std::uint64_t>(1, t.ghost_builds)),
            double(t.ghost_bytes) / double(std::max<std::uint64_t>(1, t.ghost_builds)), t.refreshes,
            double(t.refresh_bytes) / double(std::max<std::uint64_t>(1, t.refreshes)), t.migrated, t.migrate_bytes,
            t.rebalances, t.seconds);
        fmt::print("  all ranks: at most {:.0f} ghosts on one rank, {:.0f} bytes per refresh in all\n", most_ghosts,
                   all_refresh_bytes);
    }
#endif
    if (s.removed_outside > 0) fmt::print("  {} particles left the box and were removed\n", s.removed_outside);
    if (!c.table.empty()) {
        if (fresh_table)
            tab << "N,mu,threads,steps,wall_s,particle_steps_per_s,integrate,neighbor,pairs,boundaries,bytes_per_"
                   "particle\n";
        tab << fmt::format("{},{},{},{},{:.4f},{:.6g},{:.4f},{:.4f},{:.4f},{:.4f},{:.0f}\n", n, c.mu(),
                           omp_get_max_threads(), c.steps, wall, rate, t.integrate / wall, t.neighbor / wall,
                           t.pairs / wall, t.boundaries / wall, s.bytes_per_particle());
        tab.close();
        if (!tab)
            throw io_error(fmt::format("writing the row to --table '{}' failed: {}", c.table, std::strerror(errno)));
    }
    return 0;
}
}  // namespace

int main(int argc, char** argv) {
    config c;
    app::options opt("tellin-bench", "Dense-bed throughput benchmark (the LAMMPS comparison scene)");
    // Below 27 the box formula gives no lattice cell across (nx = 0).
    opt.add("n", c.n, "particle count when tellin settles the bed", 27, 1e8);
    app::add_parameters(opt, c.friction, "contact.{}");  // 0: the frictionless bed (walls keep the default)
    opt.alias("mu", "contact.mu");
    opt.add("threads", c.threads, "OpenMP threads (0 = default)", 0, 1024);
    opt.add("steps", c.steps, "timed steps", 1, 1e9);
    opt.add("warmup", c.warmup, "steps before timing", 0, 1e9);
    opt.add("settle", c.settle, "settling steps when tellin builds the bed", 0, 1e9);
    opt.add("seed", c.seed, "random seed", 0, 1e15);
    opt.add("lammps-data", c.lammps_data, "read the bed from this LAMMPS data file instead");
    opt.add("table", c.table, "append a CSV row to this file");
    opt.add("write-data", c.write_data, "write the bed tellin settled to this LAMMPS data file");
    opt.add("state-digest", c.state_digest, "print the digest of the whole state after the timed steps");
    opt.add("track-energy", c.track_energy,
            "keep the energy budget and print it after the timed steps (energy_bits=: its terms' bits, the same on "
            "any process count in id order)");
    opt.add("split-axis", c.split_axis, "under mpirun: slabs along this axis (0, 1, 2; -1: the grid of --split-grid)",
            -1, 2);
    opt.add("split-grid", c.split_grid,
            "under mpirun: the grid of domains along x, y, z, AxBxC (0: chosen), or auto (the least cut area)");
    opt.add("rebalance", c.rebalance,
            "under mpirun: at a rebuild where the fullest domain holds more than this times the mean count, move the "
            "cuts to equal counts (0: never; it changes no bit of the state)",
            0, 1e9);
    opt.add("checkpoint", c.checkpoint,
            "after the timed steps, write the state by id here (a split run's checkpoint), timed");
    opt.add("sum-order", c.sum_order,
            "order of each particle's pair loads: tiles (fastest) or ids (independent of the particles' order)");
#if defined(TELLIN_HAVE_MPI)
    mpi::session mpi_session(argc, argv);
#else
    if (!app::alone_or_say("tellin-bench")) return 2;  // each process would time the whole bed on its own
#endif
    const int rc = tellin::app::guarded_main("tellin-bench", [&] {
        if (!opt.parse(argc, argv)) return 0;
        if (c.threads > 0) omp_set_num_threads(c.threads);
        return c.mu() > 0 ? run<frictional_bed>(c) : run<frictionless_bed>(c);
    });
#if defined(TELLIN_HAVE_MPI)
    if (rc != 0 && mpi::session::size() > 1) MPI_Abort(MPI_COMM_WORLD, rc);  // the others wait for this one
#endif
    return rc;
}
