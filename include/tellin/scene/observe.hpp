#pragma once
// What a scene lets one observe of its state: energies, the energy budget's
// sum, and visitors over the touching pairs and the boundary contacts.
// A base of tellin::scene (CRTP), so that these read as members
// (kinetic_energy(), for_each_pair_contact(f)) and live apart from the
// step.
//
// On a scene split across processes the energies and the contact count are
// of the whole system: collective calls (every process makes them), each
// pair across two processes counted once. In id order they are exact sums
// (core/exact_sum.hpp), the same bits for any split and store order.
#include <tellin/core/error.hpp>
#include <tellin/core/exact_sum.hpp>
#include <tellin/core/types.hpp>

#include <array>
#include <cstddef>
#include <tuple>

namespace tellin {

template <class Scene>
class scene_observers {
public:
    [[nodiscard]] real kinetic_energy() const {
        const auto& s = self();
        return summed([&](auto& e) {
            for (std::size_t i = 0; i < s.particles.local_count(); ++i) {
                e += real(0.5) * s.particles.mass[i] * s.particles.v[i].squaredNorm();
                if constexpr (Scene::has_rotation)  // a fixed particle (zero inverse inertia) does not turn
                    if (s.particles.rot.inv_inertia[i] > 0)
                        e += real(0.5) * s.particles.rot.w[i].squaredNorm() / s.particles.rot.inv_inertia[i];
            }
        });
    }
    /// Potential energy in the field, -m g . x (zero without a field).
    [[nodiscard]] real potential_energy() const {
        const auto& s = self();
        return summed([&](auto& e) {
            if constexpr (Scene::field_type::active)
                for (std::size_t i = 0; i < s.particles.local_count(); ++i)
                    e -= s.particles.mass[i] * s.field.acceleration().dot(s.particles.x[i]);
        });
    }
    /// Normal elastic energy stored in all contacts.
    [[nodiscard]] real elastic_energy() const {
        const auto& s = self();
        const auto& x = s.particles.x;
        const auto& r = s.particles.radius;
        const auto& m = s.particles.mass;
        const auto& list = s.neighbor_list();
        return summed([&](auto& e) {
            for (std::size_t k = 0; k < list.size(); ++k) {
                if (!s.counts_pair(k)) continue;
                const auto i = list.first()[k], j = list.second()[k];
                const real xi = r[i] + r[j] - (x[i] - x[j]).norm();
                if (xi > 0) e += s.law.elastic_energy(xi, r[i] * r[j] / (r[i] + r[j]), m[i] * m[j] / (m[i] + m[j]));
            }
            if constexpr (Scene::has_walls)
                for (std::size_t w = 0; w < s.walls.size(); ++w)
                    for (auto i : s.wall_contacts()[w].particle) {
                        const real xi = r[i] - s.walls[w].distance(x[i]);
                        if (xi > 0) e += s.law.elastic_energy(xi, r[i], m[i]);
                    }
            s.for_each_part([&](auto& part, auto& bc, auto&) {
                for (auto i : bc.particle) {
                    const real xi =
                        r[i] - part.shape.closest(part.rotation.transpose() * (x[i] - part.origin)).distance;
                    if (xi > 0) e += s.law.elastic_energy(xi, r[i], m[i]);
                }
            });
        });
    }
    /// Kinetic energy of the free coordinates of the bodies.
    [[nodiscard]] real body_kinetic_energy() const {
        const auto& s = self();
        real e = 0;
        std::apply([&](const auto&... b) { ((e += b.free ? real(0.5) * b.mass * b.s_dot * b.s_dot : real(0)), ...); },
                   s.bodies);
        return e;
    }
    /// The conserved sum of the energy budget (see energy_budget).
    [[nodiscard]] real energy_balance() const {
        const auto& s = self();
        return s.kinetic_energy() + s.body_kinetic_energy() + s.potential_energy() + s.elastic_energy() +
               s.energy.tangential_stored + s.energy.dissipated_normal + s.energy.dissipated_tangential -
               s.energy.prescribed_work;
    }

    /// Number of touching particle pairs.
    [[nodiscard]] std::size_t pair_contact_count() const {
        const auto& s = self();
        std::size_t c = 0;
        for (std::size_t k = 0; k < s.neighbor_list().size(); ++k) c += s.touching(k) && s.counts_pair(k);
        return std::size_t(summed([&](auto& e) { e += double(c); }));  // over every process of a split scene
    }

    /// Visit every touching particle pair: f(i, j, contact_point, normal_force, tangential_force).
    /// normal_force is along n (from j to i); forces are those on i, as the
    /// last step applied them. That step must have recorded them
    /// (config.record_pair_forces); throws tellin::error otherwise.
    template <class F>
    void for_each_pair_contact(F&& f) const {
        const auto& s = self();
        const std::vector<vec3>* forces = s.recorded_pair_forces();
        if (!forces)
            throw error(
                "for_each_pair_contact: the last step did not record pair forces; set "
                "config.record_pair_forces = true before the step whose contacts you want");
        s.for_each_touching_pair([&](std::size_t i, std::size_t j, std::size_t k, const vec3& n, real xi) {
            const vec3 fn = (*forces)[k].dot(n) * n;
            f(i, j, vec3(s.particles.x[i] - (s.particles.radius[i] - xi / 2) * n), fn, vec3((*forces)[k] - fn));
        });
    }
    /// Visit every touching particle pair by geometry alone (no forces needed):
    /// f(i, j, list_entry, n from j to i, overlap).
    template <class F>
    void for_each_touching_pair(F&& f) const {
        const auto& s = self();
        const auto& x = s.particles.x;
        const auto& r = s.particles.radius;
        const auto& list = s.neighbor_list();
        for (std::size_t k = 0; k < list.size(); ++k) {
            const auto i = list.first()[k], j = list.second()[k];
            const vec3 d = x[i] - x[j];
            const real dist = d.norm();
            const real xi = r[i] + r[j] - dist;
            if (xi <= 0) continue;
            f(std::size_t(i), std::size_t(j), k, vec3(d / dist), xi);
        }
    }
    /// Whether the last step kept its pair forces (config.record_pair_forces).
    [[nodiscard]] bool pair_forces_recorded() const { return self().recorded_pair_forces() != nullptr; }
    /// Visit every particle-boundary contact: f(i, boundary_index, force_on_particle).
    /// Walls are numbered 0..walls.size()-1, then body parts in order.
    template <class F>
    void for_each_boundary_contact(F&& f) const {
        const auto& s = self();
        std::size_t b = 0;
        for (const auto& bc : s.wall_contacts()) {
            for (std::size_t k = 0; k < bc.size(); ++k)
                if (bc.force[k].squaredNorm() > 0) f(std::size_t(bc.particle[k]), b, bc.force[k]);
            ++b;
        }
        s.for_each_part([&](const auto&, const auto& bc, const auto&) {
            for (std::size_t k = 0; k < bc.size(); ++k)
                if (bc.force[k].squaredNorm() > 0) f(std::size_t(bc.particle[k]), b, bc.force[k]);
            ++b;
        });
    }

private:
    // The sum of the terms that add(e) adds to e (Scene::summed: exact and
    // over all processes in id order).
    template <class Add>
    [[nodiscard]] real summed(Add&& add) const {
        return self().template summed<1>([&](auto& e) { add(e[0]); })[0];
    }
    [[nodiscard]] const Scene& self() const { return static_cast<const Scene&>(*this); }
};

}  // namespace tellin
