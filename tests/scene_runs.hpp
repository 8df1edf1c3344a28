#pragma once
// What the scene tests share: a small bed dropped into a box, and a scene's
// state by particle id, to compare runs whose stores hold the particles in
// different orders (threads, sum orders, shuffled stores, checkpoints).
#include <tellin/boundary/container.hpp>
#include <tellin/core/types.hpp>
#include <tellin/particles/insertion.hpp>

#include <cstddef>
#include <tuple>
#include <vector>

namespace tellin::test {

/// n polydisperse spheres at random in a 6 x 6 x 20 mm box (a boundary::box
/// container's walls, or the planes of one), to be dropped.
template <class Scene>
void small_bed(Scene& s, std::size_t n, std::uint64_t seed = 3) {
    const aabb box{vec3::Zero(), vec3(6e-3, 6e-3, 20e-3)};
    s.config.domain = {vec3(-1e-3, -1e-3, -1e-3), vec3(7e-3, 7e-3, 25e-3)};
    if constexpr (Scene::container_type::has_walls && requires { s.walls.place(box); })
        s.walls.place(box);  // a boundary::box container
    else
        s.walls = boundary::box_container(box);  // boundary::planes
    polydisperse_spheres gen({.seed = seed});
    insert_random(s.particles, gen, box, n);
}

/// Positions, velocities and spins by id ([0, n), [n, 2n), [2n, 3n) for the
/// ids below next_id; removed ids stay zero), then the first body's
/// coordinate, speed and axial force if the scene has bodies.
template <class Scene>
std::vector<vec3> state_by_id(const Scene& s) {
    const auto n = std::size_t(s.particles.next_id());
    std::vector<vec3> out(3 * n, vec3::Zero());
    for (std::size_t i = 0; i < s.particles.local_count(); ++i) {
        const auto id = std::size_t(s.particles.id[i]);
        out[id] = s.particles.x[i];
        out[n + id] = s.particles.v[i];
        out[2 * n + id] = s.particles.rot.w[i];
    }
    if constexpr (Scene::body_count > 0) {
        const auto& b = std::get<0>(s.bodies);
        out.push_back(vec3(b.s, b.s_dot, b.axial_force));
    }
    return out;
}

}  // namespace tellin::test
