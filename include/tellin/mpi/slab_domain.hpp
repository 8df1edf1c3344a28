#pragma once
// One scene split across MPI processes in slabs along one axis
// (scene/distribution.hpp says what the scene asks of it, and when).
//
//   tellin::mpi::session mpi(argc, argv);          // MPI_Init ... MPI_Finalize
//   my_scene s;  ... every process adds the same particles (the same ids) ...
//   tellin::mpi::slab_domain<my_scene> domain;      // on MPI_COMM_WORLD
//   domain.distribute(s);                           // keeps this process's slab
//   s.run(n);
//
// Slabs. The axis is the longest extent of the particles (or the one asked
// for). Its cuts put equal particle counts in the slabs at distribute().
// A slab must be at least as wide as the ghost layer, or the layer of one
// neighbour would reach past it (an error naming both widths).
//
// Ghosts. At each rebuild a process receives copies of its neighbours'
// particles within halo = 2 r_max + skin of its slab, all of their fields.
// Between rebuilds, before each force evaluation, their positions,
// velocities and spins (refresh_ghosts). A pair across a cut is computed by
// both processes, in the same orientation (smaller id first) and from the
// same bits, so each gets the same force and history without sending forces
// back: one message per neighbour and step, 48 or 72 bytes per ghost.
//
// Migration. At a rebuild an owned particle outside the slab goes to its
// slab's process with every field. It also carries the saved histories of
// its pair, wall and part contacts (keyed by ids, as at every rebuild). A
// pair a process computed as a cross pair arrives twice and is kept once.
//
// Rebalancing. At a rebuild where the fullest slab holds more than
// rebalance_above() times the mean count (1.25 unless set; 0: never), the
// cuts move to equal counts again from every particle's coordinate, before
// the migration. In id order this changes no bit of the state.
//
// Every call is collective. traffic() counts what was sent.
#include <tellin/core/bytes.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>
#include <tellin/scene/distribution.hpp>

#include <fmt/core.h>
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <vector>

namespace tellin::mpi {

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
class slab_domain final : public distribution<Scene> {
public:
    /// axis: 0, 1 or 2, or -1 for the particles' longest extent.
    explicit slab_domain(MPI_Comm comm = MPI_COMM_WORLD, int axis = -1)
        : comm_(comm), rank_(session::rank(comm)), size_(session::size(comm)), axis_(axis) {
        if (axis < -1 || axis > 2) fail("slab_domain: axis = {} must be 0, 1, 2 or -1 (the longest)", axis);
    }

    [[nodiscard]] int rank() const { return rank_; }
    [[nodiscard]] int size() const { return size_; }
    [[nodiscard]] int axis() const { return axis_; }
    /// The slabs' lower bounds along the axis (the first is -inf).
    [[nodiscard]] const std::vector<real>& cuts() const { return cuts_; }
    [[nodiscard]] const traffic& sent() const { return traffic_; }
    /// The imbalance (fullest slab's count over the mean) above which a
    /// rebuild moves the cuts; 0: never.
    void rebalance_above(real ratio) {
        if (!(ratio == 0 || ratio >= 1)) fail("slab_domain::rebalance_above({}): 0 (never) or at least 1", ratio);
        rebalance_above_ = ratio;
    }

    /// Every process holds the same particles, with the same ids: cut the
    /// axis into slabs of equal particle counts and keep this one's. Then
    /// the scene is split (s.distribute): call before its first step.
    void distribute(Scene& s) {
        auto& P = s.particles;
        const std::size_t n = P.local_count();
        if (n < std::size_t(size_))
            fail("{} processes for {} particles: each slab needs at least one (use at most {} processes)", size_, n, n);
        if (axis_ < 0) {
            vec3 lo = vec3::Constant(std::numeric_limits<real>::infinity()), hi = -lo;
            for (std::size_t i = 0; i < n; ++i) lo = lo.cwiseMin(P.x[i]), hi = hi.cwiseMax(P.x[i]);
            const vec3 extent = hi - lo;
            axis_ = extent.x() >= extent.y() && extent.x() >= extent.z() ? 0 : (extent.y() >= extent.z() ? 1 : 2);
        }
        std::vector<real> c(n);
        for (std::size_t i = 0; i < n; ++i) c[i] = P.x[i][axis_];
        cut_at_equal_counts(c);
        s.distribute(*this);  // first: it keeps the contact histories by id
        P.remove_if([&](std::size_t i) { return owner(P.x[i]) != rank_; });
    }

    /// The process whose slab holds x.
    [[nodiscard]] int owner(const vec3& x) const {
        return int(std::upper_bound(cuts_.begin() + 1, cuts_.end(), x[axis_]) - (cuts_.begin() + 1));
    }

    bool any(bool local) override {
        int v = local ? 1 : 0, out = 0;
        MPI_Allreduce(&v, &out, 1, MPI_INT, MPI_LOR, comm_);
        return out != 0;
    }
    real min(real local) override { return reduce(local, MPI_MIN); }
    real max(real local) override { return reduce(local, MPI_MAX); }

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
        send_lo_.clear(), send_hi_.clear();
        ghosts_lo_ = ghosts_hi_ = 0;
        if (size_ == 1) return;
        const double t0 = MPI_Wtime();
        for (int r = 1; r + 1 < size_; ++r) {
            const real width = cuts_[std::size_t(r) + 1] - cuts_[std::size_t(r)];
            if (width < halo)
                fail(
                    "slab {} of {} along axis {} is {} m wide, less than the ghost layer of {} m (2 r_max + skin): "
                    "use fewer processes",
                    r, size_, axis_, width, halo);
        }
        auto& P = s.particles;
        const std::size_t n = P.local_count();
        for (std::size_t i = 0; i < n; ++i) {
            const real c = P.x[i][axis_];
            if (rank_ > 0 && c < cuts_[std::size_t(rank_)] + halo) send_lo_.push_back(i);
            if (rank_ + 1 < size_ && c >= cuts_[std::size_t(rank_) + 1] - halo) send_hi_.push_back(i);
        }
        byte_writer lo, hi;
        P.pack(lo, send_lo_);
        P.pack(hi, send_hi_);
        const auto [from_lo, from_hi] = swap_with_neighbours(lo.data, hi.data);
        if (!from_lo.empty()) {
            byte_reader rd(from_lo.data(), from_lo.size());
            ghosts_lo_ = P.append(rd, false);
        }
        if (!from_hi.empty()) {
            byte_reader rd(from_hi.data(), from_hi.size());
            ghosts_hi_ = P.append(rd, false);
        }
        ++traffic_.ghost_builds;
        traffic_.ghosts_received += ghosts_lo_ + ghosts_hi_;
        traffic_.ghost_bytes += lo.data.size() + hi.data.size();
        traffic_.seconds += MPI_Wtime() - t0;
    }

    void refresh_ghosts(Scene& s) override {
        if (size_ == 1) return;
        const double t0 = MPI_Wtime();
        auto& P = s.particles;
        auto pack = [&](const std::vector<std::size_t>& idx) {
            byte_writer b;
            for (auto i : idx) {
                b.put(P.x[i]);
                b.put(P.v[i]);
                if constexpr (Scene::store_type::has_rotation) b.put(P.rot.w[i]);
            }
            return b;
        };
        const byte_writer lo = pack(send_lo_), hi = pack(send_hi_);
        const auto [from_lo, from_hi] = swap_with_neighbours(lo.data, hi.data);
        auto unpack = [&](const std::vector<char>& in, std::size_t first, std::size_t count) {
            byte_reader rd(in.data(), in.size());
            for (std::size_t g = first; g < first + count; ++g) {
                P.x[g] = rd.get<vec3>();
                P.v[g] = rd.get<vec3>();
                if constexpr (Scene::store_type::has_rotation) P.rot.w[g] = rd.get<vec3>();
            }
        };
        unpack(from_lo, P.local_count(), ghosts_lo_);
        unpack(from_hi, P.local_count() + ghosts_lo_, ghosts_hi_);
        ++traffic_.refreshes;
        traffic_.refresh_bytes += lo.data.size() + hi.data.size();
        traffic_.seconds += MPI_Wtime() - t0;
    }

private:
    // Cuts between equal counts of the sorted coordinates `c` (every particle's).
    void cut_at_equal_counts(std::vector<real>& c) {
        std::sort(c.begin(), c.end());
        const std::size_t n = c.size();
        cuts_.assign(static_cast<std::size_t>(size_), -std::numeric_limits<real>::infinity());
        for (int r = 1; r < size_; ++r) {
            const std::size_t q = n * std::size_t(r) / std::size_t(size_);
            cuts_[std::size_t(r)] = real(0.5) * (c[q - 1] + c[q]);
            if (!(cuts_[std::size_t(r)] > cuts_[std::size_t(r) - 1]))
                fail("{} processes cannot split these particles into slabs along axis {}: too many at one coordinate",
                     size_, axis_);
        }
    }

    // The cuts moved to equal counts if the fullest slab is over the limit.
    template <class Store>
    void rebalance(const Store& P) {
        const std::size_t n = P.local_count();
        std::uint64_t mine = n, fullest = 0, total = 0;
        MPI_Allreduce(&mine, &fullest, 1, MPI_UINT64_T, MPI_MAX, comm_);
        MPI_Allreduce(&mine, &total, 1, MPI_UINT64_T, MPI_SUM, comm_);
        if (double(fullest) <= rebalance_above_ * double(total) / size_ || total < std::uint64_t(size_)) return;
        std::vector<real> c(n);
        for (std::size_t i = 0; i < n; ++i) c[i] = P.x[i][axis_];
        byte_writer b;
        b.put_range(c.data(), c.size());
        const auto all = allgather(b.data);
        std::vector<real> every(all.size() / sizeof(real));
        std::memcpy(every.data(), all.data(), all.size());
        cut_at_equal_counts(every);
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

    // Sends `to_lo` to rank - 1 and `to_hi` to rank + 1; returns what they
    // sent here (empty at the ends).
    std::pair<std::vector<char>, std::vector<char>> swap_with_neighbours(const std::vector<char>& to_lo,
                                                                         const std::vector<char>& to_hi) {
        const int lo = rank_ > 0 ? rank_ - 1 : MPI_PROC_NULL;
        const int hi = rank_ + 1 < size_ ? rank_ + 1 : MPI_PROC_NULL;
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

    MPI_Comm comm_;
    int rank_, size_, axis_;
    real rebalance_above_ = real(1.25);
    std::vector<real> cuts_;                      // cuts_[r]: slab r's lower bound
    std::vector<std::size_t> send_lo_, send_hi_;  // owned particles that are ghosts on rank - 1, rank + 1
    std::size_t ghosts_lo_ = 0, ghosts_hi_ = 0;   // ghosts from rank - 1, then from rank + 1
    traffic traffic_;
};

}  // namespace tellin::mpi
