// Every scallop scene type takes steps from one shared prepared bed.
#include <doctest/doctest.h>

#include "scallop/case.hpp"
#include "scallop/probes.hpp"

using namespace scallop;

namespace {
template <class Body, class Part>
constexpr bool has_part = []<std::size_t... I>(std::index_sequence<I...>) {
    return (std::is_same_v<std::tuple_element_t<I, decltype(Body::parts)>, Part> || ...);
}(std::make_index_sequence<Body::part_count>{});

template <class Scene>
using body_of = std::tuple_element_t<0, decltype(Scene::bodies)>;

// What a scene does not contain it does not compile.
static_assert(!has_part<body_of<base_swimmer>, rod> && !has_part<body_of<base_swimmer>, mid_body>);
static_assert(has_part<body_of<rod_swimmer>, rod> && !has_part<body_of<rod_swimmer>, mid_body>);
static_assert(has_part<body_of<mid_body_swimmer>, mid_body> && !has_part<body_of<mid_body_swimmer>, rod>);
static_assert(body_of<one_wing_swimmer>::part_count == 1);
static_assert(std::is_empty_v<tellin::pair_state_t<frictionless_swimmer>>);
static_assert(!std::is_same_v<base_swimmer, frictionless_swimmer> && !std::is_same_v<base_swimmer, rod_swimmer>);

struct shared_bed {
    run_config config;
    preset p = find_preset("ci");
    geometry g = make_geometry(config, p);
    std::shared_ptr<stroke> st = make_stroke(config, p);
    base_swimmer bed;
    shared_bed() {
        validate_case(config, p, g, *st);
        configure(bed, config, p, g, st);
        prepare(bed, config, p, g, true);
    }
};
const shared_bed& the_bed() {
    static const shared_bed b;
    return b;
}

template <class Scene>
std::size_t run_variant(const char* name) {
    const auto& b = the_bed();
    auto st = make_stroke(b.config, b.p);
    Scene s;
    configure(s, b.config, b.p, b.g, st);
    const std::size_t skipped = copy_bed(b.bed, s);
    st->start = s.time;
    std::get<0>(s.bodies).free = true;
    const auto steps0 = s.step_count;
    s.run(300);
    const auto& body = std::get<0>(s.bodies);
    bool finite = std::isfinite(body.s) && std::isfinite(body.axial_force);
    for (std::size_t i = 0; i < s.particles.size(); ++i) finite = finite && s.particles.x[i].allFinite() && s.particles.v[i].allFinite();
    double wing_load = 0;
    std::apply([&](const auto&... part) { ((wing_load += part.total().force.norm()), ...); }, body.parts);
    MESSAGE(std::string(name) << ": " << s.particles.size() << " particles (" << skipped << " left out), y = " << body.s
                 << " m, |F| on parts = " << wing_load << " N, stroke theta = " << st->theta(s.time) * 180 / std::numbers::pi);
    CHECK(s.step_count == steps0 + 300);
    CHECK(finite);
    CHECK(wing_load > 0);  // the swimmer is buried and loaded
    CHECK(s.removed_outside == 0);
    return skipped;
}
}  // namespace

TEST_CASE("the shared ci bed is a settled bed of the expected depth") {
    const auto& b = the_bed();
    const auto stats = measure_bed(b.bed, b.g, b.p.diameter);
    double z_max = 0;
    for (std::size_t i = 0; i < b.bed.particles.size(); ++i)
        z_max = std::max(z_max, b.bed.particles.x[i].z() + b.bed.particles.radius[i]);
    MESSAGE("ci bed: " << b.bed.particles.size() << " particles, phi0 = " << stats.phi << ", Z = " << stats.coordination
                       << ", top " << z_max << " m, KE ratio " << mean_ke_ratio(b.bed, b.p.diameter));
    CHECK(z_max <= b.g.height + 1e-12);
    CHECK(stats.phi > 0.5);
    CHECK(stats.phi < 0.66);
    CHECK(mean_ke_ratio(b.bed, b.p.diameter) < 1e-3);
}

TEST_CASE("every scene variant steps from the shared bed") {
    CHECK(run_variant<base_swimmer>("base") == 0);  // the bed was prepared around this swimmer
    CHECK(run_variant<frictionless_swimmer>("frictionless") == 0);
    run_variant<one_wing_swimmer>("one_wing");
    CHECK(run_variant<mid_body_swimmer>("mid_body") > 0);  // the extra part displaces particles
    CHECK(run_variant<rod_swimmer>("rods") > 0);
}

TEST_CASE("stroke: theta between theta_c and theta_o at constant omega, opening first") {
    stroke st;
    st.period = 2;
    st.start = 1;
    CHECK(st.theta(0.5) == doctest::Approx(st.theta_c));  // held closed before the start
    CHECK(st.theta(1.0) == doctest::Approx(st.theta_c));
    CHECK(st.theta(2.0) == doctest::Approx(st.theta_o));
    CHECK(st.theta(1.5) == doctest::Approx(50 * std::numbers::pi / 180));
    CHECK(st.theta(2.5) == doctest::Approx(50 * std::numbers::pi / 180));
    CHECK(st.opening(1.2));
    CHECK_FALSE(st.opening(2.2));
    CHECK(st.omega() == doctest::Approx(2 * 60 * std::numbers::pi / 180 / 2));
    CHECK(st.rate(2.2) == doctest::Approx(-st.omega()));
}

TEST_CASE("probe schedule: each probe at the step where the stroke reaches its angle, theta_c once per reversal") {
    stroke st;
    st.period = 0.5;
    const double dt = 2e-5, deg = std::numbers::pi / 180;
    const auto ev = probe_schedule({20 * deg, 50 * deg, 80 * deg}, st.theta_c, st.theta_o, st.period, dt, 3, 0.25);
    // static; per cycle opening 50, 80, closing 50, 20; the tail (0.25 T) reaches 50 deg opening of cycle 3
    REQUIRE(ev.size() == 1 + 3 * 4 + 1);
    CHECK(ev.front().is_static);
    CHECK(ev.front().step == 0);
    CHECK(ev.front().file_name() == "probes/static.h5");
    CHECK(ev.back().cycle == 3);
    CHECK(ev.back().opening);
    CHECK(ev.back().theta_deg == 50);
    for (std::size_t k = 0; k < ev.size(); ++k) {
        const double t = double(ev[k].step) * dt;
        // the stroke (scenes.hpp, tested above) at the probe's step is within one step's rotation of its angle
        CHECK(std::abs(st.theta(t) - ev[k].theta_deg * deg) <= st.omega() * dt);
        if (!ev[k].is_static && t > 0) CHECK(st.opening(t - dt / 2) == ev[k].opening);
        if (k > 0) CHECK(ev[k].step > ev[k - 1].step);  // sorted, and no instant probed twice
    }
    CHECK(ev[4].file_name() == "probes/c000_closing_20deg.h5");
    CHECK(ev[4].step == 25000);  // the end of cycle 0: T / dt
    CHECK_THROWS_WITH_AS(probe_schedule({85 * deg}, st.theta_c, st.theta_o, st.period, dt, 1, 0),
                         "analysis.probe_angles: 85 deg is outside the stroke [theta_c, theta_o] = [20, 80] deg",
                         tellin::error);
    CHECK(probe_schedule({}, st.theta_c, st.theta_o, st.period, dt, 3, 0).empty());
}

TEST_CASE("wing geometry: tips at (S/2 + L sin theta, L cos theta) and mirrored") {
    base_swimmer s;
    run_config c;
    const preset p = find_preset("tiny");
    auto st = make_stroke(c, p);
    st->start = 0;
    configure(s, c, p, make_geometry(c, p), st);
    auto& body = std::get<0>(s.bodies);
    const double t = 0.1, theta = st->theta(t), L = 15e-3, S = 11e-3;
    body.update_pose(t);
    const auto& right = std::get<0>(body.parts);
    const auto& left = std::get<1>(body.parts);
    const tellin::vec3 r_tip = right.origin + right.rotation * tellin::vec3(0, L / 2, 0);
    const tellin::vec3 l_tip = left.origin + left.rotation * tellin::vec3(0, L / 2, 0);
    CHECK(r_tip.x() == doctest::Approx(S / 2 + L * std::sin(theta)));
    CHECK(r_tip.y() == doctest::Approx(L * std::cos(theta)));
    CHECK(l_tip.x() == doctest::Approx(-S / 2 - L * std::sin(theta)));
    CHECK(l_tip.y() == doctest::Approx(L * std::cos(theta)));
    // opening: the right tip moves towards +x, i.e. the wing sweeps backwards (-y at the tip)
    CHECK(right.velocity_at(r_tip).x() > 0);
    CHECK(right.velocity_at(r_tip).y() < 0);
    // the right wing's local +x face is its outer face (away from x = 0)
    CHECK((right.rotation * tellin::vec3::UnitX()).x() > 0);
    CHECK((left.rotation * tellin::vec3::UnitX()).x() > 0);  // left wing: local +x is its inner face
}

TEST_CASE("bad geometry is refused with the numbers") {
    run_config c;
    preset p = find_preset("tiny");
    p.width = 30e-3;
    CHECK_THROWS_WITH_AS(validate_case(c, p, make_geometry(c, p), *make_stroke(c, p)), doctest::Contains("too small"),
                         tellin::input_error);
    c.theta_o_deg = 10;
    CHECK_THROWS_WITH_AS(validate_case(c, find_preset("tiny"), make_geometry(c, find_preset("tiny")), *make_stroke(c, find_preset("tiny"))),
                         doctest::Contains("theta_o"), tellin::input_error);
    CHECK_THROWS_AS(find_preset("huge"), tellin::input_error);
    CHECK_THROWS_AS(parse_angles("25, abc"), tellin::input_error);
    CHECK(parse_angles("25, 50,75").size() == 3);
}

#include <tellin/io/checkpoint.hpp>

#include <filesystem>
#include <numbers>

TEST_CASE("a swimmer run restarted from its checkpoint continues bit-identically") {
    const auto& b = the_bed();
    auto fresh = [&](std::shared_ptr<stroke> st) {
        auto s = std::make_unique<base_swimmer>();
        configure(*s, b.config, b.p, b.g, st);
        return s;
    };
    auto st = make_stroke(b.config, b.p);
    auto a = fresh(st);
    copy_bed(b.bed, *a);
    st->start = a->time;
    std::get<0>(a->bodies).free = true;
    a->run(200);
    const auto path = (std::filesystem::temp_directory_path() / "tellin_swimmer_restart.h5").string();
    tellin::io::write_checkpoint(*a, path, "test");
    a->run(200);
    auto st2 = make_stroke(b.config, b.p);
    st2->start = st->start;
    auto c = fresh(st2);  // configured as at the start: body held (free = false) until the checkpoint says otherwise
    tellin::io::read_checkpoint(*c, path, "test");
    c->run(200);
    const auto& ba = std::get<0>(a->bodies);
    const auto& bc = std::get<0>(c->bodies);
    CHECK(bc.free);
    CHECK(ba.s == bc.s);
    CHECK(ba.s_dot == bc.s_dot);
    bool same = a->particles.size() == c->particles.size();
    for (std::size_t i = 0; same && i < a->particles.size(); ++i) same = a->particles.x[i] == c->particles.x[i];
    CHECK(same);
    std::filesystem::remove(path);
}

TEST_CASE("extreme swimmer masses (0.012 g, 1370 g) at T = 0.05 s and dt = 1e-5 s stay stable over many strokes") {
    const auto& b = the_bed();
    for (double mass : {0.012e-3, 1.37}) {
        run_config c = b.config;
        c.mass = mass;
        c.period = 0.05;
        c.dt = 1e-5;
        auto st = make_stroke(c, b.p);
        base_swimmer s;
        configure(s, c, b.p, b.g, st);
        copy_bed(b.bed, s);
        st->start = s.time;
        auto& body = std::get<0>(s.bodies);
        body.free = true;
        s.initialize();
        double y_min = 0, y_max = 0;
        bool finite = true;
        for (int k = 0; k < 4 * 5000; ++k) {  // 4 cycles, 8 strokes
            s.step();
            finite = finite && std::isfinite(body.s) && std::isfinite(body.s_dot);
            y_min = std::min(y_min, body.s);
            y_max = std::max(y_max, body.s);
        }
        double v_max = 0;
        for (const auto& v : s.particles.v) v_max = std::max(v_max, v.norm());
        MESSAGE("m_s = " << mass * 1e3 << " g: y in [" << y_min << ", " << y_max << "] m, final ydot " << body.s_dot
                         << " m/s, max particle speed " << v_max << " m/s, removed " << s.removed_outside);
        CHECK(finite);
        CHECK(std::max(-y_min, y_max) < 0.25 * b.g.width);  // swims, but stays well inside the container
        CHECK(v_max < 5.0);  // wing tips move at omega L = 0.63 m/s
        // At T = 0.05 s the wings throw grains up at ~0.7 m/s (3 cm ballistic
        // rise): a few may splash out over the open top and be removed (1 and
        // then 2 of ~1500 seen with the 1370 g swimmer, depending on
        // round-off); an instability would eject many.
        CHECK(s.removed_outside <= s.particles.local_count() / 100);
    }
}
