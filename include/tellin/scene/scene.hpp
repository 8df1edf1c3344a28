#pragma once
// The scene: one compile-time composition of a contact law, a friction
// policy per interaction class (particle-particle, particle-wall,
// particle-body), an integrator, a body-force field, a container and a list
// of body types.
//
//   using my_scene = tellin::scene<
//       tellin::contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>,
//       integrate::velocity_verlet, field::gravity, boundary::box<>, my_swimmer>;
//
// What a scene does not use is not stored or computed: with frictionless
// classes the pair/wall/body histories are empty types, when no class has
// friction the particle store has no angular velocity or torque arrays and
// the step has no rotation update, and a scene whose container is
// boundary::none has no wall storage and no wall code in its step
// (static_asserts in tests/unit/scene).
//
// One step (velocity Verlet shown; other integrators fill the same hooks):
//   begin:  v += a dt/2, x += v dt (particles and free body coordinates)
//   t += dt, place walls and body parts, rebuild lists if needed
//   forces: pair pass over tiles of particles (kernel per block of list
//           entries, loads summed in a fixed order -> bit-identical for any
//           thread count), walls, bodies, field
//   end:    v += a dt/2
// Within run(n) one step's end and the next one's begin are one pass; in
// scenes without bodies the pair pass does it tile by tile (close_tile),
// with the same arithmetic.
//
// Where the parts are:
//   scene/model.hpp           contact_model and its checks, rebind_friction/_integrator
//   contact/response.hpp      the one contact response (law + friction + torque arms)
//   contact/pair_kernel.hpp   a block of list entries through it (vectorised)
//   boundary/container.hpp    the container policies (none, planes, box)
//   boundary/wall_kernel.hpp  a block of a wall's candidates through it
//   integrate/kick_drift.hpp  the opening kick-drift pass
//   scene/packed_rows.hpp     the kernels' packed copy of x, r, v, m, w
//   scene/packed_state.hpp    where x, v, w live during a run (rows or store)
//   scene/tiles.hpp           the pair pass's tiles and crossing loads
//   scene/pair_pass.hpp       the tiled pair pass (tiles on threads, blocks, loads)
//   scene/id_order_pass.hpp   the pair pass in id order (settings::pair_sum_order)
//   scene/distribution.hpp    what a scene split across processes asks (mpi/grid_domain.hpp)
//   scene/wall_set.hpp        the walls' contacts, references and their kernel pass
//   scene/body_set.hpp        the body parts' contacts, references and free coordinates
//   scene/boundary_contact.hpp one contact with a boundary surface (body parts)
//   scene/particle_rows.hpp   the kernels' packed rows and the rule of which copy is current
//   scene/energy_tracker.hpp  what the energy budget needs beyond the state
//   scene/integration.hpp     integrate_begin/_end, sync_store, the energy sums
//   scene/rebuild.hpp         when and how lists and candidates are rebuilt
//   scene/energy.hpp          the energy budget
//   scene/observe.hpp         energies and contact visitors (s.kinetic_energy(), ...)
//   io/scene_state.hpp        the state as a checkpoint archive sees it (s.serialize(ar))
//   scene/id_keyed_state.hpp  the state by particle id, for any process count (state_by_id, resume)
//   scene/whole_output.hpp    a split scene's whole system on the first process, for writers
// This file keeps the composition, settings, state, the declarations of
// every member and the step's outline (initialize, step, run, advance,
// compute_forces); the three scene/*_pass, integration headers define the
// longer members out of the class (included at the end of this file).
#include <tellin/body/compound.hpp>
#include <tellin/boundary/container.hpp>
#include <tellin/boundary/plane.hpp>
#include <tellin/boundary/wall_kernel.hpp>
#include <tellin/contact/boundary_contacts.hpp>
#include <tellin/contact/concepts.hpp>
#include <tellin/contact/history.hpp>
#include <tellin/contact/pair_kernel.hpp>
#include <tellin/contact/response.hpp>
#include <tellin/contact/time_step.hpp>
#include <tellin/core/exact_sum.hpp>
#include <tellin/core/packed.hpp>
#include <tellin/core/parallel.hpp>
#include <tellin/friction/frictionless.hpp>
#include <tellin/integrate/kick_drift.hpp>
#include <tellin/integrate/velocity_verlet.hpp>
#include <tellin/integrate/velocity_verlet_predictor.hpp>
#include <tellin/io/scene_state.hpp>
#include <tellin/neighbor/morton.hpp>
#include <tellin/neighbor/verlet_list.hpp>
#include <tellin/particles/store.hpp>
#include <tellin/scene/body_set.hpp>
#include <tellin/scene/boundary_contact.hpp>
#include <tellin/scene/distribution.hpp>
#include <tellin/scene/energy.hpp>
#include <tellin/scene/energy_tracker.hpp>
#include <tellin/scene/fields.hpp>
#include <tellin/scene/id_keyed_state.hpp>
#include <tellin/scene/model.hpp>
#include <tellin/scene/observe.hpp>
#include <tellin/scene/packed_rows.hpp>
#include <tellin/scene/particle_rows.hpp>
#include <tellin/scene/rebuild.hpp>
#include <tellin/scene/tiles.hpp>
#include <tellin/scene/wall_set.hpp>
#include <tellin/scene/whole_output.hpp>

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace tellin {

namespace mpi {
template <class Scene>
class grid_domain;  // tellin/mpi/grid_domain.hpp
}

/// The order of a particle's pair loads (scene::settings::pair_sum_order).
enum class sum_order { tiles, ids };
/// "tiles" or "ids" (a command line's or a configuration file's spelling).
inline sum_order parse_sum_order(const std::string& text) {
    if (text == "tiles") return sum_order::tiles;
    if (text == "ids") return sum_order::ids;
    fail("sum order '{}' is neither 'tiles' (the fastest) nor 'ids' (independent of the particles' order)", text);
}
inline const char* to_string(sum_order o) { return o == sum_order::ids ? "ids" : "tiles"; }

/// Wall-clock time spent per phase of the step (seconds, accumulated).
struct step_timers {
    double integrate = 0, neighbor = 0, pairs = 0, boundaries = 0;  // boundaries: walls and bodies
    double bodies = 0;  // the bodies' share of `boundaries` (contacts with body parts, body loads)
    [[nodiscard]] double total() const { return integrate + neighbor + pairs + boundaries; }
};

template <class Model, class Int = integrate::velocity_verlet, class Field = field::gravity,
          class Container = boundary::planes, class... Bodies>
class scene : public scene_observers<scene<Model, Int, Field, Container, Bodies...>>,
              public scene_state_io<scene<Model, Int, Field, Container, Bodies...>>,
              public scene_rebuild<scene<Model, Int, Field, Container, Bodies...>>,
              public scene_id_keyed_io<scene<Model, Int, Field, Container, Bodies...>>,
              public scene_whole_output<scene<Model, Int, Field, Container, Bodies...>> {
    static_assert(is_contact_model<Model>::value,
                  "tellin::scene: the first argument must be a tellin::contact_model<Law, Friction...> (a contact "
                  "law alone is not a model)");
    static_assert(integrate::Integrator<Int>,
                  "tellin::scene: the second argument is not an Integrator (it needs ::name, ::order, "
                  "::force_velocity_lag, ::predicts_velocity and begin/end for positions, spins and a body "
                  "coordinate; integrate/concepts.hpp)");
    static_assert(field::BodyField<Field>,
                  "tellin::scene: the third argument is not a body-force field (it needs ::active and "
                  "acceleration() -> vec3; scene/fields.hpp)");
    static_assert(boundary::Container<Container>,
                  "tellin::scene: the fourth argument is the container (boundary::none, boundary::planes or "
                  "boundary::box<>; boundary/container.hpp); the body types follow it");
    static_assert((body::is_compound_body<Bodies>::value && ...),
                  "tellin::scene: every body type must be a tellin::body::compound_body<Parts...>");

    friend class scene_state_io<scene>;
    friend class scene_rebuild<scene>;
    friend class scene_id_keyed_io<scene>;
    friend class scene_whole_output<scene>;
    friend struct id_keyed_state<scene>;
    friend class mpi::grid_domain<scene>;
    using rebuilder = scene_rebuild<scene>;
    using rebuilder::needs_rebuild, rebuilder::parts_moved, rebuilder::rebuild, rebuilder::rebuild_from,
        rebuilder::reselect_parts, rebuilder::save_histories;

public:
    using model_type = Model;
    using law_type = typename Model::law;
    using pp_friction = typename Model::particle_particle;
    using pw_friction = typename Model::particle_wall;
    using pb_friction = typename Model::particle_body;
    using integrator_type = Int;
    using field_type = Field;
    using container_type = Container;
    static constexpr bool has_walls = Container::has_walls;
    static constexpr bool has_rotation = pp_friction::has_friction || (has_walls && pw_friction::has_friction) ||
                                         (sizeof...(Bodies) > 0 && pb_friction::has_friction);
    using store_type = particle_store<has_rotation>;
    using pair_history_type = typename pp_friction::history_type;
    using walls_type = typename Container::template walls<pw_friction>;
    using wall_set_type = wall_set<Container, pw_friction>;  // scene/wall_set.hpp
    using wall_history_type = typename wall_set_type::history_type;
    using wall_contact_list = typename wall_set_type::contact_list;
    using body_set_type = body_set<pb_friction, Bodies...>;  // scene/body_set.hpp
    using body_history_type = typename body_set_type::history_type;
    static constexpr std::size_t body_count = sizeof...(Bodies);

    struct settings {
        real dt = 1e-5;                                      // s
        real skin = 0.1e-3;                                  // m, Verlet skin
        aabb domain{vec3::Constant(-1), vec3::Constant(1)};  // particles leaving it are removed and counted
        // what a particle leaving the domain does: removed and counted in
        // removed_outside, with a warning on stderr (warn), silently (count),
        // or the step throws naming it (fail)
        enum class outside_policy { warn, count, fail } on_leaving_domain = outside_policy::warn;
        bool sort_on_rebuild = true;  // spatial (Morton-order) sort at each rebuild
        real safe_fraction = 0.1;     // of the collision time, see contact/time_step.hpp
        bool allow_unsafe_dt = false;
        real characteristic_speed = 0;  // m/s, impact/boundary speed for the time-step check
        bool track_energy = false;      // accumulate the energy budget (a diagnostic: about 3x slower on a dense bed)
        // keep each pair's force of the step, for for_each_pair_contact and
        // snapshots (~5 % slower: 24 bytes per list entry written each step)
        bool record_pair_forces = false;
        // The order in which a particle's pair loads are added (scene/id_order_pass.hpp):
        //   tiles: the pair pass's own (list order within tiles, then the crossing
        //          entries): the fastest, but it follows the store's order, so a
        //          permuted store or another rebuild history gives other bits;
        //   ids:   every pair computed with its smaller id first and each particle's
        //          loads added in its partners' id order: the bits depend on the
        //          particles alone, not on their order, the list or the skin, which a
        //          run split across processes needs (one process per domain).
        using sum_order = tellin::sum_order;
        sum_order pair_sum_order = sum_order::tiles;
        parallel_policy parallel{};  // which loops are threaded (core/types.hpp); results do not depend on it
    };

    using energy_budget = tellin::energy_budget;  // scene/energy.hpp
    energy_budget energy{};

    law_type law{};
    pp_friction friction_pp{};
    pw_friction friction_pw{};
    pb_friction friction_pb{};
    Field field{};
    settings config{};
    store_type particles;
    [[no_unique_address]] walls_type walls;  // the container's planes (boundary/container.hpp)
    std::tuple<Bodies...> bodies;

    real time = 0;
    std::uint64_t step_count = 0;
    std::uint64_t removed_outside = 0;
    step_timers timers;

    /// Check the time step, build the lists and evaluate the first forces.
    /// Called by step() if needed; call it again after adding particles.
    void initialize() {
        if (!((config.domain.hi.array() > config.domain.lo.array()).all()))
            fail("config.domain: lo = ({}, {}, {}) m must be below hi = ({}, {}, {}) m in every direction",
                 config.domain.lo.x(), config.domain.lo.y(), config.domain.lo.z(), config.domain.hi.x(),
                 config.domain.hi.y(), config.domain.hi.z());
        if (distribution_ && config.pair_sum_order != sum_order::ids)
            fail(
                "a scene split across processes adds its pair loads in id order: config.pair_sum_order must be "
                "sum_order::ids, not tiles");
        enforce(time_step(), config.allow_unsafe_dt);
        if constexpr (has_walls) boundary::check_placed(walls);
        place_boundaries();
        if (histories_pending_)
            rebuild_from(saved_);  // restore_by_id, distribute: the histories by id
        else
            rebuild();
        histories_pending_ = false;
        compute_forces(0);
        ready_ = true;
    }

    [[nodiscard]] time_step_report time_step() const {
        real r_min = 1e300, m_min = 1e300;
        for (std::size_t i = 0; i < particles.local_count(); ++i) {
            r_min = std::min(r_min, particles.radius[i]);
            m_min = std::min(m_min, particles.mass[i]);
        }
        real speed = characteristic_speed();
        if (distribution_) {  // over every process's particles: the same verdict on all
            r_min = distribution_->min(r_min);
            m_min = distribution_->min(m_min);
            speed = distribution_->max(speed);
        }
        if (r_min == 1e300) r_min = m_min = 1;  // no particles
        return assess_time_step(law, config.dt, r_min, m_min, speed, config.safe_fraction);
    }

    /// Split this scene across processes (scene/distribution.hpp): `d` owns
    /// the decomposition and outlives the scene's steps. The pair loads are
    /// then added in id order, the one order a split keeps.
    /// Call it before the domain removes the particles of other domains: the
    /// open contacts' histories are kept by id for the lists of the split.
    void distribute(distribution<scene>& d) {
        if (ready_ && !histories_pending_) {
            sync_store();
            save_histories();
            histories_pending_ = true;
        }
        distribution_ = &d;
        config.pair_sum_order = sum_order::ids;
        ready_ = false;
    }

    /// Largest of the configured speed, particle speeds, wall and body speeds.
    [[nodiscard]] real characteristic_speed() const {
        real v = config.characteristic_speed;
        for (std::size_t i = 0; i < particles.local_count(); ++i) v = std::max(v, particles.v[i].norm());
        if constexpr (has_walls)
            for (const auto& w : walls) v = std::max(v, w.velocity.norm());
        return body_set_type::max_speed(bodies, v);
    }

    void step() {
        if (!ready_) initialize();
        advance(false);
        finish_step();
    }

    /// `steps` steps. Between two steps of one run the closing half kick of
    /// one and the opening kick-drift of the next share one pass over the
    /// particles (the same arithmetic as step() after step(): bit-identical),
    /// and that pass also checks the Verlet skin.
    void run(std::uint64_t steps) {
        if (steps == 0) return;
        if (!ready_) initialize();
        for (std::uint64_t s = 0; s < steps; ++s) advance(s > 0, s + 1 < steps);
        finish_step();
    }

    /// Remove owned particles for which pred(index) holds; lists are rebuilt
    /// with the histories of the remaining contacts kept. Returns the count.
    template <class Pred>
    std::size_t remove_particles_if(Pred&& pred) {
        bool any = false;
        for (std::size_t i = 0; i < particles.local_count() && !any; ++i) any = pred(i);
        if (!any) return 0;
        const auto& saved = save_histories();  // by id, before the indices change
        const std::size_t n = particles.remove_if(pred);
        if (ready_) rebuild_from(saved);
        return n;
    }

    /// Mark the particle set as changed (after adding particles directly).
    void particles_changed() { ready_ = false; }

    [[nodiscard]] const neighbor::verlet_list& neighbor_list() const { return list_; }
    /// Whether list entry k's particles touch.
    [[nodiscard]] bool touching(std::size_t k) const {
        const auto i = list_.first()[k], j = list_.second()[k];
        const real rs = particles.radius[i] + particles.radius[j];
        return (particles.x[i] - particles.x[j]).squaredNorm() < rs * rs;
    }
    /// Whether list entry k counts on this process: a pair across processes
    /// is in both of their lists and counts on the one that owns its particle
    /// of smaller id.
    [[nodiscard]] bool counts_pair(std::size_t k) const {
        if (particles.ghost_count() == 0) return true;
        const auto i = std::size_t(list_.first()[k]), j = std::size_t(list_.second()[k]);
        return (particles.id[i] < particles.id[j] ? i : j) < particles.local_count();
    }
    /// Each list entry's force of the last step (on its first particle), or
    /// null when that step did not keep them (config.record_pair_forces).
    [[nodiscard]] const std::vector<vec3>* recorded_pair_forces() const {
        return pair_forces_recorded_ ? &pair_force_ : nullptr;
    }
    /// f(part, contacts, reference) for every part of every body, in order
    /// (the non-const form for the state's readers: checkpoints, the split).
    template <class F>
    void for_each_part(F&& f) const {
        body_set_.for_each_part(bodies, f);
    }
    template <class F>
    void for_each_part(F&& f) {
        body_set_.for_each_part(bodies, f);
    }
    /// In id order the energy budget and the energies (scene/observe.hpp)
    /// are exact sums (core/exact_sum.hpp) over all processes: the same bits
    /// for any split and store order, as the state.
    [[nodiscard]] bool exact_sums() const { return in_id_order(); }
    /// Whether the pair loads are summed in id order (config.pair_sum_order).
    [[nodiscard]] bool in_id_order() const { return config.pair_sum_order == sum_order::ids; }
    /// N sums of the terms that add(sums) adds to sums[0], ..., sums[N - 1]:
    /// in the order they are added, or, with exact_sums(), exactly and over
    /// all processes. The energy budget and the energies are summed here.
    template <std::size_t N, class Add>
    [[nodiscard]] std::array<real, N> summed(Add&& add) const {
        std::array<real, N> out{};
        if (!exact_sums()) {
            add(out);
            return out;
        }
        std::array<exact_sum, N> e{};
        add(e);
        if (distribution_) distribution_->sum(e);
        for (std::size_t k = 0; k < N; ++k) out[k] = real(e[k].value());
        return out;
    }
    /// List entries whose second particle lies in a later tile of the pair
    /// pass (their loads go through memory; see pair_pass_blocks).
    [[nodiscard]] std::size_t cross_tile_entries() const { return crossing_.size(); }
    [[nodiscard]] const contact_history<pair_history_type>& pair_history() const { return pair_history_; }
    [[nodiscard]] const wall_contact_list& wall_contacts() const { return wall_set_.contacts(); }
    /// The friction of wall w: a box face's own if it has one, else friction_pw.
    [[nodiscard]] const pw_friction& wall_friction(std::size_t w) const {
        return boundary::friction_of(walls, w, friction_pw);
    }

    /// Bytes held per owned particle (store, lists, histories, per-pair loads,
    /// the kernel's packed copy and the per-thread tile accumulators).
    [[nodiscard]] double bytes_per_particle() const {
        const double n = std::max<std::size_t>(1, particles.local_count());
        std::size_t b = particles.size() * store_type::bytes_per_particle() + list_.bytes() + pair_history_.bytes() +
                        pair_force_.size() * sizeof(vec3) + crossing_.bytes() + packed_.bytes();
        for (const auto& sc : scratch_) b += sc.acc.size() * sizeof(particle_load) + sizeof(tile_scratch);
        // the rebuild's buffers, kept so that a rebuild does not allocate
        b += particles.spare_bytes() + saved_.pairs.bytes() + morton_.keyed.capacity() * sizeof(morton_.keyed[0]) +
             morton_.perm.capacity() * sizeof(std::size_t) + history_sort_.bytes() + flags_.capacity();
        for (const auto& w : saved_.walls) b += w.bytes();
        b += wall_set_.bytes();
        return b / n;
    }

private:
    void place_boundaries() { body_set_type::place(bodies, time); }

    // Opening kick-drift of a step (with the previous step's closing kick
    // first when fused), then the one step of time, boundaries and forces.
    void advance(bool fuse_previous_end, bool next_fused = false) {
        const real dt = config.dt;
        double t0 = omp_get_wtime();
        const bool moved = integrate_begin(dt, fuse_previous_end);
        time += dt;
        ++step_count;
        if constexpr (has_walls)
            for (auto& w : walls) w.advance(dt);
        place_boundaries();
        double t1 = omp_get_wtime();
        timers.integrate += t1 - t0;
        bool rebuild_now = moved || needs_rebuild();
        if (distribution_) rebuild_now = distribution_->any(rebuild_now);  // every process or none
        if (rebuild_now) {
            sync_store();
            rebuild();
        } else {
            if (distribution_) distribution_->refresh_ghosts(*this);
            if (parts_moved()) {
                sync_store();
                reselect_parts();
            }
        }
        timers.neighbor += omp_get_wtime() - t1;
        compute_forces(dt, next_fused);
    }
    void finish_step() {
        const double t0 = omp_get_wtime();
        sync_store();
        integrate_end(config.dt);
        packed_.closing_kick_done();
        timers.integrate += omp_get_wtime() - t0;
    }

    // Pairs exert torques only when their friction does (frictional walls
    // or bodies alone rotate particles through the boundary contacts).
    static constexpr bool pair_torques = pp_friction::has_friction;
    using rows = packed_rows<pair_torques>;
    using kick_drift = integrate::kick_drift<Int, has_rotation, rows>;
    [[nodiscard]] kick_drift make_kick_drift(real dt) {
        auto& P = particles;
        kick_drift k{P.x.data()->data(),
                     P.v.data()->data(),
                     P.f.data()->data(),
                     P.inv_mass.data(),
                     list_.reference_positions().data()->data(),
                     P.radius.data(),
                     P.mass.data(),
                     nullptr,
                     nullptr,
                     nullptr,
                     packed_.data(),
                     dt,
                     real(0.25) * config.skin * config.skin};
        if constexpr (has_rotation) {
            k.w = P.rot.w.data()->data();
            k.tq = P.rot.t.data()->data();
            k.inv_i = P.rot.inv_inertia.data();
        }
        return k;
    }

    // Returns whether some owned particle moved more than skin/2 since the
    // list was built (or is not finite), checked in the same pass.
    bool integrate_begin(real dt, bool fuse_previous_end);

    // Whether the packed rows can stand for the store's x, v and w between
    // the steps of a run: they hold w only with pair torques (rows_hold_state),
    // and the energy budget reads the store's velocities.
    [[nodiscard]] bool packed_can_hold_state() const { return rows_hold_state && !config.track_energy; }

    // The one rule of authority (scene/particle_rows.hpp): within a run the
    // store's x, v and w may lag behind the packed rows; whatever reads the
    // store in a step calls this first, walls and body parts read the rows
    // (contact_position, contact_velocity, contact_spin), and every step()
    // and run() ends with it, so that outside them the store is current.
    void sync_store();

    void integrate_end(real dt);

    struct saved_histories {
        typename contact_history<pair_history_type>::saved_set pairs;
        typename wall_set_type::saved_list walls;
        std::vector<typename body_set_type::saved_set> parts;
    };

    // Per-pair forces are kept only when asked (config.record_pair_forces);
    // the crossing entries' loads have their own slots (crossing_loads).
    void resize_pair_loads() {
        pair_force_.clear();
        pair_forces_recorded_ = false;
        crossing_.build(list_, particles.local_count(), tile_size(particles.local_count()));
    }

    // With next_fused (a step of the same run follows), the pair pass also
    // does the next step's opening kick-drift where it can
    // (can_integrate_in_pair_pass).
    void compute_forces(real dt, bool next_fused = false) {
        double t0 = omp_get_wtime();
        packed_.pair_pass_starts(next_fused && can_integrate_in_pair_pass());
        if (packed_.integrating_ahead()) kick_drift_ = make_kick_drift(dt);
        prepare_force_velocities(dt);
        if (config.track_energy) energy_tracker_.begin_evaluation(particles);
        if constexpr (has_walls)
            if (config.track_energy) wall_set_.reset_energy_terms();
        // per-pair loads and their per-particle sums, and each tile's wall contacts
        const double in_walls = pair_pass(dt);
        double t1 = omp_get_wtime();
        timers.pairs += t1 - t0 - in_walls - ahead_seconds_;
        timers.boundaries += in_walls;
        timers.integrate += ahead_seconds_;
        packed_.pair_pass_done();
        const double t2 = omp_get_wtime();
        if constexpr (body_count > 0) {
            contact_side side{this};
            body_set_.contacts(bodies, law, friction_pb, side, particles.id, dt, config.track_energy, config.parallel,
                               distribution_);
            body_set_type::sum_loads(bodies);
        }
        timers.bodies += omp_get_wtime() - t2;
        if (config.track_energy) accumulate_energy();
        timers.boundaries += omp_get_wtime() - t1;
    }

    // Velocity and spin of particle i at the time of the force evaluation,
    // for the energy budget only (scene/energy_tracker.hpp: why they are not
    // the velocities the contact laws see).
    [[nodiscard]] vec3 energy_velocity(std::size_t i) const {
        return energy_tracker_.velocity(particles, force_v_, i, config.dt);
    }
    [[nodiscard]] vec3 energy_spin(std::size_t i) const {
        return energy_tracker_.spin(particles, force_w_, i, config.dt);
    }

    // The velocities the contact laws see: the stored ones, or for an
    // integrator that predicts them, v + a dt/2 with the previous a.
    void prepare_force_velocities(real dt);

    // The sums of the per-contact terms of this evaluation: serial in a fixed
    // order, or exact and over all processes (exact_sums()).
    void accumulate_energy();
    // Whether an evaluation reads the ghosts' last forces and torques too: a
    // predicting integrator's velocities (prepare_force_velocities) and the
    // energy budget's (energy_velocity) do; the split refreshes them then.
    [[nodiscard]] bool ghosts_need_forces() const { return integrate::predicts_velocity_v<Int> || config.track_energy; }

    // The pair pass runs over the list in blocks of pair_block entries, each
    // block through one branch-free kernel (pair_block_kernel) that the
    // compiler vectorises: non-touching entries are computed with a safe
    // overlap of zero and masked out. The last, partial block goes through
    // the same kernel on a padded copy, so every entry is computed by the
    // same instructions whatever the thread count (bit-identical results).
    static constexpr std::size_t pair_block = 64;

    // The kernel's loads per lane: rows {fx fy fz} and, with torques,
    // {tix tiy tiz tjx tjy tjz} (the torques on the first and the second particle).
    static constexpr std::size_t load_width = pair_torques ? 8 : 4;  // load_row<load_width>: one register
    using pair_layout = pair_block_layout<pair_torques, pair_block>;
    using block_load_rows = typename pair_layout::load_rows;
    using particle_load = load_row<load_width>;

    using pair_outputs = pair_block_outputs<pair_torques, pair_block, pair_history_type>;

    // Returns the seconds spent on wall contacts (a thread average).
    double pair_pass(real dt);

    // Position, radius, velocity, mass (and spin) of every particle, owned
    // and ghost, as the kernel reads them (core/packed.hpp): one pass before
    // the pair pass, with the velocities the contact laws see.
    static constexpr std::size_t kernel_groups = rows::groups;
    using staged = staged_block<kernel_groups, pair_block>;

    // Written by integrate_begin when it can (rows_current), else here.
    void pack_kernel_particles();
    // The rows hold every per-particle value a step reads from x, v and w
    // (no spin is needed without rotation).
    static constexpr bool rows_hold_state = pair_torques || !has_rotation;

    // The pair pass works on tiles (scene/tiles.hpp: why, and their size).
    static std::size_t tile_size(std::size_t n) { return pair_pass_tile_size(n); }
    static constexpr std::size_t accumulation_stride = 8;
    // The owned particles [first, second) of tile t.
    [[nodiscard]] std::pair<std::size_t, std::size_t> tile_bounds(std::size_t t) const {
        const std::size_t n = particles.local_count(), size = tile_size(n);
        return {t * size, std::min(n, (t + 1) * size)};
    }

    // A pass over particles [0, n) in the pair pass's tiles, each thread
    // starting with its share of them: its particles stay in its caches from
    // pass to pass (the integration, the packing, sync_store).
    template <class Body>
    void for_tiles(std::size_t n, Body&& body) {
        parallel::for_chunks(particle_queue_, n, tile_size(particles.local_count()), config.parallel.worth(n),
                             tile_shares_, std::forward<Body>(body));
    }
    // for_tiles as a callable, for the parts' loops over particles
    [[nodiscard]] auto tile_loop() {
        return [this](std::size_t n, auto&& body) { for_tiles(n, std::forward<decltype(body)>(body)); };
    }

    // A block of wall candidates (boundary/wall_kernel.hpp).
    using wall_lanes = typename wall_set_type::template lanes_type<kernel_groups>;

    struct alignas(128) tile_scratch {       // one per thread; aligned: no false sharing between threads
        std::vector<particle_load> acc;      // max_tile_particles + 1: the last is the sink for other tiles
        alignas(64) block_load_rows rows{};  // one block's loads per lane, as the kernel writes them
        // the same per entry, as added to its first and its second particle (core/packed.hpp)
        std::array<particle_load, pair_block> on_i{}, on_j{};
        staged stage_i, stage_j;   // the block's particle data per lane (core/packed.hpp)
        wall_lanes walls;          // the same for a block of wall candidates (wall_set::tile_contacts)
        double wall_seconds = 0;   // this pass's time in tile_walls
        double ahead_seconds = 0;  // ... and in integrating ahead (close_tile)
        bool moved = false;        // some particle it integrated ahead moved more than skin/2
    };

    template <bool Track, bool Record>
    double pair_pass_blocks(real dt);

    static constexpr double tile_cost_smoothing = 0.25;  // weight of the latest time in a tile's cost

    template <bool Track, bool Record>
    void pair_tile(std::size_t tile, tile_scratch& scratch, real dt);
    // Particle p's summed pair loads with the field's force, into its force
    // and torque (both pair passes).
    TELLIN_INLINE void store_particle_load(std::size_t p, const particle_load& acc);
    // tile_walls, its time added to scratch.wall_seconds.
    void timed_tile_walls(std::size_t p0, std::size_t p1, real dt, tile_scratch& scratch);

    // Once no tile adds to tile t any more (on one thread right after its
    // pairs and walls, on several after the barrier): the loads of the
    // crossing entries into it, which earlier tiles left, are added by the
    // thread that has its other loads, and when integrating ahead its
    // particles are integrated too. The arithmetic per particle and its
    // order are those of the separate passes.
    void close_tile(std::size_t t, tile_scratch& scratch);
    void add_crossing_loads(std::size_t t);

    // Integrating ahead: the pair pass of a step that the same run's next
    // step follows also does that step's opening kick-drift (with this
    // step's closing kick first), tile by tile, once nothing adds to a
    // tile's loads or reads its rows in this evaluation any more
    // (close_tile): on one thread right after the tile, whose loads, rows
    // and state are still in the cache; on several, after the barrier, with
    // the tile's crossing loads, in the same parallel region. It saves the
    // separate pass over all particles, which matters most out of the cache
    // (the pairings are in docs/performance/README.md). Body parts add their
    // loads after the pair pass, so scenes with bodies keep the pass. Tiles
    // are closed after the barrier rather than as soon as the tiles that
    // cross into them are done: per-tile flags left the closing to one
    // thread, which was slower.
    [[nodiscard]] bool can_integrate_in_pair_pass() const {
        return rows_hold_state && packed_.holds_state() && body_count == 0 && !by_id_;
    }
    [[nodiscard]] int pair_threads() const { return config.parallel.worth(list_.size()) ? omp_get_max_threads() : 1; }

    // The wall contacts of particles [p0, p1), done by the thread that just
    // summed their pair loads: their data are still in its cache, and no
    // other thread writes them until the crossing loads (after a barrier).
    // A wall's candidates are sorted by particle (select), so a tile's are
    // one range. A particle's load is thus: its tile's pair sum, the walls
    // in order, then the crossing entries' loads.
    [[gnu::noinline]] void tile_walls(std::size_t p0, std::size_t p1, real dt, wall_lanes& lanes) {
        contact_side side{this};
        auto friction_of = [&](std::size_t w) -> const pw_friction& { return wall_friction(w); };
        if (config.track_energy)
            wall_set_.template tile_contacts<true>(walls, law, friction_of, packed_.data(), side, energy_sampler{this},
                                                   p0, p1, dt, lanes);
        else
            wall_set_.template tile_contacts<false>(walls, law, friction_of, packed_.data(), side, energy_sampler{this},
                                                    p0, p1, dt, lanes);
    }

    // Entries [k0, k0 + pair_block) of the list; the last, partial block runs
    // the same kernel on a padded copy (lanes >= the valid count are masked).
    template <bool Track>
    bool pair_block_at(const index_t* fi, const index_t* se, std::size_t k0, std::size_t m, real dt, tile_scratch& sc);

    // The second particles of the next block, fetched while this block
    // computes: in beds larger than the cache their packed data are the
    // pair pass's only scattered reads (a particle's kernel_groups quads
    // span two cache lines).
    TELLIN_INLINE void prefetch_partners(const index_t* se) const {
        const char* base = reinterpret_cast<const char*>(packed_.data());
        for (std::size_t t = 0; t < pair_block; ++t) {
            const char* p = base + std::size_t(se[t]) * kernel_groups * sizeof(quad);
            __builtin_prefetch(p);
            __builtin_prefetch(p + kernel_groups * sizeof(quad) - 1);
        }
    }

    // The contact histories of a block history_ahead_blocks ahead, claimed
    // for writing while this block computes. In beds whose histories exceed
    // the cache their stream (read and written, 24 bytes per entry with
    // Mindlin friction) is the largest of the pair pass, and the hardware
    // prefetcher alone left the kernel waiting for it; two blocks ahead was
    // the best distance. In a bed whose histories fit in the cache the
    // prefetches only cost instructions, so they are made above
    // history_prefetch_bytes of histories (32k: 2.8 MB, 128k: 11 MB;
    // measurements in docs/performance/README.md).
    static constexpr std::size_t history_ahead_blocks = 2;
    static constexpr std::size_t history_prefetch_bytes = std::size_t(8) << 20;
    [[nodiscard]] bool prefetches_history() const {
        return list_.size() * sizeof(pair_history_type) > history_prefetch_bytes;
    }
    TELLIN_INLINE static void prefetch_history(const pair_history_type* h) {
        const char* bytes = reinterpret_cast<const char*>(h);
        for (std::size_t b = 0; b < pair_block * sizeof(pair_history_type); b += 64)
            __builtin_prefetch(bytes + b, 1, 3);
    }

    // The velocities of the energy budget, for the pair and wall kernels (Track only).
    struct energy_sampler {
        const scene* s;
        [[nodiscard]] vec3 velocity(std::size_t i) const { return s->energy_velocity(i); }
        [[nodiscard]] vec3 spin(std::size_t i) const { return s->energy_spin(i); }
    };
    template <bool Track>
    bool pair_block_kernel(const index_t* fi, const index_t* se, const staged& si, const staged& sj, std::size_t valid,
                           pair_outputs out, real dt) const {
        return tellin::pair_block_kernel<Track, pair_torques>(law, friction_pp, fi, se, si, sj, valid, out, dt,
                                                              energy_sampler{this});
    }

    // Position and velocities of particle i that the contact laws see, in a
    // force evaluation: the packed rows hold them then (pack_kernel_particles
    // or integrate_begin), and within a run the store's copy may lag.
    [[nodiscard]] TELLIN_INLINE vec3 contact_position(std::size_t i) const { return packed_.position(i); }
    [[nodiscard]] TELLIN_INLINE vec3 contact_velocity(std::size_t i) const { return packed_.velocity(i); }
    [[nodiscard]] TELLIN_INLINE vec3 contact_spin(std::size_t i) const {
        if constexpr (pair_torques)
            return packed_.spin(i);
        else
            return force_w_[i];  // the store is current then (rows_hold_state)
    }

    // The particle side of a boundary contact (scene/boundary_contact.hpp):
    // what the contact laws and the energy budget see, and the loads.
    struct contact_side {
        static constexpr bool rotation = has_rotation;
        scene* s;
        [[nodiscard]] real radius(std::size_t i) const { return s->particles.radius[i]; }
        [[nodiscard]] real mass(std::size_t i) const { return s->particles.mass[i]; }
        [[nodiscard]] vec3 position(std::size_t i) const { return s->contact_position(i); }
        [[nodiscard]] vec3 velocity(std::size_t i) const { return s->contact_velocity(i); }
        [[nodiscard]] vec3 spin(std::size_t i) const { return s->contact_spin(i); }
        [[nodiscard]] vec3 energy_velocity(std::size_t i) const { return s->energy_velocity(i); }
        [[nodiscard]] vec3 energy_spin(std::size_t i) const { return s->energy_spin(i); }
        void add_force(std::size_t i, const vec3& f) const { s->particles.f[i] += f; }
        void add_torque(std::size_t i, const vec3& t) const {
            if constexpr (has_rotation) s->particles.rot.t[i] += t;
        }
    };

    neighbor::verlet_list list_;
    contact_history<pair_history_type> pair_history_;
    std::vector<vec3> pair_force_;  // config.record_pair_forces only
    bool pair_forces_recorded_ = false;
    energy_tracker<Int, has_rotation> energy_tracker_;  // config.track_energy (scene/energy_tracker.hpp)
    std::vector<vec3> predicted_v_, predicted_w_;       // predicting integrators only
    const vec3* force_v_ = nullptr;                     // velocities the contact laws see
    const vec3* force_w_ = nullptr;                     // spins the contact laws see
    [[no_unique_address]] wall_set_type wall_set_;      // the walls' contacts and references (scene/wall_set.hpp)
    body_set_type body_set_;                            // the bodies' contacts and references (scene/body_set.hpp)
    std::vector<char> flags_;
    particle_rows<pair_torques> packed_;  // the kernels' rows and which copy is current (scene/particle_rows.hpp)
    double ahead_seconds_ = 0;            // its time in integrating (a thread average)
    kick_drift kick_drift_{};
    parallel::chunk_queue tile_queue_, cross_queue_, particle_queue_;
    // Each thread's share of the tiles (pair pass) and of the same particles
    // (integration), balanced by the tiles' smoothed times: a thread keeps
    // its particles in its own caches from pass to pass.
    std::vector<double> tile_cost_, tile_seconds_;
    std::vector<std::size_t> tile_shares_, tile_cut_;
    std::vector<tile_scratch> scratch_;            // per thread
    saved_histories saved_;                        // save_histories, reused by every rebuild
    history_sort_workspace history_sort_;          // the same for its sorts by id
    neighbor::morton_workspace morton_;            // the same for the spatial sort
    crossing_loads<pair_torques> crossing_;        // the crossing entries and their loads
    distribution<scene>* distribution_ = nullptr;  // distribute(); null on one process
    // sum_order::ids (scene/id_order_pass.hpp): whether the list's pairs and
    // histories are oriented by id, each entry's ends in that orientation,
    // each owned particle's load slots in its partners' id order, and the
    // entries' loads (the first particles' rows for [0, padded_entries()),
    // then the second particles')
    bool by_id_ = false;
    std::vector<index_t> id_first_, id_second_;
    std::vector<index_t> id_sum_row_, id_sum_slot_;
    std::vector<index_t> id_row_, id_entry_;  // the list's entries by first particle (orient_pairs)
    counting_sort_workspace id_sort_;
    std::vector<particle_load> entry_loads_;
    // pair_sum_order's members (scene/id_order_pass.hpp)
    void orient_pairs();
    template <bool Track, bool Record>
    double pair_pass_by_id(real dt);
    [[nodiscard]] std::pair<particle_id, particle_id> pair_ids(std::size_t k) const {
        const auto& id = particles.id;
        if (by_id_) return {id[std::size_t(id_first_[k])], id[std::size_t(id_second_[k])]};
        return {id[std::size_t(list_.first()[k])], id[std::size_t(list_.second()[k])]};
    }
    // The list's entries rounded up to whole blocks (the kernel writes whole blocks' rows).
    [[nodiscard]] std::size_t padded_entries() const {
        return (list_.size() + pair_block - 1) / pair_block * pair_block;
    }
    // Per-entry histories turned between the orientation they are kept in
    // and the list's (first, second), the checkpoint's form; its own inverse.
    template <class H>
    void flip_to_or_from_list_orientation(std::vector<H>& values) const {
        if (!by_id_) return;
        for (std::size_t k = 0; k < values.size(); ++k)
            if (id_first_[k] != list_.first()[k]) values[k] = -values[k];
    }
    bool ready_ = false;
    bool histories_pending_ = false;  // saved_ holds histories by id that the next rebuild restores
};

}  // namespace tellin

// The step's parts that are defined out of the class, each in its own header.
#include <tellin/scene/id_order_pass.hpp>
#include <tellin/scene/integration.hpp>
#include <tellin/scene/pair_pass.hpp>
