#pragma once
// The scenes of the scallop study (paper section 2, table 1), each its own type.
//
// Frame: origin at the midpoint of the hubs in x-y, z up from the container
// floor; y is the swimming axis. The right wing's hub is at x = +S/2, its tip
// at (S/2 + L sin(theta), L cos(theta)); the left wing mirrors it. theta is the
// angle between +y and the wing. With this orientation the opening stroke
// pushes the swimmer towards +y and the closing stroke towards -y (paper
// sections 3.2-3.4).
//
// Wing plate frame: local x = thickness (C), local y = along the wing from the
// hub (-y face = hub end, +y face = tip end), local z = height. For the right
// wing local +x faces away from x = 0 (outer face, the paper's "back"); for
// the left wing local +x faces x = 0 (inner face, the paper's "front").
#include <tellin/body/compound.hpp>
#include <tellin/friction/frictionless.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>
#include <tellin/core/error.hpp>
#include <tellin/scene/scene.hpp>

#include <boost/hana/for_each.hpp>
#include <boost/hana/tuple.hpp>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>

namespace scallop {

using namespace tellin;
using law = plugins::hertz_viscoelastic;
using frictional = plugins::mindlin_coulomb;

using wing = body::part<body::plate, body::hinge_motion>;
using mid_body = body::part<body::plate, body::fixed_motion>;
using rod = body::part<body::cylinder, body::hinge_motion>;

/// Medium friction F for particle-particle and particle-swimmer contacts;
/// container walls are always frictional (mu = 0.4, paper section 2). The
/// container is a box open at the top.
template <class F, class... Parts>
using swimmer_scene = scene<contact_model<law, F, frictional, F>, integrate::velocity_verlet, field::gravity,
                            boundary::box<>, body::compound_body<Parts...>>;

using base_swimmer = swimmer_scene<frictional, wing, wing>;
using frictionless_swimmer = rebind_friction_t<base_swimmer, friction::frictionless>;
using one_wing_swimmer = swimmer_scene<frictional, wing>;
using mid_body_swimmer = swimmer_scene<frictional, wing, wing, mid_body>;
using rod_swimmer = swimmer_scene<frictional, wing, wing, rod, rod>;

static_assert(std::is_empty_v<pair_state_t<frictionless_swimmer>>);

/// A scene type under the name --variant gives it.
template <class Scene>
struct variant_entry {
    std::string_view name;
};
/// Every variant: the one list that the dispatch, the option's help and the
/// error for an unknown name come from.
inline constexpr auto variants = boost::hana::make_tuple(
    variant_entry<base_swimmer>{"base"}, variant_entry<frictionless_swimmer>{"frictionless"},
    variant_entry<one_wing_swimmer>{"one_wing"}, variant_entry<mid_body_swimmer>{"mid_body"},
    variant_entry<rod_swimmer>{"rods"});

/// "base, frictionless, one_wing, mid_body, rods".
inline std::string variant_list() {
    std::string out;
    boost::hana::for_each(variants, [&](const auto& v) { out += (out.empty() ? "" : ", ") + std::string(v.name); });
    return out;
}

/// f.template operator()<Scene>() for the scene type named `name`; an
/// input error naming the valid names for any other.
template <class F>
int with_variant(std::string_view name, F&& f) {
    int rc = 0;
    bool found = false;
    boost::hana::for_each(variants, [&]<class Scene>(const variant_entry<Scene>& v) {
        if (found || v.name != name) return;
        found = true;
        rc = f.template operator()<Scene>();
    });
    if (!found) tellin::fail("unknown variant '{}' (valid: {})", name, variant_list());
    return rc;
}

/// Reciprocal stroke: theta from theta_c to theta_o in T/2 (opening, t/T in
/// [k, k + 1/2)), back in T/2 (closing), at constant omega = 2 (theta_o -
/// theta_c) / T. Before `start` the wings are held closed.
struct stroke {
    double theta_c = 20 * std::numbers::pi / 180, theta_o = 80 * std::numbers::pi / 180, period = 2.0, start = 0;
    [[nodiscard]] double omega() const { return 2 * (theta_o - theta_c) / period; }
    [[nodiscard]] double phase(double t) const {
        const double u = (t - start) / period;
        return u - std::floor(u);
    }
    [[nodiscard]] bool opening(double t) const { return t >= start && phase(t) < 0.5; }
    [[nodiscard]] double theta(double t) const {
        if (t < start) return theta_c;
        const double p = phase(t);
        return p < 0.5 ? theta_c + omega() * p * period : theta_o - omega() * (p - 0.5) * period;
    }
    [[nodiscard]] double rate(double t) const { return t < start ? 0.0 : (opening(t) ? omega() : -omega()); }
};

struct geometry {
    double wing_length = 15e-3;     // L
    double wing_thickness = 1e-3;   // C
    double gap = 11e-3;             // S (ignored by the one-wing scene)
    double width = 80e-3;           // W, square container base
    double height = 65e-3;          // H, free surface
    double depth = 32.5e-3;         // H0, hub centre below the free surface
    double rod_diameter = 2e-3;     // mounting rods (paper gives none)
    double mid_body_length = 5e-3;  // along y, centred on the hub line (paper gives none)
    [[nodiscard]] double hub_z() const { return height - depth; }
};

/// Set up the swimmer parts of any scallop scene for geometry g and stroke st.
template <class Scene>
void build_swimmer(Scene& s, const geometry& g, std::shared_ptr<const stroke> st, double mass) {
    auto& body = std::get<0>(s.bodies);
    body.name = "swimmer";
    body.axis = vec3::UnitY();
    body.origin0 = vec3(0, 0, g.hub_z());
    body.mass = mass;
    body.free = false;  // freed when the stroke starts
    const double half_l = g.wing_length / 2;
    int wing_index = 0, rod_index = 0;
    constexpr std::size_t parts = std::tuple_size_v<decltype(body.parts)>;
    const bool one_wing = parts == 1;
    auto place = [&](auto& p) {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, wing>) {
            const double side = wing_index == 0 ? 1.0 : -1.0;  // right, then left
            p.name = wing_index == 0 ? "right_wing" : "left_wing";
            p.shape = body::plate(vec3(g.wing_thickness / 2, half_l, half_l));
            p.motion.pivot = vec3(one_wing ? 0.0 : side * g.gap / 2, 0, 0);
            p.motion.offset = vec3(0, half_l, 0);
            // right wing turns by -theta about z, left by +theta
            p.motion.angle = [st, side](double t) { return -side * st->theta(t); };
            p.motion.rate = [st, side](double t) { return -side * st->rate(t); };
            ++wing_index;
        } else if constexpr (std::is_same_v<P, mid_body>) {
            p.name = "mid_body";
            p.shape = body::plate(vec3(std::max(g.gap - g.wing_thickness, 1e-4) / 2, g.mid_body_length / 2, half_l));
            p.motion.origin = vec3::Zero();
        } else if constexpr (std::is_same_v<P, rod>) {
            const double side = rod_index == 0 ? 1.0 : -1.0;
            p.name = rod_index == 0 ? "right_rod" : "left_rod";
            const double z_lo = half_l, z_hi = g.depth + 5e-3;  // from the wing top through the surface
            p.shape = body::cylinder(g.rod_diameter / 2, (z_hi - z_lo) / 2);
            p.motion.pivot = vec3(side * g.gap / 2, 0, 0);
            p.motion.offset = vec3(0, 0, (z_hi + z_lo) / 2);
            p.motion.angle = [st, side](double t) { return -side * st->theta(t); };
            p.motion.rate = [st, side](double t) { return -side * st->rate(t); };
            ++rod_index;
        }
    };
    std::apply([&](auto&... p) { (place(p), ...); }, body.parts);
}

}  // namespace scallop
