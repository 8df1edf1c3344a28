#pragma once
// Basic value types shared by every tellin header: 3-vectors over Eigen/Core,
// particle ids, and the empty state type that "no state" policies store.
#include <Eigen/Core>
#include <cstdint>
#include <type_traits>

namespace tellin {

using real = double;
using vec3 = Eigen::Matrix<real, 3, 1>;
using mat3 = Eigen::Matrix<real, 3, 3>;
using particle_id = std::uint64_t;
using index_t = std::int32_t;

/// The state of a policy that needs none. Stored with [[no_unique_address]]
/// it occupies no bytes, and arrays of it are never allocated.
struct empty {
    friend constexpr bool operator==(empty, empty) { return true; }
};

template <class T>
inline constexpr bool is_empty_state_v = std::is_same_v<T, empty>;

/// Axis-aligned box, used for domains, insertion regions and cell grids.
struct aabb {
    vec3 lo = vec3::Zero();
    vec3 hi = vec3::Zero();
    [[nodiscard]] bool contains(const vec3& p) const {
        return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
    }
    [[nodiscard]] vec3 extent() const { return hi - lo; }
};

}  // namespace tellin
