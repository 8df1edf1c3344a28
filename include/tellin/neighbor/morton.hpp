#pragma once
// Spatial ordering of particles along a Morton (Z-order) curve of grid cells.
//
// Sorting particles by cell index (x fastest, z slowest) puts neighbours
// along z a whole layer of cells apart in memory; along the Morton curve
// most neighbours are close in index at every scale, whatever the shape
// of the bed, so the per-pair data they share stays in cache. (Other cell
// orders measured against it: docs/performance/README.md.)
// Ties (particles of one cell) keep their previous order: the result is
// deterministic.
#include <tellin/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace tellin::neighbor {

/// Spread the low 21 bits of v so that bit k moves to bit 3k.
inline std::uint64_t spread_bits_3d(std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}

/// Morton key of integer cell coordinates (each < 2^21).
inline std::uint64_t morton_key(std::uint64_t cx, std::uint64_t cy, std::uint64_t cz) {
    return spread_bits_3d(cx) | spread_bits_3d(cy) << 1 | spread_bits_3d(cz) << 2;
}

/// Buffers of morton_order, kept by a caller that sorts at every rebuild.
struct morton_workspace {
    std::vector<std::pair<std::uint64_t, std::size_t>> keyed;
    std::vector<std::size_t> perm;  // the result
};

/// Permutation of the first n positions along the Morton curve of cells of
/// size `cell` over `domain` (positions outside are clamped to its border):
/// new index k holds old particle ws.perm[k].
inline void morton_order(const std::vector<vec3>& x, std::size_t n, const aabb& domain, real cell, morton_workspace& ws,
                         const parallel_policy& parallel = {}) {
    auto& keyed = ws.keyed;
    keyed.resize(n);
    const real inv = 1 / cell;
#pragma omp parallel for schedule(static) if (parallel.worth(n))
    for (std::size_t i = 0; i < n; ++i) {
        std::uint64_t c[3];
        for (int d = 0; d < 3; ++d) {
            const real s = std::floor((x[i][d] - domain.lo[d]) * inv);
            c[d] = std::uint64_t(std::clamp(s, real(0), real(0x1fffff)));  // NaN-free: positions are checked before
        }
        keyed[i] = {morton_key(c[0], c[1], c[2]), i};
    }
    std::sort(keyed.begin(), keyed.end());
    ws.perm.resize(n);
    for (std::size_t k = 0; k < n; ++k) ws.perm[k] = keyed[k].second;
}

}  // namespace tellin::neighbor
