#pragma once
// Mindlin-type tangential spring with viscous damping and a Coulomb cap
// (paper eqs. 2.3-2.5):
//
//   F_t^el  = -k_t delta,   k_t = (4/3) E* sqrt(R_eff xi)     (from the normal law)
//   F_t^dis = -gamma_t delta_dot,  gamma_t = gamma_n            (eq. 2.5)
//   |F_t| <= mu F_n                                              (eq. 2.3)
//
// delta is the accumulated relative tangential displacement at the contact
// point (the per-contact history). Each step it is first rotated into the
// current tangent plane (projection onto the plane, length kept), then
// incremented by v_t dt. When the trial force exceeds the cap the force is
// set to mu F_n along the trial direction and the spring is truncated so that
// spring + damping equals the capped force:
//   delta = -(F_t + gamma_t v_t) / k_t          (as MercuryDPM does).
#include <tellin/contact/concepts.hpp>
#include <tellin/core/error.hpp>

#include <cmath>

namespace tellin::plugins {

struct mindlin_coulomb {
    static constexpr const char* name = "mindlin_coulomb";
    static constexpr bool has_friction = true;
    using history_type = vec3;  // delta (m); zero = fresh contact
    struct parameters {
        real friction_coefficient = 0.4;  // mu
    };
    parameters params{};

    mindlin_coulomb() = default;
    explicit mindlin_coulomb(const parameters& p) : params(p) { validate(); }
    void validate() const { require_non_negative("friction_coefficient (mu)", params.friction_coefficient); }

    vec3 tangential(const normal_force& fn, const contact_frame& c, const vec3& v_t, real dt,
                    vec3& delta) const {
        const real len2 = delta.squaredNorm();
        if (len2 > 0) {
            delta -= delta.dot(c.n) * c.n;
            const real proj2 = delta.squaredNorm();
            if (proj2 > 0) delta *= std::sqrt(len2 / proj2);
        }
        delta += v_t * dt;
        const real kt = fn.tangential_stiffness;
        const real gt = fn.damping;
        vec3 ft = -kt * delta - gt * v_t;
        const real cap = params.friction_coefficient * fn.total;
        const real ft2 = ft.squaredNorm();
        if (ft2 > cap * cap) {
            ft *= (ft2 > 0 ? cap / std::sqrt(ft2) : real(0));
            delta = kt > 0 ? vec3(-(ft + gt * v_t) / kt) : vec3::Zero();
        }
        return ft;
    }
};

static_assert(FrictionLaw<mindlin_coulomb>);

}  // namespace tellin::plugins
