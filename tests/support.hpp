#pragma once
// Shared helpers for the tests: constants, free space, impact tracking.
// It does not include the scene (a test that builds one includes
// tellin/scene/scene.hpp itself, or winged_bed.hpp), so that the tests of
// laws, shapes and files compile without it.
#include <tellin/core/types.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/linear_spring_dashpot.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <numbers>
#include <string>

namespace tellin::test {

inline constexpr real pi = std::numbers::pi;
inline constexpr real rho = 1050.0;

/// The message of the exception f throws ("" if none).
inline std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

inline real sphere_mass(real r) { return rho * 4.0 / 3.0 * pi * r * r * r; }

/// Open domain for free-space tests.
inline aabb big_domain() { return {vec3::Constant(-0.05), vec3::Constant(0.05)}; }

/// Track a two-body (sphere-sphere or sphere-wall) head-on impact: returns
/// contact duration (crossings interpolated), max overlap, and restitution.
struct impact_record {
    real duration = 0, max_overlap = 0, restitution = 0;
};

template <class Scene, class Overlap, class NormalSpeed>
impact_record track_impact(Scene& s, real v0, Overlap&& overlap, NormalSpeed&& normal_speed, std::uint64_t max_steps) {
    impact_record rec;
    real prev = overlap(), t_prev = s.time;
    real t_start = -1;
    for (std::uint64_t k = 0; k < max_steps; ++k) {
        s.step();
        const real o = overlap();
        if (t_start < 0 && o > 0 && prev <= 0) t_start = t_prev + (s.time - t_prev) * (-prev) / (o - prev);
        if (t_start >= 0 && o <= 0 && prev > 0) {
            const real t_end = t_prev + (s.time - t_prev) * prev / (prev - o);
            rec.duration = t_end - t_start;
            // leave the contact fully, then read the free rebound speed
            s.step();
            rec.restitution = normal_speed() / v0;
            return rec;
        }
        rec.max_overlap = std::max(rec.max_overlap, o);
        prev = o;
        t_prev = s.time;
    }
    return rec;
}

}  // namespace tellin::test
