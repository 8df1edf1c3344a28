#pragma once
// Zones I and II around the wings and their coordination number (paper
// section 3.2, figure 4b-d).
//
// The gyration point of a wing is the point with zero velocity normal to its
// large faces: for a wing turning at omega about its hub on a body moving at
// ydot, the point at distance
//     r_g = |ydot| sin(theta) / omega                 (section 3.2)
// from the hub. Around each wing, the particles whose centres lie within
// `reach` (5 d) of either large face (inner and outer), over the full height
// of the wing and along its length (0 <= r <= L from the hub end), are split
// at r_g:
//     zone I  (tip side, r > r_g): where the propulsive stagnant zone forms;
//     zone II (hub side, r <= r_g): the resistive one.
// Both wings are pooled: a particle near both wings counts once per zone
// (it can be in zone I of one wing and zone II of the other).
//
// Z counting: the mean number of contacts per particle in the zone, every
// contact of the particle counting once: with other particles (wherever they
// are), the container walls and the swimmer (contacts_per_particle(c, true)).
#include <tellin/analysis/contact_snapshot.hpp>

#include <cmath>
#include <cstddef>
#include <string>
#include <tuple>
#include <vector>

namespace tellin::analysis {

/// r_g from the hub (m); 0 when omega = 0.
inline double gyration_distance(double ydot, double theta, double omega) {
    return omega != 0 ? std::abs(ydot) * std::sin(theta) / std::abs(omega) : 0.0;
}

/// A wing as a plate: the centre of its hub end, unit vectors along the wing
/// (hub to tip), normal to its large faces, and along its height.
struct wing_frame {
    vec3 hub = vec3::Zero();
    vec3 along = vec3::UnitY();
    vec3 normal = vec3::UnitX();
    vec3 up = vec3::UnitZ();
    double length = 15e-3, thickness = 1e-3, height = 15e-3;
};

/// The frame of a live plate part (body::part<body::plate, ...>): local x is
/// the thickness, local y runs from the hub end (-y face) to the tip, local z
/// is the height (scenarios/scallop/scenes.hpp).
template <class Part>
wing_frame frame_of(const Part& p) {
    wing_frame w;
    w.along = p.rotation.col(1);
    w.normal = p.rotation.col(0);
    w.up = p.rotation.col(2);
    w.length = 2 * p.shape.half.y();
    w.thickness = 2 * p.shape.half.x();
    w.height = 2 * p.shape.half.z();
    w.hub = p.origin - p.shape.half.y() * w.along;
    return w;
}

/// The frame of a scallop wing from the angle (after the fact, from a
/// snapshot and the time series): hub at (side S/2, y, z_hub), tip towards
/// (side sin theta, cos theta); side = +1 right wing, -1 left wing.
inline wing_frame scallop_wing(double side, double theta, double gap, double y, double hub_z, double length = 15e-3,
                               double thickness = 1e-3) {
    wing_frame w;
    w.hub = vec3(side * gap / 2, y, hub_z);
    w.along = vec3(side * std::sin(theta), std::cos(theta), 0);
    w.normal = vec3(std::cos(theta), -side * std::sin(theta), 0);
    w.length = length;
    w.thickness = thickness;
    w.height = length;
    return w;
}

enum class zone { none = 0, tip = 1, hub = 2 };  // tip = zone I, hub = zone II

/// Which zone of wing w the point x is in, for gyration distance r_g.
inline zone zone_of(const vec3& x, const wing_frame& w, double r_g, double reach) {
    const vec3 d = x - w.hub;
    const double r = d.dot(w.along), n = std::abs(d.dot(w.normal)), h = std::abs(d.dot(w.up));
    if (r < 0 || r > w.length || h > w.height / 2) return zone::none;
    if (n <= w.thickness / 2 || n > w.thickness / 2 + reach) return zone::none;
    return r > r_g ? zone::tip : zone::hub;
}

struct zone_coordination {
    double z_tip = 0, z_hub = 0;       // mean Z in zone I, zone II (NaN when empty)
    std::size_t n_tip = 0, n_hub = 0;  // particles in each
};

/// Mean coordination number in zones I and II around `wings` (pooled).
inline zone_coordination coordination_in_zones(const contact_snapshot& c, const std::vector<wing_frame>& wings,
                                               double r_g, double reach) {
    const std::vector<int> z = contacts_per_particle(c, true);
    zone_coordination out;
    double s_tip = 0, s_hub = 0;
    for (std::size_t i = 0; i < c.particle_count(); ++i) {
        bool tip = false, hub = false;
        for (const auto& w : wings) {
            const zone k = zone_of(c.position[i], w, r_g, reach);
            tip = tip || k == zone::tip;
            hub = hub || k == zone::hub;
        }
        if (tip) {
            ++out.n_tip;
            s_tip += z[i];
        }
        if (hub) {
            ++out.n_hub;
            s_hub += z[i];
        }
    }
    out.z_tip = out.n_tip ? s_tip / double(out.n_tip) : std::nan("");
    out.z_hub = out.n_hub ? s_hub / double(out.n_hub) : std::nan("");
    return out;
}

/// The frames of every plate part of a body named "*wing*" (the scallop wings).
template <class Body>
std::vector<wing_frame> wing_frames(const Body& body) {
    std::vector<wing_frame> out;
    std::apply(
        [&](const auto&... p) {
            (([&] {
                 if constexpr (requires { p.shape.half; })
                     if (p.name.find("wing") != std::string::npos) out.push_back(frame_of(p));
             }()),
             ...);
        },
        body.parts);
    return out;
}

}  // namespace tellin::analysis
