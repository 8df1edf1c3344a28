#pragma once
// The scene's wall set: what the scene keeps about its container's walls
// (boundary/container.hpp) and does with them. The walls themselves are the
// scene's public `walls`, which users place and move; the wall set keeps,
// per wall, the candidate particles and their contacts (boundary_contacts:
// histories and last loads) and the wall's point when they were selected,
// and it
//   selects each wall's candidates (select), says when a wall moved far
//   enough to need a new selection (moved) and saves the histories of the
//   open contacts by particle id (save_histories);
//   evaluates the contacts of one tile's particles with every wall
//   (tile_contacts), in blocks through the wall kernel
//   (boundary/wall_kernel.hpp), with the energy budget's terms per lane when
//   it is tracked.
// A wall's candidates are sorted by particle (select), so a tile's are one
// range; each particle appears once per wall, so a block's loads are added
// in any order.
#include <tellin/boundary/container.hpp>
#include <tellin/boundary/wall_kernel.hpp>
#include <tellin/contact/boundary_contacts.hpp>
#include <tellin/contact/history.hpp>
#include <tellin/core/packed.hpp>
#include <tellin/core/types.hpp>

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace tellin {

template <class Container, class Friction>
class wall_set {
public:
    static constexpr bool has_walls = Container::has_walls;
    using history_type = std::conditional_t<has_walls, typename Friction::history_type, empty>;
    using contacts_type = boundary_contacts<history_type>;
    using contact_list = typename Container::template per_wall<contacts_type>;
    using saved_set = typename contact_history<history_type>::saved_set;
    using saved_list = typename Container::template per_wall<saved_set>;
    using walls_type = typename Container::template walls<Friction>;
    /// A block of wall candidates through the kernel.
    static constexpr std::size_t block = 32;
    template <std::size_t Groups>
    using lanes_type = wall_lanes<Groups, block>;

    /// Every wall's contacts (candidates, histories, last loads, energy terms).
    [[nodiscard]] const contact_list& contacts() const { return contacts_; }
    [[nodiscard]] contacts_type& contacts(std::size_t w) { return contacts_[w]; }
    /// f(contacts) for every wall, in order.
    template <class F>
    void for_each_contacts(F&& f) {
        for (auto& bc : contacts_) f(bc);
    }
    /// Before a tracked evaluation: every candidate's energy terms zeroed.
    void reset_energy_terms() {
        for (auto& bc : contacts_) bc.energy.assign(bc.size(), {0, 0, 0, 0});
    }
    /// Where wall w's point was when its candidates were selected.
    [[nodiscard]] vec3& reference(std::size_t w) { return refs_[w]; }
    /// Room for `count` walls' contacts and references (a checkpoint's).
    void resize(std::size_t count) {
        contacts_.resize(count);
        refs_.resize(count);
    }
    [[nodiscard]] std::size_t bytes() const {
        std::size_t b = 0;
        for (const auto& bc : contacts_) b += bc.bytes();
        return b;
    }

    /// Whether some wall moved more than `half_skin` since its candidates were selected.
    [[nodiscard]] bool moved(const walls_type& walls, real half_skin) const {
        for (std::size_t w = 0; w < walls.size(); ++w)
            if ((walls[w].point - refs_[w]).norm() > half_skin) return true;
        return false;
    }

    /// The open contacts' histories of every wall, keyed by the particles'
    /// ids (`id`), into `out` (whose buffers a rebuild reuses).
    template <class Workspace>
    void save_histories(const std::vector<particle_id>& id, saved_list& out, Workspace& sort, std::size_t id_bound,
                        const parallel_policy& parallel) const {
        out.resize(contacts_.size());
        for (std::size_t w = 0; w < contacts_.size(); ++w)
            contacts_[w].history.save_into(contacts_[w].history_keys(id), out[w], sort, id_bound, parallel);
    }

    /// Each wall's candidates among the owned particles of P: those within
    /// `skin` of its plane, with their histories from `saved`.
    template <class Store>
    void select(const walls_type& walls, const Store& P, real skin, const saved_list& saved, std::vector<char>& flags,
                const parallel_policy& parallel) {
        resize(walls.size());
        for (std::size_t w = 0; w < walls.size(); ++w) {
            const auto& wall = walls[w];
            auto& bc = contacts_[w];
            bc.select(
                P.local_count(), [&](std::size_t i) { return wall.distance(P.x[i]) < P.radius[i] + skin; }, flags,
                parallel);
            bc.history.restore(w < saved.size() ? saved[w] : no_saved_, bc.size(), bc.history_keys(P.id), parallel);
            bc.resize_loads(bc.size(), false);
            refs_[w] = wall.point;
        }
    }

    /// The contacts of particles [p0, p1) with every wall, in blocks through
    /// the kernel: `rows` the particles' packed rows (scene/particle_rows.hpp),
    /// `side` the particle side (spin(i) for rows without spin, add_force,
    /// add_torque; scene/boundary_contact.hpp), `sampler` the energy budget's
    /// velocities (Track), `friction_of(w)` wall w's friction.
    template <bool Track, class Law, class FrictionOf, class Side, class Sampler, std::size_t Groups>
    void tile_contacts(const walls_type& walls, const Law& law, FrictionOf&& friction_of, const quad* rows, Side& side,
                       const Sampler& sampler, std::size_t p0, std::size_t p1, real dt, lanes_type<Groups>& lanes) {
        for (std::size_t w = 0; w < walls.size(); ++w) {
            auto& bc = contacts_[w];
            const auto b = std::lower_bound(bc.particle.begin(), bc.particle.end(), index_t(p0));
            const auto e = std::lower_bound(b, bc.particle.end(), index_t(p1));
            const auto kb = std::size_t(b - bc.particle.begin()), ke = std::size_t(e - bc.particle.begin());
            for (std::size_t k0 = kb; k0 < ke; k0 += block)
                block_at<Track>(walls[w], law, friction_of(w), rows, side, sampler, bc, k0, std::min(ke, k0 + block),
                                dt, lanes);
        }
    }

private:
    // Candidates [k0, k1) of bc, at most one block: staged, through the
    // kernel, then their loads (and with Track their energy terms) added.
    template <bool Track, class Law, class Side, class Sampler, std::size_t Groups>
    static void block_at(const boundary::plane& wall, const Law& law, const Friction& friction, const quad* rows,
                         Side& side, const Sampler& sampler, contacts_type& bc, std::size_t k0, std::size_t k1, real dt,
                         lanes_type<Groups>& lanes) {
        constexpr bool rows_have_spin = Groups >= 3;  // scene/packed_rows.hpp
        const std::size_t valid = k1 - k0;
        for (std::size_t t = 0; t < block; ++t) {
            const bool in = t < valid;
            lanes.index[t] = bc.particle[in ? k0 + t : k0];  // padding lanes repeat the first, masked
            if constexpr (stores_history_v<Friction>) {
                const vec3 h = in ? bc.history[k0 + t] : vec3::Zero();
                for (std::size_t c = 0; c < 3; ++c) lanes.history[c][t] = h[c];
            }
        }
        stage_block(rows, lanes.index, lanes.particle);
        if constexpr (Friction::has_friction && !rows_have_spin)
            for (std::size_t t = 0; t < block; ++t) {
                const vec3 w = side.spin(std::size_t(lanes.index[t]));
                for (std::size_t c = 0; c < 3; ++c) lanes.spin[c][t] = w[c];
            }
        wall_block_kernel<Track>(law, friction, wall, valid, lanes, dt, sampler);
        for (std::size_t t = 0; t < valid; ++t) {
            const std::size_t i = std::size_t(lanes.index[t]);
            const vec3 f(lanes.load[0][t], lanes.load[1][t], lanes.load[2][t]);
            bc.force[k0 + t] = f;
            side.add_force(i, f);
            if constexpr (Friction::has_friction)
                side.add_torque(i, vec3(lanes.load[3][t], lanes.load[4][t], lanes.load[5][t]));
            if constexpr (stores_history_v<Friction>)
                bc.history[k0 + t] = vec3(lanes.history[0][t], lanes.history[1][t], lanes.history[2][t]);
            if constexpr (Track) bc.energy[k0 + t] = lanes.energy[t];
        }
    }

    [[no_unique_address]] contact_list contacts_;
    [[no_unique_address]] typename Container::template per_wall<vec3> refs_;
    inline static const saved_set no_saved_{};
};

}  // namespace tellin
