#pragma once
// Hertz elastic normal force with the Brilliantov / Mueller-Poeschel viscous
// term (paper eqs. 2.1-2.2):
//
//   F_el  = (2/3) E* sqrt(R_eff) xi^{3/2},               E* = E / (1 - nu^2)
//   F_dis = E* sqrt(R_eff) A_gamma sqrt(xi) xi_dot        (gamma_n = E* sqrt(R xi) A_gamma)
//
// Clamp: near the end of a contact the viscous term (xi_dot < 0) can exceed
// the elastic one and the sum would pull the spheres together. As in
// MercuryDPM's HertzianBSHPViscoelastic law (the paper's code), the total is
// then set to zero: F_n = max(F_el + F_dis, 0). The contact still ends only
// when xi reaches 0.
//
// Tangential stiffness for Mindlin friction (eq. 2.4): k_t = (4/3) E* sqrt(R xi).
#include <tellin/contact/concepts.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/parameters.hpp>

#include <boost/hana/adapt_struct.hpp>

#include <cmath>
#include <numbers>
#include <type_traits>

namespace tellin::plugins {

struct hertz_viscoelastic {
    static constexpr const char* name = "hertz_viscoelastic";
    struct parameters {  // defaults: the paper's table 1
        real youngs_modulus = 1.0e6;
        real poisson_ratio = 0.34;
        real dissipation = 1.63e-5;
        bool clamp_attractive = true;
        // nu = -1 would make E* = E / (1 - nu^2) infinite
        static constexpr std::array info{
            parameter_info{"youngs_modulus", "Young's modulus E (eq. 2.1)", "Pa", positive},
            parameter_info{"poisson_ratio", "Poisson ratio nu (eq. 2.1)", "1", {-1, 0.5, true, false}},
            parameter_info{"dissipation", "dissipation constant A_gamma (eq. 2.2)", "s", non_negative},
            parameter_info{"clamp_attractive", "no attractive normal force (the total is clamped at 0)", ""},
        };
    };

    parameters params{};

    hertz_viscoelastic() = default;
    explicit hertz_viscoelastic(const parameters& p) : params(p) { validate(); }

    void validate() const { check_parameters(params, name); }

    [[nodiscard]] TELLIN_INLINE real reduced_modulus() const {
        return params.youngs_modulus / (1 - params.poisson_ratio * params.poisson_ratio);
    }
    /// k in F_el = k xi^{3/2}.
    [[nodiscard]] real hertz_constant(real r_eff) const {
        return real(2.0 / 3.0) * reduced_modulus() * std::sqrt(r_eff);
    }

    /// The normal force of one contact (S = real) or of a batch (core/simd.hpp).
    template <lane_scalar S>
    [[nodiscard]] TELLIN_INLINE basic_normal_force<S> normal(S xi, std::type_identity_t<S> xi_dot,
                                                             std::type_identity_t<S> r_eff,
                                                             std::type_identity_t<S> /*m_eff*/) const {
        // every term carries E* sqrt(R xi): one square root (the kernel's
        // square roots and divisions are its slowest instructions)
        const S s = reduced_modulus() * simd::sqrt(r_eff * xi);
        basic_normal_force<S> out;
        out.elastic = real(2.0 / 3.0) * s * xi;  // eq. (2.1)
        out.damping = s * params.dissipation;    // gamma_n of eq. (2.2)
        out.dissipative = out.damping * xi_dot;
        const S sum = out.elastic + out.dissipative;
        out.total = params.clamp_attractive ? simd::max(sum, S(0)) : sum;
        out.tangential_stiffness = real(4.0 / 3.0) * s;  // eq. (2.4)
        return out;
    }

    /// Elastic energy: integral of F_el d xi = (4/15) E* sqrt(R) xi^{5/2}.
    [[nodiscard]] real elastic_energy(real xi, real r_eff, real /*m_eff*/) const {
        return real(4.0 / 15.0) * reduced_modulus() * std::sqrt(r_eff) * xi * xi * std::sqrt(xi);
    }

    /// Duration of an elastic Hertz impact at normal speed v:
    /// t_c = 2 I xi_max / v with xi_max = (5 m v^2 / (4 k))^{2/5} and
    /// I = int_0^1 (1 - s^{5/2})^{-1/2} ds = sqrt(pi) Gamma(7/5) / Gamma(9/10).
    [[nodiscard]] real collision_time(real r_eff, real m_eff, real v) const {
        return 2 * hertz_integral() * max_overlap(r_eff, m_eff, v) / v;
    }
    [[nodiscard]] real max_overlap(real r_eff, real m_eff, real v) const {
        return std::pow(5 * m_eff * v * v / (4 * hertz_constant(r_eff)), real(0.4));
    }
    static real hertz_integral() {
        return std::sqrt(std::numbers::pi) * std::tgamma(real(1.4)) / std::tgamma(real(0.9));
    }
};

static_assert(ContactLaw<hertz_viscoelastic>);

}  // namespace tellin::plugins

BOOST_HANA_ADAPT_STRUCT(tellin::plugins::hertz_viscoelastic::parameters, youngs_modulus, poisson_ratio, dissipation,
                        clamp_attractive);
static_assert(tellin::is_described<tellin::plugins::hertz_viscoelastic::parameters>);
