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
//   contact/response.hpp      the one contact response (law + friction + torque arms)
//   contact/pair_kernel.hpp   a block of list entries through it (vectorised)
//   boundary/container.hpp    the container policies (none, planes, box)
//   boundary/wall_kernel.hpp  a block of a wall's candidates through it
//   integrate/kick_drift.hpp  the opening kick-drift pass
//   scene/packed_rows.hpp     the kernels' packed copy of x, r, v, m, w
//   scene/packed_state.hpp    where x, v, w live during a run (rows or store)
//   scene/tiles.hpp           the pair pass's tiles and crossing loads
//   scene/rebuild.hpp         when and how lists and candidates are rebuilt
//   scene/energy.hpp          the energy budget
//   scene/observe.hpp         energies and contact visitors (s.kinetic_energy(), ...)
//   io/scene_state.hpp        the state as a checkpoint archive sees it (s.serialize(ar))
// This file keeps the composition, settings, state and the step: advance,
// compute_forces, the tiled pair pass, walls, bodies.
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
#include <tellin/scene/energy.hpp>
#include <tellin/scene/fields.hpp>
#include <tellin/scene/observe.hpp>
#include <tellin/scene/packed_rows.hpp>
#include <tellin/scene/packed_state.hpp>
#include <tellin/scene/rebuild.hpp>
#include <tellin/scene/tiles.hpp>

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

/// The contact model of a scene: a normal law and a friction law for each
/// interaction class (particle-particle, particle-wall, particle-body).
/// The parameters are checked here, one by one, so that a wrong argument gets
/// a sentence naming its role instead of a concept's substitution trace
/// (tests/failtest shows each message).
template <class Law, class PP = friction::frictionless, class PW = PP, class PB = PP>
struct contact_model {
    static_assert(ContactLaw<Law>,
                  "tellin::contact_model: the first argument is not a ContactLaw (it needs ::name, ::parameters, "
                  "normal(xi, xi_dot, r_eff, m_eff) -> normal_force, elastic_energy and collision_time; "
                  "contact/concepts.hpp)");
    static_assert(has_history_type_v<PP> && has_history_type_v<PW> && has_history_type_v<PB>,
                  "tellin::contact_model: a friction law has no history_type (name tellin::empty when it keeps "
                  "no tangential history)");
    static_assert(FrictionLaw<PP> && FrictionLaw<PW> && FrictionLaw<PB>,
                  "tellin::contact_model: a friction argument is not a FrictionLaw (it needs ::name, "
                  "::parameters, ::has_friction, ::history_type and tangential() for vec3 and v3; "
                  "contact/concepts.hpp)");
    using law = Law;
    using particle_particle = PP;
    using particle_wall = PW;
    using particle_body = PB;
};

/// Wall-clock time spent per phase of the step (seconds, accumulated).
struct step_timers {
    double integrate = 0, neighbor = 0, pairs = 0, boundaries = 0;  // boundaries: walls and bodies
    double bodies = 0;  // the bodies' share of `boundaries` (contacts with body parts, body loads)
    [[nodiscard]] double total() const { return integrate + neighbor + pairs + boundaries; }
};

template <class T>
struct is_contact_model : std::false_type {};
template <class L, class PP, class PW, class PB>
struct is_contact_model<contact_model<L, PP, PW, PB>> : std::true_type {};

template <class Model, class Int = integrate::velocity_verlet, class Field = field::gravity,
          class Container = boundary::planes, class... Bodies>
class scene : public scene_observers<scene<Model, Int, Field, Container, Bodies...>>,
              public scene_state_io<scene<Model, Int, Field, Container, Bodies...>>,
              public scene_rebuild<scene<Model, Int, Field, Container, Bodies...>> {
    static_assert(is_contact_model<Model>::value,
                  "tellin::scene: the first argument must be a tellin::contact_model<Law, Friction...> (a contact "
                  "law alone is not a model)");
    static_assert(integrate::Integrator<Int>,
                  "tellin::scene: the second argument is not an Integrator (it needs ::name, ::order and "
                  "begin/end for positions, spins and a body coordinate; integrate/concepts.hpp)");
    static_assert(field::BodyField<Field>,
                  "tellin::scene: the third argument is not a body-force field (it needs ::active and "
                  "acceleration() -> vec3; scene/fields.hpp)");
    static_assert(boundary::Container<Container>,
                  "tellin::scene: the fourth argument is the container (boundary::none, boundary::planes or "
                  "boundary::box<>; boundary/container.hpp); the body types follow it");
    static_assert((body::is_compound_body<Bodies>::value && ...),
                  "tellin::scene: every body type must be a tellin::body::compound_body<Parts...>");

    friend class scene_observers<scene>;
    friend class scene_state_io<scene>;
    friend class scene_rebuild<scene>;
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
    using wall_history_type = std::conditional_t<has_walls, typename pw_friction::history_type, empty>;
    using walls_type = typename Container::template walls<pw_friction>;
    using wall_contact_list = typename Container::template per_wall<boundary_contacts<wall_history_type>>;
    using body_history_type = typename pb_friction::history_type;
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
        bool track_energy = false;      // accumulate the energy budget (a few % slower)
        // keep each pair's force of the step, for for_each_pair_contact and
        // snapshots (~5 % slower: 24 bytes per list entry written each step)
        bool record_pair_forces = false;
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
        enforce(time_step(), config.allow_unsafe_dt);
        if constexpr (has_walls) boundary::check_placed(walls);
        place_boundaries();
        rebuild();
        compute_forces(0);
        ready_ = true;
    }

    [[nodiscard]] time_step_report time_step() const {
        real r_min = 1e300, m_min = 1e300;
        for (std::size_t i = 0; i < particles.local_count(); ++i) {
            r_min = std::min(r_min, particles.radius[i]);
            m_min = std::min(m_min, particles.mass[i]);
        }
        if (particles.local_count() == 0) r_min = m_min = 1;
        return assess_time_step(law, config.dt, r_min, m_min, characteristic_speed(), config.safe_fraction);
    }

    /// Largest of the configured speed, particle speeds, wall and body speeds.
    [[nodiscard]] real characteristic_speed() const {
        real v = config.characteristic_speed;
        for (std::size_t i = 0; i < particles.local_count(); ++i) v = std::max(v, particles.v[i].norm());
        if constexpr (has_walls)
            for (const auto& w : walls) v = std::max(v, w.velocity.norm());
        std::apply([&](const auto&... b) { ((v = std::max(v, b.max_speed())), ...); }, bodies);
        return v;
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
    /// List entries whose second particle lies in a later tile of the pair
    /// pass (their loads go through memory; see pair_pass_blocks).
    [[nodiscard]] std::size_t cross_tile_entries() const { return crossing_.size(); }
    [[nodiscard]] const contact_history<pair_history_type>& pair_history() const { return pair_history_; }
    [[nodiscard]] const wall_contact_list& wall_contacts() const { return wall_contacts_; }
    /// The friction of wall w: a box face's own if it has one, else friction_pw.
    [[nodiscard]] const pw_friction& wall_friction(std::size_t w) const {
        return boundary::friction_of(walls, w, friction_pw);
    }

    /// Bytes held per owned particle (store, lists, histories, per-pair loads,
    /// the kernel's packed copy and the per-thread tile accumulators).
    [[nodiscard]] double bytes_per_particle() const {
        const double n = std::max<std::size_t>(1, particles.local_count());
        std::size_t b = particles.size() * store_type::bytes_per_particle() + list_.bytes() + pair_history_.bytes() +
                        pair_force_.size() * sizeof(vec3) + crossing_.bytes() + kernel_particles_.size() * sizeof(quad);
        for (const auto& sc : scratch_) b += sc.acc.size() * sizeof(particle_load) + sizeof(tile_scratch);
        // the rebuild's buffers, kept so that a rebuild does not allocate
        b += particles.spare_bytes() + saved_.pairs.bytes() + morton_.keyed.capacity() * sizeof(morton_.keyed[0]) +
             morton_.perm.capacity() * sizeof(std::size_t) + history_sort_.bytes() + flags_.capacity();
        for (const auto& w : saved_.walls) b += w.bytes();
        for (const auto& w : wall_contacts_) b += w.bytes();
        return b / n;
    }

private:
    struct part_reference {
        vec3 origin = vec3::Zero();
        mat3 rotation = mat3::Identity();
    };
    template <class Body>
    struct body_state_of;
    template <class... Parts>
    struct body_state_of<body::compound_body<Parts...>> {
        using contacts = std::array<boundary_contacts<body_history_type>, sizeof...(Parts)>;
        using refs = std::array<part_reference, sizeof...(Parts)>;
    };

    // f(part, contacts, reference) for every part of every body.
    template <class F>
    void for_each_part(F&& f) {
        for_each_part_impl(f, std::index_sequence_for<Bodies...>{});
    }
    template <class F>
    void for_each_part(F&& f) const {
        const_cast<scene*>(this)->for_each_part_impl(f, std::index_sequence_for<Bodies...>{});
    }
    template <class F, std::size_t... B>
    void for_each_part_impl(F& f, std::index_sequence<B...>) {
        (for_each_part_of<B>(f), ...);
    }
    template <std::size_t B, class F>
    void for_each_part_of(F& f) {
        auto& body = std::get<B>(bodies);
        auto& contacts = std::get<B>(body_contacts_);
        auto& refs = std::get<B>(part_refs_);
        [&]<std::size_t... P>(std::index_sequence<P...>) { (f(std::get<P>(body.parts), contacts[P], refs[P]), ...); }
        (std::make_index_sequence<std::remove_reference_t<decltype(body)>::part_count>{});
    }

    [[nodiscard]] bool touching(std::size_t k) const {
        const auto i = list_.first()[k], j = list_.second()[k];
        const real rs = particles.radius[i] + particles.radius[j];
        return (particles.x[i] - particles.x[j]).squaredNorm() < rs * rs;
    }

    void place_boundaries() {
        std::apply([&](auto&... b) { (b.update_pose(time), ...); }, bodies);
    }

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
        if (moved || needs_rebuild()) {
            sync_store();
            rebuild();
        } else if (parts_moved()) {
            sync_store();
            reselect_parts();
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
                     kernel_particles_.data(),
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
    bool integrate_begin(real dt, bool fuse_previous_end) {
        auto& P = particles;
        const std::size_t n = P.local_count();
        if (!packed_.integrated_ahead() && list_.reference_positions().size() != P.size()) return true;
        // the pair kernel's packed copy, written here while x, v and w are in
        // registers, when the contact laws see exactly these values
        const bool pack = !integrate::predicts_velocity_v<Int> && P.ghost_count() == 0;
        if (pack) kernel_particles_.resize(n * kernel_groups);
        // Steps after the first of a run read and write x, v and w in the
        // packed rows alone (scene/packed_state.hpp).
        const bool from_packed = packed_.holds_state() && pack;
        std::atomic<bool> moved{false};
        const kick_drift kd = make_kick_drift(dt);
        auto pass = [&]<bool Fuse, bool Pack, bool FromPacked>(std::size_t b, std::size_t e) {
            if (kd.template over<Fuse, Pack, FromPacked>(b, e)) moved.store(true, std::memory_order_relaxed);
        };
        if (packed_.integrated_ahead()) {
            // the previous pair pass did this step's particles (can_integrate_in_pair_pass)
            moved.store(packed_.take_integrated_ahead());
        } else {
            for_tiles(n, [&](std::size_t b, std::size_t e) {
                if constexpr (rows_hold_state) {
                    if (from_packed)
                        return pass.template operator()<true, true, true>(b,
                                                                          e);  // only fused steps follow a packed one
                }
                if (fuse_previous_end) {
                    if (pack)
                        pass.template operator()<true, true, false>(b, e);
                    else
                        pass.template operator()<true, false, false>(b, e);
                } else {
                    if (pack)
                        pass.template operator()<false, true, false>(b, e);
                    else
                        pass.template operator()<false, false, false>(b, e);
                }
            });
        }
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
        packed_.kick_drift_done(pack, from_packed, packed_can_hold_state());
        return moved.load();
    }

    // Whether the packed rows can stand for the store's x, v and w between
    // the steps of a run: they hold w only with pair torques (rows_hold_state),
    // and the energy budget reads the store's velocities.
    [[nodiscard]] bool packed_can_hold_state() const { return rows_hold_state && !config.track_energy; }

    // Within a run the store's x, v and w may lag behind the packed rows
    // (scene/packed_state.hpp). Everything that reads the store in a step (rebuild, part
    // re-selection, the closing kick) copies the rows back first, and walls
    // and body parts read the rows (contact_position, contact_velocity,
    // contact_spin). Outside step() and run() the store is always current.
    void sync_store() {
        if (!packed_.store_lags()) return;
        packed_.store_synced();
        auto& P = particles;
        const quad* q = kernel_particles_.data();
        const std::size_t n = P.local_count();
        for_tiles(n, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                store_v3(P.x.data(), i, rows::position(q, i));
                store_v3(P.v.data(), i, rows::velocity(q, i));
                if constexpr (pair_torques) store_v3(P.rot.w.data(), i, rows::spin(q, i));
            }
        });
    }

    void integrate_end(real dt) {
        auto& P = particles;
        const std::size_t n = P.local_count();
        for_tiles(n, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                const vec3 a = P.f[i] * P.inv_mass[i];
                Int::end(P.v[i], a, dt);
                if constexpr (has_rotation) {
                    const vec3 alpha = P.rot.t[i] * P.rot.inv_inertia[i];
                    Int::end_spin(P.rot.w[i], alpha, dt);
                }
            }
        });
        std::apply([&](auto&... b) { ((b.free ? Int::end(b.s_dot, b.axial_force / b.mass, dt) : void()), ...); },
                   bodies);
    }

    struct saved_histories {
        typename contact_history<pair_history_type>::saved_set pairs;
        typename Container::template per_wall<typename contact_history<wall_history_type>::saved_set> walls;
        std::vector<typename contact_history<body_history_type>::saved_set> parts;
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
        if (config.track_energy) {
            previous_force_ = particles.f;
            if constexpr (has_rotation) previous_torque_ = particles.rot.t;
        }
        if constexpr (has_walls)
            if (config.track_energy)
                for (auto& bc : wall_contacts_) bc.energy.assign(bc.size(), {0, 0, 0, 0});
        // per-pair loads and their per-particle sums, and each tile's wall contacts
        const double in_walls = pair_pass(dt);
        double t1 = omp_get_wtime();
        timers.pairs += t1 - t0 - in_walls - ahead_seconds_;
        timers.boundaries += in_walls;
        timers.integrate += ahead_seconds_;
        packed_.pair_pass_done();
        const double t2 = omp_get_wtime();
        for_each_part([&](auto& part, auto& bc, auto&) { part_pass(part, bc, dt); });
        std::apply([&](auto&... b) { (sum_body_loads(b), ...); }, bodies);
        timers.bodies += omp_get_wtime() - t2;
        if (config.track_energy) accumulate_energy();
        timers.boundaries += omp_get_wtime() - t1;
    }

    // Velocity of particle i at the time of the force evaluation, for the
    // energy budget only. Velocity Verlet evaluates forces at x(t + dt) with
    // the half-step velocity; sampling powers with it would make the budget
    // first order in dt. The previous acceleration completes the half kick
    // to second order; compute_forces
    // keeps a copy of it while the budget is tracked.
    [[nodiscard]] vec3 energy_velocity(std::size_t i) const {
        if constexpr (velocity_lag == 0)
            return force_v_[i];
        else
            return particles.v[i] + (velocity_lag * config.dt * particles.inv_mass[i]) * previous_force_[i];
    }
    [[nodiscard]] vec3 energy_spin(std::size_t i) const {
        if constexpr (!has_rotation)
            return vec3::Zero();
        else if constexpr (velocity_lag == 0)
            return force_w_[i];
        else
            return particles.rot.w[i] + (velocity_lag * config.dt * particles.rot.inv_inertia[i]) * previous_torque_[i];
    }
    // velocity Verlet's force velocity lags by dt/2; the predictor and
    // symplectic Euler evaluate with the velocity of the force's time
    static constexpr real velocity_lag = std::is_same_v<Int, integrate::velocity_verlet> ? real(0.5) : real(0);

    // The velocities the contact laws see: the stored ones, or for an
    // integrator that predicts them, v + a dt/2 with the previous a.
    void prepare_force_velocities(real dt) {
        const auto& P = particles;
        force_v_ = P.v.data();
        if constexpr (has_rotation) force_w_ = P.rot.w.data();
        if constexpr (integrate::predicts_velocity_v<Int>) {
            const std::size_t n = P.size();
            predicted_v_.resize(n);
            if constexpr (has_rotation) predicted_w_.resize(n);
#pragma omp parallel for schedule(static) if (config.parallel.worth(n))
            for (std::size_t i = 0; i < n; ++i) {
                predicted_v_[i] = P.v[i] + (real(0.5) * dt * P.inv_mass[i]) * P.f[i];
                if constexpr (has_rotation)
                    predicted_w_[i] = P.rot.w[i] + (real(0.5) * dt * P.rot.inv_inertia[i]) * P.rot.t[i];
            }
            force_v_ = predicted_v_.data();
            if constexpr (has_rotation) force_w_ = predicted_w_.data();
        }
    }

    // Serial, fixed-order sums of the per-contact terms of this evaluation.
    void accumulate_energy() {
        energy.add_evaluation(pair_energy_, [&](auto&& add) {
            if constexpr (has_walls)
                for (const auto& bc : wall_contacts_) add(bc.energy);
            for_each_part([&](auto&, auto& bc, auto&) { add(bc.energy); });
        });
    }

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
    double pair_pass(real dt) {
        const std::size_t m = list_.size();
        pack_kernel_particles();
        packed_.evaluation_started();
        const bool record = config.record_pair_forces;
        if (record) pair_force_.resize(m);
        double in_walls = 0;
        if (config.track_energy) {
            pair_energy_.assign(m, {0, 0, 0});
            if (record)
                in_walls = pair_pass_blocks<true, true>(dt);
            else
                in_walls = pair_pass_blocks<true, false>(dt);
        } else {
            if (record)
                in_walls = pair_pass_blocks<false, true>(dt);
            else
                in_walls = pair_pass_blocks<false, false>(dt);
        }
        pair_forces_recorded_ = record;
        return in_walls;
    }

    // Position, radius, velocity, mass (and spin) of every particle, owned
    // and ghost, as the kernel reads them (core/packed.hpp): one pass before
    // the pair pass, with the velocities the contact laws see.
    static constexpr std::size_t kernel_groups = rows::groups;
    using staged = staged_block<kernel_groups, pair_block>;

    // Written by integrate_begin when it can (rows_current), else here.
    void pack_kernel_particles() {
        if (packed_.rows_current() && kernel_particles_.size() == particles.size() * kernel_groups) return;
        const std::size_t n = particles.size();
        kernel_particles_.resize(n * kernel_groups);
        quad* q = kernel_particles_.data();
        for_tiles(n, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                v3 w{};
                if constexpr (pair_torques) w = to_v3(force_w_[i]);
                rows::pack(q, i, to_v3(particles.x[i]), to_v3(force_v_[i]), w, particles.radius[i], particles.mass[i]);
            }
        });
    }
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

    // A block of wall candidates (boundary/wall_kernel.hpp).
    static constexpr std::size_t wall_block = 32;
    using wall_lanes = tellin::wall_lanes<kernel_groups, wall_block>;

    struct alignas(128) tile_scratch {       // one per thread; aligned: no false sharing between threads
        std::vector<particle_load> acc;      // max_tile_particles + 1: the last is the sink for other tiles
        alignas(64) block_load_rows rows{};  // one block's loads per lane, as the kernel writes them
        // the same per entry, as added to its first and its second particle (core/packed.hpp)
        std::array<particle_load, pair_block> on_i{}, on_j{};
        staged stage_i, stage_j;   // the block's particle data per lane (core/packed.hpp)
        wall_lanes walls;          // the same for a block of wall candidates (wall_block_at)
        double wall_seconds = 0;   // this pass's time in tile_walls
        double ahead_seconds = 0;  // ... and in integrating ahead (close_tile)
        bool moved = false;        // some particle it integrated ahead moved more than skin/2
    };

    template <bool Track, bool Record>
    double pair_pass_blocks(real dt) {
        const std::size_t n = particles.local_count();
        const std::size_t tile = tile_size(n), tiles = (n + tile - 1) / tile;
        const int threads = pair_threads();
        if (scratch_.size() < std::size_t(threads)) scratch_.resize(std::size_t(threads));
        for (auto& sc : scratch_) sc.wall_seconds = sc.ahead_seconds = 0, sc.moved = false;
        // The threads' totals at the end of the pass: the integration ahead's
        // time and moved flag into the scene, the walls' time returned.
        auto totals = [&] {
            double w = 0, a = 0;
            bool moved = false;
            for (const auto& sc : scratch_) w += sc.wall_seconds, a += sc.ahead_seconds, moved |= sc.moved;
            ahead_seconds_ = a / threads;
            packed_.moved_while_ahead(moved);
            return w / threads;
        };
        if (tile_cost_.size() != tiles) {
            tile_cost_.assign(tiles, 1.0);
            tile_seconds_.assign(tiles, 0.0);
        }
        auto run_tiles = [&](std::size_t b, std::size_t e) {
            auto& scratch = scratch_[std::size_t(omp_get_thread_num())];
            for (std::size_t t = b; t < e; ++t) {
                const double t0 = omp_get_wtime();
                pair_tile<Track, Record>(t, scratch, dt);
                tile_seconds_[t] = omp_get_wtime() - t0;
            }
        };
        // by tile, as the tiles and the integration are: a particle's
        // crossing loads are added (and, integrating ahead, the particle
        // integrated) by the thread that summed the rest of its load
        // (written by another core, its cache lines would move twice)
        auto close_tiles = [&](std::size_t b, std::size_t e) {
            auto& scratch = scratch_[std::size_t(omp_get_thread_num())];
            for (std::size_t t = b; t < e; ++t) close_tile(t, scratch);
        };
        if (threads <= 1 || tiles <= 1) {
            // One thread does the tiles in order, so all entries into a tile
            // are done with it: close_tile finishes its particles right away.
            auto& scratch = scratch_[0];
            for (std::size_t t = 0; t < tiles; ++t) {
                pair_tile<Track, Record>(t, scratch, dt);
                close_tile(t, scratch);
            }
            return totals();
        }
        tile_queue_.reset(tiles, threads, tile_shares_);
        cross_queue_.reset(tiles, threads, tile_shares_);
#pragma omp parallel num_threads(threads)
        {
            parallel::for_chunks_in_region(tile_queue_, tiles, 1, run_tiles);
#pragma omp barrier
            parallel::for_chunks_in_region(cross_queue_, tiles, 1, close_tiles);
        }
        // Shares for the next passes, from the tiles' measured times. Which
        // thread does a tile does not change any result.
        for (std::size_t t = 0; t < tiles; ++t)
            tile_cost_[t] += tile_cost_smoothing * (tile_seconds_[t] - tile_cost_[t]);
        parallel::balance_shares(tile_cost_, threads, tile_shares_, tile_cut_);
        return totals();
    }

    static constexpr double tile_cost_smoothing = 0.25;  // weight of the latest time in a tile's cost

    template <bool Track, bool Record>
    void pair_tile(std::size_t tile, tile_scratch& scratch, real dt) {
        auto& P = particles;
        const auto* fi = list_.first().data();
        const auto* se = list_.second().data();
        const auto* row = list_.row().data();
        const std::size_t size = tile_size(P.local_count());
        const auto [p0, p1] = tile_bounds(tile);
        const std::size_t sink = p1 - p0;
        scratch.acc.assign(size + 1, particle_load{});
        particle_load* __restrict acc = scratch.acc.data();
        const particle_load* __restrict on_i = scratch.on_i.data();
        const particle_load* __restrict on_j = scratch.on_j.data();
        const auto& rows = scratch.rows;
        auto load_at = [&rows](std::size_t c, std::size_t t) {
            return vec3(rows[c][t], rows[c + 1][t], rows[c + 2][t]);
        };
        const std::size_t k_end = std::size_t(row[p1]);
        auto [slot, slot_end] = crossing_.tile_slots(tile);
        for (std::size_t k0 = std::size_t(row[p0]); k0 < k_end; k0 += pair_block) {
            pair_block_at<Track>(fi, se, k0, k_end, dt, scratch);
            const std::size_t count = std::min(pair_block, k_end - k0);
            if constexpr (Record)
                for (std::size_t t = 0; t < count; ++t) pair_force_[k0 + t] = load_at(pair_layout::force, t);
            // the block's crossing entries keep their loads in their slots
            for (; slot < slot_end && crossing_.entry(slot) < k0 + count; ++slot) {
                const std::size_t t = crossing_.entry(slot) - k0;
                if constexpr (pair_torques)
                    crossing_.put(slot, load_at(pair_layout::force, t), load_at(pair_layout::torque_j, t));
                else
                    crossing_.put(slot, load_at(pair_layout::force, t), vec3());
            }
            unstage_loads<load_width, pair_block>(rows, scratch.on_i.data(), scratch.on_j.data());
            for (std::size_t r = 0; r < accumulation_stride; ++r)
                for (std::size_t t = r; t < count; t += accumulation_stride) {
                    const std::size_t k = k0 + t;
                    const std::size_t j = std::size_t(se[k]);
                    add_load(acc[std::size_t(fi[k]) - p0], on_i[t]);
                    add_load(acc[j < p1 ? j - p0 : sink], on_j[t]);  // j > i >= p0 always
                }
        }
        for (std::size_t p = p0; p < p1; ++p) {
            load_sum<load_width> sum(acc[p - p0]);
            if constexpr (Field::active) {
                const vec3 g = P.mass[p] * field.acceleration();
                sum.add_force(g.x(), g.y(), g.z());
            }
            [[maybe_unused]] real* torque = nullptr;
            if constexpr (pair_torques) torque = P.rot.t[p].data();
            sum.store(P.f[p].data(), torque);
            if constexpr (!pair_torques && has_rotation)
                P.rot.t[p].setZero();  // frictional walls or bodies add theirs later
        }
        if constexpr (has_walls)
            if (!walls.empty()) {
                const double w0 = omp_get_wtime();
                tile_walls(p0, p1, dt, scratch.walls);
                scratch.wall_seconds += omp_get_wtime() - w0;
            }
    }

    // Once no tile adds to tile t any more (on one thread right after its
    // pairs and walls, on several after the barrier): the loads of the
    // crossing entries into it, which earlier tiles left, are added by the
    // thread that has its other loads, and when integrating ahead its
    // particles are integrated too. The arithmetic per particle and its
    // order are those of the separate passes.
    void close_tile(std::size_t t, tile_scratch& scratch) {
        add_crossing_loads(t);
        if constexpr (rows_hold_state) {
            if (!packed_.integrating_ahead()) return;
            const double a0 = omp_get_wtime();
            const auto [p0, p1] = tile_bounds(t);
            scratch.moved |= kick_drift_.template over<true, true, true>(p0, p1);
            scratch.ahead_seconds += omp_get_wtime() - a0;
        }
    }
    void add_crossing_loads(std::size_t t) {
        vec3* torque = nullptr;
        if constexpr (pair_torques) torque = particles.rot.t.data();
        crossing_.add_tile(t, particles.f.data(), torque);
    }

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
        return rows_hold_state && packed_.holds_state() && body_count == 0;
    }
    [[nodiscard]] int pair_threads() const { return config.parallel.worth(list_.size()) ? omp_get_max_threads() : 1; }

    // The wall contacts of particles [p0, p1), done by the thread that just
    // summed their pair loads: their data are still in its cache, and no
    // other thread writes them until the crossing loads (after a barrier).
    // A wall's candidates are sorted by particle (select), so a tile's are
    // one range. A particle's load is thus: its tile's pair sum, the walls
    // in order, then the crossing entries' loads.
    void tile_walls(std::size_t p0, std::size_t p1, real dt, wall_lanes& lanes) {
        for (std::size_t w = 0; w < walls.size(); ++w) {
            auto& bc = wall_contacts_[w];
            const auto b = std::lower_bound(bc.particle.begin(), bc.particle.end(), index_t(p0));
            const auto e = std::lower_bound(b, bc.particle.end(), index_t(p1));
            const auto kb = std::size_t(b - bc.particle.begin()), ke = std::size_t(e - bc.particle.begin());
            if constexpr (vector_walls) {
                if (!config.track_energy) {
                    for (std::size_t k0 = kb; k0 < ke; k0 += wall_block)
                        wall_block_at(walls[w], wall_friction(w), bc, k0, std::min(ke, k0 + wall_block), dt, lanes);
                    continue;
                }
            }
            wall_contacts_in(walls[w], wall_friction(w), bc, kb, ke, dt);
        }
    }

    // The walls' contacts go through a vectorised kernel as the pairs' do
    // (wall_block_kernel), unless the energy budget is tracked, or the
    // particles spin but the packed rows have no spin (frictionless pairs,
    // frictional walls): then through boundary_contact, one at a time.
    static constexpr bool vector_walls = rows_hold_state;

    // Wall candidates [k0, k1) of bc, at most wall_block: staged, through the
    // kernel, then their loads added to their particles (each appears once
    // per wall, so in any order).
    template <class BC>
    void wall_block_at(const boundary::plane& wall, const pw_friction& friction, BC& bc, std::size_t k0, std::size_t k1,
                       real dt, wall_lanes& lanes) {
        auto& P = particles;
        const std::size_t valid = k1 - k0;
        for (std::size_t t = 0; t < wall_block; ++t) {
            const bool in = t < valid;
            lanes.index[t] = bc.particle[in ? k0 + t : k0];  // padding lanes repeat the first, masked
            if constexpr (stores_history_v<pw_friction>) {
                const vec3 h = in ? bc.history[k0 + t] : vec3::Zero();
                for (std::size_t c = 0; c < 3; ++c) lanes.history[c][t] = h[c];
            }
        }
        stage_block(kernel_particles_.data(), lanes.index, lanes.particle);
        wall_block_kernel(law, friction, wall, valid, lanes, dt);
        for (std::size_t t = 0; t < valid; ++t) {
            const std::size_t i = std::size_t(lanes.index[t]);
            const vec3 f(lanes.load[0][t], lanes.load[1][t], lanes.load[2][t]);
            bc.force[k0 + t] = f;
            P.f[i] += f;
            if constexpr (pw_friction::has_friction)
                P.rot.t[i] += vec3(lanes.load[3][t], lanes.load[4][t], lanes.load[5][t]);
            if constexpr (stores_history_v<pw_friction>)
                bc.history[k0 + t] = vec3(lanes.history[0][t], lanes.history[1][t], lanes.history[2][t]);
        }
    }

    // Entries [k0, k0 + pair_block) of the list; the last, partial block runs
    // the same kernel on a padded copy (lanes >= the valid count are masked).
    template <bool Track>
    void pair_block_at(const index_t* fi, const index_t* se, std::size_t k0, std::size_t m, real dt, tile_scratch& sc) {
        pair_outputs dst{&sc.rows, nullptr, nullptr};  // per block: summed right away
        if constexpr (stores_history_v<pp_friction>) dst.history = pair_history_.values.data() + k0;
        if constexpr (Track) dst.energy = pair_energy_.data() + k0;
        staged& si = sc.stage_i;
        staged& sj = sc.stage_j;
        if (k0 + pair_block <= m) {
            stage_block(kernel_particles_.data(), fi + k0, si);
            stage_block(kernel_particles_.data(), se + k0, sj);
            if (k0 + 2 * pair_block <= m) prefetch_partners(se + k0 + pair_block);
            if constexpr (stores_history_v<pp_friction>)
                if (prefetches_history() && k0 + (history_ahead_blocks + 1) * pair_block <= m)
                    prefetch_history(dst.history + history_ahead_blocks * pair_block);
            pair_block_kernel<Track>(fi + k0, se + k0, si, sj, pair_block, dst, dt);
            return;
        }
        const std::size_t rest = m - k0;
        std::array<index_t, pair_block> ti{}, tj{};
        std::array<pair_history_type, pair_block> th;
        std::array<std::array<real, 3>, pair_block> te{};
        pair_outputs o{&sc.rows, th.data(), te.data()};  // the loads of padding lanes are zero
        for (std::size_t t = 0; t < rest; ++t) {
            ti[t] = fi[k0 + t];
            tj[t] = se[k0 + t];
            if constexpr (stores_history_v<pp_friction>) th[t] = dst.history[t];
        }
        stage_block(kernel_particles_.data(), ti.data(), si);
        stage_block(kernel_particles_.data(), tj.data(), sj);
        pair_block_kernel<Track>(ti.data(), tj.data(), si, sj, rest, o, dt);
        for (std::size_t t = 0; t < rest; ++t) {
            if constexpr (stores_history_v<pp_friction>) dst.history[t] = th[t];
            if constexpr (Track) dst.energy[t] = te[t];
        }
    }

    // The second particles of the next block, fetched while this block
    // computes: in beds larger than the cache their packed data are the
    // pair pass's only scattered reads (a particle's kernel_groups quads
    // span two cache lines).
    TELLIN_INLINE void prefetch_partners(const index_t* se) const {
        const char* base = reinterpret_cast<const char*>(kernel_particles_.data());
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

    // The velocities of the energy budget, for the pair kernel (Track only).
    struct energy_sampler {
        const scene* s;
        [[nodiscard]] vec3 velocity(std::size_t i) const { return s->energy_velocity(i); }
        [[nodiscard]] vec3 spin(std::size_t i) const { return s->energy_spin(i); }
    };
    template <bool Track>
    void pair_block_kernel(const index_t* fi, const index_t* se, const staged& si, const staged& sj, std::size_t valid,
                           pair_outputs out, real dt) const {
        tellin::pair_block_kernel<Track, pair_torques>(law, friction_pp, fi, se, si, sj, valid, out, dt,
                                                       energy_sampler{this});
    }

    // Position and velocities of particle i that the contact laws see, in a
    // force evaluation: the packed rows hold them then (pack_kernel_particles
    // or integrate_begin), and within a run the store's copy may lag.
    [[nodiscard]] TELLIN_INLINE vec3 contact_position(std::size_t i) const {
        return to_vec3(rows::position(kernel_particles_.data(), i));
    }
    [[nodiscard]] TELLIN_INLINE vec3 contact_velocity(std::size_t i) const {
        return to_vec3(rows::velocity(kernel_particles_.data(), i));
    }
    [[nodiscard]] TELLIN_INLINE vec3 contact_spin(std::size_t i) const {
        if constexpr (pair_torques)
            return to_vec3(rows::spin(kernel_particles_.data(), i));
        else
            return force_w_[i];  // the store is current then (rows_hold_state)
    }

    // Contact of particle i with a boundary surface: n from the surface to
    // the particle centre, dist the centre's distance, v_b the boundary
    // velocity at the contact point. Adds the load to particle i and returns
    // the force on the particle.
    template <class Friction, class H>
    vec3 boundary_contact(const Friction& fr, std::size_t i, const vec3& n, real dist, const vec3& v_b, real dt,
                          H& hist, const vec3& v_prescribed, std::array<real, 4>* e) {
        auto& P = particles;
        const real xi = P.radius[i] - dist;
        [[maybe_unused]] const real a = dist;  // arm from the centre to the contact point on the surface
        vec3 v_rel = contact_velocity(i) - v_b;
        if constexpr (has_rotation) v_rel = surface_velocity(v_rel, a, contact_spin(i), n);
        normal_force fn;
        vec3 ft = vec3::Zero();
        const vec3 force =
            contact_response(law, fr, contact_frame{n, xi, P.radius[i], P.mass[i]}, v_rel, dt, hist, fn, ft);
        if (e) {
            vec3 v_e = energy_velocity(i) - v_b;
            if constexpr (has_rotation) v_e = surface_velocity(v_e, a, energy_spin(i), n);
            *e = {(fn.total - fn.elastic) * (-v_e.dot(n)) * dt, 0, 0, 0};
            if constexpr (Friction::has_friction) {
                (*e)[1] = -ft.dot(v_e) * dt;
                (*e)[2] = tangential_spring_energy(fn.tangential_stiffness, hist);
            }
            (*e)[3] = force.dot(v_prescribed) * dt;
        }
        if constexpr (Friction::has_friction) P.rot.t[i] += contact_torque(a, n, ft);
        P.f[i] += force;
        return force;
    }

    // Wall contacts [kb, ke) of bc (the candidates of one tile, tile_walls).
    template <class BC>
    void wall_contacts_in(const boundary::plane& wall, const pw_friction& friction, BC& bc, std::size_t kb,
                          std::size_t ke, real dt) {
        auto& P = particles;
        const bool track = config.track_energy;
        for (std::size_t k = kb; k < ke; ++k) {
            const std::size_t i = std::size_t(bc.particle[k]);
            const real dist = wall.distance(contact_position(i));
            if (dist >= P.radius[i]) {
                bc.force[k].setZero();
                if constexpr (stores_history_v<pw_friction>) bc.history[k].setZero();
                continue;
            }
            bc.force[k] = boundary_contact(friction, i, wall.normal, dist, wall.velocity, dt, bc.history[k],
                                           wall.velocity, track ? &bc.energy[k] : nullptr);
        }
    }

    template <class Part, class BC>
    void part_pass(Part& part, BC& bc, real dt) {
        auto& P = particles;
        const std::size_t m = bc.size();
        const mat3 rt = part.rotation.transpose();
        const bool track = config.track_energy;
        if (track) bc.energy.assign(m, {0, 0, 0, 0});
#pragma omp parallel for schedule(static) if (config.parallel.worth_contacts(m))
        for (std::size_t k = 0; k < m; ++k) {
            const std::size_t i = std::size_t(bc.particle[k]);
            const vec3 x = contact_position(i);
            const body::surface_query s = part.shape.closest(rt * (x - part.origin));
            if (s.distance >= P.radius[i]) {
                bc.force[k].setZero();
                bc.moment[k].setZero();
                bc.face[k] = -1;
                if constexpr (stores_history_v<pb_friction>) bc.history[k].setZero();
                continue;
            }
            const vec3 n = part.rotation * s.normal;
            const vec3 point = x - s.distance * n;
            const vec3 v_b = part.velocity_at(point);
            // the free coordinate's share of v_b exchanges energy with the body, not with the outside
            const vec3 v_prescribed = part.frame_free ? vec3(v_b - part.frame_velocity) : v_b;
            const vec3 f = boundary_contact(friction_pb, i, n, s.distance, v_b, dt, bc.history[k], v_prescribed,
                                            track ? &bc.energy[k] : nullptr);
            bc.force[k] = f;
            bc.moment[k] = (point - part.origin).cross(-f);
            bc.face[k] = std::int8_t(s.face);
        }
        // Serial, fixed-order reduction per face: thread-count independent.
        for (auto& fl : part.faces) fl = {};
        for (std::size_t k = 0; k < m; ++k)
            if (bc.face[k] >= 0) {
                part.faces[bc.face[k]].force -= bc.force[k];
                part.faces[bc.face[k]].torque += bc.moment[k];
            }
    }

    template <class Body>
    static void sum_body_loads(Body& b) {
        vec3 f = vec3::Zero();
        std::apply([&](const auto&... p) { ((f += p.total().force), ...); }, b.parts);
        b.axial_force = f.dot(b.axis);
    }

    neighbor::verlet_list list_;
    contact_history<pair_history_type> pair_history_;
    std::vector<vec3> pair_force_;  // config.record_pair_forces only
    bool pair_forces_recorded_ = false;
    std::vector<std::array<real, 3>> pair_energy_;
    std::vector<vec3> previous_force_, previous_torque_;  // energy budget only
    std::vector<vec3> predicted_v_, predicted_w_;         // predicting integrators only
    const vec3* force_v_ = nullptr;                       // velocities the contact laws see
    const vec3* force_w_ = nullptr;  // per entry: dissipated normal, tangential work, stored tangential
    [[no_unique_address]] wall_contact_list wall_contacts_;
    [[no_unique_address]] typename Container::template per_wall<vec3> wall_ref_;
    std::tuple<typename body_state_of<Bodies>::contacts...> body_contacts_;
    std::tuple<typename body_state_of<Bodies>::refs...> part_refs_;
    std::vector<char> flags_;
    std::vector<quad> kernel_particles_;  // pack_kernel_particles
    packed_state packed_;                 // what kernel_particles_ holds (scene/packed_state.hpp)
    double ahead_seconds_ = 0;            // its time in integrating (a thread average)
    kick_drift kick_drift_{};
    parallel::chunk_queue tile_queue_, cross_queue_, particle_queue_;
    // Each thread's share of the tiles (pair pass) and of the same particles
    // (integration), balanced by the tiles' smoothed times: a thread keeps
    // its particles in its own caches from pass to pass.
    std::vector<double> tile_cost_, tile_seconds_;
    std::vector<std::size_t> tile_shares_, tile_cut_;
    std::vector<tile_scratch> scratch_;      // per thread
    saved_histories saved_;                  // save_histories, reused by every rebuild
    history_sort_workspace history_sort_;    // the same for its sorts by id
    neighbor::morton_workspace morton_;      // the same for the spatial sort
    crossing_loads<pair_torques> crossing_;  // the crossing entries and their loads
    bool ready_ = false;
    inline static const typename contact_history<wall_history_type>::saved_set no_saved_walls_{};
    inline static const typename contact_history<body_history_type>::saved_set no_saved_parts_{};
};

/// The same scene with friction policy F for the medium (particle-particle
/// and particle-body); the walls keep theirs, as in the paper's mu = 0 cases.
template <class Scene, class F>
struct rebind_friction;
template <class L, class PP, class PW, class PB, class I, class Fd, class C, class... B, class F>
struct rebind_friction<scene<contact_model<L, PP, PW, PB>, I, Fd, C, B...>, F> {
    using type = scene<contact_model<L, F, PW, F>, I, Fd, C, B...>;
};
template <class Scene, class F>
using rebind_friction_t = typename rebind_friction<Scene, F>::type;

/// The same scene with another integrator.
template <class Scene, class I2>
struct rebind_integrator;
template <class M, class I, class Fd, class C, class... B, class I2>
struct rebind_integrator<scene<M, I, Fd, C, B...>, I2> {
    using type = scene<M, I2, Fd, C, B...>;
};
template <class Scene, class I2>
using rebind_integrator_t = typename rebind_integrator<Scene, I2>::type;

template <class Scene>
using pair_state_t = typename Scene::pair_history_type;

}  // namespace tellin
