#pragma once
// Coarse-grained packing fraction, velocity and strain rate on a regular grid
// (paper section 3.1, figures 3 and 10; docs/analysis/coarse_graining.md).
//
// Each particle contributes to each bin in proportion to the exact volume
// V_pb of its sphere inside the bin (sphere_box.hpp, after Strobl, Formella &
// Poeschel 2016):
//
//   phi_b = sum_p V_pb / V_bin,        u_b = sum_p V_pb v_p / sum_p V_pb.
//
// The grid lives in the swimmer's frame: its placement in the lab is
// grid.origin + shift, with shift = (0, y_swimmer, 0) at each frame, while
// velocities stay lab-frame. Phase averaging accumulates several frames (the
// same theta and stroke in different cycles) into the sums before dividing:
// phi is the mean over frames, u the solid-volume-weighted mean.
//
// Strain rate: D = (grad u + grad u^T)/2 by central differences (one-sided
// at the grid's edges and next to empty bins), D' = D - tr(D)/3 I, and
//
//   gamma_dot = sqrt(2 D':D')
//
// which is the shear rate of a simple shear (u = (g y, 0, 0) gives g), the
// convention of the mu(I) rheology and the one the paper's "shear rate
// gamma_dot" (figure 3) reads as. The second invariant proper is
// J2 = D':D'/2 = gamma_dot^2 / 4 (second_invariant()).
//
// Threads: the overlap volumes are computed in parallel per particle into a
// buffer with a fixed slot per (particle, bin), then summed into the bins
// serially in particle order, so results do not depend on the thread count.
#include <tellin/analysis/particle_frame.hpp>
#include <tellin/analysis/sphere_box.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>
#include <tellin/particles/store.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

namespace tellin::analysis {

/// Default bin edge in mean particle diameters. Two diameters: a bin then
/// holds about 8 d^3 * 0.6 / (pi/6 d^3) ~ 9 particle volumes, so one frame's
/// phi is already a fair average and five cycles smooth u; the wing (L = 15 d)
/// spans 7-8 bins, enough to resolve the vortex around it (radius ~ L) and
/// the 5 d zones of figure 4. The exact overlap weighting is what makes bins
/// this small usable: a particle cut by a bin face counts only its part.
inline constexpr real default_bin_diameters = 2.0;

/// A regular grid of nx x ny x nz bins; bin (i, j, k) spans
/// origin + (i, j, k) .* bin to origin + (i + 1, j + 1, k + 1) .* bin.
/// Flat index i + nx (j + ny k): x fastest, so an array is a C-order
/// (nz, ny, nx) block, as written to HDF5.
struct grid {
    vec3 origin = vec3::Zero();
    vec3 bin = vec3::Ones();
    std::array<index_t, 3> n{0, 0, 0};

    /// Bins of edge `bin` covering at least `extent` around `centre`, with an
    /// odd count per axis so that one bin is centred on `centre` (e.g. the
    /// swimmer's mid-plane z = hub depth is the centre of a bin layer).
    static grid centred(const vec3& centre, const vec3& extent, real bin) {
        if (!(bin > 0)) fail("coarse-graining grid: bin size {} must be positive", bin);
        grid g;
        g.bin = vec3::Constant(bin);
        for (int a = 0; a < 3; ++a) {
            const auto half = index_t(std::ceil(std::max(extent[a] / bin - 1, 0.0) / 2 - 1e-12));
            g.n[a] = 2 * half + 1;
            g.origin[a] = centre[a] - (half + 0.5) * bin;
        }
        return g;
    }

    [[nodiscard]] std::size_t size() const { return std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]); }
    [[nodiscard]] std::size_t index(index_t i, index_t j, index_t k) const {
        return std::size_t(i) + std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1]) * std::size_t(k));
    }
    [[nodiscard]] vec3 lower(index_t i, index_t j, index_t k) const {
        return origin + vec3(i * bin.x(), j * bin.y(), k * bin.z());
    }
    [[nodiscard]] vec3 centre(index_t i, index_t j, index_t k) const {
        return origin + vec3((i + 0.5) * bin.x(), (j + 0.5) * bin.y(), (k + 0.5) * bin.z());
    }
    [[nodiscard]] real bin_volume() const { return bin.x() * bin.y() * bin.z(); }
    /// The layer along `axis` whose bins contain coordinate `c`; -1 outside.
    [[nodiscard]] index_t layer(int axis, real c) const {
        const real t = (c - origin[axis]) / bin[axis];
        if (!(t >= 0) || t >= n[axis]) return -1;
        return std::min(index_t(t), index_t(n[axis] - 1));
    }
};

/// Finished fields on a grid (flat arrays, grid::index order).
struct coarse_fields {
    analysis::grid grid;
    std::size_t frames = 0;
    std::vector<real> phi;            // packing fraction, mean over frames
    std::vector<vec3> velocity;       // volume-weighted, lab frame; 0 where not valid
    std::vector<std::uint8_t> valid;  // 1 where the bin holds solid (and phi >= min_phi)
    std::vector<real> gamma_dot;      // sqrt(2 D':D'), 1/s; 0 where not valid
};

/// Symmetric part of a velocity gradient, its deviator, the invariants.
inline mat3 deviator(const mat3& D) { return D - D.trace() / 3 * mat3::Identity(); }
/// gamma_dot = sqrt(2 D':D') (the shear rate of a simple shear).
inline real shear_rate(const mat3& D) {
    const mat3 d = deviator(D);
    return std::sqrt(2 * (d.array() * d.array()).sum());
}
/// J2 = D':D' / 2 = gamma_dot^2 / 4.
inline real second_invariant(const mat3& D) {
    const mat3 d = deviator(D);
    return (d.array() * d.array()).sum() / 2;
}

/// Strain-rate tensors D = (grad u + grad u^T)/2 of a cell-centred field.
/// d/dx_a by central differences, one-sided where a neighbour is outside the
/// grid or not valid, zero where neither neighbour is (or n_a = 1). An empty
/// `valid` means all bins are valid.
inline std::vector<mat3> strain_rate_tensors(const grid& g, const std::vector<vec3>& u,
                                             const std::vector<std::uint8_t>& valid = {}) {
    if (u.size() != g.size()) fail("strain_rate_tensors: {} velocities for {} bins", u.size(), g.size());
    auto ok = [&](std::size_t b) { return valid.empty() || valid[b]; };
    std::vector<mat3> D(g.size(), mat3::Zero());
    const std::array<std::size_t, 3> stride{1, std::size_t(g.n[0]), std::size_t(g.n[0]) * std::size_t(g.n[1])};
    for (index_t k = 0; k < g.n[2]; ++k)
        for (index_t j = 0; j < g.n[1]; ++j)
            for (index_t i = 0; i < g.n[0]; ++i) {
                const std::size_t b = g.index(i, j, k);
                if (!ok(b)) continue;
                const std::array<index_t, 3> ijk{i, j, k};
                mat3 G;  // G(r, c) = d u_r / d x_c
                for (int a = 0; a < 3; ++a) {
                    const bool lo = ijk[a] > 0 && ok(b - stride[a]);
                    const bool hi = ijk[a] + 1 < g.n[a] && ok(b + stride[a]);
                    vec3 d = vec3::Zero();
                    if (lo && hi)
                        d = (u[b + stride[a]] - u[b - stride[a]]) / (2 * g.bin[a]);
                    else if (hi)
                        d = (u[b + stride[a]] - u[b]) / g.bin[a];
                    else if (lo)
                        d = (u[b] - u[b - stride[a]]) / g.bin[a];
                    G.col(a) = d;
                }
                D[b] = (G + G.transpose()) / 2;
            }
    return D;
}

/// Sums of overlap volume and volume-weighted velocity over one or more
/// frames; finish() turns them into fields.
class field_accumulator {
public:
    parallel_policy parallel{};  // threads the overlap pass (results do not depend on it)

    explicit field_accumulator(const analysis::grid& g)
        : grid_(g), volume_(g.size(), 0.0), momentum_(g.size(), vec3::Zero()) {
        for (int a = 0; a < 3; ++a)
            if (g.n[a] <= 0 || !(g.bin[a] > 0))
                fail("coarse-graining grid: {} bins of size {} along axis {}", g.n[a], g.bin[a], a);
    }

    [[nodiscard]] const analysis::grid& grid() const { return grid_; }
    [[nodiscard]] std::size_t frames() const { return frames_; }
    /// Sum over frames of the solid volume in each bin (m^3).
    [[nodiscard]] const std::vector<real>& solid_volume() const { return volume_; }
    /// Sum over frames of sum_p V_pb v_p in each bin (m^3 m/s).
    [[nodiscard]] const std::vector<vec3>& volume_velocity() const { return momentum_; }

    /// Add one frame. Positions are lab-frame; the grid sits at
    /// grid.origin + shift in the lab (shift = (0, y_swimmer, 0) for a grid
    /// fixed in the swimmer's frame). Parts of spheres outside the grid are
    /// dropped.
    void add(std::span<const vec3> x, std::span<const real> r, std::span<const vec3> v,
             const vec3& shift = vec3::Zero()) {
        if (r.size() != x.size() || v.size() != x.size())
            fail("field_accumulator::add: {} positions, {} radii, {} velocities", x.size(), r.size(), v.size());
        const std::size_t n = x.size();
        const vec3 o = grid_.origin + shift;

        // Pass 1: the bins each sphere's bounding box touches.
        ranges_.resize(n);
        offset_.assign(n + 1, 0);
        for (std::size_t p = 0; p < n; ++p) {
            box_range& q = ranges_[p];
            std::size_t count = 1;
            for (int a = 0; a < 3; ++a) {
                const real lo = std::floor((x[p][a] - r[p] - o[a]) / grid_.bin[a]);
                const real hi = std::floor((x[p][a] + r[p] - o[a]) / grid_.bin[a]);
                // Written so that NaN or far-away positions give no bins
                // (and no out-of-range casts).
                if (!(hi >= 0 && lo < grid_.n[a] && r[p] > 0)) {
                    count = 0;
                    break;
                }
                q.lo[a] = index_t(std::max(lo, real(0)));
                q.hi[a] = index_t(std::min(hi, real(grid_.n[a] - 1)));
                count *= std::size_t(q.hi[a] - q.lo[a] + 1);
            }
            if (count == 0) q = box_range{};
            offset_[p + 1] = offset_[p] + count;
        }

        // Pass 2 (parallel): the exact overlap volumes, one slot per
        // (particle, bin) pair.
        slot_.resize(offset_[n]);
        const auto np = std::ptrdiff_t(n);
#pragma omp parallel for schedule(dynamic, 256) if (parallel.worth(n))
        for (std::ptrdiff_t p = 0; p < np; ++p) fill_slots(std::size_t(p), x[std::size_t(p)], r[std::size_t(p)], o);

        // Pass 3 (serial, particle order): the sums.
        for (std::size_t p = 0; p < n; ++p) {
            const box_range& q = ranges_[p];
            std::size_t s = offset_[p];
            for (index_t k = q.lo[2]; k <= q.hi[2]; ++k)
                for (index_t j = q.lo[1]; j <= q.hi[1]; ++j)
                    for (index_t i = q.lo[0]; i <= q.hi[0]; ++i, ++s) {
                        const real w = slot_[s];
                        if (w == 0) continue;
                        const std::size_t b = grid_.index(i, j, k);
                        volume_[b] += w;
                        momentum_[b] += w * v[p];
                    }
        }
        ++frames_;
    }

    void add(const particle_frame& f, const vec3& shift = vec3::Zero()) {
        add(f.position, f.radius, f.velocity, shift);
    }

    /// Owned particles of a store.
    template <bool Rotation>
    void add(const particle_store<Rotation>& P, const vec3& shift = vec3::Zero()) {
        const std::size_t n = P.local_count();
        add(std::span<const vec3>(P.x.data(), n), std::span<const real>(P.radius.data(), n),
            std::span<const vec3>(P.v.data(), n), shift);
    }

    /// Fields from the sums. Bins with no solid, or with phi < min_phi (a
    /// few sphere slivers give a noisy velocity), are not valid: velocity and
    /// gamma_dot 0 there, and the strain rate next to them is one-sided.
    [[nodiscard]] coarse_fields finish(real min_phi = 0) const {
        coarse_fields f;
        f.grid = grid_;
        f.frames = frames_;
        const std::size_t m = grid_.size();
        f.phi.assign(m, 0.0);
        f.velocity.assign(m, vec3::Zero());
        f.valid.assign(m, 0);
        const real vb = grid_.bin_volume() * real(std::max<std::size_t>(frames_, 1));
        for (std::size_t b = 0; b < m; ++b) {
            f.phi[b] = volume_[b] / vb;
            if (volume_[b] > 0 && f.phi[b] >= min_phi) {
                f.valid[b] = 1;
                f.velocity[b] = momentum_[b] / volume_[b];
            }
        }
        const std::vector<mat3> D = strain_rate_tensors(grid_, f.velocity, f.valid);
        f.gamma_dot.assign(m, 0.0);
        for (std::size_t b = 0; b < m; ++b)
            if (f.valid[b]) f.gamma_dot[b] = shear_rate(D[b]);
        return f;
    }

    /// Start a new average on the same grid.
    void clear() {
        std::fill(volume_.begin(), volume_.end(), 0.0);
        std::fill(momentum_.begin(), momentum_.end(), vec3::Zero());
        frames_ = 0;
    }

private:
    struct box_range {
        std::array<index_t, 3> lo{0, 0, 0}, hi{-1, -1, -1};
    };

    void fill_slots(std::size_t p, const vec3& c, real r, const vec3& o) {
        const box_range& q = ranges_[p];
        std::size_t s = offset_[p];
        if (s == offset_[p + 1]) return;
        if (s + 1 == offset_[p + 1]) {
            // One bin only: the sphere may still stick out of the grid.
            const vec3 lo = o + vec3(q.lo[0] * grid_.bin.x(), q.lo[1] * grid_.bin.y(), q.lo[2] * grid_.bin.z());
            slot_[s] = sphere_box_volume(c, r, lo, lo + grid_.bin);
            return;
        }
        // Fold each axis of each bin once, then combine (the bins of one
        // sphere form a small tensor-product block).
        thread_local std::array<std::vector<folded_axis>, 3> axes;  // no allocation per particle
        for (int a = 0; a < 3; ++a) {
            axes[a].clear();
            for (index_t t = q.lo[a]; t <= q.hi[a]; ++t) {
                const real lo = o[a] + t * grid_.bin[a];
                axes[a].push_back(folded_axis::of((lo - c[a]) / r, (lo + grid_.bin[a] - c[a]) / r));
            }
        }
        const real r3 = r * r * r;
        for (const auto& Z : axes[2])
            for (const auto& Y : axes[1])
                for (const auto& X : axes[0]) slot_[s++] = r3 * unit_ball_box_volume(X, Y, Z);
    }

    analysis::grid grid_;
    std::vector<real> volume_;
    std::vector<vec3> momentum_;
    std::size_t frames_ = 0;
    // scratch, kept between frames
    std::vector<box_range> ranges_;
    std::vector<std::size_t> offset_;
    std::vector<real> slot_;
};

/// One frame's fields in one call.
inline coarse_fields coarse_grain(const particle_frame& f, const grid& g, const vec3& shift = vec3::Zero(),
                                  real min_phi = 0, const parallel_policy& parallel = {}) {
    field_accumulator acc(g);
    acc.parallel = parallel;
    acc.add(f, shift);
    return acc.finish(min_phi);
}

}  // namespace tellin::analysis
