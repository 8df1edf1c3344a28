#pragma once
// The frictional drop scene whose restarts, digests and snapshots the io
// tests check.
#include <tellin/boundary/plane.hpp>
#include <tellin/core/random.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>
#include <tellin/scene/scene.hpp>

#include <cstddef>

namespace tellin::test {

using frictional_scene = scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>>;

/// Walls, domain, time step and law parameters: everything a restarted run
/// sets up again before reading the checkpoint.
inline frictional_scene configured_scene(bool closed_top = false) {
    frictional_scene s;
    s.law = plugins::hertz_viscoelastic({1.0e6, 0.34, 1.63e-5, true});
    s.friction_pp = plugins::mindlin_coulomb({0.4});
    s.friction_pw = plugins::mindlin_coulomb({0.3});
    s.config.dt = 1e-5;
    s.config.skin = 0.1e-3;
    s.config.characteristic_speed = 0.5;
    s.config.domain = {vec3(-1e-3, -1e-3, -1e-3), vec3(10.2e-3, 10.2e-3, 20e-3)};
    s.walls = boundary::box_container({vec3(0, 0, 0), vec3(9.2e-3, 9.2e-3, 15e-3)}, closed_top);
    return s;
}

/// 8 x 8 x 5 polydisperse spheres on a 1.15 mm lattice just above the floor,
/// thrown with random velocities: within a few tens of steps they collide
/// with each other and with the floor and side walls (normal, friction and
/// rolling all active, several list rebuilds with re-sorting).
inline frictional_scene dropped_scene() {
    frictional_scene s = configured_scene();
    rng random(42);
    const real h = 1.15e-3;
    for (int k = 0; k < 5; ++k)
        for (int j = 0; j < 8; ++j)
            for (int i = 0; i < 8; ++i) {
                const vec3 x(0.575e-3 + i * h, 0.575e-3 + j * h, 0.575e-3 + k * h);
                const vec3 v(random.uniform(-0.3, 0.3), random.uniform(-0.3, 0.3), random.uniform(-0.4, 0.1));
                s.particles.add(x, v, random.uniform(0.44e-3, 0.56e-3), 1050.0);
            }
    return s;
}

/// Number of particles whose position, velocity, angular velocity or id
/// differ in any bit (not approximately: exactly).
inline std::size_t mismatches(const frictional_scene& a, const frictional_scene& b) {
    if (a.particles.local_count() != b.particles.local_count()) return std::size_t(-1);
    std::size_t bad = 0;
    for (std::size_t i = 0; i < a.particles.local_count(); ++i) {
        const bool same = a.particles.id[i] == b.particles.id[i] && a.particles.x[i] == b.particles.x[i] &&
                          a.particles.v[i] == b.particles.v[i] && a.particles.rot.w[i] == b.particles.rot.w[i];
        bad += !same;
    }
    return bad;
}

}  // namespace tellin::test
