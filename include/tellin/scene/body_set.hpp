#pragma once
// The scene's body set: what the scene keeps about its bodies
// (body/compound.hpp) and does with them. The bodies themselves are the
// scene's public `bodies` tuple, which users place and read; the body set
// keeps, per part, the candidate particles and their contacts
// (boundary_contacts: histories and last loads) and the pose at which the
// candidates were selected, and it
//   places every part at a time (place), advances the free coordinates with
//   the scene's integrator (kick_drift, closing_kick) and sums their axial
//   loads (sum_loads);
//   selects each part's candidates (select), says when a part moved far
//   enough to need a new selection (moved) and saves the histories of the
//   open contacts by particle id (save_histories);
//   evaluates the contacts with every part (contacts) through
//   boundary_contact (scene/boundary_contact.hpp), on the particle side the
//   scene's force evaluation gives it, and reduces them per face in a fixed
//   order (thread-count independent; in the particles' id order over all
//   processes of a split scene).
#include <tellin/body/compound.hpp>
#include <tellin/contact/boundary_contacts.hpp>
#include <tellin/contact/history.hpp>
#include <tellin/core/types.hpp>
#include <tellin/scene/boundary_contact.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <tuple>
#include <utility>
#include <vector>

namespace tellin {

template <class Friction, class... Bodies>
class body_set {
public:
    using bodies_type = std::tuple<Bodies...>;
    using history_type = typename Friction::history_type;
    using contacts_type = boundary_contacts<history_type>;
    using saved_set = typename contact_history<history_type>::saved_set;
    static constexpr std::size_t body_count = sizeof...(Bodies);

    /// Where a part was when its candidates were selected.
    struct part_reference {
        vec3 origin = vec3::Zero();
        mat3 rotation = mat3::Identity();
    };

    /// f(part, contacts, reference) for every part of every body, in order.
    template <class F>
    void for_each_part(bodies_type& bodies, F&& f) {
        for_each_part_impl(bodies, f, std::index_sequence_for<Bodies...>{});
    }
    template <class F>
    void for_each_part(const bodies_type& bodies, F&& f) const {
        const_cast<body_set*>(this)->for_each_part_impl(const_cast<bodies_type&>(bodies), f,
                                                        std::index_sequence_for<Bodies...>{});
    }
    /// Every part at its pose of time t (a prescribed body's s(t) first).
    static void place(bodies_type& bodies, real t) {
        std::apply([&](auto&... b) { (b.update_pose(t), ...); }, bodies);
    }
    /// The free coordinates' opening kick-drift (with the previous step's closing kick first when fused).
    template <class Int>
    static void kick_drift(bodies_type& bodies, real dt, bool fuse_previous_end) {
        std::apply(
            [&](auto&... b) {
                (([&] {
                     if (!b.free) return;
                     if (fuse_previous_end) Int::end(b.s_dot, b.axial_force / b.mass, dt);
                     Int::begin(b.s, b.s_dot, b.axial_force / b.mass, dt);
                 }()),
                 ...);
            },
            bodies);
    }
    /// The free coordinates' closing kick.
    template <class Int>
    static void closing_kick(bodies_type& bodies, real dt) {
        std::apply([&](auto&... b) { ((b.free ? Int::end(b.s_dot, b.axial_force / b.mass, dt) : void()), ...); },
                   bodies);
    }
    /// Each body's axial force: its parts' loads along its axis.
    static void sum_loads(bodies_type& bodies) {
        std::apply([&](auto&... b) { (sum_loads_of(b), ...); }, bodies);
    }
    /// The largest speed of any body's material point (the time-step check).
    [[nodiscard]] static real max_speed(const bodies_type& bodies, real v) {
        std::apply([&](const auto&... b) { ((v = std::max(v, b.max_speed())), ...); }, bodies);
        return v;
    }

    /// Whether some part moved more than `half_skin` (its origin plus its
    /// rotation's reach) since its candidates were selected.
    [[nodiscard]] bool moved(const bodies_type& bodies, real half_skin) const {
        bool any = false;
        for_each_part(bodies, [&](const auto& part, const auto&, const auto& ref) {
            const real d = (part.origin - ref.origin).norm() +
                           (part.rotation - ref.rotation).norm() * part.shape.bounding_radius();
            any = any || d > half_skin;
        });
        return any;
    }

    /// The open contacts' histories of every part, keyed by the particles'
    /// ids (`id`), for select() after the particles are reordered.
    template <class Workspace>
    [[nodiscard]] std::vector<saved_set> save_histories(const bodies_type& bodies, const std::vector<particle_id>& id,
                                                        Workspace& sort, std::size_t id_bound,
                                                        const parallel_policy& parallel) const {
        std::vector<saved_set> saved;
        for_each_part(bodies, [&](const auto&, auto& bc, const auto&) {
            bc.history.save_into(bc.history_keys(id), saved.emplace_back(), sort, id_bound, parallel);
        });
        return saved;
    }

    /// Each part's candidates among particles [0, n) of P: those within
    /// `margin` of its surface; their histories from `saved`, and with
    /// `by_id` in the particles' id order (so that the face sums add them
    /// in an order the store's does not set).
    template <class Store>
    void select(bodies_type& bodies, const Store& P, real margin, const std::vector<saved_set>& saved, bool by_id,
                std::vector<char>& flags, const parallel_policy& parallel) {
        std::size_t pi = 0;
        for_each_part(bodies, [&](auto& part, auto& bc, auto& ref) {
            const real reach = part.shape.bounding_radius() + margin;
            bc.select(
                P.local_count(),
                [&](std::size_t i) {
                    const vec3 d = P.x[i] - part.origin;
                    const real rr = reach + P.radius[i];
                    if (d.squaredNorm() > rr * rr) return false;
                    return part.shape.closest(part.rotation.transpose() * d).distance < P.radius[i] + margin;
                },
                flags, parallel);
            if (by_id)
                std::sort(bc.particle.begin(), bc.particle.end(),
                          [&](index_t a, index_t b) { return P.id[std::size_t(a)] < P.id[std::size_t(b)]; });
            bc.history.restore(pi < saved.size() ? saved[pi] : no_saved_, bc.size(), bc.history_keys(P.id), parallel);
            bc.resize_loads(bc.size(), true);
            ref.origin = part.origin;
            ref.rotation = part.rotation;
            ++pi;
        });
    }

    /// The contacts with every part, their loads added to the particles
    /// through `side` (scene/boundary_contact.hpp) and summed per face;
    /// with `track`, their energy terms. `split`: null on one process, else
    /// what gathers every process's contacts (allgather of bytes).
    template <class Law, class Side, class Split>
    void contacts(bodies_type& bodies, const Law& law, const Friction& friction, Side& side,
                  const std::vector<particle_id>& id, real dt, bool track, const parallel_policy& parallel,
                  Split* split) {
        for_each_part(bodies, [&](auto& part, auto& bc, auto&) {
            part_contacts(part, bc, law, friction, side, dt, track, parallel);
            for (auto& fl : part.faces) fl = {};
            if (split)
                reduce_faces_across(part, bc, id, *split);
            else
                reduce_faces(part, bc);
        });
    }

private:
    template <class Body>
    struct state_of;
    template <class... Parts>
    struct state_of<body::compound_body<Parts...>> {
        using contacts = std::array<contacts_type, sizeof...(Parts)>;
        using refs = std::array<part_reference, sizeof...(Parts)>;
    };

    template <class F, std::size_t... B>
    void for_each_part_impl(bodies_type& bodies, F& f, std::index_sequence<B...>) {
        (for_each_part_of<B>(bodies, f), ...);
    }
    template <std::size_t B, class F>
    void for_each_part_of(bodies_type& bodies, F& f) {
        auto& body = std::get<B>(bodies);
        auto& contacts = std::get<B>(contacts_);
        auto& refs = std::get<B>(refs_);
        [&]<std::size_t... P>(std::index_sequence<P...>) { (f(std::get<P>(body.parts), contacts[P], refs[P]), ...); }
        (std::make_index_sequence<std::remove_reference_t<decltype(body)>::part_count>{});
    }
    template <class Body>
    static void sum_loads_of(Body& b) {
        vec3 f = vec3::Zero();
        std::apply([&](const auto&... p) { ((f += p.total().force), ...); }, b.parts);
        b.axial_force = f.dot(b.axis);
    }

    template <class Part, class Law, class Side>
    static void part_contacts(Part& part, contacts_type& bc, const Law& law, const Friction& friction, Side& side,
                              real dt, bool track, const parallel_policy& parallel) {
        const std::size_t m = bc.size();
        const mat3 rt = part.rotation.transpose();
        if (track) bc.energy.assign(m, {0, 0, 0, 0});
#pragma omp parallel for schedule(static) if (parallel.worth_contacts(m))
        for (std::size_t k = 0; k < m; ++k) {
            const std::size_t i = std::size_t(bc.particle[k]);
            const vec3 x = side.position(i);
            const body::surface_query s = part.shape.closest(rt * (x - part.origin));
            if (s.distance >= side.radius(i)) {
                bc.force[k].setZero();
                bc.moment[k].setZero();
                bc.face[k] = -1;
                if constexpr (stores_history_v<Friction>) bc.history[k].setZero();
                continue;
            }
            const vec3 n = part.rotation * s.normal;
            const vec3 point = x - s.distance * n;
            const vec3 v_b = part.velocity_at(point);
            // the free coordinate's share of v_b exchanges energy with the body, not with the outside
            const vec3 v_prescribed = part.frame_free ? vec3(v_b - part.frame_velocity) : v_b;
            const vec3 f = boundary_contact(law, friction, side, i, n, s.distance, v_b, dt, bc.history[k], v_prescribed,
                                            track ? &bc.energy[k] : nullptr);
            bc.force[k] = f;
            bc.moment[k] = (point - part.origin).cross(-f);
            bc.face[k] = std::int8_t(s.face);
        }
    }

    // Serial, fixed-order reduction per face: thread-count independent.
    template <class Part>
    static void reduce_faces(Part& part, const contacts_type& bc) {
        for (std::size_t k = 0; k < bc.size(); ++k)
            if (bc.face[k] >= 0) {
                part.faces[bc.face[k]].force -= bc.force[k];
                part.faces[bc.face[k]].torque += bc.moment[k];
            }
    }

    // Every process's contacts with the part, on every process, summed in
    // the particles' id order: the order of one process's (sorted by id in
    // id order, select), so the same bits for any split.
    template <class Part, class Split>
    static void reduce_faces_across(Part& part, const contacts_type& bc, const std::vector<particle_id>& id,
                                    Split& split) {
        struct contact_load {
            particle_id id;
            std::int64_t face;
            real f[3], m[3];
        };
        std::vector<char> mine;
        for (std::size_t k = 0; k < bc.size(); ++k) {
            if (bc.face[k] < 0) continue;
            const contact_load c{id[std::size_t(bc.particle[k])],
                                 bc.face[k],
                                 {bc.force[k].x(), bc.force[k].y(), bc.force[k].z()},
                                 {bc.moment[k].x(), bc.moment[k].y(), bc.moment[k].z()}};
            const auto* b = reinterpret_cast<const char*>(&c);
            mine.insert(mine.end(), b, b + sizeof c);
        }
        const std::vector<char> all = split.allgather(mine);
        std::vector<contact_load> loads(all.size() / sizeof(contact_load));
        std::memcpy(loads.data(), all.data(), loads.size() * sizeof(contact_load));
        std::sort(loads.begin(), loads.end(), [](const contact_load& a, const contact_load& b) { return a.id < b.id; });
        for (const auto& c : loads) {
            part.faces[std::size_t(c.face)].force -= vec3(c.f[0], c.f[1], c.f[2]);
            part.faces[std::size_t(c.face)].torque += vec3(c.m[0], c.m[1], c.m[2]);
        }
    }

    std::tuple<typename state_of<Bodies>::contacts...> contacts_;
    std::tuple<typename state_of<Bodies>::refs...> refs_;
    inline static const saved_set no_saved_{};
};

}  // namespace tellin
