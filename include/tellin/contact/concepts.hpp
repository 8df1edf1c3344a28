#pragma once
// The roles of a contact model.
//
// Both are written over the contact arithmetic's scalar type S (real, or a
// SIMD batch of reals: core/simd.hpp), so that the same code runs one contact
// at a time and a register of contacts at a time (plugin API 2; a law
// written for real only gets a static_assert saying so, scene/model.hpp).
//
// A ContactLaw gives the normal force from the overlap xi, its rate
// xi_dot (> 0 while approaching), the effective radius and effective mass,
// and the coefficients a friction law may reuse (normal damping gamma_n and
// tangential stiffness k_t). It also knows its elastic energy and its
// collision time, which the time-step check and energy budget use.
//
// A FrictionLaw names its per-contact history type (tellin::empty when it has
// none) and computes the tangential force. friction::frictionless is the
// neutral element: no history, no force, no rotation.
#include <tellin/core/simd.hpp>
#include <tellin/core/types.hpp>
#include <tellin/core/v3.hpp>

#include <concepts>

namespace tellin {

/// What a normal law returns for one contact (S = real) or a batch of them.
template <lane_scalar S>
struct basic_normal_force {
    S elastic = S(0);               // N, eq. (2.1) for Hertz
    S dissipative = S(0);           // N, eq. (2.2) for Hertz
    S total = S(0);                 // N, elastic + dissipative, clamped >= 0 where the law says so
    S damping = S(0);               // gamma_n (N s/m), reused as gamma_t by Mindlin (eq. 2.5)
    S tangential_stiffness = S(0);  // k_t (N/m) for the tangential spring (eq. 2.4)
};
using normal_force = basic_normal_force<real>;

/// Geometry of one contact, in the frame of particle i. V is vec3 in
/// serial code, and v3 or basic_v3<real_batch> inside the kernels.
template <class V>
struct basic_contact_frame {
    using scalar = scalar_of_t<V>;
    V n;             // unit normal, from the partner (j or boundary) towards i
    scalar overlap;  // xi > 0
    scalar r_eff;    // effective radius (R for a boundary)
    scalar m_eff;    // effective mass (m for a boundary)
};
using contact_frame = basic_contact_frame<vec3>;

/// normal(xi, xi_dot, r_eff, m_eff) for one contact: real arguments, normal_force.
template <class L>
inline constexpr bool has_scalar_normal_v = requires(const L& law, real xi) {
    { law.normal(xi, xi, xi, xi) } -> std::same_as<normal_force>;
};
/// The same over a batch: a law written as a template over S (plugin API 2).
template <class L>
inline constexpr bool has_batch_normal_v = requires(const L& law, real_batch xi) {
    { law.normal(xi, xi, xi, xi) } -> std::same_as<basic_normal_force<real_batch>>;
};

// normal() is a template over the scalar type, `template <lane_scalar S>
// basic_normal_force<S> normal(S xi, type_identity_t<S> xi_dot, ...)`,
// branch-free on S (simd::select, simd::sqrt, simd::max); branches on the
// law's parameters are fine (plugins/hertz_viscoelastic is the example).
template <class L>
concept ContactLaw = requires(const L& law, real xi, real xi_dot, real r, real m, real v) {
    typename L::parameters;
    { law.normal(xi, xi_dot, r, m) } -> std::same_as<normal_force>;
    { law.elastic_energy(xi, r, m) } -> std::convertible_to<real>;
    { law.collision_time(r, m, v) } -> std::convertible_to<real>;
    { L::name } -> std::convertible_to<const char*>;
}
&&has_batch_normal_v<L>;

// tangential() is called with Eigen vectors (boundaries), and inside the
// kernels with basic_v3<S> and the kernel form of the history
// (kernel_state_t<H, S>) for S = real and real_batch: write it as a template
// over the vector type V, with scalar_of_t<V> as its scalar, branch-free
// (plugins/mindlin_coulomb is the example).
/// Whether F names its per-contact history (checked before FrictionLaw, so
/// that its absence gets its own message).
template <class F>
inline constexpr bool has_history_type_v = requires {
    typename F::history_type;
};

/// tangential() over a batch of contacts (plugin API 2).
template <class F>
inline constexpr bool has_batch_tangential_v = requires(const F& fr, const basic_normal_force<real_batch>& fn,
                                                        const basic_contact_frame<basic_v3<real_batch>>& c,
                                                        const basic_v3<real_batch>& v_t, real dt,
                                                        kernel_state_t<typename F::history_type, real_batch>& h) {
    { fr.tangential(fn, c, v_t, dt, h) } -> std::same_as<basic_v3<real_batch>>;
};

template <class F>
concept FrictionLaw = requires(const F& fr, const normal_force& fn, const contact_frame& c,
                               const basic_contact_frame<v3>& ck, const vec3& v_t, const v3& v_tk, real dt,
                               typename F::history_type& h, kernel_state_t<typename F::history_type>& hk) {
    typename F::history_type;
    typename F::parameters;
    { F::has_friction } -> std::convertible_to<bool>;
    { fr.tangential(fn, c, v_t, dt, h) } -> std::same_as<vec3>;
    { fr.tangential(fn, ck, v_tk, dt, hk) } -> std::same_as<v3>;
    { F::name } -> std::convertible_to<const char*>;
}
&&has_batch_tangential_v<F>;

/// A friction law of plugin API 1: everything but the batched tangential().
template <class F>
inline constexpr bool scalar_only_friction_v = [] {
    if constexpr (has_history_type_v<F>)
        return requires(const F& fr, const normal_force& fn, const basic_contact_frame<v3>& c, const v3& v_t, real dt,
                        kernel_state_t<typename F::history_type>& h) {
            { fr.tangential(fn, c, v_t, dt, h) } -> std::same_as<v3>;
        }
    &&!has_batch_tangential_v<F>;
    else return false;
}();

template <FrictionLaw F>
inline constexpr bool stores_history_v = !is_empty_state_v<typename F::history_type>;

}  // namespace tellin
