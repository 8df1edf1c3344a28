#pragma once
// Body-force fields a scene may include. no_field compiles to nothing.
#include <tellin/core/types.hpp>

#include <concepts>

namespace tellin::field {

/// A uniform body-force field: `active` false compiles its term away.
template <class F>
concept BodyField = requires(const F& f) {
    { F::active } -> std::convertible_to<bool>;
    { f.acceleration() } -> std::same_as<vec3>;
};

struct gravity {
    static constexpr bool active = true;
    vec3 g = vec3(0, 0, -9.81);  // m/s^2
    [[nodiscard]] vec3 acceleration() const { return g; }
};

struct no_field {
    static constexpr bool active = false;
    [[nodiscard]] vec3 acceleration() const { return vec3::Zero(); }
};

}  // namespace tellin::field
