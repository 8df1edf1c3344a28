#pragma once
// Rebuilding a scene's contact lists: when (needs_rebuild, parts_moved),
// and how (rebuild_from): the histories of the open contacts saved by the
// ids of their particles, the particles checked for finite values, those
// that left the domain removed, the rest sorted in Morton order, the
// neighbour list built, the histories restored, and the walls' and body
// parts' candidate particles selected. A base of tellin::scene (CRTP).
#include <tellin/contact/history.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/parallel.hpp>
#include <tellin/core/types.hpp>
#include <tellin/neighbor/morton.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace tellin {

template <class Scene>
class scene_rebuild {
protected:
    // Walls and ghosts; owned particles are checked by integrate_begin, body
    // parts by parts_moved().
    [[nodiscard]] bool needs_rebuild() {
        auto& sc = self();
        if (sc.list_.needs_rebuild(sc.particles.x, sc.particles.local_count())) return true;
        const real half = real(0.5) * sc.config.skin;
        if constexpr (Scene::has_walls)
            if (sc.wall_set_.moved(sc.walls, half)) return true;
        return false;
    }

    // Into saved_, whose buffers every rebuild reuses.
    const auto& save_histories() {
        auto& sc = self();
        auto& s = sc.saved_;
        const std::size_t bound = id_bound();
        // the ids of each entry in the orientation its history is kept in
        sc.pair_history_.save_into([&](std::size_t k) { return sc.pair_ids(k); }, s.pairs, sc.history_sort_, bound,
                                   sc.config.parallel);
        if constexpr (Scene::has_walls)
            sc.wall_set_.save_histories(sc.particles.id, s.walls, sc.history_sort_, bound, sc.config.parallel);
        s.parts = save_part_histories();
        return s;
    }

    [[nodiscard]] auto save_part_histories() {
        auto& sc = self();
        return sc.body_set_.save_histories(sc.bodies, sc.particles.id, sc.history_sort_, id_bound(),
                                           sc.config.parallel);
    }

    // An upper bound of the ids in the contact keys for save_into (0: none
    // known): owned particles' ids lie below next_id, ghosts' come from
    // other processes.
    [[nodiscard]] std::size_t id_bound() const {
        const auto& sc = self();
        return sc.particles.ghost_count() == 0 ? std::size_t(sc.particles.next_id()) : 0;
    }

    void rebuild() { rebuild_from(save_histories()); }

    // Say which particles are about to be removed for leaving the domain
    // (config.on_leaving_domain), before their indices change.
    void report_leaving_domain() const {
        const auto& sc = self();
        using policy = typename Scene::settings::outside_policy;
        if (sc.config.on_leaving_domain == policy::count) return;
        const auto& P = sc.particles;
        std::size_t n = 0;
        std::string first;
        for (std::size_t i = 0; i < P.local_count(); ++i)
            if (!sc.config.domain.contains(P.x[i]) && n++ < 3)
                first += fmt::format("{}id {} at ({:.4g}, {:.4g}, {:.4g}) m", first.empty() ? "" : ", ", P.id[i],
                                     P.x[i].x(), P.x[i].y(), P.x[i].z());
        if (n == 0) return;
        const std::string what = fmt::format(
            "{} particle(s) left the domain [({:.4g}, {:.4g}, {:.4g}), ({:.4g}, {:.4g}, "
            "{:.4g})] m at step {} (t = {} s): {}{}",
            n, sc.config.domain.lo.x(), sc.config.domain.lo.y(), sc.config.domain.lo.z(), sc.config.domain.hi.x(),
            sc.config.domain.hi.y(), sc.config.domain.hi.z(), sc.step_count, sc.time, first, n > 3 ? ", ..." : "");
        if (sc.config.on_leaving_domain == policy::fail) throw error(what);
        fmt::print(stderr, "tellin: warning: {}; removed ({} removed so far)\n", what, sc.removed_outside + n);
    }

    template <class Saved>
    void rebuild_from(const Saved& saved) {
        auto& sc = self();
        sc.packed_.reordered();  // particles are reordered and removed below
        auto& P = sc.particles;
        for (std::size_t i = 0; i < P.local_count(); ++i)
            if (!P.x[i].allFinite() || !P.v[i].allFinite())
                throw error(
                    fmt::format("particle id {} has a non-finite position or velocity at step {} (t = {} s): "
                                "the time step is too large for this contact stiffness or speed",
                                P.id[i], sc.step_count, sc.time));
        report_leaving_domain();
        sc.removed_outside += P.remove_if([&](std::size_t i) { return !sc.config.domain.contains(P.x[i]); });
        if (sc.distribution_) {
            P.drop_ghosts();
            sc.distribution_->migrate(sc);  // owned particles to their domains, with their histories
        }
        real r_max = 0;
        for (std::size_t i = 0; i < P.local_count(); ++i) r_max = std::max(r_max, P.radius[i]);
        if (sc.distribution_) r_max = sc.distribution_->max(r_max);
        sc.list_.skin = sc.config.skin;
        sc.list_.parallel = sc.config.parallel;
        if (sc.config.sort_on_rebuild && P.local_count() > 1) {
            neighbor::morton_order(P.x, P.local_count(), sc.config.domain, 2 * r_max + sc.config.skin, sc.morton_,
                                   sc.config.parallel);
            P.permute(sc.morton_.perm);
        }
        // every partner an owned particle can touch before the next rebuild
        if (sc.distribution_) sc.distribution_->gather_ghosts(sc, 2 * r_max + sc.config.skin);
        // in tiles, each tile's touching entries first (the pair kernel skips
        // the others' registers); in id order the list keeps particle rows
        const std::size_t touching_tile = sc.in_id_order() ? 0 : Scene::tile_size(P.local_count());
        sc.list_.build(P.x, P.radius, P.local_count(), sc.config.domain, r_max, touching_tile);
        sc.orient_pairs();  // the orientation of the new list's entries (config.pair_sum_order)
        sc.pair_history_.restore(
            saved.pairs, sc.list_.size(), [&](std::size_t k) { return sc.pair_ids(k); }, sc.config.parallel);
        sc.resize_pair_loads();

        if constexpr (Scene::has_walls)
            sc.wall_set_.select(sc.walls, P, sc.config.skin, saved.walls, sc.flags_, sc.config.parallel);
        select_part_contacts(saved.parts);
    }

    // Candidate contacts of the body parts. A part that moved more than
    // skin/2 gets its candidates re-selected alone (the pair list stays):
    // particles may then have moved up to one skin since that selection
    // (skin/2 either side of the list's reference), the part up to skin/2,
    // so parts select with a margin of 1.5 skins.
    [[nodiscard]] real part_margin() const { return real(1.5) * self().config.skin; }

    template <class Saved>
    void select_part_contacts(const Saved& saved_parts) {
        auto& sc = self();
        sc.body_set_.select(sc.bodies, sc.particles, part_margin(), saved_parts, sc.by_id_, sc.flags_,
                            sc.config.parallel);
    }

    [[nodiscard]] bool parts_moved() {
        auto& sc = self();
        return sc.body_set_.moved(sc.bodies, real(0.5) * sc.config.skin);
    }

    void reselect_parts() { select_part_contacts(save_part_histories()); }

private:
    [[nodiscard]] Scene& self() { return static_cast<Scene&>(*this); }
    [[nodiscard]] const Scene& self() const { return static_cast<const Scene&>(*this); }
};

}  // namespace tellin
