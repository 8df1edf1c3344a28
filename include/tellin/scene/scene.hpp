#pragma once
// The scene: one compile-time composition of a contact law, a friction
// policy per interaction class (particle-particle, particle-wall,
// particle-body), an integrator, a body-force field and a list of body types.
//
//   using my_scene = tellin::scene<
//       tellin::contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>,
//       integrate::velocity_verlet, field::gravity, my_swimmer>;
//
// What a scene does not use is not stored or computed: with frictionless
// classes the pair/wall/body histories are empty types, and when no class has
// friction the particle store has no angular velocity or torque arrays and
// the step has no rotation update (static_asserts in tests/unit/scene).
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
#include <tellin/body/compound.hpp>
#include <tellin/boundary/plane.hpp>
#include <tellin/contact/boundary_contacts.hpp>
#include <tellin/contact/concepts.hpp>
#include <tellin/contact/history.hpp>
#include <tellin/contact/time_step.hpp>
#include <tellin/core/packed.hpp>
#include <tellin/core/parallel.hpp>
#include <tellin/friction/frictionless.hpp>
#include <tellin/integrate/velocity_verlet.hpp>
#include <tellin/integrate/velocity_verlet_predictor.hpp>
#include <tellin/neighbor/morton.hpp>
#include <tellin/neighbor/verlet_list.hpp>
#include <tellin/particles/store.hpp>
#include <tellin/scene/fields.hpp>

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace tellin {

template <ContactLaw Law, FrictionLaw PP = friction::frictionless, FrictionLaw PW = PP, FrictionLaw PB = PP>
struct contact_model {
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

template <class Model, integrate::Integrator Int = integrate::velocity_verlet, class Field = field::gravity,
          class... Bodies>
class scene {
    static_assert((body::is_compound_body<Bodies>::value && ...),
                  "tellin::scene: every body type must be a tellin::body::compound_body<Parts...>");

public:
    using model_type = Model;
    using law_type = typename Model::law;
    using pp_friction = typename Model::particle_particle;
    using pw_friction = typename Model::particle_wall;
    using pb_friction = typename Model::particle_body;
    using integrator_type = Int;
    using field_type = Field;
    static constexpr bool has_rotation =
        pp_friction::has_friction || pw_friction::has_friction || pb_friction::has_friction;
    using store_type = particle_store<has_rotation>;
    using pair_history_type = typename pp_friction::history_type;
    using wall_history_type = typename pw_friction::history_type;
    using body_history_type = typename pb_friction::history_type;
    static constexpr std::size_t body_count = sizeof...(Bodies);

    struct settings {
        real dt = 1e-5;                   // s
        real skin = 0.1e-3;               // m, Verlet skin
        aabb domain{vec3::Constant(-1), vec3::Constant(1)};  // particles leaving it are removed and counted
        // what a particle leaving the domain does: removed and counted in
        // removed_outside, with a warning on stderr (warn), silently (count),
        // or the step throws naming it (fail)
        enum class outside_policy { warn, count, fail } on_leaving_domain = outside_policy::warn;
        bool sort_on_rebuild = true;      // spatial (Morton-order) sort at each rebuild
        real safe_fraction = 0.1;         // of the collision time, see contact/time_step.hpp
        bool allow_unsafe_dt = false;
        real characteristic_speed = 0;    // m/s, impact/boundary speed for the time-step check
        bool track_energy = false;        // accumulate the energy budget (a few % slower)
        // keep each pair's force of the step, for for_each_pair_contact and
        // snapshots (~5 % slower: 24 bytes per list entry written each step)
        bool record_pair_forces = false;
    };

    /// Energy budget (J), accumulated each step when config.track_energy:
    ///   kinetic (particles and free bodies) + potential + normal elastic +
    ///   tangential elastic + dissipated (normal, tangential) - work of the
    ///   prescribed boundary motions = constant, to round-off plus the
    ///   integrator's error (powers use the velocities of the force evaluation).
    struct energy_budget {
        real dissipated_normal = 0;      // sum of (F_n - F_el) xi_dot dt: viscous term and clamp
        real dissipated_tangential = 0;  // -F_t . v_t dt not stored in the tangential springs (damping, slip)
        real tangential_stored = 0;      // sum of k_t |delta|^2 / 2 over open contacts
        real prescribed_work = 0;        // sum of F . v_prescribed dt done by moving walls and prescribed parts
        real tangential_work = 0;        // sum of -F_t . v_t dt (kept to split the tangential terms)
    };
    energy_budget energy{};

    law_type law{};
    pp_friction friction_pp{};
    pw_friction friction_pw{};
    pb_friction friction_pb{};
    Field field{};
    settings config{};
    store_type particles;
    std::vector<boundary::plane> walls;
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

    // ---- observables --------------------------------------------------
    [[nodiscard]] real kinetic_energy() const {
        real e = 0;
        for (std::size_t i = 0; i < particles.local_count(); ++i) {
            e += real(0.5) * particles.mass[i] * particles.v[i].squaredNorm();
            if constexpr (has_rotation)
                e += real(0.5) * particles.rot.w[i].squaredNorm() / particles.rot.inv_inertia[i];
        }
        return e;
    }
    /// Potential energy in the field, -m g . x (zero without a field).
    [[nodiscard]] real potential_energy() const {
        real e = 0;
        if constexpr (Field::active)
            for (std::size_t i = 0; i < particles.local_count(); ++i)
                e -= particles.mass[i] * field.acceleration().dot(particles.x[i]);
        return e;
    }
    /// Normal elastic energy stored in all contacts.
    [[nodiscard]] real elastic_energy() const {
        real e = 0;
        const auto& x = particles.x;
        const auto& r = particles.radius;
        const auto& m = particles.mass;
        for (std::size_t k = 0; k < list_.size(); ++k) {
            const auto i = list_.first()[k], j = list_.second()[k];
            const real xi = r[i] + r[j] - (x[i] - x[j]).norm();
            if (xi > 0) e += law.elastic_energy(xi, r[i] * r[j] / (r[i] + r[j]), m[i] * m[j] / (m[i] + m[j]));
        }
        for (std::size_t w = 0; w < walls.size(); ++w)
            for (auto i : wall_contacts_[w].particle) {
                const real xi = r[i] - walls[w].distance(x[i]);
                if (xi > 0) e += law.elastic_energy(xi, r[i], m[i]);
            }
        for_each_part([&](auto& part, auto& bc, auto&) {
            for (auto i : bc.particle) {
                const real xi = r[i] - part.shape.closest(part.rotation.transpose() * (x[i] - part.origin)).distance;
                if (xi > 0) e += law.elastic_energy(xi, r[i], m[i]);
            }
        });
        return e;
    }
    /// Kinetic energy of the free coordinates of the bodies.
    [[nodiscard]] real body_kinetic_energy() const {
        real e = 0;
        std::apply([&](const auto&... b) { ((e += b.free ? real(0.5) * b.mass * b.s_dot * b.s_dot : real(0)), ...); }, bodies);
        return e;
    }
    /// The conserved sum of the energy budget (see energy_budget).
    [[nodiscard]] real energy_balance() const {
        return kinetic_energy() + body_kinetic_energy() + potential_energy() + elastic_energy() + energy.tangential_stored +
               energy.dissipated_normal + energy.dissipated_tangential - energy.prescribed_work;
    }

    /// Number of touching particle pairs.
    [[nodiscard]] std::size_t pair_contact_count() const {
        std::size_t c = 0;
        for (std::size_t k = 0; k < list_.size(); ++k) c += touching(k);
        return c;
    }

    /// Visit every touching particle pair: f(i, j, contact_point, normal_force, tangential_force).
    /// normal_force is along n (from j to i); forces are those on i, as the
    /// last step applied them. That step must have recorded them
    /// (config.record_pair_forces); throws tellin::error otherwise.
    template <class F>
    void for_each_pair_contact(F&& f) const {
        if (!pair_forces_recorded_)
            throw error("for_each_pair_contact: the last step did not record pair forces; set "
                        "config.record_pair_forces = true before the step whose contacts you want");
        for_each_touching_pair([&](std::size_t i, std::size_t j, std::size_t k, const vec3& n, real xi) {
            const vec3 fn = pair_force_[k].dot(n) * n;
            f(i, j, vec3(particles.x[i] - (particles.radius[i] - xi / 2) * n), fn, vec3(pair_force_[k] - fn));
        });
    }
    /// Visit every touching particle pair by geometry alone (no forces needed):
    /// f(i, j, list_entry, n from j to i, overlap).
    template <class F>
    void for_each_touching_pair(F&& f) const {
        const auto& x = particles.x;
        const auto& r = particles.radius;
        for (std::size_t k = 0; k < list_.size(); ++k) {
            const auto i = list_.first()[k], j = list_.second()[k];
            const vec3 d = x[i] - x[j];
            const real dist = d.norm();
            const real xi = r[i] + r[j] - dist;
            if (xi <= 0) continue;
            f(std::size_t(i), std::size_t(j), k, vec3(d / dist), xi);
        }
    }
    /// Whether the last step kept its pair forces (config.record_pair_forces).
    [[nodiscard]] bool pair_forces_recorded() const { return pair_forces_recorded_; }
    /// Visit every particle-boundary contact: f(i, boundary_index, force_on_particle).
    /// Walls are numbered 0..walls.size()-1, then body parts in order.
    template <class F>
    void for_each_boundary_contact(F&& f) const {
        std::size_t b = 0;
        for (const auto& bc : wall_contacts_) {
            for (std::size_t k = 0; k < bc.size(); ++k)
                if (bc.force[k].squaredNorm() > 0) f(std::size_t(bc.particle[k]), b, bc.force[k]);
            ++b;
        }
        std::apply([&](const auto&... per_body) {
            (std::apply([&](const auto&... bcs) {
                 ((
                      [&] {
                          for (std::size_t k = 0; k < bcs.size(); ++k)
                              if (bcs.force[k].squaredNorm() > 0) f(std::size_t(bcs.particle[k]), b, bcs.force[k]);
                          ++b;
                      }()),
                  ...);
             }, per_body),
             ...);
        }, body_contacts_);
    }

    [[nodiscard]] const neighbor::verlet_list& neighbor_list() const { return list_; }
    /// List entries whose second particle lies in a later tile of the pair
    /// pass (their loads go through memory; see pair_pass_blocks).
    [[nodiscard]] std::size_t cross_tile_entries() const { return cross_dest_.size(); }
    /// Re-selections of body-part candidates without a pair-list rebuild.
    [[nodiscard]] std::size_t part_selections() const { return part_selections_; }
    [[nodiscard]] const contact_history<pair_history_type>& pair_history() const { return pair_history_; }
    [[nodiscard]] const std::vector<boundary_contacts<wall_history_type>>& wall_contacts() const { return wall_contacts_; }

    /// Bytes held per owned particle (store, lists, histories, per-pair loads,
    /// the kernel's packed copy and the per-thread tile accumulators).
    [[nodiscard]] double bytes_per_particle() const {
        const double n = std::max<std::size_t>(1, particles.local_count());
        std::size_t b = particles.size() * store_type::bytes_per_particle() + list_.bytes() + pair_history_.bytes() +
                        (pair_force_.size() + cross_force_.size() + cross_torque_.size()) * sizeof(vec3) +
                        (cross_slot_.size() + cross_tile_start_.size() + cross_entry_.size()) * sizeof(index_t) +
                        (cross_row_.size() + cross_dest_.size() + cross_particles_.size()) * sizeof(index_t) +
                        kernel_particles_.size() * sizeof(quad);
        for (const auto& sc : scratch_) b += sc.acc.size() * sizeof(particle_load) + sizeof(tile_scratch);
        // the rebuild's buffers, kept so that a rebuild does not allocate
        b += particles.spare_bytes() + saved_.pairs.bytes() + morton_.keyed.capacity() * sizeof(morton_.keyed[0]) +
             morton_.perm.capacity() * sizeof(std::size_t) + history_sort_.bytes() +
             cross_tile_particles_.capacity() * sizeof(index_t) + flags_.capacity();
        for (const auto& w : saved_.walls) b += w.bytes();
        for (const auto& w : wall_contacts_) b += w.bytes();
        return b / n;
    }

    /// Save or load the complete dynamic state. Archive provides
    /// loading(), value(name, scalar&) and array(name, std::vector<T>&).
    template <class Archive>
    void serialize(Archive& ar) {
        ar.value("time", time);
        ar.value("step", step_count);
        ar.value("removed_outside", removed_outside);
        ar.value("energy/dissipated_normal", energy.dissipated_normal);
        ar.value("energy/dissipated_tangential", energy.dissipated_tangential);
        ar.value("energy/tangential_stored", energy.tangential_stored);
        ar.value("energy/prescribed_work", energy.prescribed_work);
        ar.value("energy/tangential_work", energy.tangential_work);
        particle_id next = particles.next_id();
        ar.value("next_id", next);
        std::uint64_t n_local = particles.local_count();
        ar.value("particle_count", n_local);
        if (ar.loading()) particles.resize_local(n_local);
        particles.set_next_id(next);
        particles.for_each_field([&](const char* name, auto& a) { ar.array(std::string("particles/") + name, a); });
        std::uint64_t ready = ready_;
        ar.value("ready", ready);  // a scene saved before its first step has no lists yet
        std::vector<index_t> first = list_.first(), second = list_.second();
        std::vector<vec3> xref = list_.reference_positions();
        ar.array("list/first", first);
        ar.array("list/second", second);
        ar.array("list/reference_positions", xref);
        if constexpr (!is_empty_state_v<pair_history_type>) ar.array("list/history", pair_history_.values);
        std::uint64_t nw = walls.size();
        ar.value("wall_count", nw);
        if (ar.loading() && nw != walls.size())
            throw io_error(fmt::format("checkpoint has {} walls, the scene {}", nw, walls.size()));
        wall_contacts_.resize(walls.size());
        wall_ref_.resize(walls.size());
        for (std::size_t w = 0; w < walls.size(); ++w) {
            const std::string p = "walls/" + std::to_string(w) + "/";
            std::vector<vec3> pt{walls[w].point, wall_ref_[w]};
            ar.array(p + "point", pt);
            walls[w].point = pt.at(0);
            wall_ref_[w] = pt.at(1);
            serialize_contacts(ar, p, wall_contacts_[w], false);
        }
        std::size_t bi = 0;
        std::apply([&](auto&... b) {
            (([&] {
                 const std::string p = "bodies/" + std::to_string(bi++) + "/";
                 ar.value(p + "s", b.s);
                 ar.value(p + "s_dot", b.s_dot);
                 ar.value(p + "axial_force", b.axial_force);
                 ar.value(p + "free", b.free);  // a prescribed body would be moved back to its s(t)
             }()),
             ...);
        }, bodies);
        std::size_t pi = 0;
        for_each_part([&](auto&, auto& bc, auto& ref) {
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
            ready_ = false;  // step() will initialize()
            return;
        }
        if (ar.loading()) {
            if (first.size() != second.size() || xref.size() != particles.size())
                throw io_error("checkpoint neighbour list does not match its particles");
            list_.skin = config.skin;
            list_.restore(std::move(first), std::move(second), std::move(xref));
            if constexpr (!is_empty_state_v<pair_history_type>)
                if (pair_history_.values.size() != list_.size()) throw io_error("checkpoint pair history size mismatch");
            resize_pair_loads();  // pair forces are not kept: the next step records them if asked
            place_boundaries();
            ready_ = true;
        }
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
        [&]<std::size_t... P>(std::index_sequence<P...>) {
            (f(std::get<P>(body.parts), contacts[P], refs[P]), ...);
        }(std::make_index_sequence<std::remove_reference_t<decltype(body)>::part_count>{});
    }

    template <class Archive, class BC>
    void serialize_contacts(Archive& ar, const std::string& p, BC& bc, bool with_faces) {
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
        packed_state_ = false;  // the closing kick changed v in the store only
        timers.integrate += omp_get_wtime() - t0;
    }

    // The opening kick-drift of particle i (with the previous step's
    // closing kick first when Fuse), as one pass over the particles or, in
    // a pair pass that integrates ahead, tile by tile: the pointers are
    // hoisted here because through the vectors the compiler must assume
    // each store may move their data and reloads them every particle (it
    // made this pass 16 % of a 32k-particle step). Returns whether i moved
    // more than skin/2 since the list was built (or is not finite).
    struct kick_drift {
        real* __restrict x;
        real* __restrict v;
        const real* __restrict f;
        const real* __restrict inv_m;
        const real* __restrict x0;
        const real* __restrict r;
        const real* __restrict m;
        real* __restrict w;
        const real* __restrict tq;
        const real* __restrict inv_i;
        quad* packed;
        real dt, lim2;

        TELLIN_INLINE static v3 load(const real* a, std::size_t i) { return v3{a[3 * i], a[3 * i + 1], a[3 * i + 2]}; }
        TELLIN_INLINE static void store(real* a, std::size_t i, const v3& u) {
            a[3 * i] = u.x_;
            a[3 * i + 1] = u.y_;
            a[3 * i + 2] = u.z_;
        }
        template <bool Fuse, bool Pack, bool FromPacked>
        TELLIN_INLINE bool operator()(std::size_t i) const {
            const v3 a = load(f, i) * inv_m[i];
            v3 vi, xi;
            if constexpr (FromPacked) {
                xi = packed_position(packed, i);
                vi = packed_velocity(packed, i);
            } else {
                vi = load(v, i);
                xi = load(x, i);
            }
            if constexpr (Fuse) Int::end(vi, a, dt);
            Int::begin(xi, vi, a, dt);
            if constexpr (!FromPacked) {
                store(v, i, vi);
                store(x, i, xi);
            }
            const bool moved = !((xi - load(x0, i)).squaredNorm() <= lim2);  // NaN counts as moved
            [[maybe_unused]] v3 wi{};
            if constexpr (has_rotation) {
                const v3 alpha = load(tq, i) * inv_i[i];
                if constexpr (FromPacked) wi = packed_spin(packed, i);
                else wi = load(w, i);
                if constexpr (Fuse) Int::end_spin(wi, alpha, dt);
                Int::begin_spin(wi, alpha, dt);
                if constexpr (!FromPacked) store(w, i, wi);
            }
            if constexpr (Pack) {
                // Claim the packed row ahead of its store: the pair pass of
                // the thread with the neighbouring particles has read it,
                // and a store to a line that another core holds waits for
                // that copy's invalidation (+3-5 % on 2 threads).
                // (an address, not a pointer into the array: near the end it lies past it)
                const auto ahead = reinterpret_cast<std::uintptr_t>(packed) + (i + pack_claim_ahead) * kernel_groups * sizeof(quad);
                __builtin_prefetch(reinterpret_cast<const void*>(ahead), 1, 3);
                __builtin_prefetch(reinterpret_cast<const void*>(ahead + 64), 1, 3);
                pack_particle(packed, i, xi, vi, wi, r[i], m[i]);
            }
            return moved;
        }
        // Particles [b, e); whether any of them moved.
        template <bool Fuse, bool Pack, bool FromPacked>
        TELLIN_INLINE bool over(std::size_t b, std::size_t e) const {
            const kick_drift k = *this;  // a local copy: the stores cannot change its pointers
            bool mv = false;
            for (std::size_t i = b; i < e; ++i) mv |= k.template operator()<Fuse, Pack, FromPacked>(i);
            return mv;
        }
    };
    [[nodiscard]] kick_drift make_kick_drift(real dt) {
        auto& P = particles;
        kick_drift k{P.x.data()->data(), P.v.data()->data(), P.f.data()->data(), P.inv_mass.data(),
                     list_.reference_positions().data()->data(), P.radius.data(), P.mass.data(), nullptr, nullptr,
                     nullptr, kernel_particles_.data(), dt, real(0.25) * config.skin * config.skin};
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
        if (!integrated_ahead_ && list_.reference_positions().size() != P.size()) return true;
        // the pair kernel's packed copy, written here while x, v and w are in
        // registers, when the contact laws see exactly these values
        const bool pack = !integrate::predicts_velocity_v<Int> && P.ghost_count() == 0;
        if (pack) kernel_particles_.resize(n * kernel_groups);
        // Steps after the first of a run read and write x, v and w in the
        // packed rows alone (see packed_state_).
        const bool from_packed = packed_state_ && pack;
        std::atomic<bool> moved{false};
        const kick_drift kd = make_kick_drift(dt);
        auto pass = [&]<bool Fuse, bool Pack, bool FromPacked>(std::size_t b, std::size_t e) {
            if (kd.template over<Fuse, Pack, FromPacked>(b, e)) moved.store(true, std::memory_order_relaxed);
        };
        if (integrated_ahead_) {
            // the previous pair pass did this step's particles (can_integrate_in_pair_pass)
            integrated_ahead_ = false;
            moved.store(moved_ahead_);
        } else {
            for_tiles(n, [&](std::size_t b, std::size_t e) {
                if constexpr (rows_hold_state) {
                    if (from_packed) return pass.template operator()<true, true, true>(b, e);  // only fused steps follow a packed one
                }
                if (fuse_previous_end) {
                    if (pack) pass.template operator()<true, true, false>(b, e);
                    else pass.template operator()<true, false, false>(b, e);
                } else {
                    if (pack) pass.template operator()<false, true, false>(b, e);
                    else pass.template operator()<false, false, false>(b, e);
                }
            });
        }
        std::apply([&](auto&... b) {
            (([&] {
                 if (!b.free) return;
                 if (fuse_previous_end) Int::end(b.s_dot, b.axial_force / b.mass, dt);
                 Int::begin(b.s, b.s_dot, b.axial_force / b.mass, dt);
             }()),
             ...);
        }, bodies);
        packed_current_ = pack;
        store_lags_ = store_lags_ || from_packed;
        packed_state_ = pack && packed_can_hold_state();
        return moved.load();
    }

    // Whether the packed rows can stand for the store's x, v and w between
    // the steps of a run: they hold w only with pair torques (rows_hold_state),
    // and the energy budget reads the store's velocities.
    [[nodiscard]] bool packed_can_hold_state() const { return rows_hold_state && !config.track_energy; }

    // Within a run, each step after the first reads and writes x, v and w
    // of the owned particles in the packed rows alone, and the store's copy
    // lags (store_lags_): the pass moves 72 bytes per particle less through
    // memory. Everything that reads the store in a step (rebuild, part
    // re-selection, the closing kick) copies the rows back first, and walls
    // and body parts read the rows (contact_position, contact_velocity,
    // contact_spin). Outside step() and run() the store is always current.
    void sync_store() {
        if (!store_lags_) return;
        store_lags_ = false;
        auto& P = particles;
        const quad* q = kernel_particles_.data();
        const std::size_t n = P.local_count();
        for_tiles(n, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                store_v3(P.x.data(), i, packed_position(q, i));
                store_v3(P.v.data(), i, packed_velocity(q, i));
                if constexpr (pair_torques) store_v3(P.rot.w.data(), i, packed_spin(q, i));
            }
        });
    }
    static constexpr std::size_t pack_claim_ahead = 32;  // particles; 8 gained less, 64 the same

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

    // Walls and ghosts; owned particles are checked by integrate_begin, body
    // parts by parts_moved().
    [[nodiscard]] bool needs_rebuild() {
        if (list_.needs_rebuild(particles.x, particles.local_count())) return true;
        const real half = real(0.5) * config.skin;
        for (std::size_t w = 0; w < walls.size(); ++w)
            if ((walls[w].point - wall_ref_[w]).norm() > half) return true;
        return false;
    }

    struct saved_histories {
        typename contact_history<pair_history_type>::saved_set pairs;
        std::vector<typename contact_history<wall_history_type>::saved_set> walls;
        std::vector<typename contact_history<body_history_type>::saved_set> parts;
    };

    // Into saved_, whose buffers every rebuild reuses.
    const saved_histories& save_histories() {
        saved_histories& s = saved_;
        const auto& id = particles.id;
        const auto& fi = list_.first();
        const auto& se = list_.second();
        const std::size_t bound = id_bound();
        pair_history_.save_into([&](std::size_t k) { return std::pair{id[fi[k]], id[se[k]]}; }, s.pairs, history_sort_, bound);
        s.walls.resize(wall_contacts_.size());
        for (std::size_t w = 0; w < wall_contacts_.size(); ++w)
            wall_contacts_[w].history.save_into(boundary_keys(wall_contacts_[w]), s.walls[w], history_sort_, bound);
        s.parts = save_part_histories();
        return s;
    }

    // A particle-boundary contact's history is keyed by the particle's id.
    template <class BC>
    [[nodiscard]] auto boundary_keys(const BC& bc) const {
        return [&id = particles.id, &bc](std::size_t k) {
            const particle_id p = id[bc.particle[k]];
            return std::pair{p, p};
        };
    }

    [[nodiscard]] std::vector<typename contact_history<body_history_type>::saved_set> save_part_histories() {
        std::vector<typename contact_history<body_history_type>::saved_set> saved;
        const std::size_t bound = id_bound();
        for_each_part([&](auto&, auto& bc, auto&) {
            bc.history.save_into(boundary_keys(bc), saved.emplace_back(), history_sort_, bound);
        });
        return saved;
    }

    // An upper bound of the ids in the contact keys for save_into (0: none
    // known): owned particles' ids lie below next_id, ghosts' come from
    // other processes.
    [[nodiscard]] std::size_t id_bound() const {
        return particles.ghost_count() == 0 ? std::size_t(particles.next_id()) : 0;
    }

    void rebuild() { rebuild_from(save_histories()); }

    // Say which particles are about to be removed for leaving the domain
    // (config.on_leaving_domain), before their indices change.
    void report_leaving_domain() const {
        using policy = typename settings::outside_policy;
        if (config.on_leaving_domain == policy::count) return;
        const auto& P = particles;
        std::size_t n = 0;
        std::string first;
        for (std::size_t i = 0; i < P.local_count(); ++i)
            if (!config.domain.contains(P.x[i]) && n++ < 3)
                first += fmt::format("{}id {} at ({:.4g}, {:.4g}, {:.4g}) m", first.empty() ? "" : ", ", P.id[i],
                                     P.x[i].x(), P.x[i].y(), P.x[i].z());
        if (n == 0) return;
        const std::string what = fmt::format("{} particle(s) left the domain [({:.4g}, {:.4g}, {:.4g}), ({:.4g}, {:.4g}, "
                                             "{:.4g})] m at step {} (t = {} s): {}{}",
                                             n, config.domain.lo.x(), config.domain.lo.y(), config.domain.lo.z(),
                                             config.domain.hi.x(), config.domain.hi.y(), config.domain.hi.z(),
                                             step_count, time, first, n > 3 ? ", ..." : "");
        if (config.on_leaving_domain == policy::fail) throw error(what);
        fmt::print(stderr, "tellin: warning: {}; removed ({} removed so far)\n", what, removed_outside + n);
    }

    void rebuild_from(const saved_histories& saved) {
        packed_current_ = packed_state_ = false;  // particles are reordered and removed below
        auto& P = particles;
        for (std::size_t i = 0; i < P.local_count(); ++i)
            if (!P.x[i].allFinite() || !P.v[i].allFinite())
                throw error(fmt::format("particle id {} has a non-finite position or velocity at step {} (t = {} s): "
                                        "the time step is too large for this contact stiffness or speed",
                                        P.id[i], step_count, time));
        report_leaving_domain();
        removed_outside += P.remove_if([&](std::size_t i) { return !config.domain.contains(P.x[i]); });
        real r_max = 0;
        for (auto r : P.radius) r_max = std::max(r_max, r);
        list_.skin = config.skin;
        if (config.sort_on_rebuild && P.local_count() > 1) {
            neighbor::morton_order(P.x, P.local_count(), config.domain, 2 * r_max + config.skin, morton_);
            P.permute(morton_.perm);
        }
        list_.build(P.x, P.radius, P.local_count(), config.domain, r_max);
        const auto& id = P.id;
        const auto& fi = list_.first();
        const auto& se = list_.second();
        pair_history_.restore(saved.pairs, list_.size(), [&](std::size_t k) { return std::pair{id[fi[k]], id[se[k]]}; });
        resize_pair_loads();

        const real skin = config.skin;
        wall_contacts_.resize(walls.size());
        wall_ref_.resize(walls.size());
        for (std::size_t w = 0; w < walls.size(); ++w) {
            const auto& wall = walls[w];
            auto& bc = wall_contacts_[w];
            select(bc, [&](std::size_t i) { return wall.distance(P.x[i]) < P.radius[i] + skin; });
            bc.history.restore(w < saved.walls.size() ? saved.walls[w] : no_saved_walls_, bc.size(),
                               boundary_keys(bc));
            bc.resize_loads(bc.size(), false);
            wall_ref_[w] = wall.point;
        }
        select_part_contacts(saved.parts);
    }

    // Candidate contacts of the body parts. A part that moved more than
    // skin/2 gets its candidates re-selected alone (the pair list stays):
    // particles may then have moved up to one skin since that selection
    // (skin/2 either side of the list's reference), the part up to skin/2,
    // so parts select with a margin of 1.5 skins.
    [[nodiscard]] real part_margin() const { return real(1.5) * config.skin; }

    template <class Saved>
    void select_part_contacts(const Saved& saved_parts) {
        auto& P = particles;
        const real margin = part_margin();
        std::size_t pi = 0;
        for_each_part([&](auto& part, auto& bc, auto& ref) {
            const real reach = part.shape.bounding_radius() + margin;
            select(bc, [&](std::size_t i) {
                const vec3 d = P.x[i] - part.origin;
                const real rr = reach + P.radius[i];
                if (d.squaredNorm() > rr * rr) return false;
                return part.shape.closest(part.rotation.transpose() * d).distance < P.radius[i] + margin;
            });
            bc.history.restore(pi < saved_parts.size() ? saved_parts[pi] : no_saved_parts_, bc.size(),
                               boundary_keys(bc));
            bc.resize_loads(bc.size(), true);
            ref.origin = part.origin;
            ref.rotation = part.rotation;
            ++pi;
        });
    }

    [[nodiscard]] bool parts_moved() {
        const real half = real(0.5) * config.skin;
        bool moved = false;
        for_each_part([&](auto& part, auto&, auto& ref) {
            const real d = (part.origin - ref.origin).norm() +
                           (part.rotation - ref.rotation).norm() * part.shape.bounding_radius();
            moved = moved || d > half;
        });
        return moved;
    }

    void reselect_parts() {
        select_part_contacts(save_part_histories());
        ++part_selections_;
    }

    template <class BC, class Pred>
    void select(BC& bc, Pred&& near) {
        const std::size_t n = particles.local_count();
        flags_.assign(n, 0);
        #pragma omp parallel for schedule(static) if (parallel_worth(n))
        for (std::size_t i = 0; i < n; ++i) flags_[i] = near(i);
        bc.particle.clear();
        for (std::size_t i = 0; i < n; ++i)
            if (flags_[i]) bc.particle.push_back(index_t(i));
    }

    // Per-pair forces are kept only when asked (config.record_pair_forces);
    // the crossing entries' loads have their own slots (build_cross_entries).
    void resize_pair_loads() {
        pair_force_.clear();
        pair_forces_recorded_ = false;
        build_cross_entries();
    }

    // With next_fused (a step of the same run follows), the pair pass also
    // does the next step's opening kick-drift where it can
    // (can_integrate_in_pair_pass).
    void compute_forces(real dt, bool next_fused = false) {
        double t0 = omp_get_wtime();
        integrate_ahead_ = next_fused && can_integrate_in_pair_pass();
        if (integrate_ahead_) kick_drift_ = make_kick_drift(dt);
        prepare_force_velocities(dt);
        if (config.track_energy) {
            previous_force_ = particles.f;
            if constexpr (has_rotation) previous_torque_ = particles.rot.t;
        }
        if (config.track_energy)
            for (auto& bc : wall_contacts_) bc.energy.assign(bc.size(), {0, 0, 0, 0});
        // per-pair loads and their per-particle sums, and each tile's wall contacts
        const double in_walls = pair_pass(dt);
        double t1 = omp_get_wtime();
        timers.pairs += t1 - t0 - in_walls - ahead_seconds_;
        timers.boundaries += in_walls;
        timers.integrate += ahead_seconds_;
        if (integrate_ahead_) {
            integrate_ahead_ = false;
            integrated_ahead_ = true;
            packed_current_ = true;  // the rows hold the next step's values
            store_lags_ = true;
        }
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
        if constexpr (velocity_lag == 0) return force_v_[i];
        else return particles.v[i] + (velocity_lag * config.dt * particles.inv_mass[i]) * previous_force_[i];
    }
    [[nodiscard]] vec3 energy_spin(std::size_t i) const {
        if constexpr (!has_rotation) return vec3::Zero();
        else if constexpr (velocity_lag == 0) return force_w_[i];
        else return particles.rot.w[i] + (velocity_lag * config.dt * particles.rot.inv_inertia[i]) * previous_torque_[i];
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
            #pragma omp parallel for schedule(static) if (parallel_worth(n))
            for (std::size_t i = 0; i < n; ++i) {
                predicted_v_[i] = P.v[i] + (real(0.5) * dt * P.inv_mass[i]) * P.f[i];
                if constexpr (has_rotation) predicted_w_[i] = P.rot.w[i] + (real(0.5) * dt * P.rot.inv_inertia[i]) * P.rot.t[i];
            }
            force_v_ = predicted_v_.data();
            if constexpr (has_rotation) force_w_ = predicted_w_.data();
        }
    }

    template <class H>
    static real tangential_energy(const normal_force& fn, const H& h) {
        if constexpr (std::is_same_v<H, vec3> || std::is_same_v<H, v3>)
            return real(0.5) * fn.tangential_stiffness * h.squaredNorm();
        else return 0;
    }

    // Serial, fixed-order sums of the per-contact terms of this evaluation.
    void accumulate_energy() {
        real dn = 0, wt = 0, et = 0, wb = 0;
        for (const auto& e : pair_energy_) {
            dn += e[0];
            wt += e[1];
            et += e[2];
        }
        auto add = [&](const auto& bc) {
            for (const auto& e : bc.energy) {
                dn += e[0];
                wt += e[1];
                et += e[2];
                wb += e[3];
            }
        };
        for (const auto& bc : wall_contacts_) add(bc);
        for_each_part([&](auto&, auto& bc, auto&) { add(bc); });
        energy.dissipated_normal += dn;
        energy.tangential_work += wt;
        energy.dissipated_tangential += wt - (et - energy.tangential_stored);
        energy.tangential_stored = et;
        energy.prescribed_work += wb;
    }

    // The pair pass runs over the list in blocks of pair_block entries, each
    // block through one branch-free kernel (pair_block_kernel) that the
    // compiler vectorises: non-touching entries are computed with a safe
    // overlap of zero and masked out. The last, partial block goes through
    // the same kernel on a padded copy, so every entry is computed by the
    // same instructions whatever the thread count (bit-identical results).
    static constexpr std::size_t pair_block = 64;
    static constexpr bool pair_torques = pp_friction::has_friction;

    // The kernel's loads per lane: rows {fx fy fz} and, with torques,
    // {tix tiy tiz tjx tjy tjz} (the torques on the first and the second particle).
    static constexpr std::size_t load_rows = pair_torques ? 9 : 3;
    static constexpr std::size_t load_width = pair_torques ? 8 : 4;  // load_row<load_width>: one register
    using block_load_rows = real[load_rows][pair_block];
    using particle_load = load_row<load_width>;

    struct pair_outputs {
        block_load_rows* rows;
        pair_history_type* history;  // stores_history_v<pp_friction> only
        std::array<real, 3>* energy;  // Track only
    };

    // Returns the seconds spent on wall contacts (a thread average).
    double pair_pass(real dt) {
        const std::size_t m = list_.size();
        pack_kernel_particles();
        packed_current_ = false;  // valid for this evaluation only
        const bool record = config.record_pair_forces;
        if (record) pair_force_.resize(m);
        double in_walls = 0;
        if (config.track_energy) {
            pair_energy_.assign(m, {0, 0, 0});
            if (record) in_walls = pair_pass_blocks<true, true>(dt);
            else in_walls = pair_pass_blocks<true, false>(dt);
        } else {
            if (record) in_walls = pair_pass_blocks<false, true>(dt);
            else in_walls = pair_pass_blocks<false, false>(dt);
        }
        pair_forces_recorded_ = record;
        return in_walls;
    }

    // Position, radius, velocity, mass (and spin) of every particle, owned
    // and ghost, as the kernel reads them (core/packed.hpp): one pass before
    // the pair pass, with the velocities the contact laws see.
    static constexpr std::size_t kernel_groups = pair_torques ? 3 : 2;
    using staged = staged_block<kernel_groups, pair_block>;

    // Written by integrate_begin when it can (packed_current_), else here.
    void pack_kernel_particles() {
        if (packed_current_ && kernel_particles_.size() == particles.size() * kernel_groups) return;
        const std::size_t n = particles.size();
        kernel_particles_.resize(n * kernel_groups);
        quad* q = kernel_particles_.data();
        for_tiles(n, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                v3 w{};
                if constexpr (pair_torques) w = to_v3(force_w_[i]);
                pack_particle(q, i, to_v3(particles.x[i]), to_v3(force_v_[i]), w, particles.radius[i], particles.mass[i]);
            }
        });
    }
    // The one place that knows the packed layout {x, r}, {v, m}, {w, 0}:
    // pack_particle writes a particle's rows, the packed_* read them back.
    TELLIN_INLINE static void pack_particle(quad* q, std::size_t i, const v3& x, const v3& v, [[maybe_unused]] const v3& w,
                                            real r, real m) {
        quad* p = q + i * kernel_groups;
        p[0] = {x.x_, x.y_, x.z_, r};
        p[1] = {v.x_, v.y_, v.z_, m};
        if constexpr (pair_torques) p[2] = {w.x_, w.y_, w.z_, 0};
    }
    TELLIN_INLINE static v3 packed_position(const quad* q, std::size_t i) {
        const quad& p = q[i * kernel_groups];
        return {p.a, p.b, p.c};
    }
    TELLIN_INLINE static v3 packed_velocity(const quad* q, std::size_t i) {
        const quad& p = q[i * kernel_groups + 1];
        return {p.a, p.b, p.c};
    }
    TELLIN_INLINE static v3 packed_spin(const quad* q, std::size_t i) {
        static_assert(pair_torques, "the packed rows hold the spin only with pair torques");
        const quad& p = q[i * kernel_groups + 2];
        return {p.a, p.b, p.c};
    }
    // The rows hold every per-particle value a step reads from x, v and w
    // (no spin is needed without rotation).
    static constexpr bool rows_hold_state = pair_torques || !has_rotation;

    // The pair pass works on tiles: fixed ranges of tile_size(n)
    // particles (the list is sorted by first particle, so a tile's entries
    // are contiguous too). A thread runs the kernel over a tile's entries a
    // block at a time and adds each block's loads at once into per-tile
    // accumulators in its cache: first particle always, second particle
    // when it is in the same tile. An entry whose second particle lies in a
    // later tile (5-7 % in the dense beds of 32k-512k, 12 % at 8k) leaves
    // its load in a slot of its own, and those particles add them in list
    // order (add_cross_loads) once all earlier tiles are done: after the
    // tiles on several threads, right after their own tile on one
    // (close_tile). Every particle's sum thus has one fixed order,
    // set by the list and the tile size, not by the threads: results are
    // bit-identical for any thread count. Tiles go to threads through
    // parallel::chunk_queue (own share first, then stealing).
    //
    // This replaced per-pair buffers for all loads plus a gather pass,
    // which moved 72 bytes per entry through memory three times. No load
    // of an entry inside a tile goes through memory now, unless the step
    // records pair forces for output (Record).
    //
    // A particle's accumulator is one row {f, 0, t, 0} (core/packed.hpp:
    // load_row): an entry adds one row to each of its particles, where
    // three-vectors took four read-modify-writes of 24 bytes. Within a block
    // the entries are added in the order t = 0, 8, 16, ..., 1, 9, ...: the
    // entries of one particle are consecutive in the list, and added one
    // after the other each waited for the previous add to its accumulator
    // to reach memory. Measured at 32k particles on 1 thread (session 5):
    // the rows alone +2 %, the order alone 0 %, both +12 %; a stride of 16
    // is as good as 8, 4 is worse.
    // Larger tiles leave fewer entries crossing into a later tile, and a
    // tile's accumulators need not fit in the cache: the entries reach
    // them in Morton order, so only a window is in use at a time. Against
    // tiles of at most 2048 (session 8, paired, medians of 3-5): 8192 was
    // +8.5 % / +3.5 % at 128k on 1 / 2 threads and +4 % at 512k, 16384
    // another +3.7 % at 512k on one thread. But two threads need enough
    // tiles to balance: 32k in 4 tiles was 4.6 % slower on two threads than
    // in 16 (9 pairs). So a bed is cut into at least min_tiles tiles (when
    // they hold at least min_tile_particles) and tiles of at most
    // max_tile_particles.
    static constexpr std::size_t max_tile_particles = 16384;
    static constexpr std::size_t min_tiles = 16;
    static constexpr std::size_t min_tile_particles = 2048;
    // The tiles split the owned particles into equal ranges, in a multiple
    // of 4 tiles: with a short last tile, the thread that has it waited for
    // the other at 32k particles (5 % of a step), and 3 tiles for 2 threads
    // made the tiny preset 24 % slower. It depends on the particle count
    // alone, so results do not depend on the threads.
    static std::size_t tile_size(std::size_t n) {
        auto tiles_of = [n](std::size_t size) { return (n + size - 1) / size; };
        const std::size_t tiles =
            std::max<std::size_t>({1, tiles_of(max_tile_particles), std::min(min_tiles, tiles_of(min_tile_particles))});
        const std::size_t even = (tiles + 3) / 4 * 4;
        return std::max<std::size_t>(1, (n + even - 1) / even);
    }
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
        parallel::for_chunks(particle_queue_, n, tile_size(particles.local_count()), parallel_worth(n), tile_shares_,
                             std::forward<Body>(body));
    }

    // A block of wall candidates, staged per lane as the pair kernel's
    // particles are, with their histories in and their loads out.
    static constexpr std::size_t wall_block = 32;
    struct wall_lanes {
        staged_block<kernel_groups, wall_block> particle;
        alignas(64) real history[3][wall_block];
        alignas(64) real load[6][wall_block];  // force, then torque
        alignas(64) index_t index[wall_block];
    };

    struct alignas(128) tile_scratch {  // one per thread; aligned: no false sharing between threads
        std::vector<particle_load> acc;  // max_tile_particles + 1: the last is the sink for other tiles
        alignas(64) block_load_rows rows{};  // one block's loads per lane, as the kernel writes them
        // the same per entry, as added to its first and its second particle (core/packed.hpp)
        std::array<particle_load, pair_block> on_i{}, on_j{};
        staged stage_i, stage_j;  // the block's particle data per lane (core/packed.hpp)
        wall_lanes walls;         // the same for a block of wall candidates (wall_block_at)
        double wall_seconds = 0;  // this pass's time in tile_walls
        double ahead_seconds = 0;  // ... and in integrating ahead (close_tile)
        bool moved = false;  // some particle it integrated ahead moved more than skin/2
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
            moved_ahead_ = moved;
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
        for (std::size_t t = 0; t < tiles; ++t) tile_cost_[t] += tile_cost_smoothing * (tile_seconds_[t] - tile_cost_[t]);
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
        auto load_at = [&rows](std::size_t c, std::size_t t) { return vec3(rows[c][t], rows[c + 1][t], rows[c + 2][t]); };
        const std::size_t k_end = std::size_t(row[p1]);
        std::size_t slot = std::size_t(cross_tile_start_[tile]);
        const std::size_t slot_end = std::size_t(cross_tile_start_[tile + 1]);
        for (std::size_t k0 = std::size_t(row[p0]); k0 < k_end; k0 += pair_block) {
            pair_block_at<Track>(fi, se, k0, k_end, dt, scratch);
            const std::size_t count = std::min(pair_block, k_end - k0);
            if constexpr (Record)
                for (std::size_t t = 0; t < count; ++t) pair_force_[k0 + t] = load_at(0, t);
            // the block's crossing entries keep their loads in their slots
            for (; slot < slot_end && std::size_t(cross_entry_[slot]) < k0 + count; ++slot) {
                const std::size_t t = std::size_t(cross_entry_[slot]) - k0;
                const std::size_t d = std::size_t(cross_dest_[slot]);
                cross_force_[d] = load_at(0, t);
                if constexpr (pair_torques) cross_torque_[d] = load_at(6, t);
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
            if constexpr (!pair_torques && has_rotation) P.rot.t[p].setZero();  // frictional walls or bodies add theirs later
        }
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
            if (!integrate_ahead_) return;
            const double a0 = omp_get_wtime();
            const auto [p0, p1] = tile_bounds(t);
            scratch.moved |= kick_drift_.template over<true, true, true>(p0, p1);
            scratch.ahead_seconds += omp_get_wtime() - a0;
        }
    }
    void add_crossing_loads(std::size_t t) {
        const index_t* cp = cross_particles_.data();
        const std::size_t c0 = std::size_t(cross_tile_particles_[t]), c1 = std::size_t(cross_tile_particles_[t + 1]);
        for (std::size_t c = c0; c < c1; ++c) add_cross_loads(std::size_t(cp[c]));
    }

    // Integrating ahead: the pair pass of a step that the same run's next
    // step follows also does that step's opening kick-drift (with this
    // step's closing kick first), tile by tile, once nothing adds to a
    // tile's loads or reads its rows in this evaluation any more
    // (close_tile): on one thread right after the tile, whose loads, rows
    // and state are still in the cache; on several, after the barrier, with
    // the tile's crossing loads, in the same parallel region. The separate
    // pass over all particles goes: on one thread +8 % at 512k and +3.5 %
    // at 128k particles, the same within noise at 8k and 32k (session 8);
    // on two threads +2.3 % at 32k and +2 % at 8k, 128k the same within
    // noise (-0.6 %, 15 pairs; session 9). Body parts add their loads after
    // the pair pass, so scenes with bodies keep the pass. Closing a tile
    // on two threads as soon as the tiles that cross into it were done
    // (per-tile flags) left the rest to the second thread after the
    // barrier: 8k 6 % slower (session 8).
    [[nodiscard]] bool can_integrate_in_pair_pass() const {
        return rows_hold_state && packed_state_ && body_count == 0;
    }
    [[nodiscard]] int pair_threads() const { return parallel_worth(list_.size()) ? omp_get_max_threads() : 1; }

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
                        wall_block_at(walls[w], bc, k0, std::min(ke, k0 + wall_block), dt, lanes);
                    continue;
                }
            }
            wall_contacts_in(walls[w], bc, kb, ke, dt);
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
    void wall_block_at(const boundary::plane& wall, BC& bc, std::size_t k0, std::size_t k1, real dt, wall_lanes& lanes) {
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
        wall_block_kernel(wall, valid, lanes, dt);
        for (std::size_t t = 0; t < valid; ++t) {
            const std::size_t i = std::size_t(lanes.index[t]);
            const vec3 f(lanes.load[0][t], lanes.load[1][t], lanes.load[2][t]);
            bc.force[k0 + t] = f;
            P.f[i] += f;
            if constexpr (pw_friction::has_friction) P.rot.t[i] += vec3(lanes.load[3][t], lanes.load[4][t], lanes.load[5][t]);
            if constexpr (stores_history_v<pw_friction>)
                bc.history[k0 + t] = vec3(lanes.history[0][t], lanes.history[1][t], lanes.history[2][t]);
        }
    }

    // boundary_contact's arithmetic for a wall, over the lanes of a block:
    // branch-free (non-touching lanes are computed with an overlap of zero
    // and masked), with the plain v3 so that it vectorises.
    [[gnu::noinline]] void wall_block_kernel(const boundary::plane& wall, std::size_t valid, wall_lanes& lanes, real dt) const {
        const auto& s = lanes.particle;
        const v3 n = to_v3(wall.normal), v_b = to_v3(wall.velocity), p = to_v3(wall.point);
        const real nx = n.x_, ny = n.y_, nz = n.z_;
        const auto law_k = law;
        const auto friction_k = friction_pw;
        auto& h_rows = lanes.history;
        auto& load = lanes.load;
        #pragma omp simd
        for (std::size_t t = 0; t < wall_block; ++t) {
            const v3 x{s.row[srow::x][t], s.row[srow::y][t], s.row[srow::z][t]};
            const real r = s.row[srow::r][t], m = s.row[srow::m][t];
            const real dist = (x - p).dot(n);  // plane::distance
            const bool touch = (t < valid) & (dist < r);
            const real xi = touch ? r - dist : real(0);
            [[maybe_unused]] const real a = dist;  // arm from the centre to the contact point on the surface
            v3 v_rel = v3{s.row[srow::vx][t], s.row[srow::vy][t], s.row[srow::vz][t]} - v_b;
            if constexpr (pw_friction::has_friction) {
                const v3 w{s.row[srow::wx][t], s.row[srow::wy][t], s.row[srow::wz][t]};
                v_rel -= a * w.cross(n);
            }
            const real vn = v_rel.dot(n);
            const normal_force fn = law_k.normal(xi, -vn, r, m);
            v3 force = fn.total * n;
            if constexpr (pw_friction::has_friction) {
                const basic_contact_frame<v3> frame{v3{nx, ny, nz}, xi, r, m};  // in place: a v3 copied in stops the vectoriser
                const v3 vt = v_rel - vn * n;
                kernel_state_t<wall_history_type> h{};
                if constexpr (stores_history_v<pw_friction>) h = {h_rows[0][t], h_rows[1][t], h_rows[2][t]};
                const v3 ft = friction_k.tangential(fn, frame, vt, dt, h);
                force += ft;
                if constexpr (stores_history_v<pw_friction>) {
                    const v3 hk = tellin::select(touch, h, v3{});
                    h_rows[0][t] = hk.x_;
                    h_rows[1][t] = hk.y_;
                    h_rows[2][t] = hk.z_;
                }
                const v3 tq = masked(touch, -a * n.cross(ft));
                load[3][t] = tq.x_;
                load[4][t] = tq.y_;
                load[5][t] = tq.z_;
            }
            const v3 f = masked(touch, force);
            load[0][t] = f.x_;
            load[1][t] = f.y_;
            load[2][t] = f.z_;
        }
    }

    // Loads of the entries whose second particle p lies in a later tile than
    // the first, in list order: [cross_row_[p], cross_row_[p + 1]) of the
    // crossing loads, which the tiles wrote in this order. (Kept in slot
    // order, this pass read them scattered; 5 % of a 32k step on 2 threads.)
    void add_cross_loads(std::size_t p) {
        auto& P = particles;
        const std::size_t s0 = std::size_t(cross_row_[p]), s1 = std::size_t(cross_row_[p + 1]);
        v3 f = load_v3(P.f.data(), p);
        for (std::size_t s = s0; s < s1; ++s) f -= load_v3(cross_force_.data(), s);
        store_v3(P.f.data(), p, f);
        if constexpr (pair_torques) {
            v3 t = load_v3(P.rot.t.data(), p);
            for (std::size_t s = s0; s < s1; ++s) t += load_v3(cross_torque_.data(), s);
            store_v3(P.rot.t.data(), p, t);
        }
    }

    // The entries whose second particle lies in a later tile than the first
    // ("crossing" entries) leave their loads in slots numbered in list
    // order: tile t's from cross_tile_start_[t], entry cross_entry_[slot].
    // For each owned particle p, the crossing entries where it is second,
    // in list order (the transpose is ordered), are the positions
    // [cross_row_[p], cross_row_[p + 1]) of the crossing loads; slot s's
    // load goes to position cross_dest_[s].
    void build_cross_entries() {
        const std::size_t n = particles.local_count();
        cross_row_.assign(n + 1, 0);
        cross_dest_.clear();
        cross_particles_.clear();
        const std::size_t tile = tile_size(n), tiles = (n + tile - 1) / tile;
        cross_tile_particles_.assign(tiles + 1, 0);
        if (list_.row().size() < n + 1) return;  // no list yet (a checkpoint before the first step)
        const auto* fi = list_.first().data();
        const auto* se = list_.second().data();
        const auto* row = list_.row().data();
        const auto* trow = list_.transpose_row().data();
        const auto* tent = list_.transpose_entries().data();
        // An entry crosses when its second particle lies beyond its first's
        // tile (second > first always): compared with the tile's bounds, not
        // by dividing indices by the tile size (a 64-bit division per entry
        // and pass was most of this function's 8 ms at 128k particles).
        assign_with_headroom(cross_slot_, list_.size(), 0);
        cross_tile_start_.assign(tiles + 1, 0);
        cross_entry_.clear();
        for (std::size_t t = 0; t < tiles; ++t) {
            cross_tile_start_[t] = index_t(cross_entry_.size());
            const std::size_t p_end = std::min(n, (t + 1) * tile);
            const std::size_t k1 = std::size_t(row[p_end]);
            for (std::size_t k = std::size_t(row[t * tile]); k < k1; ++k)
                if (std::size_t(se[k]) >= p_end) {
                    cross_slot_[k] = index_t(cross_entry_.size());
                    cross_entry_.push_back(index_t(k));
                }
        }
        const auto slot = index_t(cross_entry_.size());
        cross_tile_start_[tiles] = slot;
        assign_with_headroom(cross_force_, std::size_t(slot), vec3::Zero());
        if constexpr (pair_torques) assign_with_headroom(cross_torque_, std::size_t(slot), vec3::Zero());
        // as second particle p: the entry crosses when its first lies before p's tile
        auto tile_begin = [tile](std::size_t p) { return p - p % tile; };
        for (std::size_t p = 0; p < n; ++p) {
            const std::size_t p_begin = tile_begin(p);
            index_t c = 0;
            for (index_t s = trow[p]; s < trow[p + 1]; ++s) c += std::size_t(fi[std::size_t(tent[s])]) < p_begin;
            cross_row_[p + 1] = cross_row_[p] + c;
            if (c > 0) cross_particles_.push_back(index_t(p));
        }
        cross_tile_particles_[tiles] = index_t(cross_particles_.size());
        for (std::size_t t = 0; t < tiles; ++t)
            cross_tile_particles_[t] = index_t(std::lower_bound(cross_particles_.begin(), cross_particles_.end(), index_t(t * tile)) - cross_particles_.begin());
        cross_dest_.resize(std::size_t(slot));
        for (std::size_t c = 0; c < cross_particles_.size(); ++c) {
            const auto p = std::size_t(cross_particles_[c]);
            const std::size_t p_begin = tile_begin(p);
            index_t o = cross_row_[p];
            for (index_t s = trow[p]; s < trow[p + 1]; ++s)
                if (const auto k = std::size_t(tent[s]); std::size_t(fi[k]) < p_begin) cross_dest_[std::size_t(cross_slot_[k])] = o++;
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
    // prefetcher alone left the kernel waiting for it: at 512k particles
    // +5.5 % on one thread, at 128k +3.7 % / +2.3 % on one / two threads
    // (paired, session 9; one block ahead +4.6 %, three +2.6 % at 512k).
    // In a bed whose histories fit (32k: 2.8 MB) the prefetches only cost
    // instructions (-0.5 % / -1.5 %), so they are made above
    // history_prefetch_bytes of histories (32k: 2.8 MB, 128k: 11 MB).
    static constexpr std::size_t history_ahead_blocks = 2;
    static constexpr std::size_t history_prefetch_bytes = std::size_t(8) << 20;
    [[nodiscard]] bool prefetches_history() const {
        return list_.size() * sizeof(pair_history_type) > history_prefetch_bytes;
    }
    TELLIN_INLINE static void prefetch_history(const pair_history_type* h) {
        const char* bytes = reinterpret_cast<const char*>(h);
        for (std::size_t b = 0; b < pair_block * sizeof(pair_history_type); b += 64) __builtin_prefetch(bytes + b, 1, 3);
    }

    // One block of pair_block list entries; lanes >= valid are padding.
    // Written without data-dependent branches (selects instead) and with the
    // plain v3 vector so that the loop vectorises (the particle data come
    // staged per lane, core/packed.hpp); the law and friction policies are
    // inlined into it. Not inlined
    // itself, so that full blocks and the padded tail run the same code.
    template <bool Track>
    [[gnu::noinline]] void pair_block_kernel(const index_t* __restrict fi, const index_t* __restrict se,
                                             const staged& __restrict si, const staged& __restrict sj,
                                             std::size_t valid, pair_outputs out, real dt) const {
        using state = kernel_state_t<pair_history_type>;
        auto pos = [](const staged& s, std::size_t t) { return v3{s.row[srow::x][t], s.row[srow::y][t], s.row[srow::z][t]}; };
        auto vel = [](const staged& s, std::size_t t) { return v3{s.row[srow::vx][t], s.row[srow::vy][t], s.row[srow::vz][t]}; };
        [[maybe_unused]] auto spin = [](const staged& s, std::size_t t) {
            if constexpr (pair_torques) return v3{s.row[srow::wx][t], s.row[srow::wy][t], s.row[srow::wz][t]};
            else return v3{};
        };
        auto& rows = *out.rows;
        auto put = [&rows](std::size_t c, std::size_t t, const v3& u) {
            rows[c][t] = u.x_;
            rows[c + 1][t] = u.y_;
            rows[c + 2][t] = u.z_;
        };
        // local copies: the stores below cannot change them, so the laws'
        // constants (E* = E / (1 - nu^2), a division) leave the loop
        const auto law_k = law;
        const auto friction_k = friction_pp;
        #pragma omp simd
        for (std::size_t t = 0; t < pair_block; ++t) {
            [[maybe_unused]] const std::size_t i = std::size_t(fi[t]), j = std::size_t(se[t]);
            const v3 d = pos(si, t) - pos(sj, t);
            const real ri = si.row[srow::r][t], rj = sj.row[srow::r][t];
            const real rsum = ri + rj;
            const real dist2 = d.squaredNorm();
            const bool touch = (t < valid) & (dist2 < rsum * rsum);
            const real dist = touch ? std::sqrt(dist2) : rsum;  // padding lanes have i = j, dist2 = 0
            const real xi = rsum - dist;  // 0 where not touching
            const real r_eff = ri * rj / rsum;  // its own division: off the sqrt chain
            const real mi = si.row[srow::m][t], mj = sj.row[srow::m][t];
            const real m_eff = mi * mj / (mi + mj);
            // built in place: copying a v3 into it stops the vectoriser
            const basic_contact_frame<v3> frame{d * (1 / dist), xi, r_eff, m_eff};
            const v3& n = frame.n;
            v3 v_rel = vel(si, t) - vel(sj, t);
            [[maybe_unused]] const real ai = ri - real(0.5) * xi;
            [[maybe_unused]] const real aj = rj - real(0.5) * xi;
            if constexpr (pair_torques) v_rel -= (ai * spin(si, t) + aj * spin(sj, t)).cross(n);
            const real vn = v_rel.dot(n);
            const normal_force fn = law_k.normal(xi, -vn, r_eff, m_eff);
            v3 force = fn.total * n;
            [[maybe_unused]] v3 v_e{};
            if constexpr (Track) {
                v_e = to_v3(energy_velocity(i) - energy_velocity(j));
                if constexpr (pair_torques) v_e -= (ai * to_v3(energy_spin(i)) + aj * to_v3(energy_spin(j))).cross(n);
                out.energy[t][0] = touch ? (fn.total - fn.elastic) * (-v_e.dot(n)) * dt : real(0);
            }
            if constexpr (pp_friction::has_friction) {
                const v3 vt = v_rel - vn * n;
                state h = load_v3(out.history, t);
                const v3 ft = friction_k.tangential(fn, frame, vt, dt, h);
                force += ft;
                store_v3(out.history, t, tellin::select(touch, h, state{}));
                if constexpr (Track) {
                    out.energy[t][1] = touch ? -ft.dot(v_e) * dt : real(0);
                    out.energy[t][2] = touch ? tangential_energy(fn, h) : real(0);
                }
                const v3 c = n.cross(ft);
                put(3, t, masked(touch, -ai * c));
                put(6, t, masked(touch, -aj * c));
            }
            put(0, t, masked(touch, force));
        }
    }

    // Position and velocities of particle i that the contact laws see, in a
    // force evaluation: the packed rows hold them then (pack_kernel_particles
    // or integrate_begin), and within a run the store's copy may lag.
    [[nodiscard]] TELLIN_INLINE vec3 contact_position(std::size_t i) const {
        return to_vec3(packed_position(kernel_particles_.data(), i));
    }
    [[nodiscard]] TELLIN_INLINE vec3 contact_velocity(std::size_t i) const {
        return to_vec3(packed_velocity(kernel_particles_.data(), i));
    }
    [[nodiscard]] TELLIN_INLINE vec3 contact_spin(std::size_t i) const {
        if constexpr (pair_torques) return to_vec3(packed_spin(kernel_particles_.data(), i));
        else return force_w_[i];  // the store is current then (rows_hold_state)
    }

    // Contact of particle i with a boundary surface: n from the surface to
    // the particle centre, dist the centre's distance, v_b the boundary
    // velocity at the contact point. Adds the load to particle i and returns
    // the force on the particle.
    template <class Friction, class H>
    vec3 boundary_contact(const Friction& fr, std::size_t i, const vec3& n, real dist, const vec3& v_b, real dt, H& hist,
                          const vec3& v_prescribed, std::array<real, 4>* e) {
        auto& P = particles;
        const real xi = P.radius[i] - dist;
        [[maybe_unused]] const real a = dist;  // arm from the centre to the contact point on the surface
        vec3 v_rel = contact_velocity(i) - v_b;
        if constexpr (has_rotation) v_rel -= a * contact_spin(i).cross(n);
        const real vn = v_rel.dot(n);
        const normal_force fn = law.normal(xi, -vn, P.radius[i], P.mass[i]);
        vec3 force = fn.total * n;
        [[maybe_unused]] vec3 v_e = vec3::Zero();
        if (e) {
            v_e = energy_velocity(i) - v_b;
            if constexpr (has_rotation) v_e -= a * energy_spin(i).cross(n);
            *e = {(fn.total - fn.elastic) * (-v_e.dot(n)) * dt, 0, 0, 0};
        }
        if constexpr (Friction::has_friction) {
            const vec3 vt = v_rel - vn * n;
            const vec3 ft = fr.tangential(fn, contact_frame{n, xi, P.radius[i], P.mass[i]}, vt, dt, hist);
            force += ft;
            if (e) {
                (*e)[1] = -ft.dot(v_e) * dt;
                (*e)[2] = tangential_energy(fn, hist);
            }
            P.rot.t[i] -= a * n.cross(ft);
        }
        if (e) (*e)[3] = force.dot(v_prescribed) * dt;
        P.f[i] += force;
        return force;
    }

    // Wall contacts [kb, ke) of bc (the candidates of one tile, tile_walls).
    template <class BC>
    void wall_contacts_in(const boundary::plane& wall, BC& bc, std::size_t kb, std::size_t ke, real dt) {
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
            bc.force[k] = boundary_contact(friction_pw, i, wall.normal, dist, wall.velocity, dt, bc.history[k],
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
        #pragma omp parallel for schedule(static) if (parallel_worth_contacts(m))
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
    std::vector<boundary_contacts<wall_history_type>> wall_contacts_;
    std::vector<vec3> wall_ref_;
    std::tuple<typename body_state_of<Bodies>::contacts...> body_contacts_;
    std::tuple<typename body_state_of<Bodies>::refs...> part_refs_;
    std::vector<char> flags_;
    std::vector<quad> kernel_particles_;  // pack_kernel_particles
    bool packed_current_ = false;         // kernel_particles_ holds this step's values
    bool packed_state_ = false;  // ... and the current x, v, w, which the next fused step reads there
    bool store_lags_ = false;    // the store's x, v, w are behind the packed rows (sync_store)
    bool integrate_ahead_ = false;   // this pair pass integrates ahead (can_integrate_in_pair_pass)
    bool integrated_ahead_ = false;  // ... and has: the next integrate_begin skips the particles
    bool moved_ahead_ = false;       // some particle it integrated moved more than skin/2
    double ahead_seconds_ = 0;       // its time in integrating (a thread average)
    kick_drift kick_drift_{};
    parallel::chunk_queue tile_queue_, cross_queue_, particle_queue_;
    // Each thread's share of the tiles (pair pass) and of the same particles
    // (integration), balanced by the tiles' smoothed times: a thread keeps
    // its particles in its own caches from pass to pass.
    std::vector<double> tile_cost_, tile_seconds_;
    std::vector<std::size_t> tile_shares_, tile_cut_;
    std::vector<tile_scratch> scratch_;  // per thread
    saved_histories saved_;              // save_histories, reused by every rebuild
    history_sort_workspace history_sort_;  // the same for its sorts by id
    neighbor::morton_workspace morton_;  // the same for the spatial sort
    std::vector<index_t> cross_row_, cross_dest_, cross_particles_, cross_slot_, cross_tile_start_, cross_entry_,
        cross_tile_particles_;  // build_cross_entries
    std::vector<vec3> cross_force_, cross_torque_;  // loads of the crossing entries, in cross_row_ order
    std::size_t part_selections_ = 0;
    bool ready_ = false;
    inline static const typename contact_history<wall_history_type>::saved_set no_saved_walls_{};
    inline static const typename contact_history<body_history_type>::saved_set no_saved_parts_{};
};

/// The same scene with friction policy F for the medium (particle-particle
/// and particle-body); the walls keep theirs, as in the paper's mu = 0 cases.
template <class Scene, class F>
struct rebind_friction;
template <class L, class PP, class PW, class PB, class I, class Fd, class... B, class F>
struct rebind_friction<scene<contact_model<L, PP, PW, PB>, I, Fd, B...>, F> {
    using type = scene<contact_model<L, F, PW, F>, I, Fd, B...>;
};
template <class Scene, class F>
using rebind_friction_t = typename rebind_friction<Scene, F>::type;

/// The same scene with another integrator.
template <class Scene, class I2>
struct rebind_integrator;
template <class M, class I, class Fd, class... B, class I2>
struct rebind_integrator<scene<M, I, Fd, B...>, I2> {
    using type = scene<M, I2, Fd, B...>;
};
template <class Scene, class I2>
using rebind_integrator_t = typename rebind_integrator<Scene, I2>::type;

template <class Scene>
using pair_state_t = typename Scene::pair_history_type;

}  // namespace tellin
