#pragma once
// A scene's complete dynamic state as an archive sees it: the checkpoint
// (io/checkpoint.hpp) writes and reads it, state_digest hashes it. A base of
// tellin::scene (CRTP): s.serialize(ar) saves or loads.
//
// The names below are the checkpoint's layout (its version is
// io::checkpoint_format_version): time, step, removed_outside, energy/*, next_id,
// particle_count, particles/<field>, ready, list/{first, second,
// reference_positions, history}, wall_count, walls/<w>/{point, particles,
// history, force}, bodies/<b>/{s, s_dot, axial_force, free},
// parts/<p>/{reference_origin, reference_rotation, particles, history,
// force, moment, face}.
#include <tellin/contact/history.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>

#include <fmt/core.h>

#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

namespace tellin {

template <class Scene>
class scene_state_io {
public:
    /// Save or load the complete dynamic state. Archive provides
    /// loading(), value(name, scalar&) and array(name, std::vector<T>&).
    template <class Archive>
    void serialize(Archive& ar) {
        auto& s = self();
        ar.value("time", s.time);
        ar.value("step", s.step_count);
        ar.value("removed_outside", s.removed_outside);
        ar.value("energy/dissipated_normal", s.energy.dissipated_normal);
        ar.value("energy/dissipated_tangential", s.energy.dissipated_tangential);
        ar.value("energy/tangential_stored", s.energy.tangential_stored);
        ar.value("energy/prescribed_work", s.energy.prescribed_work);
        ar.value("energy/tangential_work", s.energy.tangential_work);
        particle_id next = s.particles.next_id();
        ar.value("next_id", next);
        std::uint64_t n_local = s.particles.local_count();
        ar.value("particle_count", n_local);
        if (ar.loading()) s.particles.resize_local(n_local);
        s.particles.set_next_id(next);
        s.particles.for_each_field([&](const char* name, auto& a) { ar.array(std::string("particles/") + name, a); });
        std::uint64_t ready = s.ready_;
        ar.value("ready", ready);  // a scene saved before its first step has no lists yet
        std::vector<index_t> first = s.list_.first(), second = s.list_.second();
        std::vector<vec3> xref = s.list_.reference_positions();
        ar.array("list/first", first);
        ar.array("list/second", second);
        ar.array("list/reference_positions", xref);
        // the histories in the list's orientation (first, second), also
        // where the scene keeps them by id (sum_order::ids): a checkpoint
        // restarts in either order
        if constexpr (!is_empty_state_v<typename Scene::pair_history_type>) {
            if (ar.loading()) {
                ar.array("list/history", s.pair_history_.values);
            } else {
                auto values = s.pair_history_.values;
                s.flip_to_or_from_list_orientation(values);
                ar.array("list/history", values);
            }
        }
        std::uint64_t nw = s.walls.size();
        ar.value("wall_count", nw);
        if (ar.loading() && nw != s.walls.size())
            throw io_error(fmt::format("checkpoint has {} walls, the scene {}", nw, s.walls.size()));
        if constexpr (Scene::has_walls) {
            s.wall_set_.resize(s.walls.size());
            for (std::size_t w = 0; w < s.walls.size(); ++w) {
                const std::string p = "walls/" + std::to_string(w) + "/";
                std::vector<vec3> pt{s.walls[w].point, s.wall_set_.reference(w)};
                ar.array(p + "point", pt);
                s.walls[w].point = pt.at(0);
                s.wall_set_.reference(w) = pt.at(1);
                serialize_contacts(ar, p, s.wall_set_.contacts(w), false);
            }
        }
        std::size_t bi = 0;
        std::apply(
            [&](auto&... b) {
                (([&] {
                     const std::string p = "bodies/" + std::to_string(bi++) + "/";
                     ar.value(p + "s", b.s);
                     ar.value(p + "s_dot", b.s_dot);
                     ar.value(p + "axial_force", b.axial_force);
                     ar.value(p + "free", b.free);  // a prescribed body would be moved back to its s(t)
                 }()),
                 ...);
            },
            s.bodies);
        std::size_t pi = 0;
        s.for_each_part([&](auto&, auto& bc, auto& ref) {
            const std::string p = "parts/" + std::to_string(pi++) + "/";
            std::vector<vec3> o{ref.origin};
            std::vector<real> rot(ref.rotation.data(), ref.rotation.data() + 9);
            ar.array(p + "reference_origin", o);
            ar.array(p + "reference_rotation", rot);
            ref.origin = o.at(0);
            ref.rotation = Eigen::Map<const mat3>(rot.data());
            serialize_contacts(ar, p, bc, true);
        });
        if (ar.loading() && !ready) {
            s.ready_ = false;  // step() will initialize()
            return;
        }
        if (ar.loading()) {
            if (first.size() != second.size() || xref.size() != s.particles.size())
                throw io_error("checkpoint neighbour list does not match its particles");
            s.list_.skin = s.config.skin;
            s.list_.parallel = s.config.parallel;
            s.list_.restore(std::move(first), std::move(second), std::move(xref));
            s.orient_pairs();
            if constexpr (!is_empty_state_v<typename Scene::pair_history_type>) {
                if (s.pair_history_.values.size() != s.list_.size())
                    throw io_error("checkpoint pair history size mismatch");
                s.flip_to_or_from_list_orientation(s.pair_history_.values);
            }
            s.resize_pair_loads();  // pair forces are not kept: the next step records them if asked
            s.place_boundaries();
            s.ready_ = true;
        }
    }

private:
    [[nodiscard]] Scene& self() { return static_cast<Scene&>(*this); }

    template <class Archive, class BC>
    static void serialize_contacts(Archive& ar, const std::string& p, BC& bc, bool with_faces) {
        ar.array(p + "particles", bc.particle);
        using H = decltype(bc.history);
        if constexpr (!std::is_same_v<H, contact_history<empty>>) ar.array(p + "history", bc.history.values);
        ar.array(p + "force", bc.force);
        if (with_faces) {
            ar.array(p + "moment", bc.moment);
            ar.array(p + "face", bc.face);
        }
        if (ar.loading() && (bc.force.size() != bc.size() || (with_faces && bc.face.size() != bc.size())))
            throw io_error(fmt::format("checkpoint boundary contacts '{}' are inconsistent", p));
    }
};

}  // namespace tellin
