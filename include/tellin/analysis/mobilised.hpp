#pragma once
// Mobilised particles (paper section 3.4, figure 8c-d): those moving faster
// than a threshold speed, by default 0.33 omega L (omega the wings' angular
// speed, L the wing length, so omega L is the tip speed). Reports their
// total mass M_mob and momentum magnitude P_mob = sum_j m_j |v_j|.
//
// A serial sum in particle order: cheap next to a time step, and the result
// does not depend on the thread count.
#include <tellin/analysis/particle_frame.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>
#include <tellin/particles/store.hpp>

#include <cstddef>
#include <span>

namespace tellin::analysis {

/// The paper's factor: mobilised means |v| > 0.33 omega L.
inline constexpr real default_mobilised_factor = 0.33;

struct mobilised_result {
    real threshold = 0;     // speed (m/s)
    std::size_t count = 0;  // particles faster than it
    real mass = 0;          // M_mob (kg)
    real momentum = 0;      // P_mob = sum m |v| (kg m/s)
};

/// Particles with |v| > threshold_speed (strictly).
inline mobilised_result mobilised_above(std::span<const vec3> v, std::span<const real> m, real threshold_speed) {
    if (m.size() != v.size()) fail("mobilised: {} velocities but {} masses", v.size(), m.size());
    mobilised_result res;
    res.threshold = threshold_speed;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const real s = v[i].norm();
        if (s > threshold_speed) {
            ++res.count;
            res.mass += m[i];
            res.momentum += m[i] * s;
        }
    }
    return res;
}

/// Particles faster than factor * omega * L.
inline mobilised_result mobilised(std::span<const vec3> v, std::span<const real> m, real omega, real L,
                                  real factor = default_mobilised_factor) {
    return mobilised_above(v, m, factor * omega * L);
}

/// A frame needs masses (set_masses() after reading a snapshot).
inline mobilised_result mobilised(const particle_frame& f, real omega, real L, real factor = default_mobilised_factor) {
    if (f.mass.size() != f.size())
        fail("mobilised: the frame has {} particles but {} masses (call set_masses for a snapshot)", f.size(),
             f.mass.size());
    return mobilised(f.velocity, f.mass, omega, L, factor);
}

/// Owned particles of a store (in-situ).
template <bool Rotation>
mobilised_result mobilised(const particle_store<Rotation>& P, real omega, real L,
                           real factor = default_mobilised_factor) {
    const std::size_t n = P.local_count();
    return mobilised(std::span<const vec3>(P.v.data(), n), std::span<const real>(P.mass.data(), n), omega, L, factor);
}

}  // namespace tellin::analysis
