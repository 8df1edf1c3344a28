#pragma once
// The scene's walls, defined out of the class (scene/scene.hpp declares
// these members): the walls' candidates of each tile in blocks through
// boundary/wall_kernel.hpp (tile_walls, wall_block_at), with the energy
// budget's terms when it is tracked. The body parts' contacts are the body
// set's (scene/body_set.hpp).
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
        for (std::size_t k0 = kb; k0 < ke; k0 += wall_block) {
            const std::size_t k1 = std::min(ke, k0 + wall_block);
            if (config.track_energy)
                wall_block_at<true>(walls[w], wall_friction(w), bc, k0, k1, dt, lanes);
            else
                wall_block_at<false>(walls[w], wall_friction(w), bc, k0, k1, dt, lanes);
        }
    }
}

template <class Model, class Int, class Field, class Container, class... Bodies>
template <bool Track, class BC>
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
    stage_block(packed_.data(), lanes.index, lanes.particle);
    if constexpr (pw_friction::has_friction && !rows::has_spin)
        for (std::size_t t = 0; t < wall_block; ++t) {
            const vec3 w = contact_spin(std::size_t(lanes.index[t]));
            for (std::size_t c = 0; c < 3; ++c) lanes.spin[c][t] = w[c];
        }
    wall_block_kernel<Track>(law, friction, wall, valid, lanes, dt, energy_sampler{this});
    for (std::size_t t = 0; t < valid; ++t) {
        const std::size_t i = std::size_t(lanes.index[t]);
        const vec3 f(lanes.load[0][t], lanes.load[1][t], lanes.load[2][t]);
        bc.force[k0 + t] = f;
        P.f[i] += f;
        if constexpr (pw_friction::has_friction)
            P.rot.t[i] += vec3(lanes.load[3][t], lanes.load[4][t], lanes.load[5][t]);
        if constexpr (stores_history_v<pw_friction>)
            bc.history[k0 + t] = vec3(lanes.history[0][t], lanes.history[1][t], lanes.history[2][t]);
        if constexpr (Track) bc.energy[k0 + t] = lanes.energy[t];
    }
}

}  // namespace tellin
