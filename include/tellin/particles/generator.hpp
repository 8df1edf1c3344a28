#pragma once
// Polydisperse sphere sizes: diameters uniform in [d - delta, d + delta]
// (paper section 2: d = 1.0 mm +/- 0.12 mm), drawn from tellin::rng so that
// a seed gives the same bed on every platform.
#include <tellin/core/error.hpp>
#include <tellin/core/random.hpp>
#include <tellin/core/types.hpp>

namespace tellin {

struct polydisperse_spheres {
    struct parameters {
        real mean_diameter = 1.0e-3;  // m
        real half_width = 0.12e-3;    // m, diameters uniform in mean +/- half_width
        real density = 1050.0;        // kg/m^3
        std::uint64_t seed = 1;
    };

    explicit polydisperse_spheres(const parameters& p) : p_(p), rng_(p.seed) {
        require_positive("mean_diameter", p.mean_diameter);
        require_range("half_width", p.half_width, 0.0, 0.999 * p.mean_diameter);
        require_positive("density", p.density);
    }

    /// Next radius (m).
    real radius() {
        return real(0.5) * rng_.uniform(p_.mean_diameter - p_.half_width, p_.mean_diameter + p_.half_width);
    }
    [[nodiscard]] real max_radius() const { return real(0.5) * (p_.mean_diameter + p_.half_width); }
    [[nodiscard]] real min_radius() const { return real(0.5) * (p_.mean_diameter - p_.half_width); }
    [[nodiscard]] const parameters& params() const { return p_; }
    tellin::rng& random() { return rng_; }

private:
    parameters p_;
    tellin::rng rng_;
};

}  // namespace tellin
