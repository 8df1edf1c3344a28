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
//
// Two traits say what the scheme's forces see, so that the scene never tests
// an integrator's type:
//   force_velocity_lag  the velocity-dependent forces of an evaluation see
//                       v(t) - lag dt a: 1/2 for velocity Verlet (its
//                       half-step velocity), 0 for a scheme whose forces see
//                       the velocity of their own time. The energy budget
//                       (scene/energy.hpp) undoes the lag with this number.
//   predicts_velocity   the forces see a predicted v + a dt/2 instead of the
//                       stored velocity (velocity_verlet_predictor): the
//                       scene keeps the predicted arrays for such a scheme.
#include <tellin/core/types.hpp>

#include <concepts>

namespace tellin::integrate {

template <class I>
concept Integrator = requires(vec3& x, vec3& v, const vec3& a, real& s, real& sd, real as, real dt) {
    { I::name } -> std::convertible_to<const char*>;
    { I::order } -> std::convertible_to<int>;
    { I::force_velocity_lag } -> std::convertible_to<real>;
    { I::predicts_velocity } -> std::convertible_to<bool>;
    I::begin(x, v, a, dt);
    I::end(v, a, dt);
    I::begin_spin(v, a, dt);
    I::end_spin(v, a, dt);
    I::begin(s, sd, as, dt);
    I::end(sd, as, dt);
};

/// Whether the integrator's velocity-dependent forces see a predicted
/// velocity v + a dt/2 instead of the stored one (velocity_verlet_predictor).
template <Integrator I>
inline constexpr bool predicts_velocity_v = I::predicts_velocity;

/// The lag, in time steps, of the velocity the integrator's forces see.
template <Integrator I>
inline constexpr real force_velocity_lag_v = I::force_velocity_lag;

}  // namespace tellin::integrate
