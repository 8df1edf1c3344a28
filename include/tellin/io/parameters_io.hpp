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
//
// A scenario's own declared configuration is written the same way
// (write_parameters(f, config, "{}")): numbers and switches as datasets,
// text parameters as attributes of /parameters named by their key.
#include <tellin/core/parameters.hpp>
#include <tellin/io/hdf5_file.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

namespace tellin::io {

inline constexpr const char* parameters_group = "parameters";

/// One value as the dataset /parameters/<key> with its unit and help.
inline void write_parameter(hdf5_file& f, const std::string& key, auto value, std::string_view unit,
                            std::string_view help = {}) {
    const std::string path = std::string(parameters_group) + "/" + key;
    f.write_scalar(path, value);
    f.write_attribute(path, "units", std::string(unit.empty() ? "1" : unit));
    if (!help.empty()) f.write_attribute(path, "help", std::string(help));
}

/// Every member of p as /parameters/<parameter_key(pattern, its row)>.
template <class P>
void write_parameters(hdf5_file& f, const P& p, std::string_view pattern) {
    f.require_group(parameters_group);
    for_each_parameter(p, [&](const parameter_info& info, const auto& v) {
        const std::string key = parameter_key(pattern, info);
        using V = std::decay_t<decltype(v)>;
        if constexpr (is_described<V>)  // nested: its members under the key its row gives
            write_parameters(f, v, key);
        else if constexpr (std::is_same_v<V, bool>)
            write_parameter(f, key, std::uint8_t(v), info.unit, info.help);
        else if constexpr (std::is_arithmetic_v<V>)
            write_parameter(f, key, double(v), info.unit, info.help);
        else if constexpr (std::is_convertible_v<const V&, std::string>)  // text (a preset, a path, a list)
            f.write_attribute(parameters_group, key, std::string(v));
    });
}

/// A part for io::write_checkpoint that records a declared configuration
/// under /parameters, as write_parameters does. Descriptive only: nothing is
/// read back (a resumed run is configured from its options), and reading a
/// checkpoint with or without it is the same.
///
///   const io::parameters_part described{config};
///   io::write_checkpoint(s, path, tag, described, record);
template <class P>
struct parameters_part {
    const P& parameters;
    std::string_view pattern = "{}";

    template <class Archive>
    void serialize(Archive& ar) const {
        if constexpr (requires { write_parameters(ar.file(), parameters, pattern); })  // a writer
            write_parameters(ar.file(), parameters, pattern);
    }
};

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
            write_parameter(f, "scene.dt", double(s.config.dt), "s");
            write_parameter(f, "scene.skin", double(s.config.skin), "m");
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
