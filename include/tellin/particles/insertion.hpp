#pragma once
// Random insertion of non-overlapping spheres in a box region, in batches,
// and the deletion plane of the paper's preparation protocol.
//
// Insertion draws a radius from the generator and up to `attempts` uniform
// positions per sphere; a position is accepted when the sphere overlaps no
// particle already in the store or inserted in this batch, and the caller's
// predicate (e.g. "clear of the swimmer") accepts it. A hash grid of cell
// size 2 r_max keeps each test O(1).
#include <tellin/core/error.hpp>
#include <tellin/particles/generator.hpp>

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace tellin {

struct insertion_report {
    std::size_t inserted = 0;
    std::size_t failed = 0;  // spheres for which no free position was found
};

template <class Store, class Accept>
insertion_report insert_random(Store& store, polydisperse_spheres& gen, const aabb& region, std::size_t count,
                               Accept&& accept, const vec3& velocity = vec3::Zero(), int attempts = 200) {
    if (!((region.hi.array() > region.lo.array()).all())) fail("insertion region must have hi > lo in every direction");
    // A sphere is placed with its centre at least r inside every face.
    const vec3 extent = region.extent();
    if (!((extent.array() >= 2 * gen.max_radius()).all()))
        fail("insertion region of {} x {} x {} m cannot hold a sphere of diameter up to {} m (the generator's largest)",
             extent.x(), extent.y(), extent.z(), 2 * gen.max_radius());
    const real cell = 2 * gen.max_radius();
    auto key = [&](const vec3& p) {
        const auto c = ((p - region.lo) / cell).array().floor().template cast<std::int64_t>();
        return (c[0] + (1 << 20)) * (std::int64_t(1) << 42) + (c[1] + (1 << 20)) * (std::int64_t(1) << 21) +
               (c[2] + (1 << 20));
    };
    std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
    const aabb near{region.lo - vec3::Constant(cell), region.hi + vec3::Constant(cell)};
    for (std::size_t i = 0; i < store.local_count(); ++i)
        if (near.contains(store.x[i])) grid[key(store.x[i])].push_back(i);
    auto free_at = [&](const vec3& p, real r) {
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    auto it = grid.find(key(p + cell * vec3(dx, dy, dz)));
                    if (it == grid.end()) continue;
                    for (auto j : it->second) {
                        const real s = r + store.radius[j];
                        if ((p - store.x[j]).squaredNorm() < s * s) return false;
                    }
                }
        return true;
    };
    insertion_report rep;
    auto& g = gen.random();
    for (std::size_t n = 0; n < count; ++n) {
        const real r = gen.radius();
        bool placed = false;
        for (int a = 0; a < attempts && !placed; ++a) {
            const vec3 p(g.uniform(region.lo.x() + r, region.hi.x() - r),
                         g.uniform(region.lo.y() + r, region.hi.y() - r),
                         g.uniform(region.lo.z() + r, region.hi.z() - r));
            if (!free_at(p, r) || !accept(p, r)) continue;
            const std::size_t i = store.add(p, velocity, r, gen.params().density);
            grid[key(p)].push_back(i);
            placed = true;
        }
        placed ? ++rep.inserted : ++rep.failed;
    }
    return rep;
}

template <class Store>
insertion_report insert_random(Store& store, polydisperse_spheres& gen, const aabb& region, std::size_t count) {
    return insert_random(store, gen, region, count, [](const vec3&, real) { return true; });
}

/// A horizontal plane descending at `speed` that deletes every particle it
/// touches (top of the sphere above the plane). Stop it at `stop_height`.
struct deletion_plane {
    real height = 0;       // m
    real speed = 0.05;     // m/s, downwards
    real stop_height = 0;  // m
    std::size_t deleted = 0;

    [[nodiscard]] bool done() const { return height <= stop_height; }

    /// Lower the plane by speed dt and delete what it touches.
    template <class Scene>
    std::size_t advance(Scene& s, real dt) {
        height = std::max(stop_height, height - speed * dt);
        const real h = height;
        const auto& P = s.particles;
        const std::size_t n = s.remove_particles_if([&](std::size_t i) { return P.x[i].z() + P.radius[i] > h; });
        deleted += n;
        return n;
    }
};

}  // namespace tellin
