#pragma once
// Particle displacement between two states a small wing increment apart
// (paper figure 2b-e, compared there with X-ray scans taken after incremental
// rotations): per-particle displacement, the particles that moved more than
// 5x the mean, and the in-plane displacement field in the swimmer's
// mid-plane (coarse-grained like the velocity, coarse_grain.hpp).
//
// States are matched by particle id, never by index: the engine re-sorts
// its particles. Particles present in only one state (deleted, inserted)
// are counted and skipped.
//
// In the experiment the swimmer is fixed and the reservoir moves; pass the
// swimmer's own displacement as `frame_motion` to measure relative to it.
#include <tellin/analysis/coarse_grain.hpp>
#include <tellin/analysis/particle_frame.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace tellin::analysis {

/// The paper's factor: figure 2b-c highlights |d| > 5 <|d|>.
inline constexpr real default_large_displacement_factor = 5.0;

struct displacement_result {
    // Matched particles, in the order of the first state.
    std::vector<particle_id> id;
    std::vector<vec3> position;      // in the first state
    std::vector<real> radius;        // in the first state
    std::vector<vec3> displacement;  // x(second) - x(first) - frame_motion
    real mean = 0;                   // mean |displacement| over matched particles
    real factor = default_large_displacement_factor;
    std::vector<std::size_t> large;  // indices into the arrays above: |d| > factor * mean
    std::size_t only_in_first = 0, only_in_second = 0;

    [[nodiscard]] std::size_t size() const { return id.size(); }
};

/// Displacements from `first` to `second`, matched by id.
inline displacement_result displacements(const particle_frame& first, const particle_frame& second,
                                         real factor = default_large_displacement_factor,
                                         const vec3& frame_motion = vec3::Zero()) {
    // Sorted (id, index) of the second state; binary search per particle.
    std::vector<std::pair<particle_id, std::size_t>> by_id(second.size());
    for (std::size_t k = 0; k < second.size(); ++k) by_id[k] = {second.id[k], k};
    std::sort(by_id.begin(), by_id.end());
    for (std::size_t k = 1; k < by_id.size(); ++k)
        if (by_id[k].first == by_id[k - 1].first) fail("displacements: particle id {} appears twice", by_id[k].first);

    displacement_result d;
    d.factor = factor;
    for (std::size_t i = 0; i < first.size(); ++i) {
        const auto it =
            std::lower_bound(by_id.begin(), by_id.end(), std::pair<particle_id, std::size_t>{first.id[i], 0});
        if (it == by_id.end() || it->first != first.id[i]) {
            ++d.only_in_first;
            continue;
        }
        d.id.push_back(first.id[i]);
        d.position.push_back(first.position[i]);
        d.radius.push_back(first.radius[i]);
        d.displacement.push_back(second.position[it->second] - first.position[i] - frame_motion);
    }
    d.only_in_second = second.size() - d.size();
    real sum = 0;  // serial, in order: independent of threads
    for (const auto& u : d.displacement) sum += u.norm();
    d.mean = d.size() ? sum / real(d.size()) : 0;
    for (std::size_t k = 0; k < d.size(); ++k)
        if (d.displacement[k].norm() > factor * d.mean) d.large.push_back(k);
    return d;
}

/// The displacement field on a grid: each bin's volume-weighted mean
/// displacement (in `velocity`; m, not m/s), particles placed at their first
/// position, the grid at grid.origin + shift. Take slice(f, 2, z_mid) for
/// the in-plane (x-y) field of figure 2d-e. Its `gamma_dot` is the
/// deviatoric strain sqrt(2 E':E') of the increment, not a rate.
inline coarse_fields displacement_field(const displacement_result& d, const grid& g, const vec3& shift = vec3::Zero(),
                                        real min_phi = 0) {
    field_accumulator acc(g);
    acc.add(d.position, d.radius, d.displacement, shift);
    return acc.finish(min_phi);
}

}  // namespace tellin::analysis
