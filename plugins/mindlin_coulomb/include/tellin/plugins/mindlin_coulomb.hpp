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
#include <tellin/core/parameters.hpp>

#include <boost/hana/adapt_struct.hpp>

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace tellin::plugins {

struct mindlin_coulomb {
    static constexpr const char* name = "mindlin_coulomb";
    static constexpr bool has_friction = true;
    using history_type = vec3;  // delta (m); zero = fresh contact
    struct parameters {
        real friction_coefficient = 0.4;
        static constexpr std::array info{
            parameter_info{"friction_coefficient", "Coulomb friction coefficient mu (eq. 2.3)", "1", non_negative,
                           "mu"},
        };
    };
    parameters params{};

    mindlin_coulomb() = default;
    explicit mindlin_coulomb(const parameters& p) : params(p) { validate(); }
    void validate() const { check_parameters(params, name); }

    // A template over the vector type V (Eigen's vec3, or the kernels'
    // basic_v3 over real or a SIMD batch) and branch-free (selects only): the
    // kernels evaluate it on a register of contacts at a time.
    template <class V>
    TELLIN_INLINE V tangential(const basic_normal_force<scalar_of_t<V>>& fn, const basic_contact_frame<V>& c,
                               const std::type_identity_t<V>& v_t, real dt, std::type_identity_t<V>& delta) const {
        using S = scalar_of_t<V>;
        // rotate the spring into the current tangent plane, keeping its length
        const S len2 = delta.squaredNorm();
        const V p = delta - delta.dot(c.n) * c.n;
        const S proj2 = p.squaredNorm();
        const auto has_plane_part = proj2 > S(0);
        const S keep = simd::select(has_plane_part, simd::sqrt(len2 / simd::select(has_plane_part, proj2, S(1))), S(0));
        delta = p * keep + v_t * dt;
        const S kt = fn.tangential_stiffness;
        const S gt = fn.damping;
        const V trial = -kt * delta - gt * v_t;
        // no friction without compression: a law that lets the total normal
        // force go tensile (linear_spring_dashpot unclamped, separating) would
        // otherwise give a negative cap, and the scale below would turn F_t around
        const S cap = params.friction_coefficient * simd::max(fn.total, S(0));
        const S ft2 = trial.squaredNorm();
        const auto slip = ft2 > cap * cap;  // implies ft2 > 0
        const S scale = simd::select(slip, cap / simd::sqrt(simd::select(slip, ft2, S(1))), S(1));
        const V ft = trial * scale;
        // truncate the spring so that spring + damping equals the capped force
        const auto stiff = kt > S(0);
        const S inv_kt = simd::select(stiff, S(1) / simd::select(stiff, kt, S(1)), S(0));
        const V truncated = -(ft + gt * v_t) * inv_kt;
        delta = select(slip, truncated, delta);
        return ft;
    }
};

static_assert(FrictionLaw<mindlin_coulomb>);

}  // namespace tellin::plugins

BOOST_HANA_ADAPT_STRUCT(tellin::plugins::mindlin_coulomb::parameters, friction_coefficient);
static_assert(tellin::is_described<tellin::plugins::mindlin_coulomb::parameters>);
