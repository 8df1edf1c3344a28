#pragma once
// The neutral friction policy: no tangential force, no history, and a scene
// whose interaction classes are all frictionless integrates no rotation.
#include <tellin/contact/concepts.hpp>

namespace tellin::friction {

struct frictionless {
    static constexpr const char* name = "frictionless";
    static constexpr bool has_friction = false;
    using history_type = empty;
    struct parameters {};
    parameters params{};

    vec3 tangential(const normal_force&, const contact_frame&, const vec3&, real, empty&) const {
        return vec3::Zero();
    }
};

}  // namespace tellin::friction
