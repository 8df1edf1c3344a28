#pragma once
// Velocity Verlet whose velocity-dependent forces see a predicted velocity.
//
// Plain velocity Verlet evaluates the viscous term of eq. (2.2) and the
// tangential damping of eq. (2.5) with the half-step velocity v(t + dt/2)
// while the force belongs to t + dt: a lag of dt/2 that makes any damped
// contact first order in dt (docs/verification/work_precision.md). This
// scheme predicts v(t + dt) ~ v(t + dt/2) + a(t) dt/2 for the force
// evaluation only (the integration itself is velocity Verlet), which restores
// second order for damped contacts at the cost of one extra pass over the
// particles and two more arrays (48 bytes per particle).
#include <tellin/integrate/velocity_verlet.hpp>

namespace tellin::integrate {

struct velocity_verlet_predictor : velocity_verlet {
    static constexpr const char* name = "velocity_verlet_predictor";
    static constexpr int order = 2;
    // the forces see the predicted v(t + dt): no lag
    static constexpr real force_velocity_lag = real(0);
    static constexpr bool predicts_velocity = true;
};

static_assert(Integrator<velocity_verlet_predictor>);

}  // namespace tellin::integrate
