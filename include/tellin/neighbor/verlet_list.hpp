#pragma once
// Half Verlet list with a skin, in compressed rows, plus its transpose.
//
// Entry k is the pair (first[k], second[k]) with first < second, included
// when |x_i - x_j| < r_i + r_j + skin, which is correct for any mix of radii.
// The list stays valid until some particle has moved more than skin/2 from
// its position at the build (needs_rebuild). The transpose lists, for each
// particle, the entries where it is `second`, so that per-pair forces can be
// summed per particle in a fixed order: results do not depend on the number
// of threads (bit-identical).
//
// Ghost particles (index >= n_local) take part as partners of owned
// particles; ghost-ghost pairs are never listed.
//
// Touching first: built with a tile of T particles, the entries of each
// range of T consecutive first particles are reordered so that the pairs
// that touch at the build (|x_i - x_j| < r_i + r_j) come before those that
// do not, each part in the list's order. The pair kernel then finds the
// apart entries together, in whole registers that it skips (a third of a
// dense bed's entries: docs/performance/simd.md). The rows then bound the
// ranges only: a particle's entries are no longer contiguous
// (rows_by_particle() is false), and an entry's first particle is first[k].
#include <tellin/core/simd.hpp>
#include <tellin/neighbor/cell_list.hpp>

#include <omp.h>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <vector>

namespace tellin::neighbor {

class verlet_list {
public:
    real skin = 0;
    parallel_policy parallel{};  // which of its loops are threaded

    /// `touching_tile` > 0: touching entries first in each range of that
    /// many particles (above); 0: each particle's entries in row order.
    void build(const std::vector<vec3>& x, const std::vector<real>& r, std::size_t n_local, const aabb& domain,
               real r_max, std::size_t touching_tile = 0) {
        const std::size_t n = x.size();
        cells_.build(x, n, domain, 2 * r_max + skin, parallel);
        bin_positions(x, r);
        row_.assign(n + 1, 0);
        // One scan: each thread lists the partners of its contiguous share
        // of particles in a buffer of its own, then copies it to its place
        // (the same list, in the same order, for any thread count).
        const int max_threads = parallel.worth(n) ? omp_get_max_threads() : 1;
        if (partners_.size() < std::size_t(max_threads)) partners_.resize(std::size_t(max_threads));
#pragma omp parallel num_threads(max_threads)
        {
            const auto threads = std::size_t(omp_get_num_threads());
            const auto t = std::size_t(omp_get_thread_num());
            const std::size_t b = n * t / threads, e = n * (t + 1) / threads;
            auto& mine = partners_[t].list;
            std::size_t used = 0;
            for (std::size_t i = b; i < e; ++i) {
                const std::size_t before = used;
                scan(x[i], r[i], n_local, i, mine, used);
                row_[i + 1] = index_t(used - before);
            }
#pragma omp barrier
#pragma omp single
            {
                for (std::size_t i = 0; i < n; ++i) row_[i + 1] += row_[i];
                first_.resize(std::size_t(row_[n]));
                second_.resize(std::size_t(row_[n]));
            }
            for (std::size_t i = b; i < e; ++i)
                std::fill(first_.begin() + row_[i], first_.begin() + row_[i + 1], index_t(i));
            std::copy(mine.begin(), mine.begin() + std::ptrdiff_t(used),
                      second_.begin() + row_[b]);  // mine keeps its size
        }
        if (touching_tile > 0) put_touching_first(x, r, n_local, touching_tile);
        build_transpose(n);
        x_ref_.assign(x.begin(), x.end());
        ++builds_;
    }

    /// Restore a list saved in a checkpoint (first/second/x_ref) exactly.
    void restore(std::vector<index_t> first, std::vector<index_t> second, std::vector<vec3> x_ref) {
        const std::size_t n = x_ref.size();
        first_ = std::move(first);
        second_ = std::move(second);
        x_ref_ = std::move(x_ref);
        row_.assign(n + 1, 0);
        for (auto i : first_) ++row_[std::size_t(i) + 1];
        for (std::size_t i = 0; i < n; ++i) row_[i + 1] += row_[i];
        // a list saved touching first keeps its order: the same sums as the
        // run that saved it (its row ends still bound its ranges)
        build_transpose(n);
    }

    /// True when some particle moved more than skin/2 since the build, or
    /// the particle count changed. `from` skips particles the caller checked.
    [[nodiscard]] bool needs_rebuild(const std::vector<vec3>& x, std::size_t from = 0) const {
        if (x.size() != x_ref_.size()) return true;
        const real lim2 = real(0.25) * skin * skin;
        bool any = false;
#pragma omp parallel for schedule(static) if (parallel.worth(x.size() - std::min(from, x.size()))) reduction(|| : any)
        for (std::size_t i = from; i < x.size(); ++i)
            any = any || !((x[i] - x_ref_[i]).squaredNorm() <= lim2);  // NaN counts as moved
        return any;
    }

    [[nodiscard]] std::size_t size() const { return first_.size(); }
    [[nodiscard]] const std::vector<index_t>& first() const { return first_; }
    [[nodiscard]] const std::vector<index_t>& second() const { return second_; }
    /// row()[p] .. row()[p + 1]: the entries of first particle p when
    /// rows_by_particle(); otherwise only range ends (row()[T t]) bound
    /// entries, those of the first particles [T t, T (t + 1)).
    [[nodiscard]] const std::vector<index_t>& row() const { return row_; }
    [[nodiscard]] bool rows_by_particle() const { return std::is_sorted(first_.begin(), first_.end()); }
    [[nodiscard]] const std::vector<index_t>& transpose_row() const { return trow_; }
    [[nodiscard]] const std::vector<index_t>& transpose_entries() const { return tent_; }
    [[nodiscard]] const std::vector<vec3>& reference_positions() const { return x_ref_; }
    [[nodiscard]] const cell_list& cells() const { return cells_; }
    [[nodiscard]] std::size_t builds() const { return builds_; }
    [[nodiscard]] std::size_t bytes() const {
        std::size_t ints = first_.size() + second_.size() + row_.size() + trow_.size() + tent_.size() +
                           sort_ws_.counts.size() + reorder_first_.capacity() + reorder_second_.capacity();
        for (const auto& p : partners_) ints += p.list.capacity();
        return ints * sizeof(index_t) + x_ref_.size() * sizeof(vec3) + cells_.bytes() +
               (bin_x_.capacity() + bin_y_.capacity() + bin_z_.capacity() + bin_r_.capacity()) * sizeof(real);
    }

private:
    // Positions and radii in cell order, so that a scan reads its
    // candidates contiguously: one array per coordinate (and the radius),
    // so that it loads eight candidates at once.
    void bin_positions(const std::vector<vec3>& x, const std::vector<real>& r) {
        const auto& order = cells_.particles();
        const std::size_t n = order.size();
        for (auto* a : {&bin_x_, &bin_y_, &bin_z_, &bin_r_}) a->resize(n);
#pragma omp parallel for schedule(static) if (parallel.worth(n))
        for (std::size_t k = 0; k < n; ++k) {
            const auto j = std::size_t(order[k]);
            bin_x_[k] = x[j].x();
            bin_y_[k] = x[j].y();
            bin_z_[k] = x[j].z();
            bin_r_[k] = r[j];
        }
    }

    // Partners j > i of particle i within r_i + r_j + skin, written to
    // out[used...] in the order of the cells' rows (the order the list
    // keeps); `out` grows only when a range might not fit. Branch-free over
    // the candidates: a partner is written at the end and counted only when
    // it qualifies (which is unpredictable: about half of the candidates
    // have j < i, and a fifth of the others are in range).
    //
    // `used` is a local count, not out.size(): with a resize per range, the
    // two threads' vectors, whose sizes sat in one cache line, made the scan
    // slower on 2 threads than on 1 (128k particles: 33 against 26 ms).
    //
    // With AVX-512, eight candidates at a time: the accepted ones are
    // compressed into `out` in lane order, and the distances are computed
    // with the same operations in the same order as the scalar loop (no
    // FMA), so the list is the same. Other targets compute the distances of
    // a SIMD register of candidates at once (xsimd has no compress-store).
    void scan(const vec3& xi, real r_i, std::size_t n_local, std::size_t i, std::vector<index_t>& out,
              std::size_t& used) const {
        const bool i_ghost = i >= n_local;
        const real ri = r_i + skin;
        const auto* order = cells_.particles().data();
        const real *bx = bin_x_.data(), *by = bin_y_.data(), *bz = bin_z_.data(), *br = bin_r_.data();
        cells_.for_each_near_range(cells_.coords(xi), [&](index_t kb, index_t ke) {
            const std::size_t room = std::size_t(ke - kb);
            if (used + room > out.size())
                out.resize(std::max(2 * out.size(), used + room));  // room for every candidate
            index_t* dst = out.data() + used;
            std::size_t count = 0;
            index_t k = kb;
#if defined(__AVX512F__) && defined(__AVX512VL__)
            const __m512d px = _mm512_set1_pd(xi.x()), py = _mm512_set1_pd(xi.y()), pz = _mm512_set1_pd(xi.z());
            const __m512d reach = _mm512_set1_pd(ri);
            const __m256i self = _mm256_set1_epi32(index_t(i)), locals = _mm256_set1_epi32(index_t(n_local));
            auto eight = [&](__mmask8 lanes) {
                const __m256i j = _mm256_maskz_loadu_epi32(lanes, order + k);
                const __m512d dx = _mm512_sub_pd(px, _mm512_maskz_loadu_pd(lanes, bx + k));
                const __m512d dy = _mm512_sub_pd(py, _mm512_maskz_loadu_pd(lanes, by + k));
                const __m512d dz = _mm512_sub_pd(pz, _mm512_maskz_loadu_pd(lanes, bz + k));
                const __m512d cut = _mm512_add_pd(reach, _mm512_maskz_loadu_pd(lanes, br + k));
                const __m512d d2 =
                    _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
                __mmask8 in = _mm512_mask_cmp_pd_mask(lanes, d2, _mm512_mul_pd(cut, cut), _CMP_LT_OQ);
                in &= _mm256_cmpgt_epi32_mask(j, self);
                if (i_ghost) in &= _mm256_cmpgt_epi32_mask(locals, j);
                _mm256_mask_compressstoreu_epi32(dst + count, in, j);
                count += std::size_t(__builtin_popcount(unsigned(in)));
            };
            for (; k + 8 <= ke; k += 8) eight(0xff);
            if (k < ke) eight(__mmask8((1u << unsigned(ke - k)) - 1));
#else
#if !defined(XSIMD_NO_SUPPORTED_ARCHITECTURE)
            // a register of candidates at a time (core/simd.hpp): distances
            // in SIMD, the same operations in the same order as the scalar
            // loop below, then each lane written branch-free as there
            using B = real_batch;
            constexpr index_t w = index_t(lanes_v<B>);
            const B px(xi.x()), py(xi.y()), pz(xi.z()), reach(ri);
            for (; k + w <= ke; k += w) {
                const B dx = px - B::load_unaligned(bx + k), dy = py - B::load_unaligned(by + k),
                        dz = pz - B::load_unaligned(bz + k);
                const B cut = reach + B::load_unaligned(br + k);
                alignas(64) bool near[lanes_v<B>];
                (dx * dx + dy * dy + dz * dz < cut * cut).store_aligned(near);
                for (index_t l = 0; l < w; ++l) {
                    const index_t j = order[k + l];
                    const bool in = (std::size_t(j) > i) & !(i_ghost & (std::size_t(j) >= n_local)) & near[l];
                    dst[count] = j;
                    count += in;
                }
            }
#endif
            for (; k < ke; ++k) {
                const index_t j = order[k];
                const real dx = xi.x() - bx[k], dy = xi.y() - by[k], dz = xi.z() - bz[k];
                const real cut = ri + br[k];
                const bool in = (std::size_t(j) > i) & !(i_ghost & (std::size_t(j) >= n_local)) &
                                (dx * dx + dy * dy + dz * dz < cut * cut);
                dst[count] = j;
                count += in;
            }
#endif
            used += count;
        });
    }
    // Within each range of `tile` owned first particles, the entries that
    // touch first (stable), into a scratch copy and back.
    void put_touching_first(const std::vector<vec3>& x, const std::vector<real>& r, std::size_t n_local,
                            std::size_t tile) {
        const std::size_t ranges = (n_local + tile - 1) / tile;
        reorder_first_.resize(first_.size());
        reorder_second_.resize(second_.size());
#pragma omp parallel for schedule(static) if (parallel.worth(first_.size()))
        for (std::size_t t = 0; t < ranges; ++t) {
            const auto k0 = std::size_t(row_[t * tile]), k1 = std::size_t(row_[std::min(n_local, (t + 1) * tile)]);
            auto touches = [&](std::size_t k) {
                const auto i = std::size_t(first_[k]), j = std::size_t(second_[k]);
                const real reach = r[i] + r[j];
                return (x[i] - x[j]).squaredNorm() < reach * reach;
            };
            std::size_t o = k0;
            for (const bool part : {true, false})
                for (std::size_t k = k0; k < k1; ++k)
                    if (touches(k) == part) reorder_first_[o] = first_[k], reorder_second_[o++] = second_[k];
        }
        first_.swap(reorder_first_);
        second_.swap(reorder_second_);
    }
    void build_transpose(std::size_t n) {
        counting_sort(
            second_.size(), n, [&](std::size_t k) { return second_[k]; }, trow_, tent_, sort_ws_, parallel);
    }

    cell_list cells_;
    std::vector<index_t> row_, first_, second_, trow_, tent_;
    std::vector<index_t> reorder_first_, reorder_second_;  // put_touching_first's scratch
    std::vector<vec3> x_ref_;
    struct alignas(64) thread_partners {  // aligned: one thread's vector per cache line
        std::vector<index_t> list;
    };
    std::vector<thread_partners> partners_;            // per thread, during build
    std::vector<real> bin_x_, bin_y_, bin_z_, bin_r_;  // positions and radii in cell order, during build
    counting_sort_workspace sort_ws_;
    std::size_t builds_ = 0;
};

}  // namespace tellin::neighbor
