// boundary/wall_kernel.hpp: the vectorised wall contacts against the scalar boundary_contact.
#include <doctest/doctest.h>
#include <tellin/core/random.hpp>

#include "support.hpp"
#include "winged_bed.hpp"

using namespace tellin;
using test::two_wings;
using base = test::winged_bed;


// The walls' vectorised kernel (boundary/wall_kernel.hpp) against boundary_contact,
// the scalar path the scene takes when it tracks the energy budget: spinning
// particles pressed into walls, one of them sliding along its plane.
TEST_CASE("vectorised wall contacts agree with the scalar boundary_contact") {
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
