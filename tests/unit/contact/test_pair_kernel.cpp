// contact/pair_kernel.hpp: the vectorised pair kernel against an independent per-pair evaluation.
#include <doctest/doctest.h>
#include <tellin/core/random.hpp>
#include <tellin/scene/scene.hpp>

#include <omp.h>

#include "support.hpp"

using namespace tellin;

namespace {
using bed = scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>, integrate::velocity_verlet,
                  field::gravity>;

struct expected_pair {
    vec3 normal, tangential;  // on i
};

expected_pair reference_pair(const bed& s, std::size_t i, std::size_t j) {
    const auto& P = s.particles;
    const vec3 d = P.x[i] - P.x[j];
    const real dist = d.norm();
    const vec3 n = d / dist;
    const real xi = P.radius[i] + P.radius[j] - dist;
    const real r_eff = P.radius[i] * P.radius[j] / (P.radius[i] + P.radius[j]);
    const real m_eff = P.mass[i] * P.mass[j] / (P.mass[i] + P.mass[j]);
    const real ai = P.radius[i] - xi / 2, aj = P.radius[j] - xi / 2;
    // velocity of i's surface relative to j's at the contact point
    const vec3 v_rel = P.v[i] - P.v[j] + (ai * P.rot.w[i]).cross(-n) - (aj * P.rot.w[j]).cross(n);
    const real vn = v_rel.dot(n);
    const normal_force fn = s.law.normal(xi, -vn, r_eff, m_eff);
    // first evaluation: fresh spring (delta = 0), so F_t = -gamma_t v_t capped at mu F_n (eqs. 2.3-2.5)
    const vec3 vt = v_rel - vn * n;
    vec3 ft = -fn.damping * vt;
    const real cap = s.friction_pp.params.friction_coefficient * fn.total;
    if (ft.norm() > cap) ft *= cap / ft.norm();
    return {fn.total * n, ft};
}

void jittered_lattice(bed& s, int side, std::uint64_t seed) {
    rng gen(seed);
    const real d = 1e-3, spacing = 0.97 * d;
    s.config.domain = {vec3::Constant(-0.01), vec3::Constant(0.03)};
    for (int a = 0; a < side; ++a)
        for (int b = 0; b < side; ++b)
            for (int c = 0; c < side; ++c) {
                const vec3 x = spacing * vec3(a, b, c) + 0.03 * d * vec3(gen.uniform(-1, 1), gen.uniform(-1, 1), gen.uniform(-1, 1));
                const vec3 v(gen.uniform(-0.05, 0.05), gen.uniform(-0.05, 0.05), gen.uniform(-0.05, 0.05));
                const std::size_t k = s.particles.add(x, v, 0.5 * d * gen.uniform(0.94, 1.06), test::rho);
                s.particles.rot.w[k] = vec3(gen.uniform(-50, 50), gen.uniform(-50, 50), gen.uniform(-50, 50));
            }
}
}  // namespace

TEST_CASE("vectorised pair kernel = independent per-pair evaluation (forces, caps, gather), 1 and 2 threads") {
    for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        bed s;
        s.config.parallel.min_items = 0;  // thread every loop, however small
        jittered_lattice(s, 9, 17);
        s.config.sort_on_rebuild = false;  // keep indices: the reference below uses them
        s.config.record_pair_forces = true;
        s.initialize();
        const std::size_t entries = s.neighbor_list().size();
        CHECK(entries % 64 != 0);  // the padded tail block is exercised
        std::vector<vec3> f(s.particles.local_count(), vec3::Zero());
        std::size_t contacts = 0, capped = 0;
        real worst = 0, scale = 0;
        s.for_each_pair_contact([&](std::size_t i, std::size_t j, const vec3&, const vec3& fn, const vec3& ft) {
            const expected_pair e = reference_pair(s, i, j);
            worst = std::max({worst, (fn - e.normal).norm(), (ft - e.tangential).norm()});
            scale = std::max(scale, e.normal.norm());
            const real mu_fn = s.friction_pp.params.friction_coefficient * e.normal.norm();
            capped += std::abs(e.tangential.norm() - mu_fn) < 1e-12 * mu_fn;
            f[i] += fn + ft;
            f[j] -= fn + ft;
            ++contacts;
        });
        // every touching pair of the lattice is found (brute force count)
        std::size_t touching = 0;
        const auto& P = s.particles;
        for (std::size_t i = 0; i < P.local_count(); ++i)
            for (std::size_t j = i + 1; j < P.local_count(); ++j)
                touching += (P.x[i] - P.x[j]).norm() < P.radius[i] + P.radius[j];
        CHECK(contacts == touching);
        CHECK(capped > 0);              // some contacts slide
        CHECK(capped < contacts);       // and some stick
        CHECK(worst < 1e-12 * scale);
        real worst_sum = 0, fscale = 0;
        for (std::size_t i = 0; i < P.local_count(); ++i) {
            const vec3 expected = f[i] + P.mass[i] * s.field.acceleration();
            worst_sum = std::max(worst_sum, (P.f[i] - expected).norm());
            fscale = std::max(fscale, expected.norm());
        }
        CHECK(worst_sum < 1e-12 * fscale);
        MESSAGE(threads << " thread(s): " << entries << " list entries, " << contacts << " contacts (" << capped
                        << " at the Coulomb cap), worst pair-force difference " << worst / scale
                        << " of the largest, worst particle-force difference " << worst_sum / fscale);
    }
    omp_set_num_threads(2);
}

TEST_CASE("unstage_loads: the kernel's per-lane rows become per-entry rows {f,0,t_i,0} and {-f,0,t_j,0}") {
    constexpr std::size_t lanes = 16;
    alignas(64) real rows9[9][lanes];
    alignas(64) real rows3[3][lanes];
    for (std::size_t c = 0; c < 9; ++c)
        for (std::size_t t = 0; t < lanes; ++t) rows9[c][t] = real(100 * c + t + 1) * (t % 3 == 0 ? -1 : 1);
    for (std::size_t c = 0; c < 3; ++c)
        for (std::size_t t = 0; t < lanes; ++t) rows3[c][t] = rows9[c][t];
    std::array<load_row<8>, lanes> on_i8, on_j8;
    std::array<load_row<4>, lanes> on_i4, on_j4;
    unstage_loads<8, lanes>(rows9, on_i8.data(), on_j8.data());
    unstage_loads<4, lanes>(rows3, on_i4.data(), on_j4.data());
    for (std::size_t t = 0; t < lanes; ++t) {
        for (std::size_t c = 0; c < 3; ++c) {
            CHECK(on_i8[t].v[c] == rows9[c][t]);
            CHECK(on_j8[t].v[c] == -rows9[c][t]);
            CHECK(on_i8[t].v[4 + c] == rows9[3 + c][t]);
            CHECK(on_j8[t].v[4 + c] == rows9[6 + c][t]);
            CHECK(on_i4[t].v[c] == rows3[c][t]);
            CHECK(on_j4[t].v[c] == -rows3[c][t]);
        }
        CHECK(on_i8[t].v[3] == 0);
        CHECK(on_i8[t].v[7] == 0);
        CHECK(on_j8[t].v[3] == 0);
        CHECK(on_j8[t].v[7] == 0);
        CHECK(on_i4[t].v[3] == 0);
        CHECK(on_j4[t].v[3] == 0);
    }
    // the register sum writes its parts back as three-vectors, force completed
    load_sum<8> sum(on_i8[1]);
    sum.add_force(1, 2, 3);
    real f[3], tq[3];
    sum.store(f, tq);
    for (std::size_t c = 0; c < 3; ++c) {
        CHECK(f[c] == rows9[c][1] + real(c + 1));
        CHECK(tq[c] == rows9[3 + c][1]);
    }
}
