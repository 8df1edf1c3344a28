// Contact analyses on hand-built configurations with known answers: force
// statistics and thresholds on a lattice, strong contacts in a box, Z per
// zone, the in-situ and snapshot paths, face forces, angle schedule.
#include <doctest/doctest.h>
#include <tellin/analysis/contact_snapshot_io.hpp>
#include <tellin/analysis/face_forces.hpp>
#include <tellin/analysis/force_statistics.hpp>
#include <tellin/analysis/phase_average.hpp>
#include <tellin/analysis/series.hpp>
#include <tellin/analysis/strong_contacts.hpp>
#include <tellin/analysis/zones.hpp>
#include <tellin/io/snapshot.hpp>
#include <tellin/io/time_series.hpp>
#include <tellin/scene/scene.hpp>

#include <filesystem>
#include <numbers>

#include "scallop/scenes.hpp"
#include "support.hpp"

using namespace tellin;
using namespace tellin::analysis;

namespace {

constexpr double mm = 1e-3, uN = 1e-6;

/// n^3 simple cubic lattice, spacing a, sites at (i, j, k) a; nearest
/// neighbours in contact at the midpoint. force(dir, contact_number) sets |F|.
template <class F>
contact_snapshot lattice(int n, double a, F&& force) {
    contact_snapshot c;
    auto site = [&](int i, int j, int k) { return std::size_t((i * n + j) * n + k); };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) c.position.push_back(a * vec3(i, j, k));
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k)
                for (int dir = 0; dir < 3; ++dir) {
                    const int q[3] = {i + (dir == 0), j + (dir == 1), k + (dir == 2)};
                    if (q[0] >= n || q[1] >= n || q[2] >= n) continue;
                    const std::size_t a_ = site(i, j, k), b_ = site(q[0], q[1], q[2]);
                    c.add_pair(a_, b_, (c.position[a_] + c.position[b_]) / 2, force(dir, c.pair_count()));
                }
    return c;
}

/// Forces 1, 2, ..., 2700 uN, each once, scattered over the lattice.
contact_snapshot permuted_lattice() {
    return lattice(10, mm, [](int, std::size_t m) { return double(1 + (m * 7919) % 2700) * uN; });
}

}  // namespace

TEST_CASE("test_force_statistics: P(F), S(F) and the thresholds on a lattice with forces 1..2700 uN") {
    const auto c = permuted_lattice();
    REQUIRE(c.pair_count() == 2700);  // 3 x 10 x 10 x 9 nearest-neighbour contacts
    CHECK(mean_force(c.force) == doctest::Approx(1350.5 * uN).epsilon(1e-14));
    CHECK(survival(c.force, 2000.5 * uN) == doctest::Approx(700.0 / 2700));
    CHECK(survival(c.force, 1 * uN) == 1.0);

    // quantile: exactly floor(q N) forces strictly above F_c = S^-1(q)
    for (auto [q, top, fc] : {std::tuple{1e-3, 2, 2698.0}, {1e-2, 27, 2673.0}, {0.1, 270, 2430.0}}) {
        const double f_c = quantile_threshold(c.force, q);
        CHECK(f_c == doctest::Approx(fc * uN).epsilon(1e-14));
        std::size_t above = 0;
        for (double f : c.force) above += f > f_c;
        CHECK(above == std::size_t(top));
        CHECK(survival(c.force, f_c) >= q);             // F_c itself is not in the top fraction
        CHECK(survival(c.force, f_c * (1 + 1e-12)) <= q);
    }
    // mean multiples: 1.5 <F> = 2025.75 uN leaves 2700 - 2025 = 675 above
    const double k15 = mean_threshold(c.force, 1.5);
    CHECK(k15 == doctest::Approx(2025.75 * uN));
    std::size_t above = 0;
    for (double f : c.force) above += f > k15;
    CHECK(above == 675);

    // log bins over [0.955, 9550) uN, 4 per decade (edges off the integer forces, so no ties at an edge)
    const auto h = log_distribution(c.force, 0.955 * uN, 9550 * uN, 16);
    REQUIRE(h.edges.size() == 17);
    CHECK(h.edges[4] == doctest::Approx(9.55 * uN));
    CHECK(h.edges[12] == doctest::Approx(955 * uN));
    CHECK(h.survival[0] == 1.0);
    CHECK(h.survival[8] == doctest::Approx(2605.0 / 2700));   // forces >= 95.5 uN: 96..2700
    CHECK(h.survival[12] == doctest::Approx(1745.0 / 2700));  // forces >= 955 uN: 956..2700
    CHECK(h.survival[16] == 0.0);
    double integral = 0;
    for (std::size_t b = 0; b < 16; ++b) integral += h.density[b] * (h.edges[b + 1] - h.edges[b]);
    CHECK(integral == doctest::Approx(1.0).epsilon(1e-12));
    // bin [955, 1698.2) uN holds 956..1698 -> 743 forces
    CHECK(h.density[12] * 2700 * (h.edges[13] - h.edges[12]) == doctest::Approx(743));
    CHECK(h.centre[12] == doctest::Approx(std::sqrt(h.edges[12] * h.edges[13])));
    // F/<F>: S at 2000.5/1350.5 is the same 700/2700
    const auto hn = normalised_log_distribution(c.force, 2000.5 / 1350.5, 10, 1);
    CHECK(hn.survival[0] == doctest::Approx(700.0 / 2700));
    MESSAGE("lattice: <F> = " << mean_force(c.force) / uN << " uN, F_c(q=1e-3) = " << quantile_threshold(c.force, 1e-3) / uN
                              << " uN, S(955 uN) = " << h.survival[12]);
}

TEST_CASE("test_strong_contacts: N_c and N_ROI in a box on a lattice with direction-dependent forces") {
    // x contacts 2 mN, y contacts 1 mN, z contacts 0.5 mN
    const auto c = lattice(10, mm, [](int dir, std::size_t) { return dir == 0 ? 2 * mm : dir == 1 ? 1 * mm : 0.5 * mm; });
    // box [-0.25, 4.25] mm per axis: the 5 x 5 x 5 block of sites 0..4, its 3 x 5 x 5 x 4 = 300 inner contacts
    region_of_interest roi{vec3::Constant(2 * mm), vec3::Constant(4.5 * mm)};
    auto n = count_strong(c, roi, 1.5 * mm);
    CHECK(n.total == 300);
    CHECK(n.strong == 100);  // the x contacts
    CHECK(n.fraction() == doctest::Approx(1.0 / 3));
    CHECK(count_strong(c, roi, 0.75 * mm).strong == 200);
    CHECK(count_strong(c, roi, 2 * mm).strong == 0);  // strictly greater than F_c
    // the box moved by 2 mm in y (with the swimmer): y sites 2..6 -> same counts; moved to y sites 7..11 -> 3 rows left
    roi.centre.y() += 2 * mm;
    CHECK(count_strong(c, roi, 1.5 * mm).total == 300);
    roi.centre.y() += 5 * mm;  // y in [6.75, 11.25]: sites 7, 8, 9
    n = count_strong(c, roi, 1.5 * mm);
    CHECK(n.total == 5 * 3 * 4 + 5 * 2 * 5 + 5 * 3 * 4);  // x: 5 (z) x 3 (y) x 4; y: 2 per column x 25; z: 4 x 15
    CHECK(n.strong == 60);
    // eq. (3.1) and its intensive form
    const auto d = delta_strong({30, 100}, {10, 80});
    CHECK(d.delta_nc == 20);
    CHECK(d.delta_fraction == doctest::Approx(0.3 - 0.125));
    CHECK(mean_delta_strong({{30, 100}, {50, 100}}, {{10, 80}, {10, 80}}).delta_nc == doctest::Approx(30));
    // the paper's recipe on the permuted lattice: top 0.1 % of the whole system
    CHECK(reference_threshold(permuted_lattice()) == doctest::Approx(2698 * uN));
    CHECK(snapshot_threshold(permuted_lattice(), {threshold_rule::mean_multiple, 2}) == doctest::Approx(2701 * uN));
}

TEST_CASE("test_roi_follows_the_swimmer: centred on the hub midpoint at the hub depth") {
    scallop::base_swimmer s;
    scallop::geometry g;
    auto st = std::make_shared<scallop::stroke>();
    scallop::build_swimmer(s, g, st, 0.6e-3);
    auto& body = std::get<0>(s.bodies);
    body.free = true;  // held (s = 0) until the stroke starts otherwise
    body.s = 3 * mm;
    body.update_pose(0);
    const auto roi = roi_around(body);
    CHECK((roi.centre - vec3(0, 3 * mm, g.hub_z())).norm() < 1e-15);
    CHECK((roi.size - vec3(55, 40, 25) * mm).norm() < 1e-15);
}

TEST_CASE("test_zone_coordination: Z in zones I and II with known contacts, walls and swimmer counted") {
    // a wing along +y from a hub at the origin, 15 x 15 x 1 mm, d = 1 mm, reach 5 d
    wing_frame w;
    contact_snapshot c;
    const double half_c = 0.5 * mm, reach = 5 * mm;
    // particles beside both faces at r = 1.5, 4.5, ..., 13.5 mm; particle (j, side) gets j + 3 pair contacts
    // (with a far reservoir particle) and one boundary contact on the +x side
    c.position.push_back(vec3(40, 40, 40) * mm);  // reservoir, index 0
    for (double side : {1.0, -1.0})
        for (int j = 0; j < 5; ++j) {
            const std::size_t i = c.position.size();
            c.position.push_back(vec3(side * (half_c + 2 * mm), (1.5 + 3 * j) * mm, 0.3 * mm * j));
            for (int m = 0; m < j + 3; ++m) c.add_pair(i, 0, c.position[i], 1e-4);
            if (side > 0) {
                c.boundary_particle.push_back(i);
                c.boundary.push_back(6);  // e.g. the wing
            }
        }
    // outside: beyond the reach, beyond the tip, behind the hub, above the wing; all with many contacts
    for (vec3 x : {vec3(half_c + 5.5 * mm, 5 * mm, 0), vec3(2 * mm, 15.5 * mm, 0), vec3(2 * mm, -0.5 * mm, 0), vec3(2 * mm, 5 * mm, 7.6 * mm),
                   vec3(0.2 * mm, 5 * mm, 0)}) {
        const std::size_t i = c.position.size();
        c.position.push_back(x);
        for (int m = 0; m < 12; ++m) c.add_pair(i, 0, x, 1e-4);
    }
    // r_g = 6 mm: zone II = j 0, 1 (Z 4, 5 | 3, 4 -> 4.0), zone I = j 2..4 (Z 6, 7, 8 | 5, 6, 7 -> 6.5)
    const double r_g = gyration_distance(6e-3, std::numbers::pi / 2, 1.0);
    CHECK(r_g == doctest::Approx(6 * mm));
    auto z = coordination_in_zones(c, {w}, r_g, reach);
    CHECK(z.n_hub == 4);
    CHECK(z.n_tip == 6);
    CHECK(z.z_hub == doctest::Approx(4.0));
    CHECK(z.z_tip == doctest::Approx(6.5));
    // r_g = 9 mm moves j = 2 to zone II: (4 + 5 + 6 + 3 + 4 + 5) / 6 = 4.5; zone I (7, 8, 6, 7) -> 7
    z = coordination_in_zones(c, {w}, gyration_distance(9e-3, std::numbers::pi / 6, 0.5), reach);
    CHECK(z.n_hub == 6);
    CHECK(z.z_hub == doctest::Approx(4.5));
    CHECK(z.z_tip == doctest::Approx(7.0));
    // the same wing twice: particles are counted once per zone
    z = coordination_in_zones(c, {w, w}, r_g, reach);
    CHECK(z.n_tip == 6);
    CHECK(z.z_tip == doctest::Approx(6.5));
    // without the boundary contacts Z would be 3.5 in zone II: they are counted
    CHECK(contacts_per_particle(c, false)[1] == 3);
    CHECK(contacts_per_particle(c, true)[1] == 4);
}

TEST_CASE("test_wing_frames: live scallop wings agree with the angle-built frames") {
    scallop::base_swimmer s;
    scallop::geometry g;
    auto st = std::make_shared<scallop::stroke>();
    st->period = 2;
    scallop::build_swimmer(s, g, st, 0.6e-3);
    auto& body = std::get<0>(s.bodies);
    body.free = true;
    body.s = -2 * mm;
    const double t = 0.5;  // opening, theta = 20 + 30 = 50 deg
    body.update_pose(t);
    const double theta = st->theta(t);
    CHECK(theta * 180 / std::numbers::pi == doctest::Approx(50));
    const auto frames = wing_frames(body);
    REQUIRE(frames.size() == 2);
    for (int k = 0; k < 2; ++k) {
        const auto ref = scallop_wing(k == 0 ? 1 : -1, theta, g.gap, body.s, g.hub_z());
        CHECK((frames[k].hub - ref.hub).norm() < 1e-15);
        CHECK((frames[k].along - ref.along).norm() < 1e-14);
        CHECK(std::abs(std::abs(frames[k].normal.dot(ref.normal)) - 1) < 1e-14);
        CHECK(frames[k].length == doctest::Approx(15 * mm));
    }
    // face forces: inner is the face towards x = 0 (right wing -x = face 1, left wing +x = face 0)
    auto& right = std::get<0>(body.parts);
    auto& left = std::get<1>(body.parts);
    for (int f = 0; f < 6; ++f) right.faces[f].force = left.faces[f].force = vec3(0, f + 1, 0);
    const auto fr = wing_face_fy(right), fl = wing_face_fy(left);
    CHECK(fr[inner] == 2);
    CHECK(fr[outer] == 1);
    CHECK(fr[hub_end] == 4);
    CHECK(fr[tip_end] == 3);
    CHECK(fl[inner] == 1);
    CHECK(fl[outer] == 2);
}

TEST_CASE("test_in_situ_and_snapshot: contacts of a live scene and of its snapshot file") {
    // three spheres in a row on a floor, each overlapping its neighbour and the floor by 10 um
    using bed = scene<contact_model<plugins::hertz_viscoelastic>, integrate::velocity_verlet, field::gravity>;
    bed s;
    s.config.domain = test::big_domain();
    s.walls = {boundary::plane(vec3::Zero(), vec3::UnitZ(), "floor")};
    const double r = 0.5 * mm, xi = 10e-6;
    for (int k = 0; k < 3; ++k) s.particles.add(vec3(k * (2 * r - xi), 0, r - xi), vec3::Zero(), r, test::rho);
    s.config.dt = 1e-7;
    s.config.record_pair_forces = true;
    s.initialize();
    const auto c = take_contacts(s);
    REQUIRE(c.pair_count() == 2);
    CHECK(c.boundary_particle.size() == 3);
    const auto z = contacts_per_particle(c);
    CHECK(z == std::vector<int>{2, 3, 2});
    // at rest the force is the Hertz elastic one: (4/3) E* sqrt(R) xi^{3/2}
    const double m = test::sphere_mass(r);
    const double expected = s.law.normal(xi, 0, r / 2, m / 2).total;
    CHECK(expected > 0);
    for (double f : c.force) CHECK(f == doctest::Approx(expected).epsilon(1e-12));
    // written and read back by particle ids
    const std::string path = (std::filesystem::temp_directory_path() / "tellin_analysis_snapshot.h5").string();
    io::write_snapshot(s, path);
    const auto back = read_contacts(path);
    CHECK(back.pair_count() == 2);
    CHECK(back.boundary_particle.size() == 3);
    CHECK(contacts_per_particle(back) == z);
    for (std::size_t k = 0; k < 2; ++k) {
        CHECK(back.force[k] == doctest::Approx(c.force[k]).epsilon(1e-15));
        CHECK((back.point[k] - c.point[k]).norm() < 1e-18);
    }
    std::filesystem::remove(path);
    std::filesystem::remove(io::xdmf_sidecar_path(path));
}

TEST_CASE("test_phase_average: angle schedule and theta bins over cycles") {
    const double deg = std::numbers::pi / 180;
    const auto ev = angle_schedule(20 * deg, 80 * deg, 2.0, 0, 2, {20 * deg, 50 * deg, 80 * deg});
    REQUIRE(ev.size() == 10);  // per cycle: 20 (opening start), 50 x 2, 80 once, 20 closing-end is the next start
    CHECK(ev[0].time == doctest::Approx(0.0));
    CHECK(ev[1].time == doctest::Approx(0.5));
    CHECK(ev[2].time == doctest::Approx(1.0));
    CHECK(ev[2].opening);
    CHECK(ev[3].time == doctest::Approx(1.5));
    CHECK(!ev[3].opening);
    CHECK(ev[4].time == doctest::Approx(2.0));  // 20 deg at the end of closing, t = T
    CHECK(ev[4].cycle == 0);
    CHECK(!ev[4].opening);
    CHECK(ev[5].opening);
    CHECK(ev[5].cycle == 1);
    theta_bins b(20 * deg, 80 * deg, 6);  // 10 deg bins
    b.add(52 * deg, true, 1.0);
    b.add(58 * deg, true, 3.0);
    b.add(55 * deg, false, 10.0);
    b.add(80 * deg, true, 7.0);  // theta_o falls in the last bin
    CHECK(b.mean(3, true) == doctest::Approx(2.0));
    CHECK(b.spread(3, true) == doctest::Approx(std::sqrt(2.0)));
    CHECK(b.mean(3, false) == doctest::Approx(10.0));
    CHECK(b.count(5, true) == 1);
    CHECK(b.centre(3) == doctest::Approx(55 * deg));
}

TEST_CASE("test_face_forces_from_series: phase average of Fy per face from a swimmer time series") {
    const std::string path = (std::filesystem::temp_directory_path() / "tellin_analysis_series.h5").string();
    std::filesystem::remove(path);
    {
        std::vector<std::string> cols{"t", "theta_deg", "opening"};
        for (const char* f : {"inner", "outer", "hub", "tip"}) cols.push_back(std::string("Fy_right_wing_") + f);
        io::time_series ts(path, cols);
        // two cycles at 45 deg opening: inner 1 then 3 mN; closing at 45 deg: inner -2 mN
        ts.append({0.1, 45, 1, 1e-3, 0, 0, 0});
        ts.append({0.6, 45, 0, -2e-3, 0, 0, 0});
        ts.append({1.1, 45, 1, 3e-3, 5e-3, 0, 0});
        ts.close();
    }
    const auto s = read_series(path);
    const auto prof = face_forces_from_series(s, {"right_wing"}, 20 * std::numbers::pi / 180, 80 * std::numbers::pi / 180, 6);
    CHECK(prof.of(0, inner).mean(2, true) == doctest::Approx(2e-3));
    CHECK(prof.of(0, inner).mean(2, false) == doctest::Approx(-2e-3));
    CHECK(prof.of(0, outer).mean(2, true) == doctest::Approx(2.5e-3));
    CHECK(face_forces_from_series(s, {"right_wing"}, 20 * std::numbers::pi / 180, 80 * std::numbers::pi / 180, 6, 1.0).of(0, inner).mean(2, true) ==
          doctest::Approx(3e-3));  // t_from skips the first cycle
    std::filesystem::remove(path);
}
