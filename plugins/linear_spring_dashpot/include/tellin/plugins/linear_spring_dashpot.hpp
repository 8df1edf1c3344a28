#pragma once
// Cundall-Strack linear spring-dashpot: F_n = k_n xi + gamma_n xi_dot with
// gamma_n chosen per contact from the restitution coefficient e and the
// effective mass, gamma_n = 2 sqrt(m k_n) (-ln e) / sqrt(pi^2 + ln^2 e),
// so that an isolated impact rebounds with exactly e when the force may turn
// attractive (clamp_attractive = false, the textbook model). The tangential
// spring stiffness is k_t = kt_over_kn * k_n (2/7 by default).
#include <tellin/contact/concepts.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/parameters.hpp>

#include <boost/hana/adapt_struct.hpp>

#include <cmath>
#include <numbers>
#include <type_traits>

namespace tellin::plugins {

struct linear_spring_dashpot {
    static constexpr const char* name = "linear_spring_dashpot";
    struct parameters {
        real stiffness = 100.0;
        real restitution = 0.7;
        real kt_over_kn = 2.0 / 7.0;
        bool clamp_attractive = false;
        static constexpr std::array info{
            parameter_info{"stiffness", "normal spring stiffness k_n", "N/m", positive},
            parameter_info{"restitution", "restitution coefficient e of an isolated impact", "1", {0, 1, true, false}},
            parameter_info{"kt_over_kn", "tangential over normal stiffness k_t / k_n", "1", non_negative},
            parameter_info{"clamp_attractive", "no attractive normal force (the total is clamped at 0)", ""},
        };
    };
    parameters params{};

    linear_spring_dashpot() = default;
    explicit linear_spring_dashpot(const parameters& p) : params(p) { validate(); }

    void validate() const { check_parameters(params, name); }

    /// gamma_n for effective mass m_eff, of one contact or a batch.
    template <lane_scalar S>
    [[nodiscard]] TELLIN_INLINE S damping(S m_eff) const {
        const real l = std::log(params.restitution);  // a constant: no logarithm per lane
        const real pi = std::numbers::pi;
        return real(2) * simd::sqrt(m_eff * params.stiffness) * (-l) / std::sqrt(pi * pi + l * l);
    }

    /// The normal force of one contact (S = real) or of a batch (core/simd.hpp).
    template <lane_scalar S>
    [[nodiscard]] TELLIN_INLINE basic_normal_force<S> normal(S xi, std::type_identity_t<S> xi_dot,
                                                             std::type_identity_t<S> /*r_eff*/,
                                                             std::type_identity_t<S> m_eff) const {
        basic_normal_force<S> out;
        out.elastic = params.stiffness * xi;
        out.damping = damping(m_eff);
        out.dissipative = out.damping * xi_dot;
        const S sum = out.elastic + out.dissipative;
        out.total = params.clamp_attractive ? simd::max(sum, S(0)) : sum;
        out.tangential_stiffness = S(params.kt_over_kn * params.stiffness);
        return out;
    }
    [[nodiscard]] real elastic_energy(real xi, real, real) const { return real(0.5) * params.stiffness * xi * xi; }

    /// Half period of the damped oscillator: pi / sqrt(k/m - (gamma/2m)^2).
    [[nodiscard]] real collision_time(real /*r_eff*/, real m_eff, real /*v*/) const {
        const real w0 = params.stiffness / m_eff;
        const real g = damping(m_eff) / (2 * m_eff);
        return std::numbers::pi / std::sqrt(w0 - g * g);
    }
};

static_assert(ContactLaw<linear_spring_dashpot>);

}  // namespace tellin::plugins

BOOST_HANA_ADAPT_STRUCT(tellin::plugins::linear_spring_dashpot::parameters, stiffness, restitution, kt_over_kn,
                        clamp_attractive);
static_assert(tellin::is_described<tellin::plugins::linear_spring_dashpot::parameters>);
