#pragma once
// A scene's dynamic state keyed by particle ids instead of by store and list
// positions: the particles in id order, the open contacts' histories by the
// ids of their particles (as a rebuild saves them), the walls and bodies.
// Neither the store's order nor the lists are in it, so any number of
// processes can take it up: each keeps its domain's particles and rebuilds
// its lists from the histories (resume). Split across processes, the state
// is gathered onto the first one, which alone writes it
// (io/checkpoint.hpp: write_checkpoint_by_id).
//
// A run in id order (settings::sum_order::ids) continues from it with the
// same bits as without the stop: its loads do not depend on the store's
// order or on when the lists were rebuilt (tests/unit/scene/test_sum_order.cpp).
// A base of tellin::scene (CRTP).
#include <tellin/contact/history.hpp>
#include <tellin/core/bytes.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace tellin {

template <class Scene>
struct id_keyed_state {
    real time = 0;
    std::uint64_t step = 0, removed_outside = 0;
    typename Scene::energy_budget energy{};
    typename Scene::store_type particles;   // owned particles (of every process), by id
    typename Scene::saved_histories saved;  // open contacts by the ids of their particles
    std::vector<vec3> wall_points;          // per wall
    std::vector<real> bodies;               // per body: s, s_dot, axial_force, free
    bool whole = true;                      // false on the processes that did not gather it

    /// Save or load (Archive as io/checkpoint.hpp's). The names are the
    /// checkpoint's "by_id" layout.
    template <class Archive>
    void serialize(Archive& ar) {
        std::string layout = "by_id";
        ar.text("layout", layout);
        if (ar.loading() && layout != "by_id")
            throw io_error(fmt::format("checkpoint layout '{}' is not the id-keyed one ('by_id')", layout));
        ar.value("time", time);
        ar.value("step", step);
        ar.value("removed_outside", removed_outside);
        ar.value("energy/dissipated_normal", energy.dissipated_normal);
        ar.value("energy/dissipated_tangential", energy.dissipated_tangential);
        ar.value("energy/tangential_stored", energy.tangential_stored);
        ar.value("energy/prescribed_work", energy.prescribed_work);
        ar.value("energy/tangential_work", energy.tangential_work);
        particle_id next = particles.next_id();
        ar.value("next_id", next);
        std::uint64_t n = particles.local_count();
        ar.value("particle_count", n);
        if (ar.loading()) particles.resize_local(std::size_t(n));
        particles.set_next_id(next);
        particles.for_each_field([&](const char* name, auto& a) { ar.array(std::string("particles/") + name, a); });
        if (ar.loading()) {
            for (std::size_t i = 1; i < particles.local_count(); ++i)
                if (!(particles.id[i - 1] < particles.id[i]))
                    throw io_error("id-keyed checkpoint: its particles are not in increasing id order");
        }
        serialize_set(ar, "histories/pairs/", saved.pairs, true);
        std::uint64_t nw = saved.walls.size();
        ar.value("histories/wall_count", nw);
        if (ar.loading()) saved.walls.resize(std::size_t(nw));
        for (std::size_t w = 0; w < saved.walls.size(); ++w)
            serialize_set(ar, "histories/walls/" + std::to_string(w) + "/", saved.walls[w], false);
        std::uint64_t np = saved.parts.size();
        ar.value("histories/part_count", np);
        if (ar.loading()) saved.parts.resize(std::size_t(np));
        for (std::size_t p = 0; p < saved.parts.size(); ++p)
            serialize_set(ar, "histories/parts/" + std::to_string(p) + "/", saved.parts[p], false);
        ar.array("walls/points", wall_points);
        ar.array("bodies/state", bodies);
    }

    /// One process's part of the state as bytes: its removal count, owned
    /// particles and saved histories (gathered and merged onto the first
    /// process: append_from).
    static void pack(byte_writer& w, std::uint64_t removed, typename Scene::store_type& particles,
                     typename Scene::saved_histories& saved) {
        w.put(removed);
        particles.pack_owned(w);
        for_each_set(saved, [&](auto& set) {
            if constexpr (requires { set.entries; }) w.put_vector(set.entries);
        });
    }
    void append_from(byte_reader& r) {
        removed_outside += r.get<std::uint64_t>();
        (void)particles.append(r, true);
        for_each_set(saved, [&](auto& set) {
            if constexpr (requires { set.entries; })
                set.merge(r.get_vector<typename std::remove_reference_t<decltype(set.entries)>::value_type>());
        });
    }
    /// The particles in increasing id order, and each history set's entries
    /// by (a, b) (a rebuild's are in list order within an id): one state,
    /// one layout.
    void sort_by_id() {
        for_each_set(saved, [&](auto& set) {
            if constexpr (requires { set.entries; }) {
                auto entries = std::move(set.entries);
                set = {};
                set.merge(entries);
            }
        });
        particles.sort_by_id();
    }

private:
    template <class F>
    static void for_each_set(typename Scene::saved_histories& saved, F&& f) {
        f(saved.pairs);
        for (std::size_t w = 0; w < saved.walls.size(); ++w) f(saved.walls[w]);
        for (auto& p : saved.parts) f(p);
    }

    // A saved set as arrays a, (b,) history; boundary sets key by one id (a = b).
    template <class Archive, class Set>
    static void serialize_set(Archive& ar, const std::string& p, Set& set, bool pairs) {
        if constexpr (requires { set.entries; }) {
            using entry = typename std::remove_reference_t<decltype(set.entries)>::value_type;
            std::vector<particle_id> a, b;
            std::vector<decltype(entry::h)> h;
            if (!ar.loading())
                for (const auto& e : set.entries) {
                    a.push_back(e.a);
                    if (pairs) b.push_back(e.b);
                    h.push_back(e.h);
                }
            ar.array(p + "a", a);
            if (pairs) ar.array(p + "b", b);
            ar.array(p + "history", h);
            if (ar.loading()) {
                if (h.size() != a.size() || (pairs && b.size() != a.size()))
                    throw io_error(
                        fmt::format("id-keyed checkpoint: the histories '{}' have arrays of unequal length", p));
                std::vector<entry> in(a.size());
                for (std::size_t k = 0; k < a.size(); ++k) in[k] = entry{a[k], pairs ? b[k] : a[k], h[k]};
                set = {};
                set.merge(in);
            }
        }
    }
};

template <class Scene>
class scene_id_keyed_io {
public:
    /// The state keyed by ids. Split across processes: collective; the first
    /// process's holds every process's particles and histories (whole), the
    /// others' is empty (whole = false).
    [[nodiscard]] id_keyed_state<Scene> state_by_id() {
        auto& s = self();
        s.sync_store();
        if (s.ready_ && !s.histories_pending_) s.save_histories();  // into saved_; the lists stay as they are
        id_keyed_state<Scene> st;
        if (s.distribution_) {  // every process's part, merged onto the first
            byte_writer mine;
            id_keyed_state<Scene>::pack(mine, s.removed_outside, s.particles, s.saved_);
            const auto all = s.distribution_->gather(mine.data);
            if (!s.distribution_->is_root()) {
                st.whole = false;
                return st;
            }
            st.particles.set_next_id(s.particles.next_id());
            st.saved.walls.resize(s.saved_.walls.size());
            st.saved.parts.resize(s.saved_.parts.size());
            for (const auto& part : all) {
                byte_reader r(part);
                st.append_from(r);
            }
        } else {
            st.removed_outside = s.removed_outside;
            st.particles = s.particles;
            st.particles.drop_ghosts();
            st.saved = s.saved_;
        }
        st.time = s.time;
        st.step = s.step_count;
        st.energy = s.energy;
        if constexpr (Scene::has_walls)
            for (const auto& w : s.walls) st.wall_points.push_back(w.point);
        std::apply(
            [&](const auto&... b) {
                ((st.bodies.insert(st.bodies.end(), {b.s, b.s_dot, b.axial_force, real(b.free)})), ...);
            },
            s.bodies);
        st.sort_by_id();
        return st;
    }

    /// Take up a whole state by id (every particle: split the scene after
    /// this, distribute()); then resume(), or step(), which evaluates the
    /// forces anew as after adding particles.
    void restore_by_id(id_keyed_state<Scene> st) {
        auto& s = self();
        if (!st.whole) throw error("restore_by_id: this state is one process's part, not the whole");
        s.time = st.time;
        s.step_count = st.step;
        s.removed_outside = st.removed_outside;
        s.energy = st.energy;
        s.particles = std::move(st.particles);
        s.saved_ = std::move(st.saved);
        if constexpr (Scene::has_walls) {
            if (st.wall_points.size() != s.walls.size())
                throw io_error(
                    fmt::format("the state has {} walls, the scene {}", st.wall_points.size(), s.walls.size()));
            for (std::size_t w = 0; w < s.walls.size(); ++w) s.walls[w].point = st.wall_points[w];
        }
        if (st.bodies.size() != 4 * std::tuple_size_v<decltype(s.bodies)>)
            throw io_error(fmt::format("the state has {} values of bodies, the scene's {} bodies take {}",
                                       st.bodies.size(), std::tuple_size_v<decltype(s.bodies)>,
                                       4 * std::tuple_size_v<decltype(s.bodies)>));
        std::size_t k = 0;
        std::apply(
            [&](auto&... b) {
                ((b.s = st.bodies[k], b.s_dot = st.bodies[k + 1], b.axial_force = st.bodies[k + 2],
                  b.free = st.bodies[k + 3] != 0, k += 4),
                 ...);
            },
            s.bodies);
        s.packed_.reordered();
        s.histories_pending_ = true;  // the lists are rebuilt from saved_ (resume, initialize)
        s.ready_ = false;
    }

    /// Continue a state taken up by restore_by_id (and split, if distribute()
    /// came between): the lists are built and the histories restored; the
    /// forces are the state's own, those of its last step, and none is
    /// evaluated, so the next step is the one the stopped run would have made.
    void resume() {
        auto& s = self();
        if (!s.histories_pending_) throw error("resume: no state taken up by restore_by_id to continue");
        s.place_boundaries();
        s.rebuild_from(s.saved_);
        s.histories_pending_ = false;
        s.resize_pair_loads();
        s.ready_ = true;
    }

private:
    [[nodiscard]] Scene& self() { return static_cast<Scene&>(*this); }
};

}  // namespace tellin
