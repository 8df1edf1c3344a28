// boundary/wall_kernel.hpp: the wall kernel's lanes against the scalar
// boundary_contact (scene/boundary_contact.hpp), loads and energy terms, with
// spins from the staged rows or from the lanes; and in a scene, the tracked
// run (one lane at a time) against the untracked one (whole registers).
#include <doctest/doctest.h>
#include <tellin/boundary/wall_kernel.hpp>
#include <tellin/core/random.hpp>
#include <tellin/scene/boundary_contact.hpp>
#include <tellin/scene/packed_rows.hpp>

#include <array>
#include <vector>

#include "support.hpp"
#include "winged_bed.hpp"

using namespace tellin;
using test::two_wings;
using base = test::winged_bed;


namespace {

// 32 particles about the plane y = 0 (most pressed into it), as the scalar
// boundary_contact's particle side: the contact laws' velocities and
// spins, the energy budget's (other values, to see which are read) and
// the loads it adds.
struct lane_particles {
    static constexpr bool rotation = true;
    static constexpr std::size_t n = 32;
    std::vector<vec3> x, v, w, ve, we, f, t, h;
    std::vector<real> r, m;
    explicit lane_particles(std::uint64_t seed) {
        tellin::rng rng(seed);
        auto jitter = [&](real a) { return vec3(a * (rng.uniform() - 0.5), a * (rng.uniform() - 0.5), a * (rng.uniform() - 0.5)); };
        for (std::size_t i = 0; i < n; ++i) {
            r.push_back(0.4e-3 + 0.1e-3 * rng.uniform());
            m.push_back(test::sphere_mass(r.back()));
            x.push_back(vec3(4e-3 * rng.uniform(), r.back() - (rng.uniform() - 0.2) * 4e-6, 4e-3 * rng.uniform()));
            v.push_back(jitter(0.02) - vec3(0, 0.01, 0));
            w.push_back(jitter(20));
            ve.push_back(v.back() + jitter(1e-3));
            we.push_back(w.back() + jitter(1));
            h.push_back(i % 3 ? jitter(1e-6) : vec3::Zero());
        }
        f.assign(n, vec3::Zero());
        t.assign(n, vec3::Zero());
    }
    [[nodiscard]] real radius(std::size_t i) const { return r[i]; }
    [[nodiscard]] real mass(std::size_t i) const { return m[i]; }
    [[nodiscard]] vec3 velocity(std::size_t i) const { return v[i]; }
    [[nodiscard]] vec3 spin(std::size_t i) const { return w[i]; }
    [[nodiscard]] vec3 energy_velocity(std::size_t i) const { return ve[i]; }
    [[nodiscard]] vec3 energy_spin(std::size_t i) const { return we[i]; }
    void add_force(std::size_t i, const vec3& g) { f[i] += g; }
    void add_torque(std::size_t i, const vec3& g) { t[i] += g; }
};

// The kernel on the particles' lanes (spins in the rows when Spin, else in
// lanes.spin), compared lane by lane with boundary_contact, bit for bit.
template <bool Spin, bool Track>
void kernel_against_scalar(std::size_t valid) {
    using rows = packed_rows<Spin>;
    lane_particles p(17 + valid);
    plugins::hertz_viscoelastic law;
    plugins::mindlin_coulomb friction;
    boundary::plane wall;
    wall.point = vec3::Zero();
    wall.normal = vec3::UnitY();
    wall.velocity = vec3(0.01, 0, 0.02);  // sliding within its plane
    const real dt = 1e-6;
    std::vector<quad> q(p.n * rows::groups);
    wall_lanes<rows::groups, lane_particles::n> lanes{};
    for (std::size_t i = 0; i < p.n; ++i) {
        rows::pack(q.data(), i, to_v3(p.x[i]), to_v3(p.v[i]), to_v3(p.w[i]), p.r[i], p.m[i]);
        lanes.index[i] = index_t(i < valid ? i : 0);
        for (std::size_t c = 0; c < 3; ++c) {
            lanes.history[c][i] = p.h[i][c];
            lanes.spin[c][i] = Spin ? real(0) : p.w[std::size_t(lanes.index[i])][c];
        }
    }
    stage_block(q.data(), lanes.index, lanes.particle);
    struct sampler {
        const lane_particles* p;
        [[nodiscard]] vec3 velocity(std::size_t i) const { return p->ve[i]; }
        [[nodiscard]] vec3 spin(std::size_t i) const { return p->we[i]; }
    };
    wall_block_kernel<Track>(law, friction, wall, valid, lanes, dt, sampler{&p});
    std::size_t touching = 0;
    for (std::size_t i = 0; i < valid; ++i) {
        const real dist = wall.distance(p.x[i]);
        vec3 h = p.h[i];
        std::array<real, 4> e{};
        vec3 force = vec3::Zero();
        if (dist < p.r[i]) {
            force = boundary_contact(law, friction, p, i, wall.normal, dist, wall.velocity, dt, h, wall.velocity, &e);
            ++touching;
        } else {
            h.setZero();
        }
        CHECK(vec3(lanes.load[0][i], lanes.load[1][i], lanes.load[2][i]) == force);
        CHECK(vec3(lanes.load[3][i], lanes.load[4][i], lanes.load[5][i]) == p.t[i]);
        CHECK(vec3(lanes.history[0][i], lanes.history[1][i], lanes.history[2][i]) == h);
        if constexpr (Track) CHECK(lanes.energy[i] == e);
    }
    CHECK(touching > valid / 2);
    for (std::size_t i = valid; i < p.n; ++i) CHECK(lanes.load[0][i] == 0);  // padding is masked
}

}  // namespace

TEST_CASE("the wall kernel's lanes give boundary_contact's loads, histories and energy terms, bit for bit") {
    for (std::size_t valid : {std::size_t(32), std::size_t(21)}) {
        kernel_against_scalar<true, false>(valid);
        kernel_against_scalar<true, true>(valid);
        kernel_against_scalar<false, false>(valid);  // the spins from lanes.spin (rows without spin)
        kernel_against_scalar<false, true>(valid);
    }
}

// The tracked run (the wall kernel one lane at a time, with the energy
// terms) against the untracked one (whole registers): spinning particles
// pressed into walls, one of them sliding along its plane.
TEST_CASE("wall contacts: the tracked and the untracked kernel agree") {
    auto setup = [](base& s, bool scalar) {
        const aabb box{vec3::Zero(), vec3(6e-3, 6e-3, 6e-3)};
        s.config.domain = {vec3::Constant(-1e-3), vec3::Constant(8e-3)};
        s.config.track_energy = scalar;
        s.config.characteristic_speed = 0.1;
        s.walls.place(box);
        s.walls[boundary::x_lo].velocity = vec3(0, 0.05, 0.02);  // x_lo slides within its plane
        std::get<0>(s.bodies).origin0 = vec3(3e-3, 3e-3, 30e-3);  // the wings far above the box
        tellin::rng rng(11);
        for (int k = 0; k < 40; ++k) {
            const real r = 0.4e-3 + 0.1e-3 * rng.uniform();
            vec3 p(1e-3 + 4e-3 * rng.uniform(), 1e-3 + 4e-3 * rng.uniform(), 1e-3 + 4e-3 * rng.uniform());
            const int axis = k % 3;
            const real into = rng.uniform() - 0.2;  // most overlap the wall, some not yet
            p[axis] = k % 2 ? box.hi[axis] - r + into * 4e-6 : r - into * 4e-6;
            vec3 v(0.02 * (rng.uniform() - 0.5), 0.02 * (rng.uniform() - 0.5), 0.02 * (rng.uniform() - 0.5));
            v[axis] = k % 2 ? 0.01 : -0.01;  // towards the wall
            s.particles.add(p, v, r, test::rho);
            s.particles.rot.w.back() = vec3(20 * (rng.uniform() - 0.5), 20 * (rng.uniform() - 0.5), 20 * (rng.uniform() - 0.5));
        }
    };
    base vec, sca;
    setup(vec, false);
    setup(sca, true);
    std::size_t touching = 0;
    for (int round = 0; round < 4; ++round) {  // history builds up over the steps
        vec.run(10);
        sca.run(10);
        const std::size_t n = vec.particles.size();
        REQUIRE(n == sca.particles.size());
        real f_scale = 0, df = 0, dt = 0, dx = 0;
        for (std::size_t i = 0; i < n; ++i) {
            f_scale = std::max(f_scale, vec.particles.f[i].norm());
            df = std::max(df, (vec.particles.f[i] - sca.particles.f[i]).norm());
            dt = std::max(dt, (vec.particles.rot.t[i] - sca.particles.rot.t[i]).norm());
            dx = std::max(dx, (vec.particles.x[i] - sca.particles.x[i]).norm());
        }
        touching = 0;
        vec.for_each_boundary_contact([&](std::size_t, std::size_t, const vec3&) { ++touching; });
        CHECK(touching > 10);
        CHECK(df <= 1e-12 * f_scale);
        CHECK(dt <= 1e-12 * f_scale * 1e-3);
        CHECK(dx <= 1e-15);
        std::size_t h_nonzero = 0;
        for (std::size_t w = 0; w < vec.walls.size(); ++w) {
            const auto& a = vec.wall_contacts()[w];
            const auto& b = sca.wall_contacts()[w];
            REQUIRE(a.size() == b.size());
            for (std::size_t k = 0; k < a.size(); ++k) {
                CHECK((a.history.values[k] - b.history.values[k]).norm() <= 1e-12 * (1e-9 + b.history.values[k].norm()));
                h_nonzero += b.history.values[k].squaredNorm() > 0;
            }
        }
        CHECK(h_nonzero > 5);
    }
    MESSAGE("wall contacts touching: " << touching);
}
