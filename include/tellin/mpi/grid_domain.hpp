#pragma once
// One scene split across MPI processes in a Cartesian grid of domains
// (scene/distribution.hpp says what the scene asks of it, and when).
//
//   tellin::mpi::session mpi(argc, argv);          // MPI_Init ... MPI_Finalize
//   my_scene s;  ... every process adds the same particles (the same ids) ...
//   tellin::mpi::grid_domain<my_scene> domain;      // on MPI_COMM_WORLD, grid chosen
//   domain.distribute(s);                           // keeps this process's domain
//   s.run(n);
//
// The grid. nx x ny x nz = the process count, chosen at distribute() from
// the particles' box: of the layouts whose domains are all at least one ghost
// layer wide, the one with the least cut area (the ghosts' volume), so a flat
// bed is cut in columns before it is cut in layers. A shape may be asked for
// (grid_domain(comm, {4, 1, 1}) for slabs along x; a 0 leaves that axis to
// the choice): one whose product is not the process count, or that the count
// does not divide, is an error naming both, as is a process count that no
// layout of the box can hold. The cuts along each axis put equal particle
// counts in its layers at distribute(); the grid is a tensor product, so the
// domains of one layer share its cuts.
//
// Ghosts. At each rebuild a process receives copies of the particles of
// other domains within halo = 2 r_max + skin of its own, all of their
// fields, axis by axis: along x from its two neighbours, then along y from
// its neighbours in y, which pass on what they got along x with their own,
// then along z (corners and edges so arrive once, from one neighbour). A
// domain must be at least as wide as the ghost layer along every cut axis,
// or the layer of one neighbour would reach past it (an error naming both
// widths). Between rebuilds, before each force evaluation, the ghosts'
// positions, velocities and spins, in the same order (refresh_ghosts), and
// their last forces and torques where the evaluation reads them (a
// predicting integrator, the energy budget: scene::ghosts_need_forces). A
// pair across a cut is computed by both processes, in the same orientation
// (smaller id first) and from the same bits, so each gets the same force
// and history without sending forces back: one message per neighbour, axis
// and step, 48 or 72 bytes per ghost.
//
// Migration. At a rebuild an owned particle outside the domain goes to its
// domain's process with every field (directly, to any process). It also
// carries the saved histories of its pair, wall and part contacts (keyed by
// ids, as at every rebuild). A pair a process computed as a cross pair
// arrives twice and is kept once.
//
// Rebalancing. At a rebuild where the fullest domain holds more than
// rebalance_above() times the mean count (1.25 unless set; 0: never), the
// cuts of every cut axis move to equal counts again from every particle's
// coordinate, before the migration. In id order this changes no bit of the
// state.
//
// Every call is collective. traffic() counts what was sent.
#include <tellin/core/bytes.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>
#include <tellin/scene/distribution.hpp>
#include <tellin/scene/domain_grid.hpp>

#include <fmt/core.h>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace tellin::mpi {

using tellin::grid_shape;

/// MPI for a program's lifetime (threads: only the main thread calls MPI).
class session {
public:
    session(int& argc, char**& argv) {
        int provided = 0;
        MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    }
    session(const session&) = delete;
    session& operator=(const session&) = delete;
    ~session() {
        int done = 0;
        MPI_Finalized(&done);
        if (!done) MPI_Finalize();
    }
    [[nodiscard]] static int rank(MPI_Comm c = MPI_COMM_WORLD) {
        int r = 0;
        MPI_Comm_rank(c, &r);
        return r;
    }
    [[nodiscard]] static int size(MPI_Comm c = MPI_COMM_WORLD) {
        int n = 1;
        MPI_Comm_size(c, &n);
        return n;
    }
};

/// What a domain sent, summed over its calls (this process's share).
struct traffic {
    std::uint64_t ghost_builds = 0, ghosts_received = 0, ghost_bytes = 0;  // at rebuilds
    std::uint64_t refreshes = 0, refresh_bytes = 0;                        // between them
    std::uint64_t migrated = 0, migrate_bytes = 0;                         // particles and their histories
    std::uint64_t rebalances = 0;                                          // cuts moved (rebalance_above)
    double seconds = 0;                                                    // in these exchanges
};

template <class Scene>
class grid_domain final : public distribution<Scene> {
public:
    /// shape: the domains along x, y and z; 0 (all, by default): chosen from
    /// the particles' box at distribute() (choose_grid).
    explicit grid_domain(MPI_Comm comm = MPI_COMM_WORLD, grid_shape shape = {0, 0, 0})
        : comm_(comm), rank_(session::rank(comm)), size_(session::size(comm)), asked_(shape) {
        for (int n : shape)
            if (n < 0)
                fail("grid_domain: the domain counts {}x{}x{} must be >= 0 (0: chosen)", shape[0], shape[1], shape[2]);
    }

    [[nodiscard]] int rank() const { return rank_; }
    [[nodiscard]] int size() const { return size_; }
    /// The domains along x, y and z (after distribute()).
    [[nodiscard]] const grid_shape& shape() const { return shape_; }
    /// "AxBxC" (after distribute()).
    [[nodiscard]] std::string shape_text() const { return fmt::format("{}x{}x{}", shape_[0], shape_[1], shape_[2]); }
    /// This process's place in the grid.
    [[nodiscard]] const grid_shape& place() const { return place_; }
    /// The domains' lower bounds along axis a (the first is -inf).
    [[nodiscard]] const std::vector<real>& cuts(int a) const { return cuts_[std::size_t(a)]; }
    [[nodiscard]] const traffic& sent() const { return traffic_; }
    /// The imbalance (fullest domain's count over the mean) above which a
    /// rebuild moves the cuts; 0: never.
    void rebalance_above(real ratio) {
        if (!(ratio == 0 || ratio >= 1)) fail("grid_domain::rebalance_above({}): 0 (never) or at least 1", ratio);
        rebalance_above_ = ratio;
    }

    /// Every process holds the same particles, with the same ids: lay out
    /// the grid, cut each axis into layers of equal particle counts and keep
    /// this process's domain. Then the scene is split (s.distribute): call
    /// before its first step.
    void distribute(Scene& s) {
        auto& P = s.particles;
        const std::size_t n = P.local_count();
        if (n < std::size_t(size_))
            fail("{} processes for {} particles: each domain needs at least one (use at most {} processes)", size_, n,
                 n);
        vec3 lo = vec3::Constant(std::numeric_limits<real>::infinity()), hi = -lo;
        real r_max = 0;
        for (std::size_t i = 0; i < n; ++i)
            lo = lo.cwiseMin(P.x[i]), hi = hi.cwiseMax(P.x[i]), r_max = std::max(r_max, P.radius[i]);
        shape_ = choose_grid(size_, hi - lo, 2 * r_max + s.config.skin, asked_);
        place_ = {rank_ % shape_[0], (rank_ / shape_[0]) % shape_[1], rank_ / (shape_[0] * shape_[1])};
        for (int a = 0; a < 3; ++a) {
            std::vector<real> c = coordinates(P, a);
            cut_at_equal_counts(a, c);
        }
        s.distribute(*this);  // first: it keeps the contact histories by id
        P.remove_if([&](std::size_t i) { return owner(P.x[i]) != rank_; });
    }

    /// The process whose domain holds x.
    [[nodiscard]] int owner(const vec3& x) const {
        grid_shape c{};
        for (std::size_t a = 0; a < 3; ++a)
            c[a] = int(std::upper_bound(cuts_[a].begin() + 1, cuts_[a].end(), x[int(a)]) - (cuts_[a].begin() + 1));
        return rank_at(c);
    }

    bool any(bool local) override {
        int v = local ? 1 : 0, out = 0;
        MPI_Allreduce(&v, &out, 1, MPI_INT, MPI_LOR, comm_);
        return out != 0;
    }
    real min(real local) override { return reduce(local, MPI_MIN); }
    real max(real local) override { return reduce(local, MPI_MAX); }
    void sum(std::span<exact_sum> sums) override {
        constexpr std::size_t w = exact_sum::digit_count + 1;  // the digits, then the non-finite flag
        std::vector<std::int64_t> mine(w * sums.size()), all(w * sums.size());
        for (std::size_t j = 0; j < sums.size(); ++j) {
            const auto& d = sums[j].digits();
            std::copy(d.begin(), d.end(), mine.begin() + std::ptrdiff_t(w * j));
            mine[w * j + w - 1] = sums[j].non_finite() ? 1 : 0;
        }
        MPI_Allreduce(mine.data(), all.data(), int(mine.size()), MPI_INT64_T, MPI_SUM, comm_);
        for (std::size_t j = 0; j < sums.size(); ++j) {
            exact_sum::digits_type d{};
            std::copy_n(all.begin() + std::ptrdiff_t(w * j), d.size(), d.begin());
            sums[j].assign_digits(d, all[w * j + w - 1] != 0);
        }
    }

    std::vector<char> allgather(const std::vector<char>& local) override {
        const int mine = int(local.size());
        std::vector<int> counts(static_cast<std::size_t>(size_)), at(static_cast<std::size_t>(size_), 0);
        MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
        std::exclusive_scan(counts.begin(), counts.end(), at.begin(), 0);
        std::vector<char> all(std::size_t(at.back() + counts.back()));
        MPI_Allgatherv(local.data(), mine, MPI_CHAR, all.data(), counts.data(), at.data(), MPI_CHAR, comm_);
        return all;
    }

    std::vector<std::vector<char>> gather(const std::vector<char>& local) override {
        const int mine = int(local.size());
        std::vector<int> counts(static_cast<std::size_t>(size_)), at(static_cast<std::size_t>(size_), 0);
        MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
        std::exclusive_scan(counts.begin(), counts.end(), at.begin(), 0);
        std::vector<char> all(rank_ == 0 ? std::size_t(at.back() + counts.back()) : 0);
        MPI_Gatherv(local.data(), mine, MPI_CHAR, all.data(), counts.data(), at.data(), MPI_CHAR, 0, comm_);
        std::vector<std::vector<char>> out;
        if (rank_ == 0)
            for (int r = 0; r < size_; ++r)
                out.emplace_back(all.begin() + at[std::size_t(r)],
                                 all.begin() + at[std::size_t(r)] + counts[std::size_t(r)]);
        return out;
    }
    [[nodiscard]] bool is_root() const override { return rank_ == 0; }

    void migrate(Scene& s) override {
        if (size_ == 1) return;
        const double t0 = MPI_Wtime();
        auto& P = s.particles;
        const std::size_t n = P.local_count();
        if (rebalance_above_ > 0) rebalance(P);
        std::vector<int> dest(n);
        std::vector<std::vector<std::size_t>> leaving(static_cast<std::size_t>(size_));
        std::unordered_map<particle_id, int> dest_of;
        for (std::size_t i = 0; i < n; ++i) {
            dest[i] = owner(P.x[i]);
            if (dest[i] != rank_) {
                leaving[std::size_t(dest[i])].push_back(i);
                dest_of.emplace(P.id[i], dest[i]);
            }
        }
        std::vector<byte_writer> out(static_cast<std::size_t>(size_));
        for (int r = 0; r < size_; ++r)
            if (r != rank_) P.pack(out[std::size_t(r)], leaving[std::size_t(r)]);
        pack_histories(s, dest_of, out);
        P.remove_if([&](std::size_t i) { return dest[i] != rank_; });
        const auto in = exchange(out);
        for (int r = 0; r < size_; ++r) {
            if (r == rank_ || in[std::size_t(r)].empty()) continue;
            byte_reader rd(in[std::size_t(r)].data(), in[std::size_t(r)].size());
            traffic_.migrated += P.append(rd, true);
            unpack_histories(s, rd);
        }
        for (std::size_t r = 0; r < out.size(); ++r) traffic_.migrate_bytes += out[r].data.size();
        traffic_.seconds += MPI_Wtime() - t0;
    }

    void gather_ghosts(Scene& s, real halo) override {
        for (auto& x : exchanges_) x = {};
        if (size_ == 1) return;
        const double t0 = MPI_Wtime();
        for (std::size_t a = 0; a < 3; ++a)
            for (int r = 1; r + 1 < shape_[a]; ++r) {
                const real width = cuts_[a][std::size_t(r) + 1] - cuts_[a][std::size_t(r)];
                if (width < halo)
                    fail(
                        "domain layer {} of {} along axis {} is {} m wide, less than the ghost layer of {} m "
                        "(2 r_max + skin): use fewer processes along that axis",
                        r, shape_[a], a, width, halo);
            }
        auto& P = s.particles;
        for (std::size_t a = 0; a < 3; ++a) {
            if (shape_[a] == 1) continue;
            auto& x = exchanges_[a];
            const auto& cut = cuts_[a];
            const int c = place_[a];
            // owned particles and the ghosts of the earlier axes
            for (std::size_t i = 0; i < P.size(); ++i) {
                const real v = P.x[i][int(a)];
                if (c > 0 && v < cut[std::size_t(c)] + halo) x.send_lo.push_back(i);
                if (c + 1 < shape_[a] && v >= cut[std::size_t(c) + 1] - halo) x.send_hi.push_back(i);
            }
            byte_writer lo, hi;
            P.pack(lo, x.send_lo);
            P.pack(hi, x.send_hi);
            const auto [from_lo, from_hi] = swap_with_neighbours(int(a), lo.data, hi.data);
            x.first = P.size();
            if (!from_lo.empty()) {
                byte_reader rd(from_lo.data(), from_lo.size());
                x.from_lo = P.append(rd, false);
            }
            if (!from_hi.empty()) {
                byte_reader rd(from_hi.data(), from_hi.size());
                x.from_hi = P.append(rd, false);
            }
            traffic_.ghosts_received += x.from_lo + x.from_hi;
            traffic_.ghost_bytes += lo.data.size() + hi.data.size();
        }
        ++traffic_.ghost_builds;
        traffic_.seconds += MPI_Wtime() - t0;
    }

    void refresh_ghosts(Scene& s) override {
        if (size_ == 1) return;
        const double t0 = MPI_Wtime();
        auto& P = s.particles;
        const bool forces = s.ghosts_need_forces();  // and the last forces and torques
        auto pack = [&](const std::vector<std::size_t>& idx) {
            byte_writer b;
            for (auto i : idx) {
                b.put(P.x[i]);
                b.put(P.v[i]);
                if constexpr (Scene::store_type::has_rotation) b.put(P.rot.w[i]);
                if (forces) {
                    b.put(P.f[i]);
                    if constexpr (Scene::store_type::has_rotation) b.put(P.rot.t[i]);
                }
            }
            return b;
        };
        auto unpack = [&](const std::vector<char>& in, std::size_t first, std::size_t count) {
            byte_reader rd(in.data(), in.size());
            for (std::size_t g = first; g < first + count; ++g) {
                P.x[g] = rd.get<vec3>();
                P.v[g] = rd.get<vec3>();
                if constexpr (Scene::store_type::has_rotation) P.rot.w[g] = rd.get<vec3>();
                if (forces) {
                    P.f[g] = rd.get<vec3>();
                    if constexpr (Scene::store_type::has_rotation) P.rot.t[g] = rd.get<vec3>();
                }
            }
        };
        // axis by axis, as gathered: a ghost passed on along y was refreshed along x first
        for (std::size_t a = 0; a < 3; ++a) {
            if (shape_[a] == 1) continue;
            const auto& x = exchanges_[a];
            const byte_writer lo = pack(x.send_lo), hi = pack(x.send_hi);
            const auto [from_lo, from_hi] = swap_with_neighbours(int(a), lo.data, hi.data);
            unpack(from_lo, x.first, x.from_lo);
            unpack(from_hi, x.first + x.from_lo, x.from_hi);
            traffic_.refresh_bytes += lo.data.size() + hi.data.size();
        }
        ++traffic_.refreshes;
        traffic_.seconds += MPI_Wtime() - t0;
    }

private:
    [[nodiscard]] int rank_at(const grid_shape& c) const { return c[0] + shape_[0] * (c[1] + shape_[1] * c[2]); }

    // The owned particles' coordinates along axis a; none where the axis is
    // not cut (one layer: its cuts need none).
    template <class Store>
    [[nodiscard]] std::vector<real> coordinates(const Store& P, int a) const {
        if (shape_[std::size_t(a)] == 1) return {};
        std::vector<real> c(P.local_count());
        for (std::size_t i = 0; i < c.size(); ++i) c[i] = P.x[i][a];
        return c;
    }

    // Axis a's cuts between equal counts of the coordinates `c` (every particle's).
    void cut_at_equal_counts(int a, std::vector<real>& c) {
        auto& cut = cuts_[std::size_t(a)];
        const int layers = shape_[std::size_t(a)];
        cut.assign(static_cast<std::size_t>(layers), -std::numeric_limits<real>::infinity());
        if (layers == 1) return;
        std::sort(c.begin(), c.end());
        const std::size_t n = c.size();
        for (int r = 1; r < layers; ++r) {
            const std::size_t q = n * std::size_t(r) / std::size_t(layers);
            cut[std::size_t(r)] = real(0.5) * (c[q - 1] + c[q]);
            if (!(cut[std::size_t(r)] > cut[std::size_t(r) - 1]))
                fail("{} layers of domains along axis {}: too many particles at one coordinate to cut them", layers, a);
        }
    }

    // The cuts moved to equal counts if the fullest domain is over the limit.
    template <class Store>
    void rebalance(const Store& P) {
        const std::size_t n = P.local_count();
        std::uint64_t mine = n, fullest = 0, total = 0;
        MPI_Allreduce(&mine, &fullest, 1, MPI_UINT64_T, MPI_MAX, comm_);
        MPI_Allreduce(&mine, &total, 1, MPI_UINT64_T, MPI_SUM, comm_);
        if (double(fullest) <= rebalance_above_ * double(total) / size_ || total < std::uint64_t(size_)) return;
        for (int a = 0; a < 3; ++a) {
            if (shape_[std::size_t(a)] == 1) continue;
            const std::vector<real> c = coordinates(P, a);
            byte_writer b;
            b.put_range(c.data(), c.size());
            const auto all = allgather(b.data);
            std::vector<real> every(all.size() / sizeof(real));
            std::memcpy(every.data(), all.data(), all.size());
            cut_at_equal_counts(a, every);
        }
        ++traffic_.rebalances;
    }

    real reduce(real local, MPI_Op op) {
        double v = local, out = 0;
        MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, op, comm_);
        return real(out);
    }

    // The saved histories (scene_rebuild::save_histories) of the leaving
    // particles' contacts, into their destinations' messages: pairs, then
    // each wall's, then each part's.
    void pack_histories(Scene& s, const std::unordered_map<particle_id, int>& dest_of,
                        std::vector<byte_writer>& out) const {
        auto pack_set = [&](const auto& set) {
            using entry = typename std::remove_reference_t<decltype(set.entries)>::value_type;
            std::vector<std::vector<entry>> to(static_cast<std::size_t>(size_));
            for (const auto& e : set.entries) {
                const auto a = dest_of.find(e.a), b = dest_of.find(e.b);
                if (a != dest_of.end()) to[std::size_t(a->second)].push_back(e);
                if (b != dest_of.end() && (a == dest_of.end() || b->second != a->second))
                    to[std::size_t(b->second)].push_back(e);
            }
            for (int r = 0; r < size_; ++r) {
                if (r == rank_) continue;
                out[std::size_t(r)].put(std::uint64_t(to[std::size_t(r)].size()));
                out[std::size_t(r)].put_range(to[std::size_t(r)].data(), to[std::size_t(r)].size());
            }
        };
        for_each_saved_set(s, pack_set);
    }
    void unpack_histories(Scene& s, byte_reader& rd) const {
        for_each_saved_set(s, [&](auto& set) {
            using entry = typename std::remove_reference_t<decltype(set.entries)>::value_type;
            std::vector<entry> extra(std::size_t(rd.get<std::uint64_t>()));
            rd.get_range(extra.data(), extra.size());
            set.merge(extra);
        });
    }
    // f(saved_set&) for the pairs', each wall's and each part's (those that
    // keep a history), in that order on every process.
    template <class F>
    static void for_each_saved_set(Scene& s, F&& f) {
        auto& saved = s.saved_;
        if constexpr (!is_empty_state_v<typename Scene::pair_history_type>) f(saved.pairs);
        if constexpr (Scene::has_walls && !is_empty_state_v<typename Scene::wall_history_type>)
            for (std::size_t w = 0; w < saved.walls.size(); ++w) f(saved.walls[w]);
        if constexpr (!is_empty_state_v<typename Scene::body_history_type>)
            for (auto& p : saved.parts) f(p);
    }

    // Sends `to_lo` to the neighbour below along axis a and `to_hi` to the
    // one above; returns what they sent here (empty at the grid's ends).
    std::pair<std::vector<char>, std::vector<char>> swap_with_neighbours(int a, const std::vector<char>& to_lo,
                                                                         const std::vector<char>& to_hi) {
        const auto ax = std::size_t(a);
        grid_shape below = place_, above = place_;
        --below[ax], ++above[ax];
        const int lo = place_[ax] > 0 ? rank_at(below) : MPI_PROC_NULL;
        const int hi = place_[ax] + 1 < shape_[ax] ? rank_at(above) : MPI_PROC_NULL;
        std::uint64_t n_lo = to_lo.size(), n_hi = to_hi.size(), from_lo = 0, from_hi = 0;
        MPI_Sendrecv(&n_lo, 1, MPI_UINT64_T, lo, 0, &from_hi, 1, MPI_UINT64_T, hi, 0, comm_, MPI_STATUS_IGNORE);
        MPI_Sendrecv(&n_hi, 1, MPI_UINT64_T, hi, 1, &from_lo, 1, MPI_UINT64_T, lo, 1, comm_, MPI_STATUS_IGNORE);
        std::vector<char> in_lo(from_lo), in_hi(from_hi);
        MPI_Sendrecv(to_lo.data(), int(n_lo), MPI_CHAR, lo, 2, in_hi.data(), int(from_hi), MPI_CHAR, hi, 2, comm_,
                     MPI_STATUS_IGNORE);
        MPI_Sendrecv(to_hi.data(), int(n_hi), MPI_CHAR, hi, 3, in_lo.data(), int(from_lo), MPI_CHAR, lo, 3, comm_,
                     MPI_STATUS_IGNORE);
        return {std::move(in_lo), std::move(in_hi)};
    }

    // out[r] to rank r, for every r; returns what each rank sent here.
    std::vector<std::vector<char>> exchange(const std::vector<byte_writer>& out) {
        std::vector<int> send_n(static_cast<std::size_t>(size_)), recv_n(static_cast<std::size_t>(size_)),
            send_at(static_cast<std::size_t>(size_)), recv_at(static_cast<std::size_t>(size_));
        for (int r = 0; r < size_; ++r) send_n[std::size_t(r)] = int(out[std::size_t(r)].data.size());
        MPI_Alltoall(send_n.data(), 1, MPI_INT, recv_n.data(), 1, MPI_INT, comm_);
        std::exclusive_scan(send_n.begin(), send_n.end(), send_at.begin(), 0);
        std::exclusive_scan(recv_n.begin(), recv_n.end(), recv_at.begin(), 0);
        std::vector<char> send(std::size_t(send_at.back() + send_n.back()));
        for (int r = 0; r < size_; ++r)
            std::copy(out[std::size_t(r)].data.begin(), out[std::size_t(r)].data.end(),
                      send.begin() + send_at[std::size_t(r)]);
        std::vector<char> recv(std::size_t(recv_at.back() + recv_n.back()));
        MPI_Alltoallv(send.data(), send_n.data(), send_at.data(), MPI_CHAR, recv.data(), recv_n.data(), recv_at.data(),
                      MPI_CHAR, comm_);
        std::vector<std::vector<char>> in(static_cast<std::size_t>(size_));
        for (int r = 0; r < size_; ++r)
            in[std::size_t(r)].assign(recv.begin() + recv_at[std::size_t(r)],
                                      recv.begin() + recv_at[std::size_t(r)] + recv_n[std::size_t(r)]);
        return in;
    }

    // One axis's ghost exchange: what this process sends each way (owned
    // particles and earlier axes' ghosts) and where its ghosts from below,
    // then from above, start in the store.
    struct axis_exchange {
        std::vector<std::size_t> send_lo, send_hi;
        std::size_t first = 0, from_lo = 0, from_hi = 0;
    };

    MPI_Comm comm_;
    int rank_, size_;
    grid_shape asked_, shape_{1, 1, 1}, place_{0, 0, 0};
    real rebalance_above_ = real(1.25);
    std::array<std::vector<real>, 3> cuts_;  // cuts_[a][l]: layer l's lower bound along axis a
    std::array<axis_exchange, 3> exchanges_;
    traffic traffic_;
};

}  // namespace tellin::mpi
