#pragma once
// The scene's walls and body parts, defined out of the class (scene/scene.hpp
// declares these members): the walls' candidates of each tile in blocks
// through boundary/wall_kernel.hpp (tile_walls, wall_block_at) or one by one
// (wall_contacts_in, while the energy budget is tracked), and the contacts
// with each body part (part_pass), all through the one contact response
// (contact/response.hpp; boundary_contact is its scalar form).
#include <tellin/scene/scene.hpp>

#include <algorithm>
#include <cstring>
#include <vector>

namespace tellin {

template <class Model, class Int, class Field, class Container, class... Bodies>
inline void scene<Model, Int, Field, Container, Bodies...>::tile_walls(std::size_t p0, std::size_t p1, real dt,
                                                                       wall_lanes& lanes) {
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

template <class Model, class Int, class Field, class Container, class... Bodies>
template <class BC>
inline void scene<Model, Int, Field, Container, Bodies...>::wall_block_at(const boundary::plane& wall,
                                                                          const pw_friction& friction, BC& bc,
                                                                          std::size_t k0, std::size_t k1, real dt,
                                                                          wall_lanes& lanes) {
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

template <class Model, class Int, class Field, class Container, class... Bodies>
template <class Friction, class H>
inline vec3 scene<Model, Int, Field, Container, Bodies...>::boundary_contact(const Friction& fr, std::size_t i,
                                                                             const vec3& n, real dist, const vec3& v_b,
                                                                             real dt, H& hist, const vec3& v_prescribed,
                                                                             std::array<real, 4>* e) {
    auto& P = particles;
    const real xi = P.radius[i] - dist;
    [[maybe_unused]] const real a = dist;  // arm from the centre to the contact point on the surface
    vec3 v_rel = contact_velocity(i) - v_b;
    if constexpr (has_rotation) v_rel = surface_velocity(v_rel, a, contact_spin(i), n);
    normal_force fn;
    vec3 ft = vec3::Zero();
    const vec3 force = contact_response(law, fr, contact_frame{n, xi, P.radius[i], P.mass[i]}, v_rel, dt, hist, fn, ft);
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

template <class Model, class Int, class Field, class Container, class... Bodies>
template <class BC>
inline void scene<Model, Int, Field, Container, Bodies...>::wall_contacts_in(const boundary::plane& wall,
                                                                             const pw_friction& friction, BC& bc,
                                                                             std::size_t kb, std::size_t ke, real dt) {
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
        bc.force[k] = boundary_contact(friction, i, wall.normal, dist, wall.velocity, dt, bc.history[k], wall.velocity,
                                       track ? &bc.energy[k] : nullptr);
    }
}

template <class Model, class Int, class Field, class Container, class... Bodies>
template <class Part, class BC>
inline void scene<Model, Int, Field, Container, Bodies...>::part_pass(Part& part, BC& bc, real dt) {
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
    if (distribution_) {
        reduce_faces_across(part, bc);
        return;
    }
    for (std::size_t k = 0; k < m; ++k)
        if (bc.face[k] >= 0) {
            part.faces[bc.face[k]].force -= bc.force[k];
            part.faces[bc.face[k]].torque += bc.moment[k];
        }
}

template <class Model, class Int, class Field, class Container, class... Bodies>
template <class Part, class BC>
inline void scene<Model, Int, Field, Container, Bodies...>::reduce_faces_across(Part& part, const BC& bc) {
    // Every process's contacts with the part, on every process, summed in
    // the particles' id order: the order of one process's (sorted by id in
    // id order, rebuild.hpp), so the same bits for any split.
    struct contact_load {
        particle_id id;
        std::int64_t face;
        real f[3], m[3];
    };
    std::vector<char> mine;
    for (std::size_t k = 0; k < bc.size(); ++k) {
        if (bc.face[k] < 0) continue;
        const contact_load c{particles.id[std::size_t(bc.particle[k])],
                             bc.face[k],
                             {bc.force[k].x(), bc.force[k].y(), bc.force[k].z()},
                             {bc.moment[k].x(), bc.moment[k].y(), bc.moment[k].z()}};
        const auto* b = reinterpret_cast<const char*>(&c);
        mine.insert(mine.end(), b, b + sizeof c);
    }
    const std::vector<char> all = distribution_->allgather(mine);
    std::vector<contact_load> loads(all.size() / sizeof(contact_load));
    std::memcpy(loads.data(), all.data(), loads.size() * sizeof(contact_load));
    std::sort(loads.begin(), loads.end(), [](const contact_load& a, const contact_load& b) { return a.id < b.id; });
    for (const auto& c : loads) {
        part.faces[std::size_t(c.face)].force -= vec3(c.f[0], c.f[1], c.f[2]);
        part.faces[std::size_t(c.face)].torque += vec3(c.m[0], c.m[1], c.m[2]);
    }
}

}  // namespace tellin
