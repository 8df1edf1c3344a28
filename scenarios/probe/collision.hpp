#pragma once
// One isolated collision in a real tellin scene, set up and measured.
//
// Used by tellin-probe (scenarios/probe/probe.cpp), by the verification
// studies (examples/verification/) and by tests/verification/. It works with
// any scene type (contact law, friction policy, integrator), so that what is
// measured is what the engine does in a bed, not what a separate ODE does.
//
// Geometry. The normal n = +z points from sphere 2 (or the wall, the plane
// z = 0) to sphere 1; the tangent t = +x is the direction of the incident
// tangential velocity; the plane of impact is x-z, and spins are about
// axis = n x t = +y. With that sign a positive spin is "forward rolling":
// the contact point of sphere 1 moves with v_t - R omega along t.
// Sphere 2 is at rest at the origin; sphere 1 moves with
//     v1 = speed (sin(theta) t - cos(theta) n)
// and is placed so that it touches first at entry_phase x dt (a fixed,
// arbitrary phase of the first step, the same for every dt).
// n and t are the frame of the first touch. A wall's normal stays fixed; the
// line of centres of two spheres turns during an oblique contact (by about
// v_t t_c / (R1 + R2)), so there part of the normal impulse shows along t
// (a frictionless d = 1 mm pair at 30 deg, 4 mm/s, paper law: V_s'/V_s = 1.0017).
//
// Measured (crossings interpolated as in tests/physics/test_impact.cpp):
//   contact duration  from the linearly interpolated zero crossings of the overlap
//   max overlap/force the largest sample, refined by the parabola through it and
//                     its two neighbours (the samples are dt apart; the parabola
//                     removes the O(dt^2) sampling error so that what remains
//                     is the integrator's error, see docs/verification/)
//   rebound           velocities one step after the contact ended (free flight)
#include <tellin/contact/concepts.hpp>
#include <tellin/core/error.hpp>
#include <tellin/scene/scene.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

namespace tellin::probe {

inline constexpr real pi = std::numbers::pi;

struct collision_setup {
    real radius1 = 0.5e-3;   // m
    real radius2 = 0.5e-3;   // m, ignored for a wall
    bool wall = true;        // sphere 1 on the plane z = 0 instead of sphere 2
    real density = 1050;     // kg/m^3, paper table 1
    real speed = 0.004;      // m/s, |v| of sphere 1 (sphere 2 and the wall are at rest)
    real angle_deg = 0;      // incidence angle from the normal, [0, 90)
    real spin = 0;           // rad/s, initial angular velocity of sphere 1 about n x t
    real dt = 0;             // s
    real entry_phase = 0.3;  // first touch at this fraction of the first step
    real max_collision_times = 50;  // give up (error) after this many collision times
};

struct collision_result {
    // the probe's JSON keys
    real restitution_normal = 0;      // -v_n' / v_n of the relative centre velocity
    real restitution_tangential = 0;  // V_s' / V_s, contact-point tangential velocity, signed (NaN if V_s = 0)
    real rebound_angle_deg = 0;       // atan2(v_t', v_n') of the relative centre velocity
    real rebound_angular_velocity = 0;  // omega' of sphere 1 about n x t (rad/s)
    real contact_duration = 0;        // s
    real max_overlap = 0;             // m
    real max_normal_force = 0;        // N
    std::uint64_t steps = 0;          // time steps ending in contact (overlap > 0)
    // more detail
    std::uint64_t total_steps = 0;    // steps run, up to one step after the contact
    real vn_in = 0, vt_in = 0, vs_in = 0, spin_in = 0;      // relative centre normal (< 0: approaching),
    real vn_out = 0, vt_out = 0, vs_out = 0, spin_out = 0;  // centre tangential, contact point tangential, spin
    real spin2_out = 0;               // sphere 2 (0 for a wall)
};

/// Mass of a solid sphere (as particle_store::add computes it).
inline real sphere_mass(real r, real rho) { return rho * real(4.0 / 3.0) * pi * r * r * r; }

/// Effective radius and mass of the contact: R_eff = R1 R2 / (R1 + R2) of
/// eqs. (2.1)-(2.2) and m_eff = m1 m2 / (m1 + m2); a wall is R2 = m2 = infinity.
struct effective_contact {
    real r_eff, m_eff;
};
inline effective_contact effective(const collision_setup& c) {
    const real m1 = sphere_mass(c.radius1, c.density);
    if (c.wall) return {c.radius1, m1};
    const real m2 = sphere_mass(c.radius2, c.density);
    return {c.radius1 * c.radius2 / (c.radius1 + c.radius2), m1 * m2 / (m1 + m2)};
}

/// Normal component of the impact speed (what the collision time depends on).
inline real normal_speed(const collision_setup& c) { return c.speed * std::cos(c.angle_deg * pi / 180); }

/// The law's collision time of this contact at its normal impact speed.
template <ContactLaw Law>
real collision_time(const Law& law, const collision_setup& c) {
    const auto e = effective(c);
    return law.collision_time(e.r_eff, e.m_eff, normal_speed(c));
}

namespace detail {
inline const vec3 normal = vec3::UnitZ(), tangent = vec3::UnitX(), axis = vec3::UnitY();  // axis = n x t

/// Refine the peak of uniformly spaced samples by the parabola through the
/// largest one and its neighbours (the sample itself at an end).
inline real refined_peak(const std::vector<real>& s) {
    std::size_t k = 0;
    for (std::size_t i = 1; i < s.size(); ++i)
        if (s[i] > s[k]) k = i;
    if (s.empty()) return 0;
    if (k == 0 || k + 1 == s.size()) return s[k];
    const real a = s[k - 1], b = s[k], c = s[k + 1];
    const real curv = a - 2 * b + c;  // < 0 at a maximum
    if (!(curv < 0)) return b;
    return b - (c - a) * (c - a) / (8 * curv);
}
}  // namespace detail

/// Put the two bodies of the collision into an empty scene (particles, wall,
/// domain, dt). The scene's law and friction must already be set.
template <class Scene>
void place(Scene& s, const collision_setup& c) {
    using detail::normal, detail::tangent, detail::axis;
    require_positive("radius1", c.radius1);
    if (!c.wall) require_positive("radius2", c.radius2);
    require_positive("density", c.density);
    require_positive("speed", c.speed);
    require_positive("dt", c.dt);
    if (!(c.angle_deg >= 0 && c.angle_deg < 90)) fail("angle = {} deg must be in [0, 90)", c.angle_deg);
    if (s.particles.local_count() != 0) throw error("probe::place: the scene must be empty");

    const real r2 = c.wall ? 0 : c.radius2;
    const real th = c.angle_deg * pi / 180;
    const vec3 v1 = c.speed * (std::sin(th) * tangent - std::cos(th) * normal);
    // Touch first at time entry_phase * dt: start that far back along v1
    // from the touching position (r1 + r2) n.
    const vec3 x1 = (c.radius1 + r2) * normal - v1 * (c.entry_phase * c.dt);

    // A small domain: the cell grid spans it (up to 1024^3 cells), so the
    // default +-1 m box would make every list rebuild cost seconds.
    const real half = 6 * (c.radius1 + std::max(r2, c.radius1));
    s.config.domain = aabb{vec3::Constant(-half), vec3::Constant(half)};
    s.config.sort_on_rebuild = false;  // keep indices 0 (sphere 1) and 1 (sphere 2)
    s.config.record_pair_forces = true;  // the normal force of every step
    s.config.dt = c.dt;
    s.config.characteristic_speed = c.speed;

    s.particles.add(x1, v1, c.radius1, c.density);
    if (c.wall)
        s.walls = {boundary::plane(vec3::Zero(), normal, "wall")};
    else
        s.particles.add(vec3::Zero(), vec3::Zero(), c.radius2, c.density);
    if constexpr (Scene::has_rotation) s.particles.rot.w[0] = c.spin * axis;
    s.particles_changed();
}

/// Run a placed scene through the collision and measure it. Throws if the
/// contact does not start, does not end within max_collision_times, or a
/// sphere leaves the domain.
template <class Scene>
collision_result measure(Scene& s, const collision_setup& c) {
    using detail::normal, detail::tangent, detail::axis;
    auto& P = s.particles;
    const std::size_t n_bodies = c.wall ? 1 : 2;
    const real r2 = c.wall ? 0 : c.radius2;
    s.initialize();  // enforces the engine's time-step rule (allow_unsafe_dt overrides)

    auto overlap = [&] {
        if (P.local_count() != n_bodies) throw error("probe: a sphere left the domain during the collision");
        return c.wall ? c.radius1 - s.walls[0].distance(P.x[0]) : c.radius1 + r2 - (P.x[0] - P.x[1]).norm();
    };
    auto normal_force = [&] {
        real f = 0;
        if (c.wall) {
            s.for_each_boundary_contact([&](std::size_t, std::size_t, const vec3& force) { f += force.dot(normal); });
        } else {
            s.for_each_pair_contact([&](std::size_t i, std::size_t j, const vec3&, const vec3& fn, const vec3&) {
                f += fn.dot((P.x[i] - P.x[j]).normalized());  // signed: > 0 repulsive
            });
        }
        return f;
    };
    auto spin_of = [&](std::size_t i) -> real {
        if constexpr (Scene::has_rotation) return P.rot.w[i].dot(axis);
        else return i == 0 ? c.spin : 0;  // no rotation stored: no torque, the spin stays
    };

    collision_result out;
    // Incident state, relative to sphere 2 (at rest) or the wall.
    {
        const real th = c.angle_deg * pi / 180;
        out.vn_in = -c.speed * std::cos(th);
        out.vt_in = c.speed * std::sin(th);
        out.spin_in = c.spin;
        // contact-point velocity v_rel - (r1 w1 + r2 w2) x n; with w = omega (n x t), (n x t) x n = t
        out.vs_in = out.vt_in - c.radius1 * c.spin;
    }

    const real tc = collision_time(s.law, c);
    const auto max_steps = std::uint64_t(std::ceil(c.max_collision_times * tc / c.dt)) + 10;
    std::vector<real> ov, fv;  // samples in contact
    ov.reserve(std::size_t(4 * tc / c.dt) + 16);
    fv.reserve(ov.capacity());
    real prev = overlap(), t_prev = s.time, t_start = -1, t_end = -1;
    for (std::uint64_t k = 0; k < max_steps; ++k) {
        s.step();
        ++out.total_steps;
        const real o = overlap();
        if (t_start < 0 && o > 0 && prev <= 0) t_start = t_prev + (s.time - t_prev) * (-prev) / (o - prev);
        if (t_start >= 0) {
            if (o > 0) {
                ov.push_back(o);
                fv.push_back(normal_force());
                ++out.steps;
            } else {
                t_end = t_prev + (s.time - t_prev) * prev / (prev - o);
                break;
            }
        }
        prev = o;
        t_prev = s.time;
    }
    if (t_start < 0) fail("probe: no contact within {} steps (dt = {} s)", max_steps, c.dt);
    if (t_end < 0)
        throw error(fmt::format("probe: the contact did not end within {} collision times", c.max_collision_times));
    // Leave the contact fully (the last step's force was evaluated inside), then read the free rebound.
    s.step();
    ++out.total_steps;
    overlap();

    out.contact_duration = t_end - t_start;
    out.max_overlap = detail::refined_peak(ov);
    out.max_normal_force = detail::refined_peak(fv);

    const vec3 v_rel = c.wall ? vec3(P.v[0]) : vec3(P.v[0] - P.v[1]);
    out.vn_out = v_rel.dot(normal);
    out.vt_out = v_rel.dot(tangent);
    out.spin_out = spin_of(0);
    out.spin2_out = c.wall ? 0 : spin_of(1);
    out.vs_out = out.vt_out - (c.radius1 * out.spin_out + r2 * out.spin2_out);

    out.restitution_normal = out.vn_out / -out.vn_in;
    out.restitution_tangential = std::abs(out.vs_in) > 1e-12 * c.speed ? out.vs_out / out.vs_in
                                                                        : std::numeric_limits<real>::quiet_NaN();
    out.rebound_angle_deg = std::atan2(out.vt_out, out.vn_out) * 180 / pi;
    out.rebound_angular_velocity = out.spin_out;
    return out;
}

/// place() then measure().
template <class Scene>
collision_result simulate(Scene& s, const collision_setup& c) {
    place(s, c);
    return measure(s, c);
}

}  // namespace tellin::probe
