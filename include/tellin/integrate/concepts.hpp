#pragma once
// An Integrator advances (x, v) of any element type (vec3 for particles, real
// for a body's free coordinate) around one force evaluation:
//
//   begin(x, v, a, dt)   with a = acceleration from the previous evaluation
//   ... forces are evaluated at the new x (and the velocity begin left) ...
//   end(v, a, dt)        with a = the new acceleration
//
// and spins (w) the same way without a drift. The scene calls these per
// element inside its own parallel loops, so a scheme is a few inline lines.
#include <tellin/core/types.hpp>

#include <concepts>

namespace tellin::integrate {

template <class I>
concept Integrator = requires(vec3& x, vec3& v, const vec3& a, real& s, real& sd, real as, real dt) {
    { I::name } -> std::convertible_to<const char*>;
    { I::order } -> std::convertible_to<int>;
    I::begin(x, v, a, dt);
    I::end(v, a, dt);
    I::begin_spin(v, a, dt);
    I::end_spin(v, a, dt);
    I::begin(s, sd, as, dt);
    I::end(sd, as, dt);
};

/// An integrator may ask that velocity-dependent forces see a predicted
/// velocity v + a dt/2 instead of the stored one (velocity_verlet_predictor).
template <class I>
inline constexpr bool predicts_velocity_v = requires {
    requires I::predicts_velocity;
};

}  // namespace tellin::integrate
