// Which SIMD type for the contact kernels (issue 21): the Hertz + Mindlin
// response of scenarios' pair kernel (plugins/hertz_viscoelastic.hpp,
// plugins/mindlin_coulomb.hpp, contact/response.hpp: the same operations in
// the same order) written once over a scalar type S and run
//   scalar    S = double, one contact at a time, vectorisation disabled
//   autovec   S = double in an `omp simd` loop (how the kernels run today)
//   stdx      S = std::experimental::native_simd<double> (GCC 12 libstdc++)
//   xsimd     S = xsimd::batch<double> (Debian libxsimd-dev 8.1)
// on staged (SoA) contacts, as the pair kernel receives them. Prints ns per
// contact (median of repeats) and whether each result equals the scalar one
// bit for bit. Build and run: docs/performance/simd_choice/run.sh
#include <experimental/simd>
#include <xsimd/xsimd.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

namespace stdx = std::experimental;

struct scalar_ops {
    static double select(bool m, double a, double b) { return m ? a : b; }
    static double sqrt(double a) { return std::sqrt(a); }
    static double max(double a, double b) { return std::max(a, b); }
    static double load(const double* p) { return *p; }
    static void store(double* p, double v) { *p = v; }
    static constexpr std::size_t width = 1;
};
struct stdx_ops {
    using S = stdx::native_simd<double>;
    static S select(const S::mask_type& m, const S& a, const S& b) {
        S r = b;
        stdx::where(m, r) = a;
        return r;
    }
    static S sqrt(const S& a) { return stdx::sqrt(a); }
    static S max(const S& a, const S& b) { return stdx::max(a, b); }
    static S load(const double* p) { return S(p, stdx::element_aligned); }
    static void store(double* p, const S& v) { v.copy_to(p, stdx::element_aligned); }
    static constexpr std::size_t width = S::size();
};
struct xsimd_ops {
    using S = xsimd::batch<double>;
    static S select(const S::batch_bool_type& m, const S& a, const S& b) { return xsimd::select(m, a, b); }
    static S sqrt(const S& a) { return xsimd::sqrt(a); }
    static S max(const S& a, const S& b) { return xsimd::max(a, b); }
    static S load(const double* p) { return S::load_unaligned(p); }
    static void store(double* p, const S& v) { v.store_unaligned(p); }
    static constexpr std::size_t width = S::size;
};

enum col { dx, dy, dz, ri, rj, mi, mj, vx, vy, vz, hx, hy, hz, ncol };
enum out { fx, fy, fz, ohx, ohy, ohz, nout };
struct params {
    double estar = 1.0e6 / (1 - 0.34 * 0.34), a_gamma = 1.63e-5, mu = 0.4, dt = 1e-5;
};

// One contact (or one batch of them) at k: the response of the pair kernel.
template <class Ops, class S>
inline void respond(const params& p, const double* const* in, double* const* o, std::size_t k) {
    auto L = [&](int c) { return Ops::load(in[c] + k); };
    const S ddx = L(dx), ddy = L(dy), ddz = L(dz), r_i = L(ri), r_j = L(rj), m_i = L(mi), m_j = L(mj);
    const S rsum = r_i + r_j;
    const S dist2 = ddx * ddx + ddy * ddy + ddz * ddz;
    const auto touch = dist2 < rsum * rsum;
    const S dist = Ops::select(touch, Ops::sqrt(Ops::select(touch, dist2, rsum * rsum)), rsum);
    const S xi = rsum - dist;
    const S r_eff = r_i * r_j / rsum;
    const S m_eff = m_i * m_j / (m_i + m_j);
    (void)m_eff;
    const S inv = S(1) / dist;
    const S nx = ddx * inv, ny = ddy * inv, nz = ddz * inv;
    const S ux = L(vx), uy = L(vy), uz = L(vz);
    const S vn = ux * nx + uy * ny + uz * nz;
    // hertz_viscoelastic::normal
    const S s = S(p.estar) * Ops::sqrt(r_eff * xi);
    const S elastic = S(2.0 / 3.0) * s * xi;
    const S damping = s * S(p.a_gamma);
    const S dissipative = damping * -vn;
    const S total = Ops::max(elastic + dissipative, S(0));
    const S kt = S(4.0 / 3.0) * s;
    // mindlin_coulomb::tangential
    const S tx = ux - vn * nx, ty = uy - vn * ny, tz = uz - vn * nz;
    S hxv = L(hx), hyv = L(hy), hzv = L(hz);
    const S len2 = hxv * hxv + hyv * hyv + hzv * hzv;
    const S hn = hxv * nx + hyv * ny + hzv * nz;
    const S px = hxv - hn * nx, py = hyv - hn * ny, pz = hzv - hn * nz;
    const S proj2 = px * px + py * py + pz * pz;
    const auto has_proj = proj2 > S(0);
    const S keep = Ops::select(has_proj, Ops::sqrt(len2 / Ops::select(has_proj, proj2, S(1))), S(0));
    hxv = px * keep + tx * S(p.dt);
    hyv = py * keep + ty * S(p.dt);
    hzv = pz * keep + tz * S(p.dt);
    const S trx = -kt * hxv - damping * tx, try_ = -kt * hyv - damping * ty, trz = -kt * hzv - damping * tz;
    const S cap = S(p.mu) * Ops::max(total, S(0));
    const S ft2 = trx * trx + try_ * try_ + trz * trz;
    const auto slip = ft2 > cap * cap;
    const S scale = Ops::select(slip, cap / Ops::sqrt(Ops::select(slip, ft2, S(1))), S(1));
    const S ftx = trx * scale, fty = try_ * scale, ftz = trz * scale;
    const auto kpos = kt > S(0);
    const S inv_kt = Ops::select(kpos, S(1) / Ops::select(kpos, kt, S(1)), S(0));
    hxv = Ops::select(slip, -(ftx + damping * tx) * inv_kt, hxv);
    hyv = Ops::select(slip, -(fty + damping * ty) * inv_kt, hyv);
    hzv = Ops::select(slip, -(ftz + damping * tz) * inv_kt, hzv);
    // force on i, masked; the history kept only while touching
    Ops::store(o[fx] + k, Ops::select(touch, total * nx + ftx, S(0)));
    Ops::store(o[fy] + k, Ops::select(touch, total * ny + fty, S(0)));
    Ops::store(o[fz] + k, Ops::select(touch, total * nz + ftz, S(0)));
    Ops::store(o[ohx] + k, Ops::select(touch, hxv, S(0)));
    Ops::store(o[ohy] + k, Ops::select(touch, hyv, S(0)));
    Ops::store(o[ohz] + k, Ops::select(touch, hzv, S(0)));
}

__attribute__((noinline, optimize("no-tree-vectorize"))) void run_scalar(const params& p, const double* const* in,
                                                                          double* const* o, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) respond<scalar_ops, double>(p, in, o, k);
}
__attribute__((noinline)) void run_autovec(const params& p, const double* const* in, double* const* o, std::size_t n) {
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) respond<scalar_ops, double>(p, in, o, k);
}
template <class Ops>
__attribute__((noinline)) void run_batch(const params& p, const double* const* in, double* const* o, std::size_t n) {
    for (std::size_t k = 0; k < n; k += Ops::width) respond<Ops, typename Ops::S>(p, in, o, k);
}

int main(int argc, char** argv) {
    const std::size_t n = argc > 1 ? std::size_t(std::atol(argv[1])) : 2048;  // a multiple of 8
    const int repeats = argc > 2 ? std::atoi(argv[2]) : 15, passes = 400;
    std::mt19937_64 g(7);
    std::uniform_real_distribution<double> u(-1, 1), r01(0, 1);
    std::vector<std::vector<double>> in(ncol, std::vector<double>(n));
    const double d = 1e-3;  // the small preset's diameter
    for (std::size_t k = 0; k < n; ++k) {
        in[ri][k] = 0.5 * d * (1 + 0.12 * u(g));
        in[rj][k] = 0.5 * d * (1 + 0.12 * u(g));
        // 3/4 touching, overlaps up to 1 % of d, as in a dense bed
        const double gap = r01(g) < 0.75 ? -0.01 * d * r01(g) : 0.05 * d * r01(g);
        double x = u(g), y = u(g), z = u(g);
        const double l = std::sqrt(x * x + y * y + z * z);
        const double dist = in[ri][k] + in[rj][k] + gap;
        in[dx][k] = x / l * dist, in[dy][k] = y / l * dist, in[dz][k] = z / l * dist;
        in[mi][k] = 1050 * 4.18879 * std::pow(in[ri][k], 3), in[mj][k] = 1050 * 4.18879 * std::pow(in[rj][k], 3);
        for (int c : {vx, vy, vz}) in[c][k] = 0.05 * u(g);
        for (int c : {hx, hy, hz}) in[c][k] = r01(g) < 0.5 ? 0 : 2e-6 * u(g);  // fresh and sliding springs
    }
    const double* inp[ncol];
    for (int c = 0; c < ncol; ++c) inp[c] = in[c].data();
    const params p;
    struct variant {
        const char* name;
        void (*f)(const params&, const double* const*, double* const*, std::size_t);
        std::size_t width;
    };
    const variant vs[] = {{"scalar", run_scalar, 1},
                          {"autovec", run_autovec, 1},
                          {"stdx", run_batch<stdx_ops>, stdx_ops::width},
                          {"xsimd", run_batch<xsimd_ops>, xsimd_ops::width}};
    std::vector<std::vector<double>> ref;
    for (const auto& v : vs) {
        std::vector<std::vector<double>> o(nout, std::vector<double>(n));
        double* op[nout];
        for (int c = 0; c < nout; ++c) op[c] = o[c].data();
        std::vector<double> t;
        for (int r = 0; r < repeats; ++r) {
            const auto a = std::chrono::steady_clock::now();
            for (int q = 0; q < passes; ++q) v.f(p, inp, op, n);
            const auto b = std::chrono::steady_clock::now();
            t.push_back(std::chrono::duration<double, std::nano>(b - a).count() / double(passes * n));
        }
        std::sort(t.begin(), t.end());
        std::vector<double> flat;
        for (auto& c : o) flat.insert(flat.end(), c.begin(), c.end());
        if (ref.empty()) ref.push_back(flat);
        const bool same = std::memcmp(flat.data(), ref[0].data(), flat.size() * sizeof(double)) == 0;
        std::printf("%-8s width %zu  %.2f ns/contact (median of %d; %.2f-%.2f)  %s\n", v.name, v.width, t[t.size() / 2],
                    repeats, t.front(), t.back(), same ? "bit-identical to scalar" : "DIFFERS from scalar");
    }
}
