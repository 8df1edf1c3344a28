#pragma once
// Uniform cell grid over a domain, filled by a counting sort (cost O(N)).
// The cell size is at least the largest interaction range (2 r_max + skin),
// so every partner of a particle lies in its own or one of the 26 adjacent
// cells. Particles outside the domain are clamped into the border cells:
// still correct, only slower; scenes remove particles that leave the domain.
#include <tellin/core/counting_sort.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace tellin::neighbor {

class cell_list {
public:
    void build(const std::vector<vec3>& x, std::size_t n, const aabb& domain, real min_cell_size,
               const parallel_policy& parallel = {}) {
        require_positive("cell size", min_cell_size);
        lo_ = domain.lo;
        for (int d = 0; d < 3; ++d) {
            const real len = std::max(domain.hi[d] - domain.lo[d], min_cell_size);
            dims_[d] = std::max(1, int(std::floor(len / min_cell_size)));
            // Cap the grid so absurd domains cannot allocate without bound.
            dims_[d] = std::min(dims_[d], 1 << 10);
            inv_size_[d] = dims_[d] / len;
        }
        const std::size_t ncell = std::size_t(dims_[0]) * dims_[1] * dims_[2];
        cell_of_.resize(n);
#pragma omp parallel for schedule(static) if (parallel.worth(n))
        for (std::size_t i = 0; i < n; ++i) cell_of_[i] = cell_index(x[i]);
        counting_sort(
            n, ncell, [&](std::size_t i) { return cell_of_[i]; }, start_, particles_, sort_ws_, parallel);
    }

    [[nodiscard]] std::array<int, 3> coords(const vec3& p) const {
        std::array<int, 3> c{};
        for (int d = 0; d < 3; ++d) c[d] = std::clamp(int(std::floor((p[d] - lo_[d]) * inv_size_[d])), 0, dims_[d] - 1);
        return c;
    }
    [[nodiscard]] index_t cell_index(const vec3& p) const {
        const auto c = coords(p);
        return index_t((c[2] * dims_[1] + c[1]) * dims_[0] + c[0]);
    }
    [[nodiscard]] const std::array<int, 3>& dims() const { return dims_; }
    /// Particles of cell c: particles()[start(c) .. start(c+1)), ascending index.
    [[nodiscard]] index_t start(std::size_t c) const { return start_[c]; }
    [[nodiscard]] const std::vector<index_t>& particles() const { return particles_; }
    [[nodiscard]] index_t cell_of(std::size_t i) const { return cell_of_[i]; }
    [[nodiscard]] std::size_t bytes() const {
        return (start_.size() + particles_.size() + cell_of_.size() + sort_ws_.counts.size()) * sizeof(index_t);
    }

    /// Call f(j) for every particle in the 27 cells around cell coordinates c.
    template <class F>
    void for_each_near(const std::array<int, 3>& c, F&& f) const {
        for_each_near_range(c, [&](index_t b, index_t e) {
            for (index_t k = b; k < e; ++k) f(particles_[std::size_t(k)]);
        });
    }

    /// The same as ranges of particles(): f(begin, end) for each of the 9
    /// rows of cells (dz, dy) around c. A row's three cells along x are
    /// adjacent in the grid, so their particles are one contiguous range.
    template <class F>
    void for_each_near_range(const std::array<int, 3>& c, F&& f) const {
        const int x0 = std::max(c[0] - 1, 0), x1 = std::min(c[0] + 1, dims_[0] - 1);
        for (int dz = -1; dz <= 1; ++dz) {
            const int z = c[2] + dz;
            if (z < 0 || z >= dims_[2]) continue;
            for (int dy = -1; dy <= 1; ++dy) {
                const int y = c[1] + dy;
                if (y < 0 || y >= dims_[1]) continue;
                const std::size_t row = std::size_t(z * dims_[1] + y) * std::size_t(dims_[0]);
                f(start_[row + std::size_t(x0)], start_[row + std::size_t(x1) + 1]);
            }
        }
    }

private:
    vec3 lo_ = vec3::Zero();
    std::array<real, 3> inv_size_{1, 1, 1};
    std::array<int, 3> dims_{1, 1, 1};
    std::vector<index_t> start_;
    std::vector<index_t> particles_;
    std::vector<index_t> cell_of_;
    counting_sort_workspace sort_ws_;
};

}  // namespace tellin::neighbor
