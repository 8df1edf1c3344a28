#pragma once
// Declared parameters (core/parameters.hpp) in HDF5 outputs: one scalar
// dataset per parameter under /parameters, named by its key, with `units`
// and `help` attributes; the policies' names as attributes of the group.
// Snapshots and checkpoints carry the scene's (write_scene_parameters), so
// a file says which law and values made it; the spellings are the
// executables' (contact.youngs_modulus, contact.mu, contact.wall_mu, ...).
//
//   /parameters                    group; attributes law, particle_particle, particle_wall, particle_body
//   /parameters/contact.<key>      law and particle-particle friction
//   /parameters/contact.wall_<key> particle-wall friction (scenes with walls)
//   /parameters/contact.body_<key> particle-body friction (scenes with bodies)
//   /parameters/scene.dt, scene.skin  the time step (s) and the Verlet skin (m)
#include <tellin/core/parameters.hpp>
#include <tellin/io/hdf5_file.hpp>

#include <fmt/core.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

namespace tellin::io {

inline constexpr const char* parameters_group = "parameters";

/// Every member of p as /parameters/<pattern with {} = its spelling>.
template <class P>
void write_parameters(hdf5_file& f, const P& p, std::string_view pattern) {
    f.require_group(parameters_group);
    for_each_parameter(p, [&](const parameter_info& info, const auto& v) {
        const std::string path =
            std::string(parameters_group) + "/" + fmt::format(fmt::runtime(pattern), info.spelling());
        using V = std::decay_t<decltype(v)>;
        if constexpr (is_described<V>) {  // nested: its members under the key its row gives
            write_parameters(f, v, fmt::format(fmt::runtime(pattern), info.spelling()));
            return;
        } else if constexpr (std::is_same_v<V, bool>) {
            f.write_scalar(path, std::uint8_t(v));
        } else if constexpr (std::is_arithmetic_v<V>) {
            f.write_scalar(path, double(v));
        } else {
            return;  // text (paths, lists) is in the run's TOML, not here
        }
        f.write_attribute(path, "units", std::string(info.unit.empty() ? "1" : info.unit));
        f.write_attribute(path, "help", std::string(info.help));
    });
}

/// The scene's contact law and friction parameters, and its policies' names
/// (a scene-like type without a contact model, such as a replayed frame,
/// writes none).
template <class Scene>
void write_scene_parameters(hdf5_file& f, const Scene& s) {
    if constexpr (requires {
                      typename Scene::law_type;
                      typename Scene::pp_friction;
                      s.law.params;
                      s.friction_pp.params;
                  }) {
        f.require_group(parameters_group);
        f.write_attribute(parameters_group, "law", std::string(Scene::law_type::name));
        if constexpr (requires {
                          s.config.dt;
                          s.config.skin;
                      }) {  // the step's own settings
            const std::string g(parameters_group);
            f.write_scalar(g + "/scene.dt", double(s.config.dt));
            f.write_attribute(g + "/scene.dt", "units", std::string("s"));
            f.write_scalar(g + "/scene.skin", double(s.config.skin));
            f.write_attribute(g + "/scene.skin", "units", std::string("m"));
        }
        f.write_attribute(parameters_group, "particle_particle", std::string(Scene::pp_friction::name));
        write_parameters(f, s.law.params, "contact.{}");
        write_parameters(f, s.friction_pp.params, "contact.{}");
        if constexpr (Scene::has_walls) {
            f.write_attribute(parameters_group, "particle_wall", std::string(Scene::pw_friction::name));
            write_parameters(f, s.friction_pw.params, "contact.wall_{}");
        }
        if constexpr (Scene::body_count > 0) {
            f.write_attribute(parameters_group, "particle_body", std::string(Scene::pb_friction::name));
            write_parameters(f, s.friction_pb.params, "contact.body_{}");
        }
    }
}

}  // namespace tellin::io
