#pragma once
// The roles of a contact model.
//
// A ContactLaw gives the scalar normal force from the overlap xi, its rate
// xi_dot (> 0 while approaching), the effective radius and effective mass,
// and the coefficients a friction law may reuse (normal damping gamma_n and
// tangential stiffness k_t). It also knows its elastic energy and its
// collision time, which the time-step check and energy budget use.
//
// A FrictionLaw names its per-contact history type (tellin::empty when it has
// none) and computes the tangential force. friction::frictionless is the
// neutral element: no history, no force, no rotation.
#include <tellin/core/types.hpp>
#include <tellin/core/v3.hpp>

#include <concepts>

namespace tellin {

/// What a normal law returns for one contact.
struct normal_force {
    real elastic = 0;               // N, eq. (2.1) for Hertz
    real dissipative = 0;           // N, eq. (2.2) for Hertz
    real total = 0;                 // N, elastic + dissipative, clamped >= 0 where the law says so
    real damping = 0;               // gamma_n (N s/m), reused as gamma_t by Mindlin (eq. 2.5)
    real tangential_stiffness = 0;  // k_t (N/m) for the tangential spring (eq. 2.4)
};

/// Geometry of one contact, in the frame of particle i. V is vec3 in
/// serial code and v3 inside the vectorised pair kernel.
template <class V>
struct basic_contact_frame {
    V n;           // unit normal, from the partner (j or boundary) towards i
    real overlap;  // xi > 0
    real r_eff;    // effective radius (R for a boundary)
    real m_eff;    // effective mass (m for a boundary)
};
using contact_frame = basic_contact_frame<vec3>;

template <class L>
concept ContactLaw = requires(const L& law, real xi, real xi_dot, real r, real m, real v) {
    typename L::parameters;
    { law.normal(xi, xi_dot, r, m) } -> std::same_as<normal_force>;
    { law.elastic_energy(xi, r, m) } -> std::convertible_to<real>;
    { law.collision_time(r, m, v) } -> std::convertible_to<real>;
    { L::name } -> std::convertible_to<const char*>;
};

// tangential() is called with Eigen vectors (boundaries) and, inside the
// vectorised pair kernel, with v3 and the kernel form of the history
// (kernel_state_t): write it as a template over the vector type, branch-free
// (plugins/mindlin_coulomb is the example).
/// Whether F names its per-contact history (checked before FrictionLaw, so
/// that its absence gets its own message).
template <class F>
inline constexpr bool has_history_type_v = requires {
    typename F::history_type;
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
};

template <FrictionLaw F>
inline constexpr bool stores_history_v = !is_empty_state_v<typename F::history_type>;

}  // namespace tellin
