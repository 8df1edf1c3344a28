#pragma once
// The y-force of the particles on each face of each wing (paper section
// 3.2, figure 4e): inner (towards the other wing, the paper's "front"),
// outer ("back"), hub end and tip end, against theta, averaged over cycles
// in theta bins per stroke.
//
// The forces are the engine's per-face breakdown (body::part::faces, summed
// each step in a fixed order). Plate faces are +x, -x, +y (tip), -y (hub),
// +z, -z; which of +x/-x is inner is decided geometrically, not by name: the
// inner face is the one whose normal points from the wing towards the body's
// frame origin in x (for a single wing with its hub on x = 0, -x, as
// scenarios/scallop/swimmer.cpp writes it).
#include <tellin/analysis/phase_average.hpp>
#include <tellin/analysis/series_columns.hpp>
#include <tellin/core/types.hpp>

#include <array>
#include <numbers>
#include <string>
#include <vector>

namespace tellin::analysis {

enum face_kind : std::size_t { inner = 0, outer = 1, hub_end = 2, tip_end = 3 };
inline constexpr std::array<const char*, 4> face_kind_names{"inner", "outer", "hub", "tip"};

using face_fy = std::array<double, 4>;  // indexed by face_kind (N)

/// y-force on the four faces of a live plate wing; centre_x = the body frame
/// origin's x (0 for the scallop scenes).
template <class Part>
face_fy wing_face_fy(const Part& p, double centre_x = 0) {
    const double nx = p.rotation.col(0).x();      // +x face normal, x component
    const double side = p.origin.x() - centre_x;  // wing centre relative to the body
    const bool plus_x_outer = nx * (side != 0 ? side : 1.0) > 0;
    const auto& f = p.faces;
    return {f[plus_x_outer ? 1 : 0].force.y(), f[plus_x_outer ? 0 : 1].force.y(), f[3].force.y(), f[2].force.y()};
}

/// Phase-averaged face forces of several wings.
class face_force_profile {
public:
    face_force_profile(std::vector<std::string> wings, double theta_c, double theta_o, std::size_t bins)
        : wings_(std::move(wings)) {
        for (std::size_t w = 0; w < wings_.size() * 4; ++w) bins_.emplace_back(theta_c, theta_o, bins);
    }
    void add(std::size_t wing, double theta, bool opening, const face_fy& f) {
        for (std::size_t k = 0; k < 4; ++k) bins_[4 * wing + k].add(theta, opening, f[k]);
    }
    [[nodiscard]] const theta_bins& of(std::size_t wing, face_kind k) const { return bins_[4 * wing + k]; }
    [[nodiscard]] const std::vector<std::string>& wings() const { return wings_; }

private:
    std::vector<std::string> wings_;
    std::vector<theta_bins> bins_;
};

/// The same from a swimmer time series (columns theta_deg, opening,
/// Fy_<wing>_<face>), skipping rows with t < t_from (e.g. the first cycle).
inline face_force_profile face_forces_from_series(const series_columns& s, const std::vector<std::string>& wings,
                                                  double theta_c, double theta_o, std::size_t bins, double t_from = 0) {
    face_force_profile prof(wings, theta_c, theta_o, bins);
    const auto& t = s["t"];
    const auto& th = s["theta_deg"];
    const auto& op = s["opening"];
    for (std::size_t w = 0; w < wings.size(); ++w) {
        std::array<const std::vector<double>*, 4> col{};
        for (std::size_t k = 0; k < 4; ++k) col[k] = &s["Fy_" + wings[w] + "_" + face_kind_names[k]];
        for (std::size_t r = 0; r < t.size(); ++r) {
            if (t[r] < t_from) continue;
            prof.add(w, th[r] * std::numbers::pi / 180, op[r] > 0.5,
                     {(*col[0])[r], (*col[1])[r], (*col[2])[r], (*col[3])[r]});
        }
    }
    return prof;
}

}  // namespace tellin::analysis
