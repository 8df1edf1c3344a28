#pragma once
// What a scene split across processes asks of its domain decomposition. The
// scene holds a pointer to one (null on one process: then none of this
// runs) and calls it at fixed points of its step; tellin/mpi/grid_domain.hpp
// implements it over MPI. Every call is collective: every process makes it at
// the same point, and the reductions return the same value on all of them.
//
//   rebuild:  ghosts dropped, histories saved by id   -> migrate
//             owned particles sorted                  -> gather_ghosts
//   between rebuilds, before each force evaluation    -> refresh_ghosts
//   the rebuild decision, the time-step check, r_max  -> any, min, max
//   the energy budget and the energies (exact sums)   -> sum
//   a body part's face loads                          -> allgather
//   the state by id (a checkpoint), onto the first    -> gather
//
// The split gives the bits of one process only in id order
// (settings::sum_order::ids, scene/id_order_pass.hpp), which the scene's
// distribute() sets.
#include <tellin/core/exact_sum.hpp>
#include <tellin/core/types.hpp>

#include <cstddef>
#include <span>
#include <vector>

namespace tellin {

template <class Scene>
class distribution {
public:
    virtual ~distribution() = default;
    /// Logical or, minimum and maximum over the processes.
    [[nodiscard]] virtual bool any(bool local) = 0;
    [[nodiscard]] virtual real min(real local) = 0;
    [[nodiscard]] virtual real max(real local) = 0;
    /// Each of `sums` replaced by its sum over the processes (exactly: the
    /// same bits for any split of the same terms).
    virtual void sum(std::span<exact_sum> sums) = 0;
    /// Every process's bytes, concatenated in rank order, on every process.
    [[nodiscard]] virtual std::vector<char> allgather(const std::vector<char>& local) = 0;
    /// Every process's bytes, one buffer each in rank order, on the first
    /// process (is_root()); none elsewhere.
    [[nodiscard]] virtual std::vector<std::vector<char>> gather(const std::vector<char>& local) = 0;
    [[nodiscard]] virtual bool is_root() const = 0;
    /// At a rebuild, with the ghosts dropped and the contact histories saved
    /// by id: the owned particles outside this process's domain go to their
    /// owners with the saved histories of their contacts; those arriving are
    /// appended with theirs.
    virtual void migrate(Scene& s) = 0;
    /// After the owned particles are sorted: copies of the particles of other
    /// domains within `halo` of this one appended as ghosts.
    virtual void gather_ghosts(Scene& s, real halo) = 0;
    /// Between rebuilds, before each force evaluation: the ghosts' positions,
    /// velocities and spins from their owners.
    virtual void refresh_ghosts(Scene& s) = 0;
};

}  // namespace tellin
