// Mobilised particles, displacements matched by id, and the particle frame
// read back from a snapshot (tellin/analysis/mobilised.hpp,
// displacement.hpp, particle_frame.hpp).
#include <tellin/analysis/coarse_grain.hpp>
#include <tellin/analysis/displacement.hpp>
#include <tellin/analysis/mobilised.hpp>
#include <tellin/analysis/particle_frame_io.hpp>
#include <tellin/io/snapshot.hpp>
#include <tellin/particles/store.hpp>

#include <doctest/doctest.h>
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

using namespace tellin;

namespace {

constexpr double mm = 1e-3;
constexpr double rho = 1050;

// A stand-in for a scene with exactly what io::write_snapshot reads, so the
// reader is tested on the real writer without compiling a scene.
struct snapshot_scene {
    static constexpr bool has_rotation = false;
    particle_store<false> particles;
    double time = 0.125;
    std::uint64_t step_count = 12500;
    template <class F>
    void for_each_pair_contact(F&&) const {}
    template <class F>
    void for_each_boundary_contact(F&&) const {}
};

}  // namespace

TEST_CASE("mobilised particles: mass and momentum above 0.33 omega L") {
    const double omega = 2 * (80.0 - 20.0) * std::numbers::pi / 180 / 2.0;  // base case, T = 2 s
    const double L = 15 * mm;
    const double vt = 0.33 * omega * L;  // threshold speed
    // Speeds 0.5, 0.999, 1 (not counted: strictly above), 1.001, 2, 10 thresholds, in mixed directions.
    const std::vector<double> factors{0.5, 0.999, 1.0, 1.001, 2.0, 10.0};
    const std::vector<vec3> dirs{vec3(1, 0, 0), vec3(0, -1, 0), vec3(0, 0, 1), vec3(0.6, 0.8, 0), vec3(0, 0.6, -0.8),
                                 vec3(-1, 0, 0)};
    particle_store<false> P;
    for (std::size_t k = 0; k < factors.size(); ++k)
        P.add(vec3(k * mm, 0, 0), factors[k] * vt * dirs[k], (0.4 + 0.05 * k) * mm, rho);
    const auto r = analysis::mobilised(P, omega, L);
    CHECK(r.threshold == doctest::Approx(vt));
    CHECK(r.count == 3);
    const double m3 = P.mass[3], m4 = P.mass[4], m5 = P.mass[5];
    CHECK(r.mass == doctest::Approx(m3 + m4 + m5).epsilon(1e-14));
    CHECK(r.momentum == doctest::Approx(vt * (1.001 * m3 + 2 * m4 + 10 * m5)).epsilon(1e-14));

    // The same from a frame (masses from the density, as after a snapshot),
    // and a configurable factor.
    auto f = analysis::frame_of(P);
    f.mass.clear();
    CHECK_THROWS(analysis::mobilised(f, omega, L));
    analysis::set_masses(f, rho);
    const auto r2 = analysis::mobilised(f, omega, L);
    CHECK(r2.count == 3);
    CHECK(r2.mass == doctest::Approx(r.mass).epsilon(1e-14));
    const auto r3 = analysis::mobilised(f, omega, L, 0.33 * 1.5);  // 1.5 thresholds: only 2 and 10
    CHECK(r3.count == 2);
    CHECK(r3.momentum == doctest::Approx(vt * (2 * m4 + 10 * m5)).epsilon(1e-14));
    CHECK(analysis::mobilised(f, 0.0, L).count == 6);  // omega = 0: everything that moves
}

TEST_CASE("displacements: matched by id after the store is re-sorted; the > 5x mean set") {
    std::mt19937_64 gen(3);
    std::uniform_real_distribution<double> u(0, 1);
    particle_store<false> P;
    const int n = 400;
    for (int k = 0; k < n; ++k) P.add(vec3(u(gen), u(gen), u(gen)) * 20 * mm, vec3::Zero(), 0.5 * mm, rho);
    const auto before = analysis::frame_of(P, 0.0);

    // Every particle moves by a small known step, ten of them by a large one.
    auto step = [](particle_id id) {
        const vec3 small(1e-5 * std::cos(double(id)), 1e-5 * std::sin(double(id)), 2e-6);
        return id % 40 == 7 ? vec3(3e-4, -2e-4, 1e-4) : small;
    };
    for (std::size_t i = 0; i < P.local_count(); ++i) P.x[i] += step(P.id[i]);
    // The engine re-sorts particles: shuffle the store, then
    // delete two particles and insert one.
    std::vector<std::size_t> perm(P.local_count());
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), gen);
    P.permute(perm);
    P.remove_if([&](std::size_t i) { return P.id[i] == 5 || P.id[i] == 123; });
    P.add(vec3(1, 1, 1) * mm, vec3::Zero(), 0.5 * mm, rho);
    const auto after = analysis::frame_of(P, 0.1);

    const auto d = analysis::displacements(before, after);
    CHECK(d.size() == std::size_t(n - 2));
    CHECK(d.only_in_first == 2);
    CHECK(d.only_in_second == 1);
    double sum = 0, worst = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
        worst = std::max(worst, (d.displacement[k] - step(d.id[k])).norm());
        sum += step(d.id[k]).norm();
    }
    CHECK(worst < 1e-17);  // (x + s) - x rounds at ulp(2e-2 m)
    CHECK(d.mean == doctest::Approx(sum / double(d.size())).epsilon(1e-12));
    // The large set: exactly the ids 7, 47, 87, ... (all present).
    std::vector<particle_id> large;
    for (auto k : d.large) large.push_back(d.id[k]);
    std::sort(large.begin(), large.end());
    std::vector<particle_id> expected;
    for (particle_id id = 7; id < particle_id(n); id += 40) expected.push_back(id);
    CHECK(large == expected);
    MESSAGE("displacements: mean " << d.mean << " m, " << d.large.size() << " particles above 5x mean");
    // A different factor: 20x the mean (3.74e-4 / 1.93e-5 = 19.3) leaves none.
    CHECK(analysis::displacements(before, after, 20.0).large.empty());

    // Relative to a moving swimmer: subtract its motion.
    const auto rel = analysis::displacements(before, after, 5.0, vec3(0, 1e-5, 0));
    CHECK((rel.displacement[0] - (d.displacement[0] - vec3(0, 1e-5, 0))).norm() < 1e-17);

    // Duplicate ids are refused.
    auto dup = after;
    dup.id[1] = dup.id[0];
    CHECK_THROWS(analysis::displacements(before, dup));
}

TEST_CASE("displacement field: a uniform displacement of a lattice is reproduced in every bin") {
    analysis::particle_frame a, b;
    const double s = 1 * mm;
    for (int k = -6; k < 6; ++k)
        for (int j = -6; j < 6; ++j)
            for (int i = -6; i < 6; ++i) {
                a.position.push_back(vec3(i + 0.5, j + 0.5, k + 0.5) * s);
                a.velocity.push_back(vec3::Zero());
                a.radius.push_back(0.45 * s);
                a.id.push_back(a.id.size());
            }
    b = a;
    const vec3 d0(2e-5, -1e-5, 3e-6);
    for (auto& p : b.position) p += d0;
    std::reverse(b.position.begin(), b.position.end());
    std::reverse(b.id.begin(), b.id.end());
    const auto d = analysis::displacements(a, b);
    const auto g = analysis::grid::centred(vec3::Zero(), vec3::Constant(8 * s), 2 * s);  // inside the lattice
    const auto F = analysis::displacement_field(d, g);
    double worst = 0;
    for (std::size_t k = 0; k < g.size(); ++k) worst = std::max(worst, (F.velocity[k] - d0).norm() / d0.norm());
    CHECK(worst < 1e-13);
    CHECK(d.large.empty());
}

TEST_CASE("particle frame: read back from a snapshot equals the in-situ frame; same coarse-grained fields") {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / fmt::format("tellin_flow_{}", ::getpid());
    fs::create_directories(dir);
    snapshot_scene s;
    std::mt19937_64 gen(11);
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < 200; ++k)
        s.particles.add(vec3(u(gen), u(gen), u(gen)) * 10 * mm, vec3(u(gen) - 0.5, u(gen), 0.1) * 0.01,
                        (0.44 + 0.12 * u(gen)) * mm, rho);
    const std::string h5 = (dir / "snap.h5").string();
    io::write_snapshot(s, h5);

    const auto in_situ = analysis::frame_of_scene(s);
    auto read = analysis::read_particle_frame(h5);
    CHECK(read.time == s.time);
    CHECK(read.step == s.step_count);
    REQUIRE(read.size() == in_situ.size());
    CHECK(read.position == in_situ.position);
    CHECK(read.velocity == in_situ.velocity);
    CHECK(read.radius == in_situ.radius);
    CHECK(read.id == in_situ.id);
    CHECK(read.mass.empty());
    analysis::set_masses(read, rho);
    for (std::size_t k = 0; k < read.size(); ++k) CHECK(read.mass[k] == doctest::Approx(in_situ.mass[k]).epsilon(1e-14));

    const auto g = analysis::grid::centred(vec3::Constant(5 * mm), vec3::Constant(10 * mm), 2 * mm);
    analysis::field_accumulator from_store(g);
    from_store.add(s.particles);
    const auto A = from_store.finish();
    const auto B = analysis::coarse_grain(read, g);
    CHECK(A.phi == B.phi);
    CHECK(A.velocity == B.velocity);

    CHECK_THROWS_AS(analysis::read_particle_frame((dir / "missing.h5").string()), io_error);
    fs::remove_all(dir);
}
