#pragma once
// The layout of a scene's grid of domains (mpi/grid_domain.hpp), apart from
// MPI so that a run can check its input before it starts processes' work and
// tests can check the choice: parse_grid_shape reads "AxBxC", choose_grid
// picks the counts along x, y and z for a process count, a box and a ghost
// layer.
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace tellin {

/// A grid's shape: domains along x, y and z (0: chosen by grid_domain).
using grid_shape = std::array<int, 3>;

inline constexpr long long max_domains_per_axis = 1 << 20;  // far beyond any machine

/// "auto", or "AxBxC" with positive counts or 0 (that axis chosen): "4x1x1"
/// is slabs along x.

inline grid_shape parse_grid_shape(const std::string& text) {
    if (text == "auto") return {0, 0, 0};
    grid_shape g{};
    // each count read whole and range-checked (sscanf's %d wraps 4294967298 to 2)
    const char* p = text.data();
    const char* end = text.data() + text.size();
    bool ok = true;
    for (int axis = 0; axis < 3 && ok; ++axis) {
        if (axis > 0) ok = p < end && *p++ == 'x';
        long long n = -1;
        const auto [next, ec] = std::from_chars(p, end, n);
        ok = ok && ec == std::errc{} && n >= 0 && n <= max_domains_per_axis;
        if (ok) g[std::size_t(axis)] = int(n);
        p = next;
    }
    if (!ok || p != end)
        fail("domain grid '{}': 'auto' or AxBxC with counts from 0 to {} along x, y and z (0: chosen), e.g. 2x2x1",
             text, max_domains_per_axis);
    return g;
}

namespace detail {
inline std::string grid_text(const grid_shape& g) {
    auto one = [](int n) { return n > 0 ? fmt::format("{}", n) : std::string("?"); };
    return fmt::format("{}x{}x{}", one(g[0]), one(g[1]), one(g[2]));
}
}  // namespace detail

/// An error unless `processes` can be laid out as `asked` (0: any count
/// along that axis): before any work, as a run can check it.
inline void check_grid_count(int processes, const grid_shape& asked) {
    int fixed = 1;
    bool free_axis = false;
    for (int n : asked) n > 0 ? (void)(fixed *= n) : (void)(free_axis = true);
    if (!free_axis && fixed != processes)
        fail("the domain grid {} holds {} domains, but {} processes run: ask for a grid of {} domains",
             detail::grid_text(asked), fixed, processes, processes);
    if (processes % fixed != 0)
        fail("{} processes do not divide as asked ({}): the fixed counts' product {} must divide the process count",
             processes, detail::grid_text(asked), fixed);
}

/// The layout of `processes` domains over a box of `extent` (m) for a ghost
/// layer of `halo` (m): `asked`'s non-zero counts kept, the others chosen
/// so that every domain is at least `halo` wide along each cut axis and the
/// cut area, sum over axes of (n_a - 1) times the box's section across a,
/// is least (ties: the earlier axes cut more). Domains of equal counts in
/// a bed of even density are then about extent / n_a wide: a layout is
/// taken only where that is at least the ghost layer, which the interior
/// domains must be (mpi/grid_domain.hpp checks their real widths at every
/// rebuild).
inline grid_shape choose_grid(int processes, const vec3& extent, real halo, const grid_shape& asked = {0, 0, 0}) {
    check_grid_count(processes, asked);
    // the most domains of at least one ghost layer each along an axis
    grid_shape most{};
    for (int a = 0; a < 3; ++a)
        most[std::size_t(a)] = std::max(1, int(std::min<real>(real(1e9), std::floor(extent[a] / halo))));
    grid_shape best{0, 0, 0};
    real best_area = std::numeric_limits<real>::infinity();
    for (int nx = processes; nx >= 1; --nx)
        for (int ny = processes / nx; ny >= 1; --ny) {
            if (processes % (nx * ny) != 0) continue;
            const grid_shape g{nx, ny, processes / (nx * ny)};
            bool ok = true;
            for (std::size_t a = 0; a < 3; ++a) ok = ok && (asked[a] == 0 || asked[a] == g[a]) && g[a] <= most[a];
            if (!ok) continue;
            real area = 0;
            for (int a = 0; a < 3; ++a) area += real(g[std::size_t(a)] - 1) * extent[(a + 1) % 3] * extent[(a + 2) % 3];
            if (area < best_area) best_area = area, best = g;
        }
    if (best[0] == 0)
        fail(
            "{} processes ({}): no grid of {} domains fits the particles' box of {:.4g} x {:.4g} x {:.4g} m with "
            "every domain at least as wide as the ghost layer of {:.4g} m (2 r_max + skin); the box holds at most "
            "{} x {} x {} along x, y, z: use fewer processes",
            processes, detail::grid_text(asked), processes, extent.x(), extent.y(), extent.z(), halo, most[0], most[1],
            most[2]);
    return best;
}

}  // namespace tellin
