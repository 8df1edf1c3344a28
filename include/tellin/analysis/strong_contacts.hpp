#pragma once
// Strong contacts near the swimmer (paper section 3.2, eq. 3.1, figures 5
// and 12).
//
//   N_c    = number of particle-particle contacts with |F| > F_c whose contact
//            point lies in the region of interest (ROI);
//   N_ROI  = number of particle-particle contacts in the ROI;
//   dN_c   = N_c(theta_c) - N_c(theta_o)                        (eq. 3.1)
//            (fully closed minus fully open, i.e. at the end of the closing
//            and of the opening stroke).
//
// Which contacts count: inter-particle contacts only, as in the paper ("the
// number of particle contacts where the force magnitude exceeds F_c", drawn
// as lines between particle centres in figure 10). Contacts with the walls
// and the swimmer do not count, neither in N_c nor in the top-0.1 % recipe.
// A contact is in the ROI when its contact point is.
//
// The ROI is a box 55 x 40 x 25 mm (x, y, z) centred on the midpoint of the
// hubs at the swimmer's depth and moving with it (the paper's 55d x 40d x 25d
// at d = 1 mm). The default keeps millimetres, not multiples of d, on coarser
// presets: the wings keep L = 15 mm there, and the ROI is a region around the
// swimmer (55d would exceed a tiny-preset container).
//
// The threshold: F_c is fixed once, from the base case at theta = theta_c =
// 20 deg, as the top 0.1 % of all particle-particle contact forces in the
// system (quantile_threshold(forces, 1e-3); the paper finds 1.0 mN with
// friction, 0.8 mN without) and applied to every case of that medium; a
// coarser preset recomputes F_c from its own base case the same way. For the
// robustness study (figure 12) per-snapshot thresholds are given by
// snapshot_threshold().
#include <tellin/analysis/contact_snapshot.hpp>
#include <tellin/analysis/force_statistics.hpp>

#include <cstddef>
#include <vector>

namespace tellin::analysis {

struct region_of_interest {
    vec3 centre = vec3::Zero();
    vec3 size = vec3(55e-3, 40e-3, 25e-3);  // m
    [[nodiscard]] bool contains(const vec3& p) const { return ((p - centre).cwiseAbs() - size / 2).maxCoeff() <= 0; }
};

/// The ROI of a compound body: centred on its frame origin (for the scallop
/// scenes the midpoint of the hubs at the hub depth, moving with the swimmer).
template <class Body>
region_of_interest roi_around(const Body& body, const vec3& size = vec3(55e-3, 40e-3, 25e-3)) {
    return {body.frame_origin(), size};
}

struct strong_count {
    std::size_t strong = 0;                                                                         // N_c
    std::size_t total = 0;                                                                          // N_ROI
    [[nodiscard]] double fraction() const { return total ? double(strong) / double(total) : 0.0; }  // N_c / N_ROI
};

/// N_c and N_ROI of one instant for the threshold F_c.
inline strong_count count_strong(const contact_snapshot& c, const region_of_interest& roi, double f_c) {
    strong_count n;
    for (std::size_t k = 0; k < c.pair_count(); ++k) {
        if (!roi.contains(c.point[k])) continue;
        ++n.total;
        n.strong += c.force[k] > f_c;
    }
    return n;
}

/// The paper's fixed threshold: top fraction q (0.1 %) of all the
/// particle-particle contact forces in the system at the reference instant.
inline double reference_threshold(const contact_snapshot& reference, double q = 1e-3) {
    return quantile_threshold(reference.force, q);
}

/// Per-snapshot thresholds of figure 12: by quantile of this instant's
/// system-wide distribution, or by a multiple of its mean.
struct threshold_rule {
    enum kind_t { quantile, mean_multiple } kind = quantile;
    double value = 1e-3;  // q or k
};
inline double snapshot_threshold(const contact_snapshot& c, const threshold_rule& r) {
    return r.kind == threshold_rule::quantile ? quantile_threshold(c.force, r.value) : mean_threshold(c.force, r.value);
}

/// eq. (3.1) from the counts at the fully closed and the fully open states;
/// also the intensive version d(N_c/N_ROI) of figure 12b, d.
struct strong_difference {
    double delta_nc = 0;
    double delta_fraction = 0;
};
inline strong_difference delta_strong(const strong_count& closed, const strong_count& open) {
    return {double(closed.strong) - double(open.strong), closed.fraction() - open.fraction()};
}

/// Cycle average of eq. (3.1): closed[k], open[k] of cycle k (same length).
inline strong_difference mean_delta_strong(const std::vector<strong_count>& closed,
                                           const std::vector<strong_count>& open) {
    if (closed.size() != open.size() || closed.empty())
        fail("mean_delta_strong: {} closed and {} open states (need the same, > 0)", closed.size(), open.size());
    strong_difference m;
    for (std::size_t k = 0; k < closed.size(); ++k) {
        const auto d = delta_strong(closed[k], open[k]);
        m.delta_nc += d.delta_nc / double(closed.size());
        m.delta_fraction += d.delta_fraction / double(closed.size());
    }
    return m;
}

}  // namespace tellin::analysis
