#pragma once
// The contact response: the one place that turns a contact's geometry and
// relative velocity into its force (paper eqs. 2.1-2.5). The pair kernel,
// the wall kernel and the scalar boundary path (bodies, and walls while the
// energy budget is tracked) all call it, so a contact law or friction policy
// is applied the same way to every interaction class, as LAMMPS's granular
// models serve pairs and walls alike.
//
// V is the vector type: Eigen's vec3 in serial code, the kernels' basic_v3
// over real or a SIMD batch (core/v3.hpp, core/simd.hpp); the function is
// branch-free and inlined into the kernels. The operations and their order are those of the kernels
// before they shared it, so results are bit-identical (no FMA contraction,
// see CMakeLists.txt).
//
// Conventions: n is the unit normal from the partner (particle j or the
// boundary) towards particle i; the overlap xi > 0 when touching; v_rel is
// the velocity of i's surface relative to the partner's at the contact
// point (surface_velocity); the force returned acts on i.
#include <tellin/contact/concepts.hpp>
#include <tellin/core/v3.hpp>

#include <array>

#include <type_traits>

namespace tellin {

/// Relative velocity of i's surface at a particle-particle contact point:
/// v_rel = v_i - v_j - (a_i w_i + a_j w_j) x n, with a_i, a_j the distances
/// from the centres to the contact point.
template <class V>
TELLIN_INLINE V surface_velocity(const V& v_i_minus_v_j, const scalar_of_t<V>& a_i, const V& w_i,
                                 const scalar_of_t<V>& a_j, const V& w_j, const V& n) {
    return v_i_minus_v_j - (a_i * w_i + a_j * w_j).cross(n);
}
/// The same against a boundary: v_rel = v_i - v_b - a w_i x n, with a the
/// distance from i's centre to the surface.
template <class V>
TELLIN_INLINE V surface_velocity(const V& v_i_minus_v_b, const scalar_of_t<V>& a, const V& w_i, const V& n) {
    return v_i_minus_v_b - a * w_i.cross(n);
}

/// Normal law and friction of one contact: returns the force on i and
/// gives the law's terms (fn) and the tangential force alone (ft, left as
/// it is without friction) for torques and the energy budget. `history`
/// is the friction's per-contact state (its kernel form inside kernels),
/// updated in place. Non-touching contacts may be evaluated with xi = 0
/// and masked by the caller.
///
template <class Law, class Friction, class V, class H>
TELLIN_INLINE V contact_response(const Law& law, [[maybe_unused]] const Friction& friction,
                                 const basic_contact_frame<V>& c, const V& v_rel, [[maybe_unused]] real dt,
                                 [[maybe_unused]] H& history, basic_normal_force<scalar_of_t<V>>& fn,
                                 [[maybe_unused]] V& ft) {
    const scalar_of_t<V> vn = v_rel.dot(c.n);
    fn = law.normal(c.overlap, -vn, c.r_eff, c.m_eff);
    V force = fn.total * c.n;
    if constexpr (Friction::has_friction) {
        const V vt = v_rel - vn * c.n;
        ft = friction.tangential(fn, c, vt, dt, history);
        force += ft;
    }
    return force;
}

/// Torque of the tangential force F_t (on i) about the centre of a sphere
/// whose contact point lies `arm` from it: -arm n x F_t. For particle i the
/// point lies along -n; for particle j along +n under -F_t, which gives the
/// same expression with j's arm; for a boundary contact arm = dist.
template <class V>
TELLIN_INLINE V contact_torque(const scalar_of_t<V>& arm, const V& n, const V& ft) {
    return -arm * n.cross(ft);
}

/// Elastic energy stored in a contact's tangential spring, k_t |delta|^2 / 2
/// (for the energy budget; zero for histories that are not a spring).
template <class H>
TELLIN_INLINE real tangential_spring_energy(real tangential_stiffness, const H& h) {
    if constexpr (std::is_same_v<H, vec3> || std::is_same_v<H, v3>)
        return real(0.5) * tangential_stiffness * h.squaredNorm();
    else
        return 0;
}

/// The energy budget's terms of one contact (scene/energy.hpp), its powers
/// sampled with v_e, the relative velocity at the contact point at the
/// force's time: {dissipated normal work (F_n - F_el) xi_dot dt, tangential
/// work -F_t . v_e dt, stored tangential energy}; zeros where it does not
/// touch, and without friction no tangential terms. One contact at a time
/// (the kernels sample the budget with S = real).
template <class Friction, class V, class H>
TELLIN_INLINE std::array<real, 3> contact_energy_terms(bool touch, const basic_normal_force<real>& fn, const V& ft,
                                                       const V& v_e, const V& n, const H& history, real dt) {
    std::array<real, 3> e{touch ? (fn.total - fn.elastic) * (-v_e.dot(n)) * dt : real(0), 0, 0};
    if constexpr (Friction::has_friction) {
        e[1] = touch ? -ft.dot(v_e) * dt : real(0);
        e[2] = touch ? tangential_spring_energy(fn.tangential_stiffness, history) : real(0);
    }
    return e;
}

}  // namespace tellin
