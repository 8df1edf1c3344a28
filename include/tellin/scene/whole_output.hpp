#pragma once
// The whole system of a scene split across processes, for what writes or
// analyses it (snapshots, contact probes, take_contacts): on the first
// process, a copy of the scene that holds every process's owned particles in
// id order and the contacts of the last step with their forces, as one
// process would see them. It is for reading, not for stepping (its lists
// hold the touching pairs only). A base of tellin::scene (CRTP).
//
// A pair across a cut is computed by both of its processes (mpi/grid_domain.hpp);
// it is taken from the one that owns its smaller-id particle, as (smaller id,
// larger id) with the force on the first.
#include <tellin/core/bytes.hpp>
#include <tellin/core/types.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <vector>

namespace tellin {

template <class Scene>
class scene_whole_output {
public:
    /// Collective when split: the whole system on the first process,
    /// std::nullopt on the others. On one process, a copy of the scene.
    [[nodiscard]] std::optional<Scene> whole_for_output() {
        auto& s = self();
        s.sync_store();
        if (!s.distribution_) return s;
        byte_writer mine;
        pack(mine);
        auto parts = s.distribution_->gather(mine.data);
        if (!s.distribution_->is_root()) return std::nullopt;
        std::optional<Scene> whole(s);
        whole->distribution_ = nullptr;
        self_of(*whole).assemble(parts);
        return whole;
    }

private:
    [[nodiscard]] Scene& self() { return static_cast<Scene&>(*this); }
    static scene_whole_output& self_of(Scene& s) { return static_cast<scene_whole_output&>(s); }

    struct pair_row {
        particle_id a, b;
        vec3 force;
    };
    struct boundary_row {
        particle_id p;
        vec3 force, moment;
        std::int8_t face;
    };

    template <class F>
    void for_each_boundary_list(F&& f) {
        auto& s = self();
        if constexpr (Scene::has_walls) s.wall_set_.for_each_contacts([&](auto& bc) { f(bc, false); });
        s.for_each_part([&](auto&, auto& bc, auto&) { f(bc, true); });
    }

    // Owned particles (every field), the touching pairs whose first particle
    // is owned, each boundary's candidates of owned particles.
    void pack(byte_writer& w) {
        auto& s = self();
        auto& P = s.particles;
        const std::size_t n = P.local_count();
        P.pack_owned(w);
        std::vector<pair_row> pairs;
        s.for_each_touching_pair([&](std::size_t i, std::size_t j, std::size_t k, const vec3&, real) {
            // as (smaller id, larger id) with the force on the first: the list's
            // own order of the two is not the ids' (pair_force_[k] is on i)
            const vec3 f = s.pair_forces_recorded_ ? s.pair_force_[k] : vec3::Zero();
            if (P.id[i] < P.id[j]) {
                if (i < n) pairs.push_back({P.id[i], P.id[j], f});
            } else if (j < n) {
                pairs.push_back({P.id[j], P.id[i], vec3(-f)});
            }
        });
        w.put(std::uint8_t(s.pair_forces_recorded_));
        w.put_vector(pairs);
        for_each_boundary_list([&](auto& bc, bool faces) {
            std::vector<boundary_row> rows;
            for (std::size_t k = 0; k < bc.size(); ++k)
                rows.push_back({P.id[bc.particle[k]], bc.force[k], faces ? bc.moment[k] : vec3::Zero(),
                                faces ? bc.face[k] : std::int8_t(-1)});
            w.put_vector(rows);
        });
    }

    // This copy of the first process's scene takes every process's part.
    void assemble(const std::vector<std::vector<char>>& parts) {
        auto& s = self();
        auto& P = s.particles;
        P.resize_local(0);
        std::vector<pair_row> pairs;
        std::vector<std::vector<boundary_row>> boundaries;
        bool recorded = true;
        for (const auto& part : parts) {
            byte_reader r(part);
            (void)P.append(r, true);
            recorded = recorded && r.get<std::uint8_t>() != 0;
            auto more = r.get_vector<pair_row>();
            pairs.insert(pairs.end(), more.begin(), more.end());
            std::size_t b = 0;
            for_each_boundary_list([&](auto&, bool) {
                if (boundaries.size() <= b) boundaries.emplace_back();
                auto rows = r.get_vector<boundary_row>();
                boundaries[b].insert(boundaries[b].end(), rows.begin(), rows.end());
                ++b;
            });
        }
        P.sort_by_id();
        std::vector<index_t> row_of(std::size_t(P.next_id()) + 1, index_t(-1));
        for (std::size_t i = 0; i < P.local_count(); ++i) row_of[std::size_t(P.id[i])] = index_t(i);
        std::sort(pairs.begin(), pairs.end(),
                  [](const pair_row& x, const pair_row& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
        // (once each; kept as a guard: copies would carry the same bits)
        pairs.erase(std::unique(pairs.begin(), pairs.end(),
                                [](const pair_row& x, const pair_row& y) { return x.a == y.a && x.b == y.b; }),
                    pairs.end());
        std::vector<index_t> first, second;
        s.pair_force_.clear();
        for (const auto& p : pairs) {
            first.push_back(row_of[std::size_t(p.a)]);
            second.push_back(row_of[std::size_t(p.b)]);
            s.pair_force_.push_back(p.force);
        }
        std::vector<vec3> xref(P.x.begin(), P.x.begin() + std::ptrdiff_t(P.local_count()));
        s.list_.restore(std::move(first), std::move(second), std::move(xref));
        s.pair_forces_recorded_ = recorded;
        std::size_t b = 0;
        for_each_boundary_list([&](auto& bc, bool faces) {
            auto& rows = boundaries[b++];
            std::sort(rows.begin(), rows.end(), [](const boundary_row& x, const boundary_row& y) { return x.p < y.p; });
            bc.particle.clear();
            for (const auto& row : rows) bc.particle.push_back(row_of[std::size_t(row.p)]);
            bc.history.resize(rows.size());
            bc.resize_loads(rows.size(), faces);
            for (std::size_t k = 0; k < rows.size(); ++k) {
                bc.force[k] = rows[k].force;
                if (faces) {
                    bc.moment[k] = rows[k].moment;
                    bc.face[k] = rows[k].face;
                }
            }
        });
    }
};

}  // namespace tellin
