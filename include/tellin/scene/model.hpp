#pragma once
// A scene's contact model (a normal law and a friction law per interaction
// class), its checks, and the type functions that derive one scene type from
// another (another friction, another integrator). scene/scene.hpp composes
// the scene from it.
#include <tellin/contact/concepts.hpp>
#include <tellin/friction/frictionless.hpp>

#include <type_traits>

namespace tellin {

template <class Model, class Int, class Field, class Container, class... Bodies>
class scene;  // scene/scene.hpp (with its defaults)

/// The contact model of a scene: a normal law and a friction law for each
/// interaction class (particle-particle, particle-wall, particle-body).
/// The parameters are checked here, one by one, so that a wrong argument gets
/// a sentence naming its role instead of a concept's substitution trace
/// (tests/failtest shows each message).
template <class Law, class PP = friction::frictionless, class PW = PP, class PB = PP>
struct contact_model {
    static_assert(!has_scalar_normal_v<Law> || has_batch_normal_v<Law>,
                  "tellin::contact_model: the contact law's normal() takes real arguments only. Since plugin API 2 "
                  "it is a template over the scalar type, template <lane_scalar S> basic_normal_force<S> "
                  "normal(S xi, std::type_identity_t<S> xi_dot, ...), so that the kernels can run it on SIMD "
                  "batches: use simd::select, simd::sqrt and simd::max for ?:, std::sqrt and std::max "
                  "(plugins/hertz_viscoelastic shows the form; contact/concepts.hpp)");
    static_assert(ContactLaw<Law> || (has_scalar_normal_v<Law> && !has_batch_normal_v<Law>),
                  "tellin::contact_model: the first argument is not a ContactLaw (it needs ::name, ::parameters, "
                  "normal(xi, xi_dot, r_eff, m_eff) -> basic_normal_force<S>, elastic_energy and collision_time; "
                  "contact/concepts.hpp)");
    static_assert(has_history_type_v<PP> && has_history_type_v<PW> && has_history_type_v<PB>,
                  "tellin::contact_model: a friction law has no history_type (name tellin::empty when it keeps "
                  "no tangential history)");
    static_assert(scalar_only_friction_v<PP> + scalar_only_friction_v<PW> + scalar_only_friction_v<PB> == 0,
                  "tellin::contact_model: a friction law's tangential() works for real vectors only. Since plugin "
                  "API 2 it is a template over the vector type V (vec3, basic_v3<real>, basic_v3<real_batch>) "
                  "with scalar_of_t<V> as its scalar, branch-free through simd::select, simd::sqrt, simd::max "
                  "(plugins/mindlin_coulomb shows the form; contact/concepts.hpp)");
    static_assert(
        (FrictionLaw<PP> && FrictionLaw<PW> && FrictionLaw<PB>) ||
            scalar_only_friction_v<PP> + scalar_only_friction_v<PW> + scalar_only_friction_v<PB> != 0,
        "tellin::contact_model: a friction argument is not a FrictionLaw (it needs ::name, "
        "::parameters, ::has_friction, ::history_type and tangential() for vec3, v3 and basic_v3<real_batch>; "
        "contact/concepts.hpp)");
    using law = Law;
    using particle_particle = PP;
    using particle_wall = PW;
    using particle_body = PB;
};

template <class T>
struct is_contact_model : std::false_type {};
template <class L, class PP, class PW, class PB>
struct is_contact_model<contact_model<L, PP, PW, PB>> : std::true_type {};

/// The same scene with friction policy F for the medium (particle-particle
/// and particle-body); the walls keep theirs, as in the paper's mu = 0 cases.
template <class Scene, class F>
struct rebind_friction;
template <class L, class PP, class PW, class PB, class I, class Fd, class C, class... B, class F>
struct rebind_friction<scene<contact_model<L, PP, PW, PB>, I, Fd, C, B...>, F> {
    using type = scene<contact_model<L, F, PW, F>, I, Fd, C, B...>;
};
template <class Scene, class F>
using rebind_friction_t = typename rebind_friction<Scene, F>::type;

/// The same scene with another integrator.
template <class Scene, class I2>
struct rebind_integrator;
template <class M, class I, class Fd, class C, class... B, class I2>
struct rebind_integrator<scene<M, I, Fd, C, B...>, I2> {
    using type = scene<M, I2, Fd, C, B...>;
};
template <class Scene, class I2>
using rebind_integrator_t = typename rebind_integrator<Scene, I2>::type;

template <class Scene>
using pair_state_t = typename Scene::pair_history_type;

}  // namespace tellin
